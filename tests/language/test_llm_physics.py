"""The LLM backend end to end in physics: a command and a rule from the real llama.cpp
server (SmolLM2-135M, its GBNF grammar over the scene's names, temperature 0) go through
the three stages, are run by the dispatcher in PyBullet, and the truth shows the outcome."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from marcer.config import Settings
from marcer.language.intents import ActionsIntent, RuleDraftIntent
from marcer.language.llm import LlmBackend
from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENES
from tests.language.test_llm import COMMAND, NEW_RULE, STAGES, exact, server

__all__ = ["server"]  # the module's llama.cpp server fixture, shared


@pytest.fixture
def system(server: str) -> Iterator[System]:
    sys_ = System(load_scene(SCENES / "kitchen.yaml"),
                  Settings(language="llm", llm_base_url=server))
    assert isinstance(sys_.interpreter.rule_parser, LlmBackend)  # the settings chose it
    # Deterministic sampling for the test: the grammar and temperature 0 (the settings'
    # backend samples 5 answers at 0.7, as MARCER did).
    sys_.interpreter.rule_parser = LlmBackend(exact(server))
    yield sys_
    sys_.close()


def test_an_immediate_command_from_the_llm_runs_in_physics(system: System) -> None:
    backend = system.interpreter.rule_parser
    assert isinstance(backend, LlmBackend)
    out = system.say(COMMAND)
    assert isinstance(out.intent, ActionsIntent)  # no trigger: run at once, no approval
    assert [t.stage for t in backend.trace] == STAGES
    assert system.run_until_idle(120.0)
    assert system.relations().on("mustard", "bottom shelf")


def test_a_rule_from_the_llm_fires_in_physics(system: System) -> None:
    backend = system.interpreter.rule_parser
    assert isinstance(backend, LlmBackend)
    draft = system.say(NEW_RULE).intent
    assert isinstance(draft, RuleDraftIntent) and draft.rule.extra["backend"] == "llm"
    assert [t.stage for t in backend.trace] == STAGES
    system.say("yes", approval=True)
    assert len(system.rules) == 1
    # Whatever trigger the model chose, make it happen; then its program's actions run.
    trig = draft.trigger
    moved = [a.target for a in draft.actions if a.op == "pick"][0]
    place = [a.target for a in draft.actions if a.op == "place"][-1]
    assert moved is not None and place is not None
    assert not system.relations().on(moved, place)
    if trig["class"] in ("zone", "zone_time"):
        system.move_object(trig.get("what") or moved, trig["where"])
    system.advance(float(trig.get("seconds") or 0.0) + 1.0)
    assert system.run_until_idle(180.0)
    assert system.relations().on(moved, place)
