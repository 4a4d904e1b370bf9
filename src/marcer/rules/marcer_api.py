"""MARCER's rule API: `check_condition(text, type=..., function=...)` and its argument forms.

MARCER's programs state conditions as short sentences: "cup is in zone 2" (type
`location` / `zone`), f"{object} is snack" (type `property` / `category`), "the time is 9 am"
(type `time`), and "cup has been in zone 2 for 10 seconds" (a location that must last: the
`zone_time` class). `parse_condition` reads such a sentence into a `Condition` (no scene
needed, so the sandbox can check a literal at validation); `holds` evaluates it against the
scene graph with the same noun-phrase and place resolution the parser uses
(`marcer.language.reference`), and `object_names` / `place_name` resolve MARCER's argument
forms ("cup", "the table on the right", "top shelf") for the rule interpreter.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING

from marcer.errors import ErrorCode
from marcer.language.lexicon import ANYTHING, DETERMINERS, normalize
from marcer.language.reference import Resolver, parse_phrase
from marcer.language.timeexpr import parse_clock, parse_duration

if TYPE_CHECKING:
    from marcer.scene.graph import SceneGraph


class ConditionKind(StrEnum):
    """What a condition is about."""

    LOCATION = "location"
    """An object is in / on a place (for a while, when it says so)."""
    PROPERTY = "property"
    """An object has a category, kind or colour."""
    TIME = "time"
    """The time of day is a given one."""


CONDITION_KINDS: dict[str, ConditionKind] = {
    "location": ConditionKind.LOCATION, "zone": ConditionKind.LOCATION,
    "place": ConditionKind.LOCATION, "zone_time": ConditionKind.LOCATION,
    "property": ConditionKind.PROPERTY,
    "category": ConditionKind.PROPERTY, "time": ConditionKind.TIME,
}
"""The words MARCER programs pass as `type=`, and what each means."""
CHECK_CONDITION_KEYWORDS = frozenset({"type", "function"})
"""MARCER's keywords: the condition's kind, and the name of the rule function asking."""
SLOT = "\x00"
"""Stands for an f-string's formatted value while the text is read without running it."""

_VERB = (r"(?:is|are|was|has been|have been|stays|stay|remains|remain|sits|stands|lies)"
         r"(?: still| now)?(?: (?:placed|put|located|sitting|lying|standing|kept|left|"
         r"resting|sat))?")
_PREP = r"(?:in|on|inside|at|on top of|within|in the middle of)"
_FOR = r"(?: for (?:more than |over |at least |longer than )?(?P<d>.+?))?"
_LOCATION = re.compile(rf"^(?P<s>.+?) (?:{_VERB} )?{_PREP} (?P<p>.+?){_FOR}$")
_THERE = re.compile(rf"^there {_VERB} (?P<s>.+?) {_PREP} (?P<p>.+?){_FOR}$")
# "zone 1 contains the cheezit", "zone 2 has a cup in it": the place first, when it is
# named by a place noun (so "the sponge has been in ..." stays an object first).
_PLACE_FIRST = re.compile(r"^(?P<p>(?:the )?(?:\S+ )*?(?:zone|table|shelf|area|tray|counter|"
                          r"board)(?: \S+| on the (?:left|right))?) "
                          r"(?:contains|holds|has(?! been)) (?P<s>.+?)"
                          rf"(?: (?:in|on) it)?{_FOR}$")
_PROPERTY = re.compile(r"^(?P<s>.+?) (?:(?:is|are)(?: one of the| one of| a| an)?"
                       r"(?: (?:in|of) (?:the )?(?:category|kind|type|group)(?: of)?|"
                       r" (?:kind|type|sort) of)?|belongs? to(?: the)?(?: category)?) "
                       r"(?P<p>.+)$")
_TIME = re.compile(r"^(?:the )?(?:current )?(?:time|clock)(?: of day)?(?: now)?"
                   r"(?: is| says| reads)?(?: now)?(?: at)? (?P<t>.+)$|^it is (?:now )?(?P<t2>.+)$")
_EXPECTED = {
    ConditionKind.LOCATION: "'<object> is in <place>' (or '... for <duration>')",
    ConditionKind.PROPERTY: "'<object> is <category, kind or colour>'",
    ConditionKind.TIME: "'the time is <clock time>' ('the time is 9 am')",
}


class ConditionError(ValueError):
    """A condition sentence that does not read as its kind (a reason, no line)."""


@dataclass(frozen=True)
class Condition:
    """One condition read from its sentence; words are resolved against a scene later."""

    kind: ConditionKind
    text: str
    subject: str | None = None
    """The object words ("cup", "the red block", SLOT for a loop variable); None: anything."""
    place: str | None = None
    """LOCATION: the place words ("zone 2", "table on the right")."""
    seconds: float | None = None
    """LOCATION: how long it must have been there ("for 10 seconds"); None: just now."""
    prop: str | None = None
    """PROPERTY: the category, kind or colour words ("snack")."""
    at: str | None = None
    """TIME: the time of day, "HH:MM"."""


def _clean(text: str) -> str:
    t = normalize(text.replace(SLOT, " slotvalue "))
    t = re.sub(r"[?.!,]+", " ", t)
    return " ".join(t.split()).replace("slotvalue", SLOT)


def _words(text: str) -> str | None:
    """Object or place words without leading determiners; None for "anything"."""
    words = text.split()
    while words and words[0] in DETERMINERS | {"any", "some", "every", "each"}:
        words = words[1:]
    joined = " ".join(words)
    if not joined or joined in ANYTHING or text in ANYTHING or joined in (
            "object", "thing", "item"):
        return None
    return joined


