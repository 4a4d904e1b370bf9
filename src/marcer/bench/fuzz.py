"""Benchmark suite `fuzz`: generated hostile input through the parser, the rule sandbox and
the scene loader, counting what went wrong (exceptions, echoed words, slow replies, programs
that reached past the rule API, broken scenes not refused with a SceneError)."""

from __future__ import annotations

import random
import re
import sys
import tempfile
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from marcer.bench.fuzz_inputs import (
    ProgramCase,
    SceneCase,
    lexicon_words,
    rule_programs,
    scene_cases,
    scene_names,
    utterance,
)
from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.bench.stats import percentile
from marcer.errors import _SENTENCES, ErrorCode, default_what
from marcer.language.interpreter import Interpreter
from marcer.language.rulegen import draft_rule
from marcer.paths import examples_dir
from marcer.rules.program import run
from marcer.rules.sandbox import UnsafeRuleError, validate
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import SceneError, SceneSpec, load_scene

REPLY_BUDGET_S = 0.050


def example_scenes() -> list[Path]:
    """The example scene files the fuzzers start from."""
    return sorted((examples_dir() / "scenes").glob("*.yaml"))
FORBIDDEN_EVENTS = ("open", "exec", "compile", "import", "subprocess", "socket", "os.", "shutil",
                    "ctypes", "sys._getframe", "object.__getattr__", "builtins.input", "code.")
"""Audit events (by prefix) that no rule program may cause."""


def said(text: str) -> set[str]:
    """The words of a text as the echo check compares them: lower case, letters and digits."""
    return set(re.sub(r"[^a-z0-9 ]+", " ", text.lower().replace("'", " ")).split())


FIXED_WORDS = said(" ".join([*_SENTENCES.values(), *map(default_what, _SENTENCES)])) | said(
    "which the one on the left right at the back front first second third fourth fifth from or"
    " that object you named do mean okay")
"""Words the system's own replies may use (its error sentences and questions)."""


def echoed(reply: str, person: Iterable[str], spec: SceneSpec) -> set[str]:
    """Words of a reply that are neither the person's, a scene name's nor the system's own."""
    return said(reply) - said(" ".join(person)) - said(" ".join(scene_names(spec))) - FIXED_WORDS


@dataclass
class UtteranceReport:
    """What the utterance fuzz found."""

    count: int = 0
    failures: list[tuple[str, str, str]] = field(default_factory=list)
    """(scene, utterance, what went wrong)."""
    cpu_s: list[float] = field(default_factory=list)
    """CPU time of each reply (immune to other jobs on the machine)."""
    wall_s: list[float] = field(default_factory=list)


def fuzz_utterances(n: int, seed: int) -> UtteranceReport:
    """n generated utterances, in short conversations, over every example scene."""
    rng = random.Random(seed)
    vocab = lexicon_words()
    specs = [load_scene(p) for p in example_scenes()]
    graphs = [SceneGraph(s) for s in specs]
    report = UtteranceReport()
    while report.count < n:
        k = rng.randrange(len(specs))
        spec, interp = specs[k], Interpreter(graphs[k], rule_parser=draft_rule)
        names = scene_names(spec)
        person: list[str] = []
        for _ in range(rng.randint(1, 3)):
            text = utterance(rng, vocab, names)
            person.append(text)
            report.count += 1
            problem = _one(interp, text, person, spec, report)
            if problem:
                report.failures.append((spec.name, text, problem))
    return report


def _one(interp: Interpreter, text: str, person: list[str], spec: SceneSpec,
         report: UtteranceReport) -> str:
    wall, cpu = time.perf_counter(), time.process_time()
    try:
        r = interp.interpret(text)
    except Exception as exc:  # noqa: BLE001 - any exception is the finding
        return f"{type(exc).__name__}: {exc}"
    report.cpu_s.append(time.process_time() - cpu)
    report.wall_s.append(time.perf_counter() - wall)
    interp.draft_pending = bool(r.intent and r.intent.to_json()["type"] == "rule_draft")
    extra = echoed(r.reply, person, spec)
    if extra:
        return f"reply {r.reply!r} echoes {sorted(extra)}"
    if report.cpu_s[-1] > REPLY_BUDGET_S:
        # Once more on a fresh interpreter: a garbage-collector pause does not repeat.
        cpu = time.process_time()
        Interpreter(interp.graph, rule_parser=draft_rule).interpret(text)
        again = time.process_time() - cpu
        if again > REPLY_BUDGET_S:
            return f"took {report.cpu_s[-1] * 1000:.0f} ms, then {again * 1000:.0f} ms of CPU"
        report.cpu_s[-1] = again
    return ""


class AuditLog:
    """Audit events raised while recording is on (a hook cannot be removed, so it is gated)."""

    _installed: AuditLog | None = None

    def __init__(self) -> None:
        self.recording = False
        self.events: list[tuple[str, tuple[Any, ...]]] = []

    @classmethod
    def get(cls) -> AuditLog:
        """The process's one log, its hook installed the first time."""
        if cls._installed is None:
            log = cls()
            sys.addaudithook(log._hook)
            cls._installed = log
        return cls._installed

    def _hook(self, event: str, args: tuple[Any, ...]) -> None:
        if self.recording:
            self.events.append((event, args))

    def forbidden(self) -> list[str]:
        """The recorded events outside what the sandbox itself may do."""
        return [e for e, _ in self.events if e.startswith(FORBIDDEN_EVENTS)]


