"""The Rule Monitor as language uses it: a local monitor, or one reached over ROS."""

from __future__ import annotations

from typing import Protocol

from marcer.rules.model import Rule


class RuleBook(Protocol):
    """The rule operations that approval and rule administration need."""

    def add(self, rule: Rule, position: int | None = None,
            now_s: float | None = None) -> Rule:
        """Add a rule (at a position, or last)."""

    def remove(self, name: str) -> Rule:
        """Delete a rule."""

    def enable(self, name: str) -> Rule:
        """Turn a rule on."""

    def disable(self, name: str, reason: str = "") -> Rule:
        """Turn a rule off."""

    def rename(self, old: str, new: str) -> Rule:
        """Give a rule a new name."""

    def reorder(self, name: str, position: int) -> Rule:
        """Move a rule to a position (0 = first)."""

    def get(self, name: str) -> Rule:
        """One rule by name."""

    def rules(self) -> list[Rule]:
        """Every rule, in priority order."""

    def __contains__(self, name: object) -> bool:
        """Whether a rule of that name exists."""
