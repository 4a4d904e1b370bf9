"""Scenario files: a scene, options, and steps (say, approve, audio, move, wait, expect)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from marcer.config import LanguageName, PerceptionName
from marcer.errors import ErrorCode
from marcer.plugins import LANGUAGE_BACKENDS, PERCEPTION_MODES
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneError, SceneSpec, load_scene, parse_scene
from marcer.yamlio import load_yaml

STEP_KINDS = ("say", "approve", "audio", "move", "wait", "expect")


class ScenarioError(ValueError):
    """A scenario that cannot be run; names the file, the step and the field."""

    def __init__(self, message: str, *, file: str = "", step: str = "", field: str = ""):
        parts = [p for p in (file, step, field) if p]
        super().__init__(": ".join([*parts, message]))


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Options(_Model):
    """Run options; all optional."""

    perception: PerceptionName = PERCEPTION_MODES.default
    language: LanguageName = LANGUAGE_BACKENDS.default
    start_time: str | None = None
    seed: int = 0
    timeout: float = Field(default=300.0, gt=0)


class DraftExpect(_Model):
    """A pending rule draft with this trigger class, place and delay / duration."""

    trigger: Literal["none", "time", "zone", "zone_time"] | None = None
    where: str | None = None
    seconds: float | None = None


Pair = tuple[str, str]


class Expect(_Model):
    """Expectations: every key that is given must hold."""

    on: list[Pair] | None = None
    not_on: list[Pair] | None = None
    in_: list[Pair] | None = Field(default=None, alias="in")
    not_in: list[Pair] | None = None
    holding: str | None = None
    error: str | None = None
    reply: str | None = None
    draft: DraftExpect | None = None
    rules: int | None = Field(default=None, ge=0)
    actions: list[list[str]] | None = None

    @field_validator("error")
    @classmethod
    def _known_code(cls, v: str | None) -> str | None:
        if v is None or v.lower() == "none":
            return None if v is None else "none"
        if v not in ErrorCode.__members__:
            raise ValueError(f"unknown error code {v!r} (expected none or one of "
                             f"{', '.join(ErrorCode.__members__)})")
        return v

    @field_validator("on", "not_on", "in_", "not_in", mode="before")
    @classmethod
    def _pairs(cls, v: Any) -> Any:
        if isinstance(v, list) and v and isinstance(v[0], str):
            return [v]  # a single pair written flat: [a, b]
        return v


class MoveSpec(_Model):
    """The person moves an object by hand."""

    object: str
    to: str | tuple[float, float]


@dataclass(frozen=True)
class Step:
    """One step: its kind and its value (text, seconds, a move or expectations)."""

    index: int
    kind: str
    value: Any


@dataclass(frozen=True)
class Scenario:
    """A parsed, validated scenario."""

    path: str
    scene: SceneSpec
    options: Options
    steps: list[Step] = field(default_factory=list)


def _step(raw: Any, index: int, file: str) -> Step:
    label = f"steps[{index}]"
    if not isinstance(raw, dict) or len(raw) != 1:
        raise ScenarioError(f"a step is a mapping with one key, one of {', '.join(STEP_KINDS)}",
                            file=file, step=label)
    (kind, value), = raw.items()
    if kind not in STEP_KINDS:
        raise ScenarioError(f"unknown step kind {kind!r} (expected one of {', '.join(STEP_KINDS)})",
                            file=file, step=label)
    label = f"{label} {kind}"
    try:
        if kind in ("say", "approve", "audio"):
            if isinstance(value, bool) or not isinstance(value, str | int | float):
                raise ValueError("expected text")
            text = str(value).strip()
            if not text:
                raise ValueError("expected text, got nothing")
            return Step(index, kind, text)
        if kind == "wait":
            if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
                raise ValueError("expected a number of seconds ≥ 0")
            return Step(index, kind, float(value))
        if kind == "move":
            return Step(index, kind, MoveSpec.model_validate(value))
        return Step(index, kind, Expect.model_validate(value))
    except ValidationError as exc:
        err = exc.errors()[0]
        where = ".".join(str(x) for x in err["loc"]).replace("in_", "in")
        msg = str(err["msg"]).removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        raise ScenarioError(msg, file=file, step=label, field=where) from None
    except ValueError as exc:
        raise ScenarioError(str(exc), file=file, step=label) from None


def inline_scenario(scene_path: str | Path, commands: list[str]) -> Scenario:
    """A scenario that says each command in turn to a scene (`marcer run`)."""
    try:
        scene = load_scene(scene_path)
    except SceneError as exc:
        raise ScenarioError(str(exc)) from None
    steps = [Step(i, "say", c) for i, c in enumerate(commands)]
    return Scenario(f"{scene_path} (commands)", scene, Options(), steps)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file and its scene; names are checked against the scene."""
    path = Path(path)
    file = str(path)
    try:
        raw = load_yaml(path.read_text())
    except OSError as exc:
        raise ScenarioError(f"cannot read: {exc.strerror}", file=file) from None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"not valid YAML: {exc}", file=file) from None
    if not isinstance(raw, dict):
        raise ScenarioError("a scenario is a mapping with scene and steps", file=file)
    unknown = set(raw) - {"scene", "options", "steps"}
    if unknown:
        raise ScenarioError(f"unknown key {sorted(unknown)[0]!r}", file=file)
    scene_raw = raw.get("scene")
    try:
        if isinstance(scene_raw, str):
            scene = load_scene(path.parent / scene_raw)
        elif isinstance(scene_raw, dict):
            scene = parse_scene(scene_raw, file=f"{file}: scene")
        else:
            raise ScenarioError("scene: give a path to a scene file or an inline scene", file=file)
    except SceneError as exc:
        raise ScenarioError(str(exc), file=file if isinstance(scene_raw, str) else "") from None
    try:
        options = Options.model_validate(raw.get("options") or {})
    except ValidationError as exc:
        err = exc.errors()[0]
        raise ScenarioError(str(err["msg"]).removeprefix("Value error, "), file=file,
                            field="options." + ".".join(str(x) for x in err["loc"])) from None
    steps_raw = raw.get("steps")
    if not isinstance(steps_raw, list) or not steps_raw:
        raise ScenarioError("steps: expected a list of steps", file=file)
    steps = [_step(s, i, file) for i, s in enumerate(steps_raw)]
    scenario = Scenario(file, scene, options, steps)
    check_names(scenario)
    return scenario


