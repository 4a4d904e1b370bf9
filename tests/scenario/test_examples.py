"""Every example scenario passes end to end: text in, physics checked."""

from __future__ import annotations

import pytest

from marcer.scenario.runner import run_scenario
from marcer.scenario.spec import load_scenario
from tests.conftest import SCENARIOS


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(p.name for p in SCENARIOS.glob("*.yaml")))
def test_example_scenario_passes(name: str) -> None:
    result = run_scenario(load_scenario(SCENARIOS / name))
    failed = [(s.index, s.kind, s.detail) for s in result.steps if not s.passed]
    assert result.passed, failed
