"""`marcer rules ...`: the rule store from the command line, and `check` for rule programs.

cli.py owns the top-level parser and calls `add_parser` and `run_command`; exit codes follow
spec/cli-json.md: 0 ok, 1 the thing checked failed (an unsafe program), 2 unusable input.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from marcer.atomic import write_atomic
from marcer.rules.marcer_file import RuleFileError, read_rules, split_functions, write_rules
from marcer.rules.model import Rule
from marcer.rules.monitor import RuleMonitor
from marcer.rules.sandbox import UnsafeRuleError, validate
from marcer.rules.store import FILENAME, RuleStore, StoreError

if TYPE_CHECKING:
    from marcer.scene.graph import SceneGraph

EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE = 0, 1, 2
FORMATS = ("yaml", "marcer")


class _Unusable(Exception):
    """Input the command cannot use (unknown rule, unreadable file): exit 2."""


def add_parser(sub: Any, func: Callable[[argparse.Namespace], int]) -> None:
    """Add `rules` and its subcommands to the top-level subparsers; each calls `func`."""
    rules = sub.add_parser("rules", help="manage stored rules, check rule programs")
    rules.add_argument("--data-dir", help="where rules.sqlite3 lives (default: settings)")
    cmds = rules.add_subparsers(dest="rules_command", required=True)

    def cmd(name: str, text: str, *args: str, json_flag: bool = True) -> argparse.ArgumentParser:
        p = cmds.add_parser(name, help=text)
        for a in args:
            p.add_argument(a)
        if json_flag:
            p.add_argument("--json", action="store_true", help="one JSON object on stdout")
        p.set_defaults(func=func)
        return p

    cmd("list", "list the rules in priority order")
    cmd("show", "show one rule, its state and its latest events", "name").add_argument(
        "--events", type=int, default=10, help="how many events (default 10)")
    for name in ("enable", "disable", "remove"):
        cmd(name, f"{name} a rule", "name")
    cmd("move", "move a rule to a priority position (0 = first)", "name").add_argument(
        "position", type=int)
    export = cmd("export", "write the rules as YAML (with their programs), or as a MARCER "
                 "rule file", json_flag=False)
    export.add_argument("file", nargs="?", help="default: stdout")
    export.add_argument("--format", choices=FORMATS, default="yaml",
                        help="yaml (default) or marcer: a Python file of rule functions")
    imp = cmd("import", "add rules from an exported YAML file or a MARCER rule file (.py)",
              "file")
    imp.add_argument("--replace", action="store_true", help="replace rules with the same names")
    imp.add_argument("--format", choices=FORMATS,
                     help="default: marcer for a .py file, else yaml")
    imp.add_argument("--scene", help="the scene a MARCER rule file's names are resolved in "
                     "(required for one)")
    cmd("check", "validate a rule program file, or a MARCER file of rule functions "
        "(UNSAFE_RULE, line, reason)", "file").add_argument(
        "--scene", help="also resolve its names in this scene and infer each rule's trigger")


def run_command(args: argparse.Namespace) -> int:
    """Run one `marcer rules` subcommand and return its exit code."""
    try:
        if args.rules_command == "check":
            return _check(args)
        with _open_store(args) as store:
            monitor = RuleMonitor(store)
            return _COMMANDS[args.rules_command](monitor, args)
    except (_Unusable, StoreError, UnsafeRuleError, RuleFileError) as exc:
        code = EXIT_FAILED if isinstance(exc, UnsafeRuleError | RuleFileError) else EXIT_UNUSABLE
        if getattr(args, "json", False):
            where = {"file": exc.file, "line": exc.line, "function": exc.function} \
                if isinstance(exc, RuleFileError) else {}
            _print_json({"ok": False, "error": _error_name(exc), "reason": str(exc), **where})
        sys.stderr.write(f"marcer rules {args.rules_command}: {exc}\n")
        return code


def _error_name(exc: Exception) -> str:
    return "UNSAFE_RULE" if isinstance(exc, UnsafeRuleError | RuleFileError) else "UNUSABLE"


def _open_store(args: argparse.Namespace) -> RuleStore:
    if args.data_dir:
        return RuleStore(Path(args.data_dir) / FILENAME)
    from marcer.config import load_settings

    return RuleStore.open(load_settings())


def _print_json(obj: object) -> None:
    sys.stdout.write(json.dumps(obj) + "\n")


def _check(args: argparse.Namespace) -> int:
    try:
        source = Path(args.file).read_text()
    except (OSError, UnicodeDecodeError) as exc:
        if args.json:
            _print_json({"ok": False, "error": "UNREADABLE", "line": None,
                         "reason": f"cannot read {args.file}: {exc}"})
        sys.stderr.write(f"marcer rules check: cannot read {args.file}: {exc}\n")
        return EXIT_UNUSABLE
    try:
        functions = split_functions(source, args.file)
        programs = [fn.validate(args.file) for fn in functions]
        rules = read_rules(source, args.file, _scene(args)) if args.scene else []
    except RuleFileError as exc:
        if args.json:
            _print_json({"ok": False, "error": "UNSAFE_RULE", "line": exc.line,
                         "reason": exc.reason, "function": exc.function})
        else:
            who = f" (function {exc.function})" if exc.function else ""
            print(f"{args.file}:{exc.line or 0}: UNSAFE_RULE: {exc.reason}{who}")
        return EXIT_FAILED
    if args.json:
        _print_json({"ok": True, "error": None, "line": None, "reason": None,
                     "name": programs[0].name, "functions": [p.name for p in programs],
                     "rules": [r.to_json() for r in rules]})
        return EXIT_OK
    for p in programs:
        print(f"ok  {args.file}: rule program {p.name} ({p.nodes} nodes)")
    for r in rules:
        print(f"    {r.name}: [{r.trigger.cls}, {r.repeat}] {r.describe()}")
    return EXIT_OK


def _scene(args: argparse.Namespace) -> SceneGraph:
    """The scene graph of --scene, for resolving a MARCER rule file's names."""
    from marcer.scene.graph import SceneGraph
    from marcer.scene.spec import SceneError, load_scene

    try:
        return SceneGraph(load_scene(args.scene))
    except (OSError, SceneError) as exc:
        raise _Unusable(f"cannot load scene {args.scene}: {exc}") from None


