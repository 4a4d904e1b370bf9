"""Time expressions: durations, clock times, and the spans `scan` finds in token lists."""

from __future__ import annotations

import pytest

from marcer.language.timeexpr import (
    WEEKDAY_NAMES,
    TimeSpan,
    parse_clock,
    parse_duration,
    scan,
    vocabulary,
)

WEEKDAYS = (0, 1, 2, 3, 4)
WEEKEND = (5, 6)


def delay(start: int, end: int, seconds: float) -> TimeSpan:
    return TimeSpan("delay", start, end, seconds=seconds)


def period(start: int, end: int, seconds: float) -> TimeSpan:
    return TimeSpan("period", start, end, seconds=seconds)


def dwell(start: int, end: int, seconds: float) -> TimeSpan:
    return TimeSpan("duration", start, end, seconds=seconds)


def clock(start: int, end: int, at: str, weekdays: tuple[int, ...] = ()) -> TimeSpan:
    return TimeSpan("clock", start, end, at=at, weekdays=weekdays)


DURATIONS = [
    ("90 seconds", 90), ("ninety seconds", 90), ("1.5 minutes", 90),
    ("two and a half minutes", 150), ("a minute and a half", 90),
    ("an hour and a half", 5400), ("one and a half hours", 5400), ("half a minute", 30),
    ("half an hour", 1800), ("a quarter of an hour", 900), ("quarter of an hour", 900),
    ("a quarter hour", 900), ("three quarters of an hour", 2700),
    ("a couple of minutes", 120), ("twenty five seconds", 25), ("forty two seconds", 42),
    ("ninety nine minutes", 5940), ("zero seconds", 0), ("a hundred seconds", 100),
    ("one hundred seconds", 100), ("an hour", 3600), ("a day", 86400), ("3 days", 259200),
    ("2 hrs", 7200), ("5 mins", 300), ("10 secs", 10), ("a second", 1), ("1 hr", 3600),
    ("1 minute 30 seconds", 90), ("an hour and 15 minutes", 4500),
]
NOT_DURATIONS = ["a few", "a few minutes", "seconds", "2", "two", "zone 2", "", "2 blocks",
                 "half", "an hour ago", "5 seconds 2 minutes", "a couple"]

CLOCKS = [
    ("9 am", "09:00"), ("9am", "09:00"), ("9 a m", "09:00"), ("9:30 pm", "21:30"),
    ("9:30pm", "21:30"), ("21:15", "21:15"), ("9 o'clock", "09:00"), ("9 oclock", "09:00"),
    ("9 o clock", "09:00"), ("noon", "12:00"), ("midday", "12:00"), ("midnight", "00:00"),
    ("half past seven", "07:30"), ("quarter past 8", "08:15"), ("quarter to eight", "07:45"),
    ("a quarter to eight", "07:45"), ("twenty past six", "06:20"), ("ten to nine", "08:50"),
    ("twenty five minutes past six", "06:25"), ("ten to one", "00:50"),
    ("seven fifteen", "07:15"), ("seven oh five", "07:05"), ("nine thirty pm", "21:30"),
    ("nine in the morning", "09:00"), ("three in the afternoon", "15:00"),
    ("8 in the evening", "20:00"), ("6 at night", "18:00"), ("seven", "07:00"),
    ("12", "12:00"), ("23", "23:00"), ("12 am", "00:00"), ("12 pm", "12:00"),
    ("0:05", "00:05"), ("11:59pm", "23:59"), ("seven o'clock in the evening", "19:00"),
]
NOT_CLOCKS = ["25:00", "9:75", "24", "13 pm", "0 am", "at 9", "zone 2", "", "nine blocks",
              "half past", "the table", "9 15"]

