"""The sim node: the PyBullet world and the manipulation executor, paced to wall time.

It plans motions on request (over the belief the dispatcher sends, like a move_group), runs
them in physics, and publishes the truth a robot and its motion-capture system would:
/joint_states, /tf, /sim/state (true poses, what the hand holds, execution status) and the
scene as a MarkerArray for RViz.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from marcer.config import Settings
from marcer.manipulation.manipulator import Manipulator
from marcer.manipulation.sim_motion import SimMotion
from marcer.ros import names, visual
from marcer.ros.codec import (
    action_from_wire,
    failure_to_wire,
    state_from_wire,
    state_to_wire,
)
from marcer.ros.env import rospy, sensor_msgs, tf2_msgs, visualization_msgs
from marcer.ros.mirror import zone_changes
from marcer.ros.node import Part
from marcer.ros.parts import camera
from marcer.ros.parts.plan_book import PlanBook
from marcer.ros.wire import JsonPublisher, serve, subscribe
from marcer.scene.layout import Layout
from marcer.scene.relations import Relations
from marcer.scene.spec import SceneSpec
from marcer.sim.person import MoveError, move_object
from marcer.sim.world import TIME_STEP_S, World

MAX_CATCH_UP_STEPS = 48
"""Physics steps per loop at most (0.2 s): after a stall the sim slows rather than jumps."""
"""Plans kept for /sim/start; the dispatcher starts the one it just asked for."""
PERIODS_S = {"joints": 1 / 30, "tf": 1 / 30, "state": 1 / 20, "markers": 0.5,
             "camera": 1 / camera.CAMERA_HZ}
"""How often each output goes out: /joint_states, /tf, /sim/state, /scene/markers, and the
camera's frames (only while subscribed)."""


def holding(world: World) -> str | None:
    """What both fingers touch: the hand's own sense of what it holds."""
    both = world.touching(world.robot.fingers[0]) & world.touching(world.robot.fingers[1])
    return min(both) if both else None


class WorldPart(Part):
    """The PyBullet world paced to wall time, its truth on topics, a person's hand, zones.

    Subclasses say how the robot is driven: `SimPart` by the manipulation executor behind
    /sim/plan and /sim/start, `RobotSimPart` by controller action servers.
    """

    name = "sim"
    rate_hz = 60.0
    periods_s = PERIODS_S

    def __init__(self, spec: SceneSpec):
        self.layout = Layout(spec)
        self.world = World(spec, layout=self.layout)
        self.lock = threading.Lock()
        """PyBullet is touched by the loop and by service threads."""
        self._wall_start = time.monotonic()
        self._next_pub = dict.fromkeys(self.periods_s, 0.0)
        self.model = self.world.robot.model
        self.camera = camera.scene_camera(self.layout)

    def start(self) -> None:
        """Topics and services."""
        self.state_pub = JsonPublisher(names.SIM_STATE, "sim_state", queue_size=2)
        self.joint_pub = rospy.Publisher(self.joint_states_topic, sensor_msgs.JointState,
                                         queue_size=2)
        self.tf_pub = rospy.Publisher(names.TF, tf2_msgs.TFMessage, queue_size=2)
        self.marker_pub = rospy.Publisher(names.MARKERS, visualization_msgs.MarkerArray,
                                          queue_size=1, latch=True)
        self.camera_pubs = [rospy.Publisher(topic, msg_type, queue_size=1) for topic, msg_type in
                            ((camera.COLOR, sensor_msgs.Image), (camera.DEPTH, sensor_msgs.Image),
                             (camera.INFO, sensor_msgs.CameraInfo))]
        serve(names.SIM_MOVE_OBJECT, "move_object", self._move_object)
        serve(names.SIM_TRUTH, "truth", self._truth)
        subscribe(names.GRAPH_STATE, "graph_state", self._on_graph)

    @property
    def joint_states_topic(self) -> str:
        """Where the robot's joint positions go."""
        return names.JOINT_STATES

    # -- the loop -------------------------------------------------------------------------
    def step(self, dt: float) -> None:
        """Catch physics up with wall time, then publish what is due."""
        with self.lock:
            behind = (time.monotonic() - self._wall_start) - self.world.time_s
            for _ in range(min(MAX_CATCH_UP_STEPS, max(0, int(behind / TIME_STEP_S)))):
                self._physics_step()
            if self.world.time_s < time.monotonic() - self._wall_start - 0.2:
                self._wall_start = time.monotonic() - self.world.time_s  # slowed: re-anchor
            self._publish()
            self._publish_camera()

    def _publish_camera(self) -> None:
        """A frame at the camera's rate, only while someone subscribes (rendering is dear)."""
        if not any(pub.get_num_connections() for pub in self.camera_pubs[:2]):
            return
        if not self._due("camera", time.monotonic()):
            return
        frame = self.world.render(self.camera, hide_zones=True)
        for pub, msg in zip(self.camera_pubs, camera.image_messages(frame, rospy.Time.now()),
                            strict=True):
            pub.publish(msg)

    def _physics_step(self) -> None:
        self.world.step()

    def _due(self, what: str, now: float) -> bool:
        """Whether an output is due; on a schedule, so a rate near the loop's is kept."""
        if now < self._next_pub[what]:
            return False
        period = self.periods_s[what]
        self._next_pub[what] = max(self._next_pub[what] + period, now - period)
        return True

    def _execution(self) -> dict[str, Any] | None:
        """The running plan's status for /sim/state (None: no plan runs here)."""
        return None

    def _joint_message(self, stamp: Any) -> Any:
        q = self.world.robot.joint_positions()
        fingers = self.model.gripper_positions(self.world.robot.gripper_width())
        joint_names = [*self.model.arm_joints, *self.model.gripper_joints]
        return visual.joint_state(joint_names, [*q, *fingers], stamp)

    def _publish(self) -> None:
        now = time.monotonic()
        due = [w for w in ("joints", "tf", "state", "markers") if self._due(w, now)]
        if not due:
            return
        stamp = rospy.Time.now()
        if "joints" in due:
            self.joint_pub.publish(self._joint_message(stamp))
        if due == ["joints"]:
            return  # the joint states alone go out fast; the rest needs the world's contacts
        world = self.world.state()
        held = holding(self.world)
        if "tf" in due:
            self.tf_pub.publish(visual.object_transforms(world, stamp))
        if "state" in due:
            self.state_pub.publish({
                "time_s": self.world.time_s, "world": state_to_wire(world), "held": held,
                "ee_position": list(self.world.robot.ee_pose().position),
                "joints": self.world.robot.joint_positions(),
                "execution": self._execution()})
        if "markers" in due:
            self.marker_pub.publish(visual.scene_markers(self.layout, world, self.world.zones,
                                                         held, stamp))

    # -- services -------------------------------------------------------------------------
    def _move_object(self, d: dict[str, Any]) -> dict[str, Any]:
        to = d["to"]
        target = to if isinstance(to, str) else (float(to[0]), float(to[1]))
        with self.lock:
            try:
                move_object(self.world, self.layout, str(d["object"]), target)
            except MoveError as exc:
                raise ValueError(str(exc)) from None
        return {}

    def _truth(self, d: dict[str, Any]) -> dict[str, Any]:
        with self.lock:
            rel = Relations(self.layout, self.world.state(), zones=self.world.zones)
            objects = {name: {"support": rel.support_of(name),
                              "position": list(rel.state.objects[name].position),
                              "zones": [z for z in self.world.zones if rel.inside(name, z)]}
                       for name in self.world.objects}
            return {"time_s": self.world.time_s, "holding": rel.holding(),
                    "speed_m_s": self.world.max_object_speed(), "objects": objects}

    def _on_graph(self, d: dict[str, Any]) -> None:
        """Zones live in the scene graph; the world draws them (and a planner avoids them)."""
        with self.lock:
            gone, changed = zone_changes(self.world.zones, d["zones"])
            for name in gone:
                self.world.remove_zone(name)
                self._zone_removed(name)
            for name, center, size, on in changed:
                zone = self.layout.zone_box(name, center, size, on)
                self.world.set_zone(zone)
                self._zone_set(zone)

    def _zone_set(self, zone: Any) -> None:
        """A zone appeared or moved (a planner here mirrors it)."""

    def _zone_removed(self, name: str) -> None:
        """A zone went away."""

    def close(self) -> None:
        """Release PyBullet."""
        self.world.close()


