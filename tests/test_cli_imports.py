"""Each sub-command imports only what it needs, and `--json` stdout carries JSON objects alone."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from marcer.cli import build_parser
from tests.conftest import ROOT, SCENES

# The simulator, the browser interface, ROS and the audio libraries (with faster-whisper's own).
FORBIDDEN = frozenset({"pybullet", "pybullet_data", "viser", "rospy", "sounddevice",
                       "pocketsphinx", "faster_whisper", "ctranslate2", "av", "onnxruntime"})
RULE = "def cheezit_up(self):\n    self.pick('cheezit')\n    self.place('top shelf')\n"


def _marcer(*args: str) -> tuple[subprocess.CompletedProcess[str], set[str]]:
    """Run `marcer ARGS` with -X importtime: the result (its stderr without those lines) and
    the top-level names of every module the process imported."""
    out = subprocess.run([sys.executable, "-X", "importtime", "-m", "marcer.cli", *args],
                         capture_output=True, text=True, timeout=600, cwd=ROOT)
    lines = out.stderr.splitlines()
    timed = [line for line in lines if line.startswith("import time:")]
    imported = {line.rsplit("|", 1)[1].strip().split(".")[0] for line in timed}
    out.stderr = "\n".join(line for line in lines if not line.startswith("import time:"))
    return out, imported


def _json_rows(stdout: str) -> list[dict[str, Any]]:
    """Every stdout line as a JSON object; anything else (a banner, a blank line) fails."""
    assert stdout.endswith("\n"), repr(stdout[-200:])
    rows = [json.loads(line) for line in stdout.splitlines()]
    assert rows and all(isinstance(row, dict) for row in rows), stdout
    return rows


def _rule_file(tmp_path: Path) -> str:
    path = tmp_path / "rule.py"
    path.write_text(RULE)
    return str(path)


COMMANDS: dict[str, Callable[[Path], list[str]]] = {
    "help": lambda _: ["--help"],
    "interpret": lambda _: ["interpret", "--json", "--scene", str(SCENES / "kitchen.yaml"),
                            "put the cheezit on the top shelf",
                            "when the cheezit is in zone 1, move it to the top shelf"],
    "plan": lambda tmp: ["plan", "--scene", str(SCENES / "blocks.yaml"), "--goal",
                         "on(red block, yellow block)", "--pddl-out", str(tmp), "--json"],
    "rules list": lambda tmp: ["rules", "--data-dir", str(tmp), "list", "--json"],
    "rules check": lambda tmp: ["rules", "check", _rule_file(tmp), "--json"],
    "scene check": lambda _: ["scene", "check", *map(str, sorted(SCENES.glob("*.yaml"))),
                              "--json"],
    "bench language": lambda _: ["bench", "language", "--quick", "--json"],
}


@pytest.mark.parametrize("name", COMMANDS)
def test_commands_that_do_not_simulate_import_no_simulator_ui_ros_or_audio(
        name: str, tmp_path: Path) -> None:
    out, imported = _marcer(*COMMANDS[name](tmp_path))
    assert out.returncode == 0, out.stderr
    assert sorted(imported & FORBIDDEN) == []
    if "--json" in out.args:
        _json_rows(out.stdout)


def test_plan_of_a_pddl_pair_imports_no_simulator(tmp_path: Path) -> None:
    written, _ = _marcer(*COMMANDS["plan"](tmp_path))
    assert written.returncode == 0, written.stderr
    out, imported = _marcer("plan", "--domain", str(tmp_path / "domain.pddl"), "--problem",
                            str(tmp_path / "problem.pddl"), "--json")
    assert out.returncode == 0, out.stderr
    assert sorted(imported & FORBIDDEN) == []
    assert _json_rows(out.stdout)[0]["length"] > 0


def test_a_simulating_command_keeps_pybullet_off_stdout() -> None:
    out, imported = _marcer("run", "--scene", str(SCENES / "blocks.yaml"),
                            "what are you holding", "--json")
    assert out.returncode == 0, out.stderr
    assert "pybullet" in imported  # the check above sees a simulator when there is one
    (report,) = _json_rows(out.stdout)
    assert report["steps"][0]["reply"] == "I am not holding anything."


def test_help_names_rules_as_the_full_parser_does() -> None:
    # `marcer --help` lists `rules` without importing its parser: the listing must not differ.
    assert build_parser("").format_help() == build_parser().format_help()


def test_interpret_loads_no_numeric_or_vision_library() -> None:
    # What keeps `marcer interpret` start-up short: the belief and the parser need none of
    # these (NetworkX is only for drawing the graph; scipy and OpenCV are perception's).
    out, imported = _marcer(*COMMANDS["interpret"](Path()))
    assert out.returncode == 0, out.stderr
    assert sorted(imported & {"networkx", "scipy", "cv2", "matplotlib"}) == []
