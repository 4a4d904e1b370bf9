"""A JSGF grammar of the command language over the current scene's vocabulary.

Covers what the language layer parses (goals, primitive actions, sequences, queries, rule
phrases, approvals and rule administration) with the scene's object names, aliases, colours,
kinds, categories, surfaces and zones. The words follow the parser's own lexicon, so what can
be typed can be said: the verbs come from `language.verbs.VERBS` (by frame), the time words
from `language.timeexpr` (each time frame is kept only if timeexpr reads it), kind synonyms and
ordinals from `language.lexicon`, rule-admin verbs checked against `language.admin`. Names
are spoken with number words ("zone one") and `to_text` maps a recognised word string back
to what the parser expects ("zone 1", "at 9:30 am").
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field

from marcer.language.admin import parse_admin
from marcer.language.lexicon import (
    FILLERS,
    KIND_WORDS,
    LEAD_FILLERS,
    ORDINALS,
    SIZE_WORDS,
)
from marcer.language.timeexpr import ABOUT, parse_clock, parse_duration, scan, vocabulary
from marcer.language.verbs import DESTINATION_WORDS, PARTICLES, VERBS, Frame
from marcer.scene.graph import SceneGraph

_ONES = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
         "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
         "eighteen", "nineteen"]
_TENS = {20: "twenty", 30: "thirty", 40: "forty", 50: "fifty", 60: "sixty", 70: "seventy",
         80: "eighty", 90: "ninety"}
_WORD_VALUE = {w: i for i, w in enumerate(_ONES)} | {w: n for n, w in _TENS.items()}


def number_words(n: int) -> str:
    """0..99 as spoken words ("twenty five")."""
    if n < 20:
        return _ONES[n]
    tens, ones = divmod(n, 10)
    return _TENS[tens * 10] + (f" {_ONES[ones]}" if ones else "")


def spoken(name: str) -> str:
    """A name as it is said: lower case, digits as words, only letters and apostrophes."""
    words = []
    for w in re.split(r"[\s_\-]+", name.lower()):
        if w.isdigit() and int(w) < 100:
            words.append(number_words(int(w)))
        else:
            w = re.sub(r"[^a-z']", "", w)
            if w:
                words.append(w)
    return " ".join(words)


def _alt(items: list[str] | set[str] | tuple[str, ...]) -> str:
    uniq = sorted({i for i in items if i})
    return "(" + " | ".join(uniq) + ")" if uniq else "<VOID>"


@dataclass
class Vocabulary:
    """The scene's words: names (spoken form → scene name), colours, kinds, places."""

    objects: dict[str, str] = field(default_factory=dict)
    places: dict[str, str] = field(default_factory=dict)
    colors: set[str] = field(default_factory=set)
    nouns: set[str] = field(default_factory=set)
    categories: set[str] = field(default_factory=set)

    @classmethod
    def of(cls, graph: SceneGraph) -> Vocabulary:
        """The vocabulary of a scene graph as it is now."""
        v = cls()
        for name in graph.objects():
            o = graph.object(name)
            for n in (name, *o.aliases):
                v.objects[spoken(n)] = n
            v.colors.add(spoken(o.color))
            v.categories.update(spoken(c) for c in o.categories)
            v.nouns.update((o.kind, o.kind + ("es" if o.kind.endswith("x") else "s")))
            v.nouns.update(w for w, kind in KIND_WORDS.items() if kind == o.kind)
        for place in [*graph.surfaces(), *graph.zones]:
            v.places[spoken(place)] = place
        for s in graph.spec.surfaces:
            for a in s.aliases:
                v.places[spoken(a)] = s.name
        for z in graph.spec.zones:
            for a in z.aliases:
                v.places[spoken(a)] = z.name
        v.colors.discard("")
        return v

    def words(self) -> set[str]:
        """Every word the scene adds to the grammar."""
        out: set[str] = set()
        for phrase in [*self.objects, *self.places, *self.colors, *self.nouns, *self.categories]:
            out.update(phrase.split())
        return out


