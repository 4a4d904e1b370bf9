"""docs/extending.md runs: every step it gives is applied, in order, to a copy of the
repository, and every check it gives is run there, each in a process of its own, so nothing
the examples register reaches the other tests (the registries keep a name once declared).

The page's conventions, which its introduction states: a `python` block whose first line is
a path comment is a new file; a `diff` block is an edit for `git apply`; any other `python`
block is a check; in a `console` block each `$` line must exit 0 and each line under it must
appear in its output.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.import_graph import read_graph, unclassified, violations
from tests.speech.conftest import needs_espeak

DOC = ROOT / "docs" / "extending.md"
COPIED = ("src", "tests", "examples", "docs", "robots", "README.md", "pyproject.toml")
"""What the steps edit and the checks read: the package, its tests, examples, docs and robots."""
SECTIONS = {"1": "a task", "2": "an action type", "3": "a perception mode",
            "4": "a speech-to-text backend"}
NEW_FILE = re.compile(r"# (src/marcer/\S+\.py)")
CHECK_TIMEOUT_S = 600
"""A check runs physics or speech on a loaded 2-core machine: generous, still bounded."""


@dataclass
class Block:
    """One fenced block of the page, with the section it stands in."""

    section: str
    lang: str
    text: str
    line: int
    """Where the block starts in the page (1-based), for messages."""

    @property
    def where(self) -> str:
        """The block's place, as a message names it."""
        return f"{DOC.name}:{self.line}"

    @property
    def new_file(self) -> str | None:
        """The path this block creates, if it is a new file."""
        m = NEW_FILE.fullmatch(self.text.split("\n", 1)[0])
        return m.group(1) if self.lang == "python" and m else None


@dataclass
class Page:
    """The page read into its blocks."""

    blocks: list[Block] = field(default_factory=list)

    def of(self, section: str) -> list[Block]:
        """The blocks of one numbered section, in order."""
        return [b for b in self.blocks if b.section == section]


def read_page(text: str) -> Page:
    """Split the page into fenced blocks, each with its `## N.` section number."""
    page, section = Page(), ""
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        heading = re.match(r"## (\d+)\. ", lines[i])
        if heading:
            section = heading.group(1)
        fence = re.fullmatch(r"```(\w+)", lines[i])
        if fence:
            end = lines.index("```", i + 1)
            page.blocks.append(Block(section, fence.group(1), "\n".join(lines[i + 1:end]) + "\n",
                                     i + 1))
            i = end
        i += 1
    return page


PAGE = read_page(DOC.read_text())


def _env(tree: Path, data: Path) -> dict[str, str]:
    """The copy's sources first, no settings from this machine's MARCER_* variables."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("MARCER_")}
    env.update(PYTHONPATH=str(tree / "src"), MARCER_DATA_DIR=str(data),
               MARCER_CONFIG=str(data / "none.toml"))
    return env


@pytest.fixture(scope="module")
def tree(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A copy of the repository with every step of the page applied, in order."""
    root = tmp_path_factory.mktemp("extended")
    for name in COPIED:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, root / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, root / name)
    for block in PAGE.blocks:
        if block.new_file:
            path = root / block.new_file
            assert not path.exists(), f"{block.where}: {block.new_file} exists already"
            path.write_text(block.text.split("\n", 1)[1])
        elif block.lang == "diff":
            done = subprocess.run(["git", "apply", "--verbose", "-"], cwd=root, input=block.text,
                                  capture_output=True, text=True)
            assert done.returncode == 0, f"{block.where}: the edit does not apply:\n{done.stderr}"
    yield root


def _run_check(block: Block, tree: Path, data: Path) -> None:
    """Run one check block (a script, or console lines) in the extended copy."""
    env = _env(tree, data)
    if block.lang == "python":
        done = subprocess.run([sys.executable, "-c", block.text], cwd=tree, env=env,
                              capture_output=True, text=True, timeout=CHECK_TIMEOUT_S)
        # The traceback's line numbers count from the block's first line.
        assert done.returncode == 0, f"{block.where}: the check failed:\n{done.stderr[-4000:]}"
        return
    commands: list[tuple[str, list[str]]] = []
    for line in block.text.splitlines():
        if line.startswith("$ "):
            commands.append((line[2:], []))
        elif line.strip():
            commands[-1][1].append(" ".join(line.split()))
    for command, expected in commands:
        argv = shlex.split(command)
        assert argv[0] == "marcer", f"{block.where}: only marcer commands are run"
        done = subprocess.run([sys.executable, "-m", "marcer.cli", *argv[1:]], cwd=tree,
                              env=env, capture_output=True, text=True, timeout=CHECK_TIMEOUT_S)
        out = " ".join((done.stdout + done.stderr).split())
        assert done.returncode == 0, f"{block.where}: {command} exited {done.returncode}:\n{out}"
        for want in expected:
            assert want in out, f"{block.where}: {command} did not print {want!r}:\n{out}"


def test_the_page_has_each_example_with_its_steps_and_checks() -> None:
    titles = re.findall(r"^## (\d+)\. (.+?):", DOC.read_text(), flags=re.M)
    assert {n: t.lower() for n, t in titles} == SECTIONS
    for section in SECTIONS:
        blocks = PAGE.of(section)
        steps = [b for b in blocks if b.new_file or b.lang == "diff"]
        checks = [b for b in blocks if not b.new_file and b.lang in ("python", "console")]
        assert steps and checks, f"section {section} needs its steps and a check"
    assert all(b.lang in ("python", "diff", "console") for b in PAGE.blocks)


@pytest.mark.slow
@pytest.mark.parametrize("section", [
    "1", "2", "3", pytest.param("4", marks=needs_espeak)], ids=SECTIONS.get)
def test_each_example_runs(section: str, tree: Path, tmp_path: Path) -> None:
    for block in PAGE.of(section):
        if not block.new_file and block.lang in ("python", "console"):
            _run_check(block, tree, tmp_path)


def test_the_extended_package_keeps_the_layer_rules(tree: Path) -> None:
    graph = read_graph(tree / "src")
    added = {b.new_file for b in PAGE.blocks if b.new_file}
    names = {p.removeprefix("src/").removesuffix(".py").replace("/", ".") for p in added}
    assert names <= set(graph)
    assert unclassified(graph) == [] and violations(graph) == []


def _python_files_written() -> list[str]:
    """Every Python file the steps create or edit."""
    edited = {m for b in PAGE.blocks if b.lang == "diff"
              for m in re.findall(r"^\+\+\+ b/(\S+\.py)$", b.text, flags=re.M)}
    return sorted({b.new_file for b in PAGE.blocks if b.new_file} | edited)


def test_the_example_code_passes_the_linter(tree: Path) -> None:
    files = _python_files_written()
    assert "src/marcer/plugins.py" in files  # the reader of the diffs sees them
    done = subprocess.run([sys.executable, "-m", "ruff", "check", *files], cwd=tree,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


@pytest.mark.slow
def test_the_tests_that_guard_the_steps_pass_in_the_extended_copy(tree: Path,
                                                                   tmp_path: Path) -> None:
    # One declaration per action type, DESIGN.md's table of action types and the README's
    # table of what you can say: the steps of section 2 keep all three true.
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "tests/actions/test_specs.py", "tests/language/test_readme.py"],
                          cwd=tree, env=_env(tree, tmp_path), capture_output=True, text=True,
                          timeout=CHECK_TIMEOUT_S)
    assert done.returncode == 0, done.stdout[-4000:]
