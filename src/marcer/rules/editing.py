"""The Rule Monitor's rules: kept in priority order, added, removed, switched, renamed, moved.

Each edit changes the rules in memory, records its event and marks what changed in the
journal; the monitor flushes the journal after it (one transaction an edit). Every
program is validated by the sandbox when added, and again when loaded from the store.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from marcer.errors import ErrorCode
from marcer.rules.journal import Journal
from marcer.rules.model import EventKind, Rule
from marcer.rules.sandbox import Program, UnsafeRuleError, validate
from marcer.rules.timers import RuleState, Watchlist

log = logging.getLogger("marcer.rules")


@dataclass(eq=False)  # hashed by identity: the Watchlist's key, and it survives a rename
class Entry:
    """One rule as the monitor keeps it, with its checked program and timer state."""

    rule: Rule
    program: Program | None
    """The validated program; None for a rule of plain actions, or one the sandbox refused."""
    state: RuleState

    pos: int = 0
    """Index in priority order (set by `RuleSet.ordered`): a tick evaluates rules by it."""


def position(entry: Entry) -> int:
    """An entry's index in priority order (a sort key)."""
    return entry.pos


def refused(rule: str, exc: UnsafeRuleError) -> None:
    """Log the sandbox refusing a rule's program, naming the rule and the reason."""
    log.warning("rule %s: program refused by the sandbox (%s): %s", rule,
                ErrorCode.UNSAFE_RULE.value, exc,
                extra={"rule": rule, "code": ErrorCode.UNSAFE_RULE, "line": exc.line})


