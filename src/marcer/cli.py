"""The `marcer` command line: scene, scenario, run, demo, bench."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

# Each sub-command imports what it needs inside its own function: `marcer --help` and the
# commands that do not simulate never load pybullet, viser, rospy or the audio libraries.
if TYPE_CHECKING:
    from rich.console import Console

    from marcer.config import Settings

EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE = 0, 1, 2


class _Stderr:
    """Rich's console on stderr, made at its first message (importing rich takes ~30 ms)."""

    _console: Console | None = None

    def print(self, *objects: Any, **kwargs: Any) -> None:
        """Print to stderr as `rich.console.Console.print` does."""
        if self._console is None:
            from rich.console import Console

            # Never wrapped: an error names a file, and a path broken across lines is not one
            # a person can copy (or a script match).
            self._console = Console(stderr=True, soft_wrap=True)
        self._console.print(*objects, **kwargs)


err = _Stderr()


def _print_json(obj: object) -> None:
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def cmd_scene_check(args: argparse.Namespace) -> int:
    """Validate scene files; exit 1 if any is invalid."""
    from marcer.scene.spec import SceneError, load_scene

    worst = EXIT_OK
    for path in args.files:
        try:
            spec = load_scene(path)
        except SceneError as exc:
            worst = EXIT_FAILED
            if args.json:
                _print_json({"file": path, "ok": False, "error": str(exc), "entry": exc.entry,
                             "field": exc.field})
            else:
                err.print(f"[red]invalid[/red] {exc}", highlight=False)
            continue
        if args.json:
            _print_json({"file": path, "ok": True, "error": None})
        else:
            print(f"ok  {path}: {len(spec.surfaces)} surfaces, {len(spec.zones)} zones, "
                  f"{len(spec.objects)} objects")
    return worst


def cmd_scene_show(args: argparse.Namespace) -> int:
    """Build a scene in the simulator and save a camera image of it."""
    from PIL import Image

    from marcer.scene.spec import load_scene
    from marcer.sim.camera import CameraSpec
    from marcer.sim.world import World

    spec = load_scene(args.file)
    cams = {
        "person": CameraSpec.facing(spec.user.position, width=args.width, height=args.height),
        "robot": CameraSpec(eye=(-0.35, 0.0, 0.9), target=(0.5, 0.0, 0.0), width=args.width,
                            height=args.height),
        "top": CameraSpec(eye=(0.45, 0.0, 1.8), target=(0.45, 0.0, 0.0), up=(1.0, 0.0, 0.0),
                          width=args.width, height=args.height),
    }
    with World(spec) as world:
        image = world.render(cams[args.camera])
    Image.fromarray(image.rgb).save(args.png)
    print(f"wrote {args.png} ({args.width}x{args.height}, {args.camera} camera)")
    return EXIT_OK


def _overrides(args: argparse.Namespace) -> dict[str, object]:
    """Command-line options that override a scenario file's own."""
    return {"perception": args.perception, "language": args.language}


def _scenario_settings(args: argparse.Namespace) -> Settings:
    """Settings from the config file and environment, with the command line's overrides."""
    from marcer.config import load_settings

    return load_settings().merged(**_overrides(args))


def _on_robot(scenario: Any, robot: str | None) -> Any:
    """The scenario with its scene moved onto --robot (a SceneError if the scene no longer fits)."""
    import dataclasses

    from marcer.scene.spec import with_robot

    return dataclasses.replace(scenario, scene=with_robot(scenario.scene, robot,
                                                          file=f"--robot {robot}"))


