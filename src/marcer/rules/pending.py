"""What the rule store could not write yet, merged so one retry writes it all, and why the
write failed, as data."""

from __future__ import annotations

import errno
import os
import sqlite3
from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any

from marcer.rules.model import Rule, RuleEvent

_READ_ONLY_ERRNOS = {errno.EROFS, errno.EACCES, errno.EPERM}
_FULL_ERRNOS = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT}
_SQLITE_READONLY, _SQLITE_FULL = 8, 13
"""Primary SQLite result codes (the low byte of an extended code)."""


class FaultKind(StrEnum):
    """Why the store cannot save; the value is the word the robot says about the folder."""

    READ_ONLY = "read-only"
    FULL = "full"


@dataclass(frozen=True)
class StoreFault:
    """A write the store could not make: why, where, and the error for the log."""

    kind: FaultKind
    path: Path
    """The database file."""
    detail: str


def classify(path: Path, exc: Exception) -> StoreFault:
    """Why a write to the store at path failed.

    SQLite reports most failed writes as a bare I/O error, whatever the cause (an immutable
    file and a file-size limit both give SQLITE_IOERR_WRITE), so a file or folder that
    refuses to open for writing means read-only, and a write that fails although everything
    opens means there is no room (disk, quota or file-size limit)."""
    code = getattr(exc, "sqlite_errorcode", None)
    number = getattr(exc, "errno", None)
    if (code is not None and code & 0xFF == _SQLITE_READONLY) or number in _READ_ONLY_ERRNOS:
        kind = FaultKind.READ_ONLY
    elif (code is not None and code & 0xFF == _SQLITE_FULL) or number in _FULL_ERRNOS:
        kind = FaultKind.FULL
    else:
        kind = FaultKind.READ_ONLY if _refuses_writing(path) else FaultKind.FULL
    return StoreFault(kind, path, f"{type(exc).__name__}: {exc}")


def _refuses_writing(path: Path) -> bool:
    """Whether the folder or a store file cannot be opened for writing right now."""
    if not os.access(path.parent, os.W_OK):  # a read-only mount refuses even root
        return True
    for p in (path, path.with_name(path.name + "-wal"), path.with_name(path.name + "-journal")):
        try:
            os.close(os.open(p, os.O_WRONLY))
        except FileNotFoundError:
            continue
        except OSError as exc:
            if exc.errno in _READ_ONLY_ERRNOS:
                return True
    return False


WRITE_ERRORS = (sqlite3.OperationalError, OSError)
"""What a failed write raises: SQLite's I/O, read-only and full errors, or the OS's."""


@dataclass
class Pending:
    """Changes not yet written, merged so applying them once equals applying each in turn."""

    rules: dict[str, Rule] = field(default_factory=dict)
    deleted: set[str] = field(default_factory=set)
    states: dict[str, dict[str, Any]] = field(default_factory=dict)
    events: list[RuleEvent] = field(default_factory=list)
    meta: dict[str, str | None] = field(default_factory=dict)
    """Meta values to set; None deletes the key."""
    durable: bool = False

    def add(self, rules: Iterable[Rule], deleted: Iterable[str],
            states: dict[str, dict[str, Any]], events: Iterable[RuleEvent],
            meta: dict[str, str | None], durable: bool) -> None:
        """Merge one write after what is already pending (a write deletes, then upserts)."""
        gone = set(deleted)
        for name in gone:
            # Deleting drops the rule and its state, whatever earlier writes upserted.
            self.rules.pop(name, None)
            self.states.pop(name, None)
        self.deleted |= gone
        self.rules.update((r.name, r) for r in rules)
        self.states.update(states)
        self.events.extend(events)
        self.meta.update(meta)
        self.durable = self.durable or durable

    def __bool__(self) -> bool:
        return bool(self.rules or self.deleted or self.states or self.events or self.meta)
