"""What `marcer plan` does (cli.py parses the arguments); exit codes follow spec/cli-json.md."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE = 0, 1, 2


def _stderr(message: str) -> None:
    # Plain text: the messages name files and goals, which rich markup could mangle.
    print(message, file=sys.stderr)


def plan(args: argparse.Namespace) -> int:
    """Plan a goal over a scene, or a PDDL domain / problem pair."""
    if args.domain or args.problem:
        # A bare PDDL pair needs only the engines: no scene models to import.
        from marcer.planning.pairs import plan_files

        if not (args.domain and args.problem) or args.scene or args.goal:
            _stderr("marcer plan: give --domain and --problem, or --scene and --goal")
            return EXIT_UNUSABLE
        try:
            out = plan_files(Path(args.domain), Path(args.problem), engine=args.engine,
                             timeout_s=args.timeout)
        except OSError as exc:
            _stderr(f"marcer plan: cannot read {exc.filename}: {exc.strerror}")
            return EXIT_UNUSABLE
        _print(out, args.json)
        return EXIT_OK if out["error"] is None else EXIT_FAILED
    from marcer.planning.goals import GoalSyntaxError, parse_goal
    from marcer.planning.planner import input_from_layout, plan_goal
    from marcer.planning.problem import domain_text
    from marcer.scene.layout import Layout
    from marcer.scene.spec import load_scene

    if not (args.scene and args.goal):
        _stderr("marcer plan: give --scene and --goal (or --domain and --problem)")
        return EXIT_UNUSABLE
    spec = load_scene(args.scene)
    try:
        goal = parse_goal(args.goal)
    except GoalSyntaxError as exc:
        _stderr(f"marcer plan: {exc}")
        return EXIT_UNUSABLE
    result = plan_goal(input_from_layout(Layout(spec)), goal,
                     engine=args.engine, timeout_s=args.timeout)
    if args.pddl_out and result.problem is not None:
        out_dir = Path(args.pddl_out)
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "domain.pddl").write_text(domain_text())
        (out_dir / "problem.pddl").write_text(result.problem.text)
        _stderr(f"wrote {out_dir}/domain.pddl and problem.pddl")
    _print(result.to_json(), args.json)
    return EXIT_OK if result.failure is None else EXIT_FAILED


def _print(out: dict[str, object], as_json: bool) -> None:
    if as_json:
        sys.stdout.write(json.dumps(out) + "\n")
        return
    if out["error"]:
        print(f"{out['error']}: {out.get('reason')}")
        return
    steps = out["plan"]
    assert isinstance(steps, list)
    for i, step in enumerate(steps, 1):
        print(f"{i:>3}. {' '.join(step)}")
    print(f"{out['length']} steps, {out['engine']}, {out['seconds']} s")
