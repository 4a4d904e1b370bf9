"""Primitive actions: what rules, language and planning hand to the Action Dispatcher."""

from __future__ import annotations

from dataclasses import dataclass

from marcer.planning.goals import Goal

OPS: dict[str, str] = {
    "pick": "pick up an object",
    "place": "put the held object on a place or object (optionally at x, y)",
    "pour": "pour the held container into a target",
    "wipe": "wipe a surface with the held sponge",
    "wave": "wave hello",
    "open_hand": "open the gripper",
    "close_hand": "close the gripper",
    "move_to": "move the hand to a named pose or place",
    "ready": "go to the ready pose",
    "achieve": "plan and carry out a goal",
}
TARGET_OPS = frozenset({"pick", "place", "pour", "wipe", "move_to"})
"""Ops that need a target name."""


@dataclass(frozen=True)
class Action:
    """One primitive action with its target; `achieve` carries a goal instead."""

    op: str
    target: str | None = None
    """The object (pick), place or object (place), container (pour), surface (wipe)."""
    xy: tuple[float, float] | None = None
    """For place: an exact spot on the target surface."""
    goal: Goal | None = None

    def __post_init__(self) -> None:
        if self.op not in OPS:
            raise ValueError(f"unknown action {self.op!r} (known: {', '.join(OPS)})")
        if self.op in TARGET_OPS and not self.target:
            raise ValueError(f"{self.op} needs a target")
        if self.op == "achieve" and self.goal is None:
            raise ValueError("achieve needs a goal")

    def to_json(self) -> list[str]:
        """["pick", "cheezit"], ["place", "top shelf"], ["wave"] — as scenarios write them."""
        if self.op == "achieve" and self.goal is not None:
            return ["achieve", str(self.goal)]
        return [self.op] + ([self.target] if self.target else [])

    def __str__(self) -> str:
        return " ".join(self.to_json())