class RuleSet:
    """Rules by name in priority order (0 first), with the watchlist of the enabled ones."""

    def __init__(self, journal: Journal):
        self.journal = journal
        self.entries: dict[str, Entry] = {}
        self._order: list[str] = []
        self._ordered: list[Entry] | None = None
        self.watch: Watchlist[Entry] = Watchlist()
        """The enabled rules by what can make them fire (edits keep it; the tick reads it)."""

    def load(self, rules: list[Rule], states: dict[str, dict[str, object]]) -> None:
        """Take the rules and timer states read from the store, in their stored order."""
        for rule in rules:
            # Stored programs were validated when added; validate again (never trust a file).
            # One that no longer passes is kept, disabled, so it can be seen and fixed.
            program = None
            try:
                program = validate(rule.source) if rule.source else None
            except UnsafeRuleError as exc:
                refused(rule.name, exc)
                rule = rule.with_(enabled=False)
                self.journal.changed(rule.name)
                self.journal.record(EventKind.DISABLED, rule.name,
                                    error=ErrorCode.UNSAFE_RULE.value, detail=str(exc))
            state = RuleState.from_json(states[rule.name]) if rule.name in states else RuleState()
            entry = self.entries[rule.name] = Entry(rule, program, state)
            self._order.append(rule.name)
            if rule.enabled:
                self.watch.watch(entry, rule.trigger)
        self._ordered = None

    # -- edits ----------------------------------------------------------------------------
    def add(self, rule: Rule, position: int | None = None, now_s: float | None = None) -> Rule:
        """Validate and add a rule (last, or at a position); raises UnsafeRuleError, ValueError."""
        if rule.name in self.entries:
            raise ValueError(f"there is already a rule named {rule.name!r}")
        try:
            program = validate(rule.source) if rule.source else None
        except UnsafeRuleError as exc:
            refused(rule.name, exc)
            raise
        when = self.journal.now_s if now_s is None else now_s
        entry = self.entries[rule.name] = Entry(rule.with_(created_s=when), program, RuleState())
        if rule.enabled:
            self.watch.watch(entry, rule.trigger)
        pos = len(self._order) if position is None else max(0, min(position, len(self._order)))
        self._order.insert(pos, rule.name)
        self._renumber(pos)
        self.journal.changed(rule.name, state=True)
        described = rule.describe()
        self.journal.record(EventKind.ADDED, rule.name, detail=described)
        log.info("rule %s added at position %d: %s", rule.name, pos, described,
                 extra={"rule": rule.name})
        return self.get(rule.name)

    def remove(self, name: str) -> Rule:
        """Delete a rule."""
        entry = self.entry(name)
        self.watch.unwatch(entry)
        del self.entries[name]
        self._order.remove(name)
        self.journal.deleted(name)
        self._renumber()
        self.journal.record(EventKind.REMOVED, name)
        log.info("rule %s removed", name, extra={"rule": name})
        return entry.rule

    def enable(self, name: str) -> Rule:
        """Enable a rule; its timers and zone baselines start afresh."""
        entry = self.entry(name)
        if not entry.rule.enabled:
            entry.rule = entry.rule.with_(enabled=True)
            entry.state = RuleState()
            self.watch.watch(entry, entry.rule.trigger)
            self.journal.changed(name, state=True)
            self.journal.record(EventKind.ENABLED, name)
            log.info("rule %s enabled", name, extra={"rule": name})
        return entry.rule

    def disable(self, name: str, reason: str = "") -> Rule:
        """Disable a rule (its queued firings are the tick's to drop)."""
        entry = self.entry(name)
        if entry.rule.enabled:
            entry.rule = entry.rule.with_(enabled=False)
            self.watch.unwatch(entry)
            self.journal.changed(name)
            self.journal.record(EventKind.DISABLED, name, detail=reason)
            log.info("rule %s disabled%s", name, f" ({reason})" if reason else "",
                     extra={"rule": name})
        return entry.rule

    def rename(self, old: str, new: str) -> Rule:
        """Give a rule a new name; raises ValueError if the new one is empty or taken."""
        entry = self.entry(old)
        if not new.strip() or new in self.entries:
            raise ValueError(f"cannot rename {old!r} to {new!r}: empty or taken")
        entry.rule = entry.rule.with_(name=new)
        self.entries[new] = self.entries.pop(old)
        self._order[self._order.index(old)] = new
        self.journal.deleted(old)
        self.journal.changed(new, state=True)
        self.journal.record(EventKind.RENAMED, new, detail=f"was {old}")
        log.info("rule %s renamed %s", old, new, extra={"rule": new})
        return entry.rule

    def reorder(self, name: str, position: int) -> Rule:
        """Move a rule to a priority position (0 = first); later rules shift down."""
        self.entry(name)
        self._order.remove(name)
        pos = max(0, min(position, len(self._order)))
        self._order.insert(pos, name)
        self._renumber()
        self.journal.record(EventKind.MOVED, name, detail=f"to position {pos}")
        log.info("rule %s moved to position %d", name, pos, extra={"rule": name})
        return self.get(name)

    # -- reading --------------------------------------------------------------------------
    def entry(self, name: str) -> Entry:
        """One rule's entry; KeyError naming it if there is none."""
        try:
            return self.entries[name]
        except KeyError:
            raise KeyError(f"no rule named {name!r}") from None

    def get(self, name: str) -> Rule:
        """One rule; KeyError if there is none by that name."""
        return self.entry(name).rule

    def rules(self) -> list[Rule]:
        """Every rule in priority order."""
        return [self.entries[n].rule for n in self._order]

    def ordered(self) -> list[Entry]:
        """The entries in priority order, each with its `pos` (cached until the order changes)."""
        if self._ordered is None:
            self._ordered = [self.entries[n] for n in self._order]
            for i, e in enumerate(self._ordered):
                e.pos = i
        return self._ordered

    def __len__(self) -> int:
        return len(self._order)

    def _renumber(self, start: int = 0) -> None:
        """Set each rule's order to its position, from `start` on (those before it hold)."""
        self._ordered = None
        for i in range(start, len(self._order)):
            n = self._order[i]
            e = self.entries[n]
            if e.rule.order != i:
                e.rule = e.rule.with_(order=i)
                self.journal.changed(n)
