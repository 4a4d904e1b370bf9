"""The data folder turns read-only or full under a running System: it says so once, keeps
ticking, still carries out goals, and saves the rule changes it kept once writing works.

The faults are real. Read-only: `chattr +i` on the database files, which refuses writes even
to root. Full: the System runs in a subprocess under a file-size limit (RLIMIT_FSIZE, which
binds root too), so the kernel refuses every write past 64 KiB: the database's log is larger
already, while the task planner's scratch files stay below it.
"""

from __future__ import annotations

import json
import logging
import shutil
import sqlite3
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

from marcer.config import Settings
from marcer.errors import ErrorCode, sentence
from marcer.rules.model import EventKind, Rule, RuleEvent
from marcer.rules.pending import FaultKind, StoreFault
from marcer.rules.store import FILENAME, RuleStore, StoreError
from marcer.scene.spec import load_scene
from marcer.system import STORAGE_BACK, System
from tests.conftest import SCENES

START = "2026-12-14 08:30"
RULE = "when the cheezit is in zone 1, move it to the top shelf"
RULE_NAME = "cheezit_to_top_shelf"
GOAL = "move the sponge to the left table"
"""The sponge starts on the right table, so the goal needs a real pick and place."""
READ_ONLY = sentence(ErrorCode.STORAGE_FAILED, "read-only")
FULL = sentence(ErrorCode.STORAGE_FAILED, "full")
LIMIT_B = 64 * 1024
"""The full test's file-size limit: below the end of the store's write-ahead log."""


def _enabled_on_disk(path: Path) -> bool:
    """The stored rule's on/off flag as the file holds it now, read without writing."""
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        row = db.execute("SELECT data FROM rules WHERE name=?", (RULE_NAME,)).fetchone()
    return bool(json.loads(row[0])["enabled"])


@contextmanager
def _immutable(paths: list[Path]) -> Iterator[None]:
    subprocess.run(["chattr", "+i", *map(str, paths)], check=True)
    try:
        yield
    finally:  # always lift it, or the temp folder cannot be removed
        subprocess.run(["chattr", "-i", *map(str, paths)], check=True)


needs_chattr = pytest.mark.skipif(
    shutil.which("chattr") is None,
    reason="chattr (Debian package e2fsprogs) is not installed, so the read-only fault "
           "cannot be made real")


def _store_files(path: Path) -> list[Path]:
    return [p for p in (path, path.with_name(FILENAME + "-wal"),
                        path.with_name(FILENAME + "-journal")) if p.exists()]


def _rule(name: str, enabled: bool = True) -> Rule:
    return Rule.from_json({"name": name, "enabled": enabled, "actions": [["wave"]],
                           "trigger": {"class": "time", "after_s": 60}})


@needs_chattr
def test_pending_writes_merge_in_order(tmp_path: Path) -> None:
    """Writes that fail are kept and later written as if each had gone through in turn."""
    path = tmp_path / FILENAME
    store, other = RuleStore(path), RuleStore(path)
    store.write(rules=[_rule("a")])
    faults: list[StoreFault | None] = []
    store.on_fault(faults.append)
    with _immutable(_store_files(path)):
        assert not store.write(rules=[_rule("b")], states={"b": {"phase": 1}})
        assert not store.write(deleted=["a", "b"])
        assert not store.write(rules=[_rule("a", enabled=False)], states={"a": {"phase": 2}},
                               events=[RuleEvent(EventKind.DISABLED, "a", 1.0)])
        assert not store.set_meta("pending_draft", "c")
        assert not other.write(rules=[_rule("lost")])
        with pytest.raises(StoreError, match="cannot save the rule changes"):
            other.close()  # closing with changes unsaved is loud, never silent
    assert [f and f.kind for f in faults] == [FaultKind.READ_ONLY]
    assert store.flush()
    assert [f and f.kind for f in faults] == [FaultKind.READ_ONLY, None]
    store.close()
    with RuleStore(path) as fresh:
        rules, states = fresh.load()
        assert [(r.name, r.enabled) for r in rules] == [("a", False)]
        assert states == {"a": {"phase": 2}}
        assert fresh.get_meta("pending_draft") == "c"
        assert [(e.kind, e.rule) for e in fresh.events()] == [(EventKind.DISABLED, "a")]


