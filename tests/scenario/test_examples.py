"""Every example scenario passes end to end: text in, physics checked, with each perception
mode (motion capture, and the RGB-D camera closing the loop)."""

from __future__ import annotations

import pytest

from marcer.scenario.runner import Runner
from marcer.scenario.spec import load_scenario
from tests.conftest import SCENARIOS


@pytest.mark.slow
@pytest.mark.parametrize("perception", ["mocap", "rgbd"])
@pytest.mark.parametrize("name", sorted(p.name for p in SCENARIOS.glob("*.yaml")))
def test_example_scenario_passes(name: str, perception: str) -> None:
    # mocap: as the file says (its default); rgbd as `marcer scenario run FILE --perception
    # rgbd`, the command line's mode winning over the file's.
    overrides = {"perception": perception} if perception != "mocap" else {}
    result = Runner(load_scenario(SCENARIOS / name), overrides=overrides).run()
    failed = [(s.index, s.kind, s.detail) for s in result.steps if not s.passed]
    assert result.passed, failed
