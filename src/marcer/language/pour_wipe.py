"""Pour and wipe: the clause frames whose action uses what the hand holds (a container, a
sponge), read from the command parser's verb frames."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from marcer.actions import HOLDING_CONTAINER, HOLDING_SPONGE, Action
from marcer.errors import ErrorCode
from marcer.language.failures import ParseError
from marcer.language.intents import ActionsIntent
from marcer.language.patterns import FILL, POUR, POUR_OBJECT
from marcer.language.reference import ReferenceError_, parse_phrase
from marcer.scene.spec import CONTAINER_KINDS

if TYPE_CHECKING:
    from marcer.language.parser import CommandParser


def pour(parser: CommandParser, rest: str, fill: bool) -> ActionsIntent:
    """ "pour the water into the glass", "fill the mug from the juice box": pick the source,
    pour, put it back where it stood."""
    if fill:
        m = FILL.match(rest)
        src_text, dst = (m.group("src") or "" if m else ""), (m.group("dst") if m else rest)
    else:
        mo = POUR_OBJECT.match(rest)
        m = None if mo is not None and _names_object(parser, re.sub(
            r"^(?:some of |some |a little of |a bit of )", "", mo.group("src"))) \
            else POUR.match(rest)
        if m is not None:
            src_text, dst = (m.group("src") or m.group("src2") or ""), m.group("dst")
            if not src_text and parser.r.places(dst) == [] and not _names_object(parser, dst):
                m = None
        if m is None:
            m = POUR_OBJECT.match(rest)
            if m is None:
                raise ParseError(ErrorCode.NOT_UNDERSTOOD, rest)
            src_text, dst = m.group("src"), m.group("dst")
            src_text = re.sub(r"^(?:some of |some |a little of |a bit of )", "", src_text)
    src_text = re.sub(r"^(?:the )?(?:water|liquid|juice|milk) (?:from|in|out of) ", "",
                      src_text.strip())
    target = parser.one(dst, kinds=CONTAINER_KINDS)  # first: "pour the juice into it"
    source = parser.held_for(src_text, HOLDING_CONTAINER) if src_text else _liquid(parser)
    if source == target:
        raise ParseError(ErrorCode.SAME_OBJECT, source)
    home = parser.g.support_of(source) or parser.main_table()
    return ActionsIntent((Action("pick", source), Action("pour", target),
                          Action("place", home)))


def _names_object(parser: CommandParser, text: str) -> bool:
    """Whether the words name an object (asked without changing what "it" means)."""
    try:
        return bool(parser.r.candidates(parse_phrase(text, parser.g)))
    except ReferenceError_:
        return False


def _liquid(parser: CommandParser) -> str:
    full = [o.name for o in parser.g.spec.objects if o.contains and o.name in parser.g.objects()]
    if len(full) != 1:
        raise ParseError(ErrorCode.AMBIGUOUS_REFERENCE if full else ErrorCode.UNKNOWN_OBJECT,
                         "container", full)
    return full[0]


def wipe(parser: CommandParser, surface_text: str, tool_text: str | None) -> ActionsIntent:
    """Wipe a surface with the sponge (or the tool named), picking it first if need be."""
    surface_text = re.sub(r" (?:down|off|up|clean)$", "", surface_text.strip())
    if tool_text and tool_text.strip() in ("it", "that"):
        tool_text = None
    surface = parser.place(surface_text)
    if surface is None:
        raise ParseError(ErrorCode.UNKNOWN_PLACE, surface_text)
    tool = parser.held_for(tool_text or "the sponge", HOLDING_SPONGE)
    actions = [] if parser.g.held() == tool else [Action("pick", tool)]
    return ActionsIntent((*actions, Action("wipe", surface)))
