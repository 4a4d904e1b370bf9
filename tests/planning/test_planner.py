"""Task planning over scenes with real Fast Downward (and pyperplan)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from marcer.errors import ErrorCode
from marcer.planning.engines import ENGINES, EngineError, FastDownward, get_engine
from marcer.planning.goals import parse_goal
from marcer.planning.planner import TaskPlan, input_from_layout, plan_goal
from marcer.planning.problem import PlanningInput, build_problem, domain_text
from marcer.scene.layout import Layout
from marcer.scene.spec import load_scene
from tests.conftest import SCENES

BLOCKS_DOMAIN = """(define (domain blocks) (:requirements :strips)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
  (:action pick-up :parameters (?x) :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
  (:action put-down :parameters (?x) :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
  (:action stack :parameters (?x ?y) :precondition (and (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
  (:action unstack :parameters (?x ?y) :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))
"""
BLOCKS_PROBLEM = """(define (problem bw-3) (:domain blocks) (:objects a b c)
  (:init (clear c) (on c a) (ontable a) (clear b) (ontable b) (handempty))
  (:goal (and (on a b) (on b c))))
"""


def _state(scene: str) -> PlanningInput:
    return input_from_layout(Layout(load_scene(SCENES / scene)))


def _simulate(plan: TaskPlan, state: PlanningInput) -> dict[str, str]:
    """Replay a plan on the support relation and check each step's preconditions."""
    support = {n: t.support or "" for n, t in state.things.items()}
    held = None
    for step in plan.steps:
        above = [n for n, s in support.items() if s == step.thing]
        if step.action in ("pick-up", "unstack"):
            assert held is None and not above, step
            held, support[step.thing] = step.thing, ""
        else:
            assert held == step.thing, step
            if step.action == "stack":
                assert not [n for n, s in support.items() if s == step.target], step
            support[step.thing], held = step.target, None
    assert held is None
    return support


def test_temporary_spot_is_used_to_unstack() -> None:
    state = _state("blocks.yaml")
    plan = plan_goal(state, parse_goal("on(red block, yellow block)"))
    assert plan.failure is None
    final = _simulate(plan, state)
    assert final["red block"] == "yellow block"
    # The blue block had to be set aside on the table, at a free slot.
    aside = [s for s in plan.steps if s.action == "put-down"]
    assert aside and all(s.slot is not None and s.target == "table" for s in aside)
    assert len(plan.steps) == 6  # optimal for this problem


def test_rebuild_three_high_tower() -> None:
    state = _state("blocks.yaml")
    goal = parse_goal("on(blue block, red block), on(green block, blue block), "
                      "on(red block, yellow block)")
    plan = plan_goal(state, goal)
    final = _simulate(plan, state)
    assert final["green block"] == "blue block" and final["blue block"] == "red block"
    assert final["red block"] == "yellow block"


def test_places_and_zones_on_the_kitchen() -> None:
    state = _state("kitchen.yaml")
    plan = plan_goal(state, parse_goal("in(cheezit, zone 2), on(mustard, top shelf)"))
    assert plan.failure is None, plan.failure
    put = {s.thing: s for s in plan.steps if s.action == "put-down"}
    assert put["cheezit"].slot is not None and "zone 2" in put["cheezit"].slot.places
    assert put["mustard"].target == "top shelf"


@pytest.mark.parametrize(("goal", "culprit"), [
    ("on(red block, red block)", "on(red block, red block)"),
    ("on(cheezit, glass)", "on(cheezit, glass)"),
    ("on(sofa, left table)", "on(sofa, left table)"),
    ("in(cheezit, moon)", "in(cheezit, moon)"),
])
def test_impossible_goals_are_no_plan_naming_the_literal(goal: str, culprit: str) -> None:
    scene = "kitchen.yaml" if "cheezit" in goal or "sofa" in goal else "blocks.yaml"
    plan = plan_goal(_state(scene), parse_goal(goal))
    assert plan.failure is not None and plan.failure.code is ErrorCode.NO_PLAN
    assert plan.failure.what == culprit


def test_unsatisfiable_conjunction_is_no_plan() -> None:
    plan = plan_goal(_state("blocks.yaml"),
                     parse_goal("on(red block, blue block), on(blue block, red block)"))
    assert plan.failure is not None and plan.failure.code is ErrorCode.NO_PLAN
    assert "on(red block, blue block)" in plan.failure.what


def test_cups_are_never_supports_in_pddl() -> None:
    problem = build_problem(_state("kitchen.yaml"), parse_goal("on(cheezit, right table)"))
    assert "(can-stack cheezit glass)" not in problem.text
    assert "glass - item" not in problem.text or "glass" in problem.text.split("- stackable")[-1]


@pytest.mark.parametrize("engine", ["fd-lama", "fd-auto", "pyperplan"])
def test_every_engine_solves_the_blocks_scene(engine: str) -> None:
    plan = plan_goal(_state("blocks.yaml"), parse_goal("on(red block, yellow block)"),
                     engine=engine)
    assert plan.failure is None and plan.steps


def test_engine_timeout_is_an_error_not_a_hang() -> None:
    problem = build_problem(_state("blocks.yaml"), parse_goal("on(red block, yellow block)"))
    with pytest.raises(EngineError, match="time limit"):
        FastDownward("fd-test", "lama-first").solve(domain_text(), problem.text, 0.01)


def test_engine_crash_is_a_clear_error() -> None:
    with pytest.raises(EngineError, match="failed"):
        get_engine("fd-lama").solve("(define (domain broken", BLOCKS_PROBLEM, 30)
    with pytest.raises(KeyError, match="known"):
        get_engine("nosuch")
    assert {"fd-lama", "fd-opt", "fd-auto", "pyperplan"} <= set(ENGINES)


def _marcer(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "marcer.cli", *args], capture_output=True,
                          text=True, timeout=300)


def test_cli_plans_a_scene_and_writes_pddl(tmp_path: Path) -> None:
    out = _marcer("plan", "--scene", str(SCENES / "blocks.yaml"), "--goal",
                  "on(red block, yellow block)", "--pddl-out", str(tmp_path), "--json")
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["error"] is None and report["length"] == len(report["plan"]) == 6
    assert report["plan"][0] == ["unstack", "blue block", "red block"]
    assert (tmp_path / "domain.pddl").read_text() == domain_text()
    assert "(on blue-block red-block)" in (tmp_path / "problem.pddl").read_text()
    # The written pair plans on its own, through the PDDL path.
    again = _marcer("plan", "--domain", str(tmp_path / "domain.pddl"), "--problem",
                    str(tmp_path / "problem.pddl"), "--json")
    assert json.loads(again.stdout)["length"] == 6


def test_cli_plans_any_strips_pair(tmp_path: Path) -> None:
    (tmp_path / "d.pddl").write_text(BLOCKS_DOMAIN)
    (tmp_path / "p.pddl").write_text(BLOCKS_PROBLEM)
    out = _marcer("plan", "--domain", str(tmp_path / "d.pddl"), "--problem",
                  str(tmp_path / "p.pddl"), "--json", "--engine", "fd-opt")
    report = json.loads(out.stdout)
    assert out.returncode == 0 and report["length"] == 6
    assert report["plan"][0] == ["unstack", "c", "a"]


def test_cli_no_plan_exits_1() -> None:
    out = _marcer("plan", "--scene", str(SCENES / "kitchen.yaml"), "--goal",
                  "on(cheezit, glass)", "--json")
    assert out.returncode == 1 and json.loads(out.stdout)["error"] == "NO_PLAN"