def cmd_scenario_run(args: argparse.Namespace) -> int:
    """Run scenario files; exit 0 if all pass, 1 if an expectation failed, 2 if unusable."""
    from marcer.scenario.report import print_result
    from marcer.scenario.runner import Runner
    from marcer.scenario.spec import ScenarioError, load_scenario
    from marcer.scene.spec import SceneError

    worst = EXIT_OK
    for path in args.files:
        try:
            scenario = _on_robot(load_scenario(path), args.robot)
        except (ScenarioError, SceneError) as exc:
            err.print(f"[red]cannot run[/red] {exc}", highlight=False)
            if args.json:
                _print_json({"scenario": path, "passed": False, "error": str(exc)})
            worst = EXIT_UNUSABLE
            continue
        result = Runner(scenario, _scenario_settings(args), realtime=args.realtime,
                        overrides=_overrides(args)).run()
        if args.json:
            _print_json(result.to_json())
        else:
            print_result(result)
        if not result.passed and worst == EXIT_OK:
            worst = EXIT_FAILED
    return worst


def cmd_run(args: argparse.Namespace) -> int:
    """Run commands against a scene headless and print what happened."""
    from marcer.scenario.report import print_result
    from marcer.scenario.runner import Runner
    from marcer.scenario.spec import ScenarioError, inline_scenario
    from marcer.scene.spec import SceneError

    try:
        scenario = _on_robot(inline_scenario(args.scene, args.commands), args.robot)
    except (ScenarioError, SceneError) as exc:
        err.print(f"[red]cannot run[/red] {exc}", highlight=False)
        return EXIT_UNUSABLE
    result = Runner(scenario, _scenario_settings(args), overrides=_overrides(args)).run()
    if args.json:
        _print_json(result.to_json())
    else:
        print_result(result)
    return EXIT_OK if result.passed else EXIT_FAILED


def cmd_demo(args: argparse.Namespace) -> int:
    """Run the whole system with the browser interface, paced to wall time."""
    from marcer.scene.spec import load_scene, with_robot
    from marcer.ui.web import serve

    spec = with_robot(load_scene(args.scene), args.robot, file=f"--robot {args.robot}")
    settings = _scenario_settings(args)
    if args.log_file is None:
        _demo_log(settings, args.log_level)
    return serve(spec, settings, host=args.host, port=args.port, speed=args.speed,
                 mic=args.mic)


def _demo_log(settings: Settings, level: str | None) -> None:
    """The demo keeps a log file beside the rule store; without one it still runs."""
    from marcer import logs
    from marcer.rules.store import default_path

    path = default_path(settings).parent / logs.FILENAME
    try:
        logs.add_file(path, level)
    except OSError as exc:
        err.print(f"marcer demo: no log file: cannot write {path}: {exc.strerror}",
                  highlight=False)
        return
    err.print(f"The log is in {path}", highlight=False)


def cmd_plan(args: argparse.Namespace) -> int:
    """Plan a goal over a scene, or a PDDL domain / problem pair."""
    from marcer.planning.commands import plan

    return plan(args)


def cmd_interpret(args: argparse.Namespace) -> int:
    """Print what utterances mean over a scene, without moving any robot."""
    from marcer.config import load_settings
    from marcer.language.interpreter import Interpreter
    from marcer.scene.graph import SceneGraph
    from marcer.scene.spec import load_scene

    spec = load_scene(args.scene)
    interpreter = Interpreter(SceneGraph(spec), wake_word=load_settings().wake_word)
    worst = EXIT_OK
    for text in args.utterances:
        result = interpreter.interpret(text)
        if result.error is not None and result.error.code.value != "AMBIGUOUS_REFERENCE":
            worst = EXIT_FAILED
        if args.json:
            _print_json(result.to_json())
        else:
            print(f"{text!r}\n  intent: {json.dumps(result.to_json()['intent'])}")
            if result.reply:
                print(f"  reply:  {result.reply}")
    return worst


def cmd_rules(args: argparse.Namespace) -> int:
    """Manage the rule store (list, show, enable, ...) or check a rule program file."""
    from marcer.rules.commands import run_command

    return run_command(args)


