"""SceneGraph on hand-built scenes and detections: relations, zones, queries (no simulator)."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from marcer.scene.detection import Detection
from marcer.scene.graph import GRIPPER, SceneGraph
from marcer.scene.spec import SceneSpec, load_scene, parse_scene
from tests.conftest import SCENES


def _graph(name: str) -> SceneGraph:
    return SceneGraph(load_scene(SCENES / f"{name}.yaml"))


def _moved(g: SceneGraph, name: str, position: tuple[float, float, float],
           yaw_deg: float = 0.0) -> list[Detection]:
    """Every object where the graph believes it, except one that was moved."""
    return [replace(d, position=position, yaw_deg=yaw_deg) if d.id == name else d
            for d in g.detections()]


def shelf_scene() -> SceneSpec:
    return parse_scene({
        "name": "shelf", "user": {"position": [1.2, 0.0]},
        "surfaces": [
            {"name": "table", "kind": "table", "center": [0.5, 0.0], "size": [0.4, 0.4]},
            {"name": "shelf", "kind": "shelf", "center": [0.1, 0.6], "size": [0.36, 0.36],
             "levels": [{"name": "bottom shelf", "top": 0.02},
                        {"name": "top shelf", "top": 0.30, "depth": 0.14}]},
            {"name": "mat", "kind": "area", "on": "table", "center": [0.55, 0.1],
             "size": [0.12, 0.12]}],
        "objects": [
            {"name": "cube", "kind": "block", "color": "red", "size": 0.05, "on": "bottom shelf",
             "at": [0.1, 0.5]},
            {"name": "can", "kind": "cylinder", "color": "green", "size": [0.06, 0.1],
             "on": "top shelf", "at": [0.1, 0.7]},
            {"name": "box", "kind": "box", "color": "blue", "size": [0.05, 0.08, 0.04],
             "on": "mat", "at": [0.55, 0.1]},
            {"name": "lid", "kind": "block", "color": "yellow", "size": 0.04, "on": "box"}],
    })


def test_stacks_support_and_clear() -> None:
    g = _graph("blocks")
    assert g.support_of("blue block") == "red block"
    assert g.support_of("red block") == "table"
    assert g.supported_by("red block") == ["blue block"]
    assert sorted(g.supported_by("table")) == ["red block", "yellow block"]
    assert g.is_clear("blue block") and not g.is_clear("red block")
    assert g.objects_in("table") == ["blue block", "green block", "red block", "yellow block"]
    assert ("yellow block", "green block", "supports") in g.edges()


def test_update_recomputes_relations_from_detections() -> None:
    g = _graph("blocks")
    g.update(_moved(g, "blue block", (0.40, 0.25, 0.025)), time_s=1.0)
    assert g.support_of("blue block") == "table"
    assert g.is_clear("red block")
    # Stack it on the yellow/green tower: its underside meets the green block's top.
    g.update(_moved(g, "blue block", (0.452, -0.198, 0.125), yaw_deg=30.0))
    assert g.support_of("blue block") == "green block"
    assert g.time_s == 1.0


def test_support_needs_the_centre_over_the_top_face() -> None:
    g = _graph("blocks")
    # At the right height but beside the red block: nothing holds it up.
    g.update(_moved(g, "blue block", (0.55, 0.22, 0.075)))
    assert g.support_of("blue block") is None


def test_shelves_and_areas() -> None:
    g = SceneGraph(shelf_scene())
    assert g.support_of("cube") == "bottom shelf"
    assert g.support_of("can") == "top shelf"
    assert g.supported_by("shelf") == ["can", "cube"]
    assert g.objects_in("shelf") == ["can", "cube"]
    assert ("shelf", "top shelf", "has_part") in g.edges()
    assert g.support_of("box") == "table"
    assert g.objects_in("mat") == ["box", "lid"]
    assert g.supported_by("mat") == ["box"]
    assert g.support_of("lid") == "box"
    assert ("mat", "box", "has_inside") in g.edges()
    g.update(_moved(g, "box", (0.42, -0.1, 0.02)))
    # Only the box was seen to move: the lid is believed where it was, now unsupported.
    assert g.objects_in("mat") == ["lid"]
    assert g.support_of("lid") is None and g.support_of("box") == "table"


def test_zone_add_move_resize_remove_updates_has_inside() -> None:
    g = _graph("kitchen")
    assert g.objects_in("zone 1") == []
    g.move_zone("zone 1", (0.58, -0.22))
    assert g.objects_in("zone 1") == ["cheezit"]
    g.resize_zone("zone 1", (0.40, 0.40, 0.30))
    assert set(g.objects_in("zone 1")) == {"bottle", "cheezit", "pringles"}
    g.set_zone("zone 3", (0.40, 0.40), (0.1, 0.1, 0.2), on="right table")
    assert g.objects_in("zone 3") == ["glass"]
    assert g.zones["zone 3"].bottom == 0.0
    # A zone follows the objects too: move the glass out of it.
    g.update(_moved(g, "glass", (0.55, 0.40, 0.05)))
    assert g.objects_in("zone 3") == []
    g.remove_zone("zone 1")
    assert "zone 1" not in g.g and not g.edges("has_inside") or all(
        u != "zone 1" for u, _, _ in g.edges("has_inside"))
    with pytest.raises(KeyError):
        g.objects_in("zone 1")
    with pytest.raises(ValueError):
        g.set_zone("cheezit", (0.5, 0.0), (0.1, 0.1, 0.1))


def test_zone_height_matters() -> None:
    g = _graph("kitchen")
    g.set_zone("low", (0.58, -0.22), (0.1, 0.1, 0.05), on="left table")
    assert g.objects_in("low") == []  # the cheezit's centre is 7.5 cm up
    g.resize_zone("low", (0.1, 0.1, 0.1))
    assert g.objects_in("low") == ["cheezit"]


def test_object_filters() -> None:
    g = _graph("twins")
    assert g.objects(color="green", size="big") == ["big green block"]
    assert g.objects(color="green", size="small") == ["small green block"]
    assert g.objects(color="red", size="big") == ["red block 1", "red block 2"]
    assert g.objects(kind="block", color="yellow") == ["yellow block"]
    assert g.objects(size=0.04) == ["small green block"]
    k = _graph("kitchen")
    assert k.objects(category="snacks") == ["cheezit", "pringles"]
    assert k.objects(kind="bottle") == ["bottle", "mustard"]
    assert k.resolve("water bottle") == "bottle"
    assert k.resolve("table on the left") == "left table"
    with pytest.raises(ValueError):
        g.objects(size="gigantic")


def test_held_object_and_missing_objects() -> None:
    g = _graph("twins")
    g.set_held("red block 1")
    assert g.held() == "red block 1"
    assert (GRIPPER, "red block 1", "holds") in g.edges()
    assert g.support_of("red block 1") is None
    others = [d for d in g.detections() if d.id not in ("red block 1", "yellow block")]
    g.update(others)
    assert "red block 1" in g.objects() and "yellow block" not in g.objects()
    g.set_held(None)
    assert g.edges("holds") == []


def test_unknown_detection_becomes_an_object() -> None:
    g = _graph("twins")
    new = Detection("purple block", "block", "purple", (0.7, 0.3, 0.025), 10.0,
                    (0.05, 0.05, 0.05), 0.9, 2.0)
    g.update([*g.detections(), new], time_s=2.0)
    assert g.objects(color="purple") == ["purple block"]
    assert g.support_of("purple block") == "table"
    assert g.object("purple block").seen_s == 2.0


def test_snapshot_is_json() -> None:
    g = _graph("kitchen")
    g.set_held("sponge")
    snap = json.loads(json.dumps(g.snapshot()))
    assert snap["held"] == "sponge"
    names = {o["name"]: o for o in snap["objects"]}
    assert names["cheezit"]["support"] == "left table"
    assert {z["name"] for z in snap["zones"]} == {"zone 1", "zone 2"}
    assert {"from": "gripper", "to": "sponge", "relation": "holds"} in snap["edges"]
    assert any(s["name"] == "shelf" and s["boards"] == ["bottom shelf", "top shelf"]
               for s in snap["surfaces"])


def test_a_scene_object_that_returns_keeps_its_identity() -> None:
    g = _graph("kitchen")
    g.update([d for d in g.detections() if d.id != "cheezit"])
    assert "cheezit" not in g.objects()
    back = Detection("cheezit", "box", "red", (0.6, -0.3, 0.075), 0.0, (0.05, 0.11, 0.15))
    g.update([*g.detections(), back])
    assert g.objects(category="snacks") == ["cheezit", "pringles"]


def test_the_held_object_keeps_its_size() -> None:
    g = _graph("twins")
    g.set_held("red block 1")
    lifted = [replace(d, position=(0.5, -0.25, 0.3), size_m=(0.05, 0.05, 0.32))
              if d.id == "red block 1" else d for d in g.detections()]
    g.update(lifted)
    assert g.object("red block 1").size_m == (0.05, 0.05, 0.05)
    assert g.object("red block 1").position[2] == 0.3
