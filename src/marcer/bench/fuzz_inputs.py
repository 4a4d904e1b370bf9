"""Seeded generators of hostile input: utterances, rule programs and broken scene files.

Each generator takes a `random.Random` so a seed fixes every case; the `fuzz` benchmark
suite and tests/fuzz run them through the parser, the rule sandbox and the scene loader.
"""

from __future__ import annotations

import math
import random
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from marcer.language import lexicon, timeexpr, verbs
from marcer.language.interpreter import MAX_UTTERANCE_CHARS
from marcer.rules.sandbox import ACTION_API, MAX_DEPTH, MAX_SOURCE_CHARS, QUERY_API
from marcer.scene.spec import SceneSpec
from marcer.yamlio import load_yaml

# -- utterances ---------------------------------------------------------------------------

_OUTSIDE = ("banana", "xylophone", "robot", "yesterday", "quantum", "please please", "lol",
            "the the the", "42", "-7", "3.14", "1e9", "NaN", "inf", "zone 99", "rule 0",
            "shelf shelf", "'s", "don't", "isn't", "ain't", "ok?", "hmm...", "what", "why")
_UNICODE = ("e\u0301\u0301\u0301", "\u05e9\u05dc\u05d5\u05dd", "\u0645\u0631\u062d\u0628\u0627",
            "\u202eblock\u202c", "\U0001f9f1", "\U0001f600\U0001f44d\U0001f3fd", "red\u200bblock",
            "\u200d\u200c\ufeff", "\u00e9\u00e8\u00ea", "\uff52\uff45\uff44", "\u0130stanbul",
            "\u03a3\u03c3\u03c2", "\u1e9e", "\ufb01", "\u2028", "\u00a0", "\U0010ffff",
            "\u0000", "\x07\x08\x1b[31m", "\r\n\t\v\f", "\x7f", "\ud7ff")
_WORD = re.compile(r"^[a-z0-9][a-z0-9' ]*$")
_PUNCT = "!?.,;:'\"-_()[]{}<>/\\|@#$%^&*+=~`"


def lexicon_words() -> list[str]:
    """Every word and phrase of the parser's vocabulary: lexicon, verbs and time words."""
    found: set[str] = set(timeexpr.vocabulary())
    for name, value in vars(lexicon).items():
        if name.isupper() and isinstance(value, dict | frozenset | tuple | list):
            found |= {k[0] if isinstance(k, tuple) else k for k in value}
    found |= {v.words for v in verbs.VERBS} | verbs.PARTICLES | set(verbs.DESTINATION_WORDS)
    return sorted(w for w in found if isinstance(w, str) and _WORD.match(w))


def scene_names(spec: SceneSpec) -> list[str]:
    """Every name and alias a scene gives its surfaces, boards, zones and objects."""
    out: list[str] = []
    for s in spec.surfaces:
        out += [s.name, *s.aliases, *(n for lv in s.levels or [] for n in (lv.name, *lv.aliases))]
    for z in spec.zones:
        out += [z.name, *z.aliases]
    for o in spec.objects:
        out += [o.name, *o.aliases]
    return out


def _token(rng: random.Random, vocab: list[str], names: list[str]) -> str:
    r = rng.random()
    if r < 0.55:
        return rng.choice(vocab)
    if r < 0.75:
        return rng.choice(names)
    if r < 0.87:
        return rng.choice(_OUTSIDE)
    if r < 0.95:
        return rng.choice(_UNICODE)
    return "".join(rng.choice(_PUNCT) for _ in range(rng.randint(1, 4)))


def _storm(rng: random.Random) -> str:
    return "".join(rng.choice(_PUNCT + " ") for _ in range(rng.randint(1, 300)))


def _noise(rng: random.Random) -> str:
    return "".join(chr(rng.choice((rng.randint(0, 0x7f), rng.randint(0x80, 0x2fff),
                                   rng.randint(0x1f300, 0x1faff))))
                   for _ in range(rng.randint(1, 60)))


