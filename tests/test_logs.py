"""Logging from the command line: --log-level and --log-file, and what a stack command logs."""

from __future__ import annotations

import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from marcer.cli import main
from tests.conftest import SCENES

STAMP = re.compile(r"^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3} (DEBUG|INFO|WARNING|ERROR) marcer")


@dataclass(frozen=True)
class Logged:
    """One `marcer` run's stderr and its log file."""

    stderr: list[str]
    file: list[str]


def _records(lines: list[str], level: str, logger: str) -> list[str]:
    """The messages of one level and logger, from stderr lines ("LEVEL name: message")."""
    head = f"{level} {logger}: "
    return [line[len(head):] for line in lines if line.startswith(head)]


@pytest.fixture(scope="module")
def stack_run(tmp_path_factory: pytest.TempPathFactory) -> Logged:
    """`marcer --log-file F run --log-level debug` on a stack command (the options on both
    sides of the command name)."""
    log = tmp_path_factory.mktemp("log") / "run.log"
    out = subprocess.run([sys.executable, "-m", "marcer.cli", "--log-file", str(log), "run",
                          "--log-level", "debug", "--scene", str(SCENES / "blocks.yaml"),
                          "stack the red block on the blue block"],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    return Logged(out.stderr.splitlines(), log.read_text().splitlines())


def test_debug_shows_the_dispatchers_states_and_the_fast_downward_call(
        stack_run: Logged) -> None:
    states = _records(stack_run.stderr, "DEBUG", "marcer.dispatch")
    moves = [m.split(": ", 1)[1].split(" ", 3)[:3] for m in states]
    assert ["IDLE", "->", "TASK_PLANNING"] in moves
    assert ["TASK_PLANNING", "->", "PLANNING"] in moves
    # Four motions (unstack the blue block, then the stack), each planned, run and checked.
    assert moves.count(["PLANNING", "->", "EXECUTING"]) == 4
    assert moves.count(["EXECUTING", "->", "VERIFYING"]) == 4
    assert moves[-1] == ["VERIFYING", "->", "IDLE"]
    decisions = _records(stack_run.stderr, "INFO", "marcer.dispatch")
    assert any("task plan of 4 steps" in m for m in decisions)
    assert decisions[-1] == "job 1 done"
    planning = _records(stack_run.stderr, "INFO", "marcer.planning")
    calls = [m for m in planning if "fast-downward.py" in m]
    assert calls and all("--alias" in m for m in calls)
    assert len([m for m in planning if re.search(r": exit 0 after [\d.]+ s$", m)]) == len(calls)
    language = _records(stack_run.stderr, "INFO", "marcer.language")
    assert language == ["'stack the red block on the blue block' means {\"type\": \"goal\", "
                        "\"literals\": [[\"on\", \"red block\", \"blue block\"]]}"]


def test_debug_shows_the_motion_plans(stack_run: Logged) -> None:
    assert any(line.split(":", 1)[0].endswith(" marcer.manipulation")
               for line in stack_run.stderr)


def test_the_log_file_has_the_same_records_timestamped(stack_run: Logged) -> None:
    assert stack_run.file and all(STAMP.match(line) for line in stack_run.file)
    records = [line for line in stack_run.stderr if re.match(r"^[A-Z]+ marcer", line)]
    assert [STAMP.sub(r"\1 marcer", line) for line in stack_run.file] == records


def test_default_is_warnings_on_stderr_and_decisions_in_a_file(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    log = tmp_path / "sub" / "interpret.log"
    scene = str(SCENES / "blocks.yaml")
    assert main(["--log-file", str(log), "interpret", "--scene", scene, "pick up the red block",
                 "pick up the purple block"]) == 1
    assert "marcer.language" not in capsys.readouterr().err
    lines = log.read_text().splitlines()
    assert all(STAMP.match(line) for line in lines)
    assert [line.split(" ", 2)[2].split(":")[0] for line in lines] == [
        "INFO marcer.language", "INFO marcer.language"]
    assert "UNKNOWN_OBJECT" in lines[1]
    # Given a level, stderr has it too; a second run appends to the same file.
    assert main(["--log-level", "info", "--log-file", str(log), "interpret", "--scene", scene,
                 "wave"]) == 0
    assert _records(capsys.readouterr().err.splitlines(), "INFO", "marcer.language") == [
        "'wave' means {\"type\": \"actions\", \"actions\": [[\"wave\"]]}"]
    assert len(log.read_text().splitlines()) == 3


def test_an_unwritable_log_file_is_a_clear_error(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["--log-file", str(blocker / "x.log"), "scene", "check",
                 str(SCENES / "blocks.yaml")]) == 2
    assert f"cannot write the log file {blocker / 'x.log'}" in capsys.readouterr().err
