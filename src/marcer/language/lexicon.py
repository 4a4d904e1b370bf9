"""Words: synonyms, fillers, number words, colours, kinds, sizes and spatial terms."""

from __future__ import annotations

import re
from typing import Any

from marcer.scene.spec import NAMED_COLORS

WAKE_WORDS = ("hey fetch", "hello baxter", "hi fetch", "okay fetch", "ok fetch", "hey baxter")

NUMBER_WORDS = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6,
                "seven": 7, "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12,
                "thirteen": 13, "fourteen": 14, "fifteen": 15, "sixteen": 16, "seventeen": 17,
                "eighteen": 18, "nineteen": 19, "twenty": 20, "thirty": 30, "forty": 40,
                "fifty": 50, "sixty": 60, "ninety": 90, "a": 1, "an": 1}

# Whole phrases rewritten before parsing: the longest first.
SYNONYMS: list[tuple[str, Any]] = [
    (r"\b(?:from|off) (?:on )?top of\b", "from"), (r"\bfrom on\b", "from"),
    (r"\bon top of\b", "on"), (r"\bonto\b", "on"), (r"\bupon\b", "on"), (r"\bon to\b", "on"),
    (r"\binside of\b", "in"), (r"\binside\b", "in"), (r"\binto\b", "in"), (r"\bwithin\b", "in"),
    (r"\bunderneath\b", "under"), (r"\bbeneath\b", "under"), (r"\bbelow\b", "under"),
    (r"\bto the left of\b", "left of"), (r"\bto the right of\b", "right of"),
    (r"\bon the left of\b", "left of"), (r"\bon the right of\b", "right of"),
    (r"\bpick (.+?) up\b", r"pick up \1"),
    (r"\bcolou?red\b", ""), (r"\bcolou?r\b", ""),
    (r"\bgrey\b", "gray"),
    (r"\b(?:furthest|farthest|most) (?:to the |on the )?(left|right)\b", r"\1most"),
    (r"\beach and every\b", "every"),
    (r"\b(?:whole|full|entire|solid) (?=(?:seconds?|minutes?|hours?|days?)\b)", ""),
    (r"\b(?:from )?monday (?:to|through|thru|till|until) friday\b", "on weekdays"),
    (r"\b(?:from )?saturday (?:to|through|and) sunday\b", "on weekends"),
    # "when it is 7:50 am": a time of day, not a zone trigger
    (r"\bwhen it is (?=\d|noon\b|midnight\b)", "at "),
    # "any food you see": the robot's seeing adds nothing to which objects are meant
    (r"(?<!\bdo )(?<!\bcan )\b(?:that |which )?you (?:can )?(?:see|find|spot)\b"
     r"(?= (?:on|in|to|over|onto|and)\b|,)", ""),
    # "grab whatever is next to the box", "take whatever's in zone 2": any object there
    (r"\bwhatever (?:is|happens to be|there is|you find|you see)\b", "anything"),
    (r"\bwhatever\b(?= (?:on|in|next to|beside|near|by|under|left of|right of)\b)",
     "anything"),
    (r"\b(zone|rule|block|number|position) (one|two|three|four|five|six|seven|eight|nine|ten)\b",
     lambda m: f"{m.group(1)} {NUMBER_WORDS[m.group(2)]}"),
    (r"\b(?:zone|rule) number (\d)", lambda m: m.group(0).replace(" number", "")),
]

# Politeness and hedges, dropped wherever they stand.
FILLERS = ("please", "kindly", "um", "uh", "er", "erm", "hmm", "okay", "ok", "alright",
           "all right", "right now", "just", "for me", "thanks", "thank you", "cheers",
           "if you could", "if you can", "if possible", "if you would", "quickly", "carefully",
           "gently", "real quick", "when you get a chance", "right away", "straight away",
           "at once", "actually", "yo", "oh", "for us", "no rush", "no hurry", "take your time",
           "whenever you can", "periodically", "regularly")
# Requests wrapped around a command, dropped where a clause starts ("could you", "i want you
# to"): elsewhere the same words mean something ("what can you see").
LEAD_FILLERS = ("could you", "can you", "would you", "will you", "would you mind",
                "do you mind", "you can", "you could", "i would like you to", "i want you to",
                "i need you to", "i would love it if you could", "i would love you to",
                "go ahead and", "be a dear and", "so", "well", "hey", "also", "try to",
                "i would like it if you could", "i would appreciate it if you could",
                "do me a favour and", "do me a favor and", "make sure to", "remember to",
                "i am asking you to", "your task is to", "the task is to", "now", "robot",
                "let us", "new rule", "a new rule", "here is a rule for you", "here is a rule",
                "here is a new rule", "make a rule", "create a rule", "set up a rule",
                "repeat this", "do this")

