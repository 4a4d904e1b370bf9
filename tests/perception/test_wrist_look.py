"""The wrist look in closed loop: the system looks closely at what it is about to grasp and at
what it has just set down, and the next frame fuses that view (rgbd only; mocap does nothing)."""

from __future__ import annotations

import math

import pytest

from marcer.config import Settings
from marcer.manipulation.geometry import top_down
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
        start = system.world.object_state("glass").position
        system.achieve(parse_goal("on(glass, left table)"))
        assert system.run_until_idle(120.0)
        assert system.outcome.error is None, system.outcome.reply
        assert len(mode.looks) >= 2 and all(d.camera == "wrist" for d in mode.looks)
        first, last = mode.looks[0], mode.looks[-1]
        truth = system.world.object_state("glass").position
        # Both looks find the glass; a cup is grasped from the side, so the close views see
        # part of it (a smaller footprint, 1-2 cm off), which fusion keeps out of the pose:
        # the belief stays exact (a top-down look's refinement: test_cameras).
        assert first.color == last.color == "white"
        assert math.dist(first.position[:2], start[:2]) < 0.025
        assert math.dist(last.position[:2], truth[:2]) < 0.025
        glass = system.graph.object("glass")
        assert glass.kind == "cup" and math.dist(glass.position, truth) < 0.005
    finally:
        system.close()


def test_the_refresh_after_a_failure_looks_closely_at_what_failed() -> None:
    system = System(load_scene(SCENES / "blocks.yaml"), Settings(perception="rgbd"))
    try:
        mode = system.perception
        assert isinstance(mode, RgbdPerception)
        truth = system.world.object_state("blue block").position
        # The hand above the stack's top block, as after a failed grasp or place there.
        motion = system.motion.manipulator.motion
        pose = top_down((truth[0], truth[1], truth[2] + 0.25), 90.0)
        q = motion.ik(pose, motion.seeds_for(pose, list(motion.home)))
        assert q is not None
        system.world.robot.reset(q)
        system.refresh_belief("")  # a failure about no object: no close look
        assert not mode.looks
        system.refresh_belief("blue block")
        assert len(mode.looks) == 1 and mode.looks[0].color == "blue"
        assert math.dist(mode.looks[0].position[:2], truth[:2]) < 0.01
        assert math.dist(system.graph.object("blue block").position, truth) < 0.005
    finally:
        system.close()
