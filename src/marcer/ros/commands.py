"""`marcer ros NODE` (run a part as a ROS node, or all of them) and `marcer ros call`."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from marcer.plugins import PERCEPTION_MODES

NODES = ("speech", "rule_generator", "rule_monitor", "action_dispatcher", "scene_graph",
         "perception", "sim", "robot_driver", "robot_sim", "all")
NEEDS_SCENE = {"scene_graph", "perception", "sim", "robot_driver", "robot_sim", "all"}
ROBOT_INTERFACES = ("sim", "ros")
"""How the parts reach the robot: the sim node's executor, or a real arm's controller
interfaces through the robot_driver (control_msgs actions, /joint_states, mocap topics)."""


def add_parser(sub: Any, func: Callable[[argparse.Namespace], int]) -> None:
    """Add `ros NODE` and `ros call` to the top-level subparsers."""
    ros = sub.add_parser("ros", help="run MARCER's parts as ROS 1 nodes (see docs/ros.md)")
    ros.add_argument("node", choices=[*NODES, "call"],
                     help="the part to run, `all` for every part in one node, or `call`")
    ros.add_argument("args", nargs="*", help="for call: SERVICE and a JSON request")
    ros.add_argument("--scene", help="scene file (scene_graph, perception, sim, all)")
    ros.add_argument("--data-dir", help="where the rule monitor keeps rules.sqlite3")
    ros.add_argument("--text", action="append", default=[],
                     help="speech: send this line as if heard (repeatable)")
    ros.add_argument("--wav", action="append", default=[], type=Path,
                     help="speech: hear this recording (repeatable)")
    ros.add_argument("--mic", action="store_true", help="speech: listen to the microphone")
    ros.add_argument("--perception", choices=PERCEPTION_MODES.names(), default=None,
                     help=f"perception: {PERCEPTION_MODES.help()}")
    ros.add_argument("--perception-rate", type=float, default=None,
                     help="Hz (perception; default: the mode's own)")
    ros.add_argument("--robot-interface", choices=ROBOT_INTERFACES, default="sim",
                     help="sim: the sim node runs plans; ros: the robot_driver sends them to "
                          "a FollowJointTrajectory / GripperCommand controller (a real arm or "
                          "the robot_sim node), perception reads mocap topics (docs/ros.md)")
    ros.add_argument("--name", help="the ROS node name (default: marcer_<node>)")
    ros.set_defaults(func=func)


def parts_for(args: argparse.Namespace) -> list[Any]:
    """The parts one process runs; the sim (or driver) first, as it keeps the main thread."""
    from marcer.config import load_settings
    from marcer.rules.store import default_path
    from marcer.scene.spec import load_scene

    settings = load_settings()
    node = args.node
    spec = load_scene(args.scene) if node in NEEDS_SCENE else None
    parts: list[Any] = []
    real = args.robot_interface == "ros"
    if node == "robot_sim":
        from marcer.ros.parts.robot_sim import RobotSimPart
        parts.append(RobotSimPart(spec))  # type: ignore[arg-type]
    if node == "sim" or node == "all" and not real:
        from marcer.ros.parts.sim import SimPart
        parts.append(SimPart(spec, settings))  # type: ignore[arg-type]
    if node == "robot_driver" or node == "all" and real:
        from marcer.ros.parts.robot_driver import RobotDriverPart
        parts.append(RobotDriverPart(spec, settings))  # type: ignore[arg-type]
    if node in ("scene_graph", "all"):
        from marcer.ros.parts.scene_graph import SceneGraphPart
        parts.append(SceneGraphPart(spec))  # type: ignore[arg-type]
    if node in ("perception", "all"):
        from marcer.ros.parts.perception import PerceptionPart
        parts.append(PerceptionPart(spec, args.perception or settings.perception,  # type: ignore[arg-type]
                                    rate_hz=args.perception_rate or settings.perception_rate_hz,
                                    robot_interface=args.robot_interface))
    if node in ("action_dispatcher", "all"):
        from marcer.ros import names
        from marcer.ros.parts.dispatcher import DispatcherPart
        parts.append(DispatcherPart(names.DRIVER_MOTION if real else names.SIM_MOTION))
    if node in ("rule_monitor", "all"):
        from marcer.ros.parts.rule_monitor import RuleMonitorPart
        store = Path(args.data_dir) / "rules.sqlite3" if args.data_dir else default_path(settings)
        parts.append(RuleMonitorPart(store))
    if node in ("rule_generator", "all"):
        from marcer.ros.parts.rule_generator import RuleGeneratorPart
        parts.append(RuleGeneratorPart(settings))
    if node in ("speech", "all"):
        from marcer.ros.parts.speech import SpeechInputPart
        parts.append(SpeechInputPart(settings, texts=args.text, wavs=args.wav,
                                     microphone=args.mic))
    return parts


def cmd_ros(args: argparse.Namespace) -> int:
    """Run one node until Ctrl-C, or make one service call."""
    if args.node == "call":
        return _call(args.args)
    if args.args:
        print(f"marcer ros {args.node}: unexpected arguments {args.args}", file=sys.stderr)
        return 2
    if args.node in NEEDS_SCENE and not args.scene:
        print(f"marcer ros {args.node}: --scene FILE is required", file=sys.stderr)
        return 2
    from marcer.scene.spec import SceneError

    try:
        from marcer.ros.node import run

        parts = parts_for(args)
    except (ImportError, SceneError, OSError, ValueError) as exc:
        print(f"marcer ros {args.node}: {exc}", file=sys.stderr)
        return 2
    run(args.name or f"marcer_{args.node}", parts)
    return 0


def _call(argv: list[str]) -> int:
    if len(argv) not in (1, 2):
        print("usage: marcer ros call SERVICE ['{json request}']", file=sys.stderr)
        return 2
    from marcer.ros import names

    service = argv[0]
    kind = names.SERVICE_KINDS.get(service)
    if kind is None:
        print(f"marcer ros call: unknown service {service!r} (known: "
              f"{', '.join(sorted(names.SERVICE_KINDS))})", file=sys.stderr)
        return 2
    try:
        request = json.loads(argv[1]) if len(argv) == 2 else {}
    except json.JSONDecodeError as exc:
        print(f"marcer ros call: the request is not JSON: {exc}", file=sys.stderr)
        return 2
    from marcer.ros.env import rospy
    from marcer.ros.wire import CallError, call

    rospy.init_node("marcer_call", anonymous=True, disable_signals=True)
    try:
        print(json.dumps(call(service, kind, request), indent=2))
    except CallError as exc:
        print(f"marcer ros call: {exc}", file=sys.stderr)
        return 1
    return 0
