"""RViz messages: scene markers match the layout, the simulator and the true poses; a planned
pick becomes one joint trajectory; every message survives ROS serialisation."""

from __future__ import annotations

import io
import math
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import pybullet as p
import pytest

from marcer import robots
from marcer.manipulation import Manipulator, Solution, TaskRequest
from marcer.manipulation.solution import Segment, gripper_segment
from marcer.ros import visual
from marcer.ros.env import rospy, sensor_msgs, tf2_msgs, trajectory_msgs, visualization_msgs
from marcer.scene.bodies import static_boxes
from marcer.scene.layout import Layout, ZoneBox
from marcer.scene.spec import NAMED_COLORS, SceneSpec, load_scene, parse_scene
from marcer.scene.state import ObjectState, WorldState
from marcer.sim import world as sim_world
from marcer.sim.world import World
from tests.conftest import SCENES

M = visualization_msgs.Marker
ARM = list(robots.get("panda").arm_joints)


@dataclass
class Blocks:
    """The blocks scene after settling, two zones, and a planned pick of the green block."""

    layout: Layout
    state: WorldState
    zones: dict[str, ZoneBox]
    pick: Solution


@pytest.fixture(scope="module")
def blocks() -> Iterator[Blocks]:
    spec = load_scene(SCENES / "blocks.yaml")
    layout = Layout(spec)
    zones = {"zone b": layout.zone_box("zone b", (0.5, 0.3), (0.1, 0.12, 0.2), "table"),
             "zone a": ZoneBox("zone a", (0.3, -0.3), (0.08, 0.1, 0.15), 0.1)}
    with World(spec, layout=layout) as world:
        manip = Manipulator(spec, layout)
        try:
            state = world.state()
            plan = manip.plan(TaskRequest("pick", object="green block"), state,
                              world.robot.joint_positions(), world.robot.gripper_width())
        finally:
            manip.close()
    assert isinstance(plan, Solution), plan
    yield Blocks(layout, state, zones, plan)


def _by_ns(array: Any, ns: str) -> list[Any]:
    return [m for m in array.markers if m.ns == ns]


def _roundtrip(msg: Any) -> Any:
    buf = io.BytesIO()
    msg.serialize(buf)
    back = type(msg)()
    back.deserialize(buf.getvalue())
    again = io.BytesIO()
    back.serialize(again)
    assert again.getvalue() == buf.getvalue()
    return back


def _xyz(v: Any) -> tuple[float, float, float]:
    return (v.x, v.y, v.z)


# -- scene markers ----------------------------------------------------------------------------
def test_markers_start_with_deleteall_and_share_one_header(blocks: Blocks) -> None:
    stamp = rospy.Time(12, 5)
    array = visual.scene_markers(blocks.layout, blocks.state, blocks.zones, stamp=stamp,
                                 frame="base")
    assert array.markers[0].action == M.DELETEALL
    assert all(m.action == M.ADD for m in array.markers[1:])
    assert {m.header.frame_id for m in array.markers} == {"base"}
    assert {m.header.stamp for m in array.markers} == {stamp}
    assert all(m.lifetime == rospy.Duration(0) and not m.frame_locked for m in array.markers)
    assert {m.ns for m in array.markers[1:]} == {"surfaces", "objects", "labels", "zones"}
    for ns in ("surfaces", "objects", "labels", "zones"):
        ids = [m.id for m in _by_ns(array, ns)]
        assert ids == list(range(len(ids)))


def test_one_object_marker_per_object_at_its_true_pose_in_its_colour(blocks: Blocks) -> None:
    array = visual.scene_markers(blocks.layout, blocks.state, blocks.zones)
    objects = _by_ns(array, "objects")
    names = sorted(blocks.state.objects)
    assert len(objects) == len(names) == 4
    for m, name in zip(objects, names, strict=True):
        obj = blocks.state.objects[name]
        assert m.type == M.CUBE
        assert _xyz(m.pose.position) == obj.position
        o = m.pose.orientation
        assert (o.x, o.y, o.z, o.w) == obj.orientation
        assert _xyz(m.scale) == obj.dims
        colour = blocks.layout.objects[name].color
        assert isinstance(colour, str)
        assert (m.color.r, m.color.g, m.color.b, m.color.a) == (*NAMED_COLORS[colour], 1.0)


def test_one_label_per_object_above_it_and_the_held_one_says_so(blocks: Blocks) -> None:
    array = visual.scene_markers(blocks.layout, blocks.state, blocks.zones, held="red block")
    labels = _by_ns(array, "labels")
    assert [m.text for m in labels] == ["blue block", "green block", "red block (held)",
                                        "yellow block"]
    for m in labels:
        obj = blocks.state.objects[m.text.removesuffix(" (held)")]
        assert m.type == M.TEXT_VIEW_FACING
        assert m.pose.position.x == obj.position[0] and m.pose.position.y == obj.position[1]
        assert m.pose.position.z > obj.position[2] + obj.dims[2] / 2


