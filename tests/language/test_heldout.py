"""The parser on the second frozen set, `heldout` (written once the parser stood): its tuned
half (even entries) is a floor, its never-tuned half says how the parser generalises, and
each kind of sentence the tuned half showed the parser failing has a test of its own."""

from __future__ import annotations

from typing import Any

import pytest

from marcer.language.corpus import CorpusRunner, heldout_half, load_corpus
from tests.language.test_unseen import _goal, _interp, _json


def _wrong(tuned: bool) -> list[tuple[str, Any]]:
    runner = CorpusRunner()
    half = heldout_half(load_corpus("heldout"), tuned=tuned)
    assert len(half) == 100
    return [(e.text, o.got) for e in half if not (o := runner.run(e)).exact]


def test_the_tuned_half_is_understood() -> None:
    assert _wrong(tuned=True) == []


def test_the_never_tuned_half_stays_as_well_understood() -> None:
    # 91 of 100 when the tuning on the other half ended (and 91 before it): a floor.
    wrong = _wrong(tuned=False)
    assert len(wrong) <= 9, wrong


GOALS = [
    ("twins", ["pick up the second block from the left"], {("holding", "yellow block")}),
    ("twins", ["grab the third block from the right"], {("holding", "big green block")}),
    ("breakfast", ["take the lemon on the tray and put it on the counter"],
     {("on", "lemon", "counter")}),
    ("breakfast", ["get the lemon on the tray and then put it in zone 2"],
     {("in", "lemon", "zone 2")}),
    ("breakfast", ["grab whatever's next to the juice box"], {("holding", "bowl")}),
    ("breakfast", ["shove all the fruit into zone 2"],
     {("in", "apple", "zone 2"), ("in", "lemon", "zone 2")}),
    ("twins", ["what I want is the yellow block sitting on top of the big green block"],
     {("on", "yellow block", "big green block")}),
    ("kitchen", ["clear the left table off"], {("not", "on", o, "left table")
                                               for o in ("bottle", "cheezit", "pringles")}),
    ("twins", ["I want a tower: big green block first, the small green one on that, and the "
               "yellow block on top"],
     {("on", "small green block", "big green block"),
      ("on", "yellow block", "small green block")}),
    ("blocks", ["stack all four into a single tower - yellow on the bottom, then blue, then "
                "red, and green at the very top"],
     {("on", "blue block", "yellow block"), ("on", "red block", "blue block"),
      ("on", "green block", "red block")}),
    ("breakfast", ["put the mug on the counter, no wait, on the tray"], {("on", "mug", "tray")}),
    ("breakfast", ["put the mug on the tray, no rush"], {("on", "mug", "tray")}),
    ("twins", ["pick up the red block", "the one on the left", "actually, the other one"],
     {("holding", "red block 2")}),
    ("blocks", ["put the red block on the table", "no, the blue one"],
     {("on", "blue block", "table")}),
]


@pytest.mark.parametrize(("scene", "texts", "literals"), GOALS, ids=[g[1][-1] for g in GOALS])
def test_kinds_of_goal(scene: str, texts: list[str], literals: set[tuple[str, ...]]) -> None:
    assert _goal(_json(scene, *texts)) == literals


def test_a_bare_noun_phrase_after_a_goal_is_no_correction() -> None:
    # A misheard command ("pick up" lost) must not redo the last goal with another object.
    it = _interp("blocks")
    assert it.interpret("put the red block on the table").intent is not None
    out = it.interpret("the blue one")
    assert out.intent is None and out.error is not None
    assert out.error.code.value == "NOT_UNDERSTOOD"


# (scene, utterance, trigger fields, actions)
RULES = [
    ("kitchen", "hey fetch, if a snack gets put in zone 1 I want it moved to the right table",
     {"class": "zone", "where": "zone 1", "category": "snacks"},
     [["pick", "it"], ["place", "right table"]]),
    ("breakfast", "should the lemon ever get moved into zone 2, put it back on the tray",
     {"class": "zone", "where": "zone 2", "what": "lemon"},
     [["pick", "lemon"], ["place", "tray"]]),
    ("breakfast", "after the juice box has been in zone 1 for twenty seconds, put it in zone 3",
     {"class": "zone_time", "where": "zone 1", "seconds": 20, "what": "juice box"},
     [["pick", "juice box"], ["place", "zone 3"]]),
    ("breakfast", "give it 90 seconds and then pour some juice into the mug",
     {"class": "time", "after_s": 90},
     [["pick", "juice box"], ["pour", "mug"], ["place", "counter"]]),
    ("kitchen", "um, in like forty seconds, pour water into the glass",
     {"class": "time", "after_s": 40},
     [["pick", "bottle"], ["pour", "glass"], ["place", "left table"]]),
    ("kitchen", "every twenty minutes take whatever's in zone 2 and put it on the bottom shelf",
     {"class": "time", "every_s": 1200}, [["pick", "it"], ["place", "bottom shelf"]]),
    ("kitchen", "every ten minutes grab anything in zone 2 and then put it on the top shelf",
     {"class": "time", "every_s": 600}, [["pick", "it"], ["place", "top shelf"]]),
]


@pytest.mark.parametrize(("scene", "text", "trigger", "actions"), RULES,
                         ids=[r[1] for r in RULES])
def test_kinds_of_rule(scene: str, text: str, trigger: dict[str, Any],
                       actions: list[list[str]]) -> None:
    out = _json(scene, text)
    assert out["intent"] and out["intent"]["type"] == "rule_draft", out
    got = out["intent"]["trigger"]
    assert {k: got.get(k) for k in trigger} == trigger
    assert out["intent"]["actions"] == actions


def test_should_inside_a_sentence_is_no_trigger() -> None:
    assert _goal(_json("breakfast", "the bowl should be in zone 1")) == {("in", "bowl", "zone 1")}
