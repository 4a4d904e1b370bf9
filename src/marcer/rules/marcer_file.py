"""MARCER rule files: a Python file of rule functions in, rules out, and back again.

`read_rules` takes a file of top-level `def name(self): ...` functions written in MARCER's
API, one rule each. Each function is checked by the sandbox on its own; the names it uses
are resolved against a scene; its trigger is inferred from its `check_condition` sentences:

| the program's conditions                         | trigger                                 |
|--------------------------------------------------|-----------------------------------------|
| a time ("the time is 9 am")                      | `time` at that time (locations: checked then) |
| a location that lasts ("... in zone 2 for 10 s") | `zone_time` on that place and subject   |
| a location ("cup is in zone 2")                  | `zone`: the subject enters the place    |
| properties only (f"{object} is snack"), or none  | `none`: runs once, now                  |

A property loop over `self.object_list` names no event to wait for: it is what MARCER does
with a command that has no trigger, a rule that runs at once (and once). The description
is the describe stage's sentence (`marcer.language.rulegen.describe`).

`write_rules` writes rules back as such a file, each function under one comment line
`# marcer: {"trigger": ..., "repeat": ..., "description": ..., "enabled": ...}` that
`read_rules` reads in preference to inferring, so a round trip keeps every rule as it was.
"""

from __future__ import annotations

import ast
import json
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from marcer.actions import Action, spec_of
from marcer.language.reference import parse_phrase
from marcer.language.rulegen.describe import describe_actions, describe_trigger
from marcer.rules.marcer_api import (
    SLOT,
    Condition,
    ConditionKind,
    NameError_,
    kind_of,
    object_names,
    parse_condition,
    place_name,
    resolve_words,
)
from marcer.rules.model import (
    NoTrigger,
    Repeat,
    Rule,
    TimeTrigger,
    Trigger,
    ZoneTimeTrigger,
    ZoneTrigger,
    trigger_from_json,
)
from marcer.rules.sandbox import (
    _REASONS,
    ACTION_API,
    MAX_SOURCE_CHARS,
    Program,
    UnsafeRuleError,
    condition_text,
    validate,
)

if TYPE_CHECKING:
    from marcer.scene.graph import SceneGraph

HEADER = "# marcer: "
"""The comment line above a function that carries its rule's trigger, repeat and words."""
MAX_FILE_CHARS = 50 * MAX_SOURCE_CHARS
_HEADER = re.compile(r"^# marcer:(?P<json>.*)$")


class RuleFileError(ValueError):
    """A rule file that cannot be used: the file, the line and the function, and why."""

    def __init__(self, file: str, line: int | None, function: str | None, reason: str):
        where = f"{file}:{line}" if line else file
        who = f" function {function}:" if function else ""
        super().__init__(f"{where}:{who} {reason}")
        self.file, self.line, self.function, self.reason = file, line, function, reason


@dataclass(frozen=True)
class RuleFunction:
    """One top-level function of a rule file: its source and where it starts."""

    name: str
    source: str
    line: int
    """The file line its source starts at (its `def`, or the comments right above it)."""
    header: dict[str, Any] | None
    """The `# marcer:` comment above it, read as JSON, if there is one."""

    def validate(self, file: str) -> Program:
        """The sandbox's check, with the error's line counted in the file."""
        try:
            return validate(self.source)
        except UnsafeRuleError as exc:
            line = self.line - 1 + exc.line if exc.line else self.line
            raise RuleFileError(file, line, self.name, exc.reason) from None


def split_functions(text: str, file: str) -> list[RuleFunction]:
    """The file's top-level rule functions; RuleFileError for anything else at the top."""
    if len(text) > MAX_FILE_CHARS:
        raise RuleFileError(file, None, None, f"longer than {MAX_FILE_CHARS} characters")
    try:
        # Only a syntax tree is built (the sandbox's reasons): nothing in the file runs.
        tree = ast.parse(text, filename="", mode="exec")
    except SyntaxError as exc:
        raise RuleFileError(file, exc.lineno, None, f"syntax error: {exc.msg}") from None
    except (ValueError, MemoryError, RecursionError) as exc:
        raise RuleFileError(file, None, None, f"cannot parse: {type(exc).__name__}") from None
    lines = text.splitlines()
    found: list[RuleFunction] = []
    for i, stmt in enumerate(tree.body):
        if i == 0 and isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) \
                and isinstance(stmt.value.value, str):
            continue  # the module's docstring
        if not isinstance(stmt, ast.FunctionDef):
            raise RuleFileError(file, stmt.lineno, None, _REASONS.get(
                type(stmt), "only rule functions (def name(self): ...) may stand at the top "
                "level"))
        start = min([stmt.lineno, *(d.lineno for d in stmt.decorator_list)])
        while start > 1 and lines[start - 2].startswith("#") and not _HEADER.match(
                lines[start - 2]):
            start -= 1  # the comments right above a function travel with its source
        end = stmt.end_lineno or stmt.lineno
        if any(f.name == stmt.name for f in found):
            raise RuleFileError(file, stmt.lineno, stmt.name, "a second function of that name")
        found.append(RuleFunction(stmt.name, "\n".join(lines[start - 1:end]) + "\n", start,
                                  _header(lines, start, file, stmt.name)))
    if not found:
        raise RuleFileError(file, 1, None, "no rule functions (def name(self): ...)")
    return found


