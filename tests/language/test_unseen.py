"""The parser on sentences it was not built from: the frozen `unseen` corpus, the kinds of
sentence that used to fail (each with tests of its own), and replies that never echo words
the person did not say."""

from __future__ import annotations

import functools
from typing import Any

import pytest

from marcer.bench.fuzz import echoed
from marcer.language.corpus import CorpusRunner, load_corpus
from marcer.language.interpreter import Interpreter
from marcer.language.rulegen import draft_rule
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from tests.conftest import SCENES


@functools.cache
def outcomes(corpus: str) -> list[Any]:
    """How each of a frozen corpus's entries went (once per session)."""
    runner = CorpusRunner()
    return [runner.run(e) for e in load_corpus(corpus)]


def test_unseen_corpus_is_understood() -> None:
    unseen_outcomes = outcomes("unseen")
    assert len(unseen_outcomes) >= 300
    rules = [o for o in unseen_outcomes if o.entry.category.startswith("rule_")]
    assert len(rules) >= 0.4 * len(unseen_outcomes)
    wrong = [(o.entry.text, o.got) for o in unseen_outcomes if not o.exact]
    assert len(wrong) <= 0.02 * len(unseen_outcomes), wrong[:5]


def test_template_corpus_is_a_floor() -> None:
    runner = CorpusRunner()
    wrong = [(e.text, o.got) for e in load_corpus("templates") if not (o := runner.run(e)).exact]
    assert wrong == []


@pytest.mark.parametrize("corpus", ["unseen", "heldout"])
def test_replies_quote_only_the_persons_words(corpus: str) -> None:
    """Every word of an error reply or question is the person's, a scene name's or one of
    the system's fixed phrases: never the parser's leftovers."""
    for o in outcomes(corpus):
        reply = o.got["reply"]
        if reply:
            spec = load_scene(SCENES / f"{o.entry.scene}.yaml")
            extra = echoed(reply, [o.entry.text, *o.entry.before], spec)
            assert not extra, (o.entry.text, reply, extra)


def _interp(scene: str) -> Interpreter:
    return Interpreter(SceneGraph(load_scene(SCENES / f"{scene}.yaml")), rule_parser=draft_rule)


def _json(scene: str, *texts: str) -> dict[str, Any]:
    it = _interp(scene)
    out: dict[str, Any] = {}
    for t in texts:
        r = it.interpret(t)
        it.draft_pending = bool(r.intent and r.intent.to_json()["type"] == "rule_draft")
        out = r.to_json()
    return out


def _goal(out: dict[str, Any]) -> set[tuple[str, ...]]:
    assert out["intent"] and out["intent"]["type"] == "goal", out
    return {tuple(x) for x in out["intent"]["literals"]}


# (scene, utterances, expected goal literals): one row per kind of sentence the parser failed.
GOALS = [
    ("breakfast", ["Grab the mug"], {("holding", "mug")}),
    ("breakfast", ["Pick the bowl"], {("holding", "bowl")}),
    ("kitchen", ["pop the cheezit onto the top shelf"], {("on", "cheezit", "top shelf")}),
    ("breakfast", ["put the mug and the bowl on the counter"],
     {("on", "mug", "counter"), ("on", "bowl", "counter")}),
    ("blocks", ["stack the red block on the blue one, then put the green one on top"],
     {("on", "red block", "blue block"), ("on", "green block", "red block")}),
    ("kitchen", ["I'd like the cheezit to be on the top shelf"], {("on", "cheezit", "top shelf")}),
    ("breakfast", ["my goal is to have the mug on the tray"], {("on", "mug", "tray")}),
    ("breakfast", ["I want the mug sitting on the tray"], {("on", "mug", "tray")}),
    ("breakfast", ["pick up the juice box", "now put the orange one on the tray"],
     {("on", "juice box", "tray")}),
    ("twins", ["pick up the red block on the left", "put the other one on the yellow block"],
     {("on", "red block 2", "yellow block")}),
    ("blocks", ["pick up the one on top of the red block"], {("holding", "blue block")}),
    ("twins", ["grab the block nearest to you"], {("holding", "big green block")}),
    ("kitchen", ["put the snack closest to the water bottle on the top shelf"],
     {("on", "cheezit", "top shelf")}),
    ("twins", ["pick up the leftmost block"], {("holding", "red block 1")}),
    ("blocks", ["pick up the block that is on the yellow one"], {("holding", "green block")}),
    ("kitchen", ["put the glass on the table", "the right one"], {("on", "glass", "right table")}),
    ("kitchen", ["put the mustard on the shelf", "the top one"], {("on", "mustard", "top shelf")}),
]


