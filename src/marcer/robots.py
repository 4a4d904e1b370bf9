"""Robot models, each read from a YAML profile (`robots/<key>.yaml`, see
docs/robot-profiles.md): joints, limits, tool-centre point, gripper, reach. Pure data: the
scene file names a profile, and the simulator, the interface and ROS build from it."""

from __future__ import annotations

import hashlib
import importlib.util
import math
import os
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from marcer.yamlio import load_yaml

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class RosControllers:
    """The ROS names and safety margins a real (or simulated) controller is reached by."""

    arm_action: str = "/arm_controller/follow_joint_trajectory"
    """control_msgs/FollowJointTrajectory action server for the arm joints."""
    gripper_action: str = "/gripper_controller/gripper_cmd"
    """control_msgs/GripperCommand action server for the gripper."""
    joint_states: str = "/joint_states"
    """sensor_msgs/JointState topic the arm's current positions are read from."""
    speed_scale: float = 0.3
    """Fraction of the velocity/acceleration limits trajectories are timed for on this path."""
    start_tolerance_rad: float = 0.05
    """A goal whose first point is farther than this from /joint_states (any joint) is refused."""
    joint_states_timeout_s: float = 0.5
    """No /joint_states for this long aborts the running goal."""


@dataclass(frozen=True)
class RobotModel:
    """What the rest of the system needs to know about one arm and its gripper."""

    key: str
    urdf: str
    """Absolute path of the URDF file."""
    arm_joints: tuple[str, ...]
    lower_limits: tuple[float, ...]
    upper_limits: tuple[float, ...]
    velocity_limits: tuple[float, ...]
    """rad/s, per arm joint."""
    effort_limits: tuple[float, ...]
    ee_link: str
    """The tool-centre point: z along the approach, fingers closing along y."""
    gripper_joints: tuple[str, ...]
    gripper_opening_m: float
    """Widest object the open gripper fits around."""
    finger_force_n: float
    home: tuple[float, ...]
    """The ready pose, arm joints in radians."""
    reach_m: float
    """Horizontal distance from the base within which objects may be placed in a scene."""
    acceleration_limits: tuple[float, ...] = ()
    """rad/s^2, per arm joint (empty: not known)."""
    ros: RosControllers = field(default_factory=RosControllers)
    """How the ROS controller interface reaches this arm."""
    gripper_open: tuple[float, ...] = ()
    """Gripper joint positions at the widest opening (one per gripper joint)."""
    gripper_closed: tuple[float, ...] = ()
    """Gripper joint positions with the fingers together."""
    gripper_mimic: bool = False
    """Only the first gripper joint is driven; the others follow it (a linkage's mimic joints)."""
    finger_links: tuple[str, str] = ("", "")
    """The two links whose contacts with one object mean it is held."""
    fingertips_m: float = 0.012
    """How far the fingertips reach past the tool-centre point along the approach (m)."""
    tcp_parent: str = ""
    """The URDF link the tool-centre point is fixed to (ee_link itself when no offset)."""
    tcp_xyz: Vec3 = (0.0, 0.0, 0.0)
    """Tool-centre point in tcp_parent's frame (m)."""
    tcp_rpy: Vec3 = (0.0, 0.0, 0.0)
    """Rotation from tcp_parent's frame to the tool-centre point's (rad)."""
    base_xyz: Vec3 = (0.0, 0.0, 0.0)
    """Where the robot's base stands in the world (m)."""
    base_yaw_rad: float = 0.0
    ignore_pairs: tuple[tuple[str, str], ...] = ()
    """Link pairs never checked against each other for self-collision."""
    ik_seeds: tuple[tuple[float, ...], ...] = ()
    """Extra rest poses for IK (their first joint is turned toward the target)."""
    source: str = ""
    """The profile file this model was read from."""

    def gripper_positions(self, width_m: float) -> list[float]:
        """Gripper joint positions for an opening (linear between closed and open)."""
        f = max(0.0, min(width_m, self.gripper_opening_m)) / self.gripper_opening_m
        return [c + (o - c) * f for o, c in zip(self.gripper_open, self.gripper_closed,
                                                  strict=True)]

    def gripper_width(self, positions: list[float]) -> float:
        """The opening (m) that gripper joint positions stand for (the first joint decides)."""
        o, c = self.gripper_open[0], self.gripper_closed[0]
        return (positions[0] - c) / (o - c) * self.gripper_opening_m


class RobotProfileError(ValueError):
    """A robot profile that cannot be used; names the file and the field."""

    def __init__(self, message: str, *, file: str = "", field: str = ""):
        self.file, self.field, self.reason = file, field, message
        super().__init__(": ".join([p for p in (file, field, message) if p]))


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _Base(_Model):
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    yaw_deg: float = 0.0


