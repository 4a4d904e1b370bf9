"""Answers to questions about the scene, worded for speech."""

from __future__ import annotations

from marcer.language.intents import QueryIntent
from marcer.scene.graph import SceneGraph


def _list(names: list[str]) -> str:
    items = [f"the {n}" for n in names]
    if not items:
        return "nothing"
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def answer(query: QueryIntent, graph: SceneGraph) -> str:
    """The sentence answering a scene question (rules questions are the monitor's)."""
    if query.question == "holding":
        held = graph.held()
        return f"I am holding the {held}." if held else "I am not holding anything."
    if query.question == "see":
        return f"I see {_list(graph.objects())}."
    subject = query.subject or ""
    if query.question == "where":
        if graph.held() == subject:
            return f"I am holding the {subject}."
        support = graph.support_of(subject)
        zones = [z for z in graph.zones if subject in graph.objects_in(z)]
        where = f"on the {support}" if support else "somewhere I cannot tell"
        if zones:
            where += f", in {' and '.join(zones)}"
        return f"The {subject} is {where}."
    if subject in graph.zones or (subject in graph.regions and
                                  graph.regions[subject].kind == "area"):
        things = graph.objects_in(subject)
        return f"In the {subject}: {_list(things)}." if things else f"The {subject} is empty."
    things = graph.supported_by(subject)
    if not things:
        return f"There is nothing on the {subject}."
    return f"On the {subject}: {_list(things)}."
