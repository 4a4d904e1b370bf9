"""The default engine's size policy: optimal search only where it is quick, else lama-first."""

from __future__ import annotations

import json
import logging
import re
import subprocess
import sys

import pytest

from marcer.bench import ipc_blocks
from marcer.planning.engines import (
    DEFAULT_ENGINE,
    OPTIMAL_MAX_OBJECTS,
    EngineResult,
    PlanActions,
    get_engine,
)
from marcer.planning.size import problem_size

DATA = ipc_blocks.data_dir()


def _replay(problem: str, plan: PlanActions) -> None:
    """Run a plan on an IPC blocks problem, checking each precondition and the goal."""
    text = problem.lower()
    init, goal = text[text.index("(:init"):text.index("(:goal")], text[text.index("(:goal"):]
    below = dict(re.findall(r"\(on (\w+) (\w+)\)", init))
    below |= {b: "table" for b in re.findall(r"\(ontable (\w+)\)", init)}
    held = None
    for action, *args in plan:
        x = args[0]
        if action in ("pick-up", "unstack"):
            assert held is None and x not in below.values(), (action, args)
            assert below[x] == ("table" if action == "pick-up" else args[1]), (action, args)
            del below[x]
            held = x
        else:
            assert held == x, (action, args)
            target = "table" if action == "put-down" else args[1]
            assert target == "table" or (target in below and target not in below.values())
            below[x], held = target, None
    assert held is None
    for top, bottom in re.findall(r"\(on (\w+) (\w+)\)", goal):
        assert below[top] == bottom, f"goal (on {top} {bottom}) not reached"


def _solve(name: str) -> tuple[str, EngineResult]:
    problem = (DATA / name).read_text()
    return problem, get_engine(DEFAULT_ENGINE).solve(ipc_blocks.DOMAIN, problem, 60.0)


def test_tiny_problem_gets_optimal_search() -> None:
    problem, res = _solve("probBLOCKS-5-0.pddl")
    assert res.config == "seq-opt-lmcut" and res.engine == "fd-lmcut"
    assert f"5 objects <= {OPTIMAL_MAX_OBJECTS}" in res.choice
    assert res.plan is not None and len(res.plan) == 10  # optimal (lama-first: 14)
    _replay(problem, res.plan)


def test_big_problem_goes_straight_to_lama_first_and_is_solved(
        caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.INFO, logger="marcer.planning"):
        problem, res = _solve("probBLOCKS-30-0.pddl")
    assert res.config == "lama-first" and res.engine == "fd-lama"
    assert f"30 objects > {OPTIMAL_MAX_OBJECTS}" in res.choice
    assert res.plan is not None
    _replay(problem, res.plan)
    # Only one planner call, and the log names its command line and its time.
    calls = [r.getMessage() for r in caplog.records if "fast-downward.py" in r.getMessage()]
    assert len(calls) == 1 and "--alias lama-first" in calls[0]
    assert any(re.search(r"fd-lama: exit 0 after [\d.]+ s", r.getMessage())
               for r in caplog.records)


def test_cli_json_names_the_choice() -> None:
    out = subprocess.run([sys.executable, "-m", "marcer.cli", "plan", "--domain",
                          str(DATA / "domain.pddl"), "--problem",
                          str(DATA / "probBLOCKS-30-1.pddl"), "--json"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["error"] is None and report["engine"] == "fd-lama"
    assert report["config"] == "lama-first"
    assert report["size"] == {"objects": 30, "facts": 37}
    assert "objects >" in report["choice"] and report["length"] == len(report["plan"])
    assert "fast-downward.py" in out.stderr  # the log: the planner's command line


def test_size_reads_any_letter_case_and_skips_slots() -> None:
    upper = "(define (problem p) (:domain d) (:OBJECTS A B ; a comment\n C - BLOCK)" \
            " (:INIT (CLEAR A) (ONTABLE A) (HANDEMPTY)) (:goal (AND (ON A B))))"
    assert (problem_size(upper).objects, problem_size(upper).facts) == (3, 3)
    slots = "(define (problem p) (:objects a - stackable slot-1 slot-2 - slot) (:init (free" \
            " slot-1)) (:goal (clear a)))"
    assert problem_size(slots).objects == 1


def test_generated_set_is_the_kept_one_and_well_formed() -> None:
    assert (DATA / "domain.pddl").read_text() == ipc_blocks.DOMAIN
    for n, path in ipc_blocks.instances():
        text = path.read_text()
        assert text == ipc_blocks.problem_text(n, int(path.stem.rsplit("-", 1)[1]))
        size = problem_size(text)
        # Every block rests on exactly one thing; the towers' tops are clear; hand empty.
        clear = text.count("(CLEAR ")
        assert size.objects == n and size.facts == n + clear + 1
    assert {n for n, _ in ipc_blocks.instances()} == set(range(4, 31))


def test_block_names_go_past_z() -> None:
    names = ipc_blocks.block_names(30)
    assert names[:2] == ["A", "B"] and names[25:28] == ["Z", "AA", "AB"]
    assert len(set(names)) == 30


@pytest.mark.parametrize("engine", ["fd-opt", DEFAULT_ENGINE])
def test_fallback_results_name_their_config(engine: str) -> None:
    problem = (DATA / "probBLOCKS-4-0.pddl").read_text()
    res = get_engine(engine).solve(ipc_blocks.DOMAIN, problem, 60.0)
    assert res.config == "seq-opt-lmcut" and res.choice.endswith("plan from fd-lmcut")
    assert res.choice_json()["size"] == {"objects": 4, "facts": 6}
