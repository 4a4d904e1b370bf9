"""Manipulation: a Task Factory of MTC-style tasks planned on PyBullet + OMPL, and execution.

Public surface:

| name | what |
|---|---|
| `Manipulator`, `TaskRun` | the Task Factory's host: `plan`, `commit`, `reset`; `run` |
| `TaskRequest`, `TaskFactory`, `TaskBase` | requests, the task registry, the task base |
| `Solution`, `Segment`, `HandEvent` | the JSON-serialisable plan |
| `Executor`, `ExecReport`, `execute` | running a plan in physics (`marcer.execution.ExecStatus`) |
| `FailureKind`, `Reason`, `TaskFailure` | why planning or execution failed, as data |
| `sim_motion.SimMotion` | the dispatcher's MotionPort over the simulated world |
"""

from marcer.manipulation.executor import ExecReport, Executor, execute
from marcer.manipulation.manipulator import DONE, Manipulator, TaskRun
from marcer.manipulation.reasons import FailureKind, Reason, TaskFailure
from marcer.manipulation.solution import HandEvent, SceneInfo, Segment, Solution
from marcer.manipulation.tasks import TaskBase, TaskContext, TaskFactory, TaskRequest, TaskState

__all__ = [
    "DONE", "ExecReport", "Executor", "FailureKind", "HandEvent", "Manipulator", "Reason",
    "SceneInfo", "Segment", "Solution", "TaskBase", "TaskContext", "TaskFactory", "TaskFailure",
    "TaskRequest", "TaskRun", "TaskState",
    "execute",
]
