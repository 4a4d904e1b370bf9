"""What an action type declaration says: argument kinds, hand preconditions, effects, words.

An `ActionSpec` is data; the parts that act on it (the rule sandbox and interpreter, the
dispatcher, the Task Factory, the feedback, the UI) read it and never list action types
themselves. `declare()` puts a spec in `ACTIONS`, the one registry of action types.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from functools import cached_property

from marcer.errors import ErrorCode, Failure
from marcer.registry import Registry
from marcer.scene.spec import CONTAINER_KINDS


class Shape(StrEnum):
    """How an argument is written."""

    NAME = "name"
    """Words naming something in the scene (rule programs resolve them)."""
    XY = "xy"
    """[x, y] in metres, world frame."""
    GOAL = "goal"
    """A goal of literals; planned, so never written in a rule program."""


@dataclass(frozen=True)
class ArgKind:
    """What an argument names, and the code when a rule program's value does not fit."""

    name: str
    doc: str
    shape: Shape = Shape.NAME
    unknown: ErrorCode = ErrorCode.UNKNOWN_PLACE
    """The code when the words name nothing in the scene (or are not words)."""
    object_only: ErrorCode | None = None
    """When set, the name must be an object (not a surface or zone); else this code. Such an
    argument is what the hand acts on (the Task Factory request's `object`)."""
    words_ok: bool = False
    """Words that name nothing in the scene are kept as they are (named poses)."""
    not_held: bool = False
    """The held object cannot be the argument (SAME_OBJECT): nothing goes on itself."""


OBJECT = ArgKind("object", "an object to grasp", unknown=ErrorCode.UNKNOWN_OBJECT,
                 object_only=ErrorCode.NOT_GRASPABLE)
CONTAINER = ArgKind("container", "an object to pour into", unknown=ErrorCode.UNKNOWN_OBJECT,
                    object_only=ErrorCode.UNKNOWN_OBJECT)
PLACE = ArgKind("place", "a surface, board, shelf, area, zone or object to put the held "
                "object on", not_held=True)
SURFACE = ArgKind("surface", "a surface to wipe")
POSE = ArgKind("pose", "a named pose or place", words_ok=True)
XY = ArgKind("xy", "a spot [x, y] in metres on the target", shape=Shape.XY)
GOAL = ArgKind("goal", "a goal to plan for", shape=Shape.GOAL)


@dataclass(frozen=True)
class Arg:
    """One argument: the rule API's parameter name and its kind."""

    name: str
    kind: ArgKind
    keyword: bool = False
    """An optional keyword (place's xy) rather than the one positional argument."""


@dataclass(frozen=True)
class Precondition:
    """What the hand must hold before the action starts, and the one code when it does not."""

    holding: bool
    """True: something must be held; False: the hand must be empty."""
    code: ErrorCode
    thing: str = ""
    """What must be held, in words ("a sponge"); the NOT_HOLDING sentence names it."""
    kinds: frozenset[str] = frozenset()
    """The held object's kind must be one of these (empty: any object)."""

    @property
    def needs(self) -> str:
        """The precondition in words: "an empty hand", "a sponge in the hand"."""
        return f"{self.thing} in the hand" if self.holding else "an empty hand"

    def failure(self, op: str, held: str | None, held_kind: str | None) -> Failure | None:
        """Why `op` cannot start with `held` in the hand (of `held_kind`), or None if it can."""
        if not self.holding:
            if held is None:
                return None
            return Failure(self.code, held, f"{op} needs an empty hand; it holds {held}")
        if held is not None and (not self.kinds or held_kind in self.kinds):
            return None
        holds = f"the {held}" if held is not None else "nothing"
        return Failure(self.code, self.thing, f"{op} needs {self.needs}; it holds {holds}")


HAND_EMPTY = Precondition(holding=False, code=ErrorCode.HAND_FULL)
HOLDING = Precondition(holding=True, code=ErrorCode.NOT_HOLDING, thing="something")
HOLDING_SPONGE = Precondition(holding=True, code=ErrorCode.NOT_HOLDING, thing="a sponge",
                              kinds=frozenset({"sponge"}))
