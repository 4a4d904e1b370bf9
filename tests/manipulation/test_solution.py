"""Solutions: timing within joint limits, rest at corners, JSON round trip, held-after."""

from __future__ import annotations

import json

import numpy as np

from marcer import robots
from marcer.errors import ErrorCode
from marcer.manipulation import HandEvent, Solution
from marcer.manipulation.motion import densify
from marcer.manipulation.solution import arm_segment, gripper_segment, time_parameterize

PANDA = robots.get("panda")

NAMES = list(PANDA.arm_joints)


def _speeds(path: list[list[float]], times: list[float]) -> np.ndarray:
    q, t = np.asarray(path), np.asarray(times)
    return np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]


def test_timing_keeps_every_joint_within_its_velocity_limit() -> None:
    rng = np.random.default_rng(3)
    keys = [list(PANDA.home)] + [list(PANDA.home + rng.uniform(-0.8, 0.8, 7)) for _ in range(3)]
    path = densify(keys, 0.02)
    for fraction in (0.2, 0.5, 1.0):
        times = time_parameterize(path, PANDA.velocity_limits, fraction)
        assert times[0] == 0.0 and all(b > a for a, b in zip(times, times[1:], strict=False))
        limit = np.asarray(PANDA.velocity_limits) * fraction
        assert np.all(_speeds(path, times) <= limit * 1.001)


def test_timing_comes_to_rest_at_a_corner() -> None:
    a, b, c = list(PANDA.home), list(PANDA.home), list(PANDA.home)
    b[0] += 1.0
    c[0], c[1] = b[0], c[1] + 1.0
    path = densify([a, b, c], 0.02)
    speeds = _speeds(path, time_parameterize(path, PANDA.velocity_limits, 0.5)).max(axis=1)
    corner = 50  # 1.0 rad in 0.02 rad steps
    assert speeds[corner - 1] < 0.3 * speeds[corner // 2]
    assert speeds[corner] < 0.3 * speeds[corner + 25]


def test_solution_round_trips_through_json() -> None:
    q0 = list(PANDA.home)
    q1 = [v + 0.1 for v in q0]
    sol = Solution(
        task="pick", target="red block",
        segments=[arm_segment("free", "move", NAMES, [q0, q1], PANDA.velocity_limits),
                  gripper_segment("grasp", NAMES, q1, 0.0, 40.0, grasp="red block",
                                  min_width_m=0.04, allowed=["red block"])],
        events=[HandEvent("attach", "red block", 1)], failure_code=ErrorCode.GRASP_FAILED)
    text = json.dumps(sol.to_json())
    back = Solution.from_json(json.loads(text))
    assert back == sol
    assert back.segments[0].joint_names == NAMES
    assert back.duration_s > 0.6


def test_held_after_follows_attach_and_detach_events() -> None:
    sol = Solution(task="x", target="", segments=[],
                   events=[HandEvent("detach", "a", 0), HandEvent("attach", "b", 2)])
    assert sol.held_after("a") == "b"
    assert Solution(task="x", target="", segments=[]).held_after("a") == "a"
    assert Solution(task="x", target="", segments=[],
                    events=[HandEvent("detach", "a", 1)]).held_after("a") is None
