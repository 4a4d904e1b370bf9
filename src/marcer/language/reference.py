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
    COUNT_WORDS,
    DETERMINERS,
    EXTREMES,
    GENERIC_NOUNS,
    KIND_WORDS,
    ORDINALS,
    RELATIONS,
    SIZE_WORDS,
)
from marcer.language.spatial import PersonView
from marcer.scene.graph import SceneGraph

NEAR_M = 0.15
TIE_M = 0.02
"""Objects this close along a spatial word's axis are equally "left", "top", ..."""
_PLACE_SYNONYMS = {"upper": "top", "lower": "bottom", "higher": "top", "bench": "counter",
                   "worktop": "counter", "desk": "table", "surface": "table"}
# "on the far left", "in the middle", "at the back": absolute phrases, never a relation.
_ABSOLUTE = re.compile(r"\b(?:on|in|at|to|from) (?:the )?(?:(far|very) )?(left|right|back|front|"
                       r"middle|top|bottom)(?: hand)?(?: side| stack| end| edge)?\b(?! of\b)"
                       r"(?! (?:table|shelf|tray|counter|area|board)s?\b)")
# Superlatives measured from the robot or from another object, not from the person.
_FROM_ROBOT = re.compile(r"\b(?P<sup>nearest|closest|farthest|furthest)(?: to| from)? (?:you|the "
                         r"robot|yourself|your base|your arm|the arm)\b")
_FROM_PERSON = re.compile(r"\b(?P<sup>nearest|closest|farthest|furthest)(?: to| from)? (?:me|us|"
                          r"the person|the user)\b")
_NEAREST_TO = re.compile(r"\s(?:that is |which is |that's )?(?P<sup>nearest|closest|next|right "
                         r"next|farthest|furthest)(?: to| from)\s(?P<rest>.+)$")