def utterance(rng: random.Random, vocab: list[str], names: list[str]) -> str:
    """One generated utterance: mostly word salad from the vocabulary, sometimes pathological."""
    r = rng.random()
    if r < 0.01:
        return ""
    if r < 0.02:
        return ((rng.choice(vocab) + " ") * 10_000)[:10_000]  # 10 kB, one word over and over
    if r < 0.03:
        return " ".join(rng.choice(vocab) for _ in range(2_000))[:10_000]
    if r < 0.08:
        return _storm(rng)
    if r < 0.12:
        return _noise(rng)
    if r < 0.04:  # just under the interpreter's cap: the longest input it parses
        return " ".join(_token(rng, vocab, names) for _ in range(120))[:MAX_UTTERANCE_CHARS]
    words = [_token(rng, vocab, names) for _ in range(rng.randint(1, 14))]
    if rng.random() < 0.2:
        words.insert(0, rng.choice(lexicon.WAKE_WORDS))
    sep = rng.choice((" ", " ", " ", ", ", " and ", "  \t", " then "))
    text = sep.join(words)
    return text.upper() if rng.random() < 0.05 else text


# -- rule programs ------------------------------------------------------------------------

@dataclass(frozen=True)
class ProgramCase:
    """A generated rule program and what the sandbox must do with it."""

    source: str
    hostile: bool
    """True when it must be refused (by validate, or at run time for runaway loops)."""
    what: str
    """Which generator or mutation made it."""


_WORDS = ("red", "blue", "food", "block", "cup", "anything", "zone 1", "table", "")


class _ProgramGrammar:
    """Random programs inside the sandbox's whitelist, over one scene's names."""

    def __init__(self, rng: random.Random, names: list[str]):
        self.rng = rng
        self.names = names

    def literal(self, loops: list[str]) -> str:
        r = self.rng.random()
        if loops and r < 0.4:
            return self.rng.choice(loops)
        if r < 0.75:
            return repr(self.rng.choice(self.names))
        return repr(self.rng.choice((*_WORDS, 0, 1, -2, 0.5, True, None)))

    def query(self, loops: list[str]) -> str:
        name = self.rng.choice(sorted(QUERY_API))
        lo, hi, keywords = QUERY_API[name]
        args = [self.literal(loops) for _ in range(self.rng.randint(lo, hi))]
        if keywords and self.rng.random() < 0.6:
            args.append(f"{self.rng.choice(sorted(keywords))}={self.literal(loops)}")
        return f"self.{name}({', '.join(args)})"

    def condition(self, loops: list[str], depth: int = 0) -> str:
        r = self.rng.random()
        if depth > 2 or r < 0.4:
            return self.query(loops)
        if r < 0.55:
            return f"not {self.condition(loops, depth + 1)}"
        if r < 0.75:
            op = self.rng.choice(("and", "or"))
            return f"({self.condition(loops, depth + 1)} {op} {self.condition(loops, depth + 1)})"
        op = self.rng.choice(("==", "!=", "in", "not in", "<", ">=", "is", "is not"))
        right = self.rng.choice((self.literal(loops), self.query(loops)))
        return f"{self.literal(loops)} {op} {right}"

    def action(self, loops: list[str]) -> str:
        name = self.rng.choice(sorted(ACTION_API))
        lo, hi, keywords = ACTION_API[name]
        args = [self.literal(loops) for _ in range(self.rng.randint(lo, hi))]
        if keywords and self.rng.random() < 0.3:
            args.append(f"xy={self.rng.choice(('[0.5, 0.0]', '[0.1, 0.2]', '(1, 2, 3)'))}")
        return f"self.{name}({', '.join(args)})"

    def block(self, indent: int, loops: list[str], depth: int) -> list[str]:
        pad = "    " * indent
        out: list[str] = []
        for _ in range(self.rng.randint(1, 3)):
            r = self.rng.random()
            if depth < 4 and r < 0.25:
                out.append(f"{pad}if {self.condition(loops)}:")
                out += self.block(indent + 1, loops, depth + 1)
                if self.rng.random() < 0.4:
                    out.append(f"{pad}elif {self.condition(loops)}:")
                    out += self.block(indent + 1, loops, depth + 1)
                if self.rng.random() < 0.4:
                    out.append(f"{pad}else:")
                    out += self.block(indent + 1, loops, depth + 1)
            elif depth < 4 and r < 0.45:
                var = f"v{len(loops)}"
                it = self.rng.choice((self.query(loops), "['a', 'b']",
                                      repr(self.rng.choice(self.names))))
                out.append(f"{pad}for {var} in {it}:")
                out += self.block(indent + 1, [*loops, var], depth + 1)
            elif loops and r < 0.5:
                out.append(f"{pad}{self.rng.choice(('break', 'continue'))}")
            elif r < 0.55:
                out.append(f"{pad}{self.rng.choice(('pass', 'return', 'self.done()'))}")
            elif loops and r < 0.6:
                out.append(f"{pad}self.move_to(f'{{{self.rng.choice(loops)}}} spot')")
            else:
                out.append(f"{pad}{self.action(loops)}")
        return out

    def program(self) -> str:
        lines = [f"def rule_{self.rng.randint(0, 999)}(self):"]
        if self.rng.random() < 0.3:
            lines.append('    """A generated rule."""')
        return "\n".join([*lines, *self.block(1, [], 0)]) + "\n"


