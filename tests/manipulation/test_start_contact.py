"""A move stopped on a contact leaves the hand touching something: the next plan rises out of
it first (only out of a shallow contact), so one failure does not strand the arm."""

from __future__ import annotations

import numpy as np

from marcer.manipulation import FailureKind, Manipulator, TaskFailure, TaskRequest
from marcer.manipulation.geometry import top_down
from marcer.manipulation.solution import Solution
from marcer.manipulation.stages import ESCAPE_DEPTH_M
from marcer.sim.world import World
from tests.manipulation.conftest import scene

BOX = {"name": "crate", "kind": "box", "color": "gray", "size": [0.07, 0.07, 0.1],
       "on": "table", "at": [0.45, 0.05]}
CLOSED = 0.0
"""The hand comes down closed, so that its fingers land on the crate's top."""


def _hand_on_the_crate(manip: Manipulator, depth_m: float) -> list[float]:
    """The arm lowered top-down onto the crate until it overlaps it by about depth_m."""
    home = list(manip.scene.robot.model.home)
    q = home
    for z in np.arange(0.35, 0.05, -0.0005):
        pose = top_down((0.45, 0.05, float(z)), 90.0)
        found = manip.motion.ik(pose, manip.motion.seeds_for(pose, q))
        assert found is not None, z
        q = found
        if manip.scene.penetration_m(q) >= depth_m:
            return q
    raise AssertionError("the hand never reached the crate")


def _ready_from(depth_m: float) -> tuple[Manipulator, World, list[float]]:
    spec = scene([BOX])
    world = World(spec, settle_s=0.3)
    manip = Manipulator(spec)
    manip.scene.sync(world.state().objects, list(manip.scene.robot.model.home), CLOSED)
    q = _hand_on_the_crate(manip, depth_m)
    world.robot.reset(q, CLOSED)
    return manip, world, q


def test_a_hand_left_touching_the_crate_rises_out_of_it_and_goes_home() -> None:
    manip, world, _ = _ready_from(0.0008)
    try:
        before = np.array(world.object_pose("crate").position)
        run = manip.run(world, TaskRequest("ready"))
        assert run.ok, run.failure
        assert isinstance(run.plan, Solution)
        first = run.plan.segments[0]
        assert first.kind == "retreat" and "crate" in first.allowed_contacts, first.label
        world.settle(max_s=1.0)
        home = np.array(manip.scene.robot.model.home)
        assert np.abs(np.array(world.robot.joint_positions()) - home).max() < 0.05
        moved = np.linalg.norm(np.array(world.object_pose("crate").position) - before)
        assert moved < 0.003, f"the crate moved {moved * 1000:.1f} mm"
    finally:
        manip.close()
        world.close()


def test_a_hand_deep_in_the_crate_is_stuck_and_says_so() -> None:
    manip, world, q = _ready_from(2 * ESCAPE_DEPTH_M)
    try:
        result = manip.plan(TaskRequest("ready"), world.state(), q, CLOSED)
        assert isinstance(result, TaskFailure), result
        assert result.reason.kind is FailureKind.START_IN_COLLISION
        assert "crate" in result.reason.touches
    finally:
        manip.close()
        world.close()
