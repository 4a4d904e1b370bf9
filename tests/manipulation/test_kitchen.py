"""Pick and place every kind of kitchen object onto every surface and board it fits on.

Outcomes are judged in physics: after settling, Relations must show the object resting
on the target, and nothing else in the scene may have been knocked over or moved away.
"""

from __future__ import annotations

import math

import pytest

from marcer.manipulation import Manipulator, TaskRequest
from marcer.manipulation.geometry import Transform
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneSpec, load_scene, parse_scene
from marcer.sim.world import World
from marcer.yamlio import load_yaml
from tests.conftest import SCENES
from tests.manipulation.conftest import relations

KITCHEN = load_scene(SCENES / "kitchen.yaml")
TARGETS = ["right table", "left table", "bottom shelf", "top shelf", "dish area"]
OBJECTS = [o.name for o in KITCHEN.objects]  # box, cylinder, two bottles, cup, sponge


def _fits(spec: SceneSpec, obj: str, target: str) -> bool:
    """Whether the object fits on the target at all (its height under the board above)."""
    layout = Layout(spec)
    region = layout.regions[target]
    room = layout.clearance_above(region, *region.center)
    return math.isinf(room) or layout.objects[obj].dims[2] < room - 0.05


@pytest.mark.slow
@pytest.mark.parametrize("obj", OBJECTS)
def test_pick_and_place_each_object_on_each_surface(obj: str) -> None:
    failures = []
    for target in TARGETS:
        if not _fits(KITCHEN, obj, target):
            continue
        with World(KITCHEN) as world:
            manip = Manipulator(KITCHEN, seed=2)
            start = {n: world.object_pose(n).position for n in world.objects if n != obj}
            pick = manip.run(world, TaskRequest("pick", object=obj))
            place = manip.run(world, TaskRequest("place", target=target)) if pick.ok else None
            rel = relations(world)
            manip.close()
            if not (place and place.ok and rel.on(obj, target)):
                why = (place or pick).failure
                pose = world.object_pose(obj)
                failures.append(f"{obj} -> {target}: {why}, support {rel.support_of(obj)}, "
                                f"at {pose.position}, {pose.orientation}")
                continue
            assert place.report and pick.report
            assert max(pick.report.max_penetration_mm, place.report.max_penetration_mm) <= 2.0
            for other, pos in start.items():
                moved = math.dist(pos, world.object_pose(other).position)
                assert moved < 0.01, f"{other} moved {moved * 1000:.0f} mm during {obj}->{target}"
    assert not failures, "\n".join(failures)


@pytest.mark.slow
@pytest.mark.parametrize("obj", ["cheezit", "pringles"])
def test_objects_under_a_board_are_taken_with_side_grasps(obj: str) -> None:
    raw = load_yaml((SCENES / "kitchen.yaml").read_text())
    for entry in raw["objects"]:
        if entry["name"] == obj:
            entry["on"], entry["at"] = "bottom shelf", [0.10, 0.68]  # under the top board
    spec = parse_scene(raw)
    with World(spec) as world:
        manip = Manipulator(spec)
        pick = manip.run(world, TaskRequest("pick", object=obj))
        assert pick.ok, pick.failure
        ee = world.robot.ee_pose()
        approach_axis = Transform(ee.position, ee.orientation).axis(2)
        assert abs(approach_axis[2]) < 0.2  # the hand came in level, not from above
        assert manip.run(world, TaskRequest("place", target="right table")).ok
        assert relations(world).on(obj, "right table")
        manip.close()
