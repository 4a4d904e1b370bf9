"""MARCER-style rules in physics: imported from a MARCER rule file with `marcer rules import`,
they fire on their inferred trigger in the simulated kitchen and the objects end where the
rules say."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from marcer.cli import main
from marcer.config import Settings
from marcer.rules import EventKind, Rule, ZoneTrigger
from marcer.rules.store import FILENAME, RuleStore
from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENES
from tests.rules.test_marcer_api import AT_NINE, ISSUE_EXAMPLE, PROPERTY_LOOP, ZONE_AND_TIME


@pytest.fixture
def system(tmp_path: Path, request: pytest.FixtureRequest) -> Iterator[System]:
    """The kitchen, its rules imported from one MARCER rule function with the command line
    (`marcer rules import FILE.py --scene ...`) into the rule store the system opens."""
    rules_py = tmp_path / "rules.py"
    rules_py.write_text(request.param)
    assert main(["rules", "--data-dir", str(tmp_path), "import", str(rules_py), "--scene",
                 str(SCENES / "kitchen.yaml")]) == 0
    store = RuleStore(tmp_path / FILENAME)
    sys_ = System(load_scene(SCENES / "kitchen.yaml"),
                  Settings(start_time="2026-12-14 08:59:40", data_dir=tmp_path),
                  rule_store=store)
    yield sys_
    sys_.close()
    store.close()


def _rule(system: System) -> Rule:
    (rule,) = system.rules.rules()
    return rule


def _fired(system: System) -> list[tuple[str, float]]:
    return [(e.rule, round(e.time_s, 1)) for e in system.rules.events
            if e.kind is EventKind.FIRED]


def _finished_ok(system: System, rule: str) -> bool:
    return any(e.kind is EventKind.FINISHED and e.rule == rule for e in system.rules.events)


@pytest.mark.parametrize("system", [ISSUE_EXAMPLE], indirect=True)
def test_the_issue_example_tidies_the_cup(system: System) -> None:
    assert _rule(system).trigger == ZoneTrigger("zone 2", category="cup")
    system.advance(2.0)
    assert _fired(system) == []  # the glass (a cup) is not in zone 2 yet
    system.move_object("glass", "zone 2")
    assert system.run_until_idle(180.0)
    system.advance(5.0)
    # Once: the right table's free spot may be inside zone 2 again, but that entry comes
    # while the firing still runs, and is skipped rather than queued (no tidy loop).
    assert _fired(system) == [("tidy_cup", 2.0)]
    assert _finished_ok(system, "tidy_cup"), list(system.rules.events)
    assert system.action_log == [("pick", "glass"), ("place", "right table")]
    truth = system.relations()
    assert truth.support_of("glass") == "right table" and truth.holding() is None


@pytest.mark.parametrize("system", [PROPERTY_LOOP], indirect=True)
def test_a_property_loop_runs_at_once_and_moves_every_condiment(system: System) -> None:
    assert _rule(system).trigger.cls == "none"
    assert system.run_until_idle(180.0)
    assert _fired(system)[:1] == [("condiments_down", 0.0)]
    assert _finished_ok(system, "condiments_down"), list(system.rules.events)
    assert system.action_log == [("pick", "mustard"), ("place", "bottom shelf")]
    truth = system.relations()
    assert truth.support_of("mustard") == "bottom shelf" and truth.holding() is None
    assert not system.rules.get("condiments_down").enabled  # once, as MARCER's `none`


@pytest.mark.parametrize("system", [ZONE_AND_TIME], indirect=True)
def test_a_zone_and_time_rule_waits_for_the_dwell(system: System) -> None:
    assert _rule(system).trigger.cls == "zone_time"
    system.advance(1.0)
    system.move_object("sponge", "dish area")
    system.advance(6.0)
    assert _fired(system) == []  # 6 s of the 8 it must stay
    system.advance(3.0)
    assert system.run_until_idle(180.0)
    (fired,) = _fired(system)
    assert fired[0] == "sponge_dwell" and 8.9 <= fired[1] <= 9.5
    assert system.action_log == [("pick", "sponge"), ("place", "left table")]
    truth = system.relations()
    assert truth.support_of("sponge") == "left table" and truth.holding() is None


@pytest.mark.parametrize("system", [AT_NINE], indirect=True)
def test_a_time_of_day_rule_checks_its_place_when_it_fires(system: System) -> None:
    assert _rule(system).trigger.cls == "time"
    system.advance(15.0)
    assert _fired(system) == [] and system.action_log == []
    system.advance(6.0)
    assert system.run_until_idle(180.0)
    assert _fired(system)[:1] == [("mustard_at_nine", 20.0)]  # 09:00 from 08:59:40
    assert system.action_log[:2] == [("pick", "mustard"), ("place", "bottom shelf")]
    assert system.relations().support_of("mustard") == "bottom shelf"
