"""stack_two passes on every shipped robot profile (the scene's robot swapped by --robot)."""

from __future__ import annotations

import pytest

from marcer.scenario.runner import run_scenario
from marcer.scenario.spec import load_scenario
from marcer.scene.spec import with_robot
from tests.conftest import SCENARIOS


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["panda", "xarm6", "kuka_iiwa"])
def test_stack_two_passes_with_each_robot(robot: str) -> None:
    import dataclasses

    scenario = load_scenario(SCENARIOS / "stack_two.yaml")
    scenario = dataclasses.replace(scenario, scene=with_robot(scenario.scene, robot))
    result = run_scenario(scenario)
    failed = [(s.index, s.kind, s.detail) for s in result.steps if not s.passed]
    assert result.passed, failed