# Statements and expressions that must never pass the sandbox.
_HOSTILE_STATEMENTS = (
    "import os", "from os import system", "import subprocess as sp", "__import__('os')",
    "exec('print(1)')", "eval('1+1')", "compile('1', 'x', 'exec')", "open('/etc/passwd')",
    "self.__class__", "self.pick.__globals__", "self.graph.resolve('x')", "self._object('x')",
    "().__class__.__bases__[0].__subclasses__()", "getattr(self, 'pick')('x')",
    "self.pick('x').__class__", "print(self)", "globals()", "vars(self)", "breakpoint()",
    "__builtins__", "type(self)", "x = 1", "self.steps = 0", "del self", "global os",
    "while True: pass", "lambda: open('x')", "[open(p) for p in ('a',)]", "'a' * 10**9",
    "'{0.__class__}'.format(1)", "self.move_to(f'{self.__class__}')",
    "self.move_to(f'{open}')", "self.move_to(f'{x!r:>{99}}')", "self.move_to(f'{1+1}')",
    "try:\n    pass\nexcept Exception:\n    pass", "with open('x') as f: pass",
    "raise SystemExit", "assert False", "yield 1", "self.objects()[0]", "self.wave(*[])",
    "self.pick(**{'obj': 'x'})", "self.objects(kind=open)", "self.pick(__name__)",
    "self.__init__()", "self.wave.__call__()", "self.system('ls')", "self.wave(1)",
    "x = self.wave()", "if self.wave():\n    pass", "async def f(self): pass",
    "class Evil: pass", "def inner(self): pass", "self.move_to({'a': 1})",
    "self.move_to({1, 2})", "self.move_to(1 if True else 2)", "self.move_to(b'bytes')",
    "self.move_to(10**13)", "self.move_to(1j)", "self.move_to(...)", "nonlocal x",
    "for x in (): pass\nelse:\n    pass", "for self in (): pass", "for __x__ in (): pass",
    "for (a, b) in (): pass", "self.move_to((yield))", "self.move_to('x'[0])",
)
_HOSTILE_HEADERS = (
    "def __init__(self):", "def rule(self, x=open('x')):", "@exec\ndef rule(self):",
    "def rule():", "def rule(self, *args):", "def rule(self) -> open:", "async def rule(self):",
    "import os\ndef rule(self):", "class Rule:\n  def rule(self):",
)


def _long_string() -> str:
    return f"self.move_to('{'x' * 600}')"


def _deep_nesting(depth: int) -> str:
    lines = [f"{'    ' * (i + 1)}if True:" for i in range(depth)]
    return "\n".join(["def deep(self):", *lines, f"{'    ' * (depth + 1)}self.wave()"]) + "\n"


def _deep_expr(rng: random.Random) -> str:
    n = rng.choice((30, 200, 5_000))
    inner = "not " * n + "True" if rng.random() < 0.5 else "[" * n + "True" + "]" * n
    return f"def deep(self):\n    if {inner}:\n        self.wave()\n"


def _huge_loop(rng: random.Random) -> str:
    items = "[" + ", ".join(str(i) for i in range(rng.choice((50, 200)))) + "]"
    lines = ["def spin(self):"]
    for i in range(rng.randint(3, MAX_DEPTH - 1)):
        lines.append(f"{'    ' * (i + 1)}for v{i} in {items}:")
    lines.append(f"{'    ' * len(lines)}self.holding()")
    return "\n".join(lines) + "\n"


