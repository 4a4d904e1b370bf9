"""Scene files: the examples load, and malformed scenes name the file, entry and field."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest

from marcer.scene.checks import RobotFit, check_scene
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneError, load_scene, parse_scene
from tests.conftest import SCENES


def base() -> dict[str, Any]:
    """A small valid scene to break in one place at a time."""
    return {
        "name": "t",
        "surfaces": [
            {"name": "table", "kind": "table", "center": [0.5, 0.0], "size": [0.5, 0.6]},
            {"name": "shelf", "kind": "shelf", "center": [0.1, 0.6], "size": [0.36, 0.36],
             "levels": [{"name": "bottom shelf", "top": 0.02},
                        {"name": "top shelf", "top": 0.3, "depth": 0.14}]},
            {"name": "mat", "kind": "area", "on": "table", "center": [0.6, 0.2],
             "size": [0.1, 0.1]},
        ],
        "zones": [{"name": "zone 1", "on": "table", "center": [0.4, -0.1],
                   "size": [0.1, 0.1, 0.2]}],
        "objects": [
            {"name": "red block", "kind": "block", "color": "red", "size": 0.05,
             "on": "table", "at": [0.5, 0.0]},
            {"name": "blue block", "kind": "block", "color": "blue", "size": 0.05,
             "on": "red block"},
            {"name": "cup", "kind": "cup", "color": "white", "size": [0.06, 0.09],
             "on": "table", "at": [0.4, 0.2]},
        ],
    }


@pytest.mark.parametrize("name", sorted(p.stem for p in SCENES.glob("*.yaml")))
def test_example_scenes_load(name: str) -> None:
    spec = load_scene(SCENES / f"{name}.yaml")
    layout = Layout(spec)
    assert spec.objects and set(layout.placements) == {o.name for o in spec.objects}


def test_base_scene_is_valid() -> None:
    spec = parse_scene(base())
    layout = Layout(spec)
    # The stacked block is centred on its base and rests on its top face.
    assert layout.placements["blue block"].position == pytest.approx((0.5, 0.0, 0.075))
    assert layout.regions["top shelf"].top == 0.3
    assert layout.regions["mat"].parent == "table"


def test_yaml_words_on_and_yes_stay_words(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("surfaces:\n  - {name: table, kind: table, center: [0.5, 0], size: [0.5, 0.5]}"
                    "\nobjects:\n  - {name: yes, kind: block, color: red, size: 0.05, on: table,"
                    " at: [0.5, 0]}\n")
    spec = load_scene(path)
    assert spec.objects[0].name == "yes" and spec.objects[0].on == "table"


def _set(d: dict[str, Any], path: str, value: Any) -> None:
    keys = path.split(".")
    node: Any = d
    for k in keys[:-1]:
        node = node[int(k)] if k.isdigit() else node[k]
    last = keys[-1]
    if value is _DELETE:
        del node[int(last) if last.isdigit() else last]
    elif last.isdigit():
        node[int(last)] = value
    else:
        node[last] = value


_DELETE = object()
_RED = "objects[0] 'red block'"
_BLUE = "objects[1] 'blue block'"
_CUP = "objects[2] 'cup'"

# (id, [(path, value)...], entry, field, words in the reason)
MALFORMED = [
    ("unknown colour", [("objects.0.color", "purplish")], _RED, "color", "unknown colour"),
    ("rgb out of range", [("objects.0.color", [1.5, 0, 0])], _RED, "color", "0..1"),
    ("duplicate object name", [("objects.1.name", "red block")], "objects[1] 'red block'",
     "name", "already used"),
    ("object named like a surface", [("objects.2.name", "table")], "objects[2] 'table'", "name",
     "already used"),
    ("alias clashes with a name", [("objects.2.aliases", ["red block"])], _CUP, "aliases",
     "already used"),
    ("on points at nothing", [("objects.0.on", "sofa")], _RED, "on", "nothing in the scene"),
    ("on a zone", [("objects.0.on", "zone 1")], _RED, "on", "a zone"),
    ("on the shelf, not a board", [("objects.2.on", "shelf"), ("objects.2.at", [0.1, 0.6])], _CUP,
     "on", "name one of its boards"),
    ("object off its surface", [("objects.0.at", [0.9, 0.0])], _RED, "at", "is off 'table'"),
    ("stack cycle of two", [("objects.0.on", "blue block"), ("objects.0.at", _DELETE)], _RED,
     "on", "stack cycle"),
    ("object on itself", [("objects.0.on", "red block"), ("objects.0.at", _DELETE)], _RED, "on",
     "itself"),
    ("wider than the gripper", [("objects.0.size", [0.1, 0.1, 0.05])], _RED, "size",
     "wider than the gripper"),
    ("out of reach", [("surfaces.0.size", [2.0, 0.6]), ("objects.2.at", [1.2, 0.2])], _CUP, "at",
     "out of the robot's reach"),
    ("objects inside each other", [("objects.2.at", [0.52, 0.02])], _RED, "at", "overlaps 'cup'"),
    ("unknown kind", [("objects.2.kind", "mug")], _CUP, "kind", "'block'"),
    ("missing at on a surface", [("objects.0.at", _DELETE)], _RED, "at", "give 'at'"),
    ("at on an object", [("objects.1.at", [0.5, 0.0])], _BLUE, "at", "centred on"),
    ("cylinder with three sizes", [("objects.2.size", [0.06, 0.06, 0.09])], _CUP, "size",
     "[diameter, height]"),
    ("negative size", [("objects.0.size", -0.05)], _RED, "size", "positive"),
    ("unknown field", [("objects.0.colour", "red")], _RED, "colour", "unknown field"),
    ("shelf without levels", [("surfaces.1.levels", [])], "surfaces[1] 'shelf'", "levels",
     "at least one level"),
    ("area not on a surface", [("surfaces.2.on", "zone 1")], "surfaces[2] 'mat'", "on",
     "must be on a table"),
    ("area beyond its surface", [("surfaces.2.center", [0.74, 0.2])], "surfaces[2] 'mat'",
     "center", "reaches beyond"),
    ("zone on nothing", [("zones.0.on", "floor")], "zones[0] 'zone 1'", "on",
     "not a surface"),
    ("unknown robot", [("robot", "baxter")], "", "robot", "unknown robot"),
    ("stacked on a cup", [("objects.1.on", "cup")], _BLUE, "on", "nothing can rest on 'cup'"),
    ("too tall under a board", [("objects.2.on", "bottom shelf"), ("objects.2.at", [0.1, 0.72]),
                                ("objects.2.size", [0.06, 0.3])], _CUP, "size", "too tall"),
    ("no surfaces", [("surfaces", [])], "", "surfaces", "at least 1"),
]


@pytest.mark.parametrize(("changes", "entry", "field", "words"),
                         [m[1:] for m in MALFORMED], ids=[m[0] for m in MALFORMED])
def test_malformed_scene_names_entry_and_field(tmp_path: Path, write_yaml: Any,
                                               changes: list[tuple[str, Any]], entry: str,
                                               field: str, words: str) -> None:
    raw = copy.deepcopy(base())
    for path, value in changes:
        _set(raw, path, value)
    file = write_yaml("bad.yaml", raw)
    with pytest.raises(SceneError) as info:
        load_scene(file)
    exc = info.value
    assert exc.file == str(file)
    assert exc.entry == entry
    assert exc.field == field
    assert words in exc.reason
    assert str(file) in str(exc) and field in str(exc)


def test_not_yaml_names_the_line(write_yaml: Any) -> None:
    file = write_yaml("broken.yaml", "surfaces: [\n  {name: table\n")
    with pytest.raises(SceneError, match="not valid YAML") as info:
        load_scene(file)
    assert info.value.entry.startswith("line ")


def test_missing_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match="cannot read") as info:
        load_scene(tmp_path / "nope.yaml")
    assert "nope.yaml" in str(info.value)


def test_the_checks_fit_the_scene_to_the_robot_they_are_given() -> None:
    # The scene layer knows no robot: the gripper and the reach come in as a RobotFit.
    spec = parse_scene(base())  # fits the Panda: 8 cm opening, 0.85 m reach
    assert check_scene(spec, RobotFit(reach_m=0.85, gripper_opening_m=0.08)).objects
    with pytest.raises(SceneError, match="wider than the gripper's 5 cm opening") as narrow:
        check_scene(spec, RobotFit(reach_m=0.85, gripper_opening_m=0.05), file="s.yaml")
    assert (narrow.value.entry, narrow.value.field) == ("objects[2] 'cup'", "size")
    with pytest.raises(SceneError, match="out of the robot's reach") as short:
        check_scene(spec, RobotFit(reach_m=0.45, gripper_opening_m=0.08))
    assert short.value.entry == "objects[0] 'red block'" and short.value.field == "at"
