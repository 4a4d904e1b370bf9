"""Corrections: a destination taken back inside the sentence ("put the mug on the counter, no
wait, on the tray"), and an object taken back after a command ("actually, the other one")."""

from __future__ import annotations

import re

from marcer.language.intents import GoalIntent
from marcer.planning.goals import Goal, Literal

_TAKE_BACK = r"(?:no wait|wait no|no no|no|sorry|i mean|i meant|or rather|rather|make that)"
_NEW_PLACE = re.compile(rf", {_TAKE_BACK},? (?P<fix>(?:on|in|to|at) .+)$")
_PLACE = re.compile(r" (?:on|in|to|at) ")
_LEAD = re.compile(rf"^(?:{_TAKE_BACK}|not that one|wait),? ")


def new_destination(text: str) -> str:
    """The command with its destination replaced by the one said after "no wait," (or the
    text unchanged)."""
    m = _NEW_PLACE.search(text)
    if m is None:
        return text
    said = text[:m.start()]
    places = list(_PLACE.finditer(said))
    if not places:
        return text
    return f"{said[:places[-1].start()]} {m.group('fix')}"


def other_object_words(text: str) -> str:
    """A follow-up's words without "no," / "I mean" ("no, the blue one" → "the blue one")."""
    while (m := _LEAD.match(text)) is not None:
        text = text[m.end():]
    return text


def with_object(goal: GoalIntent, name: str) -> GoalIntent | None:
    """The same goal for another object: the one the goal moved (its first literal's first
    argument) replaced by `name`; None when that is the object already."""
    old = goal.goal.literals[0].args[0] if goal.goal.literals[0].args else None
    if old is None or old == name:
        return None
    lits = tuple(Literal(lit.predicate, tuple(name if a == old else a for a in lit.args),
                         lit.negated) for lit in goal.goal.literals)
    return GoalIntent(Goal(lits))
