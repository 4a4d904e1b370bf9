"""The Rule Monitor on the kitchen scene graph: every trigger class fires exactly on its edge,
priorities order the queue, nothing fires twice while queued or running, all is logged."""

from __future__ import annotations

from datetime import datetime

import pytest

from marcer.actions import Action
from marcer.errors import ErrorCode
from marcer.rules import (
    EventKind,
    NoTrigger,
    Repeat,
    Rule,
    RuleMonitor,
    TimeTrigger,
    UnsafeRuleError,
    ZoneTimeTrigger,
    ZoneTrigger,
)
from marcer.scene.graph import SceneGraph
from tests.rules.conftest import Driver, put

CHEEZIT_SRC = '''
def cheezit_to_top_shelf(self):
    if self.check_condition():
        self.pick('cheezit')
        self.place('top shelf')
'''
DISH_SRC = '''
def dish_area_to_bottom_shelf(self):
    for obj in self.objects_in('dish area'):
        self.pick(obj)
        self.place('bottom shelf')
'''


def _move(name: str, obj: str, to: str) -> str:
    return f"def {name}(self):\n    self.pick('{obj}')\n    self.place('{to}')\n"


def _kinds(m: RuleMonitor, rule: str | None = None) -> list[str]:
    return [str(e.kind) for e in m.events if rule is None or e.rule == rule]


def test_zone_rule_fires_when_the_cheezit_enters_zone_2(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("cheezit_to_top_shelf", ZoneTrigger("zone 2", what="cheezit"),
               source=CHEEZIT_SRC, utterance="when the cheezit is in zone 2, move it to the "
               "top shelf"))
    d = Driver(m, kitchen)
    assert d.run(5.0) == []
    put(kitchen, "mustard", "zone 2")  # another object entering does not count
    assert d.run(1.0) == []
    put(kitchen, "cheezit", "zone 2")
    fired = d.tick()
    assert len(fired) == 1 and fired[0].subjects == ("cheezit",)
    assert [a.to_json() for a in fired[0].actions] == [["pick", "cheezit"], ["place", "top shelf"]]
    m.finished(fired[0].id)
    assert d.run(5.0) == []  # still inside: no new edge
    put(kitchen, "cheezit", "left table")
    assert d.run(1.0) == []
    put(kitchen, "cheezit", "zone 2")  # every time: re-entering fires again
    assert len(d.run(1.0)) == 1
    assert m.get("cheezit_to_top_shelf").fire_count == 2
    assert _kinds(m).count("fired") == 2 and "finished" in _kinds(m)


def test_zone_rule_does_not_fire_for_an_object_already_inside(kitchen: SceneGraph) -> None:
    put(kitchen, "cheezit", "zone 2")
    m = RuleMonitor()
    m.add(Rule("c", ZoneTrigger("zone 2", what="cheezit"), source=CHEEZIT_SRC))
    assert Driver(m, kitchen).run(2.0) == []


def test_zone_rule_by_category_and_anything(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("snacks", ZoneTrigger("zone 1", category="snacks"), actions=_acts("wave")))
    m.add(Rule("anything", ZoneTrigger("dish area"), actions=_acts("ready")))
    d = Driver(m, kitchen)
    d.tick()
    put(kitchen, "bottle", "zone 1")  # not a snack
    assert d.run(0.5) == []
    put(kitchen, "pringles", "zone 1")
    put(kitchen, "glass", "dish area")
    fired = d.run(0.5)
    assert [(f.rule, f.subjects) for f in fired] == [("snacks", ("pringles",)),
                                                     ("anything", ("glass",))]


def test_delay_rule_fires_once_after_30_seconds(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("mustard_later", TimeTrigger(after_s=30), source=_move("mustard_later", "mustard",
                                                                       "bottom shelf")))
    d = Driver(m, kitchen)
    assert d.run(29.9) == []
    fired = d.run(0.2)
    assert len(fired) == 1 and 29.99 <= fired[0].time_s <= 30.01
    assert d.run(120.0) == []
    rule = m.get("mustard_later")
    assert rule.repeat == Repeat.ONCE and not rule.enabled and m.enabled_count() == 0


