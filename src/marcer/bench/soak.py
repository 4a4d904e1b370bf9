"""Benchmark suite `soak`: a day of the whole one-process System in simulated time.

The kitchen scene runs headless and unpaced with a SQLite rule store: periodic and
time-of-day rules fire, a scripted person (seeded) moves objects at random, now and then
into the zone a rule watches, and typed commands and WAV recordings arrive through the
System's event queue, as the browser sends them.

A day of 240 Hz physics ticks (20.7 M) would take hours here, so while the System is idle
(nothing queued or running, every object at rest) the soak advances the clock in steps of
COARSE_S with one full tick each: perception, the rule monitor and the dispatcher still
run every step, but physics, which has nothing to move, is skipped. A timer is then seen
at most COARSE_S late. Whenever anything happens (a firing, a command, a move) every
physics step runs.

Reported: firings due (worked out from the rules' schedules and from the true zone
entries) against those the monitor fired or reported skipped, executed, failed and
dropped, and any left unaccounted; RSS after set-up, after warm-up, at the end and its
peak; the event log's rows against its cap; tick times (p50 / p99, CPU time of this
thread, and wall time) in the first window after warm-up and in the last window.
"""

from __future__ import annotations

import heapq
import io
import math
import random
import shutil
import tempfile
import time
import wave
from array import array
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.bench.stats import percentile
from marcer.config import Settings
from marcer.events import Approve, Audio, Say
from marcer.paths import examples_dir
from marcer.rules import RuleStore
from marcer.rules.model import EventKind
from marcer.rules.timers import day_seconds
from marcer.scene.spec import load_scene
from marcer.sim.person import MoveError
from marcer.sim.world import TIME_STEP_S
from marcer.system import System
from marcer.ui.microphone import save_recording

COARSE_S = 1.0
"""Clock step while idle (s): a timer fires at most this late."""
SETTLE_S = 1.0
"""Full physics after each scripted event, so perception sees it before the next idle test."""
SAMPLE_S = 60.0
"""How often RSS and the event log's size are read (simulated s)."""
START = "2026-12-14 08:30"
"""Half an hour before the 9 am rule, so a one-hour soak sees a time-of-day firing too."""
EVERY_S = 600.0
RULES: tuple[tuple[str, float | None, int | None], ...] = (
    ("every 10 minutes put anything in the dish area on the bottom shelf", EVERY_S, None),
    ("every day at 9 am put the glass on the top shelf", None, 9 * 3600),
    ("every day at 6 pm put the mustard on the right table", None, 18 * 3600),
    ("when the cheezit is in zone 1, move it to the top shelf", None, None),
)
"""(sentence, period s, time of day s): the rules the person says and approves."""
ZONE_OBJECT, ZONE = "cheezit", "zone 1"
OBJECTS = ("cheezit", "pringles", "mustard", "glass", "bottle", "sponge")
PLACES = ("left table", "right table", "dish area", "zone 2", "bottom shelf")
COMMANDS = ("put the mustard on the right table", "move the sponge to the left table",
            "what is on the right table", "put the pringles on the left table",
            "put the glass on the right table", "where is the bottle")
PERSON_MEAN_S, COMMAND_MEAN_S, RECORDING_MEAN_S = 360.0, 1200.0, 2700.0
"""Mean simulated seconds between the person's moves, typed commands and recordings."""
LOG_CAP, PRUNE_S, RECORDINGS_CAP = 20, 300.0, 3
"""Small caps, so that an hour's soak already prunes both."""


def _rss_mb(field_name: str = "VmRSS") -> float:
    """This process's resident set (VmRSS) or its peak (VmHWM), in MB (10^6 bytes)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field_name + ":"):
            return int(line.split()[1]) * 1024 / 1e6
    raise OSError(f"no {field_name} in /proc/self/status")


def _tone_wav(seconds: float = 1.0, rate: int = 16000) -> bytes:
    """A quiet 440 Hz tone: a recording with no speech in it (the wake word is not heard)."""
    n = int(seconds * rate)
    frames = array("h", (int(2000 * math.sin(2 * math.pi * 440 * i / rate)) for i in range(n)))
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(frames.tobytes())
    return buf.getvalue()


@dataclass
class Window:
    """Tick times (ms) over one span of simulated time, idle (coarse) and active apart."""

    start_s: float
    end_s: float
    times_ms: dict[str, array[float]] = field(default_factory=dict)
    """By "idle cpu", "idle wall", "active cpu", "active wall"."""

    def add(self, kind: str, cpu_ms: float, wall_ms: float) -> None:
        """Record one tick's CPU and wall time."""
        self.times_ms.setdefault(f"{kind} cpu", array("d")).append(cpu_ms)
        self.times_ms.setdefault(f"{kind} wall", array("d")).append(wall_ms)


