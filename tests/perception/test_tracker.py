"""The tracker on synthetic detections: twins keep ids, lost tracks expire, new ones appear."""

from __future__ import annotations

import math

import pytest

from marcer.perception.tracker import Tracker
from marcer.scene.detection import Detection


def _block(id_: str, x: float, y: float, color: str = "red", edge: float = 0.05,
           t: float = 0.0) -> Detection:
    return Detection(id_, "block", color, (x, y, edge / 2), 0.0, (edge, edge, edge), 1.0, t)


def _seeded() -> Tracker:
    tr = Tracker()
    tr.seed([_block("red block 1", 0.5, -0.25), _block("red block 2", 0.5, 0.25),
             _block("green block", 0.4, 0.0, "green")])
    return tr


def test_twins_keep_their_ids_while_they_swap_places() -> None:
    tr = _seeded()
    dt = 0.2
    for k in range(1, 101):
        t = k * dt
        # The twins circle each other (passing 6 cm apart), the green block slides.
        a = math.pi * k / 100
        p1 = (0.5 - 0.03 * math.sin(a), -0.25 * math.cos(a))
        p2 = (0.5 + 0.03 * math.sin(a), 0.25 * math.cos(a))
        dets = [_block("", *p2, t=t), _block("", 0.4 + 0.001 * k, 0.0, "green", t=t),
                _block("", *p1, t=t)]
        out = {d.id: d.position for d in tr.update(dets, t)}
        assert math.dist(out["red block 1"][:2], p1) < 1e-9
        assert math.dist(out["red block 2"][:2], p2) < 1e-9
    assert set(out) == {"red block 1", "red block 2", "green block"}


def test_lost_tracks_wait_for_the_grace_period() -> None:
    tr = _seeded()
    tr.update([_block("", 0.5, -0.25), _block("", 0.4, 0.0, "green")], 0.5)
    assert "red block 2" in {d.id for d in tr.current()}
    tr.update([_block("", 0.5, -0.25), _block("", 0.4, 0.0, "green")], 1.9)  # last seen at 0
    assert "red block 2" in {d.id for d in tr.current()}
    tr.update([_block("", 0.5, -0.25), _block("", 0.4, 0.0, "green")], 2.1)
    assert {d.id for d in tr.current()} == {"red block 1", "green block"}


def test_an_object_carried_far_keeps_its_id() -> None:
    tr = _seeded()
    # In one frame the green block jumps 40 cm: beyond the gate, caught by appearance.
    out = tr.update([_block("", 0.5, -0.25), _block("", 0.5, 0.25),
                     _block("", 0.7, 0.35, "green")], 0.2)
    assert {d.id: d.position[:2] for d in out}["green block"] == (0.7, 0.35)


def test_new_objects_are_confirmed_then_named() -> None:
    tr = _seeded()
    base = [_block("", 0.5, -0.25), _block("", 0.5, 0.25), _block("", 0.4, 0.0, "green")]
    first = tr.update([*base, _block("", 0.7, 0.0, "blue")], 0.2)
    assert "blue block" not in {d.id for d in first}  # seen once: not yet believed
    second = tr.update([*base, _block("", 0.7, 0.0, "blue")], 0.4)
    assert "blue block" in {d.id for d in second}
    third = tr.update([*base, _block("", 0.7, 0.0, "blue"), _block("", 0.3, 0.3, "red")], 0.6)
    third = tr.update([*base, _block("", 0.7, 0.0, "blue"), _block("", 0.3, 0.3, "red")], 0.8)
    assert "red block" in {d.id for d in third}


def test_known_ids_are_trusted() -> None:
    tr = _seeded()
    out = tr.update([_block("red block 2", 0.5, -0.25), _block("red block 1", 0.5, 0.25)], 0.2)
    pos = {d.id: d.position[:2] for d in out}
    assert pos["red block 2"] == (0.5, -0.25) and pos["red block 1"] == (0.5, 0.25)


def test_colour_never_matches_across() -> None:
    tr = _seeded()
    out = tr.update([_block("", 0.5, -0.25), _block("", 0.5, 0.25),
                     _block("", 0.4, 0.0, "blue")], 0.2)
    pos = {d.id: d.position[:2] for d in out}
    assert pos["green block"] == (0.4, 0.0)  # unseen this frame, kept where it was
    assert "blue block" not in pos


def test_an_object_back_after_the_grace_period_gets_its_id_again() -> None:
    tr = _seeded()
    reds = [_block("", 0.5, -0.25), _block("", 0.5, 0.25)]
    tr.update(reds, 3.0)
    assert "green block" not in {d.id for d in tr.current()}
    out = tr.update([*reds, _block("", 0.3, 0.2, "green")], 3.2)
    assert "green block" in {d.id for d in out}


def test_kept_tracks_do_not_expire() -> None:
    tr = _seeded()
    out = tr.update([_block("", 0.5, -0.25)], 5.0, keep=["red block 2"])
    assert {d.id for d in out} == {"red block 1", "red block 2"}


