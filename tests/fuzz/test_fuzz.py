"""Generated hostile input, with fixed seeds: utterances through the interpreter, rule
programs through the sandbox under an audit hook, broken scene files through the loader."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from marcer.bench.fuzz import fuzz_programs, fuzz_scenes, fuzz_utterances
from marcer.language.interpreter import MAX_UTTERANCE_CHARS, Interpreter
from marcer.rules.sandbox import validate
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import SceneError, load_scene
from tests.conftest import SCENES


def test_ten_thousand_utterances_never_raise_echo_or_stall() -> None:
    report = fuzz_utterances(10_000, seed=21)
    assert report.count >= 10_000
    assert report.failures == [], report.failures[:5]
    assert max(report.cpu_s) < 0.050


def test_two_thousand_programs_stay_inside_the_rule_api() -> None:
    report = fuzz_programs(2_000, seed=21)
    assert report.count == 2_000 and report.hostile >= 800
    assert report.failures == [], report.failures[:3]


def test_broken_scene_files_are_scene_errors() -> None:
    report = fuzz_scenes(600, seed=21)
    assert report.count == 600
    assert report.failures == [], report.failures[:5]


# -- regressions the fuzzer found ---------------------------------------------------------

def test_a_ten_kilobyte_utterance_is_refused_at_once() -> None:
    it = Interpreter(SceneGraph(load_scene(SCENES / "kitchen.yaml")))
    r = it.interpret(("go back to ready " * 1000)[:10_000])
    assert r.error is not None and r.error.code.value == "NOT_UNDERSTOOD"
    assert it.interpret("wave " * (MAX_UTTERANCE_CHARS // 5)).error is None


@pytest.mark.parametrize(("old", "new", "field", "reason"), [
    ("size: 0.05, on: table", "size: [0.05], on: table", "size", "a block has size"),
    ("size: 0.05, on: table", "size: [0.05, .nan, 0.05], on: table", "size", "number"),
    ("at: [0.45, -0.20]", "at: [0.45, .inf]", "at", "finite"),
    ("at: [0.45, -0.20]", "at: [0.45, 1.0e+308]", "at", "within"),
    ("name: yellow block", "name: \"\u200b\"", "name", "letter or digit"),
])
def test_scene_values_the_fuzzer_slipped_past(write_yaml: Callable[[str, Any], Path], old: str,
                                              new: str, field: str, reason: str) -> None:
    text = (SCENES / "blocks.yaml").read_text()
    path = write_yaml("bad.yaml", text.replace(old, new, 1))
    with pytest.raises(SceneError) as exc:
        load_scene(path)
    assert exc.value.file == str(path) and exc.value.entry.startswith("objects[0]")
    assert exc.value.field.startswith(field) and reason in str(exc.value)


def test_a_syntax_error_opens_no_file_but_the_empty_name() -> None:
    """CPython tries to quote a syntax error's line from the file named "": nothing opens."""
    with pytest.raises(ValueError, match="syntax error"):
        validate("def r(self):\n    self.wave()\n        self.wave()\n")