class SimPart(WorldPart):
    """World + SimMotion behind /sim/* services and the robot's state topics."""

    def __init__(self, spec: SceneSpec, settings: Settings | None = None):
        settings = settings or Settings()
        super().__init__(spec)
        self.motion = SimMotion(self.world, Manipulator(spec, self.layout, seed=settings.seed))
        self.book = PlanBook(self.model.arm_joints)
        self.execution: dict[str, Any] | None = None

    def start(self) -> None:
        """Topics and services, with planning and execution."""
        super().start()
        self.book.start()
        serve(names.SIM_PLAN, "plan", self._plan)
        serve(names.SIM_START, "start", self._start)
        serve(names.SIM_PREEMPT, "preempt", self._preempt)

    def _physics_step(self) -> None:
        ex = self.execution
        if ex is not None and ex["status"] == "running":
            ex["status"] = self.motion.step().value  # the wire carries the plain string
            ex["progress"] = round(self.motion.progress(), 3)
            if ex["status"] != "running":
                ex["failure"] = failure_to_wire(self.motion.failure())
                rospy.loginfo("plan %d %s", ex["plan"], ex["status"])
        self.world.step()

    def _execution(self) -> dict[str, Any] | None:
        return dict(self.execution) if self.execution else None

    def _plan(self, d: dict[str, Any]) -> dict[str, Any]:
        action = action_from_wire(d["action"])
        belief = state_from_wire(d["belief"])
        with self.lock:
            result = self.motion.plan_state(action, belief)
        return self.book.offer(action, result)

    def _start(self, d: dict[str, Any]) -> dict[str, Any]:
        plan_id = int(d["plan"])
        solution = self.book.get(plan_id)
        with self.lock:
            if self.execution and self.execution["status"] == "running":
                raise ValueError(f"plan {self.execution['plan']} is still running")
            self.motion.start(solution)
            self.execution = {"plan": plan_id, "status": "running", "progress": 0.0,
                              "failure": None}
        rospy.loginfo("plan %d started (%s %s)", plan_id, solution.task, solution.target)
        return {"plan": plan_id}

    def _preempt(self, d: dict[str, Any]) -> dict[str, Any]:
        with self.lock:
            self.motion.preempt()
        return {}

    def _zone_set(self, zone: Any) -> None:
        self.motion.set_zone(zone)

    def _zone_removed(self, name: str) -> None:
        self.motion.remove_zone(name)

    def close(self) -> None:
        """Release PyBullet (the planning copy too)."""
        self.motion.close()
        super().close()
