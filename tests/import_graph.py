"""The import graph of a package, read from its source, and the layer rules it must keep.

Every `import` and `from ... import` counts wherever it stands: at the top, inside a
function (the lazy imports that keep start-up short) and under `if TYPE_CHECKING:`. A
type-only import is counted because it is still knowledge: a core signature that names an
edge's type changes when the edge does, and mypy follows it. Names in strings are not
imports: `marcer.plugins` names its implementations as "module:attribute" and
tests/test_plugins.py checks each one loads.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

EDGES = frozenset({"sim", "speech", "perception", "ui", "ros", "cli"})
"""Where the system meets the world: simulator, audio, sensors, browser, ROS, shell."""
CORE = frozenset({
    "scene", "language", "rules", "dispatch", "planning",
    # Top-level modules: shared data (actions, events, errors, robots), settings, clock,
    # the conversation and rule administration over ports, registries and small helpers.
    "actions", "atomic", "clock", "config", "conversation", "errors", "events", "execution",
    "logs", "paths",
    "plugins", "registry", "robots", "rules_admin", "yamlio", "",
})
"""Data in, data out: they take the scene graph and return plans, rules and replies."""
DRIVERS = frozenset({"manipulation", "system", "scenario", "bench"})
"""Manipulation plans and runs motion on the simulator's planning copy; system.py wires
everything; scenario and bench drive a System."""
EDGE_LIBRARIES = frozenset({
    "pybullet", "pybullet_data", "ompl", "viser", "yourdfpy", "rospy", "genpy", "sounddevice",
    "pocketsphinx", "faster_whisper", "ctranslate2", "cv2", "playwright",
})
"""Third-party packages that belong to an edge (or to manipulation, for OMPL)."""
SYSTEM_USERS = frozenset({"ui", "scenario", "bench"})
"""The layers that hold a System and drive it; the parts it wires talk to it through ports."""


@dataclass(frozen=True)
class Import:
    """One import statement's target, resolved to a module name."""

    importer: str
    imported: str
    line: int

    def __str__(self) -> str:
        return f"{self.importer} imports {self.imported} (line {self.line})"


Graph = Mapping[str, Iterable[Import]]
"""Each module's imports, by module name."""


def layer(module: str, package: str = "marcer") -> str:
    """The layer a module belongs to: its subpackage, or its own name when top-level ("" for
    the package itself); a module outside the package is its top-level name."""
    parts = module.split(".")
    if parts[0] != package:
        return parts[0]
    return parts[1] if len(parts) > 1 else ""


def read_graph(src: Path, package: str = "marcer") -> dict[str, list[Import]]:
    """Parse every module under src/package and list its imports."""
    files = {_module_name(path, src): path for path in sorted((src / package).rglob("*.py"))}
    return {name: imports_in(path.read_text(), name, path.name == "__init__.py", set(files))
            for name, path in files.items()}


def imports_in(source: str, module: str, is_package: bool, known: set[str]) -> list[Import]:
    """Every import in a module's source, wherever it stands; `from a import b` names the
    module a.b when that is a module of the package, else a."""
    here = module.split(".") if is_package else module.split(".")[:-1]
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out += [Import(module, alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: from .x import y, from .. import z
                anchor = here[:len(here) - node.level + 1]
                base = ".".join([*anchor, *([node.module] if node.module else [])])
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                out.append(Import(module, sub if sub in known else base, node.lineno))
    return out


def _module_name(path: Path, src: Path) -> str:
    parts = list(path.relative_to(src).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def unclassified(graph: Graph) -> list[str]:
    """Modules of the package whose layer none of the rules knows."""
    return sorted(m for m in graph if layer(m) not in CORE | EDGES | DRIVERS)


def violations(graph: Graph, package: str = "marcer") -> list[str]:
    """Every import that breaks a layer rule, as "importer imports imported (line n): rule"."""
    out = []
    for module, imports in graph.items():
        for imp in imports:
            rule = _broken_rule(layer(module, package), imp.imported, package)
            if rule:
                out.append(f"{imp}: {rule}")
    return sorted(out)


def _broken_rule(importer: str, imported: str, package: str) -> str | None:
    target = layer(imported, package)
    inside = imported.split(".")[0] == package
    if importer in CORE:
        if inside and target not in CORE:
            return f"the core ({importer}) imports only the core, not {target}"
        if not inside and target in EDGE_LIBRARIES:
            return f"the core ({importer}) imports no edge library"
    if importer == "manipulation" and inside and target not in CORE | {"sim", "manipulation"}:
        return f"manipulation imports only the core and sim, not {target}"
    if inside and target == "system" and importer not in SYSTEM_USERS | {"system"}:
        return f"{importer} is wired by the System and talks to it through ports"
    return None