def _rule(monitor: RuleMonitor, name: str) -> Rule:
    try:
        return monitor.get(name)
    except KeyError:
        raise _Unusable(f"no rule named {name!r}") from None


def _list(monitor: RuleMonitor, args: argparse.Namespace) -> int:
    rules = monitor.rules()
    if args.json:
        _print_json({"rules": [r.to_json() for r in rules]})
        return EXIT_OK
    if not rules:
        print("no rules")
    for r in rules:
        flag = "on " if r.enabled else "off"
        print(f"{r.order:>3}  {flag}  {r.name}  [{r.trigger.cls}, {r.repeat}]  {r.describe()}")
    return EXIT_OK


def _show(monitor: RuleMonitor, args: argparse.Namespace) -> int:
    rule = _rule(monitor, args.name)
    events = monitor.store.events(args.events, rule=rule.name) if monitor.store else []
    if args.json:
        _print_json({"rule": rule.to_json(), "state": monitor.state(rule.name).to_json(),
                     "events": [e.to_json() for e in events]})
        return EXIT_OK
    print(yaml.safe_dump(_export_one(rule), sort_keys=False, allow_unicode=True), end="")
    for e in events:
        extra = f" {e.error}" if e.error else ""
        print(f"  t={e.time_s:.2f}s {e.kind}{extra} {e.detail}".rstrip())
    return EXIT_OK


def _change(what: str) -> Callable[[RuleMonitor, argparse.Namespace], int]:
    def do(monitor: RuleMonitor, args: argparse.Namespace) -> int:
        _rule(monitor, args.name)
        if what == "move":
            rule = monitor.reorder(args.name, args.position)
        else:
            rule = getattr(monitor, what)(args.name)
        if args.json:
            _print_json({"ok": True, "rule": rule.to_json()})
        else:
            print(f"{what}: {rule.name}")
        return EXIT_OK
    return do


def _export_one(rule: Rule) -> dict[str, Any]:
    keep = ("name", "trigger", "repeat", "enabled", "utterance", "description", "actions",
            "source")
    data = rule.to_json()
    return {k: data[k] for k in keep}


def _export(monitor: RuleMonitor, args: argparse.Namespace) -> int:
    if args.format == "marcer":
        try:
            text = write_rules(monitor.rules())
        except ValueError as exc:
            raise _Unusable(str(exc)) from None
    else:
        text = yaml.safe_dump({"rules": [_export_one(r) for r in monitor.rules()]},
                              sort_keys=False, allow_unicode=True)
    if args.file:
        try:
            write_atomic(args.file, text)
        except OSError as exc:
            raise _Unusable(f"cannot write {args.file}: {exc.strerror or exc}") from None
        print(f"wrote {len(monitor)} rules to {args.file}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return EXIT_OK


def _import(monitor: RuleMonitor, args: argparse.Namespace) -> int:
    fmt = args.format or ("marcer" if Path(args.file).suffix == ".py" else "yaml")
    if fmt == "marcer":
        rules = _read_marcer(args)
    else:
        try:
            data = yaml.safe_load(Path(args.file).read_text())
            rules = [Rule.from_json(d) for d in (data or {}).get("rules") or []]
        except (OSError, yaml.YAMLError, ValueError, TypeError, AttributeError) as exc:
            raise _Unusable(f"cannot read rules from {args.file}: {exc}") from None
    for r in rules:  # check everything first, so an import adds all rules or none
        if r.source:
            validate(r.source)
        if r.name in monitor and not args.replace:
            raise _Unusable(f"rule {r.name!r} exists (use --replace)")
    for r in rules:
        if r.name in monitor:
            monitor.remove(r.name)
        monitor.add(r.with_(fired_s=None, fire_count=0))
    if args.json:
        _print_json({"ok": True, "imported": [r.name for r in rules]})
    else:
        print(f"imported {len(rules)} rules")
    return EXIT_OK


def _read_marcer(args: argparse.Namespace) -> list[Rule]:
    """The rules of a MARCER rule file, resolved in --scene (RuleFileError when it is bad)."""
    if not args.scene:
        raise _Unusable(f"{args.file}: a MARCER rule file's names are resolved in a scene: "
                        "give --scene SCENE.yaml")
    try:
        text = Path(args.file).read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise _Unusable(f"cannot read {args.file}: {exc}") from None
    return read_rules(text, args.file, _scene(args))


_COMMANDS: dict[str, Callable[[RuleMonitor, argparse.Namespace], int]] = {
    "list": _list, "show": _show, "enable": _change("enable"), "disable": _change("disable"),
    "remove": _change("remove"), "move": _change("move"), "export": _export, "import": _import,
}