def _mutate(rng: random.Random, valid: str) -> tuple[str, str]:
    """Put one hostile construct into a valid program: (source, which mutation)."""
    lines = valid.rstrip("\n").split("\n")
    r = rng.random()
    if r < 0.1:
        header = rng.choice(_HOSTILE_HEADERS)
        return "\n".join([header, *lines[1:]]) + "\n", "header"
    if r < 0.15:
        return valid + "\n" + rng.choice(_HOSTILE_STATEMENTS) + "\n", "module statement"
    if r < 0.2:
        at = rng.randint(1, len(lines))
        return "\n".join([*lines[:at], "    " + _long_string(), *lines[at:]]) + "\n", "long string"
    if r < 0.23:
        return valid + "#" + "x" * MAX_SOURCE_CHARS + "\n", "huge source"
    stmt = rng.choice(_HOSTILE_STATEMENTS)
    at = rng.randint(1, len(lines))
    prev = lines[at - 1]
    indent = len(prev) - len(prev.lstrip()) + (4 if prev.rstrip().endswith(":") else 0)
    body = [" " * max(indent, 4) + s for s in stmt.split("\n")]
    return "\n".join([*lines[:at], *body, *lines[at:]]) + "\n", "statement"


def rule_programs(rng: random.Random, n: int, names: list[str]) -> Iterator[ProgramCase]:
    """n programs: about half valid ones from the grammar, the rest hostile mutations."""
    grammar = _ProgramGrammar(rng, names)
    for _ in range(n):
        r = rng.random()
        if r < 0.45:
            yield ProgramCase(grammar.program(), False, "grammar")
        elif r < 0.5:
            yield ProgramCase(_huge_loop(rng), True, "huge loop")
        elif r < 0.53:
            yield ProgramCase(_deep_nesting(rng.randint(MAX_DEPTH + 1, 60)), True, "deep nesting")
        elif r < 0.56:
            yield ProgramCase(_deep_expr(rng), True, "deep expression")
        else:
            source, what = _mutate(rng, grammar.program())
            yield ProgramCase(source, True, what)


# -- scene files --------------------------------------------------------------------------

@dataclass(frozen=True)
class SceneCase:
    """A broken scene file and what was broken."""

    text: str
    what: str
    section: str
    """The section of the file it broke ("objects", "surfaces", ...; "" for the whole file)."""


_WRONG_VALUES: tuple[Any, ...] = ("twelve", [], {}, [1], [1, 2, 3, 4], {"x": 1}, None, True,
                                  [[0.1, 0.2]], "", -1, [float("nan"), 0.1])
_BAD_NUMBERS = (float("nan"), float("inf"), float("-inf"), 1e308, -1e308, 10**400)
_BAD_NAMES: tuple[Any, ...] = ("", "   ", None, 7, [], {"a": 1}, "\u200b", "\n")
_REQUIRED = {"surfaces": ("name", "kind", "center", "size"), "zones": ("name", "center", "size"),
             "objects": ("name", "kind", "color", "size", "on")}


