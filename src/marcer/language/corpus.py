"""The language corpus: commands over the example scenes and the intents they must give."""

from __future__ import annotations

import time
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from marcer.language.intents import Interpretation, RuleDraftIntent
from marcer.language.interpreter import Interpreter, RuleParser
from marcer.language.rulegen import draft_rule
from marcer.paths import examples_dir
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import SceneSpec, load_scene


@dataclass(frozen=True)
class Entry:
    """One command, its scene, what was said before it, and the expected intent."""

    category: str
    scene: str
    text: str
    expect: dict[str, Any]
    before: tuple[str, ...] = ()


@dataclass(frozen=True)
class Outcome:
    """How one entry went."""

    entry: Entry
    exact: bool
    got: dict[str, Any]
    ms: float


HELDOUT = ("heldout", "heldout2")
"""Written from situations once the parser stood, frozen (tests/language/<name>.yaml): the
even entries of each were tuned on, the odd ones never (`heldout_half`)."""
CORPORA = ("templates", "unseen", *HELDOUT)
"""`templates`: generated from the parser's own templates (a regression floor); `unseen`:
written from situations before the parser was built, frozen (tests/language/unseen.yaml);
then the HELDOUT sets."""


def corpus_path(name: str) -> Path:
    """Where a corpus lives: the package's data, or the checkout's frozen test set."""
    if name == "templates":
        return Path(str(resources.files("marcer.bench").joinpath("data/language_corpus.yaml")))
    if name == "unseen" or name in HELDOUT:
        return examples_dir().parent / "tests" / "language" / f"{name}.yaml"
    raise ValueError(f"unknown language corpus {name!r} (known: {', '.join(CORPORA)})")


def load_corpus(name: str = "templates") -> list[Entry]:
    """A corpus's entries: `templates` (shipped with the package), `unseen` or a HELDOUT one."""
    text = corpus_path(name).read_text()
    return [Entry(e["category"], e["scene"], e["text"], e["expect"], tuple(e.get("before", ())))
            for e in yaml.safe_load(text)]


def heldout_half(entries: list[Entry], tuned: bool) -> list[Entry]:
    """A HELDOUT corpus's half that was tuned on (its even entries) or never (its odd)."""
    return [e for i, e in enumerate(entries) if (i % 2 == 0) == tuned]


def _literals(lits: list[list[str]]) -> set[tuple[str, ...]]:
    return {tuple(x) for x in lits}


def matches(expect: dict[str, Any], got: dict[str, Any]) -> bool:
    """Whether an interpretation's JSON is exactly the expected intent (fields given)."""
    if "error" in expect:
        return got.get("error") == expect["error"]
    intent = got.get("intent") or {}
    if got.get("error") not in (None, "AMBIGUOUS_REFERENCE") or intent.get("type") != \
            expect["type"]:
        return False
    kind = expect["type"]
    if kind == "goal":
        return _literals(intent["literals"]) == _literals(expect["literals"])
    if kind == "clarify":
        return set(intent["candidates"]) == set(expect["candidates"])
    if kind == "rule_draft":
        trig = intent["trigger"]
        return all(trig.get(k) == v for k, v in expect["trigger"].items()) and \
            intent["actions"] == expect["actions"]
    return all(intent.get(k) == v for k, v in expect.items())


class CorpusRunner:
    """Interprets entries with a backend, a fresh conversation per entry."""

    def __init__(self, rule_parser: RuleParser = draft_rule):
        self._specs: dict[str, SceneSpec] = {}
        self.rule_parser = rule_parser

    def _graph(self, scene: str) -> SceneGraph:
        if scene not in self._specs:
            self._specs[scene] = load_scene(examples_dir() / "scenes" / f"{scene}.yaml")
        return SceneGraph(self._specs[scene])

    def interpreter(self, scene: str) -> Interpreter:
        """A fresh grammar interpreter over a fresh belief of the scene."""
        return Interpreter(self._graph(scene), rule_parser=self.rule_parser)

    def run(self, entry: Entry) -> Outcome:
        """Say what comes before, then time and score the entry itself."""
        interp = self.interpreter(entry.scene)
        for text in entry.before:
            said = interp.interpret(text)
            interp.draft_pending = isinstance(said.intent, RuleDraftIntent)
        t0 = time.perf_counter()
        result: Interpretation = interp.interpret(entry.text)
        ms = (time.perf_counter() - t0) * 1000
        got = result.to_json()
        return Outcome(entry, matches(entry.expect, got), got, ms)
