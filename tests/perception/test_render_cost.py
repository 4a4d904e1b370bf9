"""What makes sensor frames cheap changes nothing perception sees: the floor left out of them,
and the simulated robot wearing its collision meshes as its visual."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pybullet as p
import pytest

from marcer import robots
from marcer.perception.cameras import scene_cameras
from marcer.perception.rgbd import RgbdConfig, RgbdPipeline
from marcer.scene.spec import parse_scene
from marcer.sim.camera import coarse_visual_urdf, render_frame
from marcer.sim.world import World

TABLE = {"name": "table", "kind": "table", "center": [0.55, 0.0], "size": [0.6, 0.9]}
OBJECTS = [
    {"name": "red block", "kind": "block", "color": "red", "size": 0.05, "on": "table",
     "at": [0.45, -0.15], "yaw": 20},
    {"name": "white mug", "kind": "cup", "color": "white", "size": [0.08, 0.09],
     "on": "table", "at": [0.55, 0.12]},
    {"name": "blue box", "kind": "box", "color": "blue", "size": [0.04, 0.09, 0.06],
     "on": "table", "at": [0.66, -0.05], "yaw": -35},
    {"name": "green block", "kind": "block", "color": "green", "size": 0.04, "on": "red block"},
]


@pytest.fixture(scope="module")
def world() -> Iterator[World]:
    with World(parse_scene({"surfaces": [TABLE], "objects": OBJECTS})) as w:
        w.settle()
        yield w


def test_sensor_frames_leave_the_floor_out_and_put_it_back(world: World) -> None:
    cam = scene_cameras(world.layout)[0]
    people = world.render(cam)
    sensor = world.render(cam, hide_zones=True)
    floor_px = people.segmentation == world.floor
    assert floor_px.mean() > 0.3  # the floor is most of what a person's frame shows
    assert not (sensor.segmentation == world.floor).any()
    assert np.all(sensor.depth_m[floor_px] >= cam.far_m * 0.999)  # no reading there
    # Everything else is the same picture, pixel for pixel.
    assert np.array_equal(sensor.rgb[~floor_px], people.rgb[~floor_px])
    assert np.array_equal(sensor.depth_m[~floor_px], people.depth_m[~floor_px])
    # The floor is back, texture and all, for the next frame a person looks at.
    again = world.render(cam)
    assert np.array_equal(again.rgb, people.rgb)


def test_without_the_floor_the_pipeline_finds_the_same_objects(world: World) -> None:
    for cam in scene_cameras(world.layout):
        with_floor = render_frame(world.client, cam, world.labels)
        without = world.render(cam, hide_zones=True)
        pipe = RgbdPipeline(world.layout, RgbdConfig(camera=cam))
        assert pipe.run(without) == RgbdPipeline(world.layout, RgbdConfig(camera=cam)).run(
            with_floor)
        assert {d.color for d in pipe.run(without)} == {"red", "white", "blue", "green"}


def test_the_arm_renders_its_collision_meshes_the_gripper_its_own(world: World) -> None:
    model = robots.get(world.spec.robot)
    src = ET.parse(robots.resolved_urdf(model)).getroot()
    meshes = {(link.get("name"), kind): [m.get("filename") for c in link.findall(kind)
                                         for m in c.iter("mesh")]
              for link in src.iter("link") for kind in ("visual", "collision")}
    names = {j: p.getJointInfo(world.robot.body, j, physicsClientId=world.client)[12].decode()
             for j in range(p.getNumJoints(world.robot.body, physicsClientId=world.client))}
    names[-1] = p.getBodyInfo(world.robot.body, physicsClientId=world.client)[0].decode()
    # The fingers and the link that carries them (the Panda's hand).
    gripper = {*model.finger_links} | {j.find("parent").get("link") for j in src.iter("joint")
                                       if j.find("child").get("link") in model.finger_links}
    seen: dict[str, int] = {"arm": 0, "gripper": 0}
    for v in p.getVisualShapeData(world.robot.body, physicsClientId=world.client):
        link, geom, mesh, rgba = names[v[1]], v[2], v[4].decode(), v[7]
        if geom == p.GEOM_MESH:
            part = "gripper" if link in gripper else "arm"
            seen[part] += 1
            assert mesh in meshes[(link, "visual" if part == "gripper" else "collision")], link
        assert max(rgba[:3]) - min(rgba[:3]) < 0.3, link  # grey or white: never a hue
    assert seen["arm"] >= 7 and seen["gripper"] == 3
    # Its pixels are still the robot's: the self filter keeps working.
    image = world.render(scene_cameras(world.layout)[0], hide_zones=True)
    assert (image.segmentation == world.robot.body).sum() > 500


def test_coarse_visual_urdf_keeps_links_without_collisions(tmp_path: Path) -> None:
    urdf = tmp_path / "two.urdf"
    urdf.write_text(
        '<robot name="two">'
        '<link name="a"><visual><geometry><mesh filename="/v/a.obj"/></geometry>'
        '<material name="grey"><color rgba="0.5 0.5 0.5 1"/></material></visual>'
        '<collision name="c"><geometry><box size="0.1 0.1 0.1"/></geometry>'
        '<material name="other"/></collision></link>'
        '<link name="b"><visual><geometry><mesh filename="/v/b.obj"/></geometry></visual></link>'
        '<link name="c"><visual><geometry><mesh filename="/v/c.obj"/></geometry></visual>'
        '<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>'
        '<link name="d"><visual><geometry><mesh filename="/v/d.obj"/></geometry></visual>'
        '<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>'
        '<joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>'
        '<joint name="cd" type="fixed"><parent link="c"/><child link="d"/></joint>'
        "</robot>")
    out = coarse_visual_urdf(urdf, keep=["d"])
    assert out == coarse_visual_urdf(urdf, keep=["d"])  # written once per content
    root = ET.parse(out).getroot()
    a, b, c, d = root.findall("link")
    # d is kept, and so is c, its parent (the hand that carries a finger).
    assert [link.find("visual/geometry/mesh") is not None for link in (c, d)] == [True, True]
    (visual,) = a.findall("visual")
    assert visual.find("geometry/box") is not None and visual.find("geometry/mesh") is None
    assert [m.get("name") for m in visual.findall("material")] == ["grey"]
    assert a.find("collision") is not None
    assert b.find("visual/geometry/mesh").get("filename") == "/v/b.obj"  # type: ignore[union-attr]
