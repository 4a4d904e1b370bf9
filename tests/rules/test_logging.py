"""What the Rule Monitor logs on marcer.rules: firings (INFO) and sandbox refusals (WARNING)."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

from marcer.actions import Action
from marcer.errors import ErrorCode
from marcer.rules import Rule, RuleMonitor, RuleStore, TimeTrigger, UnsafeRuleError, ZoneTrigger
from marcer.rules.program import MAX_ACTIONS
from marcer.scene.graph import SceneGraph
from tests.rules.conftest import Driver, put

UNSAFE = "def sneaky(self):\n    open('/tmp/x', 'w')\n"


def _rules_records(caplog: pytest.LogCaptureFixture) -> list[logging.LogRecord]:
    return [r for r in caplog.records if r.name == "marcer.rules"]


def _about(record: logging.LogRecord) -> tuple[object, object]:
    """The rule and the error code a record names (its extra fields; None if absent)."""
    return vars(record).get("rule"), vars(record).get("code")


def test_a_firing_is_logged_with_its_rule_trigger_and_time(
        kitchen: SceneGraph, caplog: pytest.LogCaptureFixture) -> None:
    m = RuleMonitor()
    trigger = ZoneTrigger("zone 2", what="cheezit")
    m.add(Rule("cheezit_up", trigger, actions=(Action("wave"),)))
    d = Driver(m, kitchen, step_s=0.25)
    d.run(1.0)
    put(kitchen, "cheezit", "zone 2")
    with caplog.at_level(logging.INFO, logger="marcer.rules"):
        (firing,) = d.run(0.25)
    fired = [r for r in _rules_records(caplog) if vars(r).get("firing") == firing.id]
    assert [r.levelno for r in fired] == [logging.INFO] * 3  # fired, dispatched, finished
    first = fired[0].getMessage()
    assert _about(fired[0]) == ("cheezit_up", None)
    assert f"at {firing.time_s:.2f} s" in first and trigger.describe() in first
    assert "cheezit" in first  # the object that entered
    assert "dispatched: wave" in fired[1].getMessage()


def test_a_sandbox_refusal_on_add_is_a_warning_naming_the_rule(
        caplog: pytest.LogCaptureFixture) -> None:
    m = RuleMonitor()
    with caplog.at_level(logging.WARNING, logger="marcer.rules"), \
            pytest.raises(UnsafeRuleError):
        m.add(Rule("sneaky", TimeTrigger(every_s=60), source=UNSAFE))
    (record,) = _rules_records(caplog)
    assert record.levelno == logging.WARNING
    assert _about(record) == ("sneaky", ErrorCode.UNSAFE_RULE)
    assert "open" in record.getMessage()


def test_a_stored_program_refused_on_load_is_a_warning(
        tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    with RuleStore(tmp_path / "r.sqlite3") as store:
        # Written past the monitor (as a tampered file would be): the monitor checks on load.
        store.write(rules=[Rule("sneaky", TimeTrigger(every_s=60), source=UNSAFE)])
        with caplog.at_level(logging.WARNING, logger="marcer.rules"):
            m = RuleMonitor(store)
    assert not m.get("sneaky").enabled
    (record,) = _rules_records(caplog)
    assert _about(record) == ("sneaky", ErrorCode.UNSAFE_RULE)


def test_a_program_stopped_by_its_interpreter_is_a_warning_with_the_firing(
        kitchen: SceneGraph, caplog: pytest.LogCaptureFixture) -> None:
    m = RuleMonitor()
    # Valid Python in the whitelist, but it makes more actions than a program may (a hand
    # precondition, such as a second pick with the hand full, is HAND_FULL and only INFO).
    waves = "\n".join(["    self.wave()"] * (MAX_ACTIONS + 1))
    m.add(Rule("greedy", TimeTrigger(every_s=1), source=f"def greedy(self):\n{waves}\n"))
    with caplog.at_level(logging.INFO, logger="marcer.rules"):
        Driver(m, kitchen, step_s=0.25).run(1.5)
    warned = [r for r in _rules_records(caplog) if r.levelno == logging.WARNING]
    assert warned and all(_about(r) == ("greedy", ErrorCode.UNSAFE_RULE)
                          and isinstance(vars(r).get("firing"), int) for r in warned)
