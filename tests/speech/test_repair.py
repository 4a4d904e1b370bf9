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
    assert candidates(texts, [-0.1, -1.5], kitchen)[0][0] == texts[0]


def test_unscored_hypotheses_keep_their_order_after_scored_ones(kitchen):
    ranked = candidates(["wipe the right table", "pick up the mustard", "wave"],
                        [math.nan, -0.4, math.nan], kitchen)
    assert [t for t, _ in ranked] == ["pick up the mustard", "wipe the right table", "wave"]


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
