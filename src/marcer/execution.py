"""Where an execution stands: the status the executor, the dispatcher's motion port and the
ROS sim node share (declared here, outside manipulation, so the dispatcher stays free of
the simulator)."""

from __future__ import annotations

from enum import StrEnum


class ExecStatus(StrEnum):
    """Where an execution stands."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    PREEMPTED = "preempted"
