"""The rules panel's buttons without a browser: move up / move down say the same sentence
a person would, and the Rule Monitor reorders the rules."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from concurrent.futures import Future
from typing import Any

import pytest
import viser

from marcer.rules.model import Rule, TimeTrigger
from marcer.scene.spec import load_scene
from marcer.system import System
from marcer.ui.harness import free_port
from marcer.ui.rules_panel import RulesPanel
from tests.conftest import SCENES

NAMES = ("tidy", "wave hello", "check shelf")


def at_once(fn: Callable[[], Any]) -> Future[Any]:
    """DemoLoop.call without a loop: run now."""
    fut: Future[Any] = Future()
    fut.set_result(fn())
    return fut


@pytest.fixture(scope="module")
def system() -> Iterator[System]:
    s = System(load_scene(SCENES / "blocks.yaml"))
    for name in NAMES:
        s.rules.add(Rule(name, TimeTrigger(every_s=600), source=f"def {name.split()[0]}(self):"
                         "\n    self.ready()\n"))
    yield s
    s.close()


@pytest.fixture(scope="module")
def panel(system: System) -> Iterator[RulesPanel]:
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    p = RulesPanel(server, system, at_once, [])
    p.sync()
    yield p
    server.stop()


def order(system: System) -> tuple[str, ...]:
    return tuple(r.name for r in system.rules.rules())


def test_move_down_then_up(system: System, panel: RulesPanel) -> None:
    panel.move("tidy", +1)
    assert order(system) == ("wave hello", "tidy", "check shelf")
    assert panel.log[-1] == "**You:** move rule 1 to 2"
    panel.move("tidy", +1)
    assert order(system) == ("wave hello", "check shelf", "tidy")
    panel.move("check shelf", -1)
    assert order(system) == ("check shelf", "wave hello", "tidy")
    assert panel.log[-1] == "**You:** move rule 2 to 1"


def test_moves_past_either_end_say_nothing(system: System, panel: RulesPanel) -> None:
    before, said = order(system), len(panel.log)
    panel.move(before[-1], +1)
    panel.move(before[0], -1)
    assert order(system) == before and len(panel.log) == said


def test_first_cannot_move_up_and_last_cannot_move_down(system: System,
                                                        panel: RulesPanel) -> None:
    panel.sync()
    buttons = [h for h in panel.server.gui._gui_input_handle_from_uuid.values()
               if isinstance(h, viser.GuiButtonHandle) and h.label in ("Move up", "Move down")]
    disabled = sorted((b.label, b.disabled) for b in buttons)
    assert disabled.count(("Move up", True)) == 1 and disabled.count(("Move down", True)) == 1
    assert len(buttons) == 2 * len(NAMES)


def test_the_panel_lists_every_rule_action_from_its_spec(panel: RulesPanel) -> None:
    from marcer.actions import specs
    from marcer.rules.sandbox import ACTION_API

    text = panel.api.content
    for spec in specs():
        listed = f"`self.{spec.signature}`: {spec.summary}" in text
        assert listed is spec.rule_call
        assert listed is (spec.name in ACTION_API)
    assert "`self.pick(obj)`: pick up an object (needs an empty hand)" in text
