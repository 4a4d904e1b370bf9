"""Referring expressions: "the red block on the left", "the one under the red block", "it".

Baxter semantics over the scene graph: colour, kind and aliases, size, category, absolute
spatial words as the person sees them, then relative ones ("left of", "on", "under").
Absolute filters apply first, then relative ones.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from marcer.errors import ErrorCode
from marcer.language.lexicon import (
    ALL_WORDS,
    ANYTHING,
    COLORS,
    DETERMINERS,
    EXTREMES,
    GENERIC_NOUNS,
    KIND_WORDS,
    RELATIONS,
    SIZE_WORDS,
)
from marcer.scene.graph import SceneGraph

NEAR_M = 0.15
# "on the far left", "in the middle", "at the back": absolute phrases, never a relation.
_ABSOLUTE = re.compile(r"\b(?:on|in|at|to) the (?:(far|very) )?(left|right|back|front|middle|top|"
                       r"bottom)(?: side)?\b")
_RELATIVE = re.compile(r"\s(?:(?:that|which|who) (?:is|are|sits|sit|stands) |that's |sitting |"
                       r"lying |standing )?(" + "|".join(sorted(RELATIONS, key=len, reverse=True))
                       + r")\s")


class ReferenceError_(ValueError):
    """A phrase that names nothing, or more than one thing where one is meant."""

    def __init__(self, code: ErrorCode, what: str, candidates: list[str] | None = None):
        self.code, self.what, self.candidates = code, what, candidates or []
        super().__init__(f"{code.value}: {what}")


@dataclass
class Context:
    """What the conversation remembers: the last object mentioned and the last choice set."""

    last: str | None = None
    last_set: list[str] = field(default_factory=list)
    last_kind: str | None = None


@dataclass
class Phrase:
    """A parsed noun phrase."""

    text: str
    quantifier: str = "the"
    """the | all | any"""
    name: str | None = None
    colors: list[str] = field(default_factory=list)
    kind: str | None = None
    size: str | None = None
    category: str | None = None
    extremes: list[str] = field(default_factory=list)
    pronoun: str | None = None
    relation: tuple[str, Phrase] | None = None
    generic: bool = False

    def describe(self) -> str:
        """The phrase's words, for messages ("purple block")."""
        return self.text


def _words_for(graph: SceneGraph) -> tuple[dict[str, str], set[str]]:
    names = {n: n for n in graph.objects()}
    for n in graph.objects():
        for a in graph.object(n).aliases:
            names[a] = n
    categories = {c for n in graph.objects() for c in graph.object(n).categories}
    return names, categories


def _singular(word: str) -> str:
    if word.endswith("ies"):
        return word[:-3] + "y"
    return word[:-1] if word.endswith("s") and not word.endswith("ss") else word


def parse_phrase(text: str, graph: SceneGraph) -> Phrase:
    """Read a noun phrase into its parts (no resolution yet)."""
    t = " " + " ".join(text.lower().split()) + " "
    phrase = Phrase(text.strip())
    m = _RELATIVE.search(t)
    if m and not _ABSOLUTE.match(t, m.start() + 1):
        head, rel, rest = t[:m.start()], RELATIONS[m.group(1)], t[m.end():]
        phrase.relation = (rel, parse_phrase(rest, graph))
        t = head + " "
    for am in _ABSOLUTE.finditer(t):
        word = am.group(2)
        phrase.extremes.append("middle" if word == "middle" else EXTREMES[word])
    t = _ABSOLUTE.sub(" ", t)
    _read_words(phrase, t.split(), graph)
    return phrase


def _read_words(phrase: Phrase, words: list[str], graph: SceneGraph) -> None:
    names, categories = _words_for(graph)
    words = [w for w in words if w not in DETERMINERS or w in ("this", "that")]
    if words and words[0] in ALL_WORDS or (len(words) > 1 and " ".join(words[:2]) == "all of"):
        phrase.quantifier = "all"
        words = [w for w in words if w not in ALL_WORDS and w != "of"]
    if _whole(phrase, words, names):
        return
    if words and words[0] == "other":
        phrase.pronoun = "other"
        words = words[1:]
    _features(phrase, words, names, categories)


