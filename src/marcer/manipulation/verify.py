"""Dense re-check of a whole Solution in the planning copy: the deepest overlap it plans.

Every arm segment is replayed at 0.01 rad steps with the held object attached as the
solution's events say, and the deepest penetration of robot or held object into any
other body is measured. A correct plan keeps this at zero (it keeps 5 mm of margin on
free moves); the benchmark reports it beside the overlap measured in physics.
"""

from __future__ import annotations

from marcer.manipulation.motion import DENSE_STEP_RAD, densify
from marcer.manipulation.scene import PlanningScene
from marcer.manipulation.solution import Solution
from marcer.scene.state import ObjectState


def planned_penetration_mm(scene: PlanningScene, solution: Solution,
                           objects: dict[str, ObjectState], width_m: float,
                           held: str | None) -> float:
    """The deepest overlap (mm) along the solution, replayed densely in the planning copy."""
    if not solution.segments:
        return 0.0
    q0 = solution.segments[0].positions[0]
    scene.sync(objects, q0, width_m, held=held)
    width = width_m
    deepest = 0.0
    for i, seg in enumerate(solution.segments):
        if seg.kind == "gripper":
            width = seg.gripper_width_m if seg.gripper_width_m is not None else width
            scene.set_q(seg.positions[-1], width)
        else:
            scene.set_q(seg.positions[0], width)
            for q in densify(seg.positions, DENSE_STEP_RAD):
                deepest = max(deepest, scene.penetration_m(q))
        for event in solution.events:
            if event.after_segment != i:
                continue
            if event.kind == "attach":
                scene.attach(event.object, width)
            else:
                scene.detach()
    return deepest * 1000.0
