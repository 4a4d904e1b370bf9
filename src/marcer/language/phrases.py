"""Small readings of phrase text the parser shares: source phrases ("from the tray"), heads,
plurals, the items of a list."""

from __future__ import annotations

import re

from marcer.language.lexicon import COLORS, KIND_WORDS, SIZE_WORDS
from marcer.language.reference import Resolver

_STARTS_ITEM = {"the", "a", "an", "my", "your"} | COLORS | set(SIZE_WORDS)
"""Words that begin another noun phrase when they follow a head noun ("that" would rather
begin a relative clause)."""


def split_source(rest: str) -> tuple[str, str] | None:
    """ "A off B" / "A from B" → (A, B)."""
    m = re.match(r"^(?P<a>.+?) (?:off of|off|from|out of|away from)(?: the top of)? (?P<b>.+)$",
                 rest)
    return None if m is None else (m.group("a"), m.group("b"))


def source_as_relation(text: str, resolver: Resolver, keep_destination: bool = False) -> str:
    """ "the block from the yellow one to the table" → "the block on the yellow one to ...":
    a source phrase identifies the object, as a support relation."""
    m = re.match(r"^(?P<a>.+?) (?:from|off of|off|out of) (?P<b>.+?)(?: and)?(?P<dest> (?:on|in|"
                 r"to|at) .+)?$", text)
    if m is None or (keep_destination and not m.group("dest")):
        return text
    b = m.group("b")
    if b in ("me", "you", "us", "the robot", "yourself", "here", "there"):
        return text
    places = resolver.places(b)
    rel = "in" if places and (places[0] in resolver.graph.zones) else "on"
    return f"{m.group('a')} {rel} {b}{m.group('dest') or ''}"


def with_relation(what: str, rel: str, other: str) -> str:
    if what in ("it", "that", "this", "them"):
        return what
    return f"{what} {rel} {other}"


def has_relation(clause: str) -> bool:
    return re.search(r"\s(on|in|to)\s", f" {clause} ") is not None


def head(text: str) -> str:
    words = [w for w in text.split() if w not in ("the", "a", "an", "this", "that", "my")]
    return " ".join(words) or "place"


def plain(text: str) -> str:
    words = [w for w in text.lower().split() if w not in ("the", "a", "an", "all", "every",
                                                           "each", "both", "of")]
    return " ".join(words) or "object"


def plural(text: str) -> bool:
    words = text.lower().split()
    return any(w in ("all", "every", "both", "each", "everything", "anything") for w in words) \
        or any(w.endswith("s") and w[:-1] in ("block", "box", "cup", "bottle", "sponge",
                                              "cylinder", "object", "thing", "item", "can",
                                              "one", "brick", "cube", "mug", "snack")
               for w in words) or any(w.endswith("es") and w[:-2] in ("box",) for w in words)


def several(text: str) -> bool:
    """Whether the words name more than one object ("the mug and the bowl", "both fruits"),
    not any one of them ("anything next to the box")."""
    return len(listed(text)) > 1 or plural(text) and \
        re.search(r"\b(?:anything|something)\b", text) is None


def listed(text: str) -> list[str]:
    """The objects a list names ("the red, the green and the blue block"), one text each."""
    return list_items(re.split(r",? and |, ", text))


def list_items(parts: list[str]) -> list[str]:
    """The items of a list already cut at its "and"s and commas, each cut again where a
    reference runs into the next ("the red block the green block and the blue block", "red
    green and blue"): a transcript of a spoken list has no commas. Only a list is cut: with
    no "and", "bottle the fruit" is not two things. An object has one colour, so two colours
    in a row are two items."""
    parts = [p.strip() for p in parts if p.strip()]
    return [q for p in parts for q in _run_on(p)] if len(parts) > 1 else parts


def _run_on(part: str) -> list[str]:
    words = part.split()
    items: list[list[str]] = [[]]
    for i, w in enumerate(words):
        prev = words[i - 1] if i else ""
        if prev in KIND_WORDS and w in _STARTS_ITEM or prev in COLORS and w in COLORS:
            items.append([])
        items[-1].append(w)
    return [" ".join(x) for x in items if x]