def cmd_bench(args: argparse.Namespace) -> int:
    """Run benchmark suites and print their metrics."""
    from marcer.bench.runner import run_bench

    extra = dict(kv.split("=", 1) for kv in args.set or [])
    if args.base_url:
        extra["base_url"] = args.base_url
    if args.model:
        extra["model"] = args.model
    if args.hours is not None:
        extra["hours"] = args.hours
    if args.limit is not None:
        extra["limit"] = args.limit
    if args.report:
        extra["report"] = str(Path(args.report).resolve())
    if args.robot:
        extra["robot"] = args.robot
    for key in ("scenes", "tasks"):
        if getattr(args, key) is not None:
            extra[key] = getattr(args, key)
    return run_bench(args.suites, as_json=args.json, quick=args.quick, seed=args.seed,
                     extra=extra)


def cmd_robot_check(args: argparse.Namespace) -> int:
    """Check a robot profile: names, ready pose, reach; exit 0 if it passed, 1 if not."""
    from marcer.manipulation import robot_check
    from marcer.robots import RobotProfileError

    try:
        report = robot_check.check(args.profile, suggest=args.suggest_ignore)
    except (KeyError, RobotProfileError) as exc:
        msg = str(exc.args[0]) if isinstance(exc, KeyError) else str(exc)
        err.print(f"[red]cannot check[/red] {msg}", highlight=False)
        if args.json:
            _print_json({"profile": args.profile, "ok": False, "error": msg})
        return EXIT_UNUSABLE
    if args.json:
        _print_json(robot_check.as_dict(report))
    else:
        robot_check.print_report(report)
    return EXIT_OK if report.ok else EXIT_FAILED


def cmd_listen(args: argparse.Namespace) -> int:
    """Hear a WAV file (or the microphone): wake word, speech to text, interpretation."""
    from marcer.speech.commands import listen

    return listen(args)


def cmd_say_test(args: argparse.Namespace) -> int:
    """Speak every error sentence, to the speaker or to WAV files."""
    from marcer.speech.commands import say_test

    return say_test(args)


ROBOT_HELP = "a robot profile key (robots/<key>.yaml) or file, instead of the scene's robot"

