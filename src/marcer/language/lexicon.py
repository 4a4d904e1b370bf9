"""Words: synonyms, fillers, number words, colours, kinds, sizes and spatial terms."""

from __future__ import annotations

import re

from marcer.scene.spec import NAMED_COLORS

WAKE_WORDS = ("hey fetch", "hello baxter", "hi fetch", "okay fetch", "ok fetch", "hey baxter")

# Whole phrases rewritten before parsing: the longest first.
SYNONYMS: list[tuple[str, str]] = [
    (r"\bon top of\b", "on"), (r"\bonto\b", "on"), (r"\bupon\b", "on"), (r"\bon to\b", "on"),
    (r"\binside of\b", "in"), (r"\binside\b", "in"), (r"\binto\b", "in"), (r"\bwithin\b", "in"),
    (r"\bunderneath\b", "under"), (r"\bbeneath\b", "under"), (r"\bbelow\b", "under"),
    (r"\bto the left of\b", "left of"), (r"\bto the right of\b", "right of"),
    (r"\bon the left of\b", "left of"), (r"\bon the right of\b", "right of"),
    (r"\bgrab\b", "pick up"), (r"\blift\b", "pick up"), (r"\bpick (.+?) up\b", r"pick up \1"),
    (r"\bplace\b", "put"), (r"\bset\b", "put"), (r"\blay\b", "put"), (r"\bdrop\b", "put down"),
    (r"\bcube\b", "block"), (r"\bcubes\b", "blocks"),
    (r"\bcolou?red\b", ""), (r"\bcolou?r\b", ""),
    (r"\bgrey\b", "gray"),
]

FILLERS = ("please", "could you", "can you", "would you", "will you", "i would like you to",
           "i'd like you to", "i want you to", "go ahead and", "kindly", "um", "uh", "okay",
           "ok", "alright", "now", "then", "just", "robot", "for me", "thanks", "thank you")

NUMBER_WORDS = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6,
                "seven": 7, "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12,
                "thirteen": 13, "fourteen": 14, "fifteen": 15, "sixteen": 16, "seventeen": 17,
                "eighteen": 18, "nineteen": 19, "twenty": 20, "thirty": 30, "forty": 40,
                "fifty": 50, "sixty": 60, "ninety": 90, "a": 1, "an": 1}

COLORS = frozenset(NAMED_COLORS)
KIND_WORDS: dict[str, str] = {
    "block": "block", "blocks": "block", "brick": "block", "bricks": "block",
    "box": "box", "boxes": "box", "cylinder": "cylinder", "cylinders": "cylinder",
    "can": "cylinder", "cans": "cylinder", "tube": "cylinder",
    "cup": "cup", "cups": "cup", "mug": "cup", "mugs": "cup",
    "bottle": "bottle", "bottles": "bottle", "sponge": "sponge", "sponges": "sponge",
}
GENERIC_NOUNS = frozenset({"one", "ones", "object", "objects", "thing", "things", "item",
                           "items"})
SIZE_WORDS = {"big": "big", "large": "big", "bigger": "big", "larger": "big", "biggest": "big",
              "largest": "big", "small": "small", "little": "small", "smaller": "small",
              "smallest": "small", "tiny": "small", "medium": "medium"}
# Absolute spatial words as the person sees them → the graph's extreme query.
EXTREMES = {"left": "leftmost", "leftmost": "leftmost", "right": "rightmost",
            "rightmost": "rightmost", "far": "farthest", "farthest": "farthest",
            "furthest": "farthest", "back": "farthest", "close": "closest", "closest": "closest",
            "near": "closest", "nearest": "closest", "front": "closest", "highest": "highest",
            "top": "highest", "upper": "highest", "lowest": "lowest", "bottom": "lowest",
            "lower": "lowest"}
# Relative spatial words → the graph's pairwise relation (or support relations).
RELATIONS = {"left of": "left_of", "right of": "right_of", "on": "on", "in": "in", "under": "under",
             "behind": "farther", "in front of": "closer", "above": "higher",
             "next to": "near", "beside": "near", "near": "near", "by": "near"}
DETERMINERS = frozenset({"the", "a", "an", "this", "that", "these", "those", "my", "your"})
ALL_WORDS = frozenset({"all", "every", "each", "both", "everything", "all of"})
ANYTHING = frozenset({"anything", "something", "an object", "any object", "everything",
                      "a thing", "objects", "things"})


def number(text: str) -> float | None:
    """A number written as digits or words ("ten", "twenty five", "half a", "1.5")."""
    t = text.strip().lower().replace("-", " ")
    if t in ("half a", "half an", "half"):
        return 0.5
    if re.fullmatch(r"\d+(?:\.\d+)?", t):
        return float(t)
    total = 0
    for word in t.split():
        if word == "and":
            continue
        if word not in NUMBER_WORDS:
            return None
        total += NUMBER_WORDS[word]
    return float(total) if t else None


def strip_wake_word(text: str, wake_word: str | None = None) -> tuple[str, bool]:
    """Remove a leading wake word; return the rest and whether one was there."""
    words = [wake_word.lower()] if wake_word else []
    for w in [*words, *WAKE_WORDS]:
        m = re.match(rf"^\s*{re.escape(w)}\b[\s,!.:;-]*", text, re.IGNORECASE)
        if m:
            return text[m.end():], True
    return text, False


def normalize(text: str) -> str:
    """Lower case, no punctuation, fillers dropped, synonyms applied."""
    t = text.lower().replace("’", "'")
    t = re.sub(r"(\d)\.(\d)", r"\1<dot>\2", t)
    t = re.sub(r"(\d):(\d)", r"\1<colon>\2", t)
    t = re.sub(r"\s*,\s*", " , ", t)
    t = re.sub(r"[^a-z0-9' <>,]+", " ", t).replace("<dot>", ".").replace("<colon>", ":")
    t = " " + " ".join(t.split()) + " "
    for f in sorted(FILLERS, key=len, reverse=True):
        t = t.replace(f" {f} ", " ")
    for pattern, repl in SYNONYMS:
        t = re.sub(pattern, repl, t)
    return " ".join(t.split()).replace(" ,", ",").strip(", ")