class _Arm(_Model):
    joints: list[str] = Field(min_length=1)
    velocity_limits: list[float] | None = None
    """rad/s; default: the URDF's."""
    acceleration_limits: list[float] = []
    lower_limits: list[float] | None = None
    upper_limits: list[float] | None = None
    effort_limits: list[float] | None = None


class _Gripper(_Model):
    joints: list[str] = Field(min_length=1)
    open: list[float]
    closed: list[float]
    max_opening_m: float = Field(gt=0.0)
    force_n: float = Field(gt=0.0)
    finger_links: tuple[str, str]
    mimic: bool = False
    """The joints after the first follow it (mimic joints): only the first is driven."""


class _Tcp(_Model):
    link: str
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    approach_axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    """In the link's frame: the direction the hand moves in to grasp."""
    closing_axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    """In the link's frame: the direction the fingers close along."""
    fingertips_m: float = Field(default=0.012, ge=0.0)
    """How far the fingertips reach past the point along the approach."""


class _Ros(_Model):
    arm_action: str = RosControllers.arm_action
    gripper_action: str = RosControllers.gripper_action
    joint_states: str = RosControllers.joint_states
    speed_scale: float = Field(default=RosControllers.speed_scale, gt=0.0, le=1.0)
    start_tolerance_rad: float = Field(default=RosControllers.start_tolerance_rad, gt=0.0)
    joint_states_timeout_s: float = Field(default=RosControllers.joint_states_timeout_s, gt=0.0)


class _Profile(_Model):
    name: str
    urdf: str
    """A path relative to the profile's folder, or a name inside pybullet_data."""
    base: _Base = _Base()
    arm: _Arm
    gripper: _Gripper
    tcp: _Tcp
    ready: list[float]
    reach_m: float = Field(gt=0.0)
    ignore_collisions: list[tuple[str, str]] = []
    ik_seeds: list[list[float]] = []
    ros: _Ros = _Ros()


def robots_dir() -> Path:
    """The profiles folder: $MARCER_ROBOTS, else `robots/` in the source checkout."""
    env = os.environ.get("MARCER_ROBOTS")
    if env:
        return Path(env)
    for parent in Path(__file__).resolve().parents:
        if (parent / "robots").is_dir() and (parent / "robots" / "panda.yaml").is_file():
            return parent / "robots"
    raise FileNotFoundError("cannot find the robots folder: set MARCER_ROBOTS")


def profile_path(key_or_path: str, near: Path | None = None) -> Path:
    """The profile file for a key (`robots/<key>.yaml`) or a path (relative to `near`, a
    scene file's folder, when it is there, else to the robots folder; never the cwd)."""
    if not key_or_path.endswith((".yaml", ".yml")):
        return robots_dir() / f"{key_or_path}.yaml"
    path = Path(key_or_path)
    if path.is_absolute():
        return path
    if near is not None and (near / path).is_file():
        return (near / path).resolve()
    return (robots_dir() / path).resolve()


def pybullet_data_dir() -> Path:
    """The folder of pybullet's bundled models (found, not imported: the core stays light)."""
    spec = importlib.util.find_spec("pybullet_data")
    if spec is None or spec.origin is None:
        raise FileNotFoundError("pybullet_data is not installed")
    return Path(spec.origin).parent


def _urdf_file(urdf: str, folder: Path) -> Path:
    local = folder / urdf
    if local.is_file():
        return local.resolve()
    return pybullet_data_dir() / urdf


def urdf_joints(path: Path) -> dict[str, dict[str, Any]]:
    """Movable joints of a URDF by name: type, lower, upper, effort, velocity, parent, child."""
    out = {}
    for j in ET.parse(path).getroot().findall("joint"):
        lim = j.find("limit")
        attrs = dict(lim.attrib) if lim is not None else {}
        parent, child = j.find("parent"), j.find("child")
        out[j.get("name", "")] = {
            "type": j.get("type"),
            "lower": float(attrs.get("lower", -math.pi)),
            "upper": float(attrs.get("upper", math.pi)),
            "effort": float(attrs.get("effort", 100.0)),
            "velocity": float(attrs.get("velocity", 1.0)),
            "parent": parent.get("link") if parent is not None else "",
            "child": child.get("link") if child is not None else ""}
    return out


def _tcp_rpy(tcp: _Tcp, file: str) -> Vec3:
    """The rotation that takes the link's frame to the TCP's (z approach, y closing)."""
    z, y = tcp.approach_axis, tcp.closing_axis
    nz, ny = math.hypot(*z), math.hypot(*y)
    if nz < 1e-9 or ny < 1e-9 or abs(sum(a * b for a, b in zip(z, y, strict=True))) > 1e-6:
        raise RobotProfileError("approach_axis and closing_axis must be non-zero and "
                                "perpendicular", file=file, field="tcp")
    z = (z[0] / nz, z[1] / nz, z[2] / nz)
    y = (y[0] / ny, y[1] / ny, y[2] / ny)
    x = (y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0])
    # URDF rpy of the rotation whose columns are x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll).
    roll = math.atan2(y[2], z[2])
    pitch = math.asin(max(-1.0, min(1.0, -x[2])))
    yaw = math.atan2(x[1], x[0])
    return (roll, pitch, yaw)


