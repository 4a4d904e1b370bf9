"""Goals: conjunctions of literals over scene names — on, in, clear, holding, handempty."""

from __future__ import annotations

import re
from dataclasses import dataclass

PREDICATES: dict[str, int] = {"on": 2, "in": 2, "clear": 1, "holding": 1, "handempty": 0}


class GoalSyntaxError(ValueError):
    """A goal text that cannot be parsed; says which part and why."""


@dataclass(frozen=True)
class Literal:
    """One condition: a predicate over scene names, possibly negated."""

    predicate: str
    args: tuple[str, ...] = ()
    negated: bool = False

    def __post_init__(self) -> None:
        if self.predicate not in PREDICATES:
            raise GoalSyntaxError(f"unknown predicate {self.predicate!r} "
                                  f"(expected one of {', '.join(PREDICATES)})")
        if len(self.args) != PREDICATES[self.predicate]:
            raise GoalSyntaxError(f"{self.predicate} takes {PREDICATES[self.predicate]} "
                                  f"argument(s), got {len(self.args)}")

    def __str__(self) -> str:
        body = f"{self.predicate}({', '.join(self.args)})" if self.args else self.predicate
        return f"not {body}" if self.negated else body

    def to_json(self) -> list[str]:
        """["on", "a", "b"], with "not" first when negated."""
        return (["not"] if self.negated else []) + [self.predicate, *self.args]


@dataclass(frozen=True)
class Goal:
    """A conjunction of literals that the planner must make true together."""

    literals: tuple[Literal, ...]

    def __str__(self) -> str:
        return ", ".join(str(lit) for lit in self.literals)

    def to_json(self) -> list[list[str]]:
        """The literals as JSON lists."""
        return [lit.to_json() for lit in self.literals]


_LITERAL = re.compile(r"\s*(not\s+|¬\s*|!\s*)?([a-z_]+)\s*(?:\(([^()]*)\))?\s*", re.IGNORECASE)


def parse_goal(text: str) -> Goal:
    """Parse "on(red block, blue block), not clear(c), handempty" into a Goal."""
    literals = []
    pos = 0
    text = text.strip()
    if not text:
        raise GoalSyntaxError("the goal is empty")
    while pos < len(text):
        m = _LITERAL.match(text, pos)
        if not m or m.end() == pos:
            raise GoalSyntaxError(f"cannot read the goal at {text[pos:]!r}")
        neg, pred, args = m.groups()
        names = tuple(" ".join(a.split()).lower() for a in args.split(",")) if args else ()
        if any(not n for n in names):
            raise GoalSyntaxError(f"an empty name in {m.group(0).strip()!r}")
        literals.append(Literal(pred.lower(), names, negated=bool(neg)))
        pos = m.end()
        if pos < len(text):
            if text[pos] not in ",&":
                raise GoalSyntaxError(f"expected ',' between literals at {text[pos:]!r}")
            pos += 1
    return Goal(tuple(literals))
