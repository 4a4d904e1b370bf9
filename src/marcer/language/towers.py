"""Towers: "build a tower of red, green and blue", bottom first, with "X at the bottom", "X on
top", "X in the middle", "from the top down"."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from marcer.errors import ErrorCode
from marcer.language.failures import ParseError
from marcer.language.intents import GoalIntent
from marcer.language.patterns import TOWER_NOUN
from marcer.language.phrases import list_items
from marcer.planning.goals import Goal, Literal

if TYPE_CHECKING:
    from marcer.language.parser import CommandParser


def tower_sentence(parser: CommandParser, t: str) -> GoalIntent | None:
    """A whole sentence that builds a tower ("build a tower of red, green and blue")."""
    m = re.match(r"^(?:(?:i )?(?:want|would like|need) |(?:build|make|stack|construct|"
                 r"create|assemble|put together|stack up|pile up) )(?:me |us )?"
                 r"(?:(?:all |the )*(?:two |three |four |five )?(?:blocks |of them |them )?"
                 rf"(?:in|as|to make) )?{TOWER_NOUN}"
                 r"(?: that goes| that looks like| like this| going)?\b(?P<rest>.*)$", t)
    if m is None:
        return None
    rest = re.sub(r"^\s*(?:out of|of|with|from(?! (?:the )?(?:top|bottom))|using|:)\s*", "",
                  m.group("rest").strip(" ,:"))
    return tower(parser, rest)

def tower(parser: CommandParser, listing: str) -> GoalIntent:
    """Objects listed bottom first, with "X at the bottom", "X on top", "in the middle"."""
    text = listing.strip(" ,:")
    text = re.sub(r",? (?:in that order|from the bottom up|from bottom to top|bottom up|"
                  r"in this order)\b", "", text)
    reverse = bool(re.search(r"\bfrom (?:the )?top (?:to (?:the )?bottom|down)\b", text))
    text = re.sub(r"(?:^|,? )from (?:the )?top (?:to (?:the )?bottom|down)\b", "", text)
    slots: dict[str, str] = {}
    parts: list[str] = []
    for part in list_items(re.split(r",|\band\b|\bthen\b|\bwith\b|\bon top of that\b", text)):
        p = re.sub(r"^(?:the |then |and )", "", part)
        # In a list said bottom first, "first" and "on that" only say the order.
        p = re.sub(r" (?:first|to start|at first|on (?:top of )?(?:that|it)|above (?:that|it)|"
                   r"next)$", "", p)
        if not p or p == "the":
            continue
        m = re.fullmatch(r"(?P<x>.+?) (?P<role>(?:at|on|as) the (?:very )?(?:bottom|base)|"
                         r"on top|(?:at|as) the (?:very )?top|in the middle)", p)
        if m is None:
            parts.append(p)
            continue
        role = m.group("role")
        slots["top" if "top" in role else "middle" if "middle" in role else "bottom"] = \
            m.group("x")
    kind = None
    names: list[str] = []
    fixed = {k: parser.one(v, inherit="block") for k, v in slots.items()}
    for p in parts:
        if re.fullmatch(r"(?:all |the )*(?:four |three |two )?(?:blocks|of them)", p):
            continue
        name = parser.one(p, inherit=kind or "block")
        kind = parser.g.object(name).kind
        if name not in fixed.values():
            names.append(name)
    names = [fixed[k] for k in ("bottom",) if k in fixed] + names + \
        [fixed[k] for k in ("middle", "top") if k in fixed]
    if reverse:
        names.reverse()
    if len(names) < 2:
        raise ParseError(ErrorCode.NOT_UNDERSTOOD, listing)
    if len(set(names)) < len(names):
        raise ParseError(ErrorCode.SAME_OBJECT, names[0])
    lits = [Literal("on", (top, below)) for below, top in zip(names, names[1:], strict=False)]
    return GoalIntent(Goal(tuple(lits)))