def _numbers() -> str:
    units = " | ".join(_ONES[1:10])
    teens = " | ".join(_ONES[10:20])
    tens = " | ".join(_TENS.values())
    return f"{units} | {teens} | ({tens}) [{units}] | [a | {units}] hundred"


def _phrases(items: Iterable[str]) -> str:
    """Alternatives of whole phrases, each once."""
    uniq = sorted({" ".join(i.split()) for i in items if i.strip()})
    return " | ".join(uniq) if uniq else "<VOID>"


# -- verbs ------------------------------------------------------------------------------------
def _verb_rules() -> dict[str, str]:
    """One rule of verb phrases per frame, straight from the parser's verb lexicon."""
    by_frame: dict[Frame, list[str]] = {f: [] for f in Frame}
    for verb in VERBS:
        by_frame[verb.frame].append(verb.words)
    pour = by_frame[Frame.POUR]
    return {
        "v_place": _phrases(by_frame[Frame.PLACE]),
        "v_pick": _phrases(by_frame[Frame.PICK]),
        "v_put_down": _phrases(by_frame[Frame.PUT_DOWN]),
        "v_unstack": _phrases(by_frame[Frame.UNSTACK]),
        "v_clear": _phrases(by_frame[Frame.CLEAR]),
        "v_tower": _phrases(by_frame[Frame.TOWER]),
        # The parser reads "fill" / "top up" with the vessel first, other pour verbs with
        # what is poured first.
        "v_pour": _phrases(v for v in pour if not v.startswith(("fill", "top"))),
        "v_fill": _phrases(v for v in pour if v.startswith(("fill", "top"))),
        "v_wipe": _phrases(by_frame[Frame.WIPE]),
        "gesture": _phrases(v.words for v in VERBS if v.bare and v.frame is not Frame.STOP),
        "stop": _phrases(by_frame[Frame.STOP]),
        "particle": _phrases(PARTICLES),
        "dest": _phrases([*DESTINATION_WORDS, "on top of"]),
    }


# One clause: a verb of the lexicon and its phrases. Verbs of like frames share one frame so
# the decoder holds few copies of the noun phrases (the parser sorts out what each allows).
_CLAUSE = (
    "<v_place> <np> [<particle>] (<dest> | <source>) (<target> | top) "
    "| (<v_pick> | <v_put_down> | <v_unstack>) <np> [<particle>] [(<dest> | <source>) <target>] "
    "| (<v_clear> | <v_wipe>) <target> [(with | using) <np>] "
    "| (<v_pour> | <v_fill>) [water | <np>] [(in | into) <target>] "
    "| <v_tower> [me] [a | one] [<size>] (tower | stack | pile) (of | with | from | using) "
    "<np> (and <np>)+"
)
_SEQUENCE = "then | and then | after that | and after that"


# -- time -------------------------------------------------------------------------------------
NOT_SAID = frozenset({"sec", "secs", "min", "mins", "hr", "hrs", "oclock", "mon", "tue", "tues",
                      "wed", "thu", "thur", "thurs", "fri", "sat", "sun", "o", "clock", "m", "p",
                      "zero"})
"""Time words people type but do not say ("9 a m" and "o clock" are said "am", "o'clock")."""
_TIMES_OF_DAY = ("am", "pm", "in the morning", "in the afternoon", "in the evening", "at night")
# Frames around a duration D; only those that `timeexpr` reads as the kind named are kept.
_ABOUT = "[" + " | ".join(ABOUT) + "]"
_DELAY_FRAMES = (f"(in | after) {_ABOUT} D [time | from now | (has | have) (passed | gone by | "
                 "elapsed)]", "D (from now | later)", "after a D (pause | wait | delay | break)")
