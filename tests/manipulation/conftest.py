"""Helpers for manipulation tests: small scenes, a fresh world with a manipulator, outcomes."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from marcer.manipulation import Manipulator
from marcer.scene.relations import Relations
from marcer.scene.spec import SceneSpec, load_scene, parse_scene
from marcer.sim.world import World
from tests.conftest import SCENES


def scene(objects: list[dict[str, Any]], surfaces: list[dict[str, Any]] | None = None,
          name: str = "test") -> SceneSpec:
    """A validated scene: one table (by default) and the given objects."""
    tables = surfaces or [{"name": "table", "kind": "table", "center": [0.55, 0.0],
                           "size": [0.6, 0.9]}]
    return parse_scene({"name": name, "surfaces": tables, "objects": objects})


def block(name: str, at: tuple[float, float] | None = None, on: str = "table",
          size: float = 0.05, yaw: float = 0.0, color: str = "red") -> dict[str, Any]:
    """A block entry for scene()."""
    entry: dict[str, Any] = {"name": name, "kind": "block", "color": color, "size": size,
                             "on": on, "yaw": yaw}
    if at is not None:
        entry["at"] = list(at)
    return entry


def behind_wall() -> SceneSpec:
    """A red block on a far table behind a wall as high as a person (a shelf of one level)."""
    return scene(
        [block("red block", (0.76, 0.0), on="far table")],
        surfaces=[{"name": "far table", "kind": "table", "center": [0.78, 0.0],
                   "size": [0.2, 0.5]},
                  {"name": "wall", "kind": "shelf", "center": [0.55, 0.0], "size": [0.16, 1.2],
                   "levels": [{"name": "wall top", "top": 1.0}]}])


def relations(world: World) -> Relations:
    """Physical relations after letting the world settle."""
    world.settle(max_s=2.0)
    return Relations(world.layout, world.state())


@pytest.fixture(scope="module")
def kitchen() -> SceneSpec:
    """The kitchen example scene."""
    return load_scene(SCENES / "kitchen.yaml")


@pytest.fixture
def rig(request: pytest.FixtureRequest) -> Iterator[tuple[World, Manipulator]]:
    """A fresh world and manipulator for the scene given by indirect parametrisation."""
    spec: SceneSpec = request.param
    world = World(spec)
    manip = Manipulator(spec)
    try:
        yield world, manip
    finally:
        manip.close()
        world.close()


def make_rig(spec: SceneSpec) -> tuple[World, Manipulator]:
    """A world and a manipulator for a scene (close both when done)."""
    return World(spec), Manipulator(spec)
