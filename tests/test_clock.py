"""The two clocks: simulation seconds and the time of day derived from them."""

from __future__ import annotations

from datetime import datetime

import pytest

from marcer.clock import SimClock, parse_start_time


def test_time_of_day_follows_sim_time() -> None:
    clock = SimClock(start=parse_start_time("2026-12-14 08:58"))
    clock.advance(150.0)
    assert clock.now == datetime(2026, 12, 14, 9, 0, 30)


def test_start_time_formats_and_errors() -> None:
    assert parse_start_time("09:30").hour == 9
    with pytest.raises(ValueError, match="YYYY-MM-DD HH:MM"):
        parse_start_time("tomorrow")
