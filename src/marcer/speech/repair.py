"""Hypotheses put in the scene's words: an open-vocabulary recogniser's near spellings of the
scene's names ("cheese it", "spang") restored, and n-best lists ranked by how much of each
hypothesis the command language knows.

The known words are the speech grammar's (`grammar.build_jsgf`: the parser's lexicon, clause
shapes and the scene's names), so what can be typed ranks above what only sounds alike.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from marcer.scene.graph import SceneGraph
from marcer.speech.grammar import Vocabulary, build_jsgf

OOV_PENALTY = 0.25
"""Log-probability per token that one unknown word costs a hypothesis in the ranking."""
UNSCORED = -1.0
"""Where hypotheses without a score (grammar decodes) rank: after Whisper's usual ones."""
MAX_EDITS_PER_LETTER = 0.34
"""A near spelling may differ from a name by this share of its letters (spang ~ sponge,
cheeseit ~ cheezit: 2 of 6 and 7)."""


@dataclass(frozen=True)
class Words:
    """What the command language knows over one scene."""

    known: frozenset[str]
    """Every word of the grammar."""
    names: dict[str, str]
    """A phrase's letters without spaces ("cheezit", "topshelf") → the phrase as spoken."""

    @classmethod
    def of(cls, graph: SceneGraph, wake_word: str = "hey fetch") -> Words:
        """The known words and name spellings of a scene."""
        jsgf = build_jsgf(graph, wake_word)
        body = jsgf.split(";", 2)[2]
        known = set(re.findall(r"(?<![<#])\b[a-z][a-z']*\b(?![>])", body))
        v = Vocabulary.of(graph)
        phrases = {*v.objects, *v.places, *v.colors, *v.categories, *v.nouns}
        names = {p.replace(" ", ""): p for p in phrases if len(p.replace(" ", "")) >= 4}
        names |= {w: w for w in known if len(w) >= 6}  # "un stack" → unstack
        return cls(frozenset(known | {w for p in phrases for w in p.split()}), names)

    def unknown(self, text: str) -> int:
        """How many of the text's words the language does not know (numbers are known)."""
        return sum(1 for w in text.split() if w not in self.known and not w.isdigit())

    def snap(self, text: str) -> str:
        """The text with one- and two-word near spellings of known names replaced."""
        words = text.split()
        out: list[str] = []
        i = 0
        while i < len(words):
            for n in (2, 1):
                span = words[i:i + n]
                if len(span) < n or all(w in self.known for w in span):
                    continue
                name = self._nearest("".join(span))
                if name is not None:
                    out.append(name)
                    i += n
                    break
            else:
                out.append(words[i])
                i += 1
        return " ".join(out)

    def _nearest(self, letters: str) -> str | None:
        best, best_d = None, math.inf
        for key, phrase in self.names.items():
            if abs(len(key) - len(letters)) > 2:
                continue
            d = _edits(letters, key)
            if d <= MAX_EDITS_PER_LETTER * len(key) and d < best_d:
                best, best_d = phrase, d
        return best


def _edits(a: str, b: str) -> int:
    """Levenshtein distance between two strings."""
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i]
        for j, cb in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
        prev = cur
    return prev[-1]


def candidates(texts: list[str], scores: list[float], words: Words) -> list[tuple[str, float]]:
    """Each hypothesis and its repaired spelling with the recogniser's score, best ranked
    first: by that score less OOV_PENALTY per unknown word (unscored ones at UNSCORED, in
    their order)."""
    ranked: dict[str, tuple[float, float]] = {}
    for rank, (text, score) in enumerate(zip(texts, scores, strict=True)):
        base = UNSCORED - 0.01 * rank if math.isnan(score) else score
        for t in (text, words.snap(text)):
            value = base - OOV_PENALTY * words.unknown(t)
            if t and value > ranked.get(t, (-math.inf, 0.0))[0]:
                ranked[t] = (value, score)
    return [(t, score) for t, (_, score) in sorted(ranked.items(), key=lambda kv: -kv[1][0])]
