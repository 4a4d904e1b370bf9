"""The core's data as JSON-ready dicts for the wire, and back (no ROS needed).

Readers raise KeyError, TypeError or ValueError on a payload that does not fit; the node
layer turns those into a logged, dropped message.
"""

from __future__ import annotations

from typing import Any

from marcer.actions import Action
from marcer.dispatch.feedback import Feedback
from marcer.errors import ErrorCode, Failure
from marcer.planning.goals import parse_goal
from marcer.scene.detection import Detection
from marcer.scene.layout import ZoneBox
from marcer.scene.state import GripperState, ObjectState, WorldState


def _vec(v: Any, n: int) -> tuple[float, ...]:
    if not isinstance(v, list | tuple) or len(v) != n:
        raise ValueError(f"expected {n} numbers, got {v!r}")
    return tuple(float(x) for x in v)


def _name(v: Any, field: str) -> str:
    if not isinstance(v, str) or not v:
        raise ValueError(f"{field} must be a non-empty string, got {v!r}")
    return v


def action_to_wire(a: Action) -> dict[str, Any]:
    """One action, every field kept (unlike the scenario form, which drops xy)."""
    return {"op": a.op, "target": a.target, "xy": list(a.xy) if a.xy else None,
            "goal": str(a.goal) if a.goal else None}


def action_from_wire(d: dict[str, Any]) -> Action:
    """An action from its wire form; ValueError names what is wrong."""
    xy = d.get("xy")
    goal = d.get("goal")
    return Action(_name(d["op"], "op"), d.get("target"),
                  xy=_vec(xy, 2) if xy is not None else None,  # type: ignore[arg-type]
                  goal=parse_goal(goal) if goal is not None else None)


def detection_to_wire(d: Detection) -> dict[str, Any]:
    """One detection."""
    return {"id": d.id, "kind": d.kind, "color": d.color, "position": list(d.position),
            "yaw_deg": d.yaw_deg, "size_m": list(d.size_m), "confidence": d.confidence,
            "timestamp_s": d.timestamp_s}


def detection_from_wire(d: dict[str, Any]) -> Detection:
    """A detection from its wire form."""
    return Detection(_name(d["id"], "id"), str(d["kind"]), str(d["color"]),
                     _vec(d["position"], 3), float(d["yaw_deg"]),  # type: ignore[arg-type]
                     _vec(d["size_m"], 3), float(d.get("confidence", 1.0)),  # type: ignore[arg-type]
                     float(d.get("timestamp_s", 0.0)))


def state_to_wire(s: WorldState) -> dict[str, Any]:
    """A world snapshot (true poses in the sim, or a belief for planning)."""
    return {"time_s": s.time_s, "objects": [
        {"name": o.name, "kind": o.kind, "position": list(o.position),
         "orientation": list(o.orientation), "dims": list(o.dims),
         "linear_speed": o.linear_speed, "angular_speed": o.angular_speed}
        for o in s.objects.values()],
        "gripper": {"left": sorted(s.gripper.touching_left),
                    "right": sorted(s.gripper.touching_right), "width_m": s.gripper.width_m}}


def state_from_wire(d: dict[str, Any]) -> WorldState:
    """A world snapshot from its wire form."""
    objects = {}
    for o in d["objects"]:
        name = _name(o["name"], "object name")
        objects[name] = ObjectState(name, str(o["kind"]), _vec(o["position"], 3),  # type: ignore[arg-type]
                                    _vec(o["orientation"], 4), _vec(o["dims"], 3),  # type: ignore[arg-type]
                                    float(o.get("linear_speed", 0.0)),
                                    float(o.get("angular_speed", 0.0)))
    g = d.get("gripper") or {}
    return WorldState(float(d["time_s"]), objects,
                      GripperState(frozenset(g.get("left", ())), frozenset(g.get("right", ())),
                                   float(g.get("width_m", 0.0))))


def zone_to_wire(z: ZoneBox) -> dict[str, Any]:
    """One zone."""
    return {"name": z.name, "center": list(z.center), "size": list(z.size), "on": z.on}


def zone_args(d: dict[str, Any]) -> tuple[str, tuple[float, float], tuple[float, float, float],
                                          str | None]:
    """(name, centre, size, on) of a zone from its wire form, for SceneGraph.set_zone."""
    on = d.get("on")
    return (_name(d["name"], "zone name"), _vec(d["center"], 2),  # type: ignore[return-value]
            _vec(d["size"], 3), str(on) if on else None)


def failure_to_wire(f: Failure | None) -> dict[str, Any] | None:
    """A failure, or None."""
    return None if f is None else {"code": f.code.value, "what": f.what, "detail": f.detail}


def failure_from_wire(d: dict[str, Any] | None) -> Failure | None:
    """A failure from its wire form, or None."""
    if d is None:
        return None
    return Failure(ErrorCode(d["code"]), str(d.get("what", "")), str(d.get("detail", "")))


def feedback_to_wire(fb: Feedback) -> dict[str, Any]:
    """One dispatcher report."""
    return {"state": fb.state.value, "action": fb.action, "progress": round(fb.progress, 3),
            "error": fb.error.value if fb.error else None, "what": fb.what,
            "message": fb.message, "done": fb.done, "job": fb.job}
