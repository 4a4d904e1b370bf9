"""The closed-loop part of the perception suite: its frozen scene distribution and its rows."""

from __future__ import annotations

import math

import pytest

from marcer.bench import closed_loop
from marcer.bench.registry import Progress


@pytest.mark.parametrize("task", closed_loop.TASKS)
def test_every_task_draws_valid_seeded_scenes(task: str) -> None:
    for seed in range(30):
        trial = closed_loop.make_trial(task, seed)
        assert trial == closed_loop.make_trial(task, seed)  # seeded: the same scene again
        spots = [tuple(o.at) for o in trial.spec.objects if o.on == "table" and o.at]
        assert all(math.dist(a, b) > closed_loop.SPACING_M
                   for i, a in enumerate(spots) for b in spots[i + 1:])
        assert trial.goal is not None or trial.actions
    stack = closed_loop.make_trial("stack-4", 1).goal
    assert stack is not None and len(stack.literals) == 3


def test_unknown_tasks_are_named() -> None:
    assert closed_loop.parse_tasks(None) == list(closed_loop.TASKS)
    assert closed_loop.parse_tasks("pour-into-glass, wipe-table") == ["pour-into-glass",
                                                                      "wipe-table"]
    with pytest.raises(ValueError, match="juggle"):
        closed_loop.parse_tasks("pour-into-glass,juggle")


@pytest.mark.slow
def test_one_pick_place_scene_in_closed_loop_reports_its_rows() -> None:
    rows = closed_loop.closed_loop_metrics(["pick-place"], ["mocap"], [0], Progress())
    by_name = {m.name: m for m in rows}
    rate = by_name["closed_loop_success_rate"]
    assert rate.params["mode"] == "mocap" and rate.params["task"] == "pick-place"
    assert rate.value == 1.0, rate.params["failures"]
    # Motion capture (no noise by default) believes the truth: well under a millimetre.
    assert by_name["closed_loop_position_error_mm_median"].value < 1.0


@pytest.mark.slow
def test_a_rocking_bottle_is_judged_once_at_rest() -> None:
    """Let go a little off upright, a bottle rocks on its rim; the judging waits until all is
    at rest (it waited half a second after the last action, and a bottle pushed by the
    retreating fingers still rocked then: "not standing" in pour trials, upright 0.25 s on)."""
    import pybullet as p

    from marcer.config import Settings
    from marcer.scene.relations import is_settled
    from marcer.system import System

    trial = closed_loop.make_trial("pour-into-glass", 5006)
    system = System(trial.spec, Settings().merged(perception="mocap", seed=0))
    try:
        world = system.world
        x, y, _ = world.object_pose("bottle").position
        tilt = math.radians(3.0)  # on its rim (the bottle is 18 cm tall, 5.5 cm across)
        z = 0.09 * math.cos(tilt) + 0.0275 * math.sin(tilt) + 0.0003
        p.resetBasePositionAndOrientation(world.objects["bottle"], [x, y, z],
                                          p.getQuaternionFromEuler([tilt, 0, 0]),
                                          physicsClientId=world.client)
        world.wake()
        closed_loop._settle(system)
        assert all(is_settled(o) for o in world.state().objects.values())
        assert system.relations().on("bottle", "table")
    finally:
        system.close()
