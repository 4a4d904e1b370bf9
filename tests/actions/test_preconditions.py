"""A failed hand precondition gives its action spec's one code from every part that checks
it: the rule program (on the belief), the dispatcher (on what the fingers sense) and the task
(planned from the robot's real state in physics)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from marcer.actions import Action
from marcer.errors import ErrorCode, Failure
from marcer.language.interpreter import Interpreter
from marcer.rules.program import run
from marcer.rules.sandbox import validate
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENES

HELD = "cheezit"
"""A box: neither a sponge nor a container."""


def _system() -> System:
    return System(load_scene(SCENES / "kitchen.yaml"))


@pytest.fixture(scope="module")
def empty() -> Iterator[System]:
    system = _system()
    yield system
    system.close()


@pytest.fixture(scope="module")
def holding() -> Iterator[System]:
    system = _system()
    system.do([Action("pick", HELD)])
    assert system.run_until_idle(120.0) and system.outcome.error is None, system.outcome
    yield system
    system.close()


def _codes(system: System, action: Action) -> dict[str, ErrorCode | None]:
    """The code each part gives for the action with what the hand holds now."""
    call = f"self.{action.op}({action.target!r})"
    program = run(validate(f"def r(self):\n    {call}\n"), system.graph).failure
    held = system.motion.holding()
    task = system.motion.plan(action, system.graph)
    system.do([action])
    assert system.run_until_idle(60.0)
    assert system.motion.holding() == held  # refused before anything moved
    return {"rule program": program.code if program else None,
            "task": task.code if isinstance(task, Failure) else None,
            "dispatcher": system.outcome.error}


@pytest.mark.parametrize("action", [Action("place", "right table"), Action("pour", "glass"),
                                    Action("wipe", "right table")])
def test_nothing_in_the_hand_is_not_holding_everywhere(empty: System, action: Action) -> None:
    assert empty.motion.holding() is None
    codes = _codes(empty, action)
    assert codes == dict.fromkeys(codes, ErrorCode.NOT_HOLDING)
    assert action.spec.precondition is not None
    assert action.spec.precondition.code is ErrorCode.NOT_HOLDING


@pytest.mark.parametrize(("action", "code"), [
    (Action("pick", "pringles"), ErrorCode.HAND_FULL),
    (Action("wipe", "right table"), ErrorCode.NOT_HOLDING),  # a box is not a sponge
    (Action("pour", "glass"), ErrorCode.NOT_HOLDING),  # nor a container
])
def test_the_wrong_thing_in_the_hand_gives_one_code(holding: System, action: Action,
                                                    code: ErrorCode) -> None:
    assert holding.motion.holding() == HELD and holding.graph.held() == HELD
    codes = _codes(holding, action)
    assert codes == dict.fromkeys(codes, code)
    assert action.spec.precondition is not None and action.spec.precondition.code is code
    what = HELD if code is ErrorCode.HAND_FULL else action.spec.precondition.thing
    assert holding.outcome.reply == Failure(code, what).sentence


@pytest.mark.parametrize(("text", "thing"), [
    ("wipe the right table with the glass", "a sponge"),
    ("pour the water from the cheezit into the glass", "a container"),
])
def test_a_tool_of_the_wrong_kind_is_the_same_code_in_the_parser(text: str, thing: str) -> None:
    it = Interpreter(SceneGraph(load_scene(SCENES / "kitchen.yaml")))
    r = it.interpret(text)
    assert r.error == Failure(ErrorCode.NOT_HOLDING, thing) and r.reply == r.error.sentence, r