def kind_of(word: str) -> ConditionKind:
    """The kind a `type=` word names; ConditionError naming the known ones otherwise."""
    kind = CONDITION_KINDS.get(word.strip().lower())
    if kind is None:
        raise ConditionError(f"check_condition type {word!r} is not one of "
                             f"{', '.join(CONDITION_KINDS)}")
    return kind


def parse_condition(text: str, kind: ConditionKind | None = None) -> Condition:
    """Read a condition sentence; with no kind, try time, then location, then property."""
    t = _clean(text)
    if not t:
        raise ConditionError("check_condition needs a condition sentence")
    if re.search(r"\b(?:not|no|never|isn't|aren't)\b", t):
        raise ConditionError(f"condition {text!r} says 'not': write not self.check_condition"
                             "(...) with the positive sentence")
    order = [kind] if kind is not None else list(ConditionKind)
    order.sort(key=[ConditionKind.TIME, ConditionKind.LOCATION, ConditionKind.PROPERTY].index)
    for k in order:
        cond = _READERS[k](t, text)
        if cond is not None:
            return cond
    want = _EXPECTED[kind] if kind is not None else " or ".join(_EXPECTED.values())
    raise ConditionError(f"cannot read condition {text!r}: expected {want}")


def _time(t: str, text: str) -> Condition | None:
    m = _TIME.match(t)
    said = (m.group("t") or m.group("t2") or "") if m is not None else t.removeprefix("at ")
    at = parse_clock(said)
    return Condition(ConditionKind.TIME, text, at=at) if at is not None else None


def _location(t: str, text: str) -> Condition | None:
    m = _THERE.match(t) or _PLACE_FIRST.match(t) or _LOCATION.match(t)
    if m is None:
        return None
    place = _words(m.group("p"))
    if place is None:
        return None
    seconds = None
    if m.group("d"):
        seconds = parse_duration(m.group("d"))
        if seconds is None:
            return None
    return Condition(ConditionKind.LOCATION, text, subject=_words(m.group("s")), place=place,
                     seconds=seconds)


def _property(t: str, text: str) -> Condition | None:
    t = re.sub(r" (?:is|are) in (?:the )?(\S+) (?:category|group)$", r" is \1", t)
    m = _PROPERTY.match(t)
    if m is None or re.match(rf"{_PREP} ", m.group("p")):
        return None
    prop = _words(m.group("p"))
    subject = _words(m.group("s"))
    if prop is None or subject is None:
        return None
    return Condition(ConditionKind.PROPERTY, text, subject=subject, prop=prop)


_READERS = {ConditionKind.TIME: _time, ConditionKind.LOCATION: _location,
            ConditionKind.PROPERTY: _property}


class NameError_(ValueError):
    """Words that name nothing in the scene, or more than one thing where one is meant."""

    def __init__(self, code: ErrorCode, what: str, candidates: list[str] | None = None):
        super().__init__(f"{code.value}: {what}")
        self.code, self.what, self.candidates = code, what, candidates or []


def place_name(graph: SceneGraph, words: str) -> str | None:
    """The surface, board, shelf, area, zone or object MARCER's place words name, or None."""
    text = _words(_clean(words)) or ""
    hit = graph.resolve(text) or graph.resolve(words)
    if hit is not None:
        return hit
    resolver = Resolver(graph)
    exact = resolver.place(text)
    if exact is not None:
        return exact
    found = resolver.places(text)
    return found[0] if len(found) == 1 else None


def object_names(graph: SceneGraph, words: str | None) -> list[str]:
    """Every object the words could mean: a name or alias, a kind, a category, a phrase."""
    if words is None:
        return list(graph.objects())
    hit = graph.resolve(words)
    if hit is not None and hit in graph.objects():
        return [hit]
    phrase = parse_phrase(words, graph)
    return sorted(Resolver(graph).candidates(phrase))


def one_object(graph: SceneGraph, words: str) -> str:
    """The single object the words mean; NameError_ when none or several."""
    found = object_names(graph, _words(_clean(words)) or words)
    if not found:
        raise NameError_(ErrorCode.UNKNOWN_OBJECT, words)
    if len(found) > 1:
        raise NameError_(ErrorCode.AMBIGUOUS_REFERENCE, words, found)
    return found[0]


def resolve_words(graph: SceneGraph, words: str, object_only: bool) -> str | None:
    """A scene name for MARCER's argument forms: a name or alias, then place words ("the
    table on the right") unless only an object fits, then a noun phrase ("cup"); None when
    nothing fits, NameError_ (AMBIGUOUS_REFERENCE) when several objects do."""
    node = graph.resolve(words)
    if node is not None:
        return node
    if not object_only:
        node = place_name(graph, words)
        if node is not None:
            return node
    try:
        return one_object(graph, words)
    except NameError_ as exc:
        if exc.code is ErrorCode.AMBIGUOUS_REFERENCE:
            raise
        return None


def has_property(graph: SceneGraph, name: str, prop: str) -> bool:
    """The object is what the words say: a category ("snack"), a kind ("cup") or a colour."""
    b = graph.object(name)
    p = prop.lower()
    if p in b.categories or p == b.kind or p == b.color or p.rstrip("s") == b.kind:
        return True
    return name in Resolver(graph).candidates(parse_phrase(prop, graph))