def test_size_is_averaged_over_frames() -> None:
    tr = _seeded()
    for k in range(1, 21):
        edge = 0.05 + (0.004 if k % 2 else -0.004)
        out = tr.update([_block("", 0.5, -0.25, edge=edge), _block("", 0.5, 0.25)], 0.2 * k)
    size = {d.id: d.size_m for d in out}["red block 1"]
    assert all(abs(v - 0.05) < 0.0015 for v in size)


def test_a_held_object_keeps_its_size() -> None:
    tr = _seeded()
    lifted = Detection("", "block", "red", (0.5, -0.25, 0.3), 0.0, (0.05, 0.05, 0.32), 1.0, 0.2)
    out = tr.update([lifted, _block("", 0.5, 0.25)], 0.2, keep=["red block 1"])
    assert {d.id: d.size_m for d in out}["red block 1"] == (0.05, 0.05, 0.05)


def _seen_in_the_hand(t: float) -> Detection:
    """The held green block as the camera sees it in the gripper: a tall box down to the table."""
    return Detection("", "box", "green", (0.41, 0.01, 0.11), 0.0, (0.05, 0.017, 0.25), 1.0, t)


def test_what_the_camera_sees_in_the_hand_starts_no_track_of_its_own() -> None:
    tr = _seeded()
    for t in (0.2, 0.4, 0.6):
        tr.carry("green block", (0.41, 0.0, 0.24), t)
        out = tr.update([_seen_in_the_hand(t)], t, keep=["green block"])
    assert sorted(d.id for d in out) == ["green block", "red block 1", "red block 2"]
    assert {d.id: d.position for d in out}["green block"] == (0.41, 0.0, 0.24)


def test_what_the_camera_sees_in_the_hand_never_moves_another_object_of_its_colour() -> None:
    """The kitchen's sponge and mustard are both yellow: lifted, the sponge reads as a tall box
    down to the table, just out of the mustard's gate but of a size the ungated round (an
    object carried far) would accept. It is the sponge's, not the mustard's (seen in rgbd
    in examples/scenarios/pour_and_wipe.yaml: the plan then ran the sponge into the mustard)."""
    tr = Tracker()
    sponge = Detection("sponge", "sponge", "yellow", (0.62, 0.22, 0.015), 0.0,
                       (0.07, 0.05, 0.03), 1.0, 0.0)
    mustard = Detection("mustard", "bottle", "yellow", (0.55, 0.18, 0.075), 0.0,
                        (0.05, 0.05, 0.15), 1.0, 0.0)
    tr.seed([sponge, mustard])
    tr.update([], 0.2, hand=(0.62, 0.22, 0.03))  # the grasp closes
    sliver = Detection("", "box", "yellow", (0.641, 0.22, 0.055), 0.0, (0.05, 0.029, 0.11), 1.0,
                       0.4)
    tr.carry("sponge", (0.62, 0.22, 0.10), 0.4)
    out = tr.update([sliver], 0.4, keep=["sponge"], hand=(0.62, 0.22, 0.10))
    assert {d.id: d.position for d in out}["mustard"] == (0.55, 0.18, 0.075)
    assert sorted(d.id for d in out) == ["mustard", "sponge"]


def test_an_object_beside_the_hand_keeps_its_own_detection() -> None:
    """A detection nearer another object of the held one's colour is that object's."""
    tr = _seeded()
    tr.carry("red block 1", (0.5, -0.25, 0.2), 0.2)
    moved = _block("", 0.5, -0.2, t=0.2)  # red block 2, pushed 5 cm from the held block
    tr.tracks["red block 2"].last = _block("red block 2", 0.5, -0.19)
    out = tr.update([moved], 0.2, keep=["red block 1"])
    assert {d.id: d.position for d in out}["red block 2"][1] == -0.2


def test_without_a_held_object_the_same_detection_becomes_a_new_track() -> None:
    tr = _seeded()
    for t in (0.2, 0.4, 0.6):
        out = tr.update([_seen_in_the_hand(t)], t)
    assert "green box" in {d.id for d in out}


# -- views that disagree with a block's known size (`known_size.fit_known`) -------------
def _view(x: float, y: float, size: tuple[float, float, float], z: float | None = None,
          yaw: float = 0.0, t: float = 0.2) -> Detection:
    return Detection("", "box", "green", (x, y, size[2] / 2 if z is None else z), yaw, size,
                     1.0, t)


def test_a_view_cut_short_keeps_the_block_where_it_covers_what_was_seen() -> None:
    tr = _seeded()  # the green block: 5 cm, at (0.4, 0.0), yaw 0
    # An arm hides the block's left part: a 2 cm sliver at its right edge, its long side
    # taken for the x axis (yaw 90).
    out = {d.id: d for d in tr.update([_view(0.415, 0.0, (0.05, 0.02, 0.05), yaw=90.0)], 0.2)}
    green = out["green block"]
    assert math.dist(green.position[:2], (0.4, 0.0)) < 1e-3  # the block still covers it
    assert green.yaw_deg == 0.0  # a partial view's yaw is not taken
    # A sliver the believed block cannot cover: moved the least that makes it cover it.
    out = {d.id: d for d in tr.update([_view(0.43, 0.0, (0.02, 0.05, 0.05))], 0.4)}
    assert out["green block"].position[0] == pytest.approx(0.415, abs=1e-6)


