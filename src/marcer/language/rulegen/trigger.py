"""Stage (a) of rule generation, grammar backend: which of MARCER's four trigger classes.

Splits an utterance into its trigger (none / time / zone / zone_time, with parameters) and
the action words that follow, e.g. "when the cheezit is in zone 1, move it to the top
shelf" → ZoneTrigger(where="zone 1", what="cheezit") + "move it to the top shelf".
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from marcer.language.lexicon import number
from marcer.language.reference import Resolver, parse_phrase
from marcer.rules.model import NoTrigger, TimeTrigger, Trigger, ZoneTimeTrigger, ZoneTrigger
from marcer.scene.graph import SceneGraph

UNITS = {"second": 1, "sec": 1, "minute": 60, "min": 60, "hour": 3600, "day": 86400}
_UNIT = r"(?P<unit>seconds?|secs?|minutes?|mins?|hours?|days?)"
_AMOUNT = r"(?P<n>(?:\d+(?:\.\d+)?|[a-z]+(?: [a-z]+)?(?: and a half)?|half an?|an?))"
_DURATION = re.compile(rf"^(?:{_AMOUNT} )?{_UNIT}$|^(?P<half>half an? (?:minute|hour))$")
_WHEN = r"(?:when|whenever|if|once|each time|every time|as soon as)"
_ZONE_TIME = re.compile(rf"^{_WHEN} (?P<what>.+?) (?:has|have) (?:been|stayed|sat|stood) "
                        rf"(?:in|on|at) (?P<rest>.+)$")
_ZONE_TIME_FOR = re.compile(r"^(?P<where>.+?) for (?P<dur>(?:more than |over |at least )?"
                            r"[a-z0-9. ]+?(?:seconds?|secs?|minutes?|mins?|hours?))(?:,| then|)"
                            r" (?P<act>.+)$")
_ZONE = re.compile(rf"^{_WHEN} (?:i put |you see |someone puts |somebody puts |there is |"
                   rf"there's |you find |i place |i leave )?(?P<what>.+?) (?:is |are |gets |"
                   rf"goes |lands |appears |enters |shows up )?(?:put |placed |left |moved )?"
                   rf"(?:in|on|at|into) (?P<rest>.+)$")
_AFTER = re.compile(rf"^(?:in|after|wait) {_AMOUNT} {_UNIT}(?: from now)?(?:,| then|)"
                    rf" (?P<act>.+)$")
_AFTER_END = re.compile(rf"^(?P<act>.+?) (?:in|after) {_AMOUNT} {_UNIT}(?: from now)?$")
_EVERY = re.compile(rf"^every (?:(?P<n>\d+(?:\.\d+)?|[a-z]+(?: [a-z]+)?) )?{_UNIT}(?:,| then|)"
                    rf" (?P<act>.+)$")
_EVERY_END = re.compile(rf"^(?P<act>.+?) every (?:(?P<n>\d+(?:\.\d+)?|[a-z]+) )?{_UNIT}$")
_DAY_WORDS = r"(?:monday|tuesday|wednesday|thursday|friday|saturday|sunday|weekday|weekend)s?"
_DAYS = rf"(?P<days>{_DAY_WORDS})"
_AT = re.compile(rf"^(?:(?:every|each|on) (?:{_DAYS}|day|morning|evening) |daily )?at "
                 rf"(?P<time>[0-9:.]+(?: (?:am|pm|o'clock))?|noon|midnight)(?: (?:every|each) "
                 rf"(?:day|{_DAY_WORDS}))?(?:,| then|)? (?P<act>.+)$")
_AT_END = re.compile(rf"^(?P<act>.+?) (?:(?:every|each|on) (?:{_DAYS}|day|morning) |daily )?at "
                     rf"(?P<time>[0-9:.]+(?: (?:am|pm|o'clock))?|noon|midnight)"
                     rf"(?: (?:every|each) (?:day|{_DAY_WORDS})| daily)?$")
_NOW = re.compile(r"^(?:right now|now|immediately|once now|just once)(?:,|) (?P<act>.+)$")
_WEEKDAYS = {"monday": (0,), "tuesday": (1,), "wednesday": (2,), "thursday": (3,),
             "friday": (4,), "saturday": (5,), "sunday": (6,), "weekday": (0, 1, 2, 3, 4),
             "weekend": (5, 6)}
_ANY_WORDS = frozenset({"something", "anything", "an object", "any object", "a thing",
                        "anything at all", "stuff", "things", "objects", "it"})


@dataclass(frozen=True)
class TriggerParse:
    """The trigger and the words of the actions."""

    trigger: Trigger
    action_text: str
    subject: str | None = None
    """The object the trigger is about, for "it" in the actions."""


def seconds_of(text: str) -> float | None:
    """ "15 seconds", "five minutes", "half a minute", "an hour" → seconds."""
    t = re.sub(r"^(?:more than|over|at least|about|around) ", "", text.strip())
    m = _DURATION.match(t)
    if not m:
        return None
    if m.group("half"):
        return 30.0 if "minute" in m.group("half") else 1800.0
    unit = (m.group("unit") or "").rstrip("s") or "second"
    unit = {"sec": "second", "min": "minute"}.get(unit, unit)
    amount_text = m.group("n") or "one"
    half = amount_text.endswith(" and a half")
    amount = number(amount_text.removesuffix(" and a half"))
    if amount is None:
        return None
    return (amount + (0.5 if half else 0.0)) * UNITS[unit]


def clock_time(text: str) -> str | None:
    """ "9 am", "9:30 pm", "noon", "21:15" → "HH:MM"."""
    t = text.strip().replace(".", ":")
    if t == "noon":
        return "12:00"
    if t == "midnight":
        return "00:00"
    m = re.fullmatch(r"(\d{1,2})(?::(\d{2}))?(?: ?(am|pm|o'clock))?", t)
    if not m:
        return None
    hour, minute = int(m.group(1)), int(m.group(2) or 0)
    if m.group(3) == "pm" and hour < 12:
        hour += 12
    if m.group(3) == "am" and hour == 12:
        hour = 0
    if hour > 23 or minute > 59:
        return None
    return f"{hour:02d}:{minute:02d}"


class TriggerClassifier:
    """Recognises the trigger of a rule utterance over a scene's places."""

    def __init__(self, graph: SceneGraph, resolver: Resolver):
        self.graph, self.resolver = graph, resolver

    def classify(self, text: str) -> TriggerParse | None:
        """The trigger and action words, or None when the utterance is not a rule."""
        for method in (self._zone_time, self._zone, self._time):
            found = method(text)
            if found is not None:
                return found
        m = _NOW.match(text)
        return TriggerParse(NoTrigger(), m.group("act")) if m else None

    def _time(self, text: str) -> TriggerParse | None:
        for rx in (_AFTER, _AFTER_END):
            m = rx.match(text)
            if m and (s := seconds_of(f"{m.group('n')} {m.group('unit')}")) is not None:
                return TriggerParse(TimeTrigger(after_s=s), m.group("act"))
        for rx in (_AT, _AT_END):  # before "every": "every day at 9 am" is a time of day
            m = rx.match(text)
            if m and (at := clock_time(m.group("time"))) is not None:
                days = _WEEKDAYS.get((m.group("days") or "").rstrip("s"), ())
                return TriggerParse(TimeTrigger(at=at, weekdays=days), m.group("act"))
        for rx in (_EVERY, _EVERY_END):
            m = rx.match(text)
            if m and (s := seconds_of(f"{m.group('n') or 'one'} {m.group('unit')}")):
                return TriggerParse(TimeTrigger(every_s=s), m.group("act"))
        return None

    def _zone_time(self, text: str) -> TriggerParse | None:
        m = _ZONE_TIME.match(text)
        if not m:
            return None
        tail = _ZONE_TIME_FOR.match(m.group("rest"))
        if not tail:
            return None
        where = self.resolver.place(tail.group("where"))
        seconds = seconds_of(tail.group("dur"))
        if where is None or seconds is None:
            return None
        what, category = self._subject(m.group("what"))
        return TriggerParse(ZoneTimeTrigger(where=where, what=what, category=category,
                                            seconds=seconds), tail.group("act"), what)

    def _zone(self, text: str) -> TriggerParse | None:
        m = _ZONE.match(text)
        if not m:
            return None
        where, act = self._place_prefix(m.group("rest"))
        if where is None or not act:
            return None
        what, category = self._subject(m.group("what"))
        return TriggerParse(ZoneTrigger(where=where, what=what, category=category), act, what)

    def _place_prefix(self, rest: str) -> tuple[str | None, str]:
        """The longest leading words that name a place, and the words after them."""
        words = rest.replace(",", " , ").split()
        for k in range(len(words), 0, -1):
            place = self.resolver.place(" ".join(words[:k]))
            if place is not None:
                act = " ".join(words[k:]).lstrip(", ").removeprefix("then ").strip()
                return place, act
        return None, ""

    def _subject(self, words: str) -> tuple[str | None, str | None]:
        """(object name, category) of the trigger's subject; (None, None) for anything."""
        w = re.sub(r"^(?:the|a|an|any|some) ", "", words.strip())
        if words.strip() in _ANY_WORDS or w in _ANY_WORDS:
            return None, None
        name = self.graph.resolve(w)
        if name is not None and name in self.graph.objects():
            return name, None
        phrase = parse_phrase(words, self.graph)
        if phrase.category:
            return None, phrase.category
        if phrase.kind and not phrase.colors:
            return None, phrase.kind
        found = self.resolver.candidates(phrase)
        if len(found) == 1:
            return found[0], None
        if phrase.colors and len(phrase.colors) == 1:
            return None, phrase.colors[0]
        return None, (phrase.kind or None)