COLORS = frozenset(NAMED_COLORS)
KIND_WORDS: dict[str, str] = {
    "block": "block", "blocks": "block", "brick": "block", "bricks": "block",
    "box": "box", "boxes": "box", "cylinder": "cylinder", "cylinders": "cylinder",
    "can": "cylinder", "cans": "cylinder", "tube": "cylinder",
    "cup": "cup", "cups": "cup", "mug": "cup", "mugs": "cup",
    "bottle": "bottle", "bottles": "bottle", "sponge": "sponge", "sponges": "sponge",
    "cube": "block", "cubes": "block", "glasses": "cup", "tin": "cylinder", "tins": "cylinder",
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
COUNT_WORDS = {"two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "2": 2, "3": 3, "4": 4,
               "5": 5, "6": 6}
ORDINALS = {"first": 1, "second": 2, "third": 3, "fourth": 4, "fifth": 5, "sixth": 6,
            "1st": 1, "2nd": 2, "3rd": 3, "4th": 4, "5th": 5}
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


# Contractions people type and speech recognisers write, expanded before anything else.
CONTRACTIONS: dict[str, str] = {
    "i'd": "i would", "i'm": "i am", "i've": "i have", "i'll": "i will", "we'd": "we would",
    "there's": "there is", "there're": "there are", "it's": "it is", "what's": "what is",
    "where's": "where is", "that's": "that is", "who's": "who is", "here's": "here is",
    "don't": "do not", "doesn't": "does not", "can't": "cannot", "won't": "will not",
    "isn't": "is not", "aren't": "are not", "hasn't": "has not", "haven't": "have not",
    "you're": "you are", "they're": "they are", "it'll": "it will", "we're": "we are",
    "you've": "you have", "whats": "what is", "wheres": "where is",
    "theres": "there is", "thats": "that is", "dont": "do not", "id": "i would",
    "im": "i am", "ive": "i have", "it'd": "it would", "that'd": "that would",
    "you'd": "you would", "let's": "let us", "nothing's": "nothing is",
    "something's": "something is", "anything's": "anything is", "everything's": "everything is",
    "whatever's": "whatever is", "how's": "how is", "one's": "one is",
}


# "... can you put it on the shelf": a request wrapped round a verb in mid-sentence.
_REQUEST = re.compile(r" (?:could you|can you|would you|will you|i want you to|i would like you "
                      r"to|i need you to|i would like you to go and) (?=\w)")


def normalize(text: str) -> str:
    """Lower case, no punctuation, contractions expanded, fillers dropped, synonyms applied.

    Sentence breaks (". ", ";", "!") become commas: they separate clauses.
    """
    t = re.sub(r"\s[-–—]+\s", " , ", f" {text.lower()} ")  # a spaced dash sets off a clause
    t = t.replace("’", "'").replace("-", " ")
    t = re.sub(r"\b([ap])\.\s?m\.?(?=[\s,]|$)", r"\1m", t)  # "7:05 a.m." is no sentence end
    t = re.sub(r"[a-z']+", lambda m: CONTRACTIONS.get(m.group(0), m.group(0)), t)
    t = re.sub(r"(\d)\.(\d)", r"\1<dot>\2", t)
    t = re.sub(r"(\d):(\d)", r"\1<colon>\2", t)
    t = re.sub(r"[.;:!?]+(\s|$)", r" , ", t)
    t = re.sub(r"\s*,\s*", " , ", t)
    t = re.sub(r"[^a-z0-9' <>,]+", " ", t).replace("<dot>", ".").replace("<colon>", ":")
    t = re.sub(r"(?<=[a-z])'s\b", " 's", t)  # possessive kept apart from the noun
    t = re.sub(r"(?<=s)'(?=\s|$)", "", t)  # "two minutes' time"
    t = " " + " ".join(t.split()) + " "
    for f in sorted(FILLERS, key=len, reverse=True):
        t = t.replace(f" {f} ", " ")
    # The robot addressed at a clause's end ("... on the table, robot"), not "the robot".
    t = re.sub(r"(?<! the)(?<! a) robot(?= , | $)", "", t)
    leads = "|".join(re.escape(f) for f in sorted(LEAD_FILLERS, key=len, reverse=True))
    lead = re.compile(rf"(^ | , | and | then )(?:{leads}) ")
    while (m := lead.search(t)) is not None:
        t = t[:m.start()] + m.group(1) + t[m.end():]
    t = _REQUEST.sub(" ", t)
    for pattern, repl in SYNONYMS:
        t = re.sub(pattern, repl, t)
    t = " ".join(t.split()).replace(" ,", ",").strip(", ")
    return re.sub(r"(?:, )+", ", ", re.sub(r",(?:\s*,)+", ",", t))
