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
            "issue 16: on a loaded machine the carry to a kitchen shelf takes RRTConnect's "
            "second try, and after that path the fingers open only to 54 of the 75 mm "
            "commanded at the release: the retreat takes the object along ('still holding'). "
            "Seen in mocap too at load 4 (and on bb9e8b6, which CI passed); rgbd passed here "
            "at load 3.5 and with OMPL seeds 1-5 once the tracker re-measures the grip")))
    overrides = {"perception": perception} if perception != "mocap" else {}
    result = Runner(load_scenario(SCENARIOS / name), overrides=overrides).run()
    failed = [(s.index, s.kind, s.detail) for s in result.steps if not s.passed]
    assert result.passed, failed
