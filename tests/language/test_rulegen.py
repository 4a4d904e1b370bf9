"""Rule generation in three stages, validated by the sandbox; revision by feedback."""

from __future__ import annotations

import pytest

from marcer.errors import ErrorCode
from marcer.language.failures import ParseError
from marcer.language.intents import RuleDraftIntent
from marcer.language.lexicon import normalize
from marcer.language.reference import Resolver
from marcer.language.rulegen import draft_rule, revise_draft
from marcer.rules import run, validate
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from tests.conftest import SCENES


@pytest.fixture
def graph() -> SceneGraph:
    return SceneGraph(load_scene(SCENES / "kitchen.yaml"))


def _draft(graph: SceneGraph, text: str) -> RuleDraftIntent:
    d = draft_rule(normalize(text), text, graph, Resolver(graph))
    assert d is not None, text
    return d


@pytest.mark.parametrize(("text", "cls", "where", "seconds"), [
    ("when the cheezit is in zone 1, move it to the top shelf", "zone", "zone 1", None),
    ("when something has been in the dish area for 15 seconds, put it on the top shelf",
     "zone_time", "dish area", 15.0),
    ("in 2 minutes move the mustard to the bottom shelf", "time", None, 120.0),
    ("every ten minutes, put anything in the dish area on the bottom shelf", "time", None, 600.0),
    ("every day at 9 am put the glass on the top shelf", "time", None, None),
    ("when the pringles has been on the left table for half a minute put it in zone 2",
     "zone_time", "left table", 30.0),
])
def test_trigger_classes(graph: SceneGraph, text: str, cls: str, where: str | None,
                         seconds: float | None) -> None:
    d = _draft(graph, text)
    assert (d.trigger["class"], d.trigger["where"], d.trigger["seconds"]) == (cls, where, seconds)
    validate(d.source)  # every draft passes the sandbox
    assert d.description.endswith(".") and "I will" in d.description


def test_program_loops_over_what_is_in_the_place(graph: SceneGraph) -> None:
    d = _draft(graph, "every 10 minutes put anything in the dish area on the bottom shelf")
    assert "for obj in self.objects_in('dish area'):" in d.source
    program = validate(d.source)
    assert run(program, graph, d.rule.trigger).actions == ()  # the dish area is empty now
    # Once the sponge is in the dish area, the same program picks it and places it.
    sponge = graph.object("sponge")
    from marcer.scene.detection import Detection

    dets = [Detection(n, graph.object(n).kind, graph.object(n).color, graph.object(n).position,
                      graph.object(n).yaw_deg, graph.object(n).size_m) for n in graph.objects()
            if n != "sponge"]
    dets.append(Detection("sponge", "sponge", sponge.color, (0.60, 0.36, 0.015), 0.0,
                          sponge.size_m))
    graph.update(dets)
    acts = [a.to_json() for a in run(program, graph, d.rule.trigger).actions]
    assert acts == [["pick", "sponge"], ["place", "bottom shelf"]]


def test_time_of_day_with_weekdays(graph: SceneGraph) -> None:
    d = _draft(graph, "every monday at 8:30 pm wave")
    assert d.trigger["at"] == "20:30" and d.trigger["weekdays"] == ["mon"]
    assert d.description == "Every Monday at 8:30 pm, I will wave."


@pytest.mark.parametrize(("feedback", "field", "value"), [
    ("no, the bottom shelf", "description",
     "When something has been in the dish area for 15 seconds, I will move it to the bottom "
     "shelf."),
    ("use zone 2 instead", "where", "zone 2"),
    ("make it every five minutes", "seconds", 300.0),
    ("no, for 30 seconds", "seconds", 30.0),
])
def test_feedback_revises_the_draft(graph: SceneGraph, feedback: str, field: str,
                                    value: object) -> None:
    d = _draft(graph, "when something has been in the dish area for 15 seconds, put it on the "
                      "top shelf")
    revised = revise_draft(d, normalize(feedback), graph, Resolver(graph))
    assert revised is not None
    got = revised.description if field == "description" else revised.trigger[field]
    assert got == value
    validate(revised.source)


def test_unclear_feedback_gives_no_revision(graph: SceneGraph) -> None:
    d = _draft(graph, "when the cheezit is in zone 1, move it to the top shelf")
    assert revise_draft(d, normalize("hmm maybe"), graph, Resolver(graph)) is None


def test_not_a_rule(graph: SceneGraph) -> None:
    assert draft_rule(normalize("put the cheezit on the top shelf"), "", graph,
                      Resolver(graph)) is None


@pytest.mark.parametrize("text", ["when the cheezit is in zone 1 then",
                                  "when the cheezit is in zone 1 wait twenty seconds and then"])
def test_a_rule_that_does_nothing_is_not_understood(graph: SceneGraph, text: str) -> None:
    # It once compiled to an `if` with an empty body, which the sandbox refused as unsafe.
    with pytest.raises(ParseError) as caught:
        draft_rule(normalize(text), text, graph, Resolver(graph))
    assert caught.value.code is ErrorCode.NOT_UNDERSTOOD