@needs_chattr
def test_read_only_data_dir(tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    path = tmp_path / FILENAME
    store = RuleStore(path)
    system = System(load_scene(SCENES / "kitchen.yaml"),
                    Settings(start_time=START, data_dir=tmp_path), rule_store=store)
    try:
        system.say(RULE)
        system.say("yes", approval=True)
        assert _enabled_on_disk(path)
        with caplog.at_level(logging.WARNING, logger="marcer.rules"), \
                _immutable(_store_files(path)):
            system.say("disable the cheezit rule")
            assert not system.rules.get(RULE_NAME).enabled  # the rule itself is off now
            system.advance(3.0)  # every retry fails again, silently
            assert system.replies.count(READ_ONLY) == 1, system.replies
            assert store.fault is not None and store.fault.path == path
            assert _enabled_on_disk(path)  # the change really was not written
            assert not system.relations().on("sponge", "left table")
            system.say(GOAL)
            assert system.run_until_idle(120.0)
            assert system.outcome.error is None, system.replies
            assert system.relations().on("sponge", "left table")
            assert system.replies.count(READ_ONLY) == 1
        warnings = [r for r in caplog.records if r.name == "marcer.rules"]
        assert len(warnings) == 1 and "read-only" in warnings[0].getMessage()
        system.advance(1.5)  # the next retry finds the folder writable
        assert store.fault is None
        assert system.replies.count(STORAGE_BACK) == 1
    finally:
        system.close()
        store.close()
    with RuleStore(path) as fresh:
        rules, _ = fresh.load()
        assert [(r.name, r.enabled) for r in rules] == [(RULE_NAME, False)]


_CHILD = f"""
import json, resource, signal, sqlite3, sys
from pathlib import Path
from marcer.config import Settings
from marcer.rules.store import FILENAME, RuleStore
from marcer.scene.spec import load_scene
from marcer.system import System

folder, scene = Path(sys.argv[1]), Path(sys.argv[2])
store = RuleStore(folder / FILENAME)
system = System(load_scene(scene), Settings(start_time={START!r}, data_dir=folder),
                rule_store=store)
system.say({RULE!r})
system.say("yes", approval=True)
assert (folder / (FILENAME + "-wal")).stat().st_size > {LIMIT_B}, "the limit would not bite"
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a failed write, not a killed process
soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
resource.setrlimit(resource.RLIMIT_FSIZE, ({LIMIT_B}, hard))
system.say("disable the cheezit rule")
system.advance(3.0)
out = {{"kind": store.fault and str(store.fault.kind), "during": list(system.replies),
        "before_goal": system.relations().on("sponge", "left table")}}
with sqlite3.connect(f"file:{{folder / FILENAME}}?mode=ro", uri=True) as db:
    out["on_disk"] = json.loads(db.execute("SELECT data FROM rules").fetchone()[0])["enabled"]
system.say({GOAL!r})
out["idle"] = system.run_until_idle(120.0)
out["error"] = system.outcome.error
out["after_goal"] = system.relations().on("sponge", "left table")
out["replies_after_goal"] = list(system.replies)
resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
system.advance(1.5)
out["fault_after"] = store.fault and str(store.fault.kind)
out["replies"] = list(system.replies)
system.close()
store.close()
print(json.dumps(out))
"""


def test_full_data_dir(tmp_path: Path) -> None:
    proc = subprocess.run([sys.executable, "-c", _CHILD, str(tmp_path),
                           str(SCENES / "kitchen.yaml")],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out: dict[str, Any] = json.loads(proc.stdout.splitlines()[-1])
    assert "cannot save (full" in proc.stderr  # the marcer.rules warning, once
    assert proc.stderr.count("cannot save (") == 1, proc.stderr[-3000:]
    assert out["kind"] == "full"
    assert out["during"].count(FULL) == 1, out["during"]
    assert out["on_disk"] is True  # the change really was not written
    assert out["before_goal"] is False
    assert out["idle"] and out["error"] is None and out["after_goal"] is True, out
    assert out["replies_after_goal"].count(FULL) == 1
    assert out["fault_after"] is None
    assert out["replies"].count(STORAGE_BACK) == 1
    with RuleStore(tmp_path / FILENAME) as fresh:
        rules, _ = fresh.load()
        assert [(r.name, r.enabled) for r in rules] == [(RULE_NAME, False)]