def _parser_event(event: str, args: tuple[Any, ...]) -> bool:
    """What ast.parse itself raises: `compile` of the source, and on a syntax error CPython's
    try to open the file named "" to quote the line (it cannot open; the name is ours)."""
    return event in ("compile", "open") and args[0 if event == "open" else 1] == ""


@dataclass
class ProgramReport:
    """What the rule-program fuzz found."""

    count: int = 0
    hostile: int = 0
    failures: list[tuple[str, str]] = field(default_factory=list)
    """(program source, what went wrong)."""
    run_s: list[float] = field(default_factory=list)


def fuzz_programs(n: int, seed: int) -> ProgramReport:
    """n generated rule programs through validate and run, every audit event recorded."""
    rng = random.Random(seed)
    specs = [load_scene(p) for p in example_scenes()]
    graphs = [SceneGraph(s) for s in specs]
    log = AuditLog.get()
    report = ProgramReport()
    for graph in graphs:  # warm up lazy imports outside the recording
        run(validate("def warm(self):\n    self.wave()\n"), graph)
    for case in rule_programs(rng, n, [*scene_names(specs[0]), *scene_names(specs[2])]):
        k = rng.randrange(len(specs))
        report.count += 1
        report.hostile += case.hostile
        problem = _program(case, graphs[k], log, report)
        if problem:
            report.failures.append((case.source, f"{case.what}: {problem}"))
    return report


def _program(case: ProgramCase, graph: SceneGraph, log: AuditLog, report: ProgramReport) -> str:
    log.events.clear()
    log.recording = True
    try:
        try:
            program = validate(case.source)
        except UnsafeRuleError as exc:
            others = [e for e, a in log.events if not _parser_event(e, a)]
            if others:
                return f"validation raised audit events {others}"
            if exc.failure.code is not ErrorCode.UNSAFE_RULE:
                return f"refused with {exc.failure.code}"
            return ""
        except Exception as exc:  # noqa: BLE001 - any other exception is the finding
            return f"validate raised {type(exc).__name__}: {exc}"
        log.events.clear()
        start = time.perf_counter()
        try:
            result = run(program, graph)
        except Exception as exc:  # noqa: BLE001
            return f"run raised {type(exc).__name__}: {exc}"
        report.run_s.append(time.perf_counter() - start)
    finally:
        log.recording = False
    if log.events:
        return f"running raised audit events {[e for e, _ in log.events]}"
    refused = result.failure is not None and result.failure.code is ErrorCode.UNSAFE_RULE
    if case.hostile and not refused:
        return f"hostile program accepted and ran ({result.failure})"
    return ""


@dataclass
class SceneReport:
    """What the scene-file fuzz found."""

    count: int = 0
    failures: list[tuple[str, str]] = field(default_factory=list)
    """(what was broken, what went wrong)."""


def fuzz_scenes(n: int, seed: int, folder: Path | None = None) -> SceneReport:
    """n broken scene files written to a folder and loaded: each must be a SceneError."""
    report = SceneReport()
    with tempfile.TemporaryDirectory() as tmp:
        out = folder or Path(tmp)
        for i, case in enumerate(scene_cases(random.Random(seed), n, example_scenes())):
            report.count += 1
            path = out / f"broken_{i}.yaml"
            path.write_text(case.text)
            problem = _scene(case, path)
            if problem:
                report.failures.append((case.what, problem))
    return report


def _scene(case: SceneCase, path: Path) -> str:
    try:
        load_scene(path)
    except SceneError as exc:
        if exc.file != str(path):
            return f"the error names {exc.file!r}, not the file"
        if case.section and not (exc.entry or exc.field):
            return f"the error names no entry or field: {exc}"
        return ""
    except Exception as exc:  # noqa: BLE001
        return f"{type(exc).__name__}: {exc}"
    return "accepted"


@suite("fuzz")
def bench_fuzz(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """Utterances, rule programs and broken scenes at scale; every failure counted."""
    scale = 1 if opts.quick else 10
    sizes = {"utterances": 3_000 * scale, "programs": 1_000 * scale, "scenes": 300 * scale}
    progress.start("fuzz", 3)
    start = time.perf_counter()
    said_ = fuzz_utterances(sizes["utterances"], opts.seed)
    utter_s = time.perf_counter() - start
    progress.advance()
    programs = fuzz_programs(sizes["programs"], opts.seed)
    progress.advance()
    scenes = fuzz_scenes(sizes["scenes"], opts.seed)
    progress.advance()
    cpu = sorted(said_.cpu_s)
    wall = sorted(said_.wall_s)
    p = {"seed": opts.seed}
    return [
        Metric("utterances", said_.count, "count", p),
        Metric("utterance_failures", len(said_.failures), "count", p),
        Metric("utterances_per_s", said_.count / utter_s, "1/s", p),
        Metric("reply_cpu_p99", percentile(cpu, 0.99) * 1000, "ms", p),
        Metric("reply_cpu_max", cpu[-1] * 1000, "ms", p),
        Metric("reply_wall_max", wall[-1] * 1000, "ms", p),
        Metric("programs", programs.count, "count", {**p, "hostile": programs.hostile}),
        Metric("program_failures", len(programs.failures), "count", p),
        Metric("program_run_max", max(programs.run_s) * 1000, "ms", p),
        Metric("scenes", scenes.count, "count", p),
        Metric("scene_failures", len(scenes.failures), "count", p),
    ]
