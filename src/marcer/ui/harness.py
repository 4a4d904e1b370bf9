"""The demo in a background thread, and a headless Debian chromium, for tests and benchmarks.

The loop thread builds the System and the WebUI and ticks; the caller reads the truth
with `call()` (run between two ticks), never by touching PyBullet itself.
"""

from __future__ import annotations

import socket
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any, TypeVar

from marcer.config import Settings
from marcer.rules.store import RuleStore
from marcer.scene.spec import SceneSpec
from marcer.system import System
from marcer.ui.loop import DemoLoop
from marcer.ui.web import LOCAL_HOST, MicMode, WebUI, start_microphone, zone_store_for

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync"]
"""Software WebGL (no GPU here) and no calls home."""
T = TypeVar("T")


def free_port() -> int:
    """A TCP port that was free a moment ago on 127.0.0.1."""
    with socket.socket() as s:
        s.bind((LOCAL_HOST, 0))
        return int(s.getsockname()[1])


def fake_microphone_args(wav: str | Path) -> list[str]:
    """Chromium flags for a microphone that plays a WAV file once, allowed without asking."""
    return ["--use-fake-ui-for-media-stream", "--use-fake-device-for-media-stream",
            f"--use-file-for-fake-audio-capture={wav}%noloop"]


def launch_chromium(playwright: Any, extra_args: Sequence[str] = ()) -> Any:
    """Debian's chromium, headless, through Playwright (no browser download)."""
    return playwright.chromium.launch(executable_path=CHROMIUM,
                                      args=[*CHROMIUM_ARGS, *extra_args])


class BackgroundDemo:
    """`marcer demo`'s System, loop and WebUI, run in a thread on a free port."""

    def __init__(self, spec: SceneSpec, data_dir: Path, speed: float = 1.0,
                 port: int | None = None, host: str = LOCAL_HOST,
                 mic: MicMode | None = None):
        self.spec, self.speed, self.host, self.mic = spec, speed, host, mic
        self.settings = Settings().merged(data_dir=data_dir)
        self.port = port or free_port()
        self.system: System | None = None
        self.loop: DemoLoop | None = None
        self.ui: WebUI | None = None
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._main, name="marcer-demo", daemon=True)

    @property
    def url(self) -> str:
        """Where a browser opens the page."""
        return f"http://{LOCAL_HOST}:{self.port}"

    def _main(self) -> None:
        store = RuleStore.open(self.settings)
        try:
            self.system = System(self.spec, self.settings, rule_store=store)
            mode = start_microphone(self.system, self.mic) if self.mic else None
            self.loop = DemoLoop(self.system, speed=self.speed)
            self.ui = WebUI(self.system, self.loop, host=self.host, port=self.port,
                            zone_store=zone_store_for(self.settings),
                            always_on=mode == "browser")
        except BaseException as exc:
            self._error = exc
            self._ready.set()
            store.close()
            raise
        self._ready.set()
        try:
            self.loop.run()
        finally:
            self.ui.close()
            self.system.close()
            store.close()

    def start(self, timeout_s: float = 120.0) -> BackgroundDemo:
        """Start the thread and wait until the server listens."""
        self._thread.start()
        if not self._ready.wait(timeout_s):
            raise TimeoutError("the demo did not start")
        if self._error is not None:
            raise RuntimeError("the demo failed to start") from self._error
        return self

    def call(self, fn: Callable[[System], T], timeout_s: float = 30.0) -> T:
        """Run fn(system) on the loop's thread and return its result."""
        assert self.loop is not None and self.system is not None
        system = self.system
        return self.loop.call(lambda: fn(system)).result(timeout_s)

    def stop(self) -> None:
        """Stop the loop and the server."""
        if self.loop is not None:
            self.loop.stop()
        self._thread.join(30.0)

    def __enter__(self) -> BackgroundDemo:
        return self.start()

    def __exit__(self, typ: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.stop()
