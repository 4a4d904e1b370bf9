"""How alike words sound: the CMU dictionary's phones and a distance that counts near sounds
as partly the same."""

from __future__ import annotations

import pytest

from marcer.speech.phonetic import dictionary, of_text, phones, similarity_cost


def test_the_dictionary_is_the_one_pocketsphinx_ships():
    assert len(dictionary()) > 100_000
    assert phones("bottle") == ("B", "AA", "T", "AH", "L")


def test_words_the_dictionary_lacks_are_said_by_espeak():
    assert "cheezit" not in dictionary()
    assert phones("cheezit")[:2] == ("CH", "IY")


def test_numbers_sound_as_their_words():
    assert phones("15") == of_text("fifteen")


@pytest.mark.parametrize(("heard", "meant"), [
    ("model", "bottle"), ("tree", "tray"), ("cheese it", "cheezit"), ("maze", "base")])
def test_a_mishearing_sounds_nearer_than_another_word(heard, meant):
    near = similarity_cost(of_text(heard), of_text(meant))
    assert near <= 0.3
    assert near < similarity_cost(of_text(heard), of_text("mustard"))


def test_the_same_sounds_cost_nothing_and_none_alike_cost_all():
    assert similarity_cost(of_text("cheese it"), of_text("cheezit")) == 0.0
    assert similarity_cost(("K",), ("IY",)) == 1.0
