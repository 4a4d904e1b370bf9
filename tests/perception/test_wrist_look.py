"""The wrist look in closed loop: the system looks closely at what it is about to grasp and at
what it has just set down, and the next frame fuses that view (rgbd only; mocap does nothing)."""

from __future__ import annotations

import math

import pytest

from marcer.config import Settings
from marcer.perception import RgbdPerception
from marcer.planning.goals import parse_goal
from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENES

pytestmark = pytest.mark.slow


def test_looks_before_the_grasp_and_after_the_place() -> None:
    system = System(load_scene(SCENES / "kitchen.yaml"), Settings(perception="rgbd"))
    try:
        mode = system.perception
        assert isinstance(mode, RgbdPerception)
        system.achieve(parse_goal("on(glass, left table)"))
        assert system.run_until_idle(120.0)
        assert system.outcome.error is None, system.outcome.reply
        assert len(mode.looks) >= 2 and all(d.camera == "wrist" for d in mode.looks)
        first, last = mode.looks[0], mode.looks[-1]
        assert first.color == last.color == "white"
        truth = system.world.object_state("glass").position
        assert math.dist(last.position, truth) < 0.008
        glass = system.graph.object("glass")
        assert glass.kind == "cup" and math.dist(glass.position, truth) < 0.005
    finally:
        system.close()
