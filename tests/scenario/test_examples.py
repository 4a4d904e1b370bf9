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
def test_example_scenario_passes(name: str, perception: str,
                                 request: pytest.FixtureRequest) -> None:
    # mocap: as the file says (its default); rgbd as `marcer scenario run FILE --perception
    # rgbd`, the command line's mode winning over the file's.
    if (name, perception) == ("timed_rules.yaml", "rgbd"):
        request.applymarker(pytest.mark.xfail(strict=False, reason=(
            "issue 16: with OMPL's random state as a pytest-xdist worker leaves it (seeded "
            "once per process), the glass's place on the top shelf ends with the hand still "
            "holding it, three times, and the glass slips on the way back to ready: failed in "
            "2 of 2 CI runs and in the parallel part run alone (2026-12-24); passed 15 of 15 "
            "runs of the scenario alone, 3 at once, or with OMPL seeds 1-6. Cause not found")))
    overrides = {"perception": perception} if perception != "mocap" else {}
    result = Runner(load_scenario(SCENARIOS / name), overrides=overrides).run()
    failed = [(s.index, s.kind, s.detail) for s in result.steps if not s.passed]
    assert result.passed, failed
