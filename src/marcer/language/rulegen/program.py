"""Stage (b) of rule generation: the rule program, MARCER-style Python source for the sandbox.

The actions come from the command parser (the same words as an immediate command), with
"it" bound to the trigger's object; the program guards them with the trigger's condition
or loops over what is in the trigger's place, keeping the manipulation constraints (pick
before place, a container put back after pouring).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from marcer.actions import Action
from marcer.errors import ErrorCode
from marcer.language.failures import ParseError
from marcer.language.intents import ActionsIntent, GoalIntent
from marcer.language.parser import CommandParser
from marcer.language.reference import Resolver
from marcer.planning.goals import Goal
from marcer.rules.model import Trigger, ZoneTimeTrigger, ZoneTrigger
from marcer.scene.graph import SceneGraph

LOOP_VAR = "obj"


_MOVE_ALL = re.compile(r"^(?:put|move|bring|take|stack|carry|clear out|clear|shift|get|"
                       r"transfer|set|grab|pick up|collect|fetch) "
                       r"(?P<what>anything|everything|something|whatever|"
                       r"all(?: of)?(?: the)?(?: [a-z]+)?|any [a-z]+|every [a-z]+|the [a-z]+s)"
                       r"(?: that is| that's| which is| is| are| that are|)? (?:in|on|from|off) "
                       r"(?P<src>.+?)(?:,? and (?:then )?(?:put|place|move|set|bring|stack|drop|"
                       r"shift|leave) (?:it|them)(?: all)?)? (?:on|in|to) (?P<dst>.+)$")


@dataclass(frozen=True)
class LoopSource:
    """The actions apply to whatever is in a place when the rule fires."""

    place: str
    category: str | None


@dataclass(frozen=True)
class ProgramDraft:
    """A rule program: its name, source, and the actions it takes for its subject."""

    name: str
    source: str
    actions: tuple[Action, ...]
    per_object: bool
    """True when the actions apply to each object the trigger matches (a loop)."""
    loop: LoopSource | None = None


def loop_source(text: str, graph: SceneGraph, resolver: Resolver
                ) -> tuple[LoopSource, str] | None:
    """ "put anything in the dish area on the bottom shelf" → (dish area, "put it on ...")."""
    m = _MOVE_ALL.match(text)
    if not m:
        return None
    src = resolver.place(m.group("src"))
    if src is None:
        return None
    words = [w for w in m.group("what").split() if w not in ("all", "of", "the", "any", "every")]
    category = None
    if words and words[0] not in ("anything", "everything", "something", "whatever",
                                  "objects", "things"):
        category = words[0].removesuffix("s") if words[0].endswith("s") else words[0]
    return LoopSource(src, category), f"put it on {m.group('dst')}"


def parse_actions(text: str, graph: SceneGraph, resolver: Resolver,
                  subject: str | None) -> tuple[list[Action], str | None]:
    """The actions the words ask for; the stand-in object used for "it", if any."""
    stand_in = subject
    if stand_in is None:
        free = [n for n in graph.objects() if n not in text]
        stand_in = free[0] if free else None
    if stand_in is not None:
        resolver.remember(stand_in)
    intent = CommandParser(resolver).parse(text)
    if isinstance(intent, ActionsIntent):
        actions = [a for step in intent.actions for a in (
            _moves(step.goal) if step.op == "achieve" and step.goal is not None else [step])]
        return actions, stand_in
    if not isinstance(intent, GoalIntent):
        raise ParseError(ErrorCode.NOT_UNDERSTOOD, text)
    return _moves(intent.goal), stand_in


def _moves(goal: Goal) -> list[Action]:
    """A placement goal as the rule program's pick / place calls."""
    actions: list[Action] = []
    for lit in goal.literals:
        if lit.negated or lit.predicate not in ("on", "in", "holding"):
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, f"a rule that makes {lit} true")
        actions.append(Action("pick", lit.args[0]))
        if lit.predicate != "holding":
            actions.append(Action("place", lit.args[1]))
    return actions


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_") or "rule"


def rule_name(trigger: Trigger, actions: list[Action], subject: str | None) -> str:
    """A function name like `cheezit_to_top_shelf` or `dish_area_to_bottom_shelf`."""
    moved = next((a.target for a in actions if a.op == "pick"), None)
    dest = next((a.target for a in reversed(actions) if a.op == "place"), None)
    if isinstance(trigger, ZoneTrigger) and subject is None:
        moved = trigger.where
    if moved and dest:
        return _slug(f"{moved}_to_{dest}")
    return _slug("_".join(a.op if not a.target else f"{a.op}_{a.target}" for a in actions[:2]))


def _call(action: Action, stand_in: str | None, per_object: bool) -> str:
    target = action.target
    if target is None:
        return f"self.{action.op}()"
    if per_object and target == stand_in:
        return f"self.{action.op}({LOOP_VAR})"
    return f"self.{action.op}({target!r})"


def build_program(trigger: Trigger, actions: list[Action], stand_in: str | None,
                  subject: str | None, loop: LoopSource | None = None) -> ProgramDraft:
    """The rule's Python source: guard or loop, then the calls, then done()."""
    uses_it = any(a.target == stand_in for a in actions)
    if loop is None and isinstance(trigger, ZoneTrigger) and subject is None and uses_it:
        loop = LoopSource(trigger.where, trigger.category)
    per_object = loop is not None and uses_it
    name = rule_name(trigger, actions, subject if loop is None else None)
    if loop is not None and not isinstance(trigger, ZoneTrigger):
        dest = next((a.target for a in reversed(actions) if a.op == "place"), "")
        name = _slug(f"{loop.place}_to_{dest}")
    lines = [f"def {name}(self):"]
    indent = "    "
    if per_object and loop is not None:
        lines.append(f"{indent}for {LOOP_VAR} in self.objects_in({loop.place!r}):")
        indent += "    "
        if loop.category:
            lines.append(f"{indent}if self.is_category({LOOP_VAR}, {loop.category!r}):")
            indent += "    "
    elif isinstance(trigger, ZoneTrigger | ZoneTimeTrigger):
        what = subject or "anything"
        lines.append(f"{indent}if self.check_condition({what!r}, {trigger.where!r}):")
        indent += "    "
    lines += [indent + _call(a, stand_in, per_object) for a in actions]
    lines.append("    self.done()")
    shown = tuple(a if not (per_object and a.target == stand_in) else Action(a.op, "it")
                  for a in actions)
    return ProgramDraft(name, "\n".join(lines) + "\n", shown, per_object,
                        loop if per_object else None)
