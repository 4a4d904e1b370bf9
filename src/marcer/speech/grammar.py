"""A JSGF grammar of the command language over the current scene's vocabulary.

Covers what the language layer parses (goals, primitive actions, queries, rule phrases,
approvals and rule administration) with the scene's object names, aliases, colours, kinds,
categories, surfaces and zones. Names are spoken with number words ("zone one") and
`to_text` maps a recognised word string back to what the parser expects ("zone 1",
"at 9:30 am").
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from marcer.language.lexicon import KIND_WORDS
from marcer.scene.graph import SceneGraph

_ONES = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
         "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
         "eighteen", "nineteen"]
_TENS = {20: "twenty", 30: "thirty", 40: "forty", 50: "fifty", 60: "sixty", 70: "seventy",
         80: "eighty", 90: "ninety"}
_WORD_VALUE = {w: i for i, w in enumerate(_ONES)} | {w: n for n, w in _TENS.items()}
_MORE_KIND_NOUNS = {"box": ("boxes",), "block": ("cube", "cubes"), "cylinder": ("can", "cans"),
                    "cup": ("glass",), "bottle": (), "sponge": ()}
GENERIC = ("one", "object", "thing")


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
            v.nouns.update(w for w, k in KIND_WORDS.items() if k == o.kind)
            v.nouns.update(_MORE_KIND_NOUNS.get(o.kind, ()))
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
    tens = " | ".join(_TENS[t] for t in (20, 30, 40, 50))
    return f"({units} | {teens} | ({tens}) [{units}] | sixty | ninety | a hundred)"


def build_jsgf(graph: SceneGraph, wake_word: str = "hey fetch") -> str:
    """The JSGF grammar text for this scene; its public rule is <utterance>."""
    v = Vocabulary.of(graph)
    nouns = sorted(v.nouns | set(GENERIC) | {n + "s" for n in GENERIC})
    names = sorted(v.objects)
    place_names = sorted(v.places)
    rule_names = sorted({*place_names, *names, *v.categories, "shelf", "zone", "table", "dish",
                         "cleanup", "tidy"})
    rules = {
        "wake": f"{spoken(wake_word)} | hello baxter",
        "det": "the | a | an | this | that | my",
        "quant": "all [of] the | all | every | each | both | any",
        "size": "big | small | large | little | bigger | smaller | biggest | smallest",
        "extreme": "left | right | leftmost | rightmost | closest | farthest | nearest | front "
                   "| back | top | bottom | highest | lowest | other",
        "color": _alt(v.colors),
        "noun": _alt(nouns),
        "name": _alt(names),
        "category": _alt(v.categories) if v.categories else "food",
        "head": "<name> | [<extreme>] [<size>] [<color>] <noun> | <color> <name> | <category> "
                "| [<extreme>] [<size>] <color> [one]",
        "rel": "left of | right of | next to | behind | in front of | near | beside | on | under "
               "| on top of | to the left of | to the right of",
        "np0": "[<det> | <quant>] <head> | it | them | that | that one | this one | everything "
               "| anything | something",
        "np": "<np0> [<rel> <np0>]",
        "place": "[the] " + _alt(place_names),
        "target": "<place> | <np0>",
        "prep": "on | in | onto | into | on top of | to | inside | at",
        "move": "(put | place | move | stack | set | bring | take | get) <np> [back] <prep> "
                "<target> [and <np0> <prep> <target>]",
        "pick": "(pick up | grab | lift | get | hold | fetch) <np> | pick <np> up",
        "putdown": "put down [<np>] | put <np> down | put it down",
        "unstack": "(unstack | take off | remove) <np> [(from | off) [of] <target>]",
        "clear": "clear [off] <target>",
        "tower": "(build | make | stack) [me] a (tower | stack | pile) (of | with | from) <np0> "
                 "[and | then] <np0> [[and | then] <np0> [[and | then] <np0>]]",
        "pour": "pour [some] [water] [from | out of] [<np0>] (in | into | on) <np0>",
        "wipe": "(wipe | clean) [down] <place> [with <np0>]",
        "simple": "wave [hello | hi | goodbye | at me] | say hello | go home | get ready "
                  "| go to the ready pose | go back home | reset | stop | stop moving | halt "
                  "| cancel | (open | close) (your | the) (hand | gripper)",
        "act": "<move> | <pick> | <putdown> | <unstack> | <clear> | <tower> | <pour> | <wipe> "
               "| <simple>",
        "query": "what is (on | in) <target> | where is <np> | where are <np> "
                 "| what are you holding | what is in your hand | what do you see "
                 "| what rules do i have | what are my rules | list my rules | show my rules",
        "num": _numbers(),
        "unit": "second | seconds | minute | minutes | hour | hours",
        "dur": "<num> <unit> | a (second | minute | an hour) | an hour | half a minute "
               "| half an hour",
        "hour": " | ".join(_ONES[1:13]),
        "minute": "fifteen | thirty | forty five | (oh) (five | one | two | three | four "
                  "| six | seven | eight | nine) | ten | twenty | forty | fifty",
        "clock": "<hour> [<minute>] (am | pm | o'clock) | noon | midnight",
        "when": "when | whenever | if | once | as soon as",
        "subj": "<np0> | any <noun> | an object",
        "trigger": "<when> <subj> (is | are | gets) [put] (in | on) <place> [then] "
                   "| <when> <subj> (has | have) been (in | on) <place> for [more than] <dur> "
                   "[then] | in <dur> [then] | every [<num>] <unit> [then] "
                   "| every day at <clock> [then] | at <clock> [every day] [then]",
        "rule": "<trigger> <act> | <act> (in | every) <dur> | <act> every <unit>",
        "answer": "yes | yes please | yeah | sure | okay | do it | sounds good | no | no thanks "
                  "| nope | reject | cancel that | never mind | (make it | use) <target> instead "
                  "| (no) (make it | use) <target>",
        "admin": "(disable | enable | delete | remove | turn off | turn on | pause | resume) "
                 "the " + _alt(rule_names) + " rule | (disable | enable | delete | remove) rule "
                 "<num>",
        "polite": "please | can you | could you | would you | now | okay | robot",
        "command": "[<polite>] (<act> | <query> | <rule> | <admin> | <answer>) [please | now "
                   "| for me]",
    }
    body = "\n".join(f"<{k}> = {val};" for k, val in rules.items())
    return ("#JSGF V1.0;\ngrammar marcer;\n"
            "public <utterance> = [<wake>] <command>;\n" + body + "\n")


_CLOCK = re.compile(r"\bat (?P<h>" + "|".join(_ONES[1:13]) + r")(?: (?P<m>fifteen|thirty|"
                    r"forty five|oh \w+|ten|twenty|forty|fifty))? (?P<suffix>am|pm|o'clock)\b")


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
