"""What the dispatcher tells everyone else (UI, speech, scenario runner, ROS) as it works."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from marcer.errors import ErrorCode, sentence


class State(StrEnum):
    """MARCER's dispatcher states."""

    IDLE = "IDLE"
    TASK_PLANNING = "TASK_PLANNING"
    PLANNING = "PLANNING"
    EXECUTING = "EXECUTING"
    VERIFYING = "VERIFYING"
    RECOVERY = "RECOVERY"
    AWAITING_EXECUTE = "AWAITING_EXECUTE"
    """A motion plan is shown and waits for the person's Execute (when that is required)."""


@dataclass(frozen=True)
class Feedback:
    """One state change or progress report of the dispatcher."""

    state: State
    action: str = ""
    """The current action, e.g. "pick red block"."""
    progress: float = 0.0
    """0..1 through the current action list."""
    error: ErrorCode | None = None
    what: str = ""
    """The object or place the error concerns."""
    message: str = ""
    """A sentence for the person: progress, or the error's sentence."""
    done: bool = False
    """True on the report that ends an action list (success or failure)."""
    job: int = 0
    """The action list (as submit() numbered it) this report is about."""

    @classmethod
    def failed(cls, state: State, action: str, code: ErrorCode, what: str,
               job: int = 0) -> Feedback:
        """The report of a failure, with its spoken sentence."""
        return cls(state, action, error=code, what=what, message=sentence(code, what), done=True,
                   job=job)
