"""Two clocks from one count: simulated seconds, and the time of day derived from them."""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import datetime, timedelta

DEFAULT_START = datetime(2026, 12, 14, 8, 0)


def parse_start_time(text: str | None) -> datetime:
    """Parse "YYYY-MM-DD HH:MM[:SS]" (or "HH:MM" today-less, on the default date)."""
    if text is None:
        return DEFAULT_START
    for fmt in ("%Y-%m-%d %H:%M", "%Y-%m-%d %H:%M:%S", "%Y-%m-%dT%H:%M", "%Y-%m-%dT%H:%M:%S"):
        try:
            return datetime.strptime(text, fmt)
        except ValueError:
            continue
    for fmt in ("%H:%M", "%H:%M:%S"):
        try:
            t = datetime.strptime(text, fmt)
            return DEFAULT_START.replace(hour=t.hour, minute=t.minute, second=t.second)
        except ValueError:
            continue
    raise ValueError(f"start_time {text!r}: expected 'YYYY-MM-DD HH:MM'")


@dataclass
class SimClock:
    """Simulation time (advanced by the tick) and the time of day it implies."""

    start: datetime = field(default_factory=lambda: DEFAULT_START)
    sim_s: float = 0.0

    def advance(self, dt_s: float) -> None:
        """Move time forward by one tick."""
        self.sim_s += dt_s

    @property
    def now(self) -> datetime:
        """The time of day at the current simulation time."""
        return self.start + timedelta(seconds=self.sim_s)