_WAIT_FRAMES = (f"wait [for] {_ABOUT} D [and] [then]",
                f"give (it | me | us) [another] {_ABOUT} D [and] [then]",
                "set a timer for D [and] [then | when it (goes off | rings)]")
_PERIOD_FRAMES = ("(every | each | once every | once each) (U | other U | D)", "hourly", "daily")
_DWELL_FRAMES = ("for [more than | longer than | over | at least] D [or more | or longer]",)


def _whole(text: str, kind: str) -> bool:
    """Whether `timeexpr` reads all of the text as one time expression of that kind."""
    spans = scan(text.split())
    return len(spans) == 1 and spans[0].kind == kind and spans[0].start == 0 \
        and spans[0].end == len(text.split())


def _frames(frames: tuple[str, ...], kind: str) -> str:
    """The frames as JSGF, each checked on one reading ("five minutes") against timeexpr."""
    kept = []
    for frame in frames:
        first = re.sub(r"\[[^\]]*\]", "", frame)
        first = re.sub(r"\(([^|)]*)(?:\|[^)]*)?\)", r"\1", first)
        example = first.replace("D", "five minutes").replace("U", "minute")
        if _whole(example, kind):
            kept.append(frame.replace("D", "<dur>").replace("U", "<unit>"))
    return " | ".join(kept) if kept else "<VOID>"


def _time_rules() -> dict[str, str]:
    """Durations, delays, periods, clock times and days over `timeexpr.vocabulary()`."""
    vocab = set(vocabulary()) - NOT_SAID
    days = {w for w in vocab if _whole(f"on {w} at seven", "clock")}
    parts = {w for w in vocab if _whole(f"every {w} at seven", "clock")} - days - {"day"}
    shares = {w for w in vocab if parse_duration(f"{w} an hour") is not None}
    if "quarters" in vocab and parse_duration("three quarters of an hour") is not None:
        shares.add("three quarters")
    named = {w for w in vocab if parse_clock(w) is not None and w not in _WORD_VALUE}
    leads = [p for p in ("on", "on the", "at the") if _whole(f"{p} weekend at seven", "clock")]
    return {
        "num": _numbers(),
        "unit": _alt({w for w in vocab if parse_duration(f"two {w}") is not None}),
        "share": _alt(shares),
        "amount": "(<num> | a | an) [and a half] <unit> [and a half]",
        "dur": "[a | an] <share> [of] [a | an] <unit> | <amount>",
        "hour": " | ".join(_ONES[1:13]),
        "minutes": "oh (" + " | ".join(_ONES[1:10]) + ") | " + " | ".join(_ONES[10:20])
                   + " | (" + " | ".join(_TENS[t] for t in (20, 30, 40, 50)) + ") ["
                   + " | ".join(_ONES[1:10]) + "]",
        "time_of_day": _phrases(p for p in _TIMES_OF_DAY if parse_clock(f"seven {p}")),
        "clock": _alt(named) + " | ([a] (half | quarter) | <num> [minute | minutes]) "
                 "(past | to) <hour> [<time_of_day>] "
                 "| <hour> [<minutes> | o'clock] [<time_of_day>]",
        "day": _alt(days),
        "part": _alt(parts),
        "days": "<day> [and <day>]",
        "schedule": "daily | tonight | (this | in the) <part> | [" + " | ".join(leads)
                    + "] <days> [<part>] | (every | each) (day | <days> [<part>] | <part>)",
        "when": "[<schedule>] at <clock> [<schedule>]",
        "delay": _frames(_DELAY_FRAMES, "delay"),
        "wait": _frames(_WAIT_FRAMES, "delay"),
        "period": _frames(_PERIOD_FRAMES, "period"),
        "dwell": _frames(_DWELL_FRAMES, "duration"),
        "timed": "<delay> | <period> | <when>",
    }


# -- triggers, questions, rule administration --------------------------------------------------
_MARKERS = ("when", "whenever", "if", "as soon as", "each time", "every time", "once",
            "any time", "the moment")
