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

`Watchlist` names the rules that can fire at a moment, so that a tick with 10 000 rules
looks at a handful of them and not at every one.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Hashable
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from typing import TYPE_CHECKING, Any, Generic, TypeVar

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
        # In place: a move changes one or two of the (maybe 30) objects on a table.
        for gone in st.dwell.keys() - now_in:
            del st.dwell[gone]
        for came in now_in - st.dwell.keys():
            st.dwell[came] = t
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


K = TypeVar("K", bound=Hashable)
_Watched = tuple[str, str | None, str | None]
"""What a zone trigger looks at: (place, object, category), as `SceneView.matching` keys it."""


@dataclass
class _Group(Generic[K]):
    """The zone rules that look at the same (place, object, category)."""

    trigger: ZoneTrigger
    """Any member's trigger: `SceneView.matching` reads only what the members share."""
    members: set[K] = field(default_factory=set)
    last: frozenset[str] | None = None
    """The matching objects when the group was last looked at (every member's phase holds
    them: a member that joined since is a fresh candidate anyway)."""


class Watchlist(Generic[K]):
    """The enabled rules that can fire at t: a superset of those whose `due` would act.

    Time triggers and dwell wake-ups wait in a heap by the moment they are due; zone rules
    are grouped by what they look at, and a group's members are looked at only when its
    matching objects change. A rule is named too often rather than too rarely: `watch`
    (a new or re-enabled rule, a reset phase) makes it a candidate on the next tick.
    """

    def __init__(self) -> None:
        self._fresh: set[K] = set()
        self._heap: list[tuple[float, int, K]] = []
        self._wake: dict[K, float] = {}
        """Each waiting rule's current moment; heap rows that disagree are stale."""
        self._seq = itertools.count()
        self._groups: dict[_Watched, _Group[K]] = {}
        self._group_of: dict[K, _Watched] = {}

    def watch(self, key: K, trig: Trigger) -> None:
        """Start (or restart) watching a rule: it is a candidate on the next tick."""
        self.unwatch(key)
        self._fresh.add(key)
        if isinstance(trig, ZoneTrigger):
            watched = (trig.where, trig.what, trig.category)
            group = self._groups.setdefault(watched, _Group(trig))
            group.members.add(key)
            self._group_of[key] = watched

    def unwatch(self, key: K) -> None:
        """Stop watching a rule (disabled or removed); unknown keys are ignored."""
        self._fresh.discard(key)
        self._wake.pop(key, None)
        watched = self._group_of.pop(key, None)
        if watched is not None:
            group = self._groups[watched]
            group.members.discard(key)
            if not group.members:
                del self._groups[watched]

    def candidates(self, t: float, view: SceneView) -> set[K]:
        """The rules to look at with `due` at t; `settle` each one afterwards."""
        out, self._fresh = self._fresh, set()
        heap = self._heap
        while heap and t + EPS_S >= heap[0][0]:  # the same test as `due` makes
            when, _, key = heapq.heappop(heap)
            if self._wake.get(key) == when:
                del self._wake[key]
                out.add(key)
        for group in self._groups.values():
            now = view.matching(group.trigger)
            if now != group.last:
                group.last = now
                out |= group.members
        return out

    def settle(self, key: K, trig: Trigger, st: RuleState) -> None:
        """After `due` looked at a rule: wait until its phase says it can fire again."""
        if isinstance(trig, ZoneTimeTrigger):
            when = st.wake_t
        elif isinstance(trig, ZoneTrigger) or st.spent:
            return  # a zone rule wakes with its group; a spent timer never again
        else:
            when = st.next_due_t
        if when is None:  # not worked out yet (a stay just fired): look again next tick
            self._fresh.add(key)
        elif when != math.inf:
            self._wake[key] = when
            heapq.heappush(self._heap, (when, next(self._seq), key))
