"""Plan a PDDL domain / problem pair from files: `marcer plan --domain F --problem F`.

Kept apart from the scene planner so that this path imports only the engines: the command
line pays for no scene models when it plans a bare PDDL pair.
"""

from __future__ import annotations

import time
from pathlib import Path

from marcer.errors import ErrorCode
from marcer.planning.engines import DEFAULT_ENGINE, NO_CHOICE, EngineError, get_engine


def plan_files(domain: Path, problem: Path, *, engine: str = DEFAULT_ENGINE,
               timeout_s: float = 60.0) -> dict[str, object]:
    """Plan any STRIPS PDDL pair; the same JSON shape as a scene goal."""
    t0 = time.perf_counter()
    domain_text, problem_text = domain.read_text(), problem.read_text()
    out: dict[str, object] = {"goal": None, "engine": engine, "plan": [], "length": 0,
                              "seconds": 0.0, "error": None, **NO_CHOICE}
    try:
        res = get_engine(engine).solve(domain_text, problem_text, timeout_s)
        out["engine"] = res.engine
        out.update(res.choice_json())
        if res.plan is None:
            out["error"], out["reason"] = ErrorCode.NO_PLAN.value, "the problem is unsolvable"
        else:
            out["plan"] = [list(a) for a in res.plan]
            out["length"] = len(res.plan)
    except EngineError as exc:
        out["error"], out["reason"] = ErrorCode.NO_PLAN.value, str(exc)
    out["seconds"] = round(time.perf_counter() - t0, 3)
    return out