@dataclass
class SoakReport:
    """What a soak measured; `problems()` names each target it missed."""

    hours: float
    wall_s: float
    due: dict[str, int]
    """Firings each rule should have had (schedule, or true zone entries)."""
    triggered: dict[str, int]
    """Firings the monitor fired or reported skipped, per rule."""
    outcomes: dict[str, int]
    """Firing results by kind: finished, failed, dropped, skipped."""
    unaccounted: int
    """Fired firings with no result at the end."""
    rss_mb: dict[str, float]
    log_rows_max: int
    log_rows_end: int
    log_slack: int
    """Events written in the busiest two prune intervals (the log's allowed overshoot)."""
    recordings_max: int
    ticks: dict[str, float]
    counts: dict[str, int]

    def problems(self, timing: bool = True) -> list[str]:
        """The targets missed (empty: the soak passed); without `timing`, all but the tick-time
        target (a benchmark figure: too noisy on a shared machine for a test to assert)."""
        out = []
        if self.due != self.triggered:
            out.append(f"firings due {self.due} but triggered {self.triggered}")
        if self.unaccounted:
            out.append(f"{self.unaccounted} fired firings neither executed nor reported")
        if self.rss_mb["end"] > 1.10 * self.rss_mb["warm"]:
            out.append(f"RSS grew from {self.rss_mb['warm']:.1f} to {self.rss_mb['end']:.1f} MB")
        if self.log_rows_max > LOG_CAP + self.log_slack:
            out.append(f"event log reached {self.log_rows_max} rows (cap {LOG_CAP})")
        if self.recordings_max > RECORDINGS_CAP:
            out.append(f"{self.recordings_max} recordings on disk (cap {RECORDINGS_CAP})")
        start, end = self.ticks["idle_cpu_p99_start_ms"], self.ticks["idle_cpu_p99_end_ms"]
        if timing and not end <= 1.2 * start:  # NaN (an empty window) fails too
            out.append(f"idle tick p99 rose from {start:.3f} to {end:.3f} ms")
        return out


