"""The PyBullet world: built as the scene says, truth readable, teleports, cameras."""

from __future__ import annotations

import numpy as np
import pytest

from marcer import robots
from marcer.scene.layout import ZoneBox
from marcer.scene.spec import load_scene
from marcer.sim.camera import CameraSpec
from marcer.sim.world import World
from tests.conftest import SCENES


@pytest.fixture(scope="module")
def kitchen_world():  # type: ignore[no-untyped-def]
    world = World(load_scene(SCENES / "kitchen.yaml"))
    yield world
    world.close()


def test_objects_start_where_the_scene_says(kitchen_world: World) -> None:
    for name, placement in kitchen_world.layout.placements.items():
        pos = kitchen_world.object_pose(name).position
        assert np.allclose(pos, placement.position, atol=0.003), name


def test_stacks_settle_in_place() -> None:
    with World(load_scene(SCENES / "blocks.yaml")) as world:
        world.step(480)
        z = world.object_pose("blue block").position[2]
        assert z == pytest.approx(0.075, abs=0.002)
        assert world.max_object_speed() < 0.01


def test_robot_model_and_home_pose(kitchen_world: World) -> None:
    model = robots.get("panda")
    assert np.allclose(kitchen_world.robot.joint_positions(), model.home, atol=0.02)
    assert kitchen_world.robot.gripper_width() == pytest.approx(model.gripper_opening_m, abs=0.005)
    with pytest.raises(KeyError, match="known: .*panda"):
        robots.get("baxter")


def test_teleport_puts_object_at_rest(kitchen_world: World) -> None:
    kitchen_world.teleport("sponge", (0.60, 0.36, 0.016), yaw_deg=30)
    kitchen_world.step(120)
    pose = kitchen_world.object_pose("sponge")
    assert np.allclose(pose.position[:2], (0.60, 0.36), atol=0.002)
    assert pose.yaw_deg == pytest.approx(30, abs=1)
    with pytest.raises(KeyError, match="sofa"):
        kitchen_world.teleport("sofa", (0, 0, 0))


def test_render_rgb_depth_segmentation(kitchen_world: World) -> None:
    cam = CameraSpec(eye=(0.5, -0.3, 0.8), target=(0.5, -0.3, 0.0), up=(1, 0, 0), width=160,
                     height=120)
    img = kitchen_world.render(cam)
    assert img.rgb.shape == (120, 160, 3) and img.rgb.dtype == np.uint8
    assert img.depth_m.shape == (120, 160) and img.segmentation.shape == (120, 160)
    # Looking straight down at the left table: its top is 0.8 m away, the cheezit sticks up.
    ids = {img.labels.get(int(i)) for i in np.unique(img.segmentation)}
    assert {"left table", "cheezit"} <= ids
    table = img.segmentation == kitchen_world.static["left table"][0]
    assert np.median(img.depth_m[table]) == pytest.approx(0.8, abs=0.01)
    # Deprojected table pixels lie on the table's top plane.
    pts = img.points_world()[table]
    assert np.median(pts[:, 2]) == pytest.approx(0.0, abs=0.003)


def test_zones_can_be_added_moved_and_removed(kitchen_world: World) -> None:
    kitchen_world.set_zone(ZoneBox("zone 3", (0.5, 0.3), (0.1, 0.1, 0.1), 0.0, "right table"))
    assert "zone 3" in kitchen_world.zones and kitchen_world.zone_bodies["zone 3"]
    kitchen_world.set_zone(ZoneBox("zone 3", (0.6, 0.3), (0.1, 0.1, 0.1), 0.0, "right table"))
    assert kitchen_world.zones["zone 3"].center == (0.6, 0.3)
    kitchen_world.remove_zone("zone 3")
    assert "zone 3" not in kitchen_world.zones and "zone 3" not in kitchen_world.zone_bodies


def test_zones_never_collide(kitchen_world: World) -> None:
    # The cheezit dropped through zone 1's wireframe lands on the table, untouched by it.
    kitchen_world.teleport("cheezit", (0.42, -0.32 + 0.08, 0.2))
    kitchen_world.step(480)
    assert kitchen_world.object_pose("cheezit").position[2] == pytest.approx(0.075, abs=0.003)


def test_a_still_world_reuses_its_frame_and_any_motion_renders_anew() -> None:
    """reuse_still_frames: the same frame while nothing moves (no render time spent, a copy
    the caller may change), a new one once an object, the robot or a zone moved."""
    with World(load_scene(SCENES / "blocks.yaml"), reuse_still_frames=True) as world:
        cam = CameraSpec(width=160, height=120)
        first = world.render(cam, hide_zones=True)
        first.rgb[:] = 0  # the caller's copy: the kept frame must not change with it
        again = world.render(cam, hide_zones=True)
        assert again.render_ms == 0.0 and again.rgb.any()
        world.step(10)  # the blocks rest: still the same frame
        assert world.render(cam, hide_zones=True).render_ms == 0.0
        name = next(iter(world.objects))
        world.teleport(name, (0.45, 0.3, 0.03))
        moved = world.render(cam, hide_zones=True)
        assert moved.render_ms > 0.0 and not np.array_equal(moved.depth_m, again.depth_m)
        q = world.robot.joint_positions()
        world.robot.reset([q[0] + 0.3, *q[1:]])
        assert world.render(cam, hide_zones=True).render_ms > 0.0
        world.set_zone(ZoneBox("zone 1", (0.5, 0.0), (0.12, 0.12, 0.2), 0.0))
        assert world.render(cam).render_ms > 0.0  # the person's view shows zones
    with World(load_scene(SCENES / "blocks.yaml")) as world:  # off by default: benchmarks
        world.render(cam, hide_zones=True)
        assert world.render(cam, hide_zones=True).render_ms > 0.0