def test_every_day_at_9_am_with_a_settable_start(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("glass_up", TimeTrigger(at="09:00"), source=_move("glass_up", "glass",
                                                                  "top shelf")))
    d = Driver(m, kitchen, start=datetime(2026, 12, 14, 8, 58), step_s=0.5)
    assert d.run(119.5) == []
    fired = d.run(1.0)
    assert len(fired) == 1 and abs(fired[0].time_s - 120.0) < 1e-6
    d.step_s = 30.0  # coarser steps for the next two days
    d.ticks = round(d.clock.sim_s / d.step_s)
    fired = d.run(2 * 86400.0 + 60.0)
    assert [round(f.time_s) for f in fired] == [120 + 86400, 120 + 2 * 86400]


def test_time_of_day_on_weekdays_only(kitchen: SceneGraph) -> None:
    start = datetime(2026, 12, 14, 8, 0)
    day = start.weekday()
    m = RuleMonitor()
    m.add(Rule("tomorrow", TimeTrigger(at="09:00", weekdays=((day + 1) % 7,)),
               actions=_acts("wave")))
    d = Driver(m, kitchen, start=start, step_s=60.0)
    fired = d.run(3 * 86400.0)
    assert [round(f.time_s) for f in fired] == [3600 + 86400]


def test_zone_time_rule_after_15_seconds_in_the_dish_area(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("dish_area_to_bottom_shelf", ZoneTimeTrigger("dish area", seconds=15),
               source=DISH_SRC))
    d = Driver(m, kitchen)
    d.tick()
    put(kitchen, "sponge", "dish area")
    assert d.run(8.0) == []
    put(kitchen, "sponge", "right table")  # left before 15 s: the stay starts again
    d.tick()
    put(kitchen, "sponge", "dish area")
    assert d.run(14.9) == []
    fired = d.run(0.2)
    assert len(fired) == 1 and fired[0].subjects == ("sponge",)
    assert [a.to_json() for a in fired[0].actions] == [["pick", "sponge"],
                                                       ["place", "bottom shelf"]]
    assert d.run(60.0) == []  # one firing per stay


@pytest.mark.parametrize(("every_s", "expected"), [(60.0, 10), (600.0, 1), (45.0, 13)])
def test_periodic_rule_over_10_simulated_minutes(kitchen: SceneGraph, every_s: float,
                                                 expected: int) -> None:
    m = RuleMonitor()
    m.add(Rule("tidy", TimeTrigger(every_s=every_s), actions=_acts("wave")))
    d = Driver(m, kitchen, step_s=1.0 / 240.0)
    fired = d.run(600.0 + 1.0 / 240.0)
    assert len(fired) == expected
    assert [round(f.time_s, 3) for f in fired] == [every_s * (k + 1) for k in range(expected)]


def test_reorder_changes_which_simultaneous_rule_runs_first(kitchen: SceneGraph) -> None:
    def first(order: list[str]) -> list[str]:
        m = RuleMonitor()
        m.add(Rule("a", ZoneTrigger("zone 2", what="cheezit"), actions=_acts("wave")))
        m.add(Rule("b", ZoneTrigger("zone 2", category="food"), actions=_acts("ready")))
        for pos, name in enumerate(order):
            m.reorder(name, pos)
        g = SceneGraph(kitchen.spec)
        d = Driver(m, g)
        d.tick()
        put(g, "cheezit", "zone 2")
        now = d.tick()
        assert len(now) == 1 and [f.rule for f in m.pending()] == order[1:]
        m.finished(now[0].id)
        return [now[0].rule] + [f.rule for f in d.run(0.1)]

    assert first(["a", "b"]) == ["a", "b"]
    assert first(["b", "a"]) == ["b", "a"]


