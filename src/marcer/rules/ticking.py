"""The Rule Monitor's tick: triggers watched, firings queued by priority, programs run.

Per tick it evaluates, in order (order 0 first), the enabled rules that can fire now (the
Watchlist names them: timers due, zone rules whose objects changed; the rest would do
nothing), queues every rule whose trigger fired on its edge (a time reached, an object
entering, a dwell reached), and while the robot is not busy runs the highest-priority
queued rule's program and returns that firing for the dispatcher. `finished(firing_id,
error)` reports the end of a firing's actions; until then the rule cannot fire again.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from datetime import datetime
from typing import TYPE_CHECKING

from marcer.actions import Action
from marcer.errors import ErrorCode, Failure
from marcer.rules.editing import Entry, RuleSet, position
from marcer.rules.journal import Journal
from marcer.rules.model import EventKind, Repeat, ZoneTrigger
from marcer.rules.program import run
from marcer.rules.timers import SceneView, day_seconds, due, resume

if TYPE_CHECKING:
    from marcer.scene.graph import SceneGraph

log = logging.getLogger("marcer.rules")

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


class Ticker:
    """The firing queue over a rule set: what fired, what waits, what the dispatcher runs."""

    def __init__(self, rules: RuleSet, journal: Journal, first_id: int = 1):
        """first_id: the next firing's id (a store's ids go on from its event log)."""
        self.rules = rules
        self.journal = journal
        self._queue: list[Firing] = []
        self._running: Firing | None = None
        self._active: set[str] = set()
        """Rules with a firing queued or running: they cannot fire again until it ends."""
        self._next_id = first_id
        self._resumed = False

    def tick(self, now_s: float, time_of_day: datetime, graph: SceneGraph,
             busy: bool = False) -> list[Firing]:
        """Evaluate enabled rules in order; return the firing to dispatch now (at most one)."""
        self.journal.now_s = now_s
        t = day_seconds(time_of_day)
        if not self._resumed:
            self._resumed = True
            for name, e in self.rules.entries.items():
                if resume(e.rule.trigger, e.state, t):
                    self.journal.state_changed(name)
        view = SceneView(graph)
        watch = self.rules.watch
        self.rules.ordered()  # positions up to date
        # Only the rules that can fire now, in priority order: the rest would do nothing.
        for entry in sorted(watch.candidates(t, view), key=position):
            if graph.stale and isinstance(entry.rule.trigger, ZoneTrigger):
                # Perception stopped: a zone or dwell trigger judged on old poses would act
                # on what may no longer be there. Look again once frames come back.
                watch.watch(entry, entry.rule.trigger)
                continue
            subjects, changed = due(entry.rule.trigger, entry.state, t, view)
            watch.settle(entry, entry.rule.trigger, entry.state)
            if changed:
                self.journal.state_changed(entry.rule.name)
            if subjects is not None:
                self._fire(entry, subjects)
        if not busy and self._running is None and self._queue:
            return self._dispatch(graph)
        return []

    def _fire(self, entry: Entry, subjects: tuple[str, ...]) -> None:
        name, now_s = entry.rule.name, self.journal.now_s
        detail = ", ".join(subjects)
        if name in self._active:
            self.journal.record(EventKind.SKIPPED, name, detail="still queued or running")
            log.debug("rule %s: trigger fired again at %.2f s while its firing waits", name,
                      now_s, extra={"rule": name})
            return
        firing = Firing(self._next_id, name, now_s, subjects)
        self._next_id += 1
        self._queue.append(firing)
        self._active.add(name)
        entry.rule = entry.rule.with_(fired_s=now_s, fire_count=entry.rule.fire_count + 1)
        self.journal.changed(name)
        self.journal.record(EventKind.FIRED, name, firing.id, detail=detail)
        log.info("rule %s fired at %.2f s (firing %d): %s%s", name, now_s, firing.id,
                 entry.rule.trigger.describe(), f" [{detail}]" if detail else "",
                 extra={"rule": name, "firing": firing.id})
        if entry.rule.repeat == Repeat.ONCE:
            # Disabled at once so a crash cannot fire it twice; the queued firing stays.
            self.rules.disable(name, "fired once")

    def _dispatch(self, graph: SceneGraph) -> list[Firing]:
        """Run queued firings' programs by priority until one gives actions to dispatch."""
        for _ in range(MAX_RUNS_PER_TICK):
            if not self._queue:
                break
            firing = min(self._queue, key=self._priority)
            self._queue.remove(firing)
            entry = self.rules.entries.get(firing.rule)
            if entry is None:
                continue
            actions, failure = _actions(entry, graph)
            if failure is not None:
                self._active.discard(firing.rule)
                self.journal.record(EventKind.FAILED, firing.rule, firing.id, failure.code.value,
                                    failure.detail or failure.what)
                # The program's own interpreter refusing it is a sandbox refusal: a warning.
                level = logging.WARNING if failure.code is ErrorCode.UNSAFE_RULE else logging.INFO
                log.log(level, "rule %s: program of firing %d stopped (%s): %s", firing.rule,
                        firing.id, failure.code.value, failure.detail or failure.what,
                        extra={"rule": firing.rule, "firing": firing.id, "code": failure.code})
                continue
            if not actions:
                self._active.discard(firing.rule)
                self.journal.record(EventKind.FINISHED, firing.rule, firing.id,
                                    detail="nothing to do")
                log.info("rule %s: firing %d has nothing to do", firing.rule, firing.id,
                         extra={"rule": firing.rule, "firing": firing.id})
                continue
            firing = replace(firing, actions=actions)
            self._running = firing
            listed = "; ".join(str(a) for a in actions)
            self.journal.record(EventKind.DISPATCHED, firing.rule, firing.id, detail=listed)
            log.info("rule %s: firing %d dispatched: %s", firing.rule, firing.id, listed,
                     extra={"rule": firing.rule, "firing": firing.id})
            return [firing]
        return []

    def finished(self, firing_id: int, error: ErrorCode | Failure | None = None) -> bool:
        """The dispatcher finished a firing's actions (error: why it failed); False if unknown."""
        f = self._running
        if f is None or f.id != firing_id:
            return False
        self._running = None
        self._active.discard(f.rule)
        if error is None:
            self.journal.record(EventKind.FINISHED, f.rule, f.id)
            log.info("rule %s: firing %d finished", f.rule, f.id,
                     extra={"rule": f.rule, "firing": f.id})
        else:
            code = error.code if isinstance(error, Failure) else error
            what = error.detail or error.what if isinstance(error, Failure) else ""
            self.journal.record(EventKind.FAILED, f.rule, f.id, code.value, what)
            log.info("rule %s: firing %d failed (%s)%s", f.rule, f.id, code.value,
                     f": {what}" if what else "",
                     extra={"rule": f.rule, "firing": f.id, "code": code})
        return True

    def cancel(self, reason: str = "stopped") -> list[Firing]:
        """Drop every queued firing (the person said stop); the running one is the caller's."""
        dropped, self._queue = self._queue, []
        for f in dropped:
            self._active.discard(f.rule)
            self.journal.record(EventKind.DROPPED, f.rule, f.id, ErrorCode.PREEMPTED.value,
                                reason)
        if dropped:
            log.info("dropped %d queued rule firings (%s)", len(dropped), reason)
        return dropped

    def drop(self, name: str, reason: str) -> None:
        """Drop a rule's queued firing (it was disabled or removed); a running one finishes."""
        for f in [f for f in self._queue if f.rule == name]:
            self._queue.remove(f)
            self._active.discard(name)
            self.journal.record(EventKind.DROPPED, name, f.id, detail=reason)

    def rename(self, old: str, new: str) -> None:
        """Queued and running firings follow a renamed rule."""
        self._queue = [replace(f, rule=new) if f.rule == old else f for f in self._queue]
        if self._running is not None and self._running.rule == old:
            self._running = replace(self._running, rule=new)
        if old in self._active:
            self._active.discard(old)
            self._active.add(new)

    @property
    def running(self) -> Firing | None:
        """The firing whose actions the dispatcher is carrying out, if any."""
        return self._running

    def idle(self) -> bool:
        """No firing queued or running."""
        return not self._queue and self._running is None

    def pending(self) -> list[Firing]:
        """Queued firings in the order they would be dispatched."""
        return sorted(self._queue, key=self._priority)

    def _priority(self, f: Firing) -> tuple[int, int]:
        """Queue order: the rule's current order (0 first), then first fired first."""
        entry = self.rules.entries.get(f.rule)
        return (entry.rule.order if entry else len(self.rules), f.id)


def _actions(entry: Entry, graph: SceneGraph) -> tuple[tuple[Action, ...], Failure | None]:
    """What a rule does now: its program run against the scene, or its plain actions."""
    if entry.program is None:
        if entry.rule.source:  # stored but refused by the sandbox when loaded
            return (), Failure(ErrorCode.UNSAFE_RULE, entry.rule.name, "program refused")
        return entry.rule.actions, None
    result = run(entry.program, graph, entry.rule.trigger)
    return result.actions, result.failure