HOLDING_CONTAINER = Precondition(holding=True, code=ErrorCode.NOT_HOLDING, thing="a container",
                                 kinds=CONTAINER_KINDS)


class Effect(StrEnum):
    """What a fresh perception must show once the action ran (the dispatcher checks it)."""

    NONE = "none"
    """Nothing perception can check (a gesture, a free move, the gripper closing)."""
    HOLDS_TARGET = "holds_target"
    """The hand holds the target."""
    ON_TARGET = "on_target"
    """The object picked last rests on (or in) the target and the hand is empty."""
    HAND_EMPTY = "hand_empty"
    """The hand holds nothing."""
    KEEPS_HOLD = "keeps_hold"
    """The hand still holds what it held when the action started."""
    GOAL_HOLDS = "goal_holds"
    """The goal holds once its planned steps ran (else it is planned again)."""

    def hand_after(self, held: str | None, target: str | None) -> str | None:
        """What the hand holds after the action succeeds (rule programs track it)."""
        if self is Effect.HOLDS_TARGET:
            return target
        if self in (Effect.ON_TARGET, Effect.HAND_EMPTY):
            return None
        return held


@dataclass(frozen=True)
class ActionSpec:
    """One action type: its arguments, precondition, verifiable effect and words."""

    name: str
    summary: str
    """One line for lists and help: "pick up an object"."""
    progress: str
    """Said when the action starts; {t} is its target ("Picking up the {t}.")."""
    phrase: str
    """What a rule description says the robot will do; {t} is the target ("pick up {t}")."""
    args: tuple[Arg, ...] = ()
    precondition: Precondition | None = None
    effect: Effect = Effect.NONE
    gesture: bool = False
    """An arm motion with no object that leaves the hand as it is: a generated rule may
    put it between any two steps (the LLM's program grammar reads it)."""

    def __post_init__(self) -> None:
        positional = [a for a in self.args if not a.keyword]
        # An Action carries one target (or goal) and an optional xy: nothing else fits.
        if len(positional) > 1:
            raise ValueError(f"action {self.name!r}: at most one positional argument")
        if any(a.kind is not XY for a in self.args if a.keyword):
            raise ValueError(f"action {self.name!r}: the only keyword argument kind is xy")

    @cached_property
    def target(self) -> Arg | None:
        """The positional argument (Action.target, or Action.goal for a goal), if any."""
        return next((a for a in self.args if not a.keyword), None)

    @cached_property
    def keywords(self) -> frozenset[str]:
        """Names of the optional keyword arguments."""
        return frozenset(a.name for a in self.args if a.keyword)

    @cached_property
    def plans_goal(self) -> bool:
        """Whether it carries a goal for the task planner instead of a target."""
        return self.target is not None and self.target.kind is GOAL

    @cached_property
    def rule_call(self) -> bool:
        """Whether rule programs may call it (every argument can be written in one)."""
        return not self.plans_goal

    @cached_property
    def signature(self) -> str:
        """The rule API call: "place(place, xy=None)"."""
        args = [a.name if not a.keyword else f"{a.name}=None" for a in self.args]
        return f"{self.name}({', '.join(args)})"

    def progress_sentence(self, target: str | None) -> str:
        """The progress message spoken when the action starts ("Picking up the red block.")."""
        return self.progress.format(t=target or "place")

    def unmet(self, held: str | None, held_kind: str | None) -> Failure | None:
        """The failed precondition with this in the hand, or None when it may start."""
        if self.precondition is None:
            return None
        return self.precondition.failure(self.name, held, held_kind)


ACTIONS: Registry[ActionSpec] = Registry("action type")
"""Every action type, in declaration order."""


def declare(spec: ActionSpec) -> ActionSpec:
    """Register an action type under its name (once) and return it."""
    return ACTIONS.add(spec.name, spec)


def spec_of(op: str) -> ActionSpec:
    """The spec of an action type, or a ValueError naming the known ones."""
    if op not in ACTIONS:
        raise ValueError(f"unknown action {op!r} (known: {', '.join(ACTIONS)})")
    return ACTIONS.get(op)


def specs() -> list[ActionSpec]:
    """Every declared action type, in declaration order."""
    return [ACTIONS.get(name) for name in ACTIONS]
