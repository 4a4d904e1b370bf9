"""Rule persistence: one SQLite file (WAL) with the rules, their timer / zone state and the
event log. Every write is one transaction, so a crash loses nothing that was committed.

A write that fails (the data folder read-only or full) does not raise: its changes stay
pending and go out with the next write, and the fault is reported to `on_fault` callbacks
once when saving stops working and once when it works again."""

from __future__ import annotations

import json
import logging
import sqlite3
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import TracebackType
from typing import Any

from marcer.config import Settings
from marcer.rules.model import EventKind, Rule, RuleEvent
from marcer.rules.pending import WRITE_ERRORS, Pending, StoreFault, classify

log = logging.getLogger("marcer.rules")

FILENAME = "rules.sqlite3"
SCHEMA_VERSION = "1"
_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS rules (
    name TEXT PRIMARY KEY, position INTEGER NOT NULL, data TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS rule_state (name TEXT PRIMARY KEY, data TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS events (
    id INTEGER PRIMARY KEY AUTOINCREMENT, time_s REAL NOT NULL, kind TEXT NOT NULL,
    rule TEXT NOT NULL, firing INTEGER, error TEXT, detail TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS events_rule ON events (rule, id);
CREATE INDEX IF NOT EXISTS events_firing ON events (firing);
"""
_CLOSED = ("finished", "failed", "dropped")
"""Event kinds that end a firing; a fired one with none of these was cut off by a crash."""


class StoreError(RuntimeError):
    """The rule store cannot be opened or read (not a database, a newer schema, ...)."""


def default_path(settings: Settings | None = None) -> Path:
    """Where the rule store lives: `rules.sqlite3` under the data directory."""
    return (settings or Settings()).data_dir / FILENAME


class RuleStore:
    """Rules, their state and the event log in one SQLite file."""

    def __init__(self, path: str | Path, *, shared: bool = False):
        """Open (or create) the store; shared lets several threads use it, one at a time."""
        self.path = Path(path)
        self.fault: StoreFault | None = None
        """Why the last write failed; None while saving works."""
        self._pending = Pending()
        self._listeners: list[Callable[[StoreFault | None], None]] = []
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            # Autocommit mode: transactions are opened explicitly in `transaction()`.
            self._db = sqlite3.connect(self.path, isolation_level=None, timeout=10.0,
                                       check_same_thread=not shared)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._sync = ""
            self._set_sync(durable=True)
            # CREATE ... IF NOT EXISTS is idempotent; executescript commits on its own.
            self._db.executescript(_SCHEMA)
            with self.transaction() as db:
                row = db.execute("SELECT value FROM meta WHERE key='schema'").fetchone()
                if row is None:
                    db.execute("INSERT INTO meta VALUES ('schema', ?)", (SCHEMA_VERSION,))
                elif row[0] != SCHEMA_VERSION:
                    raise StoreError(f"{self.path}: rule store schema {row[0]}, "
                                     f"this version reads {SCHEMA_VERSION}")
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: {exc}") from None

    @classmethod
    def open(cls, settings: Settings | None = None) -> RuleStore:
        """The store under the configured data directory."""
        return cls(default_path(settings))

    @contextmanager
    def transaction(self) -> Iterator[sqlite3.Connection]:
        """One atomic write: everything inside commits together or not at all."""
        self._db.execute("BEGIN IMMEDIATE")
        try:
            yield self._db
            self._db.execute("COMMIT")
        except BaseException:
            if self._db.in_transaction:  # SQLite rolls back by itself after an I/O error
                self._db.execute("ROLLBACK")
            raise

    def _set_sync(self, durable: bool) -> None:
        # FULL: the commit is on disk before it returns (survives power loss). NORMAL (in WAL
        # mode): survives any crash of the process; a power cut may roll back the last few
        # commits, never corrupt. Per-tick timer / zone state uses NORMAL so that no tick
        # waits for an fsync; changes the person asked for use FULL.
        mode = "FULL" if durable else "NORMAL"
        if mode != self._sync:
            self._db.execute(f"PRAGMA synchronous={mode}")
            self._sync = mode

    def on_fault(self, callback: Callable[[StoreFault | None], None]
                 ) -> Callable[[StoreFault | None], None]:
        """Call back with the fault when saving stops working, and with None when it works."""
        self._listeners.append(callback)
        return callback

    def write(self, *, rules: Iterable[Rule] = (), deleted: Iterable[str] = (),
              states: dict[str, dict[str, Any]] | None = None,
              events: Iterable[RuleEvent] = (), durable: bool = True) -> bool:
        """Save rules (upsert), delete rules, save states and append events, atomically,
        with whatever earlier writes left pending; False if it is still pending."""
        self._pending.add(rules, deleted, states or {}, events, {}, durable)
        return self.flush()

    def flush(self) -> bool:
        """Try to write what is pending; True when nothing is left to write."""
        if not self._pending:
            return True
        p = self._pending
        try:
            self._set_sync(p.durable)
            with self.transaction() as db:
                _apply(db, p)
        except WRITE_ERRORS as exc:
            self._failed(exc)
            return False
        self._pending = Pending()
        if self.fault is not None:
            log.warning("%s: saving works again; the pending changes are written", self.path)
            self._report(None)
        return True

    def _failed(self, exc: Exception) -> None:
        fault = classify(self.path, exc)
        if self.fault is None:
            log.warning("%s: cannot save (%s, %s); keeping the changes to retry",
                        fault.path, fault.kind, fault.detail)
            self._report(fault)
        else:  # every retry fails the same way: said once above, not once per tick
            log.debug("%s: still cannot save (%s)", fault.path, fault.detail)
            self.fault = fault

    def _report(self, fault: StoreFault | None) -> None:
        self.fault = fault
        for callback in self._listeners:
            callback(fault)

    def load(self) -> tuple[list[Rule], dict[str, dict[str, Any]]]:
        """Every rule in priority order, and each rule's saved state."""
        try:
            rows = self._db.execute("SELECT data FROM rules ORDER BY position, name").fetchall()
            states = dict(self._db.execute("SELECT name, data FROM rule_state").fetchall())
            rules = [Rule.from_json(json.loads(r[0])) for r in rows]
        except (sqlite3.DatabaseError, ValueError, KeyError, TypeError) as exc:
            raise StoreError(f"{self.path}: cannot read the rules: {exc}") from None
        return rules, {n: json.loads(s) for n, s in states.items()}

    def events(self, limit: int = 100, rule: str | None = None) -> list[RuleEvent]:
        """The latest events (oldest first), optionally of one rule."""
        where, args = ("WHERE rule=?", [rule]) if rule else ("", [])
        rows = self._db.execute(
            f"SELECT time_s, kind, rule, firing, error, detail FROM events {where} "
            "ORDER BY id DESC LIMIT ?", [*args, int(limit)]).fetchall()
        return [RuleEvent(EventKind(k), r, t, f, e, d) for t, k, r, f, e, d in reversed(rows)]

    def last_firing_id(self) -> int:
        """The highest firing id in the log (firing ids stay unique across restarts)."""
        row = self._db.execute("SELECT MAX(firing) FROM events").fetchone()
        return int(row[0] or 0)

    def open_firings(self) -> list[tuple[str, int]]:
        """(rule, firing id) of every firing that was fired but never ended, oldest first."""
        marks = ",".join("?" * len(_CLOSED))
        rows = self._db.execute(
            "SELECT f.firing, (SELECT rule FROM events l WHERE l.firing = f.firing "
            "ORDER BY l.id DESC LIMIT 1) FROM events f WHERE f.kind = 'fired' AND NOT EXISTS "
            f"(SELECT 1 FROM events c WHERE c.firing = f.firing AND c.kind IN ({marks})) "
            "ORDER BY f.id", _CLOSED).fetchall()
        return [(str(rule), int(firing)) for firing, rule in rows]

    def get_meta(self, key: str) -> str | None:
        """A value kept beside the rules (the pending draft), or None."""
        row = self._db.execute("SELECT value FROM meta WHERE key=?", (key,)).fetchone()
        return None if row is None else str(row[0])

    def set_meta(self, key: str, value: str | None) -> bool:
        """Keep (or with None, forget) a value beside the rules, durably; False if pending."""
        self._pending.add((), (), {}, (), {key: value}, durable=True)
        return self.flush()

    def prune_events(self, keep: int = 100_000) -> int:
        """Delete all but the latest `keep` events; return how many were deleted."""
        if self.fault is not None:  # housekeeping waits until the pending changes are out
            return 0
        try:
            with self.transaction() as db:
                cur = db.execute("DELETE FROM events WHERE id <= (SELECT MAX(id) FROM events)"
                                 " - ?", (int(keep),))
                return int(cur.rowcount)
        except WRITE_ERRORS as exc:
            self._failed(exc)
            return 0

    def count_events(self) -> int:
        """How many events the log holds."""
        return int(self._db.execute("SELECT COUNT(*) FROM events").fetchone()[0])

    def close(self) -> None:
        """Write what is pending and close the file; StoreError if changes could not be saved."""
        saved = self.flush()
        self._db.close()
        if not saved:
            raise StoreError(f"{self.path}: cannot save the rule changes "
                             f"({self.fault.detail if self.fault else 'unknown error'})")

    def __enter__(self) -> RuleStore:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        try:
            self.close()
        except StoreError:
            if exc is None:  # an exception already on its way out says more
                raise


def _apply(db: sqlite3.Connection, p: Pending) -> None:
    """Write pending changes inside an open transaction: deletes first, then upserts."""
    for name in p.deleted:
        db.execute("DELETE FROM rules WHERE name=?", (name,))
        db.execute("DELETE FROM rule_state WHERE name=?", (name,))
    db.executemany(
        "INSERT INTO rules (name, position, data) VALUES (?, ?, ?) ON CONFLICT(name) "
        "DO UPDATE SET position=excluded.position, data=excluded.data",
        [(r.name, r.order, json.dumps(r.to_json())) for r in p.rules.values()])
    db.executemany(
        "INSERT INTO rule_state (name, data) VALUES (?, ?) ON CONFLICT(name) "
        "DO UPDATE SET data=excluded.data",
        [(n, json.dumps(s)) for n, s in p.states.items()])
    db.executemany(
        "INSERT INTO events (time_s, kind, rule, firing, error, detail) "
        "VALUES (?, ?, ?, ?, ?, ?)",
        [(e.time_s, str(e.kind), e.rule, e.firing, e.error, e.detail) for e in p.events])
    for key, value in p.meta.items():
        if value is None:
            db.execute("DELETE FROM meta WHERE key=?", (key,))
        else:
            db.execute("INSERT INTO meta VALUES (?, ?) ON CONFLICT(key) "
                       "DO UPDATE SET value=excluded.value", (key, value))