class Soak:
    """One soak run: the System, the scripted person and the bookkeeping."""

    def __init__(self, hours: float, seed: int, folder: Path):
        self.span_s = hours * 3600.0
        self.rng = random.Random(seed)
        self.folder = folder
        self.store = RuleStore(folder / "rules.sqlite3")
        settings = Settings(start_time=START, data_dir=folder, seed=seed,
                            event_log_cap=LOG_CAP, prune_interval_s=PRUNE_S,
                            recordings_cap=RECORDINGS_CAP, recordings_dir=folder / "uploads")
        self.system = System(load_scene(examples_dir() / "scenes" / "kitchen.yaml"), settings,
                             rule_store=self.store)
        self.window_s = min(3600.0, self.span_s / 4)
        self.windows = (Window(0.0, 0.0), Window(self.span_s - self.window_s, self.span_s))
        self.agenda: list[tuple[float, int, str]] = []
        self._seq = 0
        self.fired: set[int] = set()
        self.closed: set[int] = set()
        self.kinds: Counter[str] = Counter()
        self.triggered: Counter[str] = Counter()
        self.entries = 0
        self.was_in = False
        self.counts: Counter[str] = Counter()
        self.added_t: dict[str, float] = {}
        self.rows_max = 0
        self.written: list[int] = [0]
        """Events written per prune interval."""
        self.recordings_max = 0
        self.rss: dict[str, float] = {}
        self.wav = _tone_wav()

    # -- the script -----------------------------------------------------------------------
    def _plan(self, what: str, mean_s: float, after_s: float) -> None:
        self._seq += 1
        heapq.heappush(self.agenda, (after_s + self.rng.expovariate(1 / mean_s), self._seq,
                                     what))

    def _do(self, what: str) -> bool:
        """Carry out a scripted event; False if it must wait (the person waits for the robot)."""
        s = self.system
        if what == "person":
            if s.dispatcher.busy or not s.rules.idle():
                return False
            name = ZONE_OBJECT if self.rng.random() < 0.4 else self.rng.choice(OBJECTS)
            to = ZONE if name == ZONE_OBJECT and self.rng.random() < 0.7 else \
                self.rng.choice(PLACES)
            try:
                s.move_object(name, to)
                self.counts["person_moves"] += 1
            except MoveError:
                self.counts["person_moves_refused"] += 1
        elif what == "command":
            s.submit(Say(self.rng.choice(COMMANDS)))
            self.counts["commands"] += 1
        else:
            path = save_recording(self.wav, s.settings.recordings_dir, s.settings.recordings_cap)
            s.submit(Audio(str(path)))
            self.counts["recordings"] += 1
        return True

    # -- the loop -------------------------------------------------------------------------
    def _tick(self, kind: str = "active") -> None:
        t = self.system.clock.sim_s
        c0, w0 = time.thread_time_ns(), time.perf_counter_ns()
        self.system.tick()
        cpu, wall = (time.thread_time_ns() - c0) / 1e6, (time.perf_counter_ns() - w0) / 1e6
        for w in self.windows:
            if w.start_s <= t < w.end_s:
                w.add(kind, cpu, wall)
        self._account()

    def _account(self) -> None:
        for ev in self.system.rules.drain_events():
            self.written[-1] += 1
            if ev.kind in (EventKind.FIRED, EventKind.SKIPPED):
                self.triggered[ev.rule] += 1
            if ev.kind == EventKind.FIRED and ev.firing is not None:
                self.fired.add(ev.firing)
            elif ev.kind in (EventKind.FINISHED, EventKind.FAILED, EventKind.DROPPED,
                             EventKind.SKIPPED):
                self.kinds[str(ev.kind)] += 1
                if ev.firing is not None:
                    self.closed.add(ev.firing)
            elif ev.kind == EventKind.ADDED:
                self.added_t[ev.rule] = self._day_s()

    def _day_s(self) -> float:
        """The monitor's clock (seconds since EPOCH) at the tick just run."""
        return day_seconds(self.system.clock.now) - TIME_STEP_S

    def _full(self, seconds: float) -> None:
        for _ in range(max(1, round(seconds / TIME_STEP_S))):
            self._tick()

    def _until_idle(self, timeout_s: float = 300.0) -> None:
        end = self.system.clock.sim_s + timeout_s
        while not self.system.is_idle() and self.system.clock.sim_s < end:
            self._full(0.05)

    def _warm_up(self) -> None:
        """One of everything first (a zone firing, a command, a recording), so that what
        loads on first use (planners, the speech models) is in the warm-up's RSS."""
        self.system.move_object(ZONE_OBJECT, ZONE)
        self.counts["person_moves"] += 1
        self._full(SETTLE_S)
        self._zone_check()
        self._until_idle()
        self._zone_check()
        for what in ("command", "recording"):
            self._do(what)
            self._full(SETTLE_S)
            self._until_idle()
            self._zone_check()

    def _zone_check(self) -> None:
        """Count true entries of the watched object into the zone (the zone rule's due); held,
        it is not in the zone (as the monitor sees it), so a failed grasp that drops it back
        is an entry."""
        truth = self.system.relations()
        now_in = truth.inside(ZONE_OBJECT, ZONE) and truth.holding() != ZONE_OBJECT
        self.entries += now_in and not self.was_in
        self.was_in = now_in

    def _sample(self) -> None:
        rows = self.store.count_events()
        self.rows_max = max(self.rows_max, rows)
        uploads = self.system.settings.recordings_dir
        if uploads is not None and uploads.exists():
            self.recordings_max = max(self.recordings_max, len(list(uploads.iterdir())))

    def run(self, progress: Progress) -> SoakReport:
        """Say and approve the rules, then live the span; the report."""
        s = self.system
        wall0 = time.perf_counter()
        for text, _, _ in RULES:
            s.submit(Say(text))
            s.submit(Approve("yes"))
        self._full(SETTLE_S)
        self.rss["setup"] = _rss_mb()
        self._warm_up()
        self.rss["warm"] = _rss_mb()
        t = s.clock.sim_s
        self.windows[0].start_s, self.windows[0].end_s = t, t + self.window_s
        for what, mean in (("person", PERSON_MEAN_S), ("command", COMMAND_MEAN_S),
                           ("recording", RECORDING_MEAN_S)):
            self._plan(what, mean, s.clock.sim_s)
        means = {"person": PERSON_MEAN_S, "command": COMMAND_MEAN_S,
                 "recording": RECORDING_MEAN_S}
        next_sample, next_prune = SAMPLE_S, PRUNE_S
        progress.start("simulated minutes", round(self.span_s / 60))
        busy = False
        while s.clock.sim_s < self.span_s:
            now = s.clock.sim_s
            if self.agenda and self.agenda[0][0] <= now:
                _, _, what = self.agenda[0]
                if self._do(what):
                    heapq.heappop(self.agenda)
                    self._plan(what, means[what], now)
                    self._full(SETTLE_S)
                    self._zone_check()
                    continue
            if s.is_idle():
                if busy:  # a job just ended: the robot may have moved the watched object
                    self._zone_check()
                    busy = False
                until = min(self.agenda[0][0] if self.agenda else math.inf, next_sample,
                            self.span_s)
                step = min(COARSE_S, max(TIME_STEP_S, until - now))
                if step > TIME_STEP_S:
                    s.clock.advance(step - TIME_STEP_S)
                self._tick("idle")
            else:
                busy = True
                self._full(0.05)
                self._zone_check()
            if s.clock.sim_s >= next_prune:
                next_prune += PRUNE_S
                self.written.append(0)
            if s.clock.sim_s >= next_sample:
                next_sample += SAMPLE_S
                self._sample()
                progress.advance(round(s.clock.sim_s / 60) - progress.done)
        # What is still queued or running finishes (or is reported) before the books close.
        self._until_idle()
        self._zone_check()
        self._sample()
        self.rss.update(end=_rss_mb(), peak=_rss_mb("VmHWM"))
        return self._report(time.perf_counter() - wall0)

    def _due(self) -> dict[str, int]:
        """Each rule's firings by its schedule up to the monitor's last tick."""
        end = self._day_s()
        out: dict[str, int] = {}
        names = [r.name for r in self.system.rules.rules()]
        for (_, every_s, at_s), name in zip(RULES, names, strict=True):
            t0 = self.added_t[name]
            if every_s is not None:
                out[name] = math.floor((end - t0) / every_s + 1e-9)
            elif at_s is not None:
                out[name] = sum(1 for day in range(int(t0 // 86400), int(end // 86400) + 1)
                                if t0 <= day * 86400 + at_s <= end)
            else:
                out[name] = self.entries
        return out

    def _report(self, wall_s: float) -> SoakReport:
        first, last = self.windows
        ticks = {}
        for kind in ("idle cpu", "idle wall", "active cpu", "active wall"):
            for label, w in (("start", first), ("end", last)):
                xs = w.times_ms.get(kind, array("d"))
                key = kind.replace(" ", "_")
                ticks[f"{key}_p50_{label}_ms"] = percentile(xs, 0.5)
                ticks[f"{key}_p99_{label}_ms"] = percentile(xs, 0.99)
        due = self._due()
        slack = max(a + b for a, b in zip(self.written, self.written[1:] + [0], strict=True))
        counts = dict(self.counts)
        for label, w in (("start", first), ("end", last)):
            for kind in ("idle", "active"):
                counts[f"{kind}_ticks_{label}"] = len(w.times_ms.get(f"{kind} cpu", ()))
        return SoakReport(
            hours=self.span_s / 3600, wall_s=wall_s, due=due,
            triggered={n: self.triggered[n] for n in due},
            outcomes=dict(self.kinds), unaccounted=len(self.fired - self.closed),
            rss_mb=dict(self.rss), log_rows_max=self.rows_max,
            log_rows_end=self.store.count_events(), log_slack=slack,
            recordings_max=self.recordings_max, ticks=ticks, counts=counts)

    def close(self) -> None:
        """Release the simulator and the store."""
        self.system.close()
        self.store.close()


def soak(hours: float, seed: int = 0, progress: Progress | None = None) -> SoakReport:
    """Run a soak of `hours` simulated hours in a scratch folder that is removed after."""
    folder = Path(tempfile.mkdtemp(prefix="marcer-soak-"))
    run = Soak(hours, seed, folder)
    try:
        return run.run(progress or Progress())
    finally:
        run.close()
        shutil.rmtree(folder, ignore_errors=True)


def metrics(report: SoakReport) -> list[Metric]:
    """The report as `marcer bench` rows."""
    p: dict[str, Any] = {"hours": report.hours, "scene": "kitchen", "coarse_step_s": COARSE_S}
    rows = [Metric("wall_seconds", round(report.wall_s, 1), "s", p),
            Metric("firings_due", sum(report.due.values()), "firings", p),
            Metric("firings_triggered", sum(report.triggered.values()), "firings", p),
            Metric("firings_unaccounted", report.unaccounted, "firings", p)]
    rows += [Metric(f"firings_{k}", v, "firings", p) for k, v in sorted(report.outcomes.items())]
    rows += [Metric(f"rss_{k}_mb", round(v, 1), "MB", p) for k, v in report.rss_mb.items()]
    rows += [Metric("event_log_rows_max", report.log_rows_max, "rows", dict(p, cap=LOG_CAP)),
             Metric("event_log_rows_end", report.log_rows_end, "rows", dict(p, cap=LOG_CAP)),
             Metric("recordings_on_disk_max", report.recordings_max, "files",
                    dict(p, cap=RECORDINGS_CAP))]
    rows += [Metric(f"tick_{k}", round(v, 4), "ms", p) for k, v in report.ticks.items()]
    rows += [Metric(k, v, "count", p) for k, v in sorted(report.counts.items())]
    rows.append(Metric("targets_missed", len(report.problems()), "count", p))
    return rows


@suite("soak")
def run_suite(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """A day (`--set hours=H`, or `marcer bench soak --hours H`; 1 with --quick) of life."""
    hours = float(opts.extra.get("hours", 1.0 if opts.quick else 24.0))
    report = soak(hours, seed=opts.seed, progress=progress)
    for problem in report.problems():
        print(f"soak: target missed: {problem}")
    return metrics(report)
