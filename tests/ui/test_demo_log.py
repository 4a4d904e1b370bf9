"""`marcer demo` keeps a timestamped log file beside the rule store unless given one."""

from __future__ import annotations

import re
from pathlib import Path

from marcer.logs import FILENAME
from marcer.rules.store import FILENAME as STORE_FILENAME
from tests.reliability.demo_process import DemoProcess, wait_for


def test_the_demo_logs_its_decisions_beside_the_rule_store(tmp_path: Path) -> None:
    demo = DemoProcess(tmp_path, speed=5.0)
    log = tmp_path / FILENAME
    try:
        assert (tmp_path / STORE_FILENAME).exists()
        demo.say("wave")
        wait_for("the wave in the log", lambda: log.exists()
                 and "INFO marcer.dispatch: job 1 done" in log.read_text(), 60.0)
    finally:
        demo.stop()
    lines = log.read_text().splitlines()
    assert all(re.match(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3} [A-Z]+ marcer", x) for x in lines)
    assert any("INFO marcer.language: 'wave' means" in x for x in lines)
    console = Path(demo.log.name).read_text()
    assert f"The log is in {log}" in console
    assert "INFO marcer." not in console  # stderr keeps to warnings
