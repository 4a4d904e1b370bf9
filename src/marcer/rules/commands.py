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
from typing import Any

import yaml

from marcer.atomic import write_atomic
from marcer.rules.model import Rule
from marcer.rules.monitor import RuleMonitor
from marcer.rules.sandbox import UnsafeRuleError, validate
from marcer.rules.store import FILENAME, RuleStore, StoreError

EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE = 0, 1, 2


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
    cmd("export", "write the rules as YAML (with their programs)", json_flag=False).add_argument(
        "file", nargs="?", help="default: stdout")
    cmd("import", "add rules from an exported YAML file", "file").add_argument(
        "--replace", action="store_true", help="replace rules with the same names")
    cmd("check", "validate a rule program file (UNSAFE_RULE, line, reason)", "file")


def run_command(args: argparse.Namespace) -> int:
    """Run one `marcer rules` subcommand and return its exit code."""
    try:
        if args.rules_command == "check":
            return _check(args)
        with _open_store(args) as store:
            monitor = RuleMonitor(store)
            return _COMMANDS[args.rules_command](monitor, args)
    except (_Unusable, StoreError, UnsafeRuleError) as exc:
        code = EXIT_FAILED if isinstance(exc, UnsafeRuleError) else EXIT_UNUSABLE
        if getattr(args, "json", False):
            _print_json({"ok": False, "error": _error_name(exc), "reason": str(exc)})
        sys.stderr.write(f"marcer rules {args.rules_command}: {exc}\n")
        return code


def _error_name(exc: Exception) -> str:
    return "UNSAFE_RULE" if isinstance(exc, UnsafeRuleError) else "UNUSABLE"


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
        program = validate(source)
    except UnsafeRuleError as exc:
        if args.json:
            _print_json(exc.to_json())
        else:
            print(f"{args.file}:{exc.line or 0}: UNSAFE_RULE: {exc.reason}")
        return EXIT_FAILED
    if args.json:
        _print_json({"ok": True, "error": None, "line": None, "reason": None,
                     "name": program.name})
    else:
        print(f"ok  {args.file}: rule program {program.name} ({program.nodes} nodes)")
    return EXIT_OK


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


_COMMANDS: dict[str, Callable[[RuleMonitor, argparse.Namespace], int]] = {
    "list": _list, "show": _show, "enable": _change("enable"), "disable": _change("disable"),
    "remove": _change("remove"), "move": _change("move"), "export": _export, "import": _import,
}
