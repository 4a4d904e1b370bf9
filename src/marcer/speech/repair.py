"""Hypotheses put in the scene's words: an open-vocabulary recogniser's near spellings of the
scene's names ("cheese it", "spang") restored, words it heard as others that sound alike
found again by sound ("models" → bottles, "tree" → tray), and n-best lists ranked by how
much of each hypothesis the command language knows.

The known words are the speech grammar's (`grammar.build_jsgf`: the parser's lexicon, clause
shapes and the scene's names), so what can be typed ranks above what only sounds alike.
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field

from marcer.language.lexicon import normalize
from marcer.language.verbs import VERBS
from marcer.scene.graph import SceneGraph
from marcer.speech.grammar import Vocabulary, build_jsgf
from marcer.speech.phonetic import Phones, of_text, similarity_cost

OOV_PENALTY = 0.25
"""Log-probability per token that one unknown word costs a hypothesis in the ranking."""
UNSCORED = -1.0
"""Where hypotheses without a score (grammar decodes) rank: after Whisper's usual ones."""
MAX_EDITS_PER_LETTER = 0.34
"""A near spelling may differ from a name by this share of its letters (spang ~ sponge,
cheeseit ~ cheezit: 2 of 6 and 7)."""
MAX_SOUND_COST = 0.35
"""A run of unknown words may be taken for a scene's word that sounds this alike
(`phonetic.similarity_cost`: "models" ~ bottles 0.13, "tree" ~ tray 0.17, "river" ~ gripper
0.4)."""
SOUND_PENALTY = 0.2
"""Log-probability per token that respelling by sound costs, times the sound cost: a near
sound (cost under OOV_PENALTY / SOUND_PENALTY) beats keeping the unknown word."""
DROP_FIRST_COST = 1.0
"""The sound cost of dropping a hypothesis's first word."""
KEEP_FIRST = frozenset({"don't", "dont", "do", "never", "not", "no", "stop", "cancel"})
"""Words never respelled nor dropped first: without them a hypothesis means another thing."""
MIN_VERB_PHONES = 3
"""First words this short are not respelled as a verb."""
MAX_SPAN = 3
"""The most heard words taken together for one known word or name ("mug and shelf")."""
OF_AFTER = frozenset({"top", "stack", "tower", "pile", "column", "left", "right", "front",
                      "side", "all", "both", "each", "rest"})
"""Words after which a heard "on" is tried as "of": tiny.en hears espeak's "of" as "on" ("a
stack on the red block", "left on the big green block")."""
OF_FOR_ON_COST = 0.3
"""The sound cost of that "of" (AH V for AA N: near vowels, near consonant places)."""


@dataclass(frozen=True)
class Words:
    """What the command language knows over one scene."""

    known: frozenset[str]
    """Every word of the grammar."""
    names: dict[str, str]
    """A phrase's letters without spaces ("cheezit", "topshelf") → the phrase as spoken."""
    sounds: tuple[tuple[Phones, str], ...] = ()
    """Each of the scene's names, colours, kinds and categories with its phones: what an
    unknown word is respelled as by sound (the grammar's other words are common English,
    which an open-vocabulary recogniser rarely mishears as an unknown word)."""
    verbs: tuple[tuple[Phones, str], ...] = ()
    """The parser's verbs (their first two words) with their phones: what a command's first
    words, run into the wake phrase, are respelled as ("big up" → pick up)."""
    verb_words: frozenset[str] = frozenset()
    """The words verbs start with."""
    wake_word: str = "hey fetch"
    _heard: dict[tuple[str, bool], tuple[str, float] | None] = field(
        default_factory=dict, compare=False, repr=False)
    """Spans already looked up by sound (the same mishearing recurs across an n-best)."""
    _spelled: dict[str, str | None] = field(default_factory=dict, compare=False, repr=False)
    """Spellings already looked up among the names."""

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
        sounds = _sounds(phrases)
        verbs = {" ".join(v.words.split()[:2]) for v in VERBS}
        return cls(frozenset(known | KEEP_FIRST | {w for p in phrases for w in p.split()}), names,
                   sounds, _sounds(verbs), frozenset(v.split()[0] for v in verbs), wake_word)

    def unknown(self, text: str) -> int:
        """How many of the text's words the language does not know (numbers are known;
        contractions count as the parser reads them: "what's" → what is)."""
        return sum(1 for w in _normalized(text) if w not in self.known and not w.isdigit())

    def snap(self, text: str) -> str:
        """The text with one- and two-word near spellings of known names replaced."""
        words = text.split()
        out: list[str] = []
        i = 0
        while i < len(words):
            for n in (2, 1):
                span = words[i:i + n]
                if len(span) < n or not self.unknown(" ".join(span)):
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

    def respell(self, text: str) -> tuple[str, float]:
        """The text with runs of unknown words taken for the scene's words they sound most
        like, where that costs less than leaving them unknown; and the sound cost."""
        words = text.split()
        n = len(words)
        # best[i]: the cheapest reading of words[:i] as (penalty, sound cost, words).
        unreached: tuple[float, float, list[str]] = (math.inf, 0.0, [])
        best = [(0.0, 0.0, []), *[unreached] * n]
        for i in range(n):
            pen, cost, out = best[i]
            if pen == math.inf:
                continue
            unknown = self.unknown(words[i])
            keep = (pen + OOV_PENALTY * unknown, cost, [*out, words[i]])
            if keep[0] < best[i + 1][0]:
                best[i + 1] = keep
            for j in range(i + 1, min(n, i + MAX_SPAN) + 1):
                span = " ".join(words[i:j])
                if not self.unknown(span):
                    continue
                found = self._by_sound(span)
                if found is None:
                    continue
                target, c = found
                # Per word taken: one unknown word beside a near one stays apart ("both
                # models" → both bottles, not bottles).
                c *= j - i
                step = (pen + SOUND_PENALTY * c, cost + c, [*out, target])
                if step[0] < best[j][0]:
                    best[j] = step
        return " ".join(best[n][2]), best[n][1]

    def respell_verb(self, text: str) -> tuple[str, float]:
        """The text with its first one or two words taken for the verb they sound most like
        (the text unchanged, cost 0, when none is near)."""
        words = text.split()
        best, best_c = text, math.inf
        for n in (1, 2):
            # Not when a verb is there already ("you stack" is not destack), nor for a
            # short word ("how" is not hi).
            if len(words) <= n or words[n - 1] in self.verb_words or len(
                    of_text(" ".join(words[:n]))) < MIN_VERB_PHONES:
                continue
            found = self._by_sound(" ".join(words[:n]), verbs=True)
            if found is not None and found[1] * n < best_c and found[0] != " ".join(words[:n]):
                best, best_c = " ".join([found[0], *words[n:]]), found[1] * n
        return (best, best_c) if best_c < math.inf else (text, 0.0)

    @staticmethod
    def of_for_on(text: str) -> str:
        """The text with "of" for each "on" after a word of OF_AFTER ("on top on the" → "on
        top of the"); the same text when there is none."""
        words = text.split()
        return " ".join("of" if w == "on" and i and words[i - 1] in OF_AFTER else w
                        for i, w in enumerate(words))

    def unlooped(self, text: str) -> str:
        """The text before the wake phrase said again inside it (the recogniser looping:
        "put it on the top shelf hey fetch when i put")."""
        at = f" {text} ".find(f" {self.wake_word} ")
        return text[:at].strip() if at > 0 else text

    def _by_sound(self, span: str, verbs: bool = False) -> tuple[str, float] | None:
        """The scene's word (or verb) that sounds most like the span, within
        MAX_SOUND_COST."""
        key = (span, verbs)
        if key not in self._heard:
            self._heard[key] = _nearest_sound(of_text(span), self.verbs if verbs else
                                              self.sounds)
        return self._heard[key]

    def _nearest(self, letters: str) -> str | None:
        if letters not in self._spelled:
            self._spelled[letters] = self._nearest_spelling(letters)
        return self._spelled[letters]

    def _nearest_spelling(self, letters: str) -> str | None:
        best, best_d = None, math.inf
        for key, phrase in self.names.items():
            if abs(len(key) - len(letters)) > 2:
                continue
            d = _edits(letters, key)
            if d <= MAX_EDITS_PER_LETTER * len(key) and d < best_d:
                best, best_d = phrase, d
        return best