def check_names(scenario: Scenario) -> None:
    """Every name a step uses must exist in the scene."""
    layout = Layout(scenario.scene)
    objects = set(layout.objects)
    places = set(layout.regions) | set(layout.shelves)
    zones_areas = set(layout.zones) | {r.name for r in layout.regions.values() if r.kind == "area"}

    def need(name: str, allowed: set[str], what: str, step: Step, fld: str) -> None:
        if name not in allowed:
            raise ScenarioError(f"{name!r} is not {what} in the scene", file=scenario.path,
                                step=f"steps[{step.index}] {step.kind}", field=fld)

    for step in scenario.steps:
        if step.kind == "move":
            need(step.value.object, objects, "an object", step, "object")
            if isinstance(step.value.to, str):
                need(step.value.to, objects | places | set(layout.zones),
                     "an object, surface or zone", step, "to")
        if step.kind != "expect":
            continue
        e: Expect = step.value
        for key, pairs, second, what in (("on", e.on, objects | places, "an object or surface"),
                                         ("not_on", e.not_on, objects | places,
                                          "an object or surface"),
                                         ("in", e.in_, zones_areas, "a zone or area"),
                                         ("not_in", e.not_in, zones_areas, "a zone or area")):
            for a, b in pairs or []:
                need(a, objects, "an object", step, key)
                need(b, second, what, step, key)
        if e.holding is not None and e.holding != "nothing":
            need(e.holding, objects, "an object (or nothing)", step, "holding")
        if e.draft is not None and e.draft.where is not None:
            need(e.draft.where, places | set(layout.zones), "a zone or surface", step,
                 "draft.where")