def _header(lines: list[str], start: int, file: str, name: str) -> dict[str, Any] | None:
    """The `# marcer: {...}` line right above a function (blank lines between allowed)."""
    i = start - 2
    while i >= 0 and not lines[i].strip():
        i -= 1
    m = _HEADER.match(lines[i].strip()) if i >= 0 else None
    if m is None:
        return None
    try:
        data = json.loads(m.group("json"))
    except json.JSONDecodeError as exc:
        raise RuleFileError(file, i + 1, name, f"the marcer comment is not JSON: {exc.msg}"
                            ) from None
    if not isinstance(data, dict):
        raise RuleFileError(file, i + 1, name, "the marcer comment must be a JSON object")
    return data


def read_rules(text: str, file: str, graph: SceneGraph) -> list[Rule]:
    """Rules from a MARCER rule file, every name resolved against the scene graph."""
    rules = []
    for fn in split_functions(text, file):
        program = fn.validate(file)
        calls = _calls(program)
        _check_names(calls, graph, file, fn)
        conditions = _conditions(calls)
        header = fn.header or {}
        try:
            trigger = (trigger_from_json(dict(header["trigger"])) if "trigger" in header
                       else infer_trigger([c for c, _ in conditions], graph))
            repeat = Repeat(header["repeat"]) if header.get("repeat") else None
        except (ValueError, TypeError, KeyError) as exc:
            line = next((ln for _, ln in conditions), fn.line)
            raise RuleFileError(file, line, fn.name, str(exc)) from None
        description = str(header.get("description") or "") or describe_program(
            trigger, calls, [c for c, _ in conditions])
        rules.append(Rule(str(header.get("name") or fn.name), trigger, source=fn.source,
                          description=description, repeat=repeat,
                          utterance=str(header.get("utterance") or ""),
                          enabled=bool(header.get("enabled", True))))
    return rules


def _calls(program: Program) -> list[ast.Call]:
    """Every `self.<api>(...)` call of the program, in source order."""
    calls = [n for s in program.body for n in ast.walk(s) if isinstance(n, ast.Call)]
    return sorted(calls, key=lambda c: (c.lineno, c.col_offset))


def _conditions(calls: list[ast.Call]) -> list[tuple[Condition, int]]:
    """The conditions written out in the program's check_condition calls, with their lines:
    MARCER's sentences and the (what, where) form (a sentence held in a loop variable is
    only known when it runs)."""
    out = []
    for c in calls:
        assert isinstance(c.func, ast.Attribute)
        if c.func.attr != "check_condition" or not c.args:
            continue
        if len(c.args) == 2:
            what, where = _literal(c.args[0]), _literal(c.args[1])
            if what is not None and where is not None:
                out.append((Condition(ConditionKind.LOCATION, f"{what} is in {where}",
                                      subject=what, place=where), c.lineno))
            continue
        text = condition_text(c.args[0])
        if text is None:
            continue
        kw = {k.arg: k.value for k in c.keywords}
        kind_node = kw.get("type")
        kind = kind_of(str(kind_node.value)) if isinstance(kind_node, ast.Constant) else None
        out.append((parse_condition(text, kind), c.lineno))
    return out


def _check_names(calls: list[ast.Call], graph: SceneGraph, file: str, fn: RuleFunction) -> None:
    """Every name the program writes out must mean one thing in the scene: the objects and
    places of its conditions, and the literal arguments of its actions."""
    for cond, at in _conditions(calls):
        line = fn.line - 1 + at
        if cond.place is not None and SLOT not in cond.place \
                and place_name(graph, cond.place) is None:
            raise RuleFileError(file, line, fn.name, f"no place {cond.place!r} in the scene")
        if cond.subject is not None and SLOT not in cond.subject \
                and not object_names(graph, cond.subject):
            raise RuleFileError(file, line, fn.name, f"no object {cond.subject!r} in the scene")
    for c in calls:
        assert isinstance(c.func, ast.Attribute)
        op = c.func.attr
        if op not in ACTION_API or op == "done":
            continue
        pairs = [("pick", c.args[0]), ("place", c.args[1])] if op == "stack" else [
            (op, a) for a in c.args[:1]]
        for action, arg in pairs:
            words = _literal(arg)
            target = spec_of(action).target
            if words is None or target is None:
                continue
            try:
                hit = resolve_words(graph, words, target.kind.object_only is not None)
            except NameError_ as exc:
                raise RuleFileError(file, fn.line - 1 + c.lineno, fn.name, f"{words!r} could "
                                    f"be {', '.join(exc.candidates)}") from None
            if hit is None and not target.kind.words_ok:
                raise RuleFileError(file, fn.line - 1 + c.lineno, fn.name,
                                    f"{words!r} names nothing in the scene")


