"""Rule and trigger data: validation, defaults, descriptions and the JSON / YAML round trip."""

from __future__ import annotations

from datetime import datetime, timedelta
from pathlib import Path

import pytest

from marcer.actions import Action
from marcer.planning.goals import parse_goal
from marcer.rules import (
    NoTrigger,
    Repeat,
    Rule,
    RuleMonitor,
    RuleStore,
    TimeTrigger,
    ZoneTimeTrigger,
    ZoneTrigger,
    default_repeat,
    trigger_from_json,
)
from marcer.scene.graph import SceneGraph
from tests.rules.conftest import Driver

TRIGGERS = [NoTrigger(), TimeTrigger(after_s=30), TimeTrigger(every_s=600),
            TimeTrigger(at="09:00", weekdays=(4, 0)), ZoneTrigger("zone 1", what="cheezit"),
            ZoneTrigger("dish area", category="snacks"), ZoneTrigger("top shelf"),
            ZoneTimeTrigger("left table", what="pringles", seconds=300)]


@pytest.mark.parametrize("trigger", TRIGGERS)
def test_trigger_json_round_trip(trigger: object) -> None:
    data = trigger.to_json()  # type: ignore[attr-defined]
    assert {"class", "where", "seconds"} <= set(data)
    assert trigger_from_json(data) == trigger


@pytest.mark.parametrize("kwargs", [{}, {"after_s": 1, "every_s": 2}, {"every_s": 0},
                                    {"after_s": -1}, {"at": "25:00"}, {"at": "9am"},
                                    {"every_s": 5, "weekdays": (1,)},
                                    {"at": "09:00", "weekdays": (7,)}])
def test_bad_time_triggers(kwargs: dict[str, object]) -> None:
    with pytest.raises(ValueError):
        TimeTrigger(**kwargs)  # type: ignore[arg-type]


def test_bad_zone_triggers_and_rules() -> None:
    with pytest.raises(ValueError):
        ZoneTrigger("")
    with pytest.raises(ValueError):
        ZoneTrigger("zone 1", what="cheezit", category="snacks")
    with pytest.raises(ValueError):
        ZoneTimeTrigger("zone 1", seconds=-1)
    with pytest.raises(ValueError):
        Rule("empty", NoTrigger())
    with pytest.raises(ValueError):
        trigger_from_json({"class": "sometimes"})


def test_defaults_and_descriptions() -> None:
    assert default_repeat(NoTrigger()) == Repeat.ONCE
    assert default_repeat(TimeTrigger(after_s=5)) == Repeat.ONCE
    assert default_repeat(TimeTrigger(every_s=5)) == Repeat.EVERY_TIME
    assert default_repeat(ZoneTrigger("zone 1")) == Repeat.EVERY_TIME
    assert TimeTrigger(every_s=600).describe() == "every 10 minutes"
    assert TimeTrigger(at="09:00", weekdays=(0, 4)).describe() == "every Mon, Fri at 09:00"
    assert ZoneTimeTrigger("left table", what="pringles", seconds=300).describe() == (
        "when the pringles has been in left table for 5 minutes")
    rule = Rule("r", ZoneTrigger("zone 1", category="snacks"),
                actions=(Action("pick", "cheezit"), Action("place", "top shelf")))
    assert rule.describe() == ("when a snacks is put in zone 1, pick cheezit, then place "
                               "top shelf")
    assert Rule("r", NoTrigger(), actions=(Action("wave"),), repeat="every_time").repeat == (  # type: ignore[arg-type]
        Repeat.EVERY_TIME)


def test_rule_json_round_trip() -> None:
    rule = Rule("cheezit_up", ZoneTrigger("zone 2", what="cheezit"),
                source="def cheezit_up(self):\n    self.stack('cheezit', 'top shelf')\n",
                actions=(Action("pick", "cheezit"), Action("place", "top shelf", xy=(0.1, 0.6)),
                         Action("achieve", goal=parse_goal("on(cheezit, top shelf)"))),
                utterance="when the cheezit is in zone 2 move it to the top shelf",
                description="Move the cheezit to the top shelf when it is in zone 2.",
                enabled=False, order=3, created_s=1.5, fired_s=9.0, fire_count=2,
                extra={"approved_by": "person"})
    assert Rule.from_json(rule.to_json()) == rule


def test_restart_with_an_earlier_clock_pulls_timers_back(tmp_path: Path,
                                                         kitchen: SceneGraph) -> None:
    start = datetime(2026, 12, 14, 8, 0)
    with RuleStore(tmp_path / "r.sqlite3") as store:
        m = RuleMonitor(store)
        m.add(Rule("tidy", TimeTrigger(every_s=60), actions=(Action("wave"),)))
        Driver(m, kitchen, start=start + timedelta(hours=2), step_s=1.0).run(90.0)
    with RuleStore(tmp_path / "r.sqlite3") as store:
        m = RuleMonitor(store)  # saved: next at 10:02; the new session starts at 08:00 again
        fired = Driver(m, kitchen, start=start, step_s=1.0).run(61.0)
        assert [round(f.time_s) for f in fired] == [60]