# Importing the rule stack costs more than the rest of `marcer --help`: other commands list
# `rules` by this help alone (kept equal to marcer.rules.commands' own, which a test checks).
RULES_HELP = "manage stored rules, check rule programs"


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser; given the chosen command, `rules` is only named unless it is chosen."""
    from marcer.bench import SUITES
    from marcer.plugins import LANGUAGE_BACKENDS, PERCEPTION_MODES, SPEECH_BACKENDS

    parser = argparse.ArgumentParser(prog="marcer", description=__doc__)
    add_log_options(parser)
    sub = parser.add_subparsers(dest="command", required=True)

    scene = sub.add_parser("scene", help="check or render scene files").add_subparsers(
        dest="scene_command", required=True)
    check = scene.add_parser("check", help="validate scene files")
    check.add_argument("files", nargs="+")
    check.add_argument("--json", action="store_true")
    check.set_defaults(func=cmd_scene_check)
    show = scene.add_parser("show", help="render a scene to a PNG")
    show.add_argument("file")
    show.add_argument("--png", required=True)
    show.add_argument("--camera", choices=["person", "robot", "top"], default="person")
    show.add_argument("--width", type=int, default=640)
    show.add_argument("--height", type=int, default=480)
    show.set_defaults(func=cmd_scene_show)

    def add_run_options(p: argparse.ArgumentParser) -> None:
        p.add_argument("--json", action="store_true", help="one JSON object per run on stdout")
        p.add_argument("--perception", choices=PERCEPTION_MODES.names(),
                       help=PERCEPTION_MODES.help())
        p.add_argument("--language", choices=LANGUAGE_BACKENDS.names(),
                       help=LANGUAGE_BACKENDS.help())
        p.add_argument("--robot", help=ROBOT_HELP)
        add_log_options(p, top=False)

    scenario = sub.add_parser("scenario", help="run scenario files").add_subparsers(
        dest="scenario_command", required=True)
    srun = scenario.add_parser("run", help="run scenarios and check their expectations")
    srun.add_argument("files", nargs="+")
    srun.add_argument("--realtime", action="store_true", help="pace the simulation to wall time")
    add_run_options(srun)
    srun.set_defaults(func=cmd_scenario_run)

    run = sub.add_parser("run", help="say commands to a scene, headless")
    run.add_argument("--scene", required=True)
    run.add_argument("commands", nargs="+")
    add_run_options(run)
    run.set_defaults(func=cmd_run)

    demo = sub.add_parser("demo", help="the whole system, paced to wall time")
    demo.add_argument("--scene", default="examples/scenes/blocks.yaml")
    demo.add_argument("--host", default="127.0.0.1",
                      help="address to listen on; any but loopback asks browsers for a token "
                           "(printed in the URL; MARCER_UI_TOKEN sets it)")
    demo.add_argument("--port", type=int, default=8080)
    demo.add_argument("--speed", type=float, default=1.0,
                      help="simulated seconds per wall second")
    demo.add_argument("--mic", action="store_true",
                      help="always-on listening: this machine's microphone, else the page's")
    add_run_options(demo)
    demo.set_defaults(func=cmd_demo)

    from marcer.planning.engines import DEFAULT_ENGINE, ENGINES

    plan = sub.add_parser("plan", help="task-plan a goal over a scene, or a PDDL pair")
    plan.add_argument("--scene")
    plan.add_argument("--goal", help='e.g. "on(red block, blue block), clear(green block)"')
    plan.add_argument("--domain")
    plan.add_argument("--problem")
    plan.add_argument("--engine", choices=ENGINES.names(), default=DEFAULT_ENGINE)
    plan.add_argument("--timeout", type=float, default=60.0, help="seconds")
    plan.add_argument("--pddl-out", metavar="DIR", help="write domain.pddl and problem.pddl")
    plan.add_argument("--json", action="store_true")
    # The planner's choice and every Fast Downward call, with its time, go to stderr.
    plan.set_defaults(func=cmd_plan, stderr_log_level="info")

    interp = sub.add_parser("interpret", help="what utterances mean over a scene (no motion)")
    interp.add_argument("--scene", required=True)
    interp.add_argument("utterances", nargs="+")
    interp.add_argument("--json", action="store_true")
    interp.set_defaults(func=cmd_interpret)

    listen = sub.add_parser("listen", help="hear a command: wake word, speech to text, meaning")
    listen.add_argument("--wav", help="a recording (default: the microphone)")
    listen.add_argument("--backend", type=SPEECH_BACKENDS.check_all,
                        help=SPEECH_BACKENDS.help() + "; or several, comma-separated")
    listen.add_argument("--continuous", action="store_true",
                        help="always on: every command after the wake word, until Ctrl-C")
    listen.add_argument("--scene", help="the scene whose vocabulary to expect")
    listen.add_argument("--seconds", type=float, default=6.0, help="microphone recording time")
    listen.add_argument("--json", action="store_true")
    listen.set_defaults(func=cmd_listen)
    say_test = sub.add_parser("say-test", help="speak every error sentence")
    say_test.add_argument("--wav-dir", help="write WAV files here instead of playing them")
    say_test.add_argument("--json", action="store_true")
    say_test.set_defaults(func=cmd_say_test)

    bench = sub.add_parser("bench", help="run benchmark suites")
    bench.add_argument("suites", nargs="*", metavar="SUITE",
                       help=f"one or more of {', '.join(sorted(SUITES))} (default: all)")
    bench.add_argument("--json", action="store_true")
    bench.add_argument("--quick", action="store_true", help="small sizes, to check the harness")
    bench.add_argument("--seed", type=int, default=0)
    bench.add_argument("--base-url", help="an OpenAI-compatible server for the llm backend")
    bench.add_argument("--model", help="the model name on that server")
    bench.add_argument("--limit", type=int, help="language: score only N commands per corpus")
    bench.add_argument("--report", metavar="FILE",
                       help="language with --base-url: write every command's answer as JSON")
    bench.add_argument("--hours", type=float, help="simulated hours for the soak suite "
                       "(default 24; 1 with --quick)")
    bench.add_argument("--scenes", type=int, help="seeded scenes per task and perception mode "
                       "in the perception suite's closed loop (default 30; 1 with --quick)")
    bench.add_argument("--tasks", help="the closed loop's tasks, comma-separated (default all: "
                       "pick-place,stack-3,stack-4,unstack-rebuild,pour-into-glass,wipe-table)")
    bench.add_argument("--set", action="append", metavar="KEY=VALUE",
                       help="a suite setting, e.g. --set base_url=http://127.0.0.1:8080/v1")
    bench.add_argument("--robot", help=ROBOT_HELP + " (the manipulation suite)")
    bench.set_defaults(func=cmd_bench)

    robot = sub.add_parser("robot", help="check robot profiles").add_subparsers(
        dest="robot_command", required=True)
    rcheck = robot.add_parser("check", help="load a profile: joints and links, ready pose, "
                              "IK over a grid of table points")
    rcheck.add_argument("profile", help="a profile key (robots/<key>.yaml) or a profile file")
    rcheck.add_argument("--suggest-ignore", type=int, default=0, metavar="N",
                        help="also sample N random poses and suggest link pairs to ignore")
    rcheck.add_argument("--json", action="store_true")
    rcheck.set_defaults(func=cmd_robot_check)

    if command in (None, "rules"):
        from marcer.rules.commands import add_parser as add_rules_parser

        add_rules_parser(sub, cmd_rules)  # list show enable disable remove move export import check
    else:
        sub.add_parser("rules", help=RULES_HELP)
    from marcer.ros.commands import add_parser as add_ros_parser
    from marcer.ros.commands import cmd_ros

    add_ros_parser(sub, cmd_ros)
    return parser


def add_log_options(parser: argparse.ArgumentParser, top: bool = True) -> None:
    """--log-level and --log-file: before the command they hold for every command; the
    commands that run the robot take them after their name too (top=False)."""
    from marcer import logs

    # After the command name, an option not given must not undo the same one given before.
    kw: dict[str, Any] = {} if top else {"default": argparse.SUPPRESS}
    parser.add_argument("--log-level", choices=list(logs.LEVELS),
                        help=f"what to log (default: {logs.STDERR_LEVEL} on stderr, "
                             f"{logs.FILE_LEVEL} in a log file)", **kw)
    parser.add_argument("--log-file", metavar="FILE",
                        help="also append the log to FILE, timestamped (the demo writes "
                             f"{logs.FILENAME} beside the rule store unless given one)", **kw)
    if top:
        parser.set_defaults(stderr_log_level=logs.STDERR_LEVEL)


def _command(argv: Sequence[str]) -> str:
    """The command word: the first word that is not a top-level option or its value."""
    top = argparse.ArgumentParser(add_help=False, allow_abbrev=False, exit_on_error=False)
    add_log_options(top)
    try:
        _, rest = top.parse_known_args(argv)
    except argparse.ArgumentError:
        return ""  # a bad --log-level: the full parser says what is wrong
    return next((a for a in rest if not a.startswith("-")), "")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `marcer` command."""
    from marcer import logs

    argv = sys.argv[1:] if argv is None else list(argv)
    command = _command(argv)
    args = build_parser(command).parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        logs.configure(args.log_level, args.log_file, args.stderr_log_level)
    except OSError as exc:
        err.print(f"marcer: cannot write the log file {args.log_file}: {exc.strerror}",
                  highlight=False)
        return EXIT_UNUSABLE
    try:
        return func(args)
    except ValueError as exc:
        # Imported only now: pydantic costs ~0.1 s to import.
        from marcer.config import ConfigError
        from marcer.scene.spec import SceneError

        if not isinstance(exc, ConfigError | SceneError):
            raise
        err.print(f"marcer {command}: {exc}", highlight=False)  # names the file and field
        return EXIT_UNUSABLE
    except KeyboardInterrupt:
        err.print("interrupted")
        return 130
    finally:
        logs.reset()


if __name__ == "__main__":
    sys.exit(main())
