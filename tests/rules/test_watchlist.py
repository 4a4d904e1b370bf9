"""The Watchlist never leaves out a rule that would fire or change, and a tick looks only at
the rules it names (so 10 000 rules waiting on timers cost almost nothing)."""

from __future__ import annotations

import copy
import random
from datetime import datetime, timedelta

import pytest

from marcer.actions import Action
from marcer.rules import (
    NoTrigger,
    Rule,
    RuleMonitor,
    TimeTrigger,
    Trigger,
    ZoneTimeTrigger,
    ZoneTrigger,
)
from marcer.rules import ticking as ticking_module
from marcer.rules.timers import RuleState, SceneView, Watchlist, day_seconds, due
from marcer.scene.graph import SceneGraph
from tests.rules.conftest import put

PLACES = ["zone 1", "zone 2", "left table", "right table", "dish area", "top shelf"]
OBJECTS = ["bottle", "cheezit", "glass", "mustard", "pringles", "sponge"]


def _trigger(rng: random.Random) -> Trigger:
    kind = rng.randrange(7)
    where = rng.choice(PLACES)
    if kind == 0:
        return ZoneTrigger(where, what=rng.choice(OBJECTS))
    if kind == 1:
        return ZoneTrigger(where, category=rng.choice(["yellow", "red", "bottle"]))
    if kind == 2:
        return ZoneTimeTrigger(where, seconds=rng.choice([0.5, 2.0, 7.0]))
    if kind == 3:
        return TimeTrigger(every_s=rng.choice([0.7, 3.0, 11.0]))
    if kind == 4:
        return TimeTrigger(after_s=rng.uniform(0.1, 9.0))
    if kind == 5:
        return TimeTrigger(at=f"08:{rng.randrange(3):02d}")
    return NoTrigger()


@pytest.mark.parametrize("seed", range(4))
def test_rules_left_out_would_do_nothing(kitchen: SceneGraph, seed: int) -> None:
    rng = random.Random(seed)
    triggers = {f"r{i}": _trigger(rng) for i in range(60)}
    states = {n: RuleState() for n in triggers}
    enabled = set(triggers)
    watch: Watchlist[str] = Watchlist()
    for name, trig in triggers.items():
        watch.watch(name, trig)
    start = datetime(2026, 12, 14, 7, 59, 50)
    for k in range(1500):
        if k % 23 == 0:
            put(kitchen, rng.choice(OBJECTS), rng.choice(PLACES))
        if k % 41 == 0:  # a person turns a rule off, or back on with a fresh phase
            name = rng.choice(sorted(triggers))
            if name in enabled:
                enabled.discard(name)
                watch.unwatch(name)
            else:
                enabled.add(name)
                states[name] = RuleState()
                watch.watch(name, triggers[name])
        t = day_seconds(start + timedelta(seconds=k * 0.1))
        view = SceneView(kitchen)
        named = watch.candidates(t, view)
        assert named <= enabled
        for name in sorted(enabled - named):
            st = states[name]
            before = copy.deepcopy(st)
            assert due(triggers[name], st, t, view) == (None, False), name
            assert st.to_json() == before.to_json(), name
        for name in sorted(named):
            due(triggers[name], states[name], t, view)
            watch.settle(name, triggers[name], states[name])


def test_a_tick_looks_only_at_rules_that_can_fire(kitchen: SceneGraph,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    m = RuleMonitor()
    for i in range(1000):
        trig: Trigger = (TimeTrigger(every_s=60.0 + i) if i % 2
                         else ZoneTrigger("zone 1", what=OBJECTS[i % len(OBJECTS)]))
        m.add(Rule(f"r{i}", trig, actions=(Action("wave"),)))
    looked: list[str] = []

    def counting_due(trig: Trigger, st: RuleState, t: float,
                     view: SceneView) -> tuple[tuple[str, ...] | None, bool]:
        looked.append(repr(trig))
        return due(trig, st, t, view)

    monkeypatch.setattr(ticking_module, "due", counting_due)  # the tick lives in ticking.py
    now = datetime(2026, 12, 14, 8, 0)
    m.tick(0.0, now, kitchen)
    assert len(looked) == 1000  # the first look: every timer is set, every zone baselined
    looked.clear()
    for k in range(1, 100):
        m.tick(k / 240, now + timedelta(seconds=k / 240), kitchen)
    assert looked == []
    put(kitchen, "cheezit", "zone 1")  # only the rules watching the cheezit in zone 1
    m.tick(0.5, now + timedelta(seconds=0.5), kitchen)
    assert len(looked) == sum(1 for i in range(0, 1000, 2) if OBJECTS[i % 6] == "cheezit")