def test_a_whole_view_still_moves_the_block_and_a_far_one_is_taken_as_it_is() -> None:
    tr = _seeded()
    out = {d.id: d for d in tr.update([_view(0.403, 0.002, (0.05, 0.05, 0.05), yaw=10.0)], 0.2)}
    assert out["green block"].position[:2] == pytest.approx((0.403, 0.002))
    assert out["green block"].yaw_deg == 10.0
    # Seen cut short 7 cm away: a person moved it; no pose near the belief explains that.
    out = {d.id: d for d in tr.update([_view(0.47, 0.0, (0.02, 0.05, 0.05))], 0.4)}
    assert out["green block"].position[:2] == pytest.approx((0.47, 0.0))


def test_a_column_taller_than_the_block_has_the_block_on_top() -> None:
    tr = _seeded()
    # Seen from above, the green block on another reads as one 10 cm column, centred 5 cm up.
    out = {d.id: d for d in tr.update([_view(0.4, 0.0, (0.05, 0.05, 0.10))], 0.2)}
    assert out["green block"].position[2] == pytest.approx(0.075)


def test_a_view_cut_short_from_above_leaves_the_block_standing_where_it_stands() -> None:
    tr = _seeded()
    # Only its lower half is seen (the arm hides the top): its centre is not 1.25 cm up.
    out = {d.id: d for d in tr.update([_view(0.4, 0.0, (0.05, 0.05, 0.025))], 0.2)}
    assert out["green block"].position[2] == pytest.approx(0.025)


def test_a_whole_view_of_the_held_block_says_where_across_the_hand_it_sits() -> None:
    tr = _seeded()
    tr.update([], 0.2, hand=(0.4, 0.0, 0.03))  # the grasp closes on the green block
    tr.carry("green block", (0.4, 0.0, 0.15), 0.4)
    # Lifted, it is seen whole 1.2 cm off, pushed as the fingers closed; cut by the fingers
    # (the sliver of the test above), a view says nothing.
    for seen, x in ((_seen_in_the_hand(0.4), 0.4), (_view(0.412, 0.0, (0.05, 0.05, 0.15)), 0.412)):
        out = {d.id: d for d in tr.update([seen], 0.4, keep=["green block"],
                                          hand=(0.4, 0.0, 0.15))}
        assert out["green block"].position[0] == pytest.approx(x)
        assert out["green block"].position[2] == pytest.approx(0.15 + 0.025 - 0.03)
    tr.carry("green block", (0.3, 0.1, 0.2), 0.6)  # and it keeps that grip as the hand moves
    assert tr.tracks["green block"].last.position[:2] == pytest.approx((0.312, 0.1))


def test_partial_views_do_not_walk_a_still_block_away() -> None:
    tr = _seeded()
    # Seen whole 2 mm low once (a settling wobble), then, as a tower's bottom block, cut
    # short by the block on it: each view allows the believed height, so none may move it
    # (taking the predicted pose, the wobble's velocity walked it 1 mm a frame into the table).
    tr.update([_view(0.4, 0.0, (0.05, 0.05, 0.05), z=0.023)], 0.2)
    for k in range(2, 16):
        out = {d.id: d for d in tr.update([_view(0.4, 0.0, (0.05, 0.05, 0.037), z=0.020,
                                                 t=0.2 * k)], 0.2 * k)}
    assert out["green block"].position[2] == pytest.approx(0.023)


def test_a_block_let_go_falls_onto_its_support_and_a_whole_view_says_where_it_rests() -> None:
    tr = _seeded()
    tr.update([], 0.2, hand=(0.4, 0.0, 0.03))  # the grasp closes on the green block
    tr.carry("green block", (0.5, -0.25, 0.084), 0.4)  # over red block 1, 4 mm above it
    tr.update([], 0.4, keep=["green block"], hand=(0.5, -0.25, 0.084))
    assert tr.tracks["green block"].last.position[2] == pytest.approx(0.079)
    # Let go, the hand still over it. Fingers cut its top off and hide red block 1: that
    # view puts it on the table, and it may fall the gap only.
    hand = (0.5, -0.25, 0.09)
    out = {d.id: d for d in tr.update([_view(0.5, -0.25, (0.05, 0.05, 0.03))], 0.6, hand=hand)}
    assert out["green block"].position == pytest.approx((0.5, -0.25, 0.079 - 0.006))
    # Seen whole as one column with red block 1, 3 mm across from where it was let go: it
    # rests on it there, its top 10 cm up (a view cut by the fingers would not move it).
    out = {d.id: d for d in tr.update([_view(0.503, -0.25, (0.05, 0.05, 0.10))], 0.8, hand=hand)}
    assert out["green block"].position == pytest.approx((0.503, -0.25, 0.075))
    out = {d.id: d for d in tr.update([_view(0.52, -0.25, (0.03, 0.05, 0.10))], 1.0, hand=hand)}
    assert out["green block"].position == pytest.approx((0.503, -0.25, 0.075))