def test_no_double_firing_while_queued_or_running(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("often", TimeTrigger(every_s=1.0), actions=_acts("wave")))
    d = Driver(m, kitchen, step_s=0.25)
    got = d.run(1.25, finish=False)
    assert len(got) == 1
    assert d.run(5.0, finish=False) == []  # running: later periods are skipped, not queued
    assert m.pending() == [] and m.running is not None
    assert _kinds(m).count("skipped") == 5
    m.finished(got[0].id)
    assert len(d.run(1.0)) == 1


def test_busy_robot_queues_in_priority_order(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("low", TimeTrigger(after_s=1.0), actions=_acts("wave")))
    m.add(Rule("high", TimeTrigger(after_s=2.0), actions=_acts("ready")), position=0)
    d = Driver(m, kitchen, step_s=0.5)
    assert d.run(3.0, busy=True) == []
    assert [f.rule for f in m.pending()] == ["high", "low"]
    first = d.tick()
    assert [f.rule for f in first] == ["high"]
    assert d.tick() == []  # one action list at a time
    m.finished(first[0].id)
    assert [f.rule for f in d.tick()] == ["low"]


def test_none_trigger_runs_once_now(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("hello", NoTrigger(), source="def hello(self):\n    self.wave()\n"))
    d = Driver(m, kitchen)
    assert [f.rule for f in d.run(2.0)] == ["hello"]
    assert not m.get("hello").enabled


def test_failures_and_empty_programs_are_events(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    m.add(Rule("bad", NoTrigger(), source="def bad(self):\n    self.pick('unicorn')\n"))
    m.add(Rule("idle", NoTrigger(), source="def idle(self):\n    if self.holding():\n"
               "        self.open_hand()\n"))
    m.add(Rule("ok", NoTrigger(), actions=_acts("wave")))
    d = Driver(m, kitchen)
    fired = d.tick()
    assert [f.rule for f in fired] == ["ok"]
    failed = [e for e in m.events if e.kind == EventKind.FAILED]
    assert failed[0].rule == "bad" and failed[0].error == ErrorCode.UNKNOWN_OBJECT
    assert [e.detail for e in m.events if e.rule == "idle" and e.kind == "finished"] == [
        "nothing to do"]
    m.finished(fired[0].id, ErrorCode.GRASP_FAILED)
    assert m.events[-1].kind == EventKind.FAILED and m.events[-1].error == "GRASP_FAILED"
    drained = m.drain_events()
    assert drained and m.drain_events() == []


def test_manage_rules(kitchen: SceneGraph) -> None:
    m = RuleMonitor()
    with pytest.raises(UnsafeRuleError):
        m.add(Rule("evil", NoTrigger(), source="import os"))
    m.add(Rule("a", TimeTrigger(every_s=1.0), actions=_acts("wave"),
               description="wave every second"))
    m.add(Rule("b", ZoneTrigger("zone 1", what="cheezit"), source=CHEEZIT_SRC))
    with pytest.raises(ValueError):
        m.add(Rule("a", NoTrigger(), actions=_acts("wave")))
    assert m.describe("a") == "wave every second"
    assert "when the cheezit is put in zone 1" in m.describe("b")
    m.rename("a", "waver")
    assert [r.name for r in m.rules()] == ["waver", "b"]
    m.reorder("b", 0)
    assert [(r.name, r.order) for r in m.rules()] == [("b", 0), ("waver", 1)]
    d = Driver(m, kitchen, step_s=0.5)
    d.run(1.5, busy=True)
    assert [f.rule for f in m.pending()] == ["waver"]
    m.disable("waver")
    assert m.pending() == [] and _kinds(m, "waver")[-2:] == ["dropped", "disabled"]
    assert d.run(3.0) == []
    m.enable("waver")
    assert len(d.run(1.5)) == 1
    m.remove("b")
    assert "b" not in m and len(m) == 1
    with pytest.raises(KeyError):
        m.get("b")


def _acts(*ops: str) -> tuple[Action, ...]:
    return tuple(Action(op) for op in ops)
