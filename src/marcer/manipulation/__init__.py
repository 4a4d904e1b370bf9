"""Manipulation: a Task Factory of MTC-style tasks planned on PyBullet + OMPL, and execution.

Public surface:

| name | what |
|---|---|
| `Manipulator` | the Manipulation node: `plan(request, state, q, width)`, `commit`, `reset` |
| `TaskRequest`, `TaskFactory`, `TaskBase` | requests, the task registry, the task base |
| `Solution`, `Segment`, `Event` | the JSON-serialisable plan |
| `Executor`, `ExecStatus`, `ExecReport`, `execute` | running a plan in physics |
"""

from marcer.manipulation.executor import ExecReport, ExecStatus, Executor, execute
from marcer.manipulation.manipulator import DONE, Manipulator, RunResult
from marcer.manipulation.solution import Event, SceneInfo, Segment, Solution
from marcer.manipulation.tasks import TaskBase, TaskContext, TaskFactory, TaskRequest, TaskState

__all__ = [
    "DONE", "Event", "ExecReport", "ExecStatus", "Executor", "Manipulator", "RunResult",
    "SceneInfo", "Segment", "Solution", "TaskBase", "TaskContext", "TaskFactory", "TaskRequest",
    "TaskState",
    "execute",
]
