"""A task's plan as data: timed joint sub-trajectories, gripper actions, attach / detach events.

This is the minimal form MARCER sends to its AR display, so it is JSON-serialisable and
carries the scene poses needed to draw it. Nothing here touches the simulator.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from typing import Any, Literal

import numpy as np

from marcer.errors import ErrorCode

SegmentKind = Literal["free", "approach", "retreat", "motion", "gripper"]
"""free: OMPL connection; approach / retreat: straight Cartesian moves near objects;
motion: scripted moves (pour, wipe, wave); gripper: open or close the hand."""


@dataclass
class Segment:
    """One sub-trajectory: arm waypoints with times, or a gripper action."""

    kind: SegmentKind
    label: str
    """What the segment does, for logs and the display ("approach cheezit")."""
    joint_names: list[str]
    positions: list[list[float]]
    """Arm waypoints (rad); a gripper segment holds the arm's one configuration."""
    times: list[float]
    """Seconds from the segment's start, one per waypoint, starting at 0."""
    gripper_width_m: float | None = None
    """The opening commanded during the segment (None: keep the previous command)."""
    gripper_force_n: float | None = None
    grasp: str | None = None
    """For a closing gripper segment: the object that must end up between the fingers."""
    min_width_m: float = 0.0
    """Closing on less than this means the grasp missed."""
    allowed_contacts: list[str] = field(default_factory=list)
    """Objects and surfaces the robot or the held object may touch during the segment."""

    @property
    def duration_s(self) -> float:
        """Length of the segment in seconds."""
        return self.times[-1] if self.times else 0.0


@dataclass
class HandEvent:
    """An object attached to or detached from the hand after a segment completes."""

    kind: Literal["attach", "detach"]
    object: str
    after_segment: int


@dataclass
class SceneInfo:
    """Poses needed to draw the plan: objects (position, quaternion) and surfaces."""

    objects: dict[str, list[float]] = field(default_factory=dict)
    """name -> [x, y, z, qx, qy, qz, qw]."""
    surfaces: dict[str, list[float]] = field(default_factory=dict)
    """name -> [center x, center y, size x, size y, top]."""


@dataclass
class Solution:
    """A planned task, ready to execute and to show."""

    task: str
    """The task type ("pick", "place", ...)."""
    target: str
    """What the task concerns (an object or a place), for error sentences."""
    segments: list[Segment]
    events: list[HandEvent] = field(default_factory=list)
    scene: SceneInfo = field(default_factory=SceneInfo)
    failure_code: ErrorCode = ErrorCode.MOTION_PLANNING_FAILED
    """The code reported if execution goes wrong (GRASP_FAILED for a pick, ...)."""
    planning_seconds: float = 0.0
    free_move_seconds: list[float] = field(default_factory=list)
    """Planning time of each free move (connector)."""
    free_move_rrt: list[bool] = field(default_factory=list)
    """Per free move: whether RRTConnect was needed."""
    collision_checks: int = 0

    @property
    def duration_s(self) -> float:
        """Total planned robot time."""
        return sum(s.duration_s for s in self.segments)

    @property
    def final_q(self) -> list[float] | None:
        """The arm configuration at the end."""
        return list(self.segments[-1].positions[-1]) if self.segments else None

    def held_after(self, held_before: str | None) -> str | None:
        """What the hand holds once the solution has run, given what it held before."""
        held = held_before
        for e in sorted(self.events, key=lambda e: e.after_segment):
            held = e.object if e.kind == "attach" else None
        return held

    def to_json(self) -> dict[str, Any]:
        """A plain dict for json.dumps."""
        out = asdict(self)
        out["failure_code"] = self.failure_code.value
        return out

    def dumps(self) -> str:
        """The solution as a JSON string."""
        return json.dumps(self.to_json())

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Solution:
        """Rebuild a solution from to_json()'s output."""
        d = dict(data)
        d["segments"] = [Segment(**s) for s in d["segments"]]
        d["events"] = [HandEvent(**e) for e in d["events"]]
        d["scene"] = SceneInfo(**d["scene"])
        d["failure_code"] = ErrorCode(d["failure_code"])
        return cls(**d)


