"""The task planner's input read from the scene graph (the robot's belief, never the sim)."""

from __future__ import annotations

from marcer.planning.goals import Goal, Literal
from marcer.planning.problem import PlanningInput, Thing
from marcer.scene.graph import SceneGraph


def planning_input(graph: SceneGraph) -> PlanningInput:
    """Things with their perceived poses and supports, the held object and the places."""
    held = graph.held()
    things = {}
    for name in graph.objects():
        o = graph.object(name)
        support = None if name == held else graph.support_of(name)
        things[name] = Thing(name, o.kind, o.position, o.yaw_deg, o.size_m, support)
    shelves = {k: v.boards for k, v in graph.layout.shelves.items()}
    return PlanningInput(things, held, dict(graph.regions), dict(graph.zones), shelves)


def literal_holds(graph: SceneGraph, lit: Literal) -> bool:
    """Whether a goal literal holds in the belief (an object not seen now makes it false)."""
    places = set(graph.regions) | set(graph.zones) | set(graph.layout.shelves)
    needed = [a for a in lit.args if a not in places]
    seen = set(graph.objects())
    if any(a not in seen for a in needed):
        return lit.negated
    value = _positive_holds(graph, lit)
    return not value if lit.negated else value


def _positive_holds(graph: SceneGraph, lit: Literal) -> bool:
    if lit.predicate == "handempty":
        return graph.held() is None
    a = lit.args[0]
    if lit.predicate == "holding":
        return graph.held() == a
    if lit.predicate == "clear":
        return graph.is_clear(a)
    b = lit.args[1]
    if lit.predicate == "in" or b in graph.zones or (
            b in graph.regions and graph.regions[b].kind == "area"):
        return a in graph.objects_in(b) and (lit.predicate == "in" or graph.support_of(a) in
                                             _supports_under(graph, b))
    support = graph.support_of(a)
    if b in graph.layout.shelves:
        return support in graph.layout.shelves[b].boards
    return support == b


def _supports_under(graph: SceneGraph, place: str) -> set[str]:
    """The surfaces an object in a zone or area rests on when it is directly "on" it."""
    region = graph.regions.get(place)
    if region is not None and region.parent:
        return {region.parent}
    return set(graph.regions)


def goal_holds(graph: SceneGraph, goal: Goal) -> Literal | None:
    """The first literal of a goal that does not hold in the belief, or None."""
    for lit in goal.literals:
        if not literal_holds(graph, lit):
            return lit
    return None
