"""`marcer robot check`: load a robot profile in the planning copy and report what works.

It checks what a profile claims against the URDF and the physics: the joints and links
exist (loading the profile checks that), the ready pose is free of self-contact and of the
table, IK reaches a grid of table points top-down, and, asked for, which link pairs to
ignore for self-collision (in contact at the ready pose or in nearly every random pose).
"""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass, field

import numpy as np
import pybullet as p

from marcer import robots
from marcer.manipulation.geometry import top_down
from marcer.manipulation.motion import MotionPlanner
from marcer.manipulation.scene import PlanningScene
from marcer.scene.spec import parse_scene

GRID_HEIGHT_M = 0.05
"""Height of the grasp point above the table for the reach grid (a 5 cm block's middle)."""
ALWAYS_FRACTION = 0.95
"""A pair in contact in at least this share of random poses is suggested for ignoring."""


@dataclass
class CheckReport:
    """What `robot check` found for one profile."""

    robot: str
    profile: str
    urdf: str
    arm_joints: list[str]
    gripper_joints: list[str]
    tcp_link: str
    ready_self_contacts: list[list[str]] = field(default_factory=list)
    """Checked link pairs touching at the ready pose (must be empty)."""
    ready_world_contacts: list[str] = field(default_factory=list)
    """What the arm touches at the ready pose (must be empty)."""
    grid_points: int = 0
    grid_reached: int = 0
    unreached: list[list[float]] = field(default_factory=list)
    """Table points (x, y) that top-down IK did not reach collision-free."""
    suggest_ignore: list[list[str]] = field(default_factory=list)
    """Link pairs to add to ignore_collisions (with --suggest-ignore): in contact at the
    ready pose or in nearly every sampled pose."""
    never_in_contact: list[list[str]] = field(default_factory=list)
    """Checked pairs in contact in none of the sampled poses: ignoring them too speeds
    planning (MoveIt's "Never" pairs); trust them only from thousands of samples."""
    samples: int = 0

    @property
    def ok(self) -> bool:
        """Whether the profile passed: ready pose free, every grid point reached."""
        return (not self.ready_self_contacts and not self.ready_world_contacts
                and self.grid_reached == self.grid_points)


def _scene(model: robots.RobotModel) -> PlanningScene:
    """A planning copy with a table in front of the robot and nothing else."""
    raw = {"name": "robot-check", "robot": model.source,
           "surfaces": [{"name": "table", "kind": "table", "center": [0.55, 0.0],
                         "size": [0.6, 0.9]}]}
    return PlanningScene(parse_scene(raw, file="<robot check>"))


def grid(reach_m: float) -> list[tuple[float, float]]:
    """Table points every 10 cm in front of the robot, out to 5 cm inside its reach."""
    pts = []
    for x in np.arange(0.3, 0.86, 0.1):
        for y in np.arange(-0.3, 0.31, 0.1):
            if np.hypot(x, y) <= reach_m - 0.05:
                pts.append((round(float(x), 2), round(float(y), 2)))
    return pts


def _names(scene: PlanningScene) -> dict[int, str]:
    return {i: n for n, i in scene.robot.link_index.items()}


def _touching_pairs(scene: PlanningScene, pairs: list[tuple[int, int]]) -> list[tuple[int, int]]:
    return [(a, b) for a, b in pairs
            if p.getClosestPoints(scene.body, scene.body, 0.0, linkIndexA=a, linkIndexB=b,
                                  physicsClientId=scene.client)]


def sample_contacts(scene: PlanningScene, n: int, seed: int = 0,
                    ) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """Checked pairs to ignore (touching at the ready pose or in nearly all of n random
    poses) and those touching in none of them."""
    model = scene.robot.model
    scene.set_q(list(model.home), model.gripper_opening_m)
    out = set(_touching_pairs(scene, scene.self_pairs))
    rng = random.Random(seed)
    counts: dict[tuple[int, int], int] = dict.fromkeys(scene.self_pairs, 0)
    for _ in range(n):
        q = [rng.uniform(lo, hi) for lo, hi in zip(model.lower_limits, model.upper_limits,
                                                   strict=True)]
        scene.set_q(q, rng.uniform(0.0, model.gripper_opening_m))
        for pair in _touching_pairs(scene, scene.self_pairs):
            counts[pair] += 1
    out |= {pair for pair, c in counts.items() if n and c >= ALWAYS_FRACTION * n}
    never = [pair for pair, c in counts.items() if c == 0 and pair not in out]
    return sorted(out), sorted(never)


def check(key_or_path: str, suggest: int = 0) -> CheckReport:
    """Run every check on one profile (RobotProfileError or KeyError if it does not load)."""
    model = robots.get(key_or_path)
    scene = _scene(model)
    try:
        names = _names(scene)
        report = CheckReport(model.key, model.source, model.urdf, list(model.arm_joints),
                             list(model.gripper_joints), model.ee_link)
        home = list(model.home)
        scene.set_q(home, model.gripper_opening_m)
        report.ready_self_contacts = [[names[a], names[b]]
                                      for a, b in _touching_pairs(scene, scene.self_pairs)]
        report.ready_world_contacts = [n for n in scene.colliding(home, margin_m=0.0)
                                       if n != "itself"]
        motion = MotionPlanner(scene)
        points = grid(model.reach_m)
        report.grid_points = len(points)
        for x, y in points:
            pose = top_down((x, y, GRID_HEIGHT_M), 90.0)
            if motion.ik_valid(pose, home, lambda q: scene.valid(q)) is not None:
                report.grid_reached += 1
            else:
                report.unreached.append([x, y])
        if suggest:
            report.samples = suggest
            ignore, never = sample_contacts(scene, suggest)
            report.suggest_ignore = [[names[a], names[b]] for a, b in ignore]
            report.never_in_contact = [[names[a], names[b]] for a, b in never]
        return report
    finally:
        scene.close()


def as_dict(report: CheckReport) -> dict[str, object]:
    """The report as JSON-ready data (with its verdict)."""
    return {**asdict(report), "ok": report.ok}


def print_report(report: CheckReport) -> None:
    """Print what was found, one line per check."""
    def mark(ok: bool) -> str:
        return "ok  " if ok else "FAIL"

    print(f"robot {report.robot} from {report.profile}")
    print(f"     URDF {report.urdf}")
    print(f"ok   joints: arm {', '.join(report.arm_joints)}; gripper "
          f"{', '.join(report.gripper_joints)}; tool-centre point {report.tcp_link}")
    selfc = "; ".join(" / ".join(pair) for pair in report.ready_self_contacts) or "none"
    print(f"{mark(not report.ready_self_contacts)} ready pose self-contacts: {selfc}")
    world = ", ".join(report.ready_world_contacts) or "none"
    print(f"{mark(not report.ready_world_contacts)} ready pose touches: {world}")
    print(f"{mark(report.grid_reached == report.grid_points)} top-down IK reaches "
          f"{report.grid_reached}/{report.grid_points} table points"
          + (f"; not {report.unreached}" if report.unreached else ""))
    if report.samples:
        print(f"     link pairs to ignore ({report.samples} random poses + the ready pose):")
        print("     ignore_collisions:" if report.suggest_ignore else "     none")
        for a, b in report.suggest_ignore:
            print(f"       - [{a}, {b}]")
        print(f"     never in contact in {report.samples} poses (ignoring them speeds planning):")
        for a, b in report.never_in_contact:
            print(f"       - [{a}, {b}]")
