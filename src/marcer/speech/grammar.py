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

from marcer.scene.graph import SceneGraph

_ONES = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
         "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
         "eighteen", "nineteen"]
_TENS = {20: "twenty", 30: "thirty", 40: "forty", 50: "fifty", 60: "sixty", 70: "seventy",
         80: "eighty", 90: "ninety"}
_WORD_VALUE = {w: i for i, w in enumerate(_ONES)} | {w: n for n, w in _TENS.items()}
_MORE_KIND_NOUNS = {"block": ("cube",), "cylinder": ("can",)}
GENERIC = ("one",)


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
    nouns = sorted(v.nouns | set(GENERIC))
    names = sorted(v.objects)
    place_names = sorted(v.places)
    rule_names = sorted({*place_names, *names, *v.categories, "shelf", "zone", "table", "dish",
                         "cleanup", "tidy"})
    rules = {
        "wake": f"{spoken(wake_word)} | hello baxter",
        "color": _alt(v.colors),
        "noun": _alt(nouns),
        "name": _alt(names),
        "category": _alt(v.categories) if v.categories else "food",
        "np": "[the | a] (<name> | [<extreme>] [<color>] <noun> | <color> one) | it",
        "subj": "<np> | anything | something | <category>",
        "extreme": "left | right | leftmost | rightmost | closest | farthest | big | small "
                   "| other",
        "place": "[the] " + _alt(place_names),
        "target": "<place> | <np>",
        "act": "(put | move | stack | place | bring) <np> (on | in | into | onto | to) <target> "
               "| (pick up | grab) <np> | put down <np> | put <np> down | unstack <np> "
               "| clear <target> "
               "| (build | make) a tower (of | with) <np> [and] <np> [and <np> [and <np>]] "
               "| pour <np> (in | into) <np> | pour water (in | into) <np> "
               "| (wipe | clean) <place> [with <np>] "
               "| wave [hello] | say hello | go home | get ready | stop | cancel "
               "| (open | close) your (hand | gripper)",
        "query": "what is (on | in) <target> | where is <np> | what are you holding "
                 "| what do you see | what rules do i have | list my rules",
        "num": _numbers(),
        "dur": "<num> (second | seconds | minute | minutes | hour | hours) | a minute | an hour",
        "clock": "(" + " | ".join(_ONES[1:13]) + ") [fifteen | thirty | forty five] "
                 "(am | pm | o'clock) | noon",
        "trigger": "(when | whenever | if) <subj> (is | are) (in | on) <place> [then] "
                   "| (when | if) <subj> (has | have) been (in | on) <place> for <dur> [then] "
                   "| in <dur> [then] | every [<num>] (second | seconds | minute | minutes "
                   "| hour | hours) [then] | every day at <clock> [then] | at <clock> [then]",
        "answer": "yes | yes please | sure | okay | no | no thanks | reject "
                  "| use <target> instead",
        "admin": "(disable | enable | delete | remove) the " + _alt(rule_names) + " rule "
                 "| (disable | enable | delete | remove) rule <num>",
        "command": "[please | now] (<act> | <query> | <trigger> <act> | <admin> | <answer>) "
                   "[please]",
    }
    body = "\n".join(f"<{k}> = {val};" for k, val in rules.items())
    return ("#JSGF V1.0;\ngrammar marcer;\n"
            "public <utterance> = [<wake>] <command>;\n" + body + "\n")


def matcher(jsgf: str) -> re.Pattern[str]:
    """A regular expression accepting the grammar's word strings, each word followed by a space.

    The grammar is not recursive, so it expands to one pattern; use `accepts`.
    """
    rules = dict(re.findall(r"^(?:public )?<(\w+)> = (.*);$", jsgf, flags=re.M))
    done: dict[str, str] = {}
    pieces = {"(": "(?:", ")": ")", "[": "(?:", "]": ")?", "|": "|"}

    def expand(name: str) -> str:
        if name not in done:
            out = []
            for tok in re.findall(r"<\w+>|[()\[\]|]|[a-z0-9']+", rules[name]):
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
