"""MARCER's rule API: check_condition sentences, self.object_list, argument forms, and MARCER
rule files in (triggers inferred, descriptions made) and out again."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from marcer.actions import Action
from marcer.cli import main
from marcer.errors import ErrorCode
from marcer.rules import NoTrigger, TimeTrigger, ZoneTimeTrigger, ZoneTrigger, run, validate
from marcer.rules.marcer_api import (
    SLOT,
    ConditionError,
    ConditionKind,
    kind_of,
    object_names,
    parse_condition,
    place_name,
)
from marcer.rules.marcer_file import RuleFileError, read_rules, split_functions, write_rules
from marcer.rules.model import Repeat
from marcer.scene.graph import SceneGraph
from tests.conftest import ROOT, SCENES
from tests.rules.conftest import put

KITCHEN = str(SCENES / "kitchen.yaml")

EXAMPLE = ROOT / "examples" / "rules" / "marcer_kitchen.py"
MARCER_FILE = EXAMPLE.read_text()
"""The README's example: the issue's rule, a property loop, a zone + time and a timed rule."""
SOURCES = {f.name: f.source for f in split_functions(MARCER_FILE, str(EXAMPLE))}
ISSUE_EXAMPLE = SOURCES["tidy_cup"]
PROPERTY_LOOP = SOURCES["condiments_down"]
ZONE_AND_TIME = SOURCES["sponge_dwell"]
AT_NINE = SOURCES["mustard_at_nine"]
CONDITIONS = Path(__file__).with_name("marcer_conditions.yaml")
PLACE_LINE = next(i for i, line in enumerate(MARCER_FILE.splitlines(), 1)
                  if "'table on the right'" in line)


def _actions(source: str, graph: SceneGraph, trigger: object = None) -> list[list[str]]:
    result = run(validate(source), graph, trigger)  # type: ignore[arg-type]
    assert result.ok, result.failure
    return [a.to_json() for a in result.actions]


@pytest.mark.parametrize(("text", "kind", "want"), [
    ("cup is in zone 2", "location", (ConditionKind.LOCATION, "cup", "zone 2", None)),
    ("The cup is on the table on the right.", None,
     (ConditionKind.LOCATION, "cup", "table on the right", None)),
    ("there is a bottle in zone 1", "zone", (ConditionKind.LOCATION, "bottle", "zone 1", None)),
    ("anything is in zone 1", "location", (ConditionKind.LOCATION, None, "zone 1", None)),
    ("sponge has been in the dish area for 2 minutes", None,
     (ConditionKind.LOCATION, "sponge", "dish area", 120.0)),
    (f"{SLOT} is snack", "property", (ConditionKind.PROPERTY, SLOT, None, "snack")),
    ("the glass is a cup", "category", (ConditionKind.PROPERTY, "glass", None, "cup")),
    ("the time is 9 am", "time", (ConditionKind.TIME, None, None, "09:00")),
    ("it is half past nine", None, (ConditionKind.TIME, None, None, "09:30")),
    ("at 7:15 pm", "time", (ConditionKind.TIME, None, None, "19:15")),
    ("cup in zone 2", "zone_time", (ConditionKind.LOCATION, "cup", "zone 2", None)),
])
def test_condition_sentences(text: str, kind: str | None,
                             want: tuple[ConditionKind, str | None, str | None, object]) -> None:
    c = parse_condition(text, kind_of(kind) if kind else None)
    last = c.seconds if c.kind is ConditionKind.LOCATION else c.prop or c.at
    assert (c.kind, c.subject, c.place, last) == want


@pytest.mark.parametrize(("text", "kind"), [
    ("cup is in zone 2", "time"), ("the time is teatime", "time"), ("cup", None),
    ("cup is not snack", "property"), ("", None), ("zone 2", "location"),
])
def test_sentences_that_do_not_read_as_their_kind(text: str, kind: str | None) -> None:
    with pytest.raises(ConditionError):
        parse_condition(text, kind_of(kind) if kind else None)
    with pytest.raises(ConditionError, match="not one of"):
        kind_of("teleport")


def test_the_issue_example_runs_on_the_scene(kitchen: SceneGraph) -> None:
    assert _actions(ISSUE_EXAMPLE, kitchen) == []
    put(kitchen, "glass", "zone 2")
    # "cup" is the glass's kind; "table on the right" is the right table's words.
    assert _actions(ISSUE_EXAMPLE, kitchen) == [["pick", "glass"], ["place", "right table"]]


def test_a_property_loop_over_the_object_list(kitchen: SceneGraph) -> None:
    src = PROPERTY_LOOP.replace("condiment", "snack")
    assert _actions(src, kitchen) == [["pick", "cheezit"], ["place", "bottom shelf"],
                                      ["pick", "pringles"], ["place", "bottom shelf"]]
    listed = "def r(self):\n    for o in self.object_list:\n        self.move_to(o)\n"
    assert [a[1] for a in _actions(listed, kitchen)] == sorted(kitchen.objects())


def test_argument_forms_resolve_like_the_parser(kitchen: SceneGraph) -> None:
    src = ("def r(self):\n    self.pick('the water bottle')\n    self.pour('cup')\n"
           "    self.place('the table on the left')\n    self.move_to('the top shelf')\n"
           "    self.open_hand()\n    self.close_hand()\n    self.wave()\n    self.ready()\n")
    assert _actions(src, kitchen) == [
        ["pick", "bottle"], ["pour", "glass"], ["place", "left table"], ["move_to", "top shelf"],
        ["open_hand"], ["close_hand"], ["wave"], ["ready"]]
    two = run(validate("def r(self):\n    self.pick('snack')\n"), kitchen).failure
    assert two is not None and two.code is ErrorCode.AMBIGUOUS_REFERENCE
    assert "cheezit, pringles" in two.detail
    none = run(validate("def r(self):\n    self.pick('unicorn')\n"), kitchen).failure
    assert none is not None and none.code is ErrorCode.UNKNOWN_OBJECT


def test_time_and_dwell_conditions_follow_the_trigger(kitchen: SceneGraph) -> None:
    # A time condition is true when the rule fires at that time: its program runs then.
    assert _actions(AT_NINE, kitchen, TimeTrigger(at="09:00")) == [
        ["pick", "mustard"], ["place", "bottom shelf"]]
    assert _actions(AT_NINE, kitchen, TimeTrigger(at="10:00")) == []
    assert _actions(AT_NINE, kitchen, None) == []
    put(kitchen, "mustard", "left table")
    assert _actions(AT_NINE, kitchen, TimeTrigger(at="09:00")) == []
    # The dwell is the zone_time trigger's to wait for; the sponge must still be there.
    trig = ZoneTimeTrigger("dish area", what="sponge", seconds=8)
    assert _actions(ZONE_AND_TIME, kitchen, trig) == []
    put(kitchen, "sponge", "dish area")
    assert _actions(ZONE_AND_TIME, kitchen, trig) == [["pick", "sponge"],
                                                     ["place", "left table"]]


def test_a_marcer_file_becomes_rules_with_inferred_triggers(kitchen: SceneGraph) -> None:
    rules = {r.name: r for r in read_rules(MARCER_FILE, "mine.py", kitchen)}
    assert list(rules) == ["tidy_cup", "condiments_down", "sponge_dwell", "mustard_at_nine"]
    assert rules["tidy_cup"].trigger == ZoneTrigger("zone 2", category="cup")
    assert rules["condiments_down"].trigger == NoTrigger()
    assert rules["condiments_down"].repeat is Repeat.ONCE
    assert rules["sponge_dwell"].trigger == ZoneTimeTrigger("dish area", what="sponge",
                                                            seconds=8.0)
    assert rules["mustard_at_nine"].trigger == TimeTrigger(at="09:00")
    assert {n: r.description for n, r in rules.items()} == {
        "tidy_cup": "When a cup is in zone 2, I will move it to the table on the right.",
        "condiments_down": "Right now, I will move each condiment to the bottom shelf.",
        "sponge_dwell": "When the sponge has been in the dish area for 8 seconds, I will "
                        "move it to the table on the left.",
        "mustard_at_nine": "Every day at 9 am, if mustard is on the table on the right, I "
                           "will move it to the bottom shelf.",
    }
    assert rules["tidy_cup"].source == ISSUE_EXAMPLE
    again = {r.name: r for r in read_rules(write_rules(list(rules.values())), "out.py",
                                           kitchen)}
    assert again == rules


def test_an_action_list_rule_exports_as_a_program(kitchen: SceneGraph) -> None:
    from marcer.rules import Rule

    rule = Rule("up", ZoneTrigger("zone 1", what="cheezit"),
                actions=(Action("pick", "cheezit"), Action("place", "top shelf", xy=(0.1, 0.6))))
    (back,) = read_rules(write_rules([rule]), "out.py", kitchen)
    assert back.trigger == rule.trigger and back.name == "up"
    put(kitchen, "cheezit", "zone 1")
    assert run(validate(back.source), kitchen).actions == rule.actions


@pytest.mark.parametrize(("text", "line", "function", "reason"), [
    ("def r(self):\n    self.wave(\n", 2, None, "syntax error"),
    ("import os\n\ndef r(self):\n    self.wave()\n", 1, None, "import is not allowed"),
    ("x = 1\n", 1, None, "assignment"),
    ("", 1, None, "no rule functions"),
    ("def r(self):\n    self.wave()\n\n\ndef s(self):\n    open('x')\n", 6, "s", "open"),
    ("def r(self):\n    self.wave()\n\n\ndef r(self):\n    self.wave()\n", 5, "r", "second"),
    ("def r(self):\n    if self.check_condition('cup is in the moon', type='location'):\n"
     "        self.wave()\n", 2, "r", "no place 'moon'"),
    ("def r(self):\n    if self.check_condition('unicorn is in zone 1', type='location'):\n"
     "        self.wave()\n", 2, "r", "no object 'unicorn'"),
    ("def r(self):\n    self.pick('snack')\n", 2, "r", "could be cheezit, pringles"),
    ("def r(self):\n    self.wave()\n    self.place('the attic')\n", 3, "r", "names nothing"),
    ("def r(self):\n    if self.check_condition('it is lunch', type='time'):\n"
     "        self.wave()\n", 2, "r", "cannot read condition"),
    ("def r(self):\n    if self.check_condition('yellow thing is in zone 1'):\n"
     "        self.wave()\n", 2, "r", "cannot watch"),
    ('# marcer: {"trigger": \n' "def r(self):\n    self.wave()\n", 1, "r", "not JSON"),
    ('# marcer: {"trigger": {"class": "sometimes"}}\n' "def r(self):\n    self.wave()\n",
     2, "r", "unknown trigger class"),
])
def test_bad_rule_files_name_the_file_line_and_function(
        kitchen: SceneGraph, text: str, line: int, function: str | None, reason: str) -> None:
    with pytest.raises(RuleFileError) as info:
        read_rules(text, "bad.py", kitchen)
    err = info.value
    assert (err.file, err.line, err.function) == ("bad.py", line, function)
    assert reason in err.reason and str(err).startswith(f"bad.py:{line}:")


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, dict[str, object]]:
    code = main(argv)
    out = capsys.readouterr().out.strip().splitlines()
    return code, json.loads(out[-1]) if out else {}


def test_check_import_export_round_trip_on_the_command_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    mine = tmp_path / "mine.py"
    mine.write_text(MARCER_FILE)
    code, out = _json(capsys, ["rules", "check", str(mine), "--json"])
    assert code == 0 and out["functions"] == ["tidy_cup", "condiments_down", "sponge_dwell",
                                              "mustard_at_nine"]
    code, out = _json(capsys, ["rules", "check", str(mine), "--scene", KITCHEN, "--json"])
    assert code == 0 and [r["trigger"]["class"] for r in out["rules"]] == [  # type: ignore
        "zone", "none", "zone_time", "time"]
    first, second = ["rules", "--data-dir", str(tmp_path / "a")], [
        "rules", "--data-dir", str(tmp_path / "b")]
    assert main([*first, "import", str(mine)]) == 2  # no scene to resolve the names in
    assert "give --scene" in capsys.readouterr().err
    code, out = _json(capsys, [*first, "import", str(mine), "--scene", KITCHEN, "--json"])
    assert code == 0 and len(out["imported"]) == 4  # type: ignore[arg-type]
    exported = tmp_path / "exported.py"
    assert main([*first, "export", str(exported), "--format", "marcer"]) == 0
    assert ISSUE_EXAMPLE in exported.read_text()
    assert main([*second, "import", str(exported), "--scene", KITCHEN]) == 0
    lists = []
    for base in (first, second):
        code, out = _json(capsys, [*base, "list", "--json"])
        lists.append([{k: r[k] for k in ("name", "trigger", "repeat", "description", "source",
                                         "enabled")} for r in out["rules"]])  # type: ignore
    assert lists[0] == lists[1] and len(lists[0]) == 4
    bad = tmp_path / "bad.py"
    bad.write_text(MARCER_FILE.replace("'table on the right'", "'table on the roof'"))
    assert main([*second, "import", str(bad), "--scene", KITCHEN, "--replace"]) == 1
    assert f"bad.py:{PLACE_LINE}: function tidy_cup: 'table on the roof' names nothing" in \
        capsys.readouterr().err
    code, out = _json(capsys, [*second, "import", str(bad), "--scene", KITCHEN, "--json"])
    assert code == 1 and (out["error"], out["line"], out["function"]) == (
        "UNSAFE_RULE", PLACE_LINE, "tidy_cup")
    assert main(["rules", "check", str(bad), "--scene", KITCHEN]) == 1
    assert f"bad.py:{PLACE_LINE}: UNSAFE_RULE: 'table on the roof' names nothing in the scene " \
        "(function tidy_cup)" in capsys.readouterr().out


def test_huge_loops_over_the_object_list_hit_the_step_budget(kitchen: SceneGraph) -> None:
    body = "".join("    " * (i + 1) + f"for x{i} in self.object_list:\n" for i in range(6))
    src = ("def r(self):\n" + body + "    " * 7
           + "if self.check_condition(f'{x0} is in zone 1', type='location'):\n"
           + "    " * 8 + "self.wave()\n")
    result = run(validate(src), kitchen)
    assert result.failure is not None and result.failure.code is ErrorCode.UNSAFE_RULE
    assert "budget" in result.failure.detail and result.actions == ()


def test_a_sentence_in_a_variable_is_read_when_it_runs(kitchen: SceneGraph) -> None:
    src = ("def r(self):\n    for s in ['glass is in zone 2', 'it is teatime']:\n"
           "        if self.check_condition(s):\n            self.wave()\n")
    result = run(validate(src), kitchen)
    # Not a time: read as a property of "it", which names nothing here.
    assert result.failure is not None and result.failure.code is ErrorCode.UNKNOWN_OBJECT
    assert result.failure.detail == "it is teatime"
    typed = src.replace("check_condition(s)", "check_condition(s, type='location')")
    result = run(validate(typed), kitchen)
    assert result.failure is not None and result.failure.code is ErrorCode.NOT_UNDERSTOOD
    assert "cannot read condition 'it is teatime'" in result.failure.detail


def _meaning(case: dict[str, Any], graph: SceneGraph) -> tuple[dict[str, Any], dict[str, Any]]:
    """What the sentence was read as, and what the corpus says it means."""
    cond = parse_condition(case["text"].replace("{x}", SLOT),
                           kind_of(case["type"]) if case["type"] else None)
    got: dict[str, Any] = {"kind": cond.kind.value}
    want: dict[str, Any] = {"kind": "location" if "place" in case else "property"
                            if "prop" in case else "time"}
    if cond.kind is ConditionKind.LOCATION:
        got |= {"place": place_name(graph, cond.place or ""), "seconds": cond.seconds}
    elif cond.kind is ConditionKind.PROPERTY:
        got["prop"] = cond.prop
    else:
        got["at"] = cond.at
    if cond.subject is not None or "objects" in case:
        got["objects"] = [] if cond.subject is None else object_names(graph, cond.subject)
    want |= {k: case.get(k) for k in got if k != "kind"}
    want["objects"] = case.get("objects", [])
    got.setdefault("objects", [])
    return got, want


def test_the_condition_corpus_reads_as_meant(kitchen: SceneGraph) -> None:
    corpus = yaml.safe_load(CONDITIONS.read_text())
    assert len(corpus["written_first"]) >= 45 and len(corpus["unseen"]) >= 30
    for case in corpus["written_first"] + corpus["unseen"]:
        got, want = _meaning(case, kitchen)
        assert (got != want) == bool(case.get("miss")), (case["text"], got, want)
