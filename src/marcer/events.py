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
class Hypotheses:
    """What the always-on microphone heard in one utterance addressed to the robot."""

    n_best: tuple[str, ...]
    """Candidate texts after the wake word, best first."""
    scores: tuple[float, ...] = ()
    """Each candidate's mean token log-probability (NaN: unknown)."""
    bare: bool = False
    """Only the wake word was said; the command follows."""
    start_s: float = 0.0
    """Where the utterance starts in the stream (s)."""
    end_s: float = 0.0
    """Where its speech ends in the stream (s)."""
    spoken_at: float = 0.0
    """time.monotonic() at the end of speech (the latency is measured from it)."""
    wake_score: float = float("nan")
    """How sure the wake phrase was (NaN: not scored, or none was needed)."""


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


Event = Say | Approve | Audio | Hypotheses | MoveObject | Execute | RequireExecute
