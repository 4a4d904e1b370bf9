"""Time expressions in normalised tokens: durations, clock times, periods and days.

The one place rules (trigger parsing) and the speech grammar learn what "in five minutes",
"every other hour", "quarter to eight" or "on weekdays at 7 am" mean. Input is already
normalised: lower case, no punctuation except ':' in clock times and '.' in decimals,
hyphens as spaces and commas as their own "," tokens.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection, Iterable, Mapping
from dataclasses import dataclass
from typing import NamedTuple, TypeVar

WEEKDAY_NAMES: tuple[str, ...] = ("mon", "tue", "wed", "thu", "fri", "sat", "sun")


@dataclass(frozen=True)
class TimeSpan:
    """One time expression found by `scan`, as token indices and its meaning."""

    kind: str  # "delay" | "period" | "clock" | "duration"
    start: int
    end: int
    seconds: float | None = None
    at: str | None = None
    weekdays: tuple[int, ...] = ()


_Phrase = tuple[str, ...]
# (leading phrases, trailing phrases) around a duration; () means "nothing there".
_Frames = tuple[tuple[tuple[_Phrase, ...], tuple[_Phrase, ...]], ...]
_V = TypeVar("_V")

_SMALL = {w: n for n, w in enumerate((
    "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen",
    "nineteen"))}
_TENS = {w: 10 * n for n, w in enumerate(
    ("twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"), start=2)}
_ARTICLES = ("a", "an")
_UNITS = {w: s for s, words in ((1.0, ("second", "seconds", "sec", "secs")),
                                (60.0, ("minute", "minutes", "min", "mins")),
                                (3600.0, ("hour", "hours", "hr", "hrs")),
                                (86400.0, ("day", "days")))
          for w in words}
_FRACTIONS: dict[_Phrase, float] = {("half",): 0.5, ("quarter",): 0.25, ("three", "quarters"): 0.75}
_DECIMAL = re.compile(r"[0-9]+(?:\.[0-9]+)?")
_DIGITS = re.compile(r"[0-9]+")
# One token holding an hour, maybe minutes and am/pm: "9", "21:15", "9am", "9:30pm".
_CLOCK_TOKEN = re.compile(r"([0-9]{1,2})(?::([0-9]{2}))?(am|pm)?")

_FULL_DAYS = ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday")
_ABBREVIATIONS = {"mon": 0, "tue": 1, "tues": 1, "wed": 2, "thu": 3, "thur": 3, "thurs": 3,
                  "fri": 4, "sat": 5, "sun": 6}
_DAYS: dict[str, tuple[int, ...]] = {
    **{w: (n,) for n, day in enumerate(_FULL_DAYS) for w in (day, day + "s")},
    **{w: (n,) for w, n in _ABBREVIATIONS.items()},
    **{w: (0, 1, 2, 3, 4) for w in ("weekday", "weekdays")},
    **{w: (5, 6) for w in ("weekend", "weekends")},
}
_DAY_JOINS: tuple[_Phrase, ...] = (("and",), (",",), (",", "and"))
# The part of the day a time without am/pm is read in: "night" is pm, but 12 is midnight.
_PARTS = {"morning": "am", "afternoon": "pm", "evening": "pm", "night": "night"}
_PART_WORDS = {**_PARTS, **{w + "s": p for w, p in _PARTS.items()}}
_TIME_OF_DAY: dict[_Phrase, str] = {
    ("am",): "am", ("a", "m"): "am", ("pm",): "pm", ("p", "m"): "pm",
    ("in", "the", "morning"): "am", ("in", "the", "afternoon"): "pm",
    ("in", "the", "evening"): "pm", ("at", "night"): "night",
}
_OCLOCK: tuple[_Phrase, ...] = (("o'clock",), ("oclock",), ("o", "clock"))
_NAMED_TIMES = {"noon": (12, "pm"), "midday": (12, "pm"), "midnight": (12, "am")}
_PAST_TO = {"past": 1, "to": -1}
_EVERY: tuple[_Phrase, ...] = (("every",), ("each",))
_SCHEDULE_LEADS: tuple[_Phrase, ...] = ((), *_EVERY, ("on",), ("on", "the"), ("at", "the"),
                                       ("at",))
_STANDALONE_SCHEDULES = {"daily": None, "tonight": "night"}
_PART_LEADS: tuple[_Phrase, ...] = (("this",), ("in", "the"))  # "this evening", "in the evening"
_STANDALONE_PERIODS = {"hourly": 3600.0, "daily": 86400.0}

_PASSED: tuple[_Phrase, ...] = tuple((aux, *verb) for aux in ("have", "has")
                                    for verb in (("passed",), ("gone", "by"), ("elapsed",)))
# What may follow "wait D" before the next clause, so the caller can drop it with the wait.
_THEN: tuple[_Phrase, ...] = tuple(c + a + n for c in ((), (",",)) for a in ((), ("and",))
                                  for n in ((), ("then",)))
ABOUT = ("about", "around", "like", "roughly", "approximately", "maybe", "say", "exactly",
         "precisely")
"""What may stand between a time word and its amount: "in like forty seconds"."""


def _about(*leads: _Phrase) -> tuple[_Phrase, ...]:
    return tuple(lead + a for lead in leads for a in ((), *((w,) for w in ABOUT)))


_RINGS: tuple[_Phrase, ...] = tuple(c + a + w for c in ((), (",",)) for a in ((), ("and",))
                                    for w in (("when", "it", "goes", "off"),
                                              ("when", "it", "rings")))
_DELAYS: _Frames = (
    (_about(("in",)), ((), ("time",), ("from", "now"))),
    (_about(("after",)), ((), *_PASSED)),
    ((("after", "a"),), (("pause",), ("wait",), ("delay",), ("break",))),
    ((("set", "a", "timer", "for"),), (*_THEN, *_RINGS)),
    ((("once",), ("when",)), _PASSED),
    (((),), (("from", "now"), ("later",))),
    (_about(("wait",), ("wait", "for"), ("give", "it"), ("give", "me"), ("give", "us"),
            ("give", "it", "another")), _THEN),
)
_PERIODS: _Frames = (((*_EVERY, ("once", "every"), ("once", "each")), ((),)),)
_DWELLS: _Frames = (
    ((("for",), ("for", "more", "than"), ("for", "longer", "than"), ("for", "over"),
      ("for", "at", "least")),
     ((), ("or", "more"), ("or", "longer"))),
)
# Words the parsers below test for by name, listed here only for `vocabulary`.
_NAMED_WORDS = ("hundred", "of", "couple", "other", "oh")


class _Time(NamedTuple):
    hour: int
    minutes: int  # added to the hour: negative for "ten to nine"
    part: str | None  # "am", "pm", "night", or None when the words did not say
    end: int


class _Days(NamedTuple):
    weekdays: tuple[int, ...]
    part: str | None
    end: int


def _tok(t: list[str], i: int) -> str:
    return t[i] if i < len(t) else ""


def _opt(t: list[str], i: int, words: Collection[str]) -> int:
    return i + 1 if _tok(t, i) in words else i


def _phrase(t: list[str], i: int, phrase: _Phrase) -> int | None:
    end = i + len(phrase)
    return end if tuple(t[i:end]) == phrase else None


def _match(t: list[str], i: int, phrases: Iterable[_Phrase]) -> int | None:
    return max((e for p in phrases if (e := _phrase(t, i, p)) is not None), default=None)


def _lookup(t: list[str], i: int, table: Mapping[_Phrase, _V]) -> tuple[_V, int] | None:
    hits = [(v, i + len(p)) for p, v in table.items() if _phrase(t, i, p) is not None]
    return max(hits, key=lambda hit: hit[1], default=None)


def _below_hundred(t: list[str], i: int) -> tuple[int, int] | None:
    word = _tok(t, i)
    if word in _TENS:
        ones = _SMALL.get(_tok(t, i + 1), 0)
        return (_TENS[word] + ones, i + 2) if 1 <= ones <= 9 else (_TENS[word], i + 1)
    return (_SMALL[word], i + 1) if word in _SMALL else None


def _integer(t: list[str], i: int) -> tuple[int, int] | None:
    word = _tok(t, i)
    return (int(word), i + 1) if _DIGITS.fullmatch(word) else _below_hundred(t, i)


def _number(t: list[str], i: int) -> tuple[float, int] | None:
    word = _tok(t, i)
    if _DECIMAL.fullmatch(word):
        return float(word), i + 1
    lead = (1, i + 1) if word in _ARTICLES else _below_hundred(t, i)
    if lead is None:
        return None
    value, j = lead
    if _tok(t, j) != "hundred" or not 1 <= value <= 9:
        return float(value), j
    rest = _below_hundred(t, _opt(t, j + 1, ("and",)))
    return (100.0 * value + rest[0], rest[1]) if rest else (100.0 * value, j + 1)


def _and_fraction(t: list[str], i: int) -> tuple[float, int] | None:
    if _tok(t, i) != "and":
        return None
    return _lookup(t, _opt(t, i + 1, _ARTICLES), _FRACTIONS)


def _fraction_of_unit(t: list[str], i: int) -> tuple[float, float, int] | None:
    # "half an hour", "a quarter of an hour", "a quarter hour", "a couple of minutes".
    j = _opt(t, i, _ARTICLES)
    share = _lookup(t, j, _FRACTIONS)
    if share is None and _tok(t, j) == "couple":
        share = (2.0, j + 1)
    if share is None:
        return None
    k = _opt(t, _opt(t, share[1], ("of",)), _ARTICLES)
    unit = _UNITS.get(_tok(t, k))
    return (share[0] * unit, unit, k + 1) if unit else None


def _amount_of_unit(t: list[str], i: int) -> tuple[float, float, int] | None:
    # "90 seconds", "two and a half minutes", "a minute and a half".
    said = _number(t, i)
    if said is None:
        return None
    value, j = said
    before = _and_fraction(t, j)
    if before:
        value, j = value + before[0], before[1]
    unit = _UNITS.get(_tok(t, j))
    if unit is None:
        return None
    after = None if before else _and_fraction(t, j + 1)
    if after:
        return (value + after[0]) * unit, unit, after[1]
    return value * unit, unit, j + 1


def _duration(t: list[str], i: int) -> tuple[float, int] | None:
    first = _fraction_of_unit(t, i) or _amount_of_unit(t, i)
    if first is None:
        return None
    total, unit, end = first
    # Later parts must use smaller units ("an hour and 15 minutes"), so "and" stays free
    # to start the next clause in "wait 5 seconds and then ...".
    while (more := _amount_of_unit(t, _opt(t, end, ("and",)))) and more[1] < unit:
        total, unit, end = total + more[0], more[1], more[2]
    return total, end


def _every(t: list[str], i: int) -> tuple[float, int] | None:
    # After "every" a bare unit is one of it, and "other" doubles it.
    word = _tok(t, i)
    if word == "other" and (unit := _UNITS.get(_tok(t, i + 1))):
        return 2 * unit, i + 2
    if word in _UNITS:
        return _UNITS[word], i + 1
    return _duration(t, i)


def _framed(t: list[str], i: int, frames: _Frames,
            inner: Callable[[list[str], int], tuple[float, int] | None]
            ) -> tuple[float, int] | None:
    best: tuple[float, int] | None = None
    for leads, tails in frames:
        for lead in leads:
            j = _phrase(t, i, lead)
            said = inner(t, j) if j is not None else None
            end = _match(t, said[1], tails) if said else None
            if said and end is not None and (best is None or end > best[1]):
                best = (said[0], end)
    return best


def _spoken_minutes(t: list[str], i: int) -> tuple[int, int] | None:
    # Minutes said after an hour word: "fifteen", "forty five", "oh five".
    if _tok(t, i) in ("oh", "o") and 1 <= _SMALL.get(_tok(t, i + 1), 0) <= 9:
        return _SMALL[_tok(t, i + 1)], i + 2
    said = _below_hundred(t, i)
    return said if said and 10 <= said[0] <= 59 else None


def _hour_and_minutes(t: list[str], i: int) -> _Time | None:
    token = _CLOCK_TOKEN.fullmatch(_tok(t, i))
    if token:
        hour, minutes, part, end = int(token[1]), int(token[2] or 0), token[3], i + 1
        bare = token[2] is None and part is None
    else:
        spoken = _below_hundred(t, i)
        if spoken is None:
            return None
        (hour, end), part = spoken, None
        said = _spoken_minutes(t, end)
        minutes, end = said or (0, end)
        bare = said is None
    oclock = _match(t, end, _OCLOCK) if bare else None
    return _Time(hour, minutes, part, end if oclock is None else oclock)


def _relative(t: list[str], i: int) -> _Time | None:
    # "half past seven", "a quarter to eight", "twenty minutes past six".
    j = _opt(t, i, _ARTICLES)
    if _tok(t, j) in ("half", "quarter"):
        minutes, j = (30 if _tok(t, j) == "half" else 15), j + 1
    else:
        said = _integer(t, i)
        if said is None:
            return None
        minutes, j = said[0], _opt(t, said[1], ("minute", "minutes"))
    sign = _PAST_TO.get(_tok(t, j))
    hour = _integer(t, j + 1)
    if sign is None or hour is None:
        return None
    return _Time(hour[0], sign * minutes, None, hour[1])


def _time(t: list[str], i: int) -> _Time | None:
    if _tok(t, i) in _NAMED_TIMES:
        hour, part = _NAMED_TIMES[_tok(t, i)]
        return _Time(hour, 0, part, i + 1)
    base = _relative(t, i) or _hour_and_minutes(t, i)
    said = _lookup(t, base.end, _TIME_OF_DAY) if base and base.part is None else None
    return base._replace(part=said[0], end=said[1]) if base and said else base


def _hour24(hour: int, part: str | None) -> int | None:
    if part is None:
        return hour if 0 <= hour <= 23 else None
    if not 1 <= hour <= 12:
        return None
    if hour == 12:
        return 12 if part == "pm" else 0
    return hour if part == "am" else hour + 12


def _resolve(time: _Time, context: str | None) -> str | None:
    # The words of the time itself ("7 am") win over the day's context ("every evening").
    part = time.part or (context if 1 <= time.hour <= 12 else None)
    hour = _hour24(time.hour, part)
    if hour is None or not -59 <= time.minutes <= 59:
        return None
    total = (hour * 60 + time.minutes) % (24 * 60)
    return f"{total // 60:02d}:{total % 60:02d}"


def _day_set(t: list[str], i: int) -> tuple[set[int], int]:
    days: set[int] = set()
    while _tok(t, i) in _DAYS:
        days.update(_DAYS[_tok(t, i)])
        i += 1
        joined = _match(t, i, _DAY_JOINS)
        if joined is None or _tok(t, joined) not in _DAYS:
            break
        i = joined
    return days, i


def _schedule(t: list[str], i: int) -> _Days | None:
    word = _tok(t, i)
    if word in _STANDALONE_SCHEDULES:
        return _Days((), _STANDALONE_SCHEDULES[word], i + 1)
    part_at = _match(t, i, _PART_LEADS)
    if part_at is not None and _tok(t, part_at) in _PARTS:
        return _Days((), _PARTS[_tok(t, part_at)], part_at + 1)
    best: _Days | None = None
    for lead in _SCHEDULE_LEADS:
        j = _phrase(t, i, lead)
        if j is None:
            continue
        every = lead in _EVERY
        days, j = (set(range(7)), j + 1) if every and _tok(t, j) == "day" else _day_set(t, j)
        part = _PART_WORDS.get(_tok(t, j))
        j = j + 1 if part else j
        # A part of the day alone needs "every" ("every morning"), not "on morning".
        if (days or (part and every)) and (best is None or j > best.end):
            best = _Days(() if len(days) == 7 else tuple(sorted(days)), part, j)
    return best


def _clock_span(t: list[str], i: int) -> TimeSpan | None:
    options: list[tuple[_Days, _Time]] = []
    lead = _schedule(t, i)
    if lead and _tok(t, lead.end) == "at" and (time := _time(t, lead.end + 1)):
        options.append((lead, time))
    if _tok(t, i) == "at" and (time := _time(t, i + 1)):
        options.append((_schedule(t, time.end) or _Days((), None, time.end), time))
    spans = [TimeSpan("clock", i, max(days.end, time.end), at=at, weekdays=days.weekdays)
             for days, time in options if (at := _resolve(time, days.part))]
    return max(spans, key=lambda s: s.end, default=None)


def _seconds_span(kind: str, i: int, hit: tuple[float, int] | None) -> TimeSpan | None:
    return TimeSpan(kind, i, hit[1], seconds=hit[0]) if hit else None


def _period_span(t: list[str], i: int) -> TimeSpan | None:
    word = _tok(t, i)
    if word in _STANDALONE_PERIODS:
        return TimeSpan("period", i, i + 1, seconds=_STANDALONE_PERIODS[word])
    return _seconds_span("period", i, _framed(t, i, _PERIODS, _every))


def _longest_at(t: list[str], i: int) -> TimeSpan | None:
    spans = [_seconds_span("delay", i, _framed(t, i, _DELAYS, _duration)),
             _seconds_span("duration", i, _framed(t, i, _DWELLS, _duration)),
             _period_span(t, i), _clock_span(t, i)]
    return max((s for s in spans if s), key=lambda s: s.end, default=None)


def parse_duration(text: str) -> float | None:
    """Seconds, when the whole text is a duration ("two and a half minutes"), else None."""
    t = text.split()
    said = _duration(t, 0)
    return said[0] if said and said[1] == len(t) else None


def find_duration(words: list[str]) -> tuple[float, int, int] | None:
    """The first duration in the words, wherever it stands ("has spent two minutes in zone
    1"): its seconds, first word and end."""
    for i in range(len(words)):
        found = _duration(words, i)
        if found is not None and found[0]:
            return found[0], i, found[1]
    return None


def parse_clock(text: str) -> str | None:
    """ "HH:MM" (24 h), when the whole text is a clock time ("quarter to eight"), else None."""
    t = text.split()
    time = _time(t, 0)
    return _resolve(time, None) if time and time.end == len(t) else None


def scan(tokens: list[str]) -> list[TimeSpan]:
    """Every time expression in the tokens, longest first, not overlapping, in order."""
    found = [s for i in range(len(tokens)) if (s := _longest_at(tokens, i))]
    chosen: list[TimeSpan] = []
    for span in sorted(found, key=lambda s: (s.start - s.end, s.start)):
        if all(span.end <= c.start or c.end <= span.start for c in chosen):
            chosen.append(span)
    return sorted(chosen, key=lambda s: s.start)


def vocabulary() -> list[str]:
    """Every word this module understands, for the speech grammar."""
    phrases = [*_FRACTIONS, *_TIME_OF_DAY, *_OCLOCK, *_DAY_JOINS, *_SCHEDULE_LEADS, *_PART_LEADS,
               *(p for frames in (_DELAYS, _PERIODS, _DWELLS) for leads, tails in frames
                 for p in (*leads, *tails))]
    words = {*_SMALL, *_TENS, *_ARTICLES, *_UNITS, *_DAYS, *_PART_WORDS, *_NAMED_TIMES,
             *_PAST_TO, *_STANDALONE_SCHEDULES, *_STANDALONE_PERIODS, *_NAMED_WORDS,
             *(w for p in phrases for w in p)}
    return sorted(w for w in words if w[0].isalpha())