def _whole(phrase: Phrase, words: list[str], names: dict[str, str]) -> bool:
    """The words as a whole: anything, a name or alias, or a pronoun."""
    joined = " ".join(words)
    if phrase.relation is None and joined in ANYTHING or (
            words and words[0] in ("anything", "something", "everything")):
        phrase.quantifier = "any" if words[0] != "everything" else "all"
        return True
    if joined in names:
        phrase.name = names[joined]
        return True
    if joined in ("it", "that", "this", "that one", "this one", "them"):
        phrase.pronoun = "it"
        return True
    return False


def _features(phrase: Phrase, words: list[str], names: dict[str, str],
              categories: set[str]) -> None:
    """Colour, size, extremes, kind, category and names, word by word."""
    for w in words:
        sw = _singular(w)
        if w in COLORS:
            phrase.colors.append(w)
        elif w in SIZE_WORDS:
            phrase.size = SIZE_WORDS[w]
        elif w in EXTREMES:
            phrase.extremes.append(EXTREMES[w])
        elif w in KIND_WORDS:
            phrase.kind = KIND_WORDS[w]
            phrase.generic = False
        elif w in GENERIC_NOUNS:
            phrase.generic = True
        elif w in categories or sw in categories:
            phrase.category = w if w in categories else sw
            if phrase.quantifier == "the":
                phrase.quantifier = "all"  # "the food", "snacks": every one of them
        elif w in names:
            phrase.name = names[w]
        elif w not in ("of", "and"):
            phrase.colors.append(w)  # an unknown word: kept so that nothing matches it


