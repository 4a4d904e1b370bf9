"""Rules as data: a trigger (MARCER's four classes), a repeat policy and a rule program.

| trigger class | dataclass          | fires when                                              |
|---------------|--------------------|---------------------------------------------------------|
| `none`        | `NoTrigger`        | once, on the first tick after the rule is added         |
| `time`        | `TimeTrigger`      | a delay has passed, a period elapses, a time of day comes |
| `zone`        | `ZoneTrigger`      | a matching object *enters* a zone, area or surface      |
| `zone_time`   | `ZoneTimeTrigger`  | a matching object has stayed there for `seconds`        |
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Any, ClassVar

from marcer.actions import Action
from marcer.planning.goals import parse_goal

WEEKDAYS = ("mon", "tue", "wed", "thu", "fri", "sat", "sun")
_HHMM = re.compile(r"^([01]?\d|2[0-3]):([0-5]\d)(?::([0-5]\d))?$")


class Repeat(StrEnum):
    """Whether a rule fires once (then disables itself) or every time its trigger fires."""

    ONCE = "once"
    EVERY_TIME = "every_time"


@dataclass(frozen=True)
class NoTrigger:
    """Run once, now (MARCER's `none`)."""

    cls: ClassVar[str] = "none"

    def to_json(self) -> dict[str, Any]:
        """The trigger as `marcer interpret` and the rule export write it."""
        return {"class": self.cls, "where": None, "seconds": None}

    def describe(self) -> str:
        """Words for the trigger, as the robot says them."""
        return "now"


@dataclass(frozen=True)
class TimeTrigger:
    """After a delay, every period, or at a time of day (optionally on given weekdays)."""

    cls: ClassVar[str] = "time"
    after_s: float | None = None
    """Delay from when the rule is added ("in 2 minutes"), seconds."""
    every_s: float | None = None
    """Period ("every 10 minutes"), seconds; the first firing is one period after adding."""
    at: str | None = None
    """Time of day "HH:MM[:SS]" ("every day at 9 am")."""
    weekdays: tuple[int, ...] = ()
    """With `at`: the days it applies on, 0 = Monday; empty = every day."""

    def __post_init__(self) -> None:
        given = [x for x in (self.after_s, self.every_s, self.at) if x is not None]
        if len(given) != 1:
            raise ValueError("a time trigger needs exactly one of after_s, every_s or at")
        for v in (self.after_s, self.every_s):
            if v is not None and not v >= 0:
                raise ValueError(f"a time trigger's seconds must be >= 0, not {v}")
        if self.every_s is not None and self.every_s <= 0:
            raise ValueError("a periodic trigger needs a period > 0 s")
        if self.at is not None and not _HHMM.match(self.at):
            raise ValueError(f"time of day {self.at!r}: expected HH:MM")
        if self.weekdays and self.at is None:
            raise ValueError("weekdays only apply to a time-of-day trigger")
        if any(not 0 <= d <= 6 for d in self.weekdays):
            raise ValueError("weekdays are 0 (Monday) to 6 (Sunday)")
        object.__setattr__(self, "weekdays", tuple(sorted(set(self.weekdays))))

    @property
    def seconds(self) -> float | None:
        """The delay or period, seconds (None for a time of day)."""
        return self.after_s if self.after_s is not None else self.every_s

    def time_of_day_s(self) -> float:
        """`at` as seconds after midnight."""
        m = _HHMM.match(self.at or "")
        if m is None:
            raise ValueError("not a time-of-day trigger")
        return int(m.group(1)) * 3600 + int(m.group(2)) * 60 + int(m.group(3) or 0)

    def to_json(self) -> dict[str, Any]:
        """The trigger as `marcer interpret` and the rule export write it."""
        out: dict[str, Any] = {"class": self.cls, "where": None, "seconds": self.seconds}
        if self.after_s is not None:
            out["after_s"] = self.after_s
        if self.every_s is not None:
            out["every_s"] = self.every_s
        if self.at is not None:
            out["at"] = self.at
            out["weekdays"] = [WEEKDAYS[d] for d in self.weekdays]
        return out

    def describe(self) -> str:
        """Words for the trigger, as the robot says them."""
        if self.after_s is not None:
            return f"in {_duration(self.after_s)}"
        if self.every_s is not None:
            return f"every {_duration(self.every_s)}"
        days = ", ".join(WEEKDAYS[d].title() for d in self.weekdays) if self.weekdays else "day"
        return f"every {days} at {self.at}"


@dataclass(frozen=True)
class ZoneTrigger:
    """An object (`what`), any object of a category, or anything (neither) enters `where`."""

    cls: ClassVar[str] = "zone"
    where: str
    """A zone, area, surface, board or shelf."""
    what: str | None = None
    """One object's name."""
    category: str | None = None
    """A category ("snacks") or kind ("cup") every matching object has."""

    def __post_init__(self) -> None:
        if not self.where:
            raise ValueError("a zone trigger needs a place")
        if self.what is not None and self.category is not None:
            raise ValueError("give an object or a category, not both")

    def subject(self) -> str:
        """What the trigger watches, in words."""
        if self.what:
            return f"the {self.what}"
        return f"a {self.category}" if self.category else "something"

    def to_json(self) -> dict[str, Any]:
        """The trigger as `marcer interpret` and the rule export write it."""
        return {"class": self.cls, "where": self.where, "seconds": None, "what": self.what,
                "category": self.category}

    def describe(self) -> str:
        """Words for the trigger, as the robot says them."""
        return f"when {self.subject()} is put in {self.where}"


@dataclass(frozen=True)
class ZoneTimeTrigger(ZoneTrigger):
    """A matching object has stayed in `where` continuously for `seconds`."""

    cls: ClassVar[str] = "zone_time"
    seconds: float = 0.0
    """How long the object must stay, seconds."""

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.seconds >= 0:
            raise ValueError("a zone_time trigger needs seconds >= 0")

    def to_json(self) -> dict[str, Any]:
        """The trigger as `marcer interpret` and the rule export write it."""
        return {**super().to_json(), "seconds": self.seconds}

    def describe(self) -> str:
        """Words for the trigger, as the robot says them."""
        return f"when {self.subject()} has been in {self.where} for {_duration(self.seconds)}"


Trigger = NoTrigger | TimeTrigger | ZoneTrigger | ZoneTimeTrigger


def trigger_from_json(data: dict[str, Any]) -> Trigger:
    """Build a trigger from its JSON / YAML form (the inverse of `to_json`)."""
    cls = data.get("class")
    if cls == "none":
        return NoTrigger()
    if cls == "time":
        days = tuple(d if isinstance(d, int) else WEEKDAYS.index(str(d).lower()[:3])
                     for d in data.get("weekdays") or ())
        return TimeTrigger(after_s=_num(data.get("after_s")), every_s=_num(data.get("every_s")),
                           at=data.get("at"), weekdays=days)
    if cls == "zone":
        return ZoneTrigger(where=str(data.get("where") or ""), what=data.get("what"),
                           category=data.get("category"))
    if cls == "zone_time":
        return ZoneTimeTrigger(where=str(data.get("where") or ""), what=data.get("what"),
                               category=data.get("category"),
                               seconds=float(data.get("seconds") or 0.0))
    raise ValueError(f"unknown trigger class {cls!r} (expected none, time, zone or zone_time)")


def default_repeat(trigger: Trigger) -> Repeat:
    """`none` and delays run once; periods, times of day and zones every time."""
    if isinstance(trigger, NoTrigger):
        return Repeat.ONCE
    if isinstance(trigger, TimeTrigger) and trigger.after_s is not None:
        return Repeat.ONCE
    return Repeat.EVERY_TIME


@dataclass(frozen=True)
class Rule:
    """One trigger-action rule: what fires it, what it does, and how the person said it."""

    name: str
    """Unique; by convention the rule program's function name."""
    trigger: Trigger
    source: str = ""
    """The rule program (MARCER-style Python source, run by the sandbox); empty = `actions`."""
    actions: tuple[Action, ...] = ()
    """The action list the program produced when the rule was drafted (a preview)."""
    utterance: str = ""
    """What the person said."""
    description: str = ""
    """The human-readable description the person approved."""
    repeat: Repeat | None = None
    """None: the trigger's default (see `default_repeat`)."""
    enabled: bool = True
    order: int = 0
    """Priority: 0 runs first; the monitor keeps orders dense."""
    created_s: float = 0.0
    """Simulation time when the rule was added (s)."""
    fired_s: float | None = None
    """Simulation time it last fired (s), None if never."""
    fire_count: int = 0
    extra: dict[str, Any] = field(default_factory=dict, compare=False)
    """Free-form data for other parts (e.g. the approval session), kept by the store."""

    def __post_init__(self) -> None:
        if not self.name.strip():
            raise ValueError("a rule needs a name")
        if self.repeat is None:
            object.__setattr__(self, "repeat", default_repeat(self.trigger))
        elif not isinstance(self.repeat, Repeat):
            object.__setattr__(self, "repeat", Repeat(self.repeat))
        if not self.source and not self.actions:
            raise ValueError(f"rule {self.name!r} needs a program or an action list")

    def describe(self) -> str:
        """The approved description, or one made from the trigger and actions."""
        if self.description:
            return self.description
        what = ", then ".join(str(a) for a in self.actions) or f"run {self.name}"
        return f"{self.trigger.describe()}, {what}"

    def with_(self, **changes: Any) -> Rule:
        """A copy with some fields replaced."""
        return replace(self, **changes)

    def to_json(self) -> dict[str, Any]:
        """Everything about the rule, JSON / YAML ready (the export format)."""
        return {"name": self.name, "trigger": self.trigger.to_json(),
                "repeat": str(self.repeat), "enabled": self.enabled, "order": self.order,
                "utterance": self.utterance, "description": self.describe(),
                "actions": [action_to_json(a) for a in self.actions], "source": self.source,
                "created_s": self.created_s, "fired_s": self.fired_s,
                "fire_count": self.fire_count, "extra": self.extra}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Rule:
        """Build a rule from its exported form; raises ValueError on bad fields."""
        if not isinstance(data, dict) or "name" not in data or "trigger" not in data:
            raise ValueError("a rule needs at least a name and a trigger")
        actions = tuple(_action(a) for a in data.get("actions") or ())
        return cls(name=str(data["name"]), trigger=trigger_from_json(dict(data["trigger"])),
                   source=str(data.get("source") or ""), actions=actions,
                   utterance=str(data.get("utterance") or ""),
                   description=str(data.get("description") or ""),
                   repeat=Repeat(data["repeat"]) if data.get("repeat") else None,
                   enabled=bool(data.get("enabled", True)), order=int(data.get("order", 0)),
                   created_s=float(data.get("created_s") or 0.0),
                   fired_s=_num(data.get("fired_s")), fire_count=int(data.get("fire_count", 0)),
                   extra=dict(data.get("extra") or {}))


def action_to_json(a: Action) -> list[Any]:
    """["pick", "cheezit"], ["place", "top shelf", [x, y]], ["achieve", "on(a, b)"]."""
    out: list[Any] = a.to_json()
    if a.xy is not None:
        out.append([a.xy[0], a.xy[1]])
    return out


def _action(a: Any) -> Action:
    if not isinstance(a, list | tuple) or not a:
        raise ValueError(f"an action is [op, target], not {a!r}")
    op = str(a[0])
    target = str(a[1]) if len(a) > 1 and a[1] is not None else None
    if op == "achieve":
        return Action(op, goal=parse_goal(target or ""))
    xy = (float(a[2][0]), float(a[2][1])) if len(a) > 2 and a[2] is not None else None
    return Action(op, target, xy=xy)


def _num(v: Any) -> float | None:
    return None if v is None else float(v)


def _duration(seconds: float) -> str:
    s = float(seconds)
    for unit, size in (("hour", 3600), ("minute", 60)):
        if s >= size and s % size == 0:
            n = int(s // size)
            return f"{n} {unit}" + ("s" if n != 1 else "")
    n_s = int(s) if s == int(s) else s
    return f"{n_s} second" + ("s" if n_s != 1 else "")


class EventKind(StrEnum):
    """What happened to a rule; every change, firing, result and error is one event."""

    ADDED = "added"
    REMOVED = "removed"
    ENABLED = "enabled"
    DISABLED = "disabled"
    RENAMED = "renamed"
    MOVED = "moved"
    FIRED = "fired"
    """The trigger fired; the firing waits in the queue."""
    SKIPPED = "skipped"
    """The trigger fired while the rule's previous firing was still queued or running."""
    DROPPED = "dropped"
    """A queued firing was discarded (rule disabled or removed, or a stop)."""
    DISPATCHED = "dispatched"
    """The program ran and its action list went to the dispatcher."""
    FINISHED = "finished"
    FAILED = "failed"


@dataclass(frozen=True)
class RuleEvent:
    """One entry of the rule event log."""

    kind: EventKind
    rule: str
    time_s: float
    """Simulation time (s)."""
    firing: int | None = None
    """The firing id, for fired / dispatched / finished / failed."""
    error: str | None = None
    """An ErrorCode value when something failed."""
    detail: str = ""

    def to_json(self) -> dict[str, Any]:
        """The event as JSON-ready data."""
        return {"kind": str(self.kind), "rule": self.rule, "time_s": round(self.time_s, 4),
                "firing": self.firing, "error": self.error, "detail": self.detail}
