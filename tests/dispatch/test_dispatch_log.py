"""What the Action Dispatcher logs on marcer.dispatch: state changes (DEBUG), decisions (INFO)."""

from __future__ import annotations

import logging
from collections.abc import Iterator

import pytest

from marcer.actions import Action
from marcer.dispatch import State
from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENES


@pytest.fixture
def blocks() -> Iterator[System]:
    system = System(load_scene(SCENES / "blocks.yaml"))
    yield system
    system.close()


def _dispatch(caplog: pytest.LogCaptureFixture, level: int) -> list[logging.LogRecord]:
    return [r for r in caplog.records if r.name == "marcer.dispatch" and r.levelno == level]


def test_a_refused_action_is_logged_with_its_code_and_nothing_moves(
        blocks: System, caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.DEBUG, logger="marcer.dispatch"):
        blocks.do([Action("place", "table")])  # the hand is empty
        assert blocks.run_until_idle(30.0)
    code = blocks.outcome.error
    assert code is not None
    decisions = _dispatch(caplog, logging.INFO)
    refused = [r for r in decisions if "refuses place table" in r.getMessage()]
    assert len(refused) == 1 and vars(refused[0]).get("code") is code
    assert vars(decisions[-1]).get("code") is code and "stops" in decisions[-1].getMessage()
    assert _dispatch(caplog, logging.DEBUG) == []  # it never left IDLE


def test_a_stop_and_every_state_change_are_logged(
        blocks: System, caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.DEBUG, logger="marcer.dispatch"):
        job = blocks.do([Action("pick", "blue block")])
        while blocks.dispatcher.state is not State.EXECUTING:
            assert blocks.clock.sim_s < 30.0, "the pick never started"
            blocks.tick()
        blocks.stop()
        assert blocks.run_until_idle(10.0)
    states = [vars(r).get("state") for r in _dispatch(caplog, logging.DEBUG)]
    assert states == [State.PLANNING, State.EXECUTING, State.IDLE]
    assert all(vars(r).get("job") == job for r in _dispatch(caplog, logging.DEBUG))
    said = [r.getMessage() for r in _dispatch(caplog, logging.INFO)]
    assert said[0].startswith(f"job {job} queued from command: pick blue block")
    assert f"job {job} executes pick blue block" in said
    assert any(m.startswith("stop: preempting job") for m in said)
    assert said[-1].startswith(f"job {job} stops: PREEMPTED")