_PUTS = ("put", "puts", "place", "places", "drop", "drops", "leave", "leaves", "set", "sets",
         "move", "moves", "bring", "brings")
_IS = ("is", "are", "gets", "goes", "lands", "appears", "shows up", "ends up", "has been",
       "have been", "is still", "stays", "remains", "sits", "is put", "is placed", "is left")
_ADMIN_OPS = ("enable", "turn on", "switch on", "activate", "reactivate", "resume", "unpause",
              "restart", "disable", "turn off", "switch off", "deactivate", "pause", "suspend",
              "stop", "mute", "delete", "remove", "forget", "drop", "get rid of", "erase",
              "cancel", "clear", "scrap", "discard")
_MOVE_TO = ("top", "bottom", "first", "last", "front", "end", "start", "beginning", "back")


def _trigger_rules() -> dict[str, str]:
    who = "i | someone | somebody | you | we"
    return {
        "marker": _phrases(_MARKERS),
        "is": _phrases(_IS),
        "puts": _phrases(_PUTS),
        "in": "in | on | at | into | onto | inside",
        "zone_trigger": "<marker> (<subj> <is> | there (is | are) <subj> | (" + who + ") <puts> "
                        "<subj>) <in> <place> [<dwell>]",
        "before": "(<zone_trigger> [<wait>] | <timed> | <wait>) [then]",
        # After the actions only a zone trigger: a trailing optional phrase that starts with
        # a short word ("at", "in") soaks up the noise at the end of an utterance.
        "after": "<zone_trigger>",
    }


def _admin_rules(rule_words: list[str]) -> dict[str, str]:
    ordinals = sorted(w for w in ORDINALS if w.isalpha())
    ops = [op for op in _ADMIN_OPS if parse_admin(f"{op} rule 2") is not None]
    return {
        "ordinal": _alt(ordinals),
        "rule_ref": "[the | my] (rule [number] <num> | (<ordinal> | " + _phrases(rule_words)
                    + ") rule | (all | every | each) [of] [the | my] (rule | rules))",
        "admin": "(" + _phrases(ops) + ") <rule_ref> [again | for now | as well | too] "
                 "| (turn | switch | put | set) <rule_ref> (back on | on | off) "
                 "| (move | put | place | make | shift | bump) <rule_ref> [to | at] [the] [very] "
                 "(" + _phrases(_MOVE_TO) + " | <ordinal> | position <num>) [one | place]",
        "query": "what is (on | in) <target> | where is <np> | what are you holding "
                 "| what do you see | what can you see "
                 "| (what | which) rules (are on | are there | do i have | are active) "
                 "| (list | show me) [all] [my | the] rules | what are my rules "
                 "| how many rules [do i have]",
        "answer": "yes | yes please | sure | okay | no | no thanks | reject "
                  "| use <target> instead",
    }


def build_jsgf(graph: SceneGraph, wake_word: str = "hey fetch") -> str:
    """The JSGF grammar text for this scene; its public rule is <utterance>."""
    v = Vocabulary.of(graph)
    names = sorted(v.objects)
    place_names = sorted(v.places)
    rule_words = sorted({*place_names, *names, *v.categories, "shelf", "zone", "table", "dish",
                         "cleanup", "tidy"})
    leads = [f for f in ("please", "now") if f in FILLERS or f in LEAD_FILLERS]
    rules = {
        "wake": f"{spoken(wake_word)} | hello baxter",
        "color": _alt(v.colors),
        "noun": _alt(v.nouns | {"one"}),
        "name": _alt(names),
        "category": _alt(v.categories) if v.categories else "food",
        "size": _alt({w for w in SIZE_WORDS if w in ("big", "small")}),
        "extreme": "left | right | leftmost | rightmost | closest | farthest | other "
                   "| <size>",
        "np": "[the | a] (<name> | [<extreme>] [<color>] <noun> | <color> one) "
              "| it | them",
        "subj": "<np> | anything | something | an object | <category>",
        "place": "[the] " + _alt(place_names),
        "target": "<place> | <np>",
        "source": "off | off of | from | out of | away from",
        **_verb_rules(),
        "clause": _CLAUSE,
        "sequence": _SEQUENCE,
        "actions": "<gesture> | <clause> (<sequence> <clause>)*",
        **_time_rules(),
        **_trigger_rules(),
        **_admin_rules(rule_words),
        "command": "[" + _phrases(leads) + "] (<stop> | <query> | <admin> | <answer> "
                   "| [<before>] <actions> [<after>]) [please]",
    }
    body = "\n".join(f"<{k}> = {val};" for k, val in rules.items())
    return ("#JSGF V1.0;\ngrammar marcer;\n"
            "public <utterance> = [<wake>] <command>;\n" + body + "\n")


