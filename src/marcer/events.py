"""What reaches the System from outside (person, UI, scenario, ROS): small typed events."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Say:
    """An utterance, as typed or as heard (the wake word is optional)."""

    text: str


@dataclass(frozen=True)
class Approve:
    """The person's answer to a pending rule draft: yes, no, or feedback to revise it."""

    text: str


@dataclass(frozen=True)
class Audio:
    """Recorded speech (a WAV file) to pass through wake word and speech to text."""

    path: str


@dataclass(frozen=True)
class MoveObject:
    """The person moves an object by hand: to a zone, surface, object, or [x, y]."""

    object: str
    to: str | tuple[float, float]


@dataclass(frozen=True)
class Execute:
    """Go ahead with the motion plan that waits for approval (the plan-preview gate)."""


@dataclass(frozen=True)
class RequireExecute:
    """Turn the plan-preview gate on or off: with it on, every motion waits for Execute."""

    on: bool


Event = Say | Approve | Audio | MoveObject | Execute | RequireExecute
