"""The plan preview's timeline and the demo loop, without a browser."""

from __future__ import annotations

import threading

import numpy as np

from marcer.manipulation.solution import Segment, Solution
from marcer.scene.spec import load_scene
from marcer.system import System
from marcer.ui.loop import DemoLoop
from marcer.ui.preview import Timeline
from tests.conftest import SCENES

JOINTS = [f"panda_joint{i}" for i in range(1, 8)]


def test_timeline_joins_segments_on_one_time_axis() -> None:
    a = Segment("free", "to a", JOINTS, [[0.0] * 7, [1.0] * 7], [0.0, 2.0])
    grip = Segment("gripper", "close", JOINTS, [[1.0] * 7], [0.0, 0.5], gripper_width_m=0.02)
    b = Segment("retreat", "up", JOINTS, [[1.0] * 7, [2.0] * 7], [0.0, 1.0])
    tl = Timeline.of(Solution("pick", "red block", [a, grip, b]), open_m=0.08)
    assert tl.duration_s == 3.5
    q, width = tl.at(1.0)
    assert np.allclose(q, 0.5) and width == 0.08
    q, width = tl.at(3.0)
    assert np.allclose(q, 1.5) and width == 0.02


def test_empty_solution_gives_a_still_timeline() -> None:
    tl = Timeline.of(Solution("ready", "", []), open_m=0.08)
    q, width = tl.at(1.0)
    assert q.shape == (7,) and width == 0.08


def test_loop_paces_to_speed_and_runs_calls_between_ticks() -> None:
    system = System(load_scene(SCENES / "blocks.yaml"))
    try:
        loop = DemoLoop(system, speed=2.0)
        fut = loop.call(lambda: system.clock.sim_s)
        thread = threading.Thread(target=loop.run, kwargs={"max_wall_s": 1.0})
        thread.start()
        thread.join(10.0)
        assert fut.result(1.0) >= 0.0
        assert 1.0 <= system.clock.sim_s <= 2.3  # at most 2 s simulated per wall second
    finally:
        system.close()
