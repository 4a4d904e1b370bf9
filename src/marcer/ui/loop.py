"""The demo's tick loop: the System paced to wall time, with the UI synced from the same thread.

Only this loop's thread touches PyBullet. Other threads (viser's callbacks, tests) hand work
to it with `call()`, which runs a function between two ticks and returns a Future.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any, Protocol

from marcer.system import System

TICKS_PER_CHUNK = 6
"""Physics steps run back to back between two looks at the clock (6 x 1/240 s = 25 ms)."""


class Synced(Protocol):
    """Something the loop refreshes from the simulation (the web UI)."""

    def sync(self) -> None:
        """Read the simulation and push what changed to the browsers."""


class DemoLoop:
    """Runs System.tick() paced to wall time (times `speed`) and syncs the UI at `ui_hz`."""

    def __init__(self, system: System, speed: float = 1.0, ui_hz: float = 20.0):
        self.system = system
        self.speed = speed
        """Simulated seconds per wall second; 0 or less runs as fast as possible."""
        self.ui_hz = ui_hz
        self.views: list[Synced] = []
        self._calls: queue.Queue[tuple[Callable[[], Any], Future[Any]]] = queue.Queue()
        self.stop_event = threading.Event()
        self.ticks = 0
        self.syncs = 0

    def call(self, fn: Callable[[], Any]) -> Future[Any]:
        """Run fn in the loop's thread between two ticks; the Future holds its result."""
        fut: Future[Any] = Future()
        self._calls.put((fn, fut))
        return fut

    def _run_calls(self) -> None:
        while True:
            try:
                fn, fut = self._calls.get_nowait()
            except queue.Empty:
                return
            if not fut.set_running_or_notify_cancel():
                continue
            try:
                fut.set_result(fn())
            except BaseException as exc:  # handed back to the caller
                fut.set_exception(exc)

    def sync_views(self) -> None:
        """Refresh every view now (from the loop's thread)."""
        for view in self.views:
            view.sync()
        self.syncs += 1

    def run(self, max_wall_s: float | None = None) -> None:
        """Tick until stop() (or max_wall_s of wall time); call from the loop's thread."""
        start = time.monotonic()
        sim_start = self.system.clock.sim_s
        next_sync = start
        while not self.stop_event.is_set():
            now = time.monotonic()
            if max_wall_s is not None and now - start >= max_wall_s:
                return
            self._run_calls()
            ahead = self.system.clock.sim_s - sim_start - (now - start) * self.speed
            if self.speed > 0 and ahead > 0:
                time.sleep(min(ahead / self.speed, max(0.0, next_sync - now), 0.05) or 0.001)
            else:
                for _ in range(TICKS_PER_CHUNK):
                    self.system.tick()
                self.ticks += TICKS_PER_CHUNK
            if time.monotonic() >= next_sync:
                self.sync_views()
                next_sync = time.monotonic() + 1.0 / self.ui_hz

    def stop(self) -> None:
        """Ask run() to return after the current chunk of ticks."""
        self.stop_event.set()
