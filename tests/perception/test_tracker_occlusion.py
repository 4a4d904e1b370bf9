"""Occlusion-aware tracking on real rendered depth: hidden objects stay, gone ones are dropped.

The views are the head camera's frames of the blocks scene (green on yellow, blue on red);
the detections are written by hand, so each case says exactly what the camera reported.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from marcer.perception.rgbd import RgbdPerception
from marcer.perception.tracker import Tracker
from marcer.perception.visibility import Visibility, covered_by, visibility
from marcer.scene.detection import Detection
from marcer.scene.spec import load_scene
from marcer.sim.camera import CameraImage
from marcer.sim.world import World
from tests.conftest import SCENES


@pytest.fixture(scope="module")
def world() -> Iterator[World]:
    w = World(load_scene(SCENES / "blocks.yaml"))
    yield w
    w.close()


def _frame(world: World) -> CameraImage:
    mode = RgbdPerception(world)
    mode.detect()
    return mode.views()[0]


def _truth(world: World) -> dict[str, Detection]:
    """The scene's blocks where they really are, as detections under their names."""
    out = {}
    for name, o in world.state().objects.items():
        color = name.split()[0]
        out[name] = Detection(name, "block", color, tuple(o.position), 0.0, o.dims)  # type: ignore[arg-type]
    return out


def _block(color: str, xyz: tuple[float, float, float], edge: float = 0.05,
           t: float = 0.0) -> Detection:
    return Detection("", "block", color, xyz, 0.0, (edge, edge, edge), 1.0, t)


def test_the_ray_test_tells_present_covered_and_empty_places_apart(world: World) -> None:
    image = _frame(world)
    truth = _truth(world)
    # Tops in view are there; a stack's lower block is covered by the one on it.
    assert visibility(truth["green block"], image) is Visibility.PRESENT
    assert visibility(truth["blue block"], image) is Visibility.PRESENT
    assert visibility(truth["red block"], image) is Visibility.HIDDEN
    # A small block right behind the red-blue stack, as the camera looks, is covered too.
    assert visibility(_block("red", (0.49, 0.15, 0.015), 0.03), image) is Visibility.HIDDEN
    # Where nothing stands, the camera sees the table (or, in the air, what is behind).
    assert visibility(_block("red", (0.45, 0.0, 0.025)), image) is Visibility.ABSENT
    assert visibility(_block("red", (0.6, 0.3, 0.2)), image) is Visibility.ABSENT
    # Behind the camera: not in view at all.
    assert visibility(_block("red", (3.0, 0.0, 0.5)), image) is Visibility.OUT_OF_VIEW


def _tracker(world: World, *extra: Detection) -> Tracker:
    tr = Tracker()
    tr.seed([*_truth(world).values(), *extra])
    return tr


def test_an_object_seen_through_is_dropped_after_n_frames_and_said(world: World) -> None:
    image = _frame(world)
    ghost = Detection("pink block", "block", "pink", (0.45, 0.0, 0.025), 0.0, (0.05,) * 3)
    tr = _tracker(world, ghost)
    tops = [d for n, d in _truth(world).items() if n in ("green block", "blue block")]
    for k in range(1, tr.miss_frames):
        out = tr.update([d.with_id("") for d in tops], 0.2 * k, views=[image])
        assert "pink block" in {d.id for d in out}
    assert tr.vanished == []
    out = tr.update([d.with_id("") for d in tops], 0.2 * tr.miss_frames, views=[image])
    assert "pink block" not in {d.id for d in out}
    assert tr.vanished == ["pink block"]
    # Hidden, unreported objects stay, however long: the stacks' lower blocks.
    assert {"red block", "yellow block"} <= {d.id for d in out}


def test_hidden_objects_keep_their_pose_and_lose_confidence_unless_something_rests_on_them(
        world: World) -> None:
    image = _frame(world)
    behind = Detection("orange block", "block", "orange", (0.49, 0.15, 0.015), 0.0,
                       (0.03, 0.03, 0.03), 1.0)
    tr = _tracker(world, behind)
    tops = [d.with_id("") for n, d in _truth(world).items() if n in ("green block", "blue block")]
    for k in range(1, 51):
        out = {d.id: d for d in tr.update(tops, 0.2 * k, views=[image])}
    hidden = out["orange block"]
    assert hidden.position == behind.position
    # 10 s unseen at a 10 s half-life: half as sure. The red block, under the blue one that
    # is seen on it, is as sure as ever.
    assert hidden.confidence == pytest.approx(0.5, abs=0.01)
    assert out["red block"].confidence == pytest.approx(1.0)
    assert out["red block"].position == _truth(world)["red block"].position


def test_a_detection_that_explains_a_missing_object_takes_it_over(world: World) -> None:
    image = _frame(world)
    # The belief has the yellow block 20 cm from the green one... but the camera shows
    # that place empty and a yellow block elsewhere, far beyond the tracking gate.
    wrong = Detection("yellow block", "block", "yellow", (0.45, 0.0, 0.025), 0.0,
                      (0.05, 0.05, 0.05))
    tr = Tracker()
    tr.seed([wrong])
    fallen = _block("yellow", (0.45, -0.2, 0.025), t=0.2)
    lying = Detection("", "box", "yellow", fallen.position, 30.0, (0.05, 0.03, 0.07), 1.0, 0.2)
    out = tr.update([lying], 0.2, views=[image])
    assert [d.id for d in out] == ["yellow block"]
    assert out[0].position == lying.position
    assert "yellow box" not in tr.tracks


