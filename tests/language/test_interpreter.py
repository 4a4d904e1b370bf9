"""The grammar backend: goals, references, clarification, errors, actions, queries."""

from __future__ import annotations

import json
import subprocess
import sys
from typing import Any

import pytest

from marcer.language.corpus import CorpusRunner, load_corpus
from marcer.language.intents import ClarifyIntent, GoalIntent
from marcer.language.interpreter import Interpreter
from marcer.language.rulegen import draft_rule
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from tests.conftest import SCENES


def _interp(scene: str) -> Interpreter:
    return Interpreter(SceneGraph(load_scene(SCENES / f"{scene}.yaml")), rule_parser=draft_rule)


def _lits(result: Any) -> set[tuple[str, ...]]:
    assert isinstance(result.intent, GoalIntent), result.to_json()
    return {tuple(x) for x in result.intent.goal.to_json()}


def test_wake_word_is_stripped_and_noticed() -> None:
    it = _interp("blocks")
    r = it.interpret("Hey Fetch, stack the red block on the blue one!")
    assert r.woke and _lits(r) == {("on", "red block", "blue block")}
    assert not it.interpret("stack the red block on the blue one").woke


def test_clarification_question_and_answer_complete_the_command() -> None:
    it = _interp("twins")
    r = it.interpret("put the red block on the yellow block")
    assert isinstance(r.intent, ClarifyIntent)
    assert r.reply == "Which red block: the one on the left or the one on the right?"
    assert r.error is not None and r.error.code.value == "AMBIGUOUS_REFERENCE"
    done = it.interpret("the one on the right")
    assert _lits(done) == {("on", "red block 2", "yellow block")}


def test_a_new_command_drops_the_pending_question() -> None:
    it = _interp("twins")
    it.interpret("pick up the red block")
    r = it.interpret("put the yellow block on the big green block")
    assert _lits(r) == {("on", "yellow block", "big green block")}


def test_pronouns_follow_the_conversation() -> None:
    it = _interp("twins")
    it.interpret("pick up the red block on the left")
    assert _lits(it.interpret("put it on the yellow block")) == {
        ("on", "red block 1", "yellow block")}
    assert _lits(it.interpret("now pick up the other one")) == {("holding", "red block 2")}


@pytest.mark.parametrize("text", [
    "stack the red block the green block and the blue block",
    "make a stack of red block green block and blue block",
    "build a tower of red green and blue",
    "stack red green and blue",
])
def test_a_list_heard_without_commas_is_still_a_list(text: str) -> None:
    # A transcript of a spoken list has no commas; a head noun or a colour runs into the next.
    assert _lits(_interp("blocks").interpret(text)) == {
        ("on", "green block", "red block"), ("on", "blue block", "green block")}


def test_only_a_list_is_cut_where_references_run_on() -> None:
    assert _lits(_interp("blocks").interpret("stack the red block on the green block")) == {
        ("on", "red block", "green block")}
    # No "and": "put all" misheard as "bottle" is not a bottle and the fruit.
    r = _interp("breakfast").interpret("bottle the fruit in the bowl")
    assert not isinstance(r.intent, GoalIntent) or "juice box" not in str(r.to_json())


@pytest.mark.parametrize(("text", "code", "words"), [
    ("put the purple block on the table", "UNKNOWN_OBJECT", "purple block"),
    ("put the red block on the moon", "UNKNOWN_PLACE", "moon"),
    ("stack the blue block on the blue block", "SAME_OBJECT", "blue block"),
    ("sing me a song", "NOT_UNDERSTOOD", "sing me a song"),
])
def test_errors_name_the_words(text: str, code: str, words: str) -> None:
    r = _interp("blocks").interpret(text)
    assert r.intent is None and r.error is not None and r.error.code.value == code
    assert words in r.reply


def test_kitchen_places_categories_and_actions() -> None:
    it = _interp("kitchen")
    assert _lits(it.interpret("move the food to the left table")) == {
        ("on", "cheezit", "left table"), ("on", "mustard", "left table"),
        ("on", "pringles", "left table")}
    assert _lits(it.interpret("put the water bottle on the table on the right")) == {
        ("on", "bottle", "right table")}
    r = it.interpret("pour the water from the bottle into the glass")
    assert r.to_json()["intent"]["actions"] == [["pick", "bottle"], ["pour", "glass"],
                                               ["place", "left table"]]


def test_corpus_is_interpreted_exactly() -> None:
    runner = CorpusRunner()
    corpus = load_corpus()
    assert len(corpus) >= 300
    wrong = [o for o in map(runner.run, corpus) if not o.exact]
    assert len(wrong) <= 0.03 * len(corpus), [(o.entry.text, o.got) for o in wrong[:5]]


def test_cli_interpret_json() -> None:
    out = subprocess.run([sys.executable, "-m", "marcer.cli", "interpret", "--scene",
                          str(SCENES / "kitchen.yaml"), "--json",
                          "when the cheezit is in zone 1 move it to the top shelf"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    intent = json.loads(out.stdout)["intent"]
    assert intent["type"] == "rule_draft" and intent["trigger"]["class"] == "zone"
    assert intent["trigger"]["where"] == "zone 1"
    assert intent["actions"] == [["pick", "cheezit"], ["place", "top shelf"]]
    assert intent["source"].startswith("def cheezit_to_top_shelf(self):")
    assert intent["description"] == ("When the cheezit is in zone 1, I will move it to the "
                                     "top shelf.")
