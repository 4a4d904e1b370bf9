"""The primitive `Action` that rules, language and planning hand to the Action Dispatcher."""

from __future__ import annotations

from dataclasses import dataclass

from marcer.actions.spec import ActionSpec, spec_of
from marcer.planning.goals import Goal


@dataclass(frozen=True)
class Action:
    """One primitive action with its target; a goal-planning action carries a goal instead.

    Checked against its type's spec: a target where the spec takes one (and only there), xy
    only where it has an xy keyword, a goal only for goal planning.
    """

    op: str
    """The action type (a name in `marcer.actions.ACTIONS`)."""
    target: str | None = None
    """The spec's positional argument: an object, place, container, surface or pose."""
    xy: tuple[float, float] | None = None
    """For place: an exact spot on the target surface."""
    goal: Goal | None = None

    def __post_init__(self) -> None:
        spec = spec_of(self.op)
        arg = spec.target
        if spec.plans_goal:
            if self.goal is None:
                raise ValueError(f"{self.op} needs a goal")
        elif arg is not None and not self.target:
            raise ValueError(f"{self.op} needs a target ({arg.kind.doc})")
        if arg is None and self.target is not None:
            raise ValueError(f"{self.op} takes no target, got {self.target!r}")
        if self.goal is not None and not spec.plans_goal:
            raise ValueError(f"{self.op} takes no goal")
        if self.xy is not None and not spec.keywords:
            raise ValueError(f"{self.op} takes no xy")

    @property
    def spec(self) -> ActionSpec:
        """The declaration of this action's type."""
        return spec_of(self.op)

    def progress_sentence(self) -> str:
        """What the robot says as it starts this action ("Picking up the red block.")."""
        return self.spec.progress_sentence(self.target)

    def to_json(self) -> list[str]:
        """["pick", "cheezit"], ["place", "top shelf"], ["wave"] — as scenarios write them."""
        if self.goal is not None:
            return [self.op, str(self.goal)]
        return [self.op] + ([self.target] if self.target else [])

    def __str__(self) -> str:
        return " ".join(self.to_json())
