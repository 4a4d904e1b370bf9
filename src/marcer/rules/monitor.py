"""The Rule Monitor: keeps the rules, watches triggers each tick, queues firings by priority.

Three parts, one job each: `editing.RuleSet` (the rules in priority order and their
edits), `ticking.Ticker` (triggers, the firing queue, running programs) and
`journal.Journal` (every event, and what changed, written to the store in one transaction).
This class puts them together: an edit or a tick goes to its part, then the journal is
flushed, durably after an edit (the person's change must survive a crash) and without
waiting for the disk after a tick. Per tick the System calls `tick(now_s, time_of_day,
graph, busy)` and dispatches the firing it returns; it reports the end of a firing's
actions with `finished(firing_id, error)`. Every change, firing, result and error is an event.
"""

from __future__ import annotations

from datetime import datetime
from typing import TYPE_CHECKING

from marcer.errors import ErrorCode, Failure
from marcer.rules.editing import RuleSet
from marcer.rules.journal import Journal
from marcer.rules.model import Rule, RuleEvent
from marcer.rules.store import RuleStore
from marcer.rules.ticking import Firing, Ticker
from marcer.rules.timers import RuleState

if TYPE_CHECKING:
    from collections import deque

    from marcer.scene.graph import SceneGraph


class RuleMonitor:
    """Rules in priority order, their timers, the firing queue and the event log."""

    def __init__(self, store: RuleStore | None = None, keep_events: int = 2000,
                 log_cap: int | None = None, prune_every_s: float = 600.0):
        """keep_events: held in memory; log_cap: kept in the store, pruned every prune_every_s."""
        self.store = store
        self._journal = Journal(store, keep_events, log_cap, prune_every_s)
        self._rules = RuleSet(self._journal)
        first_id = 1
        if store is not None:
            self._rules.load(*store.load())
            # Ids go on from the log, so a firing cut off by a crash keeps its own id.
            first_id = store.last_firing_id() + 1
        self._ticker = Ticker(self._rules, self._journal, first_id)

    @property
    def events(self) -> deque[RuleEvent]:
        """The latest events (the store keeps them all)."""
        return self._journal.events

    # -- managing rules -------------------------------------------------------------------
    def add(self, rule: Rule, position: int | None = None, now_s: float | None = None) -> Rule:
        """Validate and add a rule (last, or at a position); raises UnsafeRuleError, ValueError."""
        added = self._rules.add(rule, position, now_s)
        self._flush()
        return added

    def remove(self, name: str) -> Rule:
        """Delete a rule (its queued firing is dropped; a running one finishes)."""
        self._rules.entry(name)
        self._ticker.drop(name, "rule removed")
        removed = self._rules.remove(name)
        self._flush()
        return removed

    def enable(self, name: str) -> Rule:
        """Enable a rule; its timers and zone baselines start afresh."""
        rule = self._rules.enable(name)
        self._flush()
        return rule

    def disable(self, name: str, reason: str = "") -> Rule:
        """Disable a rule; a queued firing of it is dropped."""
        if self._rules.get(name).enabled:
            self._ticker.drop(name, "rule disabled")
        rule = self._rules.disable(name, reason)
        self._flush()
        return rule

    def rename(self, old: str, new: str) -> Rule:
        """Give a rule a new name (queued and running firings follow it)."""
        rule = self._rules.rename(old, new)
        self._ticker.rename(old, new)
        self._flush()
        return rule

    def reorder(self, name: str, position: int) -> Rule:
        """Move a rule to a priority position (0 = first); later rules shift down."""
        rule = self._rules.reorder(name, position)
        self._flush()
        return rule

    def get(self, name: str) -> Rule:
        """One rule; KeyError if there is none by that name."""
        return self._rules.get(name)

    def rules(self) -> list[Rule]:
        """Every rule in priority order."""
        return self._rules.rules()

    def describe(self, name: str) -> str:
        """The rule's human-readable description."""
        return self._rules.get(name).describe()

    def state(self, name: str) -> RuleState:
        """A rule's timer and zone phase (read it, do not change it)."""
        return self._rules.entry(name).state

    def enabled_count(self) -> int:
        """How many rules are enabled."""
        return sum(1 for e in self._rules.entries.values() if e.rule.enabled)

    def __len__(self) -> int:
        return len(self._rules)

    def __contains__(self, name: object) -> bool:
        return name in self._rules.entries

    # -- the tick -------------------------------------------------------------------------
    def tick(self, now_s: float, time_of_day: datetime, graph: SceneGraph,
             busy: bool = False) -> list[Firing]:
        """Evaluate enabled rules in order; return the firing to dispatch now (at most one)."""
        out = self._ticker.tick(now_s, time_of_day, graph, busy)
        self._flush(durable=False)
        self._journal.prune(now_s)
        return out

    def finished(self, firing_id: int, error: ErrorCode | Failure | None = None) -> bool:
        """The dispatcher finished a firing's actions (error: why it failed); False if unknown."""
        known = self._ticker.finished(firing_id, error)
        if known:
            self._flush(durable=False)
        return known

    def cancel(self, reason: str = "stopped") -> list[Firing]:
        """Drop every queued firing (the person said stop); the running one is the caller's."""
        dropped = self._ticker.cancel(reason)
        self._flush(durable=False)
        return dropped

    @property
    def running(self) -> Firing | None:
        """The firing whose actions the dispatcher is carrying out, if any."""
        return self._ticker.running

    def idle(self) -> bool:
        """No firing queued or running (the System is idle only when this holds too)."""
        return self._ticker.idle()

    def pending(self) -> list[Firing]:
        """Queued firings in the order they would be dispatched."""
        return self._ticker.pending()

    def drain_events(self) -> list[RuleEvent]:
        """Events since the last drain (for feedback: speech, the UI, scenario results)."""
        return self._journal.drain()

    def _flush(self, durable: bool = True) -> None:
        self._journal.flush(self._rules.entries, durable)
