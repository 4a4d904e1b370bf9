"""Near spellings of the scene's names restored, and n-best ranked by the known words."""

from __future__ import annotations

import math

import pytest

from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.speech.repair import Words, candidates
from marcer.speech.wakeword import heard_in_text
from tests.conftest import SCENES


@pytest.fixture(scope="module")
def kitchen() -> Words:
    return Words.of(SceneGraph(load_scene(SCENES / "kitchen.yaml")))


@pytest.mark.parametrize(("heard", "meant"), [
    ("when the cheese it is in zone 1", "when the cheezit is in zone 1"),
    ("put the spang in zone 1", "put the sponge in zone 1"),
    ("where is the cheez it", "where is the cheezit"),
    ("put the mustard on the top shelf", "put the mustard on the top shelf"),
    ("my grandmother knitted a scarf", "my grandmother knitted a scarf"),
])
def test_near_spellings_of_names_are_restored(kitchen, heard, meant):
    assert kitchen.snap(heard) == meant


def test_unknown_words_are_counted(kitchen):
    assert kitchen.unknown("put the cheezit in zone 1") == 0
    assert kitchen.unknown("put the flingles alone too") == 2


def test_a_close_second_in_known_words_ranks_first(kitchen):
    texts = ["move the pringles alone too", "move the pringles to zone 2"]
    ranked = candidates(texts, [-0.30, -0.36], kitchen)
    assert ranked[0] == ("move the pringles to zone 2", -0.36)
    # Far less likely by the recogniser, it stays behind.
    order = [t for t, _ in candidates(texts, [-0.1, -1.5], kitchen)]
    assert order.index(texts[0]) < order.index(texts[1])


def test_unscored_hypotheses_keep_their_order_after_scored_ones(kitchen):
    ranked = candidates(["wipe the right table", "pick up the mustard", "wave"],
                        [math.nan, -0.4, math.nan], kitchen)
    heard = ["pick up the mustard", "wipe the right table", "wave"]
    assert [t for t, _ in ranked if t in heard] == heard


@pytest.mark.parametrize(("text", "rest", "had"), [
    ("Hey, Fetch, pick up the cup.", "pick up the cup.", True),
    ("hay fetch stop", "stop", True),
    ("hello baxter wave", "wave", True),
    ("hey fetch", "", True),
    ("hey there nice to meet you", "hey there nice to meet you", False),
    ("they fetched it", "they fetched it", False),
])
def test_the_wake_word_is_read_in_a_recogniser_s_spelling(text, rest, had):
    assert heard_in_text(text, "hey fetch") == (rest, had)


def test_numbers_are_kept_when_names_are_restored(kitchen):
    # "30 seconds" once read as a near spelling of "seconds", losing the number.
    assert kitchen.snap("every 30 seconds put the spang in zone 1") == \
        "every 30 seconds put the sponge in zone 1"


@pytest.mark.parametrize(("heard", "meant"), [
    ("put the models on the top shelf", "put the bottles on the top shelf"),
    ("if the yellow model gets put in zone 1", "if the yellow bottle gets put in zone 1"),
    ("when something has been in the cash area", "when something has been in the dish area"),
    ("put the pringles on the maggum shelf", "put the pringles on the bottom shelf"),
    # Common words the grammar lacks are not taken for names.
    ("my grandmother knitted a scarf", "my grandmother knitted a scarf"),
])
def test_misheard_names_are_found_again_by_sound(kitchen, heard, meant):
    assert kitchen.respell(kitchen.snap(heard))[0] == meant


def test_a_respelling_costs_what_the_sounds_differ(kitchen):
    _, near = kitchen.respell("pick up the model")
    _, far = kitchen.respell("put the pringles on the maggum shelf")
    assert 0 < near < far
    assert kitchen.respell("pick up the bottle") == ("pick up the bottle", 0.0)


def test_first_words_run_into_the_wake_phrase_are_tried_as_a_verb(kitchen):
    assert kitchen.respell_verb("big up the pringles")[0] == "pick up the pringles"
    # Not where a verb is already, nor for a short word.
    assert kitchen.respell_verb("you stack the cup on the mug")[1] == 0.0
    assert kitchen.respell_verb("how put the cheezit on the top shelf")[1] == 0.0


def test_the_recogniser_looping_on_the_wake_phrase_is_cut(kitchen):
    assert kitchen.unlooped("put it on the top shelf hey fetch when i put") == \
        "put it on the top shelf"
    assert kitchen.unlooped("hey fetch") == "hey fetch"


def test_repairs_by_sound_rank_behind_what_was_heard_and_are_less_sure(kitchen):
    ranked = dict(candidates(["how put the model in zone 1"], [-0.3], kitchen))
    assert ranked["how put the model in zone 1"] == -0.3
    assert -0.3 > ranked["how put the bottle in zone 1"] > ranked["put the bottle in zone 1"]
    # Without repairs by sound (a weak wake), only names' spellings are restored.
    assert [t for t, _ in candidates(["how put the model in zone 1"], [-0.3], kitchen,
                                     by_sound=False)] == ["how put the model in zone 1"]


def test_a_negation_is_never_dropped(kitchen):
    texts = [t for t, _ in candidates(["don't put the mustard in zone 1"], [-0.2], kitchen)]
    assert "put the mustard in zone 1" not in texts


def test_an_on_where_only_of_fits_is_also_tried_as_of(kitchen):
    # tiny.en hears espeak's "of" as "on"; "on" after a place word stays.
    assert Words.of_for_on("make a stack on the red block and the blue block") == \
        "make a stack of the red block and the blue block"
    assert Words.of_for_on("put the cup left on the mug on the top shelf") == \
        "put the cup left of the mug on the top shelf"
    assert Words.of_for_on("put the mustard on the top shelf") == \
        "put the mustard on the top shelf"
    ranked = [t for t, _ in candidates(["put the cup left on the mug"], [-0.3], kitchen)]
    assert ranked.index("put the cup left on the mug") < \
        ranked.index("put the cup left of the mug")
