"""A person moving objects by hand: a spot already taken means on top, never inside."""

from __future__ import annotations

import pytest

from marcer.scene.relations import Relations
from marcer.scene.spec import load_scene
from marcer.sim.person import move_object
from marcer.sim.world import World
from tests.conftest import SCENES


def _support(world: World, name: str) -> str | None:
    return Relations(world.layout, world.state(), zones=world.zones).support_of(name)


def test_a_block_set_down_on_a_stack_ends_on_top_of_it() -> None:
    with World(load_scene(SCENES / "blocks.yaml")) as world:
        x, y, _ = world.object_pose("blue block").position  # blue stands on red
        move_object(world, world.layout, "green block", (x, y))
        world.step(480)
        assert _support(world, "green block") == "blue block"
        assert _support(world, "blue block") == "red block"
        assert _support(world, "red block") == "table"


def test_a_block_set_down_on_a_free_spot_rests_on_the_table() -> None:
    with World(load_scene(SCENES / "blocks.yaml")) as world:
        move_object(world, world.layout, "green block", (0.70, -0.35))
        world.step(480)
        assert _support(world, "green block") == "table"
        assert world.object_pose("green block").position[:2] == pytest.approx(
            (0.70, -0.35), abs=0.01)