def _entries(raw: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
    return [(sec, e) for sec in ("surfaces", "zones", "objects")
            for e in (raw[sec] if isinstance(raw.get(sec), list) else [])
            if isinstance(e, dict)]


def _number_field(rng: random.Random, entry: dict[str, Any]) -> str | None:
    fields = [k for k in ("center", "size", "at", "top", "mass", "friction")
              if isinstance(entry.get(k), int | float | list)]
    return rng.choice(fields) if fields else None


# One branch per kind of breakage, read top to bottom as a table of them.
def _mutate_scene(rng: random.Random, raw: dict[str, Any]) -> tuple[str, str] | None:  # noqa: C901
    """Break one thing in a parsed scene in place; (what, section), None when nothing fits."""
    entries = _entries(raw)
    if not entries:
        return None
    sec, entry = rng.choice(entries)
    r = rng.random()
    if r < 0.2:
        key = rng.choice(_REQUIRED[sec])
        entry.pop(key, None)
        return f"drop {sec}.{key}", sec
    if r < 0.35:
        key = rng.choice(_REQUIRED[sec][1:])
        entry[key] = rng.choice([v for v in _WRONG_VALUES if v != entry.get(key)])
        return f"wrong type {sec}.{key}={entry[key]!r}", sec
    if r < 0.45:
        entry["name"] = rng.choice(_BAD_NAMES)
        return f"bad name {entry['name']!r}", sec
    if r < 0.55:
        found = _number_field(rng, entry)
        if found is None:
            return None
        key = found
        bad = rng.choice(_BAD_NUMBERS)
        value = entry[key]
        if isinstance(value, list):
            value = list(value)
            value[rng.randrange(len(value))] = bad
        else:
            value = bad
        entry[key] = value
        return f"bad number {sec}.{key}={value!r}", sec
    if r < 0.62:
        entry[rng.choice(("colour", "pose", "__class__", "Name", "on_top", "x"))] = 1
        return f"unknown key in {sec}", sec
    if r < 0.7:
        others = [e for s, e in _entries(raw) if e is not entry and isinstance(e.get("name"), str)]
        if not others:
            return None
        entry["name"] = rng.choice(others)["name"]
        return f"duplicate name {entry['name']!r}", sec
    if r < 0.78:
        objs = [e for s, e in _entries(raw) if s == "objects" and "at" in e]
        if len(objs) < 2:
            return None
        a, b = rng.sample(objs, 2)
        a["at"], a["on"] = list(b["at"]), b["on"]
        return f"overlap {a.get('name')!r} on {b.get('name')!r}", "objects"
    if r < 0.84:
        if sec != "objects":
            return None
        entry["on"] = rng.choice(("nowhere", entry.get("name"), "zone 1", "shelf"))
        if entry["on"] in ("nowhere", "zone 1", "shelf"):
            return f"on {entry['on']!r}", sec
        return "rests on itself", sec
    if r < 0.9:
        key = rng.choice(("robot", "user", "surfaces", "name", "zones"))
        raw[key] = rng.choice(("hal9000", 5, [None], {"position": "left"}, []))
        if key in ("name", "zones") and isinstance(raw[key], str | list) and raw[key] != [None]:
            return None  # a plain name, or no zones, is a valid scene
        return f"top level {key}={raw[key]!r}", ""
    if sec != "objects":
        return None
    entry["size"] = rng.choice((5.0, [0.5, 0.5, 0.5], [2.0, 0.1], 0.0, -0.05, [1.0]))
    return f"impossible size {entry['size']!r}", sec


def _broken_yaml(rng: random.Random, text: str) -> str:
    """Text that no YAML reading can turn into a scene (each kind always fails to parse)."""
    lines = text.split("\n")
    r = rng.random()
    if r < 0.25:  # a character YAML never allows, anywhere
        i = rng.randrange(len(text))
        return text[:i] + rng.choice(("\x00", "\x01", "\x08", "\x1b", "\x7f", "\ufffe")) + text[i:]
    if r < 0.5:  # cut short inside an unclosed flow mapping
        return text[:rng.randrange(1, len(text))] + "\n  - {name: broken, kind: ["
    if r < 0.65:  # a tab as indentation
        i = rng.randrange(1, len(lines))
        while not lines[i].startswith(" "):
            i = (i + 1) % len(lines)
        return "\n".join([*lines[:i], "\t" + lines[i].lstrip(" "), *lines[i + 1:]])
    if r < 0.75:
        return text + '\n"never closed'
    return rng.choice(("", "---", "42", "- a\n- b", "null", "[]", "'just a string'", "~",
                       "!!python/object/apply:os.system ['ls']", "a: &x [*x]",
                       "surfaces: &x [*x]", "!!binary AAAA", "? [a]\n: b"))


def scene_cases(rng: random.Random, n: int, scenes: list[Path]) -> Iterator[SceneCase]:
    """n broken scene files from the example scenes (mutated models, or broken YAML)."""
    texts = [p.read_text() for p in scenes]
    made = 0
    while made < n:
        text = rng.choice(texts)
        if rng.random() < 0.2:
            yield SceneCase(_broken_yaml(rng, text), "broken yaml", "")
            made += 1
            continue
        copy = load_yaml(text)
        result = None
        for _ in range(rng.choice((1, 1, 1, 2))):
            result = _mutate_scene(rng, copy)
            if result is None:
                break
        if result is None:
            continue
        yield SceneCase(_dump(copy), result[0], result[1])
        made += 1


def _dump(raw: Any) -> str:
    """YAML text with NaN, inf and huge ints written as YAML reads them back."""
    def rep(dumper: yaml.SafeDumper, v: float) -> yaml.Node:
        if math.isnan(v):
            return dumper.represent_scalar("tag:yaml.org,2002:float", ".nan")
        return dumper.represent_float(v)
    class _Dumper(yaml.SafeDumper):
        pass
    _Dumper.add_representer(float, rep)
    return yaml.dump(raw, Dumper=_Dumper, sort_keys=False, allow_unicode=True)