class Resolver:
    """Resolves phrases against the scene graph and the conversation context."""

    def __init__(self, graph: SceneGraph, context: Context | None = None):
        self.graph = graph
        self.context = context or Context()

    def candidates(self, phrase: Phrase, inherit_kind: str | None = None) -> list[str]:
        """Every object the phrase could mean (absolute filters, then relative ones)."""
        g = self.graph
        if phrase.name:
            return [phrase.name] if phrase.name in g.objects() else []
        if phrase.pronoun == "it":
            last = self.context.last
            return [last] if last in g.objects() else []
        # A bare "the blue one" or "red" takes the kind of the object it is contrasted with.
        kind = phrase.kind or (inherit_kind if not phrase.category else None)
        if phrase.pronoun == "other":
            pool = [n for n in self.context.last_set if n != self.context.last]
            if not pool and self.context.last in g.objects():
                lo = g.object(self.context.last)
                pool = [n for n in g.objects(kind=kind or lo.kind) if n != self.context.last]
            return pool
        if phrase.quantifier == "any" and not (phrase.colors or kind or phrase.category):
            every = g.objects()
            return self._related(every, *phrase.relation) if phrase.relation else every
        colors: list[str | None] = list(phrase.colors) or [None]
        found: list[str] = []
        for c in colors:
            if c is not None and c not in COLORS:
                return []
            found += g.objects(kind=kind, color=c, category=phrase.category)
        if phrase.size and found:
            found = [n for n in g.objects(kind=kind, category=phrase.category, size=phrase.size)
                     if n in found] if len(phrase.colors) <= 1 else found
        for ext in phrase.extremes:
            found = self._extreme(found, ext)
        if phrase.relation is not None:
            found = self._related(found, *phrase.relation)
        return found

    def _extreme(self, names: list[str], ext: str) -> list[str]:
        if len(names) <= 1:
            return names
        if ext == "middle":
            order = sorted(names, key=lambda n: self.graph.person_frame(n)[0])
            return [order[len(order) // 2]]
        pick = getattr(self.graph, ext)(names)
        return [pick] if pick else []

    def _related(self, names: list[str], relation: str, other: Phrase) -> list[str]:
        g = self.graph
        refs = self.place_or_objects(other)
        if relation == "on":
            return [n for n in names if g.support_of(n) in refs]
        if relation == "in":
            inside = {o for r in refs if r not in g.objects() for o in g.objects_in(r)}
            return [n for n in names if n in inside]
        if relation == "under":
            return [n for n in names if any(r in g.supported_by(n) for r in refs)]
        if relation == "near":
            return [n for n in names if any(self._dist(n, r) < NEAR_M for r in refs if r != n)]
        test = getattr(g, relation)
        return [n for n in names if any(r != n and test(n, r) for r in refs)]

    def _dist(self, a: str, b: str) -> float:
        if b not in self.graph.objects():
            return math.inf
        pa, pb = self.graph.object(a).position, self.graph.object(b).position
        return math.hypot(pa[0] - pb[0], pa[1] - pb[1])

    def place_or_objects(self, phrase: Phrase) -> list[str]:
        """A place named by the phrase, else the objects it means."""
        place = self.place(phrase.text)
        return [place] if place else self.candidates(phrase)

    def place(self, text: str) -> str | None:
        """The surface, board, shelf, area or zone a phrase names, or None."""
        words = text.lower().split()
        while words and words[0] in DETERMINERS:
            words = words[1:]
        t = " ".join(words)
        g = self.graph
        hit = g.resolve(t)
        if hit is not None and hit not in g.objects() and hit != "gripper":
            return hit
        tables = [r.name for r in g.regions.values() if r.kind in ("table", "tray")]
        if t in ("table", "surface") and len(tables) == 1:
            return tables[0]
        if t == "shelf" and len(g.layout.shelves) == 1:
            return next(iter(g.layout.shelves))
        return None

    def one(self, phrase: Phrase, inherit_kind: str | None = None) -> str:
        """The single object a phrase means; ReferenceError_ when none or several."""
        found = self.candidates(phrase, inherit_kind)
        if not found:
            raise ReferenceError_(ErrorCode.UNKNOWN_OBJECT, f"the {_plain(phrase)}")
        if len(found) > 1:
            raise ReferenceError_(ErrorCode.AMBIGUOUS_REFERENCE, _plain(phrase), sorted(found))
        # "The other one" next means the rest of what the words alone could have meant.
        bare = Phrase(phrase.text, colors=phrase.colors, kind=phrase.kind, size=phrase.size,
                      category=phrase.category)
        among = self.candidates(bare, inherit_kind) if not (phrase.name or phrase.pronoun) \
            else found
        self.remember(found[0], among)
        return found[0]

    def remember(self, name: str, among: list[str] | None = None) -> None:
        """Bind "it" to an object (and "the other one" to the rest of a choice)."""
        self.context.last = name
        if among and len(among) > 1:
            self.context.last_set = list(among)
        if name in self.graph.objects():
            self.context.last_kind = self.graph.object(name).kind

    def describe_choice(self, names: list[str]) -> list[str]:
        """Short descriptions that tell the candidates apart, as the person sees them."""
        g = self.graph
        if len(names) == 2:
            a, b = names
            pa, pb = g.person_frame(a), g.person_frame(b)
            if abs(pa[0] - pb[0]) > 0.04:
                return (["the one on the left", "the one on the right"] if pa[0] > pb[0]
                        else ["the one on the right", "the one on the left"])
            if abs(pa[1] - pb[1]) > 0.04:
                return (["the one at the back", "the one at the front"] if pa[1] > pb[1]
                        else ["the one at the front", "the one at the back"])
        order = sorted(names, key=lambda n: -g.person_frame(n)[0])
        pos = {n: i for i, n in enumerate(order)}
        last = len(order) - 1
        return ["the one on the left" if pos[n] == 0 else "the one on the right"
                if pos[n] == last else f"the one {_ordinal(pos[n] + 1)} from the left"
                for n in names]


def _ordinal(k: int) -> str:
    return {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth"}.get(k, f"{k}th")


def _plain(phrase: Phrase) -> str:
    words = [w for w in phrase.text.lower().split() if w not in DETERMINERS]
    return " ".join(words) or "object"
