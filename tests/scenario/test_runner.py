"""The scenario runner: move / wait / physical expectations, failures, unusable files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from marcer.scenario.runner import run_scenario
from marcer.scenario.spec import ScenarioError, load_scenario
from tests.conftest import SCENARIOS, SCENES

SCENE = str(SCENES / "kitchen.yaml")


def _scenario(write_yaml: Any, steps: list[dict[str, Any]], **extra: Any) -> Path:
    return write_yaml("s.yaml", {"scene": SCENE, "steps": steps, **extra})


def _marcer(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "marcer.cli", *args], capture_output=True,
                          text=True, timeout=300)


def test_move_wait_and_physical_expectations_pass() -> None:
    result = run_scenario(load_scenario(SCENARIOS / "00_move_and_settle.yaml"))
    assert result.passed, [s.detail for s in result.steps if not s.passed]
    assert result.sim_seconds >= 3.0


def test_a_wrong_expectation_fails_and_says_why(write_yaml: Any) -> None:
    path = _scenario(write_yaml, [
        {"move": {"object": "cheezit", "to": "zone 2"}},
        {"expect": {"on": [["cheezit", "left table"]]}},
        {"expect": {"in": [["cheezit", "zone 2"]]}},
    ])
    result = run_scenario(load_scenario(path))
    assert not result.passed
    assert [s.passed for s in result.steps] == [True, False, True]
    assert "cheezit is not on left table (it rests on right table)" in result.steps[1].detail


def test_moving_onto_an_object_stacks_it(write_yaml: Any) -> None:
    path = write_yaml("s.yaml", {"scene": str(SCENES / "twins.yaml"), "steps": [
        {"move": {"object": "small green block", "to": "big green block"}},
        {"wait": 1},
        {"expect": {"on": [["small green block", "big green block"]],
                    "not_on": [["small green block", "table"]]}},
        {"move": {"object": "yellow block", "to": [0.40, 0.30]}},
        {"expect": {"on": [["yellow block", "table"]]}},
    ]})
    result = run_scenario(load_scenario(path))
    assert result.passed, [s.detail for s in result.steps]


def test_wait_advances_exactly(write_yaml: Any) -> None:
    result = run_scenario(load_scenario(_scenario(write_yaml, [{"wait": 12.5}])))
    assert result.sim_seconds == pytest.approx(12.5, abs=0.1)


def test_say_steps_report_the_intent_and_the_physical_result(write_yaml: Any) -> None:
    path = write_yaml("s.yaml", {"scene": str(SCENES / "blocks.yaml"), "steps": [
        {"say": "put the green block on the red block"},
        {"expect": {"on": [["green block", "blue block"]]}},
        {"expect": {"error": "none", "holding": "nothing"}},
    ]})
    result = run_scenario(load_scenario(path))
    say, wrong, right = result.steps
    assert say.passed and say.intent == {"type": "goal", "literals": [
        ["on", "green block", "red block"]]}
    # Blue was on red: the robot set it aside, so the green block rests on red, not blue.
    assert not wrong.passed and "green block is not on blue block (it rests on red block)" \
        in wrong.detail
    assert [a[0] for a in wrong.actions] == ["pick", "place", "pick", "place"]
    assert right.passed and right.actions == []  # already reported by the previous expect


@pytest.mark.parametrize(("steps", "words"), [
    ([{"dance": "now"}], "unknown step kind 'dance'"),
    ([{"say": "a", "wait": 1}], "one key"),
    ([{"wait": -1}], "seconds"),
    ([{"expect": {"on": [["sofa", "left table"]]}}], "'sofa' is not an object"),
    ([{"expect": {"in": [["cheezit", "zone 9"]]}}], "'zone 9' is not a zone or area"),
    ([{"expect": {"error": "OOPS"}}], "unknown error code 'OOPS'"),
    ([{"expect": {"colour": "red"}}], "unknown key"),
    ([{"move": {"object": "cheezit", "to": "moon"}}], "'moon' is not an object, surface or zone"),
    ([{"expect": {"draft": {"trigger": "sometimes"}}}], "draft.trigger"),
    ([], "expected a list of steps"),
])
def test_unusable_scenarios_name_step_and_field(write_yaml: Any, steps: list[Any],
                                                words: str) -> None:
    with pytest.raises(ScenarioError) as info:
        load_scenario(_scenario(write_yaml, steps))
    assert words in str(info.value)
    assert "s.yaml" in str(info.value)


def test_bad_scene_reference_is_unusable(write_yaml: Any) -> None:
    path = write_yaml("s.yaml", {"scene": "missing.yaml", "steps": [{"wait": 1}]})
    with pytest.raises(ScenarioError, match="missing.yaml"):
        load_scenario(path)


def test_inline_scene(write_yaml: Any) -> None:
    scene = {"surfaces": [{"name": "table", "kind": "table", "center": [0.5, 0],
                           "size": [0.5, 0.5]}],
             "objects": [{"name": "cube", "kind": "block", "color": "red", "size": 0.05,
                          "on": "table", "at": [0.5, 0.0]}]}
    steps = [{"expect": {"on": [["cube", "table"]]}}]
    path = write_yaml("s.yaml", {"scene": scene, "steps": steps})
    assert run_scenario(load_scenario(path)).passed


def test_cli_exit_codes_and_json(write_yaml: Any) -> None:
    good = _marcer("scenario", "run", str(SCENARIOS / "00_move_and_settle.yaml"), "--json")
    assert good.returncode == 0, good.stderr
    report = json.loads(good.stdout)
    assert report["passed"] is True and report["steps"][0]["kind"] == "expect"
    assert set(report) == {"scenario", "passed", "sim_seconds", "wall_seconds", "steps"}
    assert set(report["steps"][0]) == {"index", "kind", "passed", "detail", "intent", "reply",
                                       "error", "actions"}

    wrong = _scenario(write_yaml, [{"expect": {"on": [["glass", "top shelf"]]}}])
    failed = _marcer("scenario", "run", str(wrong))
    assert failed.returncode == 1
    assert "glass is not on top shelf" in failed.stdout

    bad = write_yaml("bad.yaml", {"scene": SCENE, "steps": [{"jump": 1}]})
    unusable = _marcer("scenario", "run", str(bad))
    assert unusable.returncode == 2 and "unknown step kind 'jump'" in unusable.stderr
