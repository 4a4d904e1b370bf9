"""ROS messages for RViz: scene markers, joint states, object frames and the planned trajectory.

Pure builders (no node, no roscore): the sim node publishes what they return. Static
geometry is `marcer.scene.bodies.static_boxes`, the boxes `marcer.sim.world.World` makes
its bodies from, so what RViz draws is what the physics collides with. Stamps default to
zero ("latest transform" in RViz); pass `rospy.Time.now()` from a running node for live
data.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from marcer.manipulation.solution import Segment, Solution
from marcer.ros.env import (
    geometry_msgs,
    rospy,
    sensor_msgs,
    std_msgs,
    tf2_msgs,
    trajectory_msgs,
    visualization_msgs,
)
from marcer.ros.names import frame_name
from marcer.scene.bodies import RGBA, static_boxes
from marcer.scene.layout import Layout, ZoneBox
from marcer.scene.spec import ROUND_KINDS, Vec3
from marcer.scene.state import ObjectState, WorldState

ZONE_RGBA: RGBA = (0.2, 0.45, 1.0, 0.6)
"""The simulator's zone blue, translucent."""
LABEL_RGBA: RGBA = (1.0, 1.0, 1.0, 1.0)
UNKNOWN_RGBA: RGBA = (0.5, 0.5, 0.5, 1.0)
"""An object the layout does not know (no spec colour)."""

ZONE_LINE_M = 0.004
LABEL_HEIGHT_M = 0.03
LABEL_GAP_M = 0.03
"""Space between an object's top and the bottom of its label."""

NS_SURFACES, NS_OBJECTS, NS_LABELS, NS_ZONES = "surfaces", "objects", "labels", "zones"


# -- message pieces ---------------------------------------------------------------------------
def _header(stamp: rospy.Time | None, frame: str) -> std_msgs.Header:
    return std_msgs.Header(stamp=stamp if stamp is not None else rospy.Time(), frame_id=frame)


def _color(rgba: Sequence[float]) -> std_msgs.ColorRGBA:
    r, g, b, a = rgba
    return std_msgs.ColorRGBA(r=r, g=g, b=b, a=a)


def _pose(position: Sequence[float],
          orientation: Sequence[float] = (0.0, 0.0, 0.0, 1.0)) -> geometry_msgs.Pose:
    x, y, z = position
    qx, qy, qz, qw = orientation
    return geometry_msgs.Pose(position=geometry_msgs.Point(x=x, y=y, z=z),
                              orientation=geometry_msgs.Quaternion(x=qx, y=qy, z=qz, w=qw))


def _marker(header: std_msgs.Header, ns: str, marker_id: int, kind: int,
            pose: geometry_msgs.Pose, scale: Sequence[float],
            rgba: Sequence[float]) -> visualization_msgs.Marker:
    sx, sy, sz = scale
    return visualization_msgs.Marker(
        header=header, ns=ns, id=marker_id, type=kind, action=visualization_msgs.Marker.ADD,
        pose=pose, scale=geometry_msgs.Vector3(x=sx, y=sy, z=sz), color=_color(rgba),
        lifetime=rospy.Duration(0), frame_locked=False)


def _object_marker(header: std_msgs.Header, marker_id: int, obj: ObjectState,
                   rgba: RGBA) -> visualization_msgs.Marker:
    M = visualization_msgs.Marker
    kind = M.CYLINDER if obj.kind in ROUND_KINDS else M.CUBE
    return _marker(header, NS_OBJECTS, marker_id, kind, _pose(obj.position, obj.orientation),
                   obj.dims, rgba)


def _label_marker(header: std_msgs.Header, marker_id: int, obj: ObjectState,
                  held: bool) -> visualization_msgs.Marker:
    x, y, z = obj.position
    # The bounding sphere's top, so the label clears the object however it is tilted.
    radius = 0.5 * sum(d * d for d in obj.dims) ** 0.5
    m = _marker(header, NS_LABELS, marker_id, visualization_msgs.Marker.TEXT_VIEW_FACING,
                _pose((x, y, z + radius + LABEL_GAP_M + LABEL_HEIGHT_M / 2)),
                (LABEL_HEIGHT_M, LABEL_HEIGHT_M, LABEL_HEIGHT_M), LABEL_RGBA)
    m.text = f"{obj.name} (held)" if held else obj.name
    return m


def zone_corners(zone: ZoneBox) -> list[Vec3]:
    """A zone box's eight corners: bottom face then top face, each counter-clockwise from -x-y."""
    (cx, cy), (sx, sy, sz) = zone.center, zone.size
    ring = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
    return [(cx + i * sx / 2, cy + j * sy / 2, zone.bottom + h)
            for h in (0.0, sz) for i, j in ring]


ZONE_EDGES: tuple[tuple[int, int], ...] = (
    (0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7))
"""The twelve edges of a box, as index pairs into zone_corners()."""


