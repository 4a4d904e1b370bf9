"""The Rule Monitor: keeps the rules, watches triggers each tick, queues firings by priority.

Per tick the System calls `tick(now_s, time_of_day, graph, busy)`; it evaluates, in order
(order 0 first), the enabled rules that can fire now (the Watchlist names them: timers due,
zone rules whose objects changed; the rest would do nothing), queues every rule whose
trigger fired on its edge (a time reached, an object entering, a dwell reached), and while
the robot is not busy runs the highest-priority queued rule's program and returns that
firing for the dispatcher. The System reports the end of a firing's actions with
`finished(firing_id, error)`; until then the rule cannot fire again. Every change, firing,
result and error is an event.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, replace
from datetime import datetime
from typing import TYPE_CHECKING

from marcer.actions import Action
from marcer.errors import ErrorCode, Failure
from marcer.rules.model import EventKind, Repeat, Rule, RuleEvent, ZoneTrigger
from marcer.rules.program import run
from marcer.rules.sandbox import Program, UnsafeRuleError, validate
from marcer.rules.store import RuleStore
from marcer.rules.timers import RuleState, SceneView, Watchlist, day_seconds, due, resume

if TYPE_CHECKING:
    from marcer.scene.graph import SceneGraph

MAX_RUNS_PER_TICK = 8
"""Rule programs run per tick at most while looking for one with actions (bounds a tick)."""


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


@dataclass(eq=False)  # hashed by identity: the Watchlist's key, and it survives a rename
class _Entry:
    rule: Rule
    program: Program | None
    state: RuleState

    pos: int = 0
    """Index in priority order (set by `_ordered`): a tick evaluates rules by it."""


def _position(entry: _Entry) -> int:
    return entry.pos


class RuleMonitor:
    """Rules in priority order, their timers, the firing queue and the event log."""

    def __init__(self, store: RuleStore | None = None, keep_events: int = 2000,
                 log_cap: int | None = None, prune_every_s: float = 600.0):
        """keep_events: held in memory; log_cap: kept in the store, pruned every prune_every_s."""
        self.store = store
        self.log_cap = log_cap
        self.prune_every_s = prune_every_s
        self._pruned_s: float | None = None
        """When the store's event log was last pruned (simulated s); None: not yet."""
        self._rules: dict[str, _Entry] = {}
        self._order: list[str] = []
        self._ordered_cache: list[_Entry] | None = None
        self._watch: Watchlist[_Entry] = Watchlist()
        self._resumed = False
        self._queue: list[Firing] = []
        self._running: Firing | None = None
        self._active: set[str] = set()
        self._next_id = 1
        self._now_s = 0.0
        self.events: deque[RuleEvent] = deque(maxlen=keep_events)
        """The latest events (the store keeps them all)."""
        self._unread: deque[RuleEvent] = deque(maxlen=keep_events)
        self._dirty_rules: set[str] = set()
        self._dirty_states: set[str] = set()
        self._deleted: set[str] = set()
        self._new_events: list[RuleEvent] = []
        if store is not None:
            self._load(store)

    def _load(self, store: RuleStore) -> None:
        rules, states = store.load()
        # Ids go on from the log, so a firing cut off by a crash keeps its own id.
        self._next_id = store.last_firing_id() + 1
        for rule in rules:
            # Stored programs were validated when added; validate again (never trust a file).
            # One that no longer passes is kept, disabled, so it can be seen and fixed.
            program = None
            try:
                program = validate(rule.source) if rule.source else None
            except UnsafeRuleError as exc:
                rule = rule.with_(enabled=False)
                self._dirty_rules.add(rule.name)
                self._event(EventKind.DISABLED, rule.name, error=ErrorCode.UNSAFE_RULE.value,
                            detail=str(exc))
            state = RuleState.from_json(states[rule.name]) if rule.name in states else RuleState()
            self._rules[rule.name] = _Entry(rule, program, state)
            self._order.append(rule.name)
            if rule.enabled:
                self._watch.watch(self._rules[rule.name], rule.trigger)
        self._ordered_cache = None

    # -- managing rules -------------------------------------------------------------------
    def add(self, rule: Rule, position: int | None = None, now_s: float | None = None) -> Rule:
        """Validate and add a rule (last, or at a position); raises UnsafeRuleError, ValueError."""
        if rule.name in self._rules:
            raise ValueError(f"there is already a rule named {rule.name!r}")
        program = validate(rule.source) if rule.source else None
        when = self._now_s if now_s is None else now_s
        entry = self._rules[rule.name] = _Entry(rule.with_(created_s=when), program, RuleState())
        if rule.enabled:
            self._watch.watch(entry, rule.trigger)
        pos = len(self._order) if position is None else max(0, min(position, len(self._order)))
        self._order.insert(pos, rule.name)
        self._renumber(pos)
        self._touch(rule.name, state=True)
        self._event(EventKind.ADDED, rule.name, detail=rule.describe())
        self._flush()
        return self.get(rule.name)

    def remove(self, name: str) -> Rule:
        """Delete a rule (its queued firing is dropped; a running one finishes)."""
        entry = self._entry(name)
        self._drop_queued(name, "rule removed")
        self._watch.unwatch(entry)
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
            self._watch.watch(entry, entry.rule.trigger)
            self._touch(name, state=True)
            self._event(EventKind.ENABLED, name)
            self._flush()
        return entry.rule

    def disable(self, name: str, reason: str = "") -> Rule:
        """Disable a rule; a queued firing of it is dropped."""
        entry = self._entry(name)
        if entry.rule.enabled:
            entry.rule = entry.rule.with_(enabled=False)
            self._watch.unwatch(entry)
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
        if not self._resumed:
            self._resumed = True
            self._dirty_states.update(n for n, e in self._rules.items()
                                      if resume(e.rule.trigger, e.state, t))
        view = SceneView(graph)
        self._ordered()  # positions up to date
        # Only the rules that can fire now, in priority order: the rest would do nothing.
        for entry in sorted(self._watch.candidates(t, view), key=_position):
            if graph.stale and isinstance(entry.rule.trigger, ZoneTrigger):
                # Perception stopped: a zone or dwell trigger judged on old poses would act
                # on what may no longer be there. Look again once frames come back.
                self._watch.watch(entry, entry.rule.trigger)
                continue
            subjects, changed = due(entry.rule.trigger, entry.state, t, view)
            self._watch.settle(entry, entry.rule.trigger, entry.state)
            if changed:
                self._dirty_states.add(entry.rule.name)
            if subjects is not None:
                self._fire(entry, subjects)
        out: list[Firing] = []
        if not busy and self._running is None and self._queue:
            out = self._dispatch(graph)
        self._flush(durable=False)
        self._prune(now_s)
        return out

    def _prune(self, now_s: float) -> None:
        """Cut the store's event log to log_cap, at most once per prune_every_s."""
        if self.store is None or self.log_cap is None:
            return
        if self._pruned_s is not None and now_s - self._pruned_s < self.prune_every_s:
            return
        self._pruned_s = now_s
        self.store.prune_events(self.log_cap)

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
            self._watch.unwatch(entry)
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
            if entry.rule.source:  # stored but refused by the sandbox when loaded
                return (), Failure(ErrorCode.UNSAFE_RULE, entry.rule.name, "program refused")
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
        self._flush(durable=False)
        return True

    def cancel(self, reason: str = "stopped") -> list[Firing]:
        """Drop every queued firing (the person said stop); the running one is the caller's."""
        dropped, self._queue = self._queue, []
        for f in dropped:
            self._active.discard(f.rule)
            self._event(EventKind.DROPPED, f.rule, f.id, ErrorCode.PREEMPTED.value, reason)
        self._flush(durable=False)
        return dropped

    @property
    def running(self) -> Firing | None:
        """The firing whose actions the dispatcher is carrying out, if any."""
        return self._running

    def idle(self) -> bool:
        """No firing queued or running (the System is idle only when this holds too)."""
        return not self._queue and self._running is None

    def pending(self) -> list[Firing]:
        """Queued firings in the order they would be dispatched."""
        return sorted(self._queue, key=self._priority)

    def _priority(self, f: Firing) -> tuple[int, int]:
        """Queue order: the rule's current order (0 first), then first fired first."""
        entry = self._rules.get(f.rule)
        return (entry.rule.order if entry else len(self._order), f.id)

    def drain_events(self) -> list[RuleEvent]:
        """Events since the last drain (for feedback: speech, the UI, scenario results)."""
        out = list(self._unread)
        self._unread.clear()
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
            for i, e in enumerate(self._ordered_cache):
                e.pos = i
        return self._ordered_cache

    def _renumber(self, start: int = 0) -> None:
        """Set each rule's order to its position, from `start` on (those before it hold)."""
        self._ordered_cache = None
        for i in range(start, len(self._order)):
            n = self._order[i]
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

    def _flush(self, durable: bool = True) -> None:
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
                         states=states, events=self._new_events, durable=durable)
        self._dirty_rules.clear()
        self._dirty_states.clear()
        self._deleted.clear()
        self._new_events = []
