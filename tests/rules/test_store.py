"""The SQLite rule store: a restart restores every rule, its flags, order and timer phase;
a process killed with SIGKILL mid-use loses nothing it had committed."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
from datetime import datetime, timedelta
from pathlib import Path

import pytest

from marcer.rules import (
    RuleMonitor,
    RuleStore,
    StoreError,
    TimeTrigger,
    ZoneTimeTrigger,
    ZoneTrigger,
)
from marcer.rules.model import Rule
from marcer.scene.graph import SceneGraph
from tests.conftest import ROOT
from tests.rules.conftest import Driver, put

START = datetime(2026, 12, 14, 8, 0)


def _rules() -> list[Rule]:
    wave = "def {n}(self):\n    self.wave()\n"
    return [
        Rule("periodic", TimeTrigger(every_s=60), source=wave.format(n="periodic")),
        Rule("later", TimeTrigger(after_s=130), source=wave.format(n="later")),
        Rule("nine", TimeTrigger(at="09:00", weekdays=(0, 2)), source=wave.format(n="nine"),
             utterance="on mondays and wednesdays at 9 wave"),
        Rule("zone", ZoneTrigger("zone 2", what="cheezit"), source=wave.format(n="zone")),
        Rule("dwell", ZoneTimeTrigger("dish area", seconds=300), source=wave.format(n="dwell"),
             description="wave when something stayed in the dish area for 5 minutes"),
    ]


def _snapshot(m: RuleMonitor) -> list[tuple[dict[str, object], dict[str, object]]]:
    return [(r.to_json(), m.state(r.name).to_json()) for r in m.rules()]


def test_restart_restores_rules_flags_order_and_timer_phase(tmp_path: Path,
                                                            kitchen: SceneGraph) -> None:
    path = tmp_path / "rules.sqlite3"
    with RuleStore(path) as store:
        m = RuleMonitor(store)
        for r in _rules():
            m.add(r)
        m.reorder("zone", 0)
        m.disable("nine")
        d = Driver(m, kitchen, start=START, step_s=0.5)
        d.tick()
        put(kitchen, "sponge", "dish area")
        put(kitchen, "cheezit", "zone 2")
        assert [f.rule for f in d.run(90.0)] == ["zone", "periodic"]
        before = _snapshot(m)
        n_events = store.count_events()
    with RuleStore(path) as store:
        m2 = RuleMonitor(store)
        assert _snapshot(m2) == before
        assert store.count_events() == n_events >= 10
        assert [e.kind for e in store.events(rule="zone")][:2] == ["added", "moved"]
        # The timers go on where they were: the clock resumes at 90 s of the same day.
        d2 = Driver(m2, kitchen, start=START + timedelta(seconds=90), step_s=0.5)
        fired = d2.run(240.0)
        # The sponge's stay began at 0.5 s (the first tick that saw it), so 300.5 s.
        assert [(f.rule, round(90 + f.time_s, 1)) for f in fired] == [
            ("periodic", 120.0), ("later", 130.0), ("periodic", 180.0), ("periodic", 240.0),
            ("periodic", 300.0), ("dwell", 300.5)]


def test_not_a_database(tmp_path: Path) -> None:
    bad = tmp_path / "rules.sqlite3"
    bad.write_text("this is not sqlite " * 100)
    with pytest.raises(StoreError):
        RuleStore(bad)


def test_wal_mode(tmp_path: Path) -> None:
    with RuleStore(tmp_path / "r.sqlite3"):
        con = sqlite3.connect(tmp_path / "r.sqlite3")
        assert con.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        con.close()


CHILD = textwrap.dedent('''
    import json, os, sys
    from datetime import datetime
    from marcer.rules import RuleMonitor, RuleStore, Rule, TimeTrigger, ZoneTrigger
    from marcer.scene.graph import SceneGraph
    from marcer.scene.spec import load_scene
    store = RuleStore(sys.argv[1])
    m = RuleMonitor(store)
    g = SceneGraph(load_scene(sys.argv[2]))
    for i in range(40):
        trig = TimeTrigger(every_s=10 + i) if i % 2 else ZoneTrigger("zone 1", category="food")
        m.add(Rule(f"rule_{i}", trig, source=f"def rule_{i}(self):\\n    self.wave()\\n"))
    for i in range(0, 40, 3):
        m.disable(f"rule_{i}")
    m.reorder("rule_39", 0)
    for k in range(20):
        m.tick(k * 0.5, datetime(2026, 12, 14, 8, 0), g, busy=True)
    snap = [[r.to_json(), m.state(r.name).to_json()] for r in m.rules()]
    print("READY " + json.dumps(snap), flush=True)
    i, parent = 0, os.getppid()
    # Keep writing until killed (rules, states, events: one transaction each); stop by
    # ourselves if orphaned or after a while, so a crashed test run leaves nothing behind.
    while i < 20000 and os.getppid() == parent:
        m.add(Rule(f"extra_{i}", TimeTrigger(every_s=5), actions=m.get("rule_1").actions or (),
                   source="def extra(self):\\n    self.ready()\\n"))
        print(f"ADDED extra_{i}", flush=True)
        m.disable(f"extra_{i}")
        i += 1
''')


def test_sigkill_mid_use_then_restart_restores_everything(tmp_path: Path) -> None:
    path = tmp_path / "rules.sqlite3"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(path),
                             str(ROOT / "examples" / "scenes" / "kitchen.yaml")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    assert proc.stdout is not None
    try:
        line = proc.stdout.readline()
        assert line.startswith("READY "), line + (proc.stderr.read() if proc.stderr else "")
        snap = json.loads(line[len("READY "):])
        added = [proc.stdout.readline().split()[-1] for _ in range(30)]
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    assert proc.returncode == -signal.SIGKILL
    con = sqlite3.connect(path)
    assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    con.close()
    with RuleStore(path) as store:
        m = RuleMonitor(store)
        restored = [[r.to_json(), m.state(r.name).to_json()] for r in m.rules()]
        assert restored[:40] == snap  # the first 40 rules, their flags, order and timers
        extras = [r.name for r in m.rules()[40:]]
        # Every add the child reported is there (committed = durable), in order.
        assert extras[:len(added)] == added
        assert len(extras) <= len(added) + 1
        assert store.count_events() >= 40 + len(added)


def test_prune_events(tmp_path: Path) -> None:
    with RuleStore(tmp_path / "r.sqlite3") as store:
        m = RuleMonitor(store)
        for i in range(10):
            m.add(Rule(f"r{i}", TimeTrigger(every_s=1),
                       source=f"def r{i}(self):\n    self.wave()\n"))
        assert store.count_events() == 10
        assert store.prune_events(keep=3) == 7
        assert [e.rule for e in store.events()] == ["r7", "r8", "r9"]


def test_a_tampered_store_cannot_smuggle_a_program_in(tmp_path: Path,
                                                      kitchen: SceneGraph) -> None:
    path = tmp_path / "r.sqlite3"
    with RuleStore(path) as store:
        RuleMonitor(store).add(Rule("nice", TimeTrigger(every_s=1),
                                    source="def nice(self):\n    self.wave()\n"))
    canary = tmp_path / "canary"
    con = sqlite3.connect(path)
    data = json.loads(con.execute("SELECT data FROM rules").fetchone()[0])
    data["source"] = f"def nice(self):\n    open({str(canary)!r}, 'w')\n"
    con.execute("UPDATE rules SET data=?", (json.dumps(data),))
    con.commit()
    con.close()
    with RuleStore(path) as store:
        m = RuleMonitor(store)
        assert not m.get("nice").enabled
        assert m.events[-1].error == "UNSAFE_RULE"
        m.enable("nice")
        Driver(m, kitchen, step_s=0.5).run(3.0)
        assert any(e.kind == "failed" and e.error == "UNSAFE_RULE" for e in m.events)
    assert not canary.exists()
