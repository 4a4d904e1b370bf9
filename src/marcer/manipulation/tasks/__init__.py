"""The Task Factory and its tasks; importing this package registers every task type."""

from marcer.manipulation.tasks import (  # noqa: F401  (each module registers its task)
    close_hand,
    move_to,
    open_hand,
    pick,
    place,
    pour,
    ready,
    wave,
    wipe,
)
from marcer.manipulation.tasks.base import (
    TaskBase,
    TaskContext,
    TaskFactory,
    TaskRequest,
    TaskState,
)

__all__ = ["TaskBase", "TaskContext", "TaskFactory", "TaskRequest", "TaskState"]