SCANS: list[tuple[str, list[TimeSpan]]] = [
    # delays
    ("in 5 minutes", [delay(0, 3, 300)]),
    ("pick up the mug in 5 minutes", [delay(4, 7, 300)]),
    ("after 90 seconds", [delay(0, 3, 90)]),
    ("10 seconds from now", [delay(0, 4, 10)]),
    ("in 5 minutes time", [delay(0, 4, 300)]),
    ("in 2 minutes from now", [delay(0, 5, 120)]),
    ("after 5 minutes have passed", [delay(0, 5, 300)]),
    ("after a minute has gone by", [delay(0, 6, 60)]),
    ("after two hours have elapsed", [delay(0, 5, 7200)]),
    ("once 10 seconds have passed , ring the bell", [delay(0, 5, 10)]),
    ("once a minute has gone by", [delay(0, 6, 60)]),
    ("when 30 seconds have passed", [delay(0, 5, 30)]),
    ("5 minutes later", [delay(0, 3, 300)]),
    ("wait 5 seconds and then put the mug in zone 1", [delay(0, 5, 5)]),
    ("wait for 10 seconds then", [delay(0, 5, 10)]),
    ("wait a minute , then", [delay(0, 5, 60)]),
    ("wait 2 minutes and", [delay(0, 4, 120)]),
    ("wait half a minute", [delay(0, 4, 30)]),
    ("in half an hour", [delay(0, 4, 1800)]),
    ("in a couple of minutes", [delay(0, 5, 120)]),
    ("in an hour and a half", [delay(0, 6, 5400)]),
    ("in 1 minute 30 seconds", [delay(0, 5, 90)]),
    # periods
    ("every 5 minutes", [period(0, 3, 300)]),
    ("each 10 seconds", [period(0, 3, 10)]),
    ("once every hour", [period(0, 3, 3600)]),
    ("every other minute", [period(0, 3, 120)]),
    ("every other hour", [period(0, 3, 7200)]),
    ("every quarter hour", [period(0, 3, 900)]),
    ("every quarter of an hour", [period(0, 5, 900)]),
    ("every half hour", [period(0, 3, 1800)]),
    ("every half an hour", [period(0, 4, 1800)]),
    ("every hour", [period(0, 2, 3600)]),
    ("every minute", [period(0, 2, 60)]),
    ("hourly", [period(0, 1, 3600)]),
    ("every day", [period(0, 2, 86400)]),
    ("every couple of minutes", [period(0, 4, 120)]),
    ("ring the bell every 2 hours", [period(3, 6, 7200)]),
    # clock times
    ("at 9 am", [clock(0, 3, "09:00")]),
    ("at 9am", [clock(0, 2, "09:00")]),
    ("at noon", [clock(0, 2, "12:00")]),
    ("at midnight", [clock(0, 2, "00:00")]),
    ("at quarter to eight", [clock(0, 4, "07:45")]),
    ("at nine in the morning", [clock(0, 5, "09:00")]),
    ("at 6 at night", [clock(0, 4, "18:00")]),
    ("every day at 9 am", [clock(0, 5, "09:00")]),
    ("each day at 7:30", [clock(0, 4, "07:30")]),
    ("daily at 6 pm", [clock(0, 4, "18:00")]),
    ("at 8 every day", [clock(0, 4, "08:00")]),
    ("at 8 daily", [clock(0, 3, "08:00")]),
    ("at 8 in the evening every day", [clock(0, 7, "20:00")]),
    ("every morning at 7", [clock(0, 4, "07:00")]),
    ("every evening at 7", [clock(0, 4, "19:00")]),
    ("every evening at 19:30", [clock(0, 4, "19:30")]),
    ("every evening at 7 am", [clock(0, 5, "07:00")]),
    ("every night at 10", [clock(0, 4, "22:00")]),
    ("every night at 12", [clock(0, 4, "00:00")]),
    ("tonight at 8", [clock(0, 3, "20:00")]),
    ("at 8 tonight", [clock(0, 3, "20:00")]),
    ("this evening at 6", [clock(0, 4, "18:00")]),
    ("this morning at 9", [clock(0, 4, "09:00")]),
    ("in the evening at 7", [clock(0, 5, "19:00")]),
    ("every weekday at 7", [clock(0, 4, "07:00", WEEKDAYS)]),
    ("on weekdays at 7", [clock(0, 4, "07:00", WEEKDAYS)]),
    ("weekdays at 7", [clock(0, 3, "07:00", WEEKDAYS)]),
    ("at 7 on weekdays", [clock(0, 4, "07:00", WEEKDAYS)]),
    ("on weekends at 10", [clock(0, 4, "10:00", WEEKEND)]),
    ("at the weekend at 10", [clock(0, 5, "10:00", WEEKEND)]),
    ("every monday at 9", [clock(0, 4, "09:00", (0,))]),
    ("on mondays at 9", [clock(0, 4, "09:00", (0,))]),
    ("mondays at 9", [clock(0, 3, "09:00", (0,))]),
    ("every monday and wednesday at 9", [clock(0, 6, "09:00", (0, 2))]),
    ("on tuesdays and thursdays at 9", [clock(0, 6, "09:00", (1, 3))]),
    ("every tue , thu and sat at 8", [clock(0, 8, "08:00", (1, 3, 5))]),
    ("at 5 pm on fridays", [clock(0, 5, "17:00", (4,))]),
    ("every saturday morning at 10", [clock(0, 5, "10:00", (5,))]),
    ("every day at noon", [clock(0, 4, "12:00")]),
    ("every day at half past seven", [clock(0, 6, "07:30")]),
    ("turn on the lamp at 7:15 pm", [clock(4, 7, "19:15")]),
    # dwell durations
    ("for 10 seconds", [dwell(0, 3, 10)]),
    ("in zone 1 for 5 minutes", [dwell(3, 6, 300)]),
    ("for more than 2 minutes", [dwell(0, 5, 120)]),
    ("for longer than a minute", [dwell(0, 5, 60)]),
    ("for over 30 seconds", [dwell(0, 4, 30)]),
    ("for at least 10 seconds", [dwell(0, 5, 10)]),
    ("for 5 minutes or more", [dwell(0, 5, 300)]),
    # several
    ("every day at 9 am for 10 seconds", [clock(0, 5, "09:00"), dwell(5, 8, 10)]),
    ("wait 10 seconds then every 5 minutes ring", [delay(0, 4, 10), period(4, 7, 300)]),
]
NO_SPANS = ["zone 2", "rule 3", "put the 2 blocks on the plate", "at the table", "in zone 1",
            "once the mug is in zone 1", "every block", "every morning", "on monday",
            "at the weekend", "in a few minutes", "for a good while", "move block 3 to zone 2",
            "wait", "once", "in 5", "every 2 blocks", "at 25:00"]


