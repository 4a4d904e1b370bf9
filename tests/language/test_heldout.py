"""The parser on the frozen sets written once it stood (`heldout`, `heldout2`): their tuned
halves (even entries) are floors, their never-tuned halves say how the parser generalises,
and each kind of sentence a tuned half showed the parser failing has a test of its own."""

from __future__ import annotations

from typing import Any

import pytest

from marcer.language.corpus import CorpusRunner, heldout_half, load_corpus
from tests.language.test_unseen import _goal, _interp, _json


def _wrong(corpus: str, tuned: bool) -> list[tuple[str, Any]]:
    runner = CorpusRunner()
    half = heldout_half(load_corpus(corpus), tuned=tuned)
    assert len(half) == 100
    return [(e.text, o.got) for e in half if not (o := runner.run(e)).exact]


# (corpus, tuned half's misses, never-tuned half's misses) when the tuning ended: floors.
# heldout: 85 -> 100 tuned, 91 -> 93 never tuned; heldout2: 62 -> 92 tuned, 65 -> 68 never.
FLOORS = [("heldout", 0, 7), ("heldout2", 8, 32)]


@pytest.mark.parametrize(("corpus", "tuned_misses", "untuned_misses"), FLOORS)
def test_the_held_out_sets_stay_as_well_understood(corpus: str, tuned_misses: int,
                                                    untuned_misses: int) -> None:
    tuned = _wrong(corpus, tuned=True)
    assert len(tuned) <= tuned_misses, tuned
    untuned = _wrong(corpus, tuned=False)
    assert len(untuned) <= untuned_misses, [text for text, _ in untuned]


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
    # from heldout2's tuned half
    ("blocks", ["could you remove the blue block from on top of the red block"],
     {("not", "on", "blue block", "red block")}),
    ("blocks", ["I need the top of the yellow block clear"], {("clear", "yellow block")}),
    ("blocks", ["make a tower that goes, from top to bottom: yellow, red, blue"],
     {("on", "red block", "blue block"), ("on", "yellow block", "red block")}),
    ("twins", ["I'd like a four-block tower. red block 1 at the base, then the big green, "
               "then the small green, and the yellow one on top"],
     {("on", "big green block", "red block 1"), ("on", "small green block", "big green block"),
      ("on", "yellow block", "small green block")}),
    ("blocks", ["first put the green block on the table, next put the yellow block on top of "
                "the blue one, and finally the red block on the yellow"],
     {("on", "green block", "table"), ("on", "yellow block", "blue block"),
      ("on", "red block", "yellow block")}),
    ("blocks", ["blue block on the table first, then red on top of the green"],
     {("on", "blue block", "table"), ("on", "red block", "green block")}),
    ("kitchen", ["could you move any food you see over to the right table"],
     {("on", o, "right table") for o in ("cheezit", "pringles", "mustard")}),
    ("twins", ["the biggest block - stack the yellow one on it"],
     {("on", "yellow block", "big green block")}),
    ("kitchen", ["put the object furthest to the right in zone 2"], {("in", "glass", "zone 2")}),
    ("breakfast", ["the cup closest to the robot, put it in zone 3"], {("in", "bowl", "zone 3")}),
    # "robot" is dropped only where it addresses the robot, at a clause's start or end
    ("blocks", ["put the red block on the table robot"], {("on", "red block", "table")}),
    ("blocks", ["robot, put the red block on the table"], {("on", "red block", "table")}),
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
    # from heldout2's tuned half
    ("kitchen", "the moment the pringles hit zone 1, shift them onto the right table",
     {"class": "zone", "where": "zone 1", "what": "pringles"},
     [["pick", "pringles"], ["place", "right table"]]),
    ("kitchen", "new rule: whenever the glass turns up in zone 1, take it to the dish area",
     {"class": "zone", "where": "zone 1", "what": "glass"},
     [["pick", "glass"], ["place", "dish area"]]),
    ("kitchen", "each and every time an object appears in zone 2, put it onto the top shelf",
     {"class": "zone", "where": "zone 2", "what": None, "category": None},
     [["pick", "it"], ["place", "top shelf"]]),
    ("breakfast", "I want you to move fruit to the tray any time it shows up in zone 2",
     {"class": "zone", "where": "zone 2", "what": None, "category": "fruit"},
     [["pick", "it"], ["place", "tray"]]),
    ("breakfast", "move cups to zone 1 whenever they land in zone 3",
     {"class": "zone", "where": "zone 3", "what": None, "category": "cup"},
     [["pick", "it"], ["place", "zone 1"]]),
    ("kitchen", "once the cheezit has spent two whole minutes in zone 1, give a wave",
     {"class": "zone_time", "where": "zone 1", "seconds": 120, "what": "cheezit"}, [["wave"]]),
    ("blocks", "whenever the blue block has been sitting on the table half a minute, stack it "
     "back on top of the red block",
     {"class": "zone_time", "where": "table", "seconds": 30, "what": "blue block"},
     [["pick", "blue block"], ["place", "red block"]]),
    ("blocks", "set a timer for three minutes, and when it goes off put the blue block on the "
     "yellow block", {"class": "time", "after_s": 180},
     [["pick", "blue block"], ["place", "yellow block"]]),
    ("kitchen", "hey fetch, let's wait six minutes, then move the pringles to zone 2",
     {"class": "time", "after_s": 360}, [["pick", "pringles"], ["place", "zone 2"]]),
    ("blocks", "in exactly 1 minute, take the green block and put it on the blue one",
     {"class": "time", "after_s": 60}, [["pick", "green block"], ["place", "blue block"]]),
    ("kitchen", "do a wave after a three second pause", {"class": "time", "after_s": 3},
     [["wave"]]),
    ("blocks", "repeat this every 10 minutes: put the blue block on the table",
     {"class": "time", "every_s": 600}, [["pick", "blue block"], ["place", "table"]]),
    ("breakfast", "periodically - every 25 minutes - put the bowl in zone 2",
     {"class": "time", "every_s": 1500}, [["pick", "bowl"], ["place", "zone 2"]]),
    ("breakfast", "at 7:05 a.m. from monday to friday pour juice into the mug",
     {"class": "time", "at": "07:05", "weekdays": ["mon", "tue", "wed", "thu", "fri"]},
     [["pick", "juice box"], ["pour", "mug"], ["place", "counter"]]),
    ("breakfast", "when it's 7:50 am on weekends, put the mug on the tray",
     {"class": "time", "at": "07:50", "weekdays": ["sat", "sun"]},
     [["pick", "mug"], ["place", "tray"]]),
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


@pytest.mark.parametrize(("scene", "text", "expect"), [
    ("blocks", "back to the ready position please", {"type": "actions", "actions": [["ready"]]}),
    ("kitchen", "send the third rule to the end of the list",
     {"type": "rule_admin", "op": "move", "rule": "3", "value": "bottom"}),
])
def test_kinds_of_other_command(scene: str, text: str, expect: dict[str, Any]) -> None:
    assert _json(scene, text)["intent"] == expect


def test_sounds_perfect_approves_a_draft() -> None:
    it = _interp("breakfast")
    assert it.interpret("every morning at 7 put the bowl on the tray").intent is not None
    it.draft_pending = True
    assert it.interpret("sounds perfect").to_json()["intent"]["answer"] == "yes"


def test_should_inside_a_sentence_is_no_trigger() -> None:
    assert _goal(_json("breakfast", "the bowl should be in zone 1")) == {("in", "bowl", "zone 1")}