@pytest.mark.parametrize(("scene", "texts", "literals"), GOALS, ids=[g[1][-1] for g in GOALS])
def test_kinds_of_goal(scene: str, texts: list[str], literals: set[tuple[str, ...]]) -> None:
    assert _goal(_json(scene, *texts)) == literals


@pytest.mark.parametrize(("scene", "text", "actions"), [
    ("kitchen", "Do a little dance", [["wave"]]),
    ("kitchen", "give us a wave", [["wave"]]),
    ("kitchen", "head back to your start position", [["ready"]]),
    ("breakfast", "put the cup on the tray and after that wipe the counter",
     None),  # "the cup" fits the mug and the bowl: a question (checked below)
    ("breakfast", "put the mug on the tray and after that wipe the counter",
     [["achieve", "on(mug, tray)"], ["pick", "sponge"], ["wipe", "counter"]]),
])
def test_kinds_of_action(scene: str, text: str, actions: list[list[str]] | None) -> None:
    out = _json(scene, text)
    if actions is None:
        assert out["intent"]["type"] == "clarify"
        assert set(out["intent"]["candidates"]) == {"mug", "bowl"}
    else:
        assert out["intent"]["actions"] == actions


def test_which_table_is_a_question_answered_by_the_right_one() -> None:
    it = _interp("kitchen")
    r = it.interpret("put the glass on the table")
    assert r.reply == "Which table: the left table or the right table?"
    assert r.error is not None and r.error.code.value == "AMBIGUOUS_REFERENCE"
    assert _goal(it.interpret("the right one").to_json()) == {("on", "glass", "right table")}


# (utterance, expected trigger fields): triggers anywhere, time in words, dwell every way.
RULES = [
    ("move the cheezit to the top shelf if it gets put in zone 2",
     {"class": "zone", "where": "zone 2", "what": "cheezit"}),
    ("if there's any food in zone 1, put it on the bottom shelf",
     {"class": "zone", "where": "zone 1", "category": "food"}),
    ("If I drop the mustard in zone 2, put it on the top shelf",
     {"class": "zone", "where": "zone 2", "what": "mustard"}),
    ("whenever something shows up in the dish area move it to the top shelf",
     {"class": "zone", "where": "dish area", "what": None}),
    ("as soon as the glass is in zone 1 wave", {"class": "zone", "where": "zone 1"}),
    ("each time the sponge lands in zone 2 wave", {"class": "zone", "what": "sponge"}),
    ("after six minutes have gone by, move the glass to the dish area",
     {"class": "time", "after_s": 360}),
    ("in a quarter of an hour wipe the left table", {"class": "time", "after_s": 900}),
    ("put the glass on the top shelf in two and a half minutes",
     {"class": "time", "after_s": 150}),
    ("wait two minutes and then wave", {"class": "time", "after_s": 120}),
    ("every quarter hour wave", {"class": "time", "every_s": 900}),
    ("every day at half past seven put the glass on the top shelf",
     {"class": "time", "at": "07:30", "weekdays": []}),
    ("at midnight put the glass on the top shelf", {"class": "time", "at": "00:00"}),
    ("every weekday at 7:15 am wave",
     {"class": "time", "at": "07:15", "weekdays": ["mon", "tue", "wed", "thu", "fri"]}),
    ("once the cheezit has sat on the right table for a minute, put it in zone 1",
     {"class": "zone_time", "where": "right table", "seconds": 60, "what": "cheezit"}),
    ("if the glass remains in zone 1 for 30 seconds put it on the top shelf",
     {"class": "zone_time", "where": "zone 1", "seconds": 30}),
    ("when the mustard is in zone 2, wait 10 seconds and then put it on the left table",
     {"class": "zone_time", "where": "zone 2", "seconds": 10, "what": "mustard"}),
]


