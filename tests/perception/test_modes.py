"""Perception modes in the simulator: the registry, mocap, and RGB-D on the example scenes."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from marcer.bench.perception_scenes import match
from marcer.perception import MocapPerception, RgbdPerception, create_mode
from marcer.perception.cameras import head_camera
from marcer.perception.classify import classify_kind
from marcer.scene.spec import load_scene
from marcer.sim.world import World
from tests.conftest import SCENES


@pytest.fixture(scope="module")
def worlds() -> Iterator[dict[str, World]]:
    out = {n: World(load_scene(SCENES / f"{n}.yaml")) for n in ("blocks", "twins", "kitchen")}
    yield out
    for w in out.values():
        w.close()


def test_registry() -> None:
    with pytest.raises(KeyError, match="unknown perception mode"):
        create_mode("sonar")


def test_mocap_is_truth_plus_noise_and_dropout(worlds: dict[str, World]) -> None:
    w = worlds["twins"]
    exact = create_mode("mocap", w)
    truth = w.state().objects
    dets = exact.detect()
    assert {d.id for d in dets} == set(truth)
    for d in dets:
        assert np.allclose(d.position, truth[d.id].position)
        assert d.color == w.layout.objects[d.id].color_name and d.kind == "block"
    noisy = MocapPerception(w, noise_m=0.002, dropout=0.3, seed=1)
    counts, errs = [], []
    for _ in range(200):
        ds = noisy.detect()
        counts.append(len(ds))
        errs += [float(np.linalg.norm(np.subtract(d.position, truth[d.id].position))) for d in ds]
    assert 0.6 < np.mean(counts) / len(truth) < 0.8
    assert 0.002 < float(np.mean(errs)) < 0.005  # 3-D norm of 2 mm per axis: about 3.2 mm


def test_rate() -> None:
    class _W:  # due() needs no world
        pass
    mode = MocapPerception(_W(), rate_hz=5.0)  # type: ignore[arg-type]
    ticks = [t / 240 for t in range(240)]
    assert sum(mode.due(t) for t in ticks) == 5


def test_points_world_is_accurate(worlds: dict[str, World]) -> None:
    w = worlds["blocks"]
    img = w.render()
    pts = img.points_world()
    table = img.segmentation == w.static["table"][0]
    assert abs(float(np.median(pts[table][:, 2]))) < 1e-4
    o = w.object_state("blue block")
    face = pts[img.segmentation == w.objects["blue block"]]
    top = face[np.abs(face[:, 2] - (o.position[2] + 0.025)) < 0.002]
    mid_x = (float(top[:, 0].min()) + float(top[:, 0].max())) / 2
    assert len(top) > 50 and abs(mid_x - o.position[0]) < 1.5e-3
    assert abs(float(np.median(top[:, 2])) - (o.position[2] + 0.025)) < 2e-4
    masked = img.points_world(table)
    assert np.allclose(masked, pts[table])


@pytest.mark.parametrize("scene", ["blocks", "twins"])
def test_rgbd_finds_every_block(worlds: dict[str, World], scene: str) -> None:
    w = worlds[scene]
    mode = RgbdPerception(w)
    dets = mode.detect()
    truth = w.state().objects
    pairs = dict(match(truth, dets))
    assert set(pairs) == set(truth) and len(dets) == len(truth)
    for name, j in pairs.items():
        d = dets[j]
        assert d.color == w.layout.objects[name].color_name
        assert d.kind == "block"
        assert float(np.linalg.norm(np.subtract(d.position, truth[name].position))) < 0.005
        # Coarser frames than 640 x 480 (480 x 360, 320 x 240): a pixel is 4-7 mm on the
        # table, and a face's span is a part of one short.
        assert all(abs(a - b) < 0.0075 for a, b in zip(d.size_m, truth[name].dims, strict=True))
    assert mode.last_pipeline_ms > 0 and mode.last_render_ms > 0


def test_rgbd_sees_objects_not_zones_or_shelves(worlds: dict[str, World]) -> None:
    w = worlds["kitchen"]
    dets = RgbdPerception(w).detect()
    truth = w.state().objects
    pairs = dict(match(truth, dets))
    # The glass is pale (below the saturation gate): depth finds it. Nothing more is found.
    assert set(pairs) == set(truth) and len(dets) == len(pairs)
    kinds = {name: dets[j].kind for name, j in pairs.items()}
    assert kinds == {"cheezit": "box", "pringles": "cylinder", "bottle": "bottle",
                     "mustard": "bottle", "sponge": "sponge", "glass": "cup"}
    assert w.zone_bodies  # the zones are there for people, hidden only from the camera


def test_rgbd_with_depth_noise(worlds: dict[str, World]) -> None:
    from marcer.perception import RgbdConfig
    w = worlds["twins"]
    dets = RgbdPerception(w, config=RgbdConfig(depth_noise_m=0.002)).detect()
    truth = w.state().objects
    pairs = dict(match(truth, dets))
    assert set(pairs) == set(truth)
    errs = [float(np.linalg.norm(np.subtract(dets[j].position, truth[n].position)))
            for n, j in pairs.items()]
    assert float(np.mean(errs)) < 0.004


def test_classify_kind() -> None:
    assert classify_kind((0.05, 0.05, 0.05), False) == "block"
    assert classify_kind((0.11, 0.05, 0.15), False) == "box"
    assert classify_kind((0.07, 0.05, 0.03), False) == "sponge"
    assert classify_kind((0.065, 0.065, 0.10), True) == "cup"
    assert classify_kind((0.065, 0.065, 0.18), True) == "cylinder"
    assert classify_kind((0.05, 0.05, 0.15), True) == "bottle"



def test_head_camera_frames_the_scene_from_the_person(worlds: dict[str, World]) -> None:
    cam = head_camera(worlds["blocks"].layout, (1.2, 0.0))
    assert (cam.width, cam.height) == (640, 480)
    assert cam.eye[0] > 1.0 and abs(cam.eye[1]) < 1e-9 and cam.eye[2] > 0.8
    assert abs(cam.target[0] - 0.55) < 1e-9