def time_parameterize(path: list[list[float]], velocity_limits: tuple[float, ...],
                      speed_fraction: float = 0.5, accel: float = 1.5) -> list[float]:
    """Times for waypoints: trapezoidal profiles that keep every joint within its limits.

    The path parameter s counts seconds at full speed (per step, the slowest joint's
    |dq| / v_max), so moving s at rate <= speed_fraction keeps every joint below that
    fraction of its limit; accel (1/s^2 in s) ramps each start and stop. The path is cut
    at its corners (where the direction of motion turns) and each piece gets its own
    profile, so the arm slows to rest at a corner instead of reversing a joint at speed.
    """
    if len(path) < 2:
        return [0.0] * len(path)
    vmax = np.asarray(velocity_limits)
    deltas = np.diff(np.asarray(path, dtype=float), axis=0) / vmax
    steps = np.max(np.abs(deltas), axis=1)
    times = [0.0]
    piece: list[float] = []
    for i, step in enumerate(steps):
        piece.append(float(step))
        last = i == len(steps) - 1
        if last or _is_corner(deltas[i], deltas[i + 1]):
            offset = times[-1]
            times.extend(offset + t for t in _trapezoid(piece, speed_fraction, accel)[1:])
            piece = []
    return times


def _is_corner(a: np.ndarray, b: np.ndarray, cos_min: float = 0.97) -> bool:
    na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    if na < 1e-12 or nb < 1e-12:
        return False
    return float(a @ b) / (na * nb) < cos_min


def _trapezoid(steps: list[float], v: float, accel: float) -> list[float]:
    """Times at cumulative s under a rest-to-rest trapezoid (or triangle) profile."""
    s_points = np.concatenate([[0.0], np.cumsum(steps)])
    total = float(s_points[-1])
    if total <= 0:
        return [0.0] * len(s_points)
    ramp = v * v / (2 * accel)
    if 2 * ramp > total:
        v = math.sqrt(total * accel)
        ramp = total / 2
    t_ramp = v / accel
    t_cruise = (total - 2 * ramp) / v

    def t_of(s: float) -> float:
        if s <= ramp:
            return math.sqrt(2 * s / accel)
        if s <= total - ramp:
            return t_ramp + (s - ramp) / v
        rest = max(total - s, 0.0)
        return 2 * t_ramp + t_cruise - math.sqrt(2 * rest / accel)

    return [t_of(float(s)) for s in s_points]


def arm_segment(kind: SegmentKind, label: str, joint_names: list[str], path: list[list[float]],
                velocity_limits: tuple[float, ...], *, speed_fraction: float = 0.5,
                allowed: list[str] | None = None) -> Segment:
    """A timed arm segment along a joint path (repeated waypoints dropped)."""
    points = [list(map(float, path[0]))]
    for q in path[1:]:
        if max(abs(a - b) for a, b in zip(q, points[-1], strict=True)) > 1e-9:
            points.append(list(map(float, q)))
    if len(points) == 1:
        points.append(list(points[0]))
        times = [0.0, 1e-3]
    else:
        times = time_parameterize(points, velocity_limits, speed_fraction)
    return Segment(kind, label, joint_names, points, times, allowed_contacts=list(allowed or []))


def gripper_segment(label: str, joint_names: list[str], q: list[float], width_m: float,
                    force_n: float, duration_s: float = 0.6, *, grasp: str | None = None,
                    min_width_m: float = 0.0, allowed: list[str] | None = None) -> Segment:
    """A gripper action holding the arm still."""
    return Segment("gripper", label, joint_names, [list(q), list(q)], [0.0, duration_s],
                   gripper_width_m=width_m, gripper_force_n=force_n, grasp=grasp,
                   min_width_m=min_width_m, allowed_contacts=list(allowed or []))
