"""The soak: event-log and recording caps, and an hour of the whole System in simulated time."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from marcer.bench.soak import LOG_CAP, RECORDINGS_CAP, soak
from marcer.clock import SimClock, parse_start_time
from marcer.rules import Rule, RuleMonitor, RuleStore, TimeTrigger
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.ui.microphone import prune_recordings, save_recording
from tests.conftest import SCENES


def test_monitor_prunes_the_event_log_to_its_cap(tmp_path: Path) -> None:
    """Firings every second for 60 s write ~180 events; a 10-event cap pruned every 5 s holds."""
    store = RuleStore(tmp_path / "rules.sqlite3")
    monitor = RuleMonitor(store, log_cap=10, prune_every_s=5.0)
    monitor.add(Rule("tick", TimeTrigger(every_s=1.0),
                     source="def tick(self):\n    self.ready()\n"))
    graph = SceneGraph(load_scene(SCENES / "kitchen.yaml"))
    clock = SimClock(start=parse_start_time("2026-12-14 08:00"))
    most = 0
    for _ in range(600):
        for firing in monitor.tick(clock.sim_s, clock.now, graph):
            monitor.finished(firing.id)
        most = max(most, store.count_events())
        clock.advance(0.1)
    assert monitor.rules()[0].fire_count >= 59
    assert store.count_events() <= 10 + 3 * 6  # the cap + one interval's firings (3 events each)
    assert most <= 10 + 3 * 6
    store.close()


def test_saving_a_recording_keeps_the_newest(tmp_path: Path) -> None:
    """Five saves under a cap of 2 leave the last two; other files are never touched."""
    (tmp_path / "notes.wav").write_bytes(b"x")
    paths = [save_recording(b"RIFF%d" % i, tmp_path, keep=2) for i in range(5)]
    left = sorted(p.name for p in tmp_path.glob("marcer-upload-*.wav"))
    assert left == sorted(p.name for p in paths[-2:])
    assert (tmp_path / "notes.wav").exists()
    assert prune_recordings(tmp_path, keep=1) == 1


@pytest.mark.slow
def test_an_hour_of_life_meets_the_soak_targets() -> None:
    """Every due firing is fired and then executed or reported, memory holds, the event log
    and recordings stay within their caps, and tick times are measured at both ends (their
    1.2x target is the benchmark's: `marcer bench soak`)."""
    report = soak(1.0, seed=0)
    assert report.problems(timing=False) == []
    assert all(math.isfinite(report.ticks[k]) and report.ticks[k] > 0
               for k in ("idle_cpu_p99_start_ms", "idle_cpu_p99_end_ms"))
    assert sum(report.due.values()) >= 6  # periodic, 9 am and zone firings all happened
    assert report.due == report.triggered
    assert report.unaccounted == 0
    assert report.counts["person_moves"] > 0 and report.counts["commands"] > 0
    assert report.log_rows_end <= LOG_CAP + report.log_slack
    assert report.recordings_max <= RECORDINGS_CAP
    assert report.counts["recordings"] > RECORDINGS_CAP or report.recordings_max > 0
