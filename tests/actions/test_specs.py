"""Each action type is declared once, and the parts that read the declarations agree with them."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from marcer.actions import ACTIONS, OBJECT, XY, Action, ActionSpec, Arg, specs
from marcer.dispatch.dispatcher import ActionDispatcher
from marcer.errors import ErrorCode
from marcer.planning.goals import parse_goal
from marcer.rules.sandbox import ACTION_API, API, PROGRAM_API, UnsafeRuleError, validate
from tests.conftest import ROOT

SRC = ROOT / "src" / "marcer"
NAMES = frozenset(s.name for s in specs())
REGISTERING = frozenset({"register", "add", "declare"})


def declarations(source: str, names: frozenset[str] = NAMES) -> list[tuple[str, int]]:
    """(name, line) for every place in the source that declares an action type's name.

    A declaration is a string literal equal to an action type's name that is
    - the `name=` keyword of a call (how `ActionSpec(name="pick", ...)` declares one), or the
      first argument of a `register(...)`, `add(...)` or `declare(...)` call; or
    - one of two or more action-type names in one display: the keys of a dict, the elements
      of a set, list or tuple (a table or list of action types, like the old `OPS`).
    Everything else is a reference, checked when it runs by `Action` against `ACTIONS`:
    `Action("pick", x)`, `op == "ready"`, a stage label or verb frame that shares the word,
    a dict with one such key ({"ready": True}), sentences and docstrings.
    """
    found: list[tuple[str, int]] = []

    def named(node: ast.AST | None) -> str | None:
        ok = isinstance(node, ast.Constant) and isinstance(node.value, str)
        return node.value if ok and node.value in names else None  # type: ignore[union-attr]

    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            hits = [named(k.value) for k in node.keywords if k.arg == "name"]
            f = node.func
            called = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
            if called in REGISTERING and node.args:
                hits.append(named(node.args[0]))
            found += [(h, node.lineno) for h in hits if h]
        items = (node.keys if isinstance(node, ast.Dict) else node.elts
                 if isinstance(node, ast.Set | ast.List | ast.Tuple) else [])
        hits = [(h, node.lineno) for h in map(named, items) if h]
        if len({h for h, _ in hits}) >= 2:
            found += hits
    return found


def test_the_detector_finds_tables_registrations_and_specs_but_not_uses() -> None:
    table = 'OPS = {"pick": 1, "place": 2}\nNO_ARGS = ("wave", "ready")\n'
    assert declarations(table) == [("pick", 1), ("place", 1), ("wave", 2), ("ready", 2)]
    assert declarations('@TaskFactory.register("pick")\nclass P: pass\n') == [("pick", 1)]
    assert declarations('S = ActionSpec(name="wave", phrase="wave")\n') == [("wave", 1)]
    uses = ('Action("pick", "cup")\nif op == "ready": pass\nx = {"ready": True}\n'
            'def f():\n    """pick, place and wave."""\n')
    assert declarations(uses) == []


def test_each_action_type_is_declared_once_in_src() -> None:
    where: dict[str, list[str]] = {n: [] for n in NAMES}
    for path in sorted(SRC.rglob("*.py")):
        for name, line in declarations(path.read_text()):
            where[name].append(f"{path.relative_to(ROOT)}:{line}")
    for name, places in where.items():
        assert places == [f"src/marcer/actions/{name}.py:{_spec_line(name)}"], (name, places)


def _spec_line(name: str) -> int:
    tree = ast.parse((SRC / "actions" / f"{name}.py").read_text())
    return next(n.lineno for n in ast.walk(tree) if isinstance(n, ast.Call)
                and any(k.arg == "name" for k in n.keywords))


def test_a_spec_refuses_what_an_action_cannot_carry() -> None:
    with pytest.raises(ValueError, match="at most one positional"):
        ActionSpec(name="give", summary="", progress="", phrase="",
                   args=(Arg("obj", XY), Arg("to", XY)))
    with pytest.raises(ValueError, match="only keyword argument kind is xy"):
        ActionSpec(name="give", summary="", progress="", phrase="",
                   args=(Arg("to", XY), Arg("what", OBJECT, keyword=True)))
    with pytest.raises(ValueError, match="already registered"):
        from marcer.actions.spec import declare
        declare(ACTIONS.get("wave"))


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"op": "juggle"}, "unknown action 'juggle'"),
    ({"op": "pick"}, "pick needs a target"),
    ({"op": "wave", "target": "cup"}, "wave takes no target"),
    ({"op": "pick", "target": "cup", "xy": (0.1, 0.2)}, "pick takes no xy"),
    ({"op": "achieve"}, "achieve needs a goal"),
    ({"op": "ready", "goal": parse_goal("on(a, b)")}, "ready takes no goal"),
])
def test_action_is_checked_against_its_spec(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        Action(**kwargs)  # type: ignore[arg-type]


def test_the_rule_api_is_the_specs_calls_and_the_program_calls() -> None:
    assert set(ACTION_API) == {s.name for s in specs() if s.rule_call} | set(PROGRAM_API)
    assert "achieve" not in API  # a goal cannot be written in a rule program
    assert ACTION_API["place"] == (1, 1, frozenset({"xy"})) and ACTION_API["wave"] == (0, 0,
                                                                                     frozenset())
    validate("def r(self):\n    self.pick('cup')\n    self.place('tray', xy=[0.1, 0.2])\n")
    with pytest.raises(UnsafeRuleError, match="wave takes 0 arguments"):
        validate("def r(self):\n    self.wave('hello')\n")


def test_progress_sentences_and_effects_come_from_the_spec() -> None:
    assert Action("pick", "red block").progress_sentence() == "Picking up the red block."
    assert Action("wave").progress_sentence() == "Waving."
    for spec in specs():
        assert spec.progress.endswith(".") and spec.summary and spec.phrase
        code = spec.precondition.code if spec.precondition else None
        assert code in (None, ErrorCode.HAND_FULL, ErrorCode.NOT_HOLDING)
    # The dispatcher reads progress sentences only from the specs (no table of its own).
    import marcer.dispatch.feedback as feedback
    assert not hasattr(feedback, "progress_sentence") and ActionDispatcher


DESIGN = ROOT / "docs" / "DESIGN.md"


def _doc_rows() -> dict[str, list[str]]:
    text = DESIGN.read_text()
    section = text[text.index("### Action types"):]
    section = section[:section.index("\n\n", section.index("| action |"))]
    rows = [r for r in section.splitlines() if r.startswith("| `")]
    return {r.split("`")[1].split("(")[0]: [c.strip() for c in r.strip("|").split("|")]
            for r in rows}


def test_the_design_table_of_action_types_matches_the_specs() -> None:
    rows = _doc_rows()
    assert set(rows) == set(NAMES)
    for spec in specs():
        call, needs, code, effect, says = rows[spec.name]
        assert call == f"`{spec.signature}`"
        assert needs == (spec.precondition.needs if spec.precondition else "—")
        assert code == (f"`{spec.precondition.code}`" if spec.precondition else "—")
        assert effect == f"`{spec.effect}`"
        assert says == spec.progress


def test_spec_modules_name_their_tasks() -> None:
    from marcer.manipulation import TaskFactory

    for spec in specs():
        doc = ast.get_docstring(ast.parse((SRC / "actions" / f"{spec.name}.py").read_text()))
        assert doc is not None and doc.startswith(spec.name)
        if spec.plans_goal:
            assert spec.name not in TaskFactory.types()
            continue
        task = TaskFactory.create(spec.name)
        assert type(task).spec is spec
        assert f"manipulation/tasks/{spec.name}.py" in doc
        assert Path(SRC / "manipulation" / "tasks" / f"{spec.name}.py").exists()