def _literal(e: ast.expr) -> str | None:
    return e.value if isinstance(e, ast.Constant) and isinstance(e.value, str) else None


def infer_trigger(conditions: list[Condition], graph: SceneGraph) -> Trigger:
    """The trigger a program's conditions imply (see the table in the module docstring)."""
    times = [c for c in conditions if c.kind is ConditionKind.TIME]
    if times:
        return TimeTrigger(at=times[0].at)
    places = [c for c in conditions if c.kind is ConditionKind.LOCATION]
    lasting = [c for c in places if c.seconds is not None]
    if not places:
        return NoTrigger()
    chosen = (lasting or places)[0]
    where = place_name(graph, chosen.place or "")
    if where is None:
        raise ValueError(f"no place {chosen.place!r} in the scene")
    what, category = watched(graph, chosen.subject)
    if chosen.seconds is not None:
        return ZoneTimeTrigger(where, what=what, category=category, seconds=chosen.seconds)
    return ZoneTrigger(where, what=what, category=category)


def watched(graph: SceneGraph, subject: str | None) -> tuple[str | None, str | None]:
    """(what, category) for a trigger watching the subject words: one object's name, a kind
    or category every matching object has, or neither for anything (or a loop variable)."""
    if subject is None or SLOT in subject:
        return None, None
    hit = graph.resolve(subject)
    if hit is not None and hit in graph.objects():
        return hit, None
    phrase = parse_phrase(subject, graph)
    if phrase.name is not None:
        return phrase.name, None
    plain = not (phrase.colors or phrase.extremes or phrase.relation or phrase.size)
    if plain and (phrase.category or phrase.kind):
        return None, phrase.category or phrase.kind
    found = object_names(graph, subject)
    if len(found) == 1:
        return found[0], None
    raise ValueError(f"a trigger cannot watch for {subject!r}: name one object, a kind or "
                     "a category")


def describe_program(trigger: Trigger, calls: list[ast.Call],
                     conditions: list[Condition]) -> str:
    """The describe stage's sentence for a program: its trigger, the conditions it checks
    then (a location under a time trigger), and its action calls."""
    watched_words = next((c.subject for c in conditions
                          if c.kind is ConditionKind.LOCATION and c.subject), None)
    actions: list[Action] = []
    for c in calls:
        assert isinstance(c.func, ast.Attribute)
        op = c.func.attr
        if op not in ACTION_API or op == "done":
            continue
        words = [_words_of(a, watched_words) for a in c.args]
        if op == "stack":
            actions += [Action("pick", words[0]), Action("place", words[1])]
        else:
            actions.append(Action(op, words[0] if words else None))
    looped = any(_literal(a) is None for c in calls if isinstance(c.func, ast.Attribute)
                 and c.func.attr in ACTION_API for a in c.args)
    them = next((f"each {c.prop}" for c in conditions if c.kind is ConditionKind.PROPERTY
                 and c.subject == SLOT), "each object") if looped else None
    subject = trigger.what if isinstance(trigger, ZoneTrigger) else None
    when = describe_trigger(trigger, subject)
    if isinstance(trigger, TimeTrigger):
        checked = [c.text.rstrip(".?! ") for c in conditions
                   if c.kind is ConditionKind.LOCATION]
        if checked:
            when += ", if " + " and ".join(checked)
    return f"{when}, I will {describe_actions(tuple(actions), None, them=them)}."


def _words_of(e: ast.expr, watched_words: str | None) -> str:
    """An argument as the description says it: the words written ("it" for the watched
    object), or "it" for a loop variable."""
    text = _literal(e)
    if text is None or (watched_words is not None and text == watched_words):
        return "it"
    words = text.split()
    while words and words[0].lower() in ("the", "a", "an"):
        words = words[1:]
    return " ".join(words) or text


def write_rules(rules: list[Rule]) -> str:
    """The rules as a MARCER rule file, each function under its `# marcer:` comment."""
    parts = ['"""MARCER rules, written by `marcer rules export --format marcer`."""\n']
    for r in rules:
        header = {"name": r.name, "trigger": r.trigger.to_json(), "repeat": str(r.repeat),
                  "description": r.describe(), "enabled": r.enabled,
                  "utterance": r.utterance}
        parts.append(f"\n{HEADER}{json.dumps(header)}\n{_source(r).rstrip()}\n")
    return "\n".join(parts)


def _source(rule: Rule) -> str:
    """A rule's program; a rule kept as a plain action list gets one written for it."""
    if rule.source:
        return rule.source
    lines = [f"def {rule.name}(self):"]
    for a in rule.actions:
        if a.goal is not None:
            raise ValueError(f"rule {rule.name!r} plans a goal ({a.goal}), which a rule "
                             "program cannot say: export it as YAML")
        args = [repr(a.target)] if a.target is not None else []
        if a.xy is not None:
            args.append(f"xy=[{a.xy[0]!r}, {a.xy[1]!r}]")
        lines.append(f"    self.{a.op}({', '.join(args)})")
    return "\n".join(lines) + "\n"