_RELATIVE = re.compile(r"\s(?:(?:that|which|who) (?:is |are )?(?:sitting |lying |standing |"
                       r"resting |sits |sit |stands |rests )?|that's |sitting |lying |standing |"
                       r"resting )?(" + "|".join(sorted(RELATIONS, key=len, reverse=True))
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
    count: int | None = None
    """A number said with the phrase ("the two red blocks", "all three")."""
    ordinal: int | None = None
    """ "the second block" (from the left), "the third one"."""

    def describe(self) -> str:
        """The phrase's words, for messages ("purple block")."""
        return self.text


def _words_for(graph: SceneGraph) -> tuple[dict[str, str], set[str]]:
    names = {n: n for n in graph.objects()}
    for n in graph.objects():
        for a in graph.object(n).aliases:
            names[a] = n
    for word, n in list(names.items()):
        names.setdefault(word.replace(" ", ""), n)  # "cheez it" → cheezit
        if word.endswith("s"):
            names.setdefault(word[:-1], n)  # "the pringle"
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
    for rx, robot in ((_FROM_ROBOT, True), (_FROM_PERSON, False)):
        fm = rx.search(t)
        if fm is not None:
            far = fm.group("sup") in ("farthest", "furthest")
            phrase.extremes.append(("robot_" if robot else "") + ("farthest" if far
                                                                  else "closest"))
            t = t[:fm.start()] + " " + t[fm.end():]
    nm = _NEAREST_TO.search(t)
    if nm is not None and not _ABSOLUTE.match(t, nm.start() + 1):
        sup = nm.group("sup")
        rel = "near" if sup.endswith("next") else "farthest_from" if sup in (
            "farthest", "furthest") else "nearest_to"
        phrase.relation = (rel, parse_phrase(nm.group("rest"), graph))
        t = t[:nm.start()] + " "
    m = _RELATIVE.search(t) if phrase.relation is None else None
    if m and not _ABSOLUTE.match(t, m.start() + 1):
        head, rel, rest = t[:m.start()], RELATIONS[m.group(1)], t[m.end():]
        phrase.relation = (rel, parse_phrase(rest, graph))
        t = head + " "
    for am in _ABSOLUTE.finditer(t):
        word = am.group(2)
        phrase.extremes.append("middle" if word == "middle" else EXTREMES[word])
    t = re.sub(r"\bon top\b", " top ", t)
    t = _ABSOLUTE.sub(" ", t)
    _read_words(phrase, t.split(), graph)
    return phrase


def _read_words(phrase: Phrase, words: list[str], graph: SceneGraph) -> None:
    names, categories = _words_for(graph)
    words = [w for w in words if w not in DETERMINERS or w in ("this", "that")]
    words = [w for w in words if w not in ("of", "'s", "sitting", "standing", "lying", "there",
                                           "here", "over", "which", "one's", "is", "are",
                                           "that's", "resting", "currently", "now")
             or len(words) == 1]
    if words[-1:] == ["that"] and len(words) > 1:
        words = words[:-1]
    if words and words[0] in ALL_WORDS or (len(words) > 1 and " ".join(words[:2]) == "all of"):
        phrase.quantifier = "all"
        if words[0] == "both":
            phrase.count = 2
        words = [w for w in words if w not in ALL_WORDS and w != "of"]
    if words and words[0] in COUNT_WORDS and len(words) > 1:
        phrase.count = COUNT_WORDS[words[0]]
        phrase.quantifier = "all"
        words = words[1:]
    if words and words[0] in ORDINALS and len(words) > 1 or (
            len(words) == 1 and words[0] in ORDINALS):
        phrase.ordinal = ORDINALS[words[0]]
        words = words[1:] or ["one"]
        if words[-2:] in (["from", "left"], ["from", "right"]):
            words = words[:-2]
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
        elif w in categories or sw in categories or f"{w}s" in categories:
            phrase.category = w if w in categories else sw if sw in categories else f"{w}s"
            if phrase.quantifier == "the":
                phrase.quantifier = "all"  # "the food", "snacks": every one of them
        elif w in names:
            phrase.name = names[w]
        elif w == "top":
            phrase.extremes.append("highest")
        elif w not in ("of", "and", "from"):
            phrase.colors.append(w)  # an unknown word: kept so that nothing matches it


class Resolver:
    """Resolves phrases against the scene graph and the conversation context."""

    def __init__(self, graph: SceneGraph, context: Context | None = None):
        self.graph = graph
        self.context = context or Context()
        self.view = PersonView(graph)

    def candidates(self, phrase: Phrase, inherit_kind: str | None = None) -> list[str]:
        """Every object the phrase could mean (absolute filters, then relative ones)."""
        found = self._candidates(phrase, inherit_kind)
        if not found and inherit_kind and not phrase.kind:
            found = self._candidates(phrase, None)  # "the orange one" need not be a block
        if phrase.ordinal and len(found) >= phrase.ordinal:
            order = sorted(found, key=lambda n: -self.view.frame(n)[0])
            if " right" in f" {phrase.text}":
                order.reverse()
            found = [order[phrase.ordinal - 1]]
        return found

    def _candidates(self, phrase: Phrase, inherit_kind: str | None) -> list[str]:
        g = self.graph
        if phrase.name:
            named = [phrase.name] if phrase.name in g.objects() else []
            return self._related(named, *phrase.relation) if phrase.relation and named else named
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
        if phrase.relation is not None:
            found = self._related(found, *phrase.relation)
        for ext in phrase.extremes:
            if phrase.ordinal and ext in ("leftmost", "rightmost"):
                continue  # "the second block from the left": the ordinal counts from there
            found = self._extreme(found, ext)
        return found

    def _extreme(self, names: list[str], ext: str) -> list[str]:
        if len(names) <= 1:
            return names
        if ext.startswith("robot_"):
            order = sorted(names, key=lambda n: math.hypot(*self.graph.object(n).position[:2]))
            return [order[0] if ext == "robot_closest" else order[-1]]
        if ext == "middle":
            order = sorted(names, key=lambda n: self.view.frame(n)[0])
            return [order[len(order) // 2]]
        pick = self.view.extreme(ext, names)
        if pick is None:
            return []
        if ext in ("highest", "lowest"):
            key = self.graph.object(pick).position[2]
            return [n for n in names if abs(self.graph.object(n).position[2] - key) < TIE_M]
        if ext not in ("leftmost", "rightmost"):
            return [pick]
        axis = 0
        key = self.view.frame(pick)[axis]
        # Two stacks side by side: "the left stack" keeps both blocks of the left one.
        return [n for n in names if abs(self.view.frame(n)[axis] - key) < TIE_M]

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
        if relation in ("nearest_to", "farthest_from"):
            pool = [n for n in names if n not in refs]
            if not pool or not refs:
                return []
            order = sorted(pool, key=lambda n: min(self._dist(n, r) for r in refs))
            return [order[0] if relation == "nearest_to" else order[-1]]
        return [n for n in names if any(r != n and self.view.holds(relation, n, r) for r in refs)]

    def _dist(self, a: str, b: str) -> float:
        if b not in self.graph.objects():
            return math.inf
        pa, pb = self.graph.object(a).position, self.graph.object(b).position
        return math.hypot(pa[0] - pb[0], pa[1] - pb[1])

    def place_or_objects(self, phrase: Phrase) -> list[str]:
        """A place named by the phrase, else the objects it means."""
        place = self.place(phrase.text)
        return [place] if place else self.candidates(phrase)

    def places(self, text: str) -> list[str]:
        """Every place a phrase could name: one for "the top shelf", two for "the table"
        when there is a left and a right one, none for an object."""
        exact = self.place(text)
        g = self.graph
        words = [_PLACE_SYNONYMS.get(w, w) for w in text.lower().split()
                 if w not in DETERMINERS and w not in ("hand", "side", "one", "of", "on", "the")]
        if exact is not None:
            if exact in g.layout.shelves and set(words) == {"shelf"}:
                return sorted(b for b in g.regions if b.endswith("shelf") and b != exact)
            return [exact]
        if not words or any(w in COLORS or w in KIND_WORDS for w in words) and \
                not any(w in ("table", "shelf", "zone", "tray", "area", "counter") for w in words):
            return []
        names = [*g.regions, *g.zones]
        hits = sorted(n for n in names if set(words) <= set(n.split()))
        if not hits and set(words) == {"table"}:
            hits = sorted(r.name for r in g.regions.values() if r.kind == "table")
        if not hits and set(words) <= {"zone"}:
            hits = sorted(g.zones)
        return hits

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
        tables = [r.name for r in g.regions.values() if r.kind == "table"]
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
        if len(names) == 2:
            a, b = names
            pa, pb = self.view.frame(a), self.view.frame(b)
            if abs(pa[0] - pb[0]) > 0.04:
                return (["the one on the left", "the one on the right"] if pa[0] > pb[0]
                        else ["the one on the right", "the one on the left"])
            if abs(pa[1] - pb[1]) > 0.04:
                return (["the one at the back", "the one at the front"] if pa[1] > pb[1]
                        else ["the one at the front", "the one at the back"])
        order = sorted(names, key=lambda n: -self.view.frame(n)[0])
        pos = {n: i for i, n in enumerate(order)}
        last = len(order) - 1
        return ["the one on the left" if pos[n] == 0 else "the one on the right"
                if pos[n] == last else f"the one {_ordinal(pos[n] + 1)} from the left"
                for n in names]


def _ordinal(k: int) -> str:
    return {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth"}.get(k, f"{k}th")


def _plain(phrase: Phrase) -> str:
    """The phrase as a reply quotes it: without its leading determiners, otherwise as said
    ("block that is on the blue block", not "block is on blue block")."""
    words = phrase.text.lower().split()
    while words and words[0] in DETERMINERS:
        words = words[1:]
    return " ".join(words) or "object"
