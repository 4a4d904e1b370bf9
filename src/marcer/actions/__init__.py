"""Action types: one declaration each (`ActionSpec`), and the primitive `Action`.

Each action type is declared once, in its own module here (`pick.py`, `place.py`, ...),
with its arguments and their kinds, the hand precondition and the one error code when it
fails, the effect the dispatcher verifies, the progress sentence and a one-line summary.
The rule sandbox's whitelist, the rule interpreter, the dispatcher's checks, the feedback
sentences, `Action` validation, the Task Factory's registration and the UI's list all read
`ACTIONS`; none of them names the action types again.

Why here and not inside `manipulation/tasks/` beside each task: the tasks import OMPL and
PyBullet (motion planning, the planning scene), and importing any module of
`marcer.manipulation` runs that package's `__init__` (executor, manipulator, simulator).
Rules, language, dispatch and `marcer rules check` must stay free of the simulator, and the
core must not depend on the manipulation layer. So the specs form a light core package that
imports only errors, the registry, scene kinds and goals; each task module names its spec
(`@TaskFactory.register(pick.SPEC)` in `manipulation/tasks/pick.py`) and each spec module
names its task in its docstring, so the pair is one step apart.

| name | what |
|---|---|
| `Action` | one primitive action, checked against its spec |
| `ActionSpec`, `Arg`, `ArgKind`, `Precondition`, `Effect` | what a declaration says |
| `ACTIONS`, `spec_of`, `specs` | the registry of action types |
| `HAND_EMPTY`, `HOLDING`, `HOLDING_SPONGE`, `HOLDING_CONTAINER` | the hand preconditions |
| `PRECONDITION_CODES` | every code a failed precondition gives |
"""

from marcer.actions import (  # noqa: F401  (each module declares its action type)
    achieve,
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
from marcer.actions.action import Action
from marcer.actions.spec import (
    ACTIONS,
    CONTAINER,
    GOAL,
    HAND_EMPTY,
    HOLDING,
    HOLDING_CONTAINER,
    HOLDING_SPONGE,
    OBJECT,
    PLACE,
    POSE,
    SURFACE,
    XY,
    ActionSpec,
    Arg,
    ArgKind,
    Effect,
    Precondition,
    Shape,
    spec_of,
    specs,
)

PRECONDITION_CODES = frozenset(s.precondition.code for s in specs() if s.precondition)
"""The codes a failed hand precondition gives, from any part."""

__all__ = [
    "ACTIONS", "CONTAINER", "GOAL", "HAND_EMPTY", "HOLDING", "HOLDING_CONTAINER",
    "HOLDING_SPONGE", "OBJECT", "PLACE", "POSE", "PRECONDITION_CODES", "SURFACE", "XY", "Action",
    "ActionSpec", "Arg", "ArgKind", "Effect", "Precondition", "Shape", "spec_of", "specs",
]
