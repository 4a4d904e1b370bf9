"""Small readings of phrase text the parser shares: source phrases ("from the tray"), heads,
plurals."""

from __future__ import annotations

import re

from marcer.language.reference import Resolver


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