def _zone_marker(header: std_msgs.Header, marker_id: int,
                 zone: ZoneBox) -> visualization_msgs.Marker:
    m = _marker(header, NS_ZONES, marker_id, visualization_msgs.Marker.LINE_LIST,
                _pose((0.0, 0.0, 0.0)), (ZONE_LINE_M, 0.0, 0.0), ZONE_RGBA)
    corners = zone_corners(zone)
    m.points = [geometry_msgs.Point(x=corners[k][0], y=corners[k][1], z=corners[k][2])
                for edge in ZONE_EDGES for k in edge]
    return m


# -- public builders --------------------------------------------------------------------------
def scene_markers(layout: Layout, state: WorldState, zones: Mapping[str, ZoneBox],
                  held: str | None = None, stamp: rospy.Time | None = None,
                  frame: str = "world") -> visualization_msgs.MarkerArray:
    """The whole scene for RViz: DELETEALL, then surfaces, objects, labels and zones."""
    header = _header(stamp, frame)
    M = visualization_msgs.Marker
    markers = [M(header=header, action=M.DELETEALL)]
    for i, box in enumerate(static_boxes(layout)):
        markers.append(_marker(header, NS_SURFACES, i, M.CUBE, _pose(box.center), box.size,
                               box.rgba))
    names = sorted(state.objects)
    for i, name in enumerate(names):
        spec = layout.objects.get(name)
        rgba = (*spec.rgb, 1.0) if spec is not None else UNKNOWN_RGBA
        markers.append(_object_marker(header, i, state.objects[name], rgba))
    for i, name in enumerate(names):
        markers.append(_label_marker(header, i, state.objects[name], held == name))
    for i, name in enumerate(sorted(zones)):
        markers.append(_zone_marker(header, i, zones[name]))
    return visualization_msgs.MarkerArray(markers=markers)


def joint_state(names: Sequence[str], positions: Sequence[float],
                stamp: rospy.Time | None = None,
                velocities: Sequence[float] = ()) -> sensor_msgs.JointState:
    """Joint positions (rad) by name, and velocities (rad/s) where known, for
    robot_state_publisher, RViz's RobotModel and a driver reading /joint_states."""
    if len(names) != len(positions):
        raise ValueError(f"{len(names)} joint names but {len(positions)} positions")
    if velocities and len(velocities) != len(names):
        raise ValueError(f"{len(names)} joint names but {len(velocities)} velocities")
    return sensor_msgs.JointState(header=_header(stamp, ""), name=list(names),
                                  position=[float(q) for q in positions],
                                  velocity=[float(v) for v in velocities])


def object_transforms(state: WorldState, stamp: rospy.Time | None = None,
                      frame: str = "world") -> tf2_msgs.TFMessage:
    """One transform per object (sorted by name), from the world frame to the object's."""
    header = _header(stamp, frame)
    out = []
    for name in sorted(state.objects):
        obj = state.objects[name]
        (x, y, z), (qx, qy, qz, qw) = obj.position, obj.orientation
        tf = geometry_msgs.Transform(translation=geometry_msgs.Vector3(x=x, y=y, z=z),
                                     rotation=geometry_msgs.Quaternion(x=qx, y=qy, z=qz, w=qw))
        out.append(geometry_msgs.TransformStamped(header=header, child_frame_id=frame_name(name),
                                                  transform=tf))
    return tf2_msgs.TFMessage(transforms=out)


def _arm_rows(seg: Segment, joint_names: Sequence[str],
              last: list[float] | None) -> list[list[float]]:
    """A segment's waypoints in joint_names order (unnamed: already in it); missing joints hold."""
    index = {n: i for i, n in enumerate(seg.joint_names or joint_names)}
    rows = []
    for q in seg.positions:
        row = []
        for j, name in enumerate(joint_names):
            if name in index and index[name] < len(q):
                row.append(float(q[index[name]]))
            elif last is not None:
                row.append(last[j])
            else:
                raise ValueError(f"segment {seg.label!r} has no position for {name!r} and "
                                 "no earlier segment gives one")
        rows.append(row)
    return rows


def joint_trajectory(solution: Solution, joint_names: Sequence[str],
                     stamp: rospy.Time | None = None) -> trajectory_msgs.JointTrajectory:
    """The solution's segments end to end as one arm trajectory, times strictly increasing.

    Each segment starts where the previous one ended, so its first waypoint (at its own
    t = 0) is dropped; a gripper segment becomes a hold of the arm until it ends.
    """
    points: list[trajectory_msgs.JointTrajectoryPoint] = []
    last_q: list[float] | None = None
    last_t, offset = -1.0, 0.0
    for seg in solution.segments:
        rows = _arm_rows(seg, joint_names, last_q)
        if not rows and last_q is not None and seg.duration_s > 0:
            rows, times = [last_q], [seg.duration_s]
        else:
            times = list(seg.times)
        for q, t in zip(rows, times, strict=True):
            if offset + t <= last_t + 1e-6:  # Durations count whole nanoseconds
                continue
            last_q, last_t = q, offset + t
            points.append(trajectory_msgs.JointTrajectoryPoint(
                positions=q, time_from_start=rospy.Duration.from_sec(last_t)))
        offset += seg.duration_s
    return trajectory_msgs.JointTrajectory(header=_header(stamp, ""),
                                           joint_names=list(joint_names), points=points)