def test_zone_wireframes_join_the_zone_box_corners(blocks: Blocks) -> None:
    array = visual.scene_markers(blocks.layout, blocks.state, blocks.zones)
    zones = _by_ns(array, "zones")
    assert len(zones) == 2
    for m, name in zip(zones, ["zone a", "zone b"], strict=True):
        zone = blocks.zones[name]
        (cx, cy), (sx, sy, sz) = zone.center, zone.size
        corners = {(cx + i * sx / 2, cy + j * sy / 2, zone.bottom + k * sz)
                   for i in (-1, 1) for j in (-1, 1) for k in (0, 1)}
        points = [_xyz(pt) for pt in m.points]
        assert m.type == M.LINE_LIST and len(points) == 24
        assert set(points) == corners
        assert set(Counter(points).values()) == {3}  # every corner ends three edges
        for a, b in zip(points[::2], points[1::2], strict=True):
            moved = [abs(u - v) for u, v in zip(a, b, strict=True)]
            assert sorted(moved)[:2] == [0.0, 0.0]  # edges run along one axis
            assert max(moved) == pytest.approx((sx, sy, sz)[moved.index(max(moved))])
        assert 0.0 < m.color.a < 1.0
    assert zones[1].points[0].z == pytest.approx(blocks.layout.regions["table"].top)


def test_table_marker_top_is_the_layout_region_top(blocks: Blocks) -> None:
    array = visual.scene_markers(blocks.layout, blocks.state, {})
    (table,) = _by_ns(array, "surfaces")
    region = blocks.layout.regions["table"]
    assert table.type == M.CUBE
    assert table.pose.position.z + table.scale.z / 2 == pytest.approx(region.top)
    assert (table.pose.position.x, table.pose.position.y) == region.center
    assert (table.scale.x, table.scale.y) == region.size
    assert not _by_ns(array, "zones")


def _workshop() -> SceneSpec:
    return parse_scene({"name": "workshop", "surfaces": [
        {"name": "bench", "kind": "table", "center": [0.5, -0.3], "size": [0.4, 0.4]},
        {"name": "tray", "kind": "tray", "center": [0.5, 0.3], "size": [0.3, 0.25], "top": 0.02},
        {"name": "rack", "kind": "shelf", "center": [0.1, 0.6], "size": [0.36, 0.3],
         "levels": [{"name": "low board", "top": 0.02},
                    {"name": "high board", "top": 0.3, "depth": 0.14}]},
        {"name": "patch", "kind": "area", "on": "bench", "center": [0.5, -0.3],
         "size": [0.1, 0.1]}]})


def _sim_boxes(world: World) -> Counter[tuple[Any, ...]]:
    out: Counter[tuple[Any, ...]] = Counter()
    for name, bodies in world.static.items():
        for body in bodies:
            pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=world.client)
            shape = p.getVisualShapeData(body, physicsClientId=world.client)[0]
            collide = bool(p.getCollisionShapeData(body, -1, physicsClientId=world.client))
            out[(name, *(round(v, 4) for v in (*pos, *shape[3], *shape[7])), collide)] += 1
    return out


@pytest.mark.parametrize("spec", [load_scene(SCENES / "kitchen.yaml"), _workshop()],
                         ids=["kitchen", "workshop"])
def test_static_boxes_match_the_simulator_bodies(spec: SceneSpec) -> None:
    layout = Layout(spec)
    boxes = Counter((b.name, *(round(v, 4) for v in (*b.center, *b.size, *b.rgba)), b.collide)
                    for b in static_boxes(layout))
    with World(spec, layout=layout, settle_s=0.0) as world:
        assert boxes == _sim_boxes(world)
    surfaces = visual.scene_markers(layout, WorldState(0.0, {}), {}).markers[1:]
    assert len(surfaces) == sum(boxes.values())


def test_zone_colour_is_the_simulators() -> None:
    assert visual.ZONE_RGBA[:3] == sim_world.ZONE_RGBA[:3]


def test_round_objects_are_cylinders_and_unknown_objects_grey() -> None:
    layout = Layout(load_scene(SCENES / "kitchen.yaml"))
    states = {n: ObjectState(n, layout.objects[n].kind, pl.position, (0.0, 0.0, 0.0, 1.0),
                             pl.dims) for n, pl in layout.placements.items()}
    states["stray"] = ObjectState("stray", "block", (0.0, 0.0, 0.5), (0.0, 0.0, 0.0, 1.0),
                                  (0.05, 0.05, 0.05))
    array = visual.scene_markers(layout, WorldState(0.0, states), layout.zones)
    kinds = {n: m.type for n, m in zip(sorted(states), _by_ns(array, "objects"), strict=True)}
    assert kinds["pringles"] == kinds["glass"] == kinds["mustard"] == M.CYLINDER
    assert kinds["cheezit"] == kinds["sponge"] == kinds["stray"] == M.CUBE
    stray = _by_ns(array, "objects")[sorted(states).index("stray")]
    assert (stray.color.r, stray.color.a) == (0.5, 1.0)
    assert len(_by_ns(array, "zones")) == 2