def _per_joint(values: list[float] | None, default: list[float], what: str, n: int,
               file: str) -> tuple[float, ...]:
    out = default if values is None else values
    if len(out) != n:
        raise RobotProfileError(f"{len(out)} values for {n} arm joints", file=file, field=what)
    return tuple(out)


def _check_names(p: _Profile, joints: dict[str, dict[str, Any]], file: str) -> None:
    links = {j["child"] for j in joints.values()} | {j["parent"] for j in joints.values()}
    for where, names in (("arm.joints", p.arm.joints), ("gripper.joints", p.gripper.joints)):
        for n in names:
            if joints.get(n, {}).get("type") not in ("revolute", "prismatic", "continuous"):
                raise RobotProfileError(f"no movable joint {n!r} in the URDF", file=file,
                                        field=where)
    for where, names in (("gripper.finger_links", list(p.gripper.finger_links)),
                         ("tcp.link", [p.tcp.link]),
                         ("ignore_collisions", [n for pair in p.ignore_collisions for n in pair])):
        for n in names:
            if n not in links:
                raise RobotProfileError(f"no link {n!r} in the URDF", file=file, field=where)


def load_profile(path: Path) -> RobotModel:
    """Read and check one profile file into a RobotModel (RobotProfileError names the field)."""
    file = str(path)
    try:
        raw = load_yaml(path.read_text())
    except OSError as exc:
        raise RobotProfileError(f"cannot read: {exc.strerror}", file=file) from None
    try:
        prof = _Profile.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise RobotProfileError(err["msg"], file=file,
                                field=".".join(str(k) for k in err["loc"])) from None
    urdf = _urdf_file(prof.urdf, path.parent)
    if not urdf.is_file():
        raise RobotProfileError(f"no URDF {prof.urdf!r} beside the profile or in pybullet_data",
                                file=file, field="urdf")
    joints = urdf_joints(urdf)
    _check_names(prof, joints, file)
    arm, n = prof.arm, len(prof.arm.joints)
    info = [joints[j] for j in arm.joints]
    g = prof.gripper
    for what, vals in (("gripper.open", g.open), ("gripper.closed", g.closed)):
        if len(vals) != len(g.joints):
            raise RobotProfileError(f"{len(vals)} values for {len(g.joints)} gripper joints",
                                    file=file, field=what)
    if len(prof.ready) != n:
        raise RobotProfileError(f"{len(prof.ready)} values for {n} arm joints", file=file,
                                field="ready")
    if arm.acceleration_limits:
        _per_joint(arm.acceleration_limits, [], "arm.acceleration_limits", n, file)
    needs_frame = prof.tcp.xyz != (0.0, 0.0, 0.0) or prof.tcp.approach_axis != (0, 0, 1) \
        or prof.tcp.closing_axis != (0, 1, 0)
    return RobotModel(
        key=prof.name, urdf=str(urdf), arm_joints=tuple(arm.joints),
        lower_limits=_per_joint(arm.lower_limits, [i["lower"] for i in info],
                                "arm.lower_limits", n, file),
        upper_limits=_per_joint(arm.upper_limits, [i["upper"] for i in info],
                                "arm.upper_limits", n, file),
        velocity_limits=_per_joint(arm.velocity_limits, [i["velocity"] for i in info],
                                   "arm.velocity_limits", n, file),
        effort_limits=_per_joint(arm.effort_limits, [i["effort"] for i in info],
                                 "arm.effort_limits", n, file),
        ee_link=TCP_LINK if needs_frame else prof.tcp.link,
        gripper_joints=tuple(g.joints), gripper_opening_m=g.max_opening_m,
        finger_force_n=g.force_n, home=tuple(prof.ready), reach_m=prof.reach_m,
        acceleration_limits=tuple(arm.acceleration_limits),
        ros=RosControllers(**prof.ros.model_dump()),
        gripper_open=tuple(g.open), gripper_closed=tuple(g.closed),
        gripper_mimic=g.mimic, finger_links=g.finger_links, fingertips_m=prof.tcp.fingertips_m,
        tcp_parent=prof.tcp.link, tcp_xyz=prof.tcp.xyz,
        tcp_rpy=_tcp_rpy(prof.tcp, file), base_xyz=prof.base.xyz,
        base_yaw_rad=math.radians(prof.base.yaw_deg),
        ignore_pairs=tuple((a, b) for a, b in prof.ignore_collisions),
        ik_seeds=tuple(tuple(s) for s in prof.ik_seeds), source=file)