@functools.lru_cache(maxsize=16384)
def _normalized(text: str) -> tuple[str, ...]:
    """The words as the parser reads them (cached: every span of every hypothesis asks)."""
    return tuple(normalize(text).split())


def _sounds(phrases: set[str]) -> tuple[tuple[Phones, str], ...]:
    return tuple((ph, t) for t in sorted(phrases) for ph in [of_text(t)] if len(ph) >= 2)


def _nearest_sound(heard: Phones, targets: tuple[tuple[Phones, str], ...]
                   ) -> tuple[str, float] | None:
    """The target that sounds most like the phones, within MAX_SOUND_COST."""
    if not heard:
        return None
    best, best_c = None, MAX_SOUND_COST
    for ph, target in targets:
        if abs(len(ph) - len(heard)) > max(2, len(heard) // 3):
            continue
        c = similarity_cost(heard, ph)
        if c <= best_c and (best is None or c < best_c):
            best, best_c = target, c
    return None if best is None else (best, best_c)


def _edits(a: str, b: str) -> int:
    """Levenshtein distance between two strings."""
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i]
        for j, cb in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
        prev = cur
    return prev[-1]


def candidates(texts: list[str], scores: list[float], words: Words,
               by_sound: bool = True) -> list[tuple[str, float]]:
    """Each hypothesis and its repairs with a confidence, best ranked first: by the
    recogniser's score less OOV_PENALTY per unknown word (unscored ones at UNSCORED, in their
    order) and SOUND_PENALTY times what a repair by sound cost. The confidence is that score
    less the sound penalty. Without by_sound only near spellings of names are restored."""
    ranked: dict[str, tuple[float, float]] = {}
    for rank, (text, score) in enumerate(zip(texts, scores, strict=True)):
        base = UNSCORED - 0.01 * rank if math.isnan(score) else score
        text = words.unlooped(text)
        snapped = words.snap(text)
        tries = [(text, 0.0), (snapped, 0.0)]
        if by_sound:
            respelled, cost = words.respell(snapped)
            # The first words run into the wake phrase and are the most often misheard ("now
            # put it down" → "i'll put it down", "pick up" → "big up"): also try them as a
            # verb, and without the first word (never a negation).
            verb, verb_cost = words.respell_verb(respelled)
            first, _, rest = respelled.partition(" ")
            dropped = rest if len(rest.split()) >= 2 and first not in KEEP_FIRST else ""
            tries += [(respelled, cost), (verb, cost + verb_cost),
                      (dropped, cost + DROP_FIRST_COST)]
            of = words.of_for_on(respelled)
            if of != respelled:
                tries.append((of, cost + OF_FOR_ON_COST))
        for t, cost in tries:
            sure = score - SOUND_PENALTY * cost
            value = base - OOV_PENALTY * words.unknown(t) - SOUND_PENALTY * cost
            if t and value > ranked.get(t, (-math.inf, 0.0))[0]:
                ranked[t] = (value, sure)
    return [(t, sure) for t, (_, sure) in sorted(ranked.items(), key=lambda kv: -kv[1][0])]
