"""Trigger evaluation: each trigger class's edge, from a rule's saved phase and the scene.

Times are seconds since EPOCH on the time-of-day clock (not simulation seconds), so the
phase saved in the store still means the same moment after a restart.

| trigger          | state used                     | edge                                   |
|------------------|--------------------------------|----------------------------------------|
| none             | `spent`                        | the first evaluation                   |
| time (delay)     | `next_due_t`, `spent`          | t reaches added + delay, once          |
| time (period)    | `next_due_t`                   | t reaches each multiple of the period  |
| time (of day)    | `next_due_t`                   | t reaches the next matching HH:MM      |
| zone             | `present`                      | a matching object not there last tick  |
| zone_time        | `dwell`, `dwelled`             | a matching object's stay reaches N s   |
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from typing import TYPE_CHECKING, Any

from marcer.rules.model import NoTrigger, TimeTrigger, Trigger, ZoneTimeTrigger, ZoneTrigger
from marcer.rules.program import ANYTHING, is_category

if TYPE_CHECKING:
    from marcer.scene.graph import SceneGraph

EPOCH = datetime(2000, 1, 1)
"""Timers are kept as seconds since this (naive) time of day, so they survive restarts."""
EPS_S = 1e-6
"""Slack for float time comparisons (sim time is a sum of 1/240 s steps)."""


def day_seconds(time_of_day: datetime) -> float:
    """A time of day as seconds since EPOCH (the monitor's timer scale)."""
    return (time_of_day - EPOCH).total_seconds()


@dataclass
class RuleState:
    """A rule's timer and zone phase; saved by the store so a restart resumes it."""

    next_due_t: float | None = None
    """Time triggers: when they fire next (seconds since EPOCH); None until first seen."""
    spent: bool = False
    """A one-shot trigger (none, a delay) has fired."""
    present: frozenset[str] | None = None
    """Zone triggers: matching objects at the last tick; None until the first look."""
    dwell: dict[str, float] = field(default_factory=dict)
    """Zone-time triggers: since when (seconds since EPOCH) each object has stayed."""
    dwelled: frozenset[str] = frozenset()
    """Zone-time triggers: objects whose stay has already fired."""
    wake_t: float | None = field(default=None, compare=False, repr=False)
    """Zone-time triggers: the earliest moment a stay can fire (derived, not saved)."""

    def waiting(self, t: float) -> bool:
        """A time trigger that certainly does not fire at t (the monitor's fast path)."""
        return self.spent or (self.next_due_t is not None and t + EPS_S < self.next_due_t)

    def to_json(self) -> dict[str, Any]:
        """JSON for the store."""
        return {"next_due_t": self.next_due_t, "spent": self.spent,
                "present": None if self.present is None else sorted(self.present),
                "dwell": self.dwell, "dwelled": sorted(self.dwelled)}

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> RuleState:
        """Read what `to_json` wrote."""
        present = d.get("present")
        return cls(d.get("next_due_t"), bool(d.get("spent")),
                   None if present is None else frozenset(present),
                   {str(k): float(v) for k, v in (d.get("dwell") or {}).items()},
                   frozenset(d.get("dwelled") or ()))


class SceneView:
    """One tick's cached answers to "which matching objects are in this place"."""

    def __init__(self, graph: SceneGraph):
        self.graph = graph
        self.held = graph.held()
        self._places: dict[str, tuple[str, ...]] = {}
        self._cache: dict[tuple[str, str | None, str | None], frozenset[str]] = {}

    def inside(self, where: str) -> tuple[str, ...]:
        """Objects in / on a place (not the held one); empty if the place is unknown."""
        got = self._places.get(where)
        if got is None:
            place = self.graph.resolve(where)
            try:
                found = self.graph.objects_in(place) if place is not None else []
            except KeyError:  # the place left the scene graph
                found = []
            got = tuple(o for o in found if o != self.held)
            self._places[where] = got
        return got

    def matching(self, t: ZoneTrigger) -> frozenset[str]:
        """Matching objects in the trigger's place right now."""
        key = (t.where, t.what, t.category)
        got = self._cache.get(key)
        if got is None:
            inside = self.inside(t.where)
            if t.what is not None and t.what not in ANYTHING:
                name = self.graph.resolve(t.what)
                got = frozenset(o for o in inside if o == name)
            elif t.category is not None:
                got = frozenset(o for o in inside if is_category(self.graph, o, t.category))
            else:
                got = frozenset(inside)
            self._cache[key] = got
        return got


def next_time_of_day(trigger: TimeTrigger, t: float) -> float:
    """The first moment at or after t when a time-of-day trigger is due."""
    when = EPOCH + timedelta(seconds=t)
    midnight = when.replace(hour=0, minute=0, second=0, microsecond=0)
    for day in range(8):
        candidate = midnight + timedelta(days=day, seconds=trigger.time_of_day_s())
        if candidate >= when and (not trigger.weekdays
                                  or candidate.weekday() in trigger.weekdays):
            return day_seconds(candidate)
    raise ValueError("no matching weekday")  # unreachable: weekdays is non-empty 0..6


def first_due(trig: NoTrigger | TimeTrigger, t: float) -> float:
    """When a time trigger first fires if it starts being watched at t."""
    if isinstance(trig, NoTrigger):
        return t
    if trig.after_s is not None:
        return t + trig.after_s
    if trig.every_s is not None:
        return t + trig.every_s
    return next_time_of_day(trig, t)


def due(trig: Trigger, st: RuleState, t: float,
        view: SceneView) -> tuple[tuple[str, ...] | None, bool]:
    """Whether the trigger fired on its edge at t: (subjects or None, whether st changed)."""
    if isinstance(trig, ZoneTimeTrigger):
        return _due_dwell(trig, st, t, view.matching(trig))
    if isinstance(trig, ZoneTrigger):
        now_in = view.matching(trig)
        if now_in == st.present:
            return None, False
        entered = now_in - st.present if st.present is not None else frozenset()
        st.present = now_in  # the first look is a baseline: objects already inside don't count
        return (tuple(sorted(entered)) if entered else None), True
    if st.spent:
        return None, False
    changed = False
    if st.next_due_t is None:
        st.next_due_t = first_due(trig, t)
        changed = True
    if t + EPS_S < st.next_due_t:
        return None, changed
    _advance_timer(trig, st, t)
    return (), True


def _due_dwell(trig: ZoneTimeTrigger, st: RuleState, t: float,
               now_in: frozenset[str]) -> tuple[tuple[str, ...] | None, bool]:
    changed = False
    if now_in != st.dwell.keys():
        st.dwell = {o: st.dwell.get(o, t) for o in now_in}
        st.dwelled &= now_in
        st.wake_t = None
        changed = True
    if st.wake_t is None:
        waiting = [since for o, since in st.dwell.items() if o not in st.dwelled]
        st.wake_t = min(waiting) + trig.seconds if waiting else math.inf
    if t + EPS_S < st.wake_t:
        return None, changed
    fired = [o for o, since in st.dwell.items()
             if o not in st.dwelled and t - since + EPS_S >= trig.seconds]
    st.dwelled |= set(fired)
    st.wake_t = None
    return (tuple(sorted(fired)) if fired else None), True


def _advance_timer(trig: NoTrigger | TimeTrigger, st: RuleState, t: float) -> None:
    if isinstance(trig, NoTrigger) or trig.after_s is not None:
        st.spent = True
    elif trig.every_s is not None:
        # Keep the phase; skip whole periods that passed (a restart, a long stall).
        was = st.next_due_t or t
        st.next_due_t = was + trig.every_s * max(1, math.floor((t - was) / trig.every_s) + 1)
    else:
        st.next_due_t = next_time_of_day(trig, t + 1.0)


def resume(trig: Trigger, st: RuleState, t: float) -> bool:
    """Pull a saved phase back if the clock now starts earlier than when it was saved (a
    restart with a fresh start time), so no timer waits longer than it should; True if changed."""
    changed = False
    if isinstance(trig, TimeTrigger) and st.next_due_t is not None and not st.spent:
        earliest = first_due(trig, t)
        if st.next_due_t > earliest + EPS_S:
            st.next_due_t = earliest
            changed = True
    if any(since > t for since in st.dwell.values()):
        st.dwell = {o: min(since, t) for o, since in st.dwell.items()}
        st.wake_t = None
        changed = True
    return changed
