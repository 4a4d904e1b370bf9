"""The scene grammar: it compiles, covers the command language, and maps names back."""

from __future__ import annotations

import pytest

from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.speech.grammar import accepts, build_jsgf, matcher, spoken, to_text
from tests.conftest import SCENES


def _graph(name: str) -> SceneGraph:
    return SceneGraph(load_scene(SCENES / f"{name}.yaml"))


@pytest.mark.parametrize("scene", ["blocks", "kitchen", "twins"])
def test_grammar_compiles_in_pocketsphinx(scene):
    from marcer.speech.asr import create

    rec = create("pocketsphinx", _graph(scene))  # adds missing words, then the grammar
    assert rec.decoder.lookup_word("unstack") is not None


@pytest.mark.parametrize("text", [
    "hey fetch put the cheezit on the top shelf",
    "when the cheezit is in zone one move it to the top shelf",
    "when the pringles has been in zone two for ten seconds put it on the bottom shelf",
    "every day at nine am put the mustard on the top shelf", "in thirty seconds wave hello",
    "every ten minutes put the sponge on the right table", "what is in zone one",
    "disable the shelf rule", "yes", "stop", "pick up the mustard",
])
def test_kitchen_sentences_are_in_the_grammar(text):
    assert accepts(matcher(build_jsgf(_graph("kitchen"))), text)


def test_partial_sentences_are_not():
    rx = matcher(build_jsgf(_graph("blocks")))
    assert not accepts(rx, "put the green block on the")
    assert not accepts(rx, "i had a lovely weekend")


def test_names_are_spoken_and_restored():
    g = _graph("kitchen")
    assert spoken("zone 1") == "zone one" and spoken("red block 12") == "red block twelve"
    assert to_text("put the glass in zone one", g) == "put the glass in zone 1"
    assert to_text("every day at nine thirty am wave", g) == "every day at 9:30 am wave"
    assert to_text("at seven pm wave", g) == "at 7 pm wave"


def test_grammar_follows_the_scene():
    g = _graph("blocks")
    assert "purple" not in build_jsgf(g)
    assert "red block one" in build_jsgf(_graph("twins"))