def test_the_held_object_moves_with_the_hand_at_its_grasp_offset() -> None:
    tr = Tracker()
    tr.seed([_block("green", (0.40, 0.0, 0.025)).with_id("green block")])
    # The frame in which the grasp closes: the hand 8 mm off the block's centre.
    tr.update([_block("green", (0.40, 0.0, 0.025), t=0.2)], 0.2, hand=(0.408, 0.0, 0.03))
    for k, hand in enumerate([(0.41, 0.0, 0.10), (0.50, 0.2, 0.25)], start=2):
        tr.carry("green block", hand, 0.2 * k)
        # What the camera makes of the block in the fingers (cut short, off its support).
        seen = Detection("", "block", "green", (hand[0] + 0.02, hand[1], 0.06), 0.0,
                         (0.05, 0.03, 0.12), 1.0, 0.2 * k)
        out = {d.id: d for d in tr.update([seen], 0.2 * k, keep=["green block"], hand=hand)}
        want = (hand[0] - 0.008, hand[1], hand[2] - 0.005)
        assert math.dist(out["green block"].position, want) < 1e-9
    assert set(out) == {"green block"}


def test_the_hand_covering_an_object_does_not_move_it() -> None:
    tr = Tracker()
    tr.seed([_block("green", (0.40, 0.0, 0.025)).with_id("green block")])
    # The fingers close around it: the camera sees only a sliver, 1.8 cm off.
    cut = _block("green", (0.418, 0.0, 0.025), edge=0.03, t=0.2)
    out = tr.update([cut], 0.2, hand=(0.40, 0.0, 0.04))
    assert out[0].position == (0.40, 0.0, 0.025)
    # Once the hand is away the camera is believed again.
    out = tr.update([_block("green", (0.402, 0.0, 0.025), t=0.4)], 0.4, hand=(0.40, 0.0, 0.4))
    assert out[0].position == (0.402, 0.0, 0.025)


def test_a_block_measured_into_the_hidden_block_below_it_is_put_on_it(world: World) -> None:
    image = _frame(world)
    tr = _tracker(world)
    truth = _truth(world)
    # The blue block, seen from its sides on the (hidden) red one, measured 1.5 cm low and
    # 2 cm short: it cannot be inside the red block, so it stands on it, at its own size.
    blue = truth["blue block"]
    low = Detection("", "block", "blue", (blue.position[0], blue.position[1], 0.06), 0.0,
                    (0.05, 0.05, 0.03), 1.0, 0.2)
    green = truth["green block"].with_id("")
    out = {d.id: d for d in tr.update([low, green], 0.2, views=[image])}
    # Within 0.1 mm, not exactly: a view cut short of a block of known size now keeps the
    # believed height it still explains (`fit_known`), the true one as settled in physics,
    # 11 um into the red block, rather than measuring it low and lifting it to the top.
    assert out["blue block"].position[2] == pytest.approx(truth["red block"].top_z + 0.025,
                                                          abs=1e-4)
    assert out["blue block"].size_m == pytest.approx(blue.size_m)
    assert out["red block"].position == truth["red block"].position


def test_a_sliver_seen_inside_a_believed_object_starts_no_object() -> None:
    tr = Tracker()
    tr.seed([Detection("green block", "block", "green", (0.549, 0.15, 0.125), 0.0,
                       (0.05, 0.05, 0.05))])
    # One camera sees only an edge of the block beside the hand over it, and takes it for
    # a thin thing standing on the table.
    sliver = Detection("", "bottle", "green", (0.564, 0.15, 0.075), 0.0, (0.031, 0.031, 0.15))
    for k in (1, 2, 3):
        block = Detection("", "block", "green", (0.549, 0.15, 0.125), 0.0, (0.05, 0.05, 0.05))
        out = tr.update([block, sliver], 0.2 * k)
    assert [d.id for d in out] == ["green block"]


def test_the_robot_or_what_it_holds_in_front_of_an_object_is_told_from_other_things(
        world: World) -> None:
    image = _frame(world)
    truth = _truth(world)
    # The green block stands on the yellow one, in front of its top face: had the robot
    # held it there, the camera's view of the yellow block would be cut by what it holds.
    assert covered_by(truth["yellow block"], image, {"green block"})
    assert not covered_by(truth["yellow block"], image, {"robot"})
    assert not covered_by(truth["red block"], image, {"green block"})
    assert not covered_by(truth["yellow block"], image, {"no such thing"})


@pytest.mark.parametrize("held", [[], ["green block"]])
def test_a_view_cut_by_what_the_robot_holds_does_not_move_the_object(
        world: World, held: list[str]) -> None:
    image = _frame(world)
    tr = _tracker(world)
    yellow = _truth(world)["yellow block"]
    x, y, z = yellow.position
    # A 2 cm sliver reaching 1.5 cm past the yellow block's believed side: the least move
    # that covers it is 1.5 cm, unless what the robot holds stands in front of the block.
    sliver = Detection("", "box", "yellow", (x + 0.03, y, z), 0.0, (0.02, 0.05, 0.05), 1.0,
                       0.2, image.camera)
    out = {d.id: d for d in tr.update([sliver], 0.2, keep=held, views=[image])}
    moved = 0.0 if held else 0.015
    assert out["yellow block"].position == pytest.approx((x + moved, y, z))