TCP_LINK = "marcer_tcp"
"""The link added to a URDF whose profile puts the tool-centre point off an existing link."""

_CACHE: dict[Path, RobotModel] = {}


def get(key: str, near: Path | None = None) -> RobotModel:
    """The robot model for a profile key or path (KeyError naming the known keys if unknown)."""
    path = profile_path(key, near)
    if not path.is_file():
        if not key.endswith((".yaml", ".yml")):
            raise KeyError(f"unknown robot {key!r}; known: {', '.join(keys())}")
        raise KeyError(f"no robot profile {str(path)!r}")
    path = path.resolve()
    if path not in _CACHE:
        _CACHE[path] = load_profile(path)
    return _CACHE[path]


def keys() -> list[str]:
    """The profile keys shipped in the robots folder."""
    return sorted(p.stem for p in robots_dir().glob("*.yaml"))


def _absolute_meshes(root: ET.Element, folder: Path) -> None:
    """Rewrite mesh file names as absolute paths: `package://pybullet_data/` names a file in
    pybullet_data, any other `package://` (or a relative name) the URDF's own folder."""
    data = pybullet_data_dir()
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        if name.startswith("package://pybullet_data/"):
            mesh.set("filename", str(data / name.removeprefix("package://pybullet_data/")))
        elif not Path(name).is_absolute():
            mesh.set("filename", str(folder / name.removeprefix("package://")))


def _eigenvalues(a: list[list[float]]) -> tuple[float, float, float]:
    """Eigenvalues of a symmetric 3x3 matrix (closed form; the core has no numpy)."""
    p1 = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2
    if p1 == 0.0:
        return (a[0][0], a[1][1], a[2][2])
    q = (a[0][0] + a[1][1] + a[2][2]) / 3
    p = math.sqrt(((a[0][0] - q) ** 2 + (a[1][1] - q) ** 2 + (a[2][2] - q) ** 2 + 2 * p1) / 6)
    b = [[(a[i][j] - (q if i == j else 0.0)) / p for j in range(3)] for i in range(3)]
    det = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
           - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
           + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]))
    phi = math.acos(max(-1.0, min(1.0, det / 2))) / 3
    e1 = q + 2 * p * math.cos(phi)
    e3 = q + 2 * p * math.cos(phi + 2 * math.pi / 3)
    return (e1, 3 * q - e1 - e3, e3)


def _fix_inertias(root: ET.Element) -> None:
    """Drop the products of inertia of a tensor that is not physical (its principal moments
    break the triangle inequality, as two of the xArm's do): PyBullet would zero it, and
    say so on stdout, where --json output goes."""
    for inertia in root.iter("inertia"):
        v = {k: float(inertia.get(k, 0.0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        m = [[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]],
             [v["ixz"], v["iyz"], v["izz"]]]
        e = sorted(_eigenvalues(m))
        if e[0] + e[1] < e[2] * (1 - 1e-9) and min(e) >= 0.0:
            for k in ("ixy", "ixz", "iyz"):
                inertia.set(k, "0")


def resolved_urdf(model: RobotModel) -> Path:
    """The URDF the simulator and the interface load: meshes at absolute paths, and the
    tool-centre-point link added when the profile offsets it (written once per content)."""
    src = Path(model.urdf)
    root = ET.parse(src).getroot()
    _absolute_meshes(root, src.parent)
    _fix_inertias(root)
    if model.ee_link == TCP_LINK:
        link = ET.SubElement(root, "link", name=TCP_LINK)
        # A massless link whose inertial frame is its own: PyBullet's IK aims a link's
        # inertial frame, so any offset there would shift the grasp point.
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(inertial, "mass", value="0")
        ET.SubElement(inertial, "inertia", ixx="0", ixy="0", ixz="0", iyy="0", iyz="0", izz="0")
        joint = ET.SubElement(root, "joint", name=f"{TCP_LINK}_joint", type="fixed")
        ET.SubElement(joint, "parent", link=model.tcp_parent)
        ET.SubElement(joint, "child", link=TCP_LINK)
        ET.SubElement(joint, "origin", xyz=" ".join(map(repr, model.tcp_xyz)),
                      rpy=" ".join(map(repr, model.tcp_rpy)))
    text = ET.tostring(root, encoding="unicode")
    digest = hashlib.sha1(text.encode()).hexdigest()[:12]
    out = Path(tempfile.gettempdir()) / f"marcer-urdf-{os.getuid()}" / f"{model.key}-{digest}.urdf"
    if not out.is_file():
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = out.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(text)
        os.replace(tmp, out)  # atomic: parallel runs may write the same file
    return out
