"""Cameras as scene data: declared or default set-ups, intrinsics, sensor noise, fusion of
several cameras' views into one detection per object, and the wrist camera's close look."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pybullet as p
import pytest

from marcer.bench.perception_scenes import match
from marcer.perception import RgbdPerception
from marcer.perception.cameras import scene_cameras
from marcer.perception.fusion import fuse
from marcer.scene.detection import Detection
from marcer.scene.spec import SceneError, parse_scene
from marcer.sim.world import World

TABLE = {"name": "table", "kind": "table", "center": [0.55, 0.0], "size": [0.6, 0.9]}
OBJECTS = [
    {"name": "red block", "kind": "block", "color": "red", "size": 0.05, "on": "table",
     "at": [0.45, -0.15], "yaw": 20},
    {"name": "glass", "kind": "cup", "color": [0.7, 0.85, 0.95], "size": [0.065, 0.10],
     "on": "table", "at": [0.55, 0.12]},
    {"name": "blue box", "kind": "box", "color": "blue", "size": [0.04, 0.09, 0.06],
     "on": "table", "at": [0.66, -0.05], "yaw": -35},
]


def scene(cameras: list[dict[str, Any]] | None = None) -> Any:
    raw: dict[str, Any] = {"surfaces": [TABLE], "objects": OBJECTS}
    if cameras is not None:
        raw["cameras"] = cameras
    return parse_scene(raw)


def errors(world: World, dets: list[Detection]) -> list[float]:
    truth = world.state().objects
    pairs = dict(match(truth, dets))
    assert set(pairs) == set(truth) and len(dets) == len(truth)
    return [float(np.linalg.norm(np.subtract(dets[j].position, truth[n].position)))
            for n, j in pairs.items()]


def test_default_set_up_is_person_overhead_and_wrist() -> None:
    spec = scene()
    assert [(c.name, c.kind) for c in spec.camera_set] == [
        ("person", "fixed"), ("overhead", "fixed"), ("wrist", "wrist")]
    with World(spec) as world:
        person, overhead = scene_cameras(world.layout)
        assert person.eye[0] > 0.9 and overhead.eye[2] > person.eye[2]
        # The overhead one looks nearly straight down at the surfaces' middle.
        assert math.hypot(overhead.eye[0] - overhead.target[0],
                          overhead.eye[1] - overhead.target[1]) < 0.3 * overhead.eye[2]


def test_declared_cameras_are_used_by_name() -> None:
    spec = scene([{"name": "left post", "eye": [0.55, -0.9, 0.8], "target": [0.55, 0.0, 0.0],
                   "resolution": [320, 240]},
                  {"name": "top", "place": "overhead", "resolution": [240, 180]}])
    with World(spec) as world:
        world.settle()
        mode = RgbdPerception(world)
        assert [c.name for c in mode.cameras] == ["left post", "top"] and mode.wrist is None
        dets = mode.detect()
        assert max(errors(world, dets)) < 0.005
        assert {d.camera for d in dets} <= {"left post", "top"}
        assert [i.spec.width for i in mode.last_images] == [320, 240]


def test_intrinsics_match_the_equivalent_field_of_view() -> None:
    # fy from the 55 deg vertical field of view, and a principal point off the centre:
    # detections stay where the objects are (the pipeline's rays follow K).
    f = 120.0 / math.tan(math.radians(27.5))
    spec = scene([{"name": "k", "place": "person", "intrinsics": [f, f, 150.0, 130.0]}])
    with World(spec) as world:
        world.settle()
        assert max(errors(world, RgbdPerception(world).detect())) < 0.005


def test_sensor_noise_and_dropout_are_the_cameras() -> None:
    noisy = [{"name": "person", "place": "person", "noise": {"depth_sd": 0.0015, "dropout": 0.2}},
             {"name": "overhead", "place": "overhead",
              "noise": {"depth_sd": 0.0015, "dropout": 0.2}}]
    with World(scene(noisy)) as world:
        world.settle()
        mode = RgbdPerception(world)
        assert max(errors(world, mode.detect())) < 0.008
        # Dropout is the camera's: about a fifth of the points a perfect sensor's frame has.
        image = mode.last_images[0]
        lossy = len(mode.pipeline._cloud(image)[0])
        perfect = len(mode.pipeline._cloud(replace(image, spec=replace(
            image.spec, dropout=0.0, depth_noise_m=0.0)))[0])
        assert 0.75 < lossy / perfect < 0.85


@pytest.mark.parametrize("bad, field", [
    ([{"name": "a"}], "needs place"),
    ([{"name": "a", "place": "person", "eye": [1, 0, 1]}], "not both"),
    ([{"name": "w", "kind": "wrist", "eye": [1, 0, 1]}], "moves with the hand"),
    ([{"name": "w", "kind": "wrist"}], "at least one camera must be fixed"),
    ([{"name": "a", "place": "person"}, {"name": "a", "place": "overhead"}], "used twice"),
    ([{"name": "a", "place": "person", "noise": {"dropout": 1.5}}], "noise.dropout"),
    ([{"name": "a", "place": "person", "zoom": 2}], "unknown field"),
])
def test_bad_cameras_are_named(bad: list[dict[str, Any]], field: str) -> None:
    with pytest.raises(SceneError, match=field):
        scene(bad)


def _det(color: str, xy: tuple[float, float], camera: str, size: float = 0.05) -> Detection:
    return Detection("", "block", color, (xy[0], xy[1], size / 2), 0.0, (size, size, size),
                     1.0, 0.0, camera)


def test_fuse_one_object_seen_twice_is_one_detection() -> None:
    a, b = _det("red", (0.500, 0.0), "person"), _det("red", (0.504, 0.0), "overhead")
    (one,) = fuse([(a, 300.0), (b, 100.0)], 0.03)
    assert one.camera == "person" and one.position[0] == pytest.approx(0.501)


def test_fuse_keeps_neighbours_and_colours_apart() -> None:
    seen = [(_det("red", (0.5, 0.0), "person"), 300.0),
            (_det("red", (0.56, 0.0), "overhead"), 200.0),
            (_det("blue", (0.5, 0.005), "overhead"), 200.0),
            (_det("red", (0.51, 0.0), "person"), 50.0)]  # one camera: never merged with itself
    assert len(fuse(seen, 0.03)) == 4


def test_fuse_a_partial_view_does_not_pull_the_centre() -> None:
    whole, part = _det("red", (0.5, 0.0), "overhead"), _det("red", (0.512, 0.0), "person", 0.03)
    (one,) = fuse([(whole, 300.0), (part, 250.0)], 0.03)
    assert one.position == whole.position and one.size_m == whole.size_m


def test_wrist_camera_looks_closely_at_what_is_below_the_hand() -> None:
    with World(scene()) as world:
        world.settle()
        mode = RgbdPerception(world)
        glass = world.state().objects["glass"].position
        robot = world.robot
        down = p.getQuaternionFromEuler((math.pi, 0.0, 0.0))
        target = (glass[0], glass[1], glass[2] + 0.25)
        q = p.calculateInverseKinematics(robot.body, robot.ee, target, down,
                                         maxNumIterations=200, residualThreshold=1e-5,
                                         physicsClientId=world.client)
        robot.reset(list(q[:7]))
        seen = mode.look_closely(glass)
        assert seen is not None and seen.camera == "wrist" and seen.kind == "cup"
        assert math.dist(seen.position, glass) < 0.004
        far = (glass[0] + 0.3, glass[1], glass[2])
        assert mode.look_closely(far) is None