@pytest.mark.parametrize(("text", "seconds"), DURATIONS)
def test_parse_duration(text: str, seconds: float) -> None:
    assert parse_duration(text) == seconds


@pytest.mark.parametrize("text", NOT_DURATIONS)
def test_not_a_duration(text: str) -> None:
    assert parse_duration(text) is None


@pytest.mark.parametrize(("text", "at"), CLOCKS)
def test_parse_clock(text: str, at: str) -> None:
    assert parse_clock(text) == at


@pytest.mark.parametrize("text", NOT_CLOCKS)
def test_not_a_clock(text: str) -> None:
    assert parse_clock(text) is None


@pytest.mark.parametrize(("text", "spans"), SCANS)
def test_scan(text: str, spans: list[TimeSpan]) -> None:
    assert scan(text.split()) == spans


@pytest.mark.parametrize("text", NO_SPANS)
def test_scan_finds_nothing(text: str) -> None:
    assert scan(text.split()) == []


@pytest.mark.parametrize(("day", "index"), [
    ("mon", 0), ("tue", 1), ("tues", 1), ("wed", 2), ("thu", 3), ("thur", 3), ("thurs", 3),
    ("fri", 4), ("sat", 5), ("sun", 6), ("sunday", 6), ("fridays", 4),
])
def test_day_names_and_abbreviations(day: str, index: int) -> None:
    assert scan(f"every {day} at 9".split()) == [clock(0, 4, "09:00", (index,))]


def test_weekday_names() -> None:
    assert WEEKDAY_NAMES == ("mon", "tue", "wed", "thu", "fri", "sat", "sun")


def test_vocabulary_covers_every_word_of_every_expression() -> None:
    words = vocabulary()
    assert words == sorted(set(words))
    said = {w for text, _ in DURATIONS + CLOCKS for w in text.split()}
    said |= {w for text, spans in SCANS for s in spans for w in text.split()[s.start:s.end]}
    assert {w for w in said if w[0].isalpha()} <= set(words)
    assert not [w for w in words if not w[0].isalpha()]
