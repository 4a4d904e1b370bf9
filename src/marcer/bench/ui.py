"""Benchmark suite `ui`: scene updates a browser receives per second, and how much connected
browsers slow the tick loop (headless Debian chromium with software WebGL).

The loop runs unpaced while the robot waves, so both numbers are measured under load:
client_updates_per_second counts the websocket frames the first browser receives;
tick_slowdown_ratio is the tick rate with no browser over the rate with N browsers.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

from marcer.actions import Action
from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.paths import examples_dir
from marcer.scene.spec import load_scene
from marcer.system import System

LOAD_TIMEOUT_MS = 90_000


def _keep_waving(system: System) -> None:
    if not system.dispatcher.busy:
        system.do([Action("wave")], source="bench")


def _measure(demo: Any, window_s: float, frames: list[int],
             page: Any = None) -> tuple[float, float]:
    """Ticks per wall second and frames per second over one window, the robot waving.

    Waiting through the page lets Playwright deliver its websocket events meanwhile.
    """
    demo.call(_keep_waving)
    ticks0, frames0, t0 = demo.loop.ticks, frames[0], time.monotonic()
    end = t0 + window_s
    while time.monotonic() < end:
        demo.call(_keep_waving)
        if page is not None:
            page.wait_for_timeout(250)
        else:
            time.sleep(0.25)
    wall = time.monotonic() - t0
    return (demo.loop.ticks - ticks0) / wall, (frames[0] - frames0) / wall


def _open_page(browser: Any, url: str, frames: list[int] | None) -> Any:
    page = browser.new_context(viewport={"width": 1280, "height": 800}).new_page()
    if frames is not None:
        def count(ws: Any) -> None:
            ws.on("framereceived", lambda _payload: frames.__setitem__(0, frames[0] + 1))
        page.on("websocket", count)
    page.goto(url)
    page.get_by_role("button", name="Send", exact=True).wait_for(timeout=LOAD_TIMEOUT_MS)
    return page


@suite("ui")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Tick rate with 0, 1 and 3 browsers connected, and the first browser's update rate."""
    from playwright.sync_api import sync_playwright

    from marcer.ui.harness import BackgroundDemo, launch_chromium

    counts = [1] if opts.quick else [1, 3]
    window_s = 4.0 if opts.quick else 10.0
    progress.start("ui", len(counts) + 1)
    spec = load_scene(examples_dir() / "scenes" / "blocks.yaml")
    metrics: list[Metric] = []
    with tempfile.TemporaryDirectory() as tmp, \
            BackgroundDemo(spec, Path(tmp), speed=0.0) as demo, sync_playwright() as pw:
        time.sleep(1.0)
        base_rate, _ = _measure(demo, window_s, [0])
        progress.advance()
        browser = launch_chromium(pw)
        frames = [0]
        pages: list[Any] = []
        try:
            for n in counts:
                while len(pages) < n:
                    pages.append(_open_page(browser, demo.url, frames if not pages else None))
                time.sleep(2.0)
                rate, fps = _measure(demo, window_s, frames, pages[0])
                metrics.append(Metric("client_updates_per_second", round(fps, 1), "1/s",
                                      {"clients": n}))
                metrics.append(Metric("tick_slowdown_ratio", round(base_rate / max(rate, 1e-9), 2),
                                      "ratio", {"clients": n}))
                progress.advance()
        finally:
            browser.close()
    return metrics
