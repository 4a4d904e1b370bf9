"""Objects a saturation gate misses (white, grey, black, glass-like) and thin ones (sponges),
found by depth above the support planes and told apart by size and shape.

The situations were written before any tuning: random placements and yaws of a fixed set
of hard objects on one table (`bench.perception.hard_scene`), the example kitchen, the arm
reaching low over the objects (its own pixels must not become objects), and a frame
without the robot's pixels known.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import replace
from typing import Any

import numpy as np
import pybullet as p
import pytest

from marcer.bench.perception_scenes import hard_scene, match
from marcer.perception import RgbdPerception
from marcer.perception.rgbd import RgbdPipeline
from marcer.scene.spec import load_scene
from marcer.sim.world import World
from tests.conftest import SCENES


def check_all_seen(world: World, dets: list[Any], pos_tol_m: float = 0.005,
                   size_tol_m: float = 0.008) -> None:
    """Every object found once, with its colour name and kind, its pose and size close."""
    truth = world.state().objects
    pairs = dict(match(truth, dets))
    assert set(pairs) == set(truth), f"missed {set(truth) - set(pairs)}"
    extra = [d for k, d in enumerate(dets) if k not in pairs.values()]
    assert not extra, f"extra detections: {extra}"
    for name, j in pairs.items():
        d, obj = dets[j], world.layout.objects[name]
        assert (d.kind, d.color) == (obj.kind, obj.color_name), name
        err = float(np.linalg.norm(np.subtract(d.position, truth[name].position)))
        assert err < pos_tol_m, (name, err)
        got = [*sorted(d.size_m[:2]), d.size_m[2]]
        want = [*sorted(truth[name].dims[:2]), truth[name].dims[2]]
        assert all(abs(a - b) < size_tol_m for a, b in zip(got, want, strict=True)), (name, got)


@pytest.fixture(scope="module")
def kitchen() -> Iterator[World]:
    world = World(load_scene(SCENES / "kitchen.yaml"))
    world.settle()
    yield world
    world.close()


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_hard_objects_found_by_depth(seed: int) -> None:
    with World(hard_scene(seed)) as world:
        world.settle()
        check_all_seen(world, RgbdPerception(world).detect())


def test_hard_objects_close_together() -> None:
    # 9-10 cm between centres: a few centimetres between a mug and a can.
    with World(hard_scene(7, spacing_m=0.095)) as world:
        world.settle()
        check_all_seen(world, RgbdPerception(world).detect())


def test_kitchen_glass_and_sponge(kitchen: World) -> None:
    dets = RgbdPerception(kitchen).detect()
    check_all_seen(kitchen, dets, size_tol_m=0.008)
    truth = kitchen.state().objects
    kinds = {name: dets[j].kind for name, j in match(truth, dets)}
    assert kinds["glass"] == "cup" and kinds["sponge"] == "sponge"


def _reach_over(world: World, xyz: tuple[float, float, float]) -> None:
    """Put the hand at xyz, pointing down (joint reset: the arm stands still there)."""
    robot = world.robot
    down = p.getQuaternionFromEuler((math.pi, 0.0, 0.0))
    q = p.calculateInverseKinematics(robot.body, robot.ee, xyz, down, maxNumIterations=200,
                                     residualThreshold=1e-5, physicsClientId=world.client)
    robot.reset(list(q[:7]))
    assert math.dist(robot.ee_pose().position, xyz) < 0.02


def test_the_arm_over_the_table_is_not_an_object() -> None:
    with World(hard_scene(1)) as world:
        world.settle()
        grey = world.state().objects["grey can"].position
        _reach_over(world, (grey[0], grey[1], grey[2] + 0.16))
        check_all_seen(world, RgbdPerception(world).detect())


def test_without_a_self_filter_only_colours_are_trusted() -> None:
    # A frame with no robot pixels known (the ROS feed): depth alone would take the grey
    # arm for objects, so only saturated objects are reported.
    with World(hard_scene(2)) as world:
        world.settle()
        pipe = RgbdPipeline(world.layout)
        image = world.render(pipe.camera, hide_zones=True)
        bare = replace(image, labels={}, segmentation=np.full_like(image.segmentation, -1))
        colours = {d.color for d in pipe.run(bare)}
        assert colours == {"red", "yellow"}
