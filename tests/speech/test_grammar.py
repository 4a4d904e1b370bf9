"""The scene grammar: it compiles, covers the command language, and maps names back."""

from __future__ import annotations

import re
from functools import cache

import pytest

from marcer.language.timeexpr import vocabulary
from marcer.language.verbs import VERBS
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.speech.grammar import NOT_SAID, accepts, build_jsgf, matcher, spoken, to_text
from tests.conftest import SCENES


def _graph(name: str) -> SceneGraph:
    return SceneGraph(load_scene(SCENES / f"{name}.yaml"))


def _rules(jsgf: str) -> dict[str, str]:
    return dict(re.findall(r"^(?:public )?<(\w+)> = (.*);$", jsgf, flags=re.M))


def _fsg(jsgf: str):
    """pocketsphinx's own finite-state compilation of the grammar (its `accept` is the test)."""
    from pocketsphinx import Config, Decoder

    return Decoder(Config(loglevel="FATAL", lm=None)).parse_jsgf(jsgf)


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


def test_every_verb_of_the_lexicon_is_an_alternative_of_a_verb_rule():
    rules = _rules(build_jsgf(_graph("kitchen")))
    said = {alt.strip() for name, body in rules.items()
            if name.startswith("v_") or name in ("gesture", "stop") for alt in body.split("|")}
    missing = [v.words for v in VERBS if v.words not in said]
    assert not missing


def test_every_spoken_time_word_is_in_the_grammar():
    words = set(re.findall(r"[a-z']+", " ".join(_rules(build_jsgf(_graph("blocks"))).values())))
    assert not [w for w in vocabulary() if w not in NOT_SAID and w not in words]


KITCHEN_TYPED = [
    "in a quarter of an hour wipe the left table", "switch off the first rule",
    "if the cheezit is in zone 1 for thirty seconds put it on the top shelf",
    "every weekday at half past seven put the mustard on the top shelf",
    "in two and a half minutes put the glass on the left table",
    "at a quarter to eight wave hello", "every other hour wipe the right table",
    "whenever there is something in zone 1 put it on the top shelf",
    "as soon as the mustard is on the left table move it to zone 2",
    "each time the glass is in zone 1 for a minute put it on the right table",
    "every time the pringles are in zone 2 put them on the bottom shelf",
    "once the sponge is in zone 1 wipe the left table with the sponge",
    "if i put the glass in zone 2 wait ten seconds and then put it on the left table",
    "put the cheezit on the top shelf whenever the cheezit is in zone 1",
    "grab the sponge and then wipe the right table",
    "pick up the mustard and after that put it on the bottom shelf",
    "remove every rule", "put rule 2 first", "which rules are on", "turn rule 3 back on",
    "fill the glass", "pour the bottle into the glass", "take the cheezit off the left table",
]
BLOCKS_TYPED = [
    "grab the red block",
    "stack the red block on the blue one then put the green one on top",
    "build a tower of the red block and the blue block and the green block",
    "clear the table", "lift the yellow block off the red block", "hand me the green block",
]


@cache
def _compiled(scene: str):
    jsgf = build_jsgf(_graph(scene))
    return _fsg(jsgf), matcher(jsgf)


@pytest.mark.parametrize(("scene", "typed"), [("kitchen", t) for t in KITCHEN_TYPED]
                         + [("blocks", t) for t in BLOCKS_TYPED])
def test_typed_sentences_of_the_new_styles_can_be_said(scene, typed):
    fsg, rx = _compiled(scene)
    said = spoken(typed)  # "zone 1" is said "zone one"
    assert fsg.accept(said), said  # pocketsphinx's own reading of the grammar
    assert accepts(rx, said), said  # the matcher the recogniser filters hypotheses with


def test_pocketsphinx_rejects_what_the_grammar_does_not_say():
    fsg, _ = _compiled("blocks")
    assert not fsg.accept("put the green block on the")
    assert not fsg.accept("every weekday at half past")
    assert not fsg.accept("switch off the first")
