"""How big a PDDL problem is: its objects and initial facts, read without grounding it."""

from __future__ import annotations

import re
from dataclasses import dataclass

_TOKEN = re.compile(r"[()]|[^\s()]+")


@dataclass(frozen=True)
class ProblemSize:
    """The counts that predict how long an optimal search takes."""

    objects: int
    """Declared objects, without the tabletop domain's slots (free spots, not things)."""
    facts: int
    """Atoms in the initial state."""


def _sections(text: str) -> dict[str, list[object]]:
    """The problem's top-level sections by keyword (`:objects`, `:init`, ...), parsed."""
    tokens = _TOKEN.findall(re.sub(r";[^\n]*", "", text.lower()))
    stack: list[list[object]] = [[]]
    for tok in tokens:
        if tok == "(":
            stack.append([])
        elif tok == ")" and len(stack) > 1:
            done = stack.pop()
            stack[-1].append(done)
        elif tok != ")":
            stack[-1].append(tok)
    define = next((x for x in stack[0] if isinstance(x, list)), [])
    return {str(s[0]): s[1:] for s in define if isinstance(s, list) and s}


def problem_size(text: str) -> ProblemSize:
    """Objects and initial facts of a PDDL problem (names in any letter case)."""
    sections = _sections(text)
    objects, after_dash = 0, False
    for tok in sections.get(":objects", []):
        if after_dash:
            after_dash = False  # a type name
        elif tok == "-":
            after_dash = True
        elif isinstance(tok, str) and not tok.startswith("slot-"):
            objects += 1
    return ProblemSize(objects, len(sections.get(":init", [])))
