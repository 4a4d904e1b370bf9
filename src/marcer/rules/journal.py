"""The Rule Monitor's journal: its events, and what changed since the last write to the store.

Editing and the tick record here what they changed (a rule, its timer state, a deletion)
and every event; `flush` writes all of it in one store transaction, so a crash leaves the
store at the last flush, never half-way through a change. The latest events are also kept
in memory for feedback (speech, the UI, scenario results).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from typing import Protocol

from marcer.rules.model import EventKind, Rule, RuleEvent
from marcer.rules.store import RuleStore
from marcer.rules.timers import RuleState


class Kept(Protocol):
    """A rule as the monitor keeps it: the rule and its timer and zone phase."""

    @property
    def rule(self) -> Rule:
        """The rule itself."""

    @property
    def state(self) -> RuleState:
        """Its timer and zone phase."""


class Journal:
    """Events and unsaved changes, written to the store (if any) one transaction a flush."""

    def __init__(self, store: RuleStore | None = None, keep_events: int = 2000,
                 log_cap: int | None = None, prune_every_s: float = 600.0):
        """keep_events: held in memory; log_cap: kept in the store, pruned every prune_every_s."""
        self.store = store
        self.log_cap = log_cap
        self.prune_every_s = prune_every_s
        self.now_s = 0.0
        """The latest tick's simulated time: events and new rules are stamped with it."""
        self.events: deque[RuleEvent] = deque(maxlen=keep_events)
        """The latest events (the store keeps them all)."""
        self._unread: deque[RuleEvent] = deque(maxlen=keep_events)
        self._pruned_s: float | None = None
        """When the store's event log was last pruned (simulated s); None: not yet."""
        self._rules: set[str] = set()
        self._states: set[str] = set()
        self._deleted: set[str] = set()
        self._new_events: list[RuleEvent] = []

    # -- recording ------------------------------------------------------------------------
    def record(self, kind: EventKind, rule: str, firing: int | None = None,
               error: str | None = None, detail: str = "") -> RuleEvent:
        """Log one event now (in memory, and for the next flush)."""
        ev = RuleEvent(kind, rule, self.now_s, firing, error, detail)
        self.events.append(ev)
        self._unread.append(ev)
        self._new_events.append(ev)
        return ev

    def changed(self, name: str, state: bool = False) -> None:
        """A rule changed (and, with state, its timer state too): save it at the next flush."""
        self._rules.add(name)
        if state:
            self._states.add(name)

    def state_changed(self, name: str) -> None:
        """Only a rule's timer or zone phase changed."""
        self._states.add(name)

    def deleted(self, name: str) -> None:
        """A rule went (removed, or renamed away from this name)."""
        self._deleted.add(name)
        self._states.discard(name)

    def drain(self) -> list[RuleEvent]:
        """Events since the last drain."""
        out = list(self._unread)
        self._unread.clear()
        return out

    # -- writing --------------------------------------------------------------------------
    def flush(self, kept: Mapping[str, Kept], durable: bool = True) -> None:
        """Write what changed since the last flush in one transaction (kept: the rules now)."""
        if self.store is None:
            self._clear()
            return
        if not (self._rules or self._states or self._deleted or self._new_events):
            return
        rules = [kept[n].rule for n in self._rules if n in kept]
        # A changed rule is written with its state, so the two always agree in the store.
        states = {n: kept[n].state.to_json() for n in self._states | self._rules if n in kept}
        self.store.write(rules=rules, deleted=self._deleted - kept.keys(), states=states,
                         events=self._new_events, durable=durable)
        self._clear()

    def _clear(self) -> None:
        self._rules.clear()
        self._states.clear()
        self._deleted.clear()
        self._new_events = []

    def prune(self, now_s: float) -> None:
        """Cut the store's event log to log_cap, at most once per prune_every_s."""
        if self.store is None or self.log_cap is None:
            return
        if self._pruned_s is not None and now_s - self._pruned_s < self.prune_every_s:
            return
        self._pruned_s = now_s
        self.store.prune_events(self.log_cap)