# -- joint states and frames ------------------------------------------------------------------
def test_joint_state_names_positions_and_stamp() -> None:
    msg = visual.joint_state(ARM, robots.get("panda").home, stamp=rospy.Time(3))
    assert isinstance(msg, sensor_msgs.JointState)
    assert msg.name == ARM and msg.position == list(robots.get("panda").home)
    assert msg.header.stamp == rospy.Time(3)
    assert _roundtrip(msg) == msg
    with pytest.raises(ValueError, match="7 joint names but 2 positions"):
        visual.joint_state(ARM, [0.0, 0.0])


def test_object_transforms_one_frame_per_object(blocks: Blocks) -> None:
    msg = visual.object_transforms(blocks.state, frame="world")
    assert isinstance(msg, tf2_msgs.TFMessage)
    assert [t.child_frame_id for t in msg.transforms] == [
        "blue_block", "green_block", "red_block", "yellow_block"]
    for t in msg.transforms:
        obj = blocks.state.objects[t.child_frame_id.replace("_", " ")]
        assert t.header.frame_id == "world"
        assert _xyz(t.transform.translation) == obj.position
        r = t.transform.rotation
        assert (r.x, r.y, r.z, r.w) == obj.orientation
    assert _roundtrip(msg) == msg


# -- trajectories -----------------------------------------------------------------------------
def _times(traj: Any) -> list[float]:
    return [pt.time_from_start.to_sec() for pt in traj.points]


def test_planned_pick_becomes_one_increasing_trajectory(blocks: Blocks) -> None:
    solution = blocks.pick
    assert any(s.kind == "gripper" for s in solution.segments)
    traj = visual.joint_trajectory(solution, ARM)
    assert isinstance(traj, trajectory_msgs.JointTrajectory)
    assert traj.joint_names == ARM and len(traj.joint_names) == 7
    times = _times(traj)
    assert times[0] == 0.0
    assert all(b > a for a, b in zip(times, times[1:], strict=False))
    assert times[-1] == pytest.approx(solution.duration_s, abs=1e-6)
    assert list(traj.points[-1].positions) == solution.final_q
    assert list(traj.points[0].positions) == solution.segments[0].positions[0]
    # Each segment starts where the previous ended: its first waypoint is not repeated.
    assert len(traj.points) == sum(len(s.positions) for s in solution.segments) - (
        len(solution.segments) - 1)
    assert _roundtrip(traj) == traj


def test_gripper_only_segments_hold_the_arm() -> None:
    q0, q1 = [0.0] * 7, [0.1 * i for i in range(7)]
    move = Segment("free", "move", ARM, [q0, q1], [0.0, 1.0])
    fingers = Segment("gripper", "close", ["panda_finger_joint1"], [[0.04], [0.0]], [0.0, 0.5],
                      gripper_width_m=0.0)
    empty = Segment("gripper", "wait", [], [], [])
    back = Segment("retreat", "back", list(reversed(ARM)), [list(reversed(q1)), q0[::-1]],
                   [0.0, 0.8])
    solution = Solution("pick", "x", [move, fingers, empty,
                                      gripper_segment("open", ARM, q1, 0.08, 40.0), back])
    traj = visual.joint_trajectory(solution, ARM)
    times = _times(traj)
    assert times == pytest.approx([0.0, 1.0, 1.5, 2.1, 2.9])
    assert [list(pt.positions) for pt in traj.points] == [q0, q1, q1, q1, q0]
    assert math.isclose(times[-1], solution.duration_s)


def test_a_trajectory_that_never_names_an_arm_joint_is_refused() -> None:
    fingers = Segment("gripper", "close", ["panda_finger_joint1"], [[0.04], [0.0]], [0.0, 0.5])
    with pytest.raises(ValueError, match="no position for 'panda_joint1'"):
        visual.joint_trajectory(Solution("close_hand", "", [fingers]), ARM)


def test_scene_markers_serialise_and_deserialise(blocks: Blocks) -> None:
    array = visual.scene_markers(blocks.layout, blocks.state, blocks.zones, held="green block",
                                 stamp=rospy.Time(1, 2))
    back = _roundtrip(array)
    assert [(m.ns, m.id, m.type, m.text) for m in back.markers] == [
        (m.ns, m.id, m.type, m.text) for m in array.markers]
    for a, b in zip(array.markers, back.markers, strict=True):
        assert a.pose == b.pose and a.points == b.points  # float64 fields come back exact
        assert (b.color.r, b.color.a) == pytest.approx((a.color.r, a.color.a), abs=1e-6)
