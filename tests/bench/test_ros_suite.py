"""The `ros` benchmark suite in quick mode: ROS and in-process goal to first motion, side by
side, and the plumbing's costs (a real roscore and every core node as its own process)."""

from __future__ import annotations

import pytest

from marcer.bench import SUITES, BenchOptions, Progress

UNITS = {"inprocess_goal_to_first_motion_seconds": "s", "ros_goal_to_first_motion_seconds": "s",
         "ros_overhead_ratio": "ratio", "ros_nodes_start_seconds": "s",
         "ros_service_round_trip_ms": "ms", "ros_joint_states_hz": "1/s"}


@pytest.mark.slow
def test_quick_suite_reports_every_metric() -> None:
    seen: list[tuple[str, int, int]] = []
    metrics = SUITES["ros"](BenchOptions(quick=True),
                            Progress(lambda label, done, total: seen.append((label, done, total))))
    assert {m.name: m.unit for m in metrics} == UNITS
    values = {m.name: m.value for m in metrics}
    assert all(v > 0 for v in values.values()), values
    assert values["ros_overhead_ratio"] == pytest.approx(
        values["ros_goal_to_first_motion_seconds"]
        / values["inprocess_goal_to_first_motion_seconds"], rel=1e-3)
    goal_rows = [m for m in metrics if m.name.endswith("goal_to_first_motion_seconds")]
    assert all(m.params["runs"] == 1 for m in goal_rows)
    assert seen[-1][1] == seen[-1][2]  # progress ends complete
