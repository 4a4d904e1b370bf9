"""The rule loop on physics ground truth: a person moves objects in the simulator, mocap
perceives them, the scene graph updates, and the monitor fires the scenario's rules."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from marcer.config import Settings
from marcer.perception.mocap import MocapPerception
from marcer.rules import Firing, Rule, RuleMonitor, TimeTrigger, ZoneTimeTrigger, ZoneTrigger
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.system import System
from tests.conftest import SCENES

PERCEIVE_S = 0.1


@pytest.fixture
def system() -> Iterator[System]:
    # 08:59:20 rather than the scenario's 08:58: the same edge, 80 fewer simulated seconds.
    sys_ = System(load_scene(SCENES / "kitchen.yaml"),
                  Settings(start_time="2026-12-14 08:59:20"))
    yield sys_
    sys_.close()


class Loop:
    """System time, perception into the scene graph, and the monitor, as System.tick will."""

    def __init__(self, system: System, monitor: RuleMonitor):
        self.system = system
        self.monitor = monitor
        self.graph = SceneGraph(system.spec, layout=system.layout)
        self.eyes = MocapPerception(system.world)
        self.fired: list[tuple[float, Firing]] = []

    def wait(self, seconds: float) -> list[Firing]:
        """Advance in perception-sized steps; every dispatched firing finishes at once."""
        out = []
        for _ in range(round(seconds / PERCEIVE_S)):
            self.system.advance(PERCEIVE_S)
            self.graph.update(self.eyes.detect(), self.system.clock.sim_s)
            for f in self.monitor.tick(self.system.clock.sim_s, self.system.clock.now,
                                       self.graph, busy=False):
                out.append(f)
                self.fired.append((self.system.clock.sim_s, f))
                self.monitor.finished(f.id)
        return out


def test_zone_rule_scenario(system: System) -> None:
    """zone_rule.yaml: the cheezit is moved into zone 2 and the rule fires."""
    m = RuleMonitor()
    m.add(Rule("cheezit_to_top_shelf", ZoneTrigger("zone 2", what="cheezit"),
               source="def cheezit_to_top_shelf(self):\n    if self.check_condition():\n"
                      "        self.pick('cheezit')\n        self.place('top shelf')\n"))
    loop = Loop(system, m)
    assert loop.wait(5.0) == []
    system.move_object("cheezit", "zone 2")
    fired = loop.wait(1.0)
    assert [[a.to_json() for a in f.actions] for f in fired] == [
        [["pick", "cheezit"], ["place", "top shelf"]]]
    assert loop.wait(5.0) == []


def test_timed_and_dwell_rules_scenario(system: System) -> None:
    """timed_rules.yaml and dwell_rule_feedback.yaml, with the rules added through the API."""
    m = RuleMonitor()
    m.add(Rule("mustard_later", TimeTrigger(after_s=30),
               source="def mustard_later(self):\n    self.pick('mustard')\n"
                      "    self.place('bottom shelf')\n"))
    m.add(Rule("glass_at_9", TimeTrigger(at="09:00"),
               source="def glass_at_9(self):\n    self.stack('glass', 'top shelf')\n"))
    m.add(Rule("dish_area", ZoneTimeTrigger("dish area", seconds=15),
               source="def dish_area(self):\n    for obj in self.objects_in('dish area'):\n"
                      "        self.pick(obj)\n        self.place('bottom shelf')\n"))
    loop = Loop(system, m)
    loop.wait(1.0)
    system.move_object("sponge", "dish area")
    loop.wait(45.0)
    when = {f.rule: round(t, 1) for t, f in loop.fired}
    assert set(when) == {"mustard_later", "glass_at_9", "dish_area"}
    assert 30.0 <= when["mustard_later"] <= 30.2
    assert 40.0 <= when["glass_at_9"] <= 40.2  # 09:00 from a start at 08:59:20
    assert 16.0 <= when["dish_area"] <= 16.3  # moved at 1 s, then 15 s in the area
    dish = next(f for _, f in loop.fired if f.rule == "dish_area")
    assert [a.to_json() for a in dish.actions] == [["pick", "sponge"], ["place", "bottom shelf"]]