def matcher(jsgf: str) -> re.Pattern[str]:
    """A regular expression accepting the grammar's word strings, each word followed by a space.

    The grammar is not recursive (repeats use JSGF's `*` and `+`), so it expands to one
    pattern; use `accepts`.
    """
    rules = dict(re.findall(r"^(?:public )?<(\w+)> = (.*);$", jsgf, flags=re.M))
    done: dict[str, str] = {}
    pieces = {"(": "(?:", ")": ")", "[": "(?:", "]": ")?", "|": "|", "*": "*", "+": "+"}

    def expand(name: str) -> str:
        if name not in done:
            out = []
            for tok in re.findall(r"<\w+>|[()\[\]|*+]|[a-z0-9']+", rules[name]):
                if tok.startswith("<"):
                    out.append(expand(tok[1:-1]))
                else:
                    out.append(pieces.get(tok, re.escape(tok) + " "))
            done[name] = "(?:" + "".join(out) + ")"
        return done[name]

    return re.compile(expand("utterance"))


def accepts(pattern: re.Pattern[str], words: str) -> bool:
    """Whether a word string is a whole sentence of the grammar."""
    return pattern.fullmatch(" ".join(words.split()) + " ") is not None


_CLOCK = re.compile(r"\bat (?P<h>" + "|".join(_ONES[1:13]) + r")(?: (?P<m>oh \w+|(?:"
                    + "|".join(_TENS[t] for t in (20, 30, 40, 50)) + r")(?: (?:"
                    + "|".join(_ONES[1:10]) + r"))?|" + "|".join(_ONES[10:20])
                    + r"))? (?P<suffix>am|pm|o'clock)\b")


def _clock(m: re.Match[str]) -> str:
    hour = _WORD_VALUE[m.group("h")]
    mins = m.group("m")
    if not mins:
        return f"at {hour} {m.group('suffix')}"
    words = mins.split()
    minute = _WORD_VALUE[words[-1]] if words[0] == "oh" else sum(_WORD_VALUE[w] for w in words)
    return f"at {hour}:{minute:02d} {m.group('suffix')}"


def to_text(words: str, graph: SceneGraph) -> str:
    """A recognised word string as the parser reads it: scene names and clock times restored."""
    t = " ".join(words.lower().split())
    t = _CLOCK.sub(_clock, t)
    v = Vocabulary.of(graph)
    mapping = {s: n for s, n in [*v.objects.items(), *v.places.items()] if s != n.lower()}
    for s in sorted(mapping, key=len, reverse=True):
        t = re.sub(rf"\b{re.escape(s)}\b", mapping[s], t)
    return t


def prompt_text(graph: SceneGraph, wake_word: str = "hey fetch") -> str:
    """A vocabulary prompt for open-vocabulary recognisers (Whisper's initial prompt)."""
    v = Vocabulary.of(graph)
    names = ", ".join(sorted({*v.objects.values(), *v.places.values()}))
    return (f"{wake_word.capitalize()}, stack the red block on the blue block. Put it in "
            f"zone 1. When the cup is on the table, move it to the shelf. {names}.")
