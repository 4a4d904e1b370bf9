"""The Rule Monitor: keeps the rules, watches triggers each tick, queues firings by priority.

Per tick the System calls `tick(now_s, time_of_day, graph, busy)`; it evaluates the enabled
rules in order (order 0 first), queues every rule whose trigger fired on its edge (a time
reached, an object entering, a dwell reached), and while the robot is not busy runs the
highest-priority queued rule's program and returns that firing for the dispatcher. The
System reports the end of a firing's actions with `finished(firing_id, error)`; until then
the rule cannot fire again. Every change, firing, result and error is an event.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field, replace
from datetime import datetime, timedelta
from typing import TYPE_CHECKING, Any

from marcer.actions import Action
from marcer.errors import ErrorCode, Failure
from marcer.rules.model import (
    EventKind,
    NoTrigger,
    Repeat,
    Rule,
    RuleEvent,
    TimeTrigger,
    ZoneTimeTrigger,
    ZoneTrigger,
)
from marcer.rules.program import ANYTHING, is_category, run
from marcer.rules.sandbox import Program, validate
from marcer.rules.store import RuleStore

if TYPE_CHECKING:
    from marcer.scene.graph import SceneGraph

EPOCH = datetime(2000, 1, 1)
"""Timers are kept as seconds since this (naive) time of day, so they survive restarts."""
MAX_RUNS_PER_TICK = 8
"""Rule programs run per tick at most while looking for one with actions (bounds a tick)."""
EPS_S = 1e-6
"""Slack for float time comparisons (sim time is a sum of 1/240 s steps)."""


def day_seconds(time_of_day: datetime) -> float:
    """A time of day as seconds since EPOCH (the monitor's timer scale)."""
    return (time_of_day - EPOCH).total_seconds()


@dataclass(frozen=True)
class Firing:
    """One firing of a rule: why, and (once dispatched) the action list for the dispatcher."""

    id: int
    rule: str
    time_s: float
    """Simulation time when the trigger fired (s)."""
    subjects: tuple[str, ...] = ()
    """The objects that entered or dwelled (zone triggers)."""
    actions: tuple[Action, ...] = ()
    """Filled when dispatched: what the rule program produced against the scene then."""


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


@dataclass
class _Entry:
    rule: Rule
    program: Program | None
    state: RuleState

    timer: bool = field(init=False)
    """A none or time trigger (no scene condition): checked on the fast path."""

    def __post_init__(self) -> None:
        self.timer = isinstance(self.rule.trigger, NoTrigger | TimeTrigger)


class _SceneView:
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


class RuleMonitor:
    """Rules in priority order, their timers, the firing queue and the event log."""

    def __init__(self, store: RuleStore | None = None, keep_events: int = 2000):
        self.store = store
        self._rules: dict[str, _Entry] = {}
        self._order: list[str] = []
        self._ordered_cache: list[_Entry] | None = None
        self._queue: list[Firing] = []
        self._running: Firing | None = None
        self._active: set[str] = set()
        self._next_id = 1
        self._now_s = 0.0
        self.events: deque[RuleEvent] = deque(maxlen=keep_events)
        """The latest events (the store keeps them all)."""
        self._unread: list[RuleEvent] = []
        self._dirty_rules: set[str] = set()
        self._dirty_states: set[str] = set()
        self._deleted: set[str] = set()
        self._new_events: list[RuleEvent] = []
        if store is not None:
            self._load(store)

    def _load(self, store: RuleStore) -> None:
        rules, states = store.load()
        for rule in rules:
            # Stored programs were validated when added; validate again (never trust a file).
            program = validate(rule.source) if rule.source else None
            state = RuleState.from_json(states[rule.name]) if rule.name in states else RuleState()
            self._rules[rule.name] = _Entry(rule, program, state)
            self._order.append(rule.name)
        self._ordered_cache = None

    # -- managing rules -------------------------------------------------------------------
    def add(self, rule: Rule, position: int | None = None, now_s: float | None = None) -> Rule:
        """Validate and add a rule (last, or at a position); raises UnsafeRuleError, ValueError."""
        if rule.name in self._rules:
            raise ValueError(f"there is already a rule named {rule.name!r}")
        program = validate(rule.source) if rule.source else None
        when = self._now_s if now_s is None else now_s
        self._rules[rule.name] = _Entry(rule.with_(created_s=when), program, RuleState())
        pos = len(self._order) if position is None else max(0, min(position, len(self._order)))
        self._order.insert(pos, rule.name)
        self._renumber()
        self._touch(rule.name, state=True)
        self._event(EventKind.ADDED, rule.name, detail=rule.describe())
        self._flush()
        return self.get(rule.name)

    def remove(self, name: str) -> Rule:
        """Delete a rule (its queued firing is dropped; a running one finishes)."""
        entry = self._entry(name)
        self._drop_queued(name, "rule removed")
        del self._rules[name]
        self._order.remove(name)
        self._deleted.add(name)
        self._dirty_states.discard(name)
        self._renumber()
        self._event(EventKind.REMOVED, name)
        self._flush()
        return entry.rule

    def enable(self, name: str) -> Rule:
        """Enable a rule; its timers and zone baselines start afresh."""
        entry = self._entry(name)
        if not entry.rule.enabled:
            entry.rule = entry.rule.with_(enabled=True)
            entry.state = RuleState()
            self._touch(name, state=True)
            self._event(EventKind.ENABLED, name)
            self._flush()
        return entry.rule

    def disable(self, name: str, reason: str = "") -> Rule:
        """Disable a rule; a queued firing of it is dropped."""
        entry = self._entry(name)
        if entry.rule.enabled:
            entry.rule = entry.rule.with_(enabled=False)
            self._drop_queued(name, "rule disabled")
            self._touch(name)
            self._event(EventKind.DISABLED, name, detail=reason)
            self._flush()
        return entry.rule

    def rename(self, old: str, new: str) -> Rule:
        """Give a rule a new name (queued and running firings follow it)."""
        entry = self._entry(old)
        if not new.strip() or new in self._rules:
            raise ValueError(f"cannot rename {old!r} to {new!r}: empty or taken")
        entry.rule = entry.rule.with_(name=new)
        self._rules[new] = self._rules.pop(old)
        self._order[self._order.index(old)] = new
        self._queue = [replace(f, rule=new) if f.rule == old else f for f in self._queue]
        if self._running is not None and self._running.rule == old:
            self._running = replace(self._running, rule=new)
        if old in self._active:
            self._active.discard(old)
            self._active.add(new)
        self._deleted.add(old)
        self._dirty_states.discard(old)
        self._touch(new, state=True)
        self._event(EventKind.RENAMED, new, detail=f"was {old}")
        self._flush()
        return entry.rule

    def reorder(self, name: str, position: int) -> Rule:
        """Move a rule to a priority position (0 = first); later rules shift down."""
        self._entry(name)
        self._order.remove(name)
        pos = max(0, min(position, len(self._order)))
        self._order.insert(pos, name)
        self._renumber()
        self._event(EventKind.MOVED, name, detail=f"to position {pos}")
        self._flush()
        return self.get(name)

    def get(self, name: str) -> Rule:
        """One rule; KeyError if there is none by that name."""
        return self._entry(name).rule

    def rules(self) -> list[Rule]:
        """Every rule in priority order."""
        return [self._rules[n].rule for n in self._order]

    def describe(self, name: str) -> str:
        """The rule's human-readable description."""
        return self._entry(name).rule.describe()

    def state(self, name: str) -> RuleState:
        """A rule's timer and zone phase (read it, do not change it)."""
        return self._entry(name).state

    def enabled_count(self) -> int:
        """How many rules are enabled."""
        return sum(1 for e in self._rules.values() if e.rule.enabled)

    def __len__(self) -> int:
        return len(self._order)

    def __contains__(self, name: object) -> bool:
        return name in self._rules

    # -- the tick -------------------------------------------------------------------------
    def tick(self, now_s: float, time_of_day: datetime, graph: SceneGraph,
             busy: bool = False) -> list[Firing]:
        """Evaluate enabled rules in order; return the firing to dispatch now (at most one)."""
        self._now_s = now_s
        t = day_seconds(time_of_day)
        view = _SceneView(graph)
        for entry in self._ordered():
            if not entry.rule.enabled:
                continue
            st = entry.state
            # Fast path for timers not yet due: most rules on most ticks.
            if entry.timer and (st.spent or (st.next_due_t is not None
                                             and t + EPS_S < st.next_due_t)):
                continue
            subjects = self._due(entry, t, view)
            if subjects is not None:
                self._fire(entry, subjects)
        out: list[Firing] = []
        if not busy and self._running is None and self._queue:
            out = self._dispatch(graph)
        self._flush()
        return out

    def _due(self, entry: _Entry, t: float, view: _SceneView) -> tuple[str, ...] | None:
        """The trigger fired on its edge this tick: the subjects (maybe empty), else None."""
        trig = entry.rule.trigger
        st = entry.state
        if isinstance(trig, ZoneTimeTrigger):
            return self._due_dwell(entry.rule.name, trig, st, t, view.matching(trig))
        if isinstance(trig, ZoneTrigger):
            now_in = view.matching(trig)
            if now_in == st.present:
                return None
            entered = now_in - st.present if st.present is not None else frozenset()
            st.present = now_in
            self._dirty_states.add(entry.rule.name)
            return tuple(sorted(entered)) if entered else None
        if st.spent:
            return None
        if st.next_due_t is None:
            st.next_due_t = _first_due(trig, t)
            self._dirty_states.add(entry.rule.name)
        if t + EPS_S < st.next_due_t:
            return None
        self._advance_timer(trig, st, t)
        self._dirty_states.add(entry.rule.name)
        return ()

    def _due_dwell(self, name: str, trig: ZoneTimeTrigger, st: RuleState, t: float,
                   now_in: frozenset[str]) -> tuple[str, ...] | None:
        if now_in != st.dwell.keys():
            st.dwell = {o: st.dwell.get(o, t) for o in now_in}
            st.dwelled &= now_in
            st.wake_t = None
            self._dirty_states.add(name)
        if st.wake_t is None:
            waiting = [since for o, since in st.dwell.items() if o not in st.dwelled]
            st.wake_t = min(waiting) + trig.seconds if waiting else math.inf
        if t + EPS_S < st.wake_t:
            return None
        due = [o for o, since in st.dwell.items()
               if o not in st.dwelled and t - since + EPS_S >= trig.seconds]
        st.dwelled |= set(due)
        st.wake_t = None
        self._dirty_states.add(name)
        return tuple(sorted(due)) if due else None

    @staticmethod
    def _advance_timer(trig: NoTrigger | TimeTrigger, st: RuleState, t: float) -> None:
        if isinstance(trig, NoTrigger) or trig.after_s is not None:
            st.spent = True
        elif trig.every_s is not None:
            # Keep the phase; skip whole periods that passed (a restart, a long stall).
            due = st.next_due_t or t
            st.next_due_t = due + trig.every_s * max(1, math.floor((t - due) / trig.every_s) + 1)
        else:
            st.next_due_t = next_time_of_day(trig, t + 1.0)

    def _fire(self, entry: _Entry, subjects: tuple[str, ...]) -> None:
        name = entry.rule.name
        detail = ", ".join(subjects)
        if name in self._active:
            self._event(EventKind.SKIPPED, name, detail="still queued or running")
            return
        firing = Firing(self._next_id, name, self._now_s, subjects)
        self._next_id += 1
        self._queue.append(firing)
        self._active.add(name)
        entry.rule = entry.rule.with_(fired_s=self._now_s, fire_count=entry.rule.fire_count + 1)
        self._touch(name)
        self._event(EventKind.FIRED, name, firing.id, detail=detail)
        if entry.rule.repeat == Repeat.ONCE:
            # Disabled at once so a crash cannot fire it twice; the queued firing stays.
            entry.rule = entry.rule.with_(enabled=False)
            self._event(EventKind.DISABLED, name, detail="fired once")

    def _dispatch(self, graph: SceneGraph) -> list[Firing]:
        """Run queued firings' programs by priority until one gives actions to dispatch."""
        for _ in range(MAX_RUNS_PER_TICK):
            if not self._queue:
                break
            firing = min(self._queue, key=self._priority)
            self._queue.remove(firing)
            entry = self._rules.get(firing.rule)
            if entry is None:
                continue
            actions, failure = self._actions(entry, graph)
            if failure is not None:
                self._active.discard(firing.rule)
                self._event(EventKind.FAILED, firing.rule, firing.id, failure.code.value,
                            failure.detail or failure.what)
                continue
            if not actions:
                self._active.discard(firing.rule)
                self._event(EventKind.FINISHED, firing.rule, firing.id, detail="nothing to do")
                continue
            firing = replace(firing, actions=actions)
            self._running = firing
            self._event(EventKind.DISPATCHED, firing.rule, firing.id,
                        detail="; ".join(str(a) for a in actions))
            return [firing]
        return []

    @staticmethod
    def _actions(entry: _Entry, graph: SceneGraph) -> tuple[tuple[Action, ...], Failure | None]:
        if entry.program is None:
            return entry.rule.actions, None
        result = run(entry.program, graph, entry.rule.trigger)
        return result.actions, result.failure

    def finished(self, firing_id: int, error: ErrorCode | Failure | None = None) -> bool:
        """The dispatcher finished a firing's actions (error: why it failed); False if unknown."""
        f = self._running
        if f is None or f.id != firing_id:
            return False
        self._running = None
        self._active.discard(f.rule)
        if error is None:
            self._event(EventKind.FINISHED, f.rule, f.id)
        else:
            code = error.code if isinstance(error, Failure) else error
            what = error.detail or error.what if isinstance(error, Failure) else ""
            self._event(EventKind.FAILED, f.rule, f.id, code.value, what)
        self._flush()
        return True

    def cancel(self, reason: str = "stopped") -> list[Firing]:
        """Drop every queued firing (the person said stop); the running one is the caller's."""
        dropped, self._queue = self._queue, []
        for f in dropped:
            self._active.discard(f.rule)
            self._event(EventKind.DROPPED, f.rule, f.id, ErrorCode.PREEMPTED.value, reason)
        self._flush()
        return dropped

    @property
    def running(self) -> Firing | None:
        """The firing whose actions the dispatcher is carrying out, if any."""
        return self._running

    def pending(self) -> list[Firing]:
        """Queued firings in the order they would be dispatched."""
        return sorted(self._queue, key=self._priority)

    def _priority(self, f: Firing) -> tuple[int, int]:
        """Queue order: the rule's current order (0 first), then first fired first."""
        entry = self._rules.get(f.rule)
        return (entry.rule.order if entry else len(self._order), f.id)

    def drain_events(self) -> list[RuleEvent]:
        """Events since the last drain (for feedback: speech, the UI, scenario results)."""
        out, self._unread = self._unread, []
        return out

    # -- bookkeeping ----------------------------------------------------------------------
    def _entry(self, name: str) -> _Entry:
        try:
            return self._rules[name]
        except KeyError:
            raise KeyError(f"no rule named {name!r}") from None

    def _ordered(self) -> list[_Entry]:
        """The entries in priority order (cached until the order changes)."""
        if self._ordered_cache is None:
            self._ordered_cache = [self._rules[n] for n in self._order]
        return self._ordered_cache

    def _renumber(self) -> None:
        self._ordered_cache = None
        for i, n in enumerate(self._order):
            e = self._rules[n]
            if e.rule.order != i:
                e.rule = e.rule.with_(order=i)
                self._dirty_rules.add(n)

    def _touch(self, name: str, state: bool = False) -> None:
        self._dirty_rules.add(name)
        if state:
            self._dirty_states.add(name)

    def _drop_queued(self, name: str, reason: str) -> None:
        for f in [f for f in self._queue if f.rule == name]:
            self._queue.remove(f)
            self._active.discard(name)
            self._event(EventKind.DROPPED, name, f.id, detail=reason)

    def _event(self, kind: EventKind, rule: str, firing: int | None = None,
               error: str | None = None, detail: str = "") -> None:
        ev = RuleEvent(kind, rule, self._now_s, firing, error, detail)
        self.events.append(ev)
        self._unread.append(ev)
        self._new_events.append(ev)

    def _flush(self) -> None:
        """Write what changed since the last flush in one transaction."""
        if self.store is None:
            self._dirty_rules.clear()
            self._dirty_states.clear()
            self._deleted.clear()
            self._new_events.clear()
            return
        if not (self._dirty_rules or self._dirty_states or self._deleted or self._new_events):
            return
        rules = [self._rules[n].rule for n in self._dirty_rules if n in self._rules]
        states = {n: self._rules[n].state.to_json() for n in self._dirty_states
                  if n in self._rules}
        states.update({n: self._rules[n].state.to_json() for n in self._dirty_rules
                       if n in self._rules and n not in states})
        self.store.write(rules=rules, deleted=self._deleted - self._rules.keys(),
                         states=states, events=self._new_events)
        self._dirty_rules.clear()
        self._dirty_states.clear()
        self._deleted.clear()
        self._new_events = []


def _first_due(trig: NoTrigger | TimeTrigger, t: float) -> float:
    if isinstance(trig, NoTrigger):
        return t
    if trig.after_s is not None:
        return t + trig.after_s
    if trig.every_s is not None:
        return t + trig.every_s
    return next_time_of_day(trig, t)
