"""Physical relations on hand-built snapshots (no simulator) and in physics."""

from __future__ import annotations

import math

import pytest

from marcer.scene.layout import Layout
from marcer.scene.relations import Relations
from marcer.scene.spec import SceneSpec, load_scene
from marcer.scene.state import GripperState, ObjectState, WorldState
from marcer.sim.world import World
from tests.conftest import SCENES


def _quat_yaw(deg: float) -> tuple[float, float, float, float]:
    h = math.radians(deg) / 2
    return (0.0, 0.0, math.sin(h), math.cos(h))


def _block(name: str, x: float, y: float, z: float, yaw: float = 0.0, speed: float = 0.0,
           edge: float = 0.05) -> ObjectState:
    return ObjectState(name, "block", (x, y, z), _quat_yaw(yaw), (edge, edge, edge), speed)


@pytest.fixture(scope="module")
def kitchen() -> SceneSpec:
    return load_scene(SCENES / "kitchen.yaml")


def _state(*objs: ObjectState, gripper: GripperState | None = None) -> WorldState:
    return WorldState(0.0, {o.name: o for o in objs}, gripper or GripperState())


def test_stack_relations_by_hand() -> None:
    layout = Layout(load_scene(SCENES / "blocks.yaml"))
    a = _block("yellow block", 0.45, -0.2, 0.025)
    b = _block("green block", 0.45, -0.2, 0.075, yaw=30)
    c = _block("red block", 0.55, 0.15, 0.025)
    d = _block("blue block", 0.60, 0.30, 0.025)
    rel = Relations(layout, _state(a, b, c, d))
    assert rel.on("green block", "yellow block")
    assert rel.on("yellow block", "table")
    assert not rel.on("green block", "table")
    assert not rel.clear("yellow block") and rel.clear("green block") and rel.clear("red block")
    assert rel.support_of("green block") == "yellow block"
    assert rel.support_of("blue block") == "table"


def test_on_needs_centre_over_support_and_contact() -> None:
    layout = Layout(load_scene(SCENES / "blocks.yaml"))
    base = _block("yellow block", 0.45, -0.2, 0.025)
    overhang = _block("green block", 0.45, -0.2 + 0.03, 0.075)  # centre beyond the top face
    floating = _block("red block", 0.45, -0.2, 0.09)           # 15 mm above the base's top
    rel = Relations(layout, _state(base, overhang, floating, _block("blue block", 0.6, 0.3, 0.025)))
    assert not rel.rests_on("green block", "yellow block")
    assert not rel.rests_on("red block", "yellow block")


def test_moving_object_is_not_on_until_settled() -> None:
    layout = Layout(load_scene(SCENES / "blocks.yaml"))
    sliding = _block("red block", 0.55, 0.15, 0.025, speed=0.2)
    rel = Relations(layout, _state(sliding, _block("yellow block", 0.45, -0.2, 0.025),
                                   _block("green block", 0.45, -0.1, 0.025),
                                   _block("blue block", 0.6, 0.3, 0.025)))
    assert rel.rests_on("red block", "table") and not rel.on("red block", "table")


def test_zones_areas_and_boards_by_hand(kitchen: SceneSpec) -> None:
    layout = Layout(kitchen)
    objs = {
        "cheezit": ObjectState("cheezit", "box", (0.42, -0.32, 0.075), _quat_yaw(0),
                               (0.05, 0.11, 0.15)),
        "sponge": ObjectState("sponge", "sponge", (0.60, 0.36, 0.015), _quat_yaw(0),
                              (0.07, 0.05, 0.03)),
        "glass": ObjectState("glass", "cup", (0.10, 0.70, 0.35), _quat_yaw(0), (0.065, 0.065, 0.1)),
        "mustard": ObjectState("mustard", "bottle", (0.10, 0.50, 0.095), _quat_yaw(0),
                               (0.05, 0.05, 0.15)),
    }
    rel = Relations(layout, WorldState(0.0, objs))
    assert rel.inside("cheezit", "zone 1") and not rel.inside("cheezit", "zone 2")
    assert rel.on("cheezit", "left table")
    assert rel.inside("sponge", "dish area") and rel.on("sponge", "dish area")
    assert rel.on("sponge", "right table")
    assert rel.on("glass", "top shelf") and rel.on("glass", "shelf")
    assert not rel.on("glass", "bottom shelf")
    assert rel.on("mustard", "bottom shelf") and not rel.on("mustard", "top shelf")


def test_holding_needs_both_fingers(kitchen: SceneSpec) -> None:
    layout = Layout(kitchen)
    objs = {"sponge": ObjectState("sponge", "sponge", (0.5, 0.3, 0.3), _quat_yaw(0),
                                  (0.07, 0.05, 0.03))}
    one = Relations(layout, WorldState(0.0, objs, GripperState(frozenset({"sponge"}))))
    both = Relations(layout, WorldState(0.0, objs, GripperState(frozenset({"sponge"}),
                                                                frozenset({"sponge"}))))
    assert one.holding() is None and both.holding() == "sponge"


def test_unknown_names_raise(kitchen: SceneSpec) -> None:
    rel = Relations(Layout(kitchen), WorldState(0.0, {}))
    with pytest.raises(KeyError, match="sofa"):
        rel.on("sofa", "left table")


# -- in physics ------------------------------------------------------------------------------

def test_relations_in_physics_follow_teleports(kitchen: SceneSpec) -> None:
    with World(kitchen) as world:
        def rel() -> Relations:
            return Relations(world.layout, world.state(), zones=world.zones)

        assert rel().on("cheezit", "left table") and not rel().inside("cheezit", "zone 1")
        world.teleport("cheezit", (0.42, -0.32, 0.076))
        world.settle(1.0)
        assert rel().inside("cheezit", "zone 1") and rel().on("cheezit", "left table")
        world.teleport("glass", (0.10, 0.71, 0.351))
        world.teleport("mustard", (0.10, 0.50, 0.096))
        world.settle(1.0)
        r = rel()
        assert r.on("glass", "top shelf") and r.on("mustard", "bottom shelf")
        assert not r.on("glass", "right table") and r.holding() is None


def test_stack_in_physics_and_knocking_it_over() -> None:
    with World(load_scene(SCENES / "blocks.yaml")) as world:
        r = Relations(world.layout, world.state())
        assert r.on("blue block", "red block") and r.on("green block", "yellow block")
        assert not r.clear("red block") and r.clear("blue block")
        # Take the base away: the top block falls onto the table.
        world.teleport("red block", (0.40, 0.30, 0.026))
        world.settle(2.0)
        r = Relations(world.layout, world.state())
        assert r.on("blue block", "table") and r.clear("red block")
        assert not r.on("blue block", "red block")
