"""`marcer demo` as a real subprocess on a temporary data directory, and its rule store read
from outside, as another process (`marcer rules`) would."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from marcer.ui.harness import free_port
from tests.conftest import SCENES
from tests.reliability.viser_client import ViserClient

T = TypeVar("T")
START_S = 60.0


def wait_for(what: str, fn: Callable[[], T | None], timeout_s: float = 30.0) -> T:
    """Poll fn until it returns something truthy; fail naming what was awaited."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        got = fn()
        if got:
            return got
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


class DemoProcess:
    """One `marcer demo --scene blocks.yaml` process and a websocket client on its page."""

    def __init__(self, data_dir: Path, speed: float = 1.0):
        self.data_dir, self.port = data_dir, free_port()
        env = {**os.environ, "MARCER_DATA_DIR": str(data_dir)}
        self.log = (data_dir / f"demo-{self.port}.log").open("w")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "marcer.cli", "demo", "--scene", str(SCENES / "blocks.yaml"),
             "--port", str(self.port), "--speed", str(speed)],
            env=env, stdout=self.log, stderr=subprocess.STDOUT)
        log_path = Path(self.log.name)
        wait_for("the demo to serve", lambda: self.proc.poll() is None
                 and "MARCER is running" in log_path.read_text()
                 or self.proc.poll() is not None, START_S)
        assert self.proc.poll() is None, log_path.read_text()
        self.ui = ViserClient(self.port)

    def say(self, text: str) -> None:
        """Type a command and press Send."""
        self.ui.say(text)

    def approve(self) -> None:
        """Press Approve on the pending rule draft."""
        self.ui.send(self.ui.find("GuiButtonMessage", "Approve"), True)

    def page_text(self) -> str:
        """Everything the page's markdown shows now."""
        return "\n".join(self.ui.markdown())

    def kill(self) -> None:
        """kill -9: no shutdown code runs."""
        self.ui.close()
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(10)
        self.log.close()

    def stop(self) -> None:
        """Stop as Ctrl-C's SIGTERM does (if it is still running)."""
        if self.proc.poll() is None:
            self.ui.close()
            self.proc.terminate()
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)
        self.log.close()


def rules_cli(data_dir: Path, *args: str) -> Any:
    """`marcer rules --data-dir D ... --json`, parsed."""
    out = subprocess.run([sys.executable, "-m", "marcer.cli", "rules", "--data-dir",
                          str(data_dir), *args, "--json"], capture_output=True, text=True,
                         check=True, timeout=60)
    return json.loads(out.stdout)


def query(data_dir: Path, sql: str, *args: object) -> list[tuple[Any, ...]]:
    """Read the rule store as another process does (read-only)."""
    db = sqlite3.connect(f"file:{data_dir / 'rules.sqlite3'}?mode=ro", uri=True, timeout=10)
    try:
        return db.execute(sql, args).fetchall()
    finally:
        db.close()