@pytest.mark.parametrize(("text", "trigger"), RULES, ids=[r[0] for r in RULES])
def test_kinds_of_trigger(text: str, trigger: dict[str, Any]) -> None:
    out = _json("kitchen", text)
    assert out["intent"] and out["intent"]["type"] == "rule_draft", out
    got = out["intent"]["trigger"]
    assert {k: got.get(k) for k in trigger} == trigger
    assert out["intent"]["description"].endswith(".")


@pytest.mark.parametrize(("text", "op", "rule", "value"), [
    ("switch off the first rule", "disable", "1", None),
    ("remove every rule", "remove", "all", None),
    ("put rule 2 first", "move", "2", "top"),
    ("enable the third rule again", "enable", "3", None),
    ("turn the shelf rule off", "disable", "shelf", None),
])
def test_rule_admin_in_words(text: str, op: str, rule: str, value: str | None) -> None:
    intent = _json("kitchen", text)["intent"]
    assert intent == {"type": "rule_admin", "op": op, "rule": rule, "value": value}


def test_which_rules_are_on_is_a_question() -> None:
    assert _json("kitchen", "which rules are on")["intent"]["question"] == "rules"


@pytest.mark.parametrize(("text", "leftover"), [
    ("put yellow block on green block, I cannot see", "red"),
    ("put down table rules", "'"),
])
def test_errors_never_echo_leftovers(text: str, leftover: str) -> None:
    reply = _json("blocks", text)["reply"]
    assert leftover not in reply.replace(f"'{text}'", "") and "''" not in reply


@pytest.mark.parametrize(("scene", "text", "what"), [
    ("blocks", "pick up the red block and the green block", "the red block and the green block"),
    ("breakfast", "grab the mug and the bowl", "the mug and the bowl"),
    ("blocks", "pick up all the blocks", "all the blocks"),
    ("breakfast", "grab both fruits", "both fruits"),
])
def test_a_pick_of_several_objects_says_the_hand_holds_one(scene: str, text: str,
                                                           what: str) -> None:
    # It used to ask "Which all blocks: ...?", or silently pick only the bowl.
    out = _json(scene, text)
    assert out["intent"] is None and out["error"] == "ONE_AT_A_TIME"
    assert out["reply"] == f"I can hold only one thing at a time, not {what}."


@pytest.mark.parametrize(("text", "literals"), [
    ("pick up the mug and the bowl and put them on the tray",
     {("on", "mug", "tray"), ("on", "bowl", "tray")}),
    ("grab both fruits and then put them in zone 2",
     {("in", "apple", "zone 2"), ("in", "lemon", "zone 2")}),
    ("grab anything next to the juice box", {("holding", "bowl")}),
])
def test_several_taken_then_put_are_one_placement(text: str,
                                                  literals: set[tuple[str, ...]]) -> None:
    assert _goal(_json("breakfast", text)) == literals


def test_a_relative_clause_is_no_split_point_of_a_placement() -> None:
    # "the block that is | on the table" used to be tried as a placement of "the block that
    # is", whose question listed every block; the clause now stays with its noun.
    out = _json("blocks", "pick up the block that is on the table")
    assert set(out["intent"]["candidates"]) == {"red block", "yellow block"}
    assert out["reply"].startswith("Which block that is on the table: ")
    assert _goal(_json("blocks", "put the block which is on the yellow one on the table")) == \
        {("on", "green block", "table")}
    # "that" alone is the object, not a clause left open (the skip once lost this one).
    assert _goal(_json("breakfast", "the juice box, could you pop that on the tray?")) == \
        {("on", "juice box", "tray")}
    # Nothing stands on the blue block: the reply quotes the words as they were said.
    assert _json("blocks", "put the block that is on the blue block on the table")["reply"] == \
        "I cannot see the block that is on the blue block."
