"""Questions about the scene and the rules, read from a normalised utterance."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from marcer.language.intents import QueryIntent

if TYPE_CHECKING:
    from marcer.language.parser import CommandParser

_TAIL = r"(?: (?:right now|now|at the moment|currently|at present|anymore|for me))?$"
_HOLD = re.compile(r"^(?:what|which object|what object|what thing|which thing) (?:are you|"
                   r"do you have|have you got|is in your|is in the|are you currently|"
                   r"do you|did you)\b.*\b(?:holding|carrying|hand|gripper|got|hold|grab|"
                   r"grabbed|pick up|picked up)\b" + _TAIL + r"|^(?:are you holding|do you "
                   r"have|have you got|are you carrying) (?:anything|something)(?: in your "
                   r"(?:hand|gripper))?" + _TAIL + r"|^what have you got" + _TAIL)
_SEE = re.compile(r"^(?:tell me |say )?(?:what|which) (?:objects |things |items )?(?:do you see|"
                  r"can you see|you see|you can see|are there|is there|do you have in front of "
                  r"you|is around|is on the table|objects are there|things are there)" + _TAIL +
                  r"|^(?:describe|list|name) (?:the scene|what you see|the objects|everything|"
                  r"all the objects|the things)" + _TAIL)
_RULES = re.compile(r"^(?:which|what) rules (?:are|do i have|have i|are there|exist|did i)\b"
                    r"|^(?:list|show|read|tell|give)(?: me)?(?: out)?(?: all)?(?: of)?"
                    r"(?: my| the)? rules\b|^what are (?:my|the|all my|all the) rules\b"
                    r"|^(?:do i have|have i got|are there) any rules\b|^how many rules\b"
                    r"|^what rules\b|^rules$|^my rules$")
_ON = re.compile(r"^(?:tell me |say )?(?:what|which objects|what objects|what things|what items|"
                 r"which things|is there anything|is anything|anything) (?:is |are |do you see "
                 r"|can you see |have you got |is there |are there )?(?:there |currently |still |"
                 r"left |lying |sitting |standing |sat )?(?:on|in|inside) (?P<p>.+?)" + _TAIL)
_ON_HAS = re.compile(r"^what (?:does|do) (?P<p>.+?) have (?:on|in) (?:it|them)" + _TAIL)
_WHERE = re.compile(r"^(?:tell me |can you tell me |do you know |show me )?where (?:exactly )?"
                    r"(?:is|are|did you put|did i put|can i find|have you put|has|have|did|"
                    r"would i find|do i find)?\s*(?P<a>.+?)(?: (?:is|are|gone|go|went|go to|"
                    r"end up|ended up|now|at|put|kept|placed))*" + _TAIL)


def parse_query(t: str, parser: CommandParser) -> QueryIntent | None:
    """The question an utterance asks, or None if it is not a question."""
    if _HOLD.match(t):
        return QueryIntent("holding")
    if _RULES.match(t):
        return QueryIntent("rules")
    m = _ON.match(t) or _ON_HAS.match(t)
    if m is not None:
        words = m.group("p")
        place = parser.place(words)
        return QueryIntent("on", place if place is not None else parser.one(words))
    if _SEE.match(t):
        return QueryIntent("see")
    m = _WHERE.match(t)
    if m is not None and t.startswith(("where", "tell me where", "can you tell me where",
                                       "do you know where", "show me where")):
        return QueryIntent("where", parser.one(m.group("a")))
    return None
