"""Goal text → literals."""

from __future__ import annotations

import pytest

from marcer.planning.goals import GoalSyntaxError, Literal, parse_goal


def test_parse_conjunction_with_negation_and_spaces() -> None:
    goal = parse_goal("on(Red  Block, blue block), not clear(c), handempty, ¬in(x, zone 1)")
    assert goal.literals == (
        Literal("on", ("red block", "blue block")),
        Literal("clear", ("c",), negated=True),
        Literal("handempty"),
        Literal("in", ("x", "zone 1"), negated=True),
    )
    assert str(goal) == "on(red block, blue block), not clear(c), handempty, not in(x, zone 1)"
    assert goal.to_json()[1] == ["not", "clear", "c"]


@pytest.mark.parametrize(("text", "words"), [
    ("", "empty"),
    ("under(a, b)", "unknown predicate 'under'"),
    ("on(a)", "takes 2"),
    ("on(a, b) clear(b)", "expected ','"),
    ("on(a, )", "empty name"),
])
def test_bad_goals_say_why(text: str, words: str) -> None:
    with pytest.raises(GoalSyntaxError) as info:
        parse_goal(text)
    assert words in str(info.value)
