"""Spatial words in the person's frame (language.spatial) on hand-built scene graphs."""

from __future__ import annotations

from marcer.language.lexicon import EXTREMES, RELATIONS
from marcer.language.spatial import PAIRWISE, SUPERLATIVES, PersonView
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene, parse_scene
from tests.conftest import SCENES


def _view(name: str) -> PersonView:
    return PersonView(SceneGraph(load_scene(SCENES / f"{name}.yaml")))


def test_person_relative_relations_on_twins() -> None:
    v = _view("twins")
    every = v.graph.objects()
    # The person stands at +x facing the robot: their left is -y.
    assert v.holds("left_of", "red block 1", "red block 2")
    assert v.holds("right_of", "red block 2", "red block 1")
    assert not v.holds("left_of", "red block 2", "red block 1")
    assert v.extreme("leftmost", every) == "red block 1"
    assert v.extreme("rightmost", every) == "red block 2"
    assert v.holds("farther", "big green block", "small green block")
    assert v.holds("closer", "yellow block", "big green block")
    assert v.extreme("farthest", every) == "big green block"
    assert v.extreme("closest", ["big green block", "red block 1", "yellow block"]) == \
        "yellow block"
    assert v.holds("higher", "big green block", "small green block")
    assert v.holds("lower", "small green block", "big green block")
    assert v.extreme("highest", every) == "big green block"
    assert v.extreme("lowest", every) == "small green block"
    reds = v.graph.objects(color="red")
    assert reds == ["red block 1", "red block 2"]
    assert v.extreme("leftmost", reds) == "red block 1"
    assert v.extreme("leftmost", []) is None


def test_person_on_the_other_side_flips_left_and_right() -> None:
    raw = load_scene(SCENES / "twins.yaml").model_dump()
    raw["user"] = {"position": [0.55, -1.0]}  # beside the table at -y, facing the robot
    v = PersonView(SceneGraph(parse_scene(raw)))
    # Facing mostly +y, the person's left points mostly to -x (toward the robot).
    assert v.holds("left_of", "big green block", "small green block")
    assert v.holds("closer", "red block 1", "red block 2")


def test_frame_of_a_point_and_of_an_object_agree() -> None:
    v = _view("twins")
    x, y, z = v.graph.object("yellow block").position
    assert v.frame("yellow block") == v.coords(x, y, z)
    # One metre toward the robot from where the person stands is one metre ahead of them.
    ux, uy = v.origin
    left, far, _ = v.coords(ux + v.facing[0], uy + v.facing[1])
    assert abs(left) < 1e-9 and abs(far - 1.0) < 1e-9


def test_every_spatial_word_of_the_lexicon_has_its_meaning_here() -> None:
    # The parser hands these names to PersonView: a word without a meaning would raise.
    assert set(EXTREMES.values()) <= SUPERLATIVES
    support = {"on", "in", "under", "near"}  # the scene graph's relations, not the person's
    assert set(RELATIONS.values()) - support <= PAIRWISE
