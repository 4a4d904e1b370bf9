"""Run scenario files against the System and check their expectations in physics."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from marcer.config import Settings
from marcer.events import Approve, Audio, Say
from marcer.scenario.spec import Expect, MoveSpec, Scenario, Step
from marcer.system import MoveError, System

_SPOKEN = frozenset({"say", "approve", "audio"})


@dataclass
class StepResult:
    """What one step did and whether its expectations held (the JSON `steps` entries)."""

    index: int
    kind: str
    passed: bool
    detail: str = ""
    intent: dict[str, Any] | None = None
    reply: str | None = None
    error: str | None = None
    actions: list[list[str]] = field(default_factory=list)


@dataclass
class ScenarioResult:
    """One scenario run (the JSON object `marcer scenario run --json` prints)."""

    scenario: str
    passed: bool
    sim_seconds: float
    wall_seconds: float
    steps: list[StepResult]

    def to_json(self) -> dict[str, Any]:
        """As specified in the scenario format."""
        return asdict(self)


class Runner:
    """Drives one System through a scenario's steps."""

    def __init__(self, scenario: Scenario, settings: Settings | None = None,
                 realtime: bool = False, overrides: dict[str, Any] | None = None):
        self.scenario = scenario
        opts = scenario.options
        base = settings or Settings()
        # The file's options, then what the command line insists on (--perception rgbd).
        self.settings = base.merged(perception=opts.perception, language=opts.language,
                                    start_time=opts.start_time, seed=opts.seed,
                                    step_timeout_s=opts.timeout).merged(**(overrides or {}))
        self.system = System(scenario.scene, self.settings, realtime=realtime)
        self._actions_mark = 0

    def run(self) -> ScenarioResult:
        """Run every step in order (a failed step does not stop the run)."""
        t0 = time.perf_counter()
        try:
            results = [self._run_step(step) for step in self.scenario.steps]
        finally:
            sim_s = self.system.clock.sim_s
            self.system.close()
        return ScenarioResult(self.scenario.path, all(r.passed for r in results), round(sim_s, 3),
                         round(time.perf_counter() - t0, 3), results)

    def run_step(self, step: Step) -> StepResult:
        """Run one step: act, advance until idle, or check expectations."""
        return self._run_step(step)

    def _run_step(self, step: Step) -> StepResult:
        result = StepResult(step.index, step.kind, True)
        timeout = self.settings.step_timeout_s
        if step.kind in _SPOKEN:
            event: Say | Approve | Audio = (
                Say(step.value) if step.kind == "say" else
                Approve(step.value) if step.kind == "approve" else
                Audio(self._audio_path(step.value)))
            self.system.submit(event)
            self._settle(result, timeout)
            intent = self.system.outcome.intent
            said = f"{step.kind} {step.value!r}" + (f" → {intent['type']}" if intent else "")
            result.detail = f"{said}; {result.detail}" if result.detail else said
        elif step.kind == "move":
            move: MoveSpec = step.value
            try:
                self.system.move_object(move.object, move.to)
            except MoveError as exc:
                result.passed, result.detail = False, str(exc)
                return result
            result.detail = f"moved {move.object} to {move.to}"
            self._settle(result, timeout)
        elif step.kind == "wait":
            self.system.advance(step.value)
            result.detail = f"waited {step.value:g} s"
            self._settle(result, timeout)
        else:
            self._check(step.value, result)
        out = self.system.outcome
        if step.kind in _SPOKEN:
            result.intent = out.intent
        result.reply = out.reply or None
        result.error = out.error.value if out.error else None
        return result

    def _audio_path(self, value: str) -> str:
        """An audio step's file, relative to the scenario file's folder."""
        path = Path(value)
        folder = Path(self.scenario.path).parent
        if not path.is_absolute() and Path(self.scenario.path).is_file():
            path = folder / path
        return str(path)

    def _settle(self, result: StepResult, timeout: float) -> None:
        if not self.system.run_until_idle(timeout):
            result.passed = False
            result.detail = (result.detail + "; " if result.detail else "") + (
                f"still busy after the {timeout:g} s timeout")

    def _check(self, expect: Expect, result: StepResult) -> None:
        failures: list[str] = []
        rel = self.system.relations()
        for a, b in expect.on or []:
            if not rel.on(a, b):
                failures.append(f"{a} is not on {b} (it rests on {rel.support_of(a) or 'nothing'})")
        for a, b in expect.not_on or []:
            if rel.on(a, b):
                failures.append(f"{a} is on {b}")
        for a, z in expect.in_ or []:
            if not rel.inside(a, z):
                failures.append(f"{a} is not in {z}")
        for a, z in expect.not_in or []:
            if rel.inside(a, z):
                failures.append(f"{a} is in {z}")
        if expect.holding is not None:
            held = rel.holding() or "nothing"
            if held != expect.holding:
                failures.append(f"holding {held}, expected {expect.holding}")
        executed = [list(a) for a in self.system.action_log[self._actions_mark:]]
        self._actions_mark = len(self.system.action_log)
        result.actions = executed
        failures += self._check_outcome(expect, executed)
        result.passed = not failures
        result.detail = "; ".join(failures) if failures else "all expectations hold"

    def _check_outcome(self, expect: Expect, executed: list[list[str]]) -> list[str]:
        """The non-physical expectations: error, reply, actions, draft, rules."""
        out = self.system.outcome
        failures = []
        if expect.error is not None:
            got = out.error.value if out.error else "none"
            if got != expect.error:
                failures.append(f"error {got}, expected {expect.error}")
        if expect.reply is not None and expect.reply.lower() not in out.reply.lower():
            failures.append(f"reply {out.reply!r} does not contain {expect.reply!r}")
        if expect.actions is not None and not _actions_match(expect.actions, executed):
            failures.append(f"actions {executed}, expected {expect.actions}")
        if expect.draft is not None:
            failures += _draft_failures(expect, self.system)
        if expect.rules is not None and self.system.rules.enabled_count() != expect.rules:
            failures.append(f"{self.system.rules.enabled_count()} rules enabled, expected "
                            f"{expect.rules}")
        return failures


def _draft_failures(expect: Expect, system: System) -> list[str]:
    """A draft is pending with the expected trigger class, place and seconds."""
    draft = system.approval.pending
    want = expect.draft
    assert want is not None
    if draft is None:
        return ["no rule draft is pending"]
    got = draft.trigger
    out = []
    if want.trigger is not None and got.get("class") != want.trigger:
        out.append(f"draft trigger {got.get('class')}, expected {want.trigger}")
    if want.where is not None and got.get("where") != want.where:
        out.append(f"draft place {got.get('where')}, expected {want.where}")
    if want.seconds is not None and (got.get("seconds") is None or
                                     abs(float(got["seconds"]) - want.seconds) > 1e-6):
        out.append(f"draft seconds {got.get('seconds')}, expected {want.seconds:g}")
    return out


def _actions_match(expected: list[list[str]], executed: list[list[str]]) -> bool:
    """Same actions in the same order; each expected entry may leave out trailing fields."""
    return len(expected) == len(executed) and all(
        got[:len(want)] == want for want, got in zip(expected, executed, strict=True))


def run_scenario(scenario: Scenario, settings: Settings | None = None) -> ScenarioResult:
    """Run one parsed scenario headless and return its result."""
    return Runner(scenario, settings).run()
