"""The `manipulation` benchmark suite in quick mode: metric names and sane values."""

from __future__ import annotations

import random

import pytest

from marcer.bench import SUITES, BenchOptions, Progress
from marcer.bench.manipulation import random_block_scene
from marcer.scene.layout import Layout

NAMES = {"pick_place_success_rate", "stack_success_rate", "motion_plan_seconds_median",
         "motion_plan_seconds_p95", "robot_seconds_per_pick_place_median", "max_penetration_mm",
         "collision_checks_per_plan_median"}


def test_random_scenes_have_3_to_8_blocks_some_stacked() -> None:
    sizes, stacked = [], 0
    for i in range(20):
        spec = random_block_scene(random.Random(i), i)
        sizes.append(len(spec.objects))
        stacked += sum(1 for o in spec.objects if o.on != "table")
        Layout(spec)  # a valid layout
    assert min(sizes) >= 3 and max(sizes) <= 8
    assert stacked > 0
    same = random_block_scene(random.Random(7), 7)
    assert same == random_block_scene(random.Random(7), 7)  # seeded: reproducible


@pytest.mark.slow
def test_quick_suite_reports_every_metric() -> None:
    seen: list[tuple[str, int, int]] = []
    rows = SUITES["manipulation"](BenchOptions(quick=True),
                                  Progress(lambda label, d, t: seen.append((label, d, t))))
    by_name = {m.name: m for m in rows}
    assert set(by_name) == NAMES
    assert seen[-1][1] == seen[-1][2] == 3
    assert by_name["pick_place_success_rate"].value == 1.0
    assert by_name["stack_success_rate"].value == 1.0
    assert 0.0 < by_name["motion_plan_seconds_median"].value < 0.5
    assert by_name["max_penetration_mm"].value <= 2.0
    assert by_name["robot_seconds_per_pick_place_median"].value > 1.0
    blocks = [m for m in rows if m.params.get("scene") != "clutter"]
    assert all(m.to_json()["params"]["scenes"] == 3 for m in blocks)
    clutter = [m for m in rows if m.params.get("scene") == "clutter"]
    assert [m.name for m in clutter] == ["motion_plan_seconds_median", "motion_plan_seconds_p95"]
    assert clutter[0].params["solved"] >= 4


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["xarm6", "kuka_iiwa"])
def test_quick_suite_runs_on_other_robots(robot: str) -> None:
    rows = SUITES["manipulation"](BenchOptions(quick=True, extra={"robot": robot}),
                                  Progress(lambda label, d, t: None))
    by_name = {m.name: m for m in rows}
    assert set(by_name) == NAMES
    assert all(m.params["robot"] == robot for m in rows)
    assert by_name["pick_place_success_rate"].value == 1.0
    assert by_name["stack_success_rate"].value == 1.0
    assert by_name["max_penetration_mm"].value <= 2.0
