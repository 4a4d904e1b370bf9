"""kill -9 of a real `marcer demo` mid-motion and mid-approval, then a restart on the same
data directory: what was saved comes back, the cut-off firing is failed (not replayed, not
lost) and the unanswered draft is reported as dropped."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.reliability.demo_process import DemoProcess, query, rules_cli, wait_for

pytestmark = pytest.mark.slow
STACK = "in 1 second, wave"
SLOW = 0.5
"""Simulated seconds per wall second in the first run: the wave lasts long enough in wall
time for the draft and the kill to land inside it on a busy machine."""


def _rule_count(data_dir: Path) -> int:
    return len(query(data_dir, "SELECT name FROM rules"))


def _add_rule(demo: DemoProcess, text: str) -> None:
    before = _rule_count(demo.data_dir)
    demo.say(text)
    wait_for("the draft", lambda: "Shall I add this rule?" in demo.page_text())
    demo.approve()
    wait_for("the rule in the store", lambda: _rule_count(demo.data_dir) > before)


def _events(data_dir: Path, rule: str) -> list[tuple[str, int | None, str | None]]:
    return query(data_dir, "SELECT kind, firing, error FROM events WHERE rule=? ORDER BY id",
                 rule)


def test_kill_mid_motion_and_mid_approval_then_restart(tmp_path: Path) -> None:
    demo = DemoProcess(tmp_path, speed=SLOW)
    try:
        _add_rule(demo, "every 10 minutes, wave")
        _add_rule(demo, "every 20 minutes, wave")
        demo.say("switch off the second rule")
        wait_for("the rule off", lambda: not rules_cli(tmp_path, "list")["rules"][1]["enabled"])
        demo.say("put rule 2 first")
        wait_for("the order", lambda: query(tmp_path, "SELECT name FROM rules WHERE position=0")
                 != query(tmp_path, "SELECT name FROM rules WHERE position=1") and
                 not rules_cli(tmp_path, "list")["rules"][0]["enabled"])
        demo.ui.send(demo.ui.find("GuiButtonMessage", "New zone"), True)
        zones_file = tmp_path / "zones.json"
        wait_for("the zone saved", lambda: zones_file.exists())
        saved_zones = json.loads(zones_file.read_text())
        _add_rule(demo, STACK)
        stack = rules_cli(tmp_path, "list")["rules"][-1]["name"]
        wait_for("the stack rule dispatched",
                 lambda: ("dispatched", ) in [(k,) for k, _, _ in _events(tmp_path, stack)])
        demo.say("every 5 minutes, wave")  # a draft, never answered
        wait_for("the second draft", lambda: query(
            tmp_path, "SELECT value FROM meta WHERE key='pending_draft'"))
        # The kill must land mid-motion: the page shows the dispatch a refresh after the store.
        wait_for("the page to show the robot busy",
                 lambda: "**State:** IDLE" not in demo.page_text())
        before = rules_cli(tmp_path, "list")["rules"]
        phases = dict(query(tmp_path, "SELECT name, data FROM rule_state"))
        draft = query(tmp_path, "SELECT value FROM meta WHERE key='pending_draft'")[0][0]
    finally:
        demo.kill()
    firing = [f for k, f, _ in _events(tmp_path, stack) if k == "fired"]
    assert len(firing) == 1 and "finished" not in [k for k, _, _ in _events(tmp_path, stack)]

    demo = DemoProcess(tmp_path)
    try:
        page: str = wait_for("the restart report", lambda: next(
            (t for t in [demo.page_text()] if "dropped" in t), None))
        assert f"rule {stack}" in page and f"rule {draft}" in page
        after = rules_cli(tmp_path, "list")["rules"]
        keep = ("name", "order", "enabled", "trigger", "source")
        assert [{k: r[k] for k in keep} for r in after] == [{k: r[k] for k in keep}
                                                              for r in before]
        for name, data in phases.items():
            saved = json.loads(data)["next_due_t"]
            if saved is not None:  # a timer keeps its phase; it does not start a new period
                now = json.loads(dict(query(tmp_path, "SELECT name, data FROM rule_state"))[name])
                # The clock starts on a whole second, so a phase may come back up to 1 s
                # earlier; a restarted period would lie the restart's seconds later.
                assert saved - 1.0 <= now["next_due_t"] <= saved, (name, now, saved)
        assert json.loads(zones_file.read_text()) == saved_zones
        zone_names = [z["name"] for z in saved_zones["blocks"]] if "blocks" in saved_zones \
            else [z["name"] for zs in saved_zones.values() for z in zs]
        dropdown = demo.ui.gui[demo.ui.find("GuiDropdownMessage", "Zone")]["props"]["options"]
        assert set(zone_names) <= set(dropdown)
        events = _events(tmp_path, stack)
        assert [k for k, _, _ in events].count("fired") == 1  # not replayed
        assert ("failed", firing[0], "PREEMPTED") in events  # not lost
        dropped = query(tmp_path, "SELECT kind FROM events WHERE rule=? AND kind='dropped'",
                        draft)
        assert dropped == [("dropped",)]
        assert not query(tmp_path, "SELECT value FROM meta WHERE key='pending_draft'")
        # The next command still works: the robot moves for it.
        demo.say("wave")
        wait_for("the robot moving", lambda: "**State:** IDLE" not in demo.page_text())
    finally:
        demo.stop()
