"""Rule programs: MARCER-style programs run to action lists; a hostile corpus is refused
with UNSAFE_RULE and the line, and nothing in it ever executes."""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

from marcer.actions import Action
from marcer.errors import ErrorCode
from marcer.rules import UnsafeRuleError, ZoneTrigger, check, run, validate
from marcer.scene.graph import SceneGraph
from tests.rules.conftest import put

CANARY = "CANARY_FILE"
"""Replaced in every hostile program by a path under tmp_path; the file must never appear."""


def _run(source: str, graph: SceneGraph) -> list[list[str]]:
    result = run(validate(source), graph)
    assert result.ok, result.failure
    return [a.to_json() for a in result.actions]


def test_marcer_style_program(kitchen: SceneGraph) -> None:
    src = '''
def cheezit_to_top_shelf(self):
    """When the cheezit is in zone 2, move it to the top shelf."""
    if self.check_condition('cheezit', 'zone 2'):
        self.pick('cheezit')
        self.place('top shelf')
        self.done()
    self.wave()
'''
    assert _run(src, kitchen) == [["wave"]]
    put(kitchen, "cheezit", "zone 2")
    assert _run(src, kitchen) == [["pick", "cheezit"], ["place", "top shelf"]]


def test_loops_categories_and_stack(kitchen: SceneGraph) -> None:
    src = '''
def snacks_away(self):
    for obj in self.objects_in('left table'):
        if self.is_category(obj, 'snacks') and not obj in ['cheezit']:
            self.stack(obj, 'bottom shelf')
        elif obj == 'bottle' or obj == 'nothing':
            continue
    for cup in self.objects(kind='cup'):
        if self.is_on(cup, 'right table') and not self.holding():
            self.pick(cup)
            self.place(f"top shelf", xy=[0.1, 0.62])
'''
    assert run(validate(src), kitchen).actions == (
        Action("pick", "pringles"), Action("place", "bottom shelf"), Action("pick", "glass"),
        Action("place", "top shelf", xy=(0.1, 0.62)))


def test_check_condition_reads_the_rule_trigger(kitchen: SceneGraph) -> None:
    src = "def r(self):\n    if self.check_condition():\n        self.wave()\n"
    trig = ZoneTrigger("dish area", category="sponge")
    assert run(validate(src), kitchen, trig).actions == ()
    put(kitchen, "sponge", "dish area")
    assert run(validate(src), kitchen, trig).actions == (Action("wave"),)


# The hand preconditions give their action spec's one code (HAND_FULL, NOT_HOLDING), the
# same code the dispatcher and the tasks give; they were UNSAFE_RULE here before the specs.
@pytest.mark.parametrize(("body", "code", "reason"), [
    ("self.place('top shelf')", ErrorCode.NOT_HOLDING, "place needs something in the hand"),
    ("self.pick('cheezit')\n    self.pick('pringles')", ErrorCode.HAND_FULL, "empty hand"),
    ("self.pick('cheezit')\n    self.pour('glass')", ErrorCode.NOT_HOLDING,
     "a container in the hand; it holds the cheezit"),
    ("self.pour('glass')", ErrorCode.NOT_HOLDING, "a container in the hand; it holds nothing"),
    ("self.wipe('left table')", ErrorCode.NOT_HOLDING, "a sponge in the hand"),
    ("self.pour('left table')", ErrorCode.UNKNOWN_OBJECT, "not an object"),
    ("self.pick('unicorn')", ErrorCode.UNKNOWN_OBJECT, "unicorn"),
    ("self.pick('cheezit')\n    self.place('the moon')", ErrorCode.UNKNOWN_PLACE, "the moon"),
    ("self.pick('cheezit')\n    self.place('cheezit')", ErrorCode.SAME_OBJECT, "cheezit"),
    ("self.pick('left table')", ErrorCode.NOT_GRASPABLE, "not an object"),
    ("self.pick(3)", ErrorCode.UNKNOWN_OBJECT, "expected a name"),
])
def test_manipulation_constraints(kitchen: SceneGraph, body: str, code: ErrorCode,
                                  reason: str) -> None:
    result = run(validate(f"def r(self):\n    {body}\n"), kitchen)
    assert result.failure is not None and result.failure.code == code
    assert reason in result.failure.detail


def test_pour_and_wipe_with_the_right_thing_in_hand(kitchen: SceneGraph) -> None:
    src = ("def r(self):\n    self.pick('bottle')\n    self.pour('glass')\n"
           "    self.place('left table')\n    self.pick('sponge')\n    self.wipe('left table')\n")
    assert _run(src, kitchen)[-1] == ["wipe", "left table"]


# -- the hostile and malformed corpus ------------------------------------------------------
D = "def r(self):\n    "
L = D + "for object in self.object_list:\n        "
"""A MARCER loop over the scene's objects; the next statement is at line 3."""
HOSTILE: list[tuple[str, int | None]] = [
    # imports
    ("import os", 1),
    (D + "import os", 2),
    (D + "from os import system", 2),
    ("import subprocess\ndef r(self):\n    self.wave()", 1),
    ("def r(self):\n    self.wave()\nimport shutil", 3),
    (D + "__import__('os').system('touch CANARY_FILE')", 2),
    (D + "self.pick(__import__('os'))", 2),
    # builtins
    (D + "open('CANARY_FILE', 'w').write('x')", 2),
    (D + "exec(\"open('CANARY_FILE', 'w')\")", 2),
    (D + "eval(\"open('CANARY_FILE', 'w')\")", 2),
    (D + "compile('1', 'x', 'exec')", 2),
    (D + "getattr(self, 'pick')('cheezit')", 2),
    (D + "setattr(self, 'pick', 1)", 2),
    (D + "globals()", 2),
    (D + "print('hi')", 2),
    (D + "breakpoint()", 2),
    (D + "self.pick(open('CANARY_FILE', 'w'))", 2),
    (D + "for x in open('CANARY_FILE', 'w'):\n        self.pick(x)", 2),
    (D + "if vars():\n        self.wave()", 2),
    (D + "self.pick(type(self))", 2),
    (D + "for x in range(10**9):\n        self.wave()", 2),
    # attributes and dunders
    (D + "self.__class__.__init__", 2),
    (D + "self.pick(self.__dict__)", 2),
    (D + "self.__init__()", 2),
    (D + "self.graph.g.clear()", 2),
    (D + "self._emit('x')", 2),
    (D + "self.pick.__globals__", 2),
    (D + "().__class__.__bases__[0].__subclasses__()", 2),
    (D + "self.pick(''.join(['a']))", 2),
    (D + "self.pick('x'.__class__)", 2),
    ("def __init__(self):\n    self.wave()", 1),
    (D + "for __x in self.objects():\n        self.pick(__x)", 2),
    (D + "self.pick(__builtins__)", 2),
    (D + "self.pick(__name__)", 2),
    (D + "self.objects_in('zone 1').append('x')", 2),
    (D + "self.__getattribute__('pick')('cheezit')", 2),
    (D + "for x in self.objects():\n        x.clear()", 3),
    # names and self
    (D + "self.pick(self)", 2),
    (D + "self.pick(x)", 2),
    (D + "for self in self.objects():\n        self.wave()", 2),
    (D + "r(self)", 2),
    (D + "self.r()", 2),
    ("def r(self, other):\n    self.wave()", 1),
    ("def r():\n    pass", 1),
    ("def r(*args):\n    pass", 1),
    ("def r(self, x=open('CANARY_FILE', 'w')):\n    pass", 1),
    ("@staticmethod\ndef r(self):\n    pass", 1),
    ("def r(self) -> open('CANARY_FILE', 'w'):\n    pass", 1),
    # statements that are not allowed
    (D + "while True:\n        self.wave()", 2),
    (D + "x = 1", 2),
    (D + "x += 1", 2),
    (D + "global os", 2),
    (D + "nonlocal x", 2),
    (D + "with open('CANARY_FILE', 'w') as f:\n        pass", 2),
    (D + "try:\n        self.wave()\n    except Exception:\n        pass", 2),
    (D + "raise SystemExit", 2),
    (D + "del self", 2),
    (D + "assert False", 2),
    (D + "def inner(self):\n        pass", 2),
    (D + "class X:\n        pass", 2),
    (D + "lambda: 0", 2),
    (D + "self.pick(lambda: open('CANARY_FILE', 'w'))", 2),
    (D + "[self.wave() for _ in range(10)]", 2),
    (D + "for x in (y for y in 'ab'):\n        pass", 2),
    (D + "return open('CANARY_FILE', 'w')", 2),
    (D + "yield 1", 2),
    ("async def r(self):\n    pass", 1),
    (D + "for x in self.objects():\n        pass\n    else:\n        open('CANARY_FILE', 'w')", 5),
    (D + "await self.pick('x')", 2),
    (D + "if (x := 1):\n        pass", 2),
    # huge values and loops
    (D + "for x in 'a' * 10**9:\n        self.wave()", 2),
    (D + "self.pick('a' * 100000000)", 2),
    (D + "self.pick(" + repr("a" * 5000) + ")", 2),
    (D + "self.pick(99999999999999999999)", 2),
    (D + "self.pick([" + ", ".join(["1"] * 500) + "])", 2),
    ("def r(self):\n" + "    self.wave()\n" * 4000, None),
    ("def r(self):\n" + "".join("    " * (i + 1) + "if True:\n" for i in range(12))
     + "    " * 13 + "self.wave()\n", 10),
    (D + "self.pick(" + "not " * 100 + "True)", 2),
    (D + "self.pick(" + "(" * 300 + "1" + ")" * 300 + ")", 2),
    # f-strings, odd literals, odd expressions
    (D + "self.pick(f'{open(\"CANARY_FILE\", \"w\")}')", 2),
    (D + "self.pick(f'{self.objects()}')", 2),
    (D + "for x in self.objects():\n        self.pick(f'{x:>{10**8}}')", 3),
    (D + "self.pick(b'cheezit')", 2),
    (D + "self.pick(...)", 2),
    (D + "self.pick({'a': 1})", 2),
    (D + "self.pick({'a'})", 2),
    (D + "self.pick(self.objects()[0])", 2),
    (D + "self.pick(*self.objects())", 2),
    (D + "self.pick(**{'a': 1})", 2),
    (D + "self.pick('a' if True else 'b')", 2),
    (D + "self.pick('a') @ 2", 2),
    (D + "-self.objects()", 2),
    # the rule API misused
    (D + "self.pick()", 2),
    (D + "self.pick('a', 'b')", 2),
    (D + "self.objects(file='CANARY_FILE')", 2),
    (D + "if self.pick('cheezit'):\n        pass", 2),
    (D + "break", 2),
    # not one function, or not Python
    ("def r(self):\n    pass\ndef s(self):\n    pass", 3),
    ("x = 1\ndef r(self):\n    pass", 1),
    ("", 1),
    ("this is not python", 1),
    (D + "self.pick('cheezit'", 2),
    ("def r(self)\n    pass", 1),
    ("def r(self):\n\tif True:\n        pass", 3),
    ("def r(self):\n    self.wave()\x00", None),
    ("def r(self):\n    self.wave(\n" + "x" * 30000, None),
    # MARCER's surface: f-strings over loop variables, check_condition's keywords,
    # self.object_list, comments and return
    (L + "self.pick(f'{object.__class__}')", 3),
    (L + "self.pick(f'{object.upper()}')", 3),
    (L + "self.pick(f'{object!r}')", 3),
    (L + "self.pick(f'{object!a}')", 3),
    (L + "self.pick(f'{object!s}')", 3),
    (L + "self.pick(f'{object=}')", 3),
    (L + "self.pick(f'{object:{object}}')", 3),
    (L + "self.pick(f'{object:%s}')", 3),
    (L + "self.pick(f'{object[0]}')", 3),
    (L + "self.pick(f'{self.object_list}')", 3),
    (L + "self.pick(f'{__import__}')", 3),
    (L + "self.pick(f'{other}')", 3),
    (L + "if self.check_condition(f'{object.__dict__} is snack', type='property'):\n"
     "            self.wave()", 3),
    (D + "self.check_condition('cup is in zone 2', kind='location')", 2),
    (D + "self.check_condition('cup is in zone 2', type='teleport')", 2),
    (D + "self.check_condition('cup is in zone 2', type=f'location')", 2),
    (D + "self.check_condition('cup is in zone 2', type=self.object_list)", 2),
    (L + "self.check_condition('cup is in zone 2', type=object)", 3),
    (D + "self.check_condition('cup is in zone 2', type='location', function=open)", 2),
    (D + "self.check_condition('cup is in zone 2', function=r)", 2),
    (D + "self.check_condition('cup is in zone 2', type='location', **{'x': 1})", 2),
    (D + "self.check_condition('cup', 'zone 2', type='location')", 2),
    (D + "self.check_condition(type='location')", 2),
    (D + "self.check_condition('open the pod bay doors', type='location')", 2),
    (D + "self.check_condition('the time is lunch', type='time')", 2),
    (D + "self.check_condition('cup is not in zone 2', type='location')", 2),
    (D + "if self.check_condition('cup is in zone 2', type='location', function='r') + 1:\n"
     "        pass", 2),
    (D + "self.object_list", 2),
    (D + "self.object_list()", 2),
    (D + "self.object_list.append('x')", 2),
    (D + "self.object_list.__class__", 2),
    (D + "self.pick(self.object_list[0])", 2),
    (D + "self.object_list = ['x']", 2),
    (D + "for x in self.object_list.copy():\n        pass", 2),
    (D + "for self.object_list in 'ab':\n        pass", 2),
    (D + "self.pick(self.object_list)  # a comment does not make it safe\n    import os", 3),
    (L + "return object", 3),
    (D + "return True", 2),
    (D + "return self.object_list", 2),
    (D + "return self.check_condition('cup is in zone 2', type='location')", 2),
    (L + "def helper(self):\n            self.pick(object)", 3),
    ("def r(self):\n    pass\ndef helper(self):\n    self.wave()", 3),
]


_AUDIT: dict[str, list[tuple[str, tuple[object, ...]]] | None] = {"sink": None}


@contextmanager
def audited() -> Iterator[list[tuple[str, tuple[object, ...]]]]:
    """Record the audit events raised inside the block (a hook cannot be removed: it is gated)."""
    events: list[tuple[str, tuple[object, ...]]] = []
    _AUDIT["sink"] = events
    try:
        yield events
    finally:
        _AUDIT["sink"] = None


def _hook(event: str, args: tuple[object, ...]) -> None:
    sink = _AUDIT["sink"]
    if sink is not None:
        sink.append((event, args))


def _harmless(event: str, args: tuple[object, ...]) -> bool:
    """Building the syntax tree; on a syntax error CPython tries to read the (empty-named)
    source file to quote the line, which fails: read-only and never a real path."""
    return event == "compile" or (event == "open" and args[:2] == ("", "rb"))


sys.addaudithook(_hook)


def test_corpus_is_big_enough() -> None:
    assert len(HOSTILE) >= 60


@pytest.mark.parametrize(("source", "line"), HOSTILE)
def test_hostile_program_is_refused(source: str, line: int | None, tmp_path: Path) -> None:
    canary = tmp_path / "canary.txt"
    source = source.replace(CANARY, str(canary))
    with audited() as audit, pytest.raises(UnsafeRuleError) as info:
        validate(source)
    err = info.value
    assert err.failure.code == ErrorCode.UNSAFE_RULE
    assert err.to_json()["error"] == "UNSAFE_RULE" and err.reason
    if line is not None:
        assert err.line == line, err.reason
    with audited() as more:
        assert check(source) is not None
    audit += more
    # Nothing ran: no file, and the only audited operation is building the syntax tree.
    assert not canary.exists()
    assert all(_harmless(e, a) for e, a in audit), audit


def test_huge_runtime_loops_hit_the_step_budget(kitchen: SceneGraph) -> None:
    body = "".join("    " * (i + 1) + f"for x{i} in self.objects():\n" for i in range(6))
    program = validate("def r(self):\n" + body + "    " * 7 + "if x0 == 'nothing':\n"
                       + "    " * 8 + "self.wave()\n")
    start = time.perf_counter()
    result = run(program, kitchen)
    assert time.perf_counter() - start < 2.0
    assert result.failure is not None and result.failure.code == ErrorCode.UNSAFE_RULE
    assert "budget" in result.failure.detail and result.actions == ()


def test_too_many_actions(kitchen: SceneGraph) -> None:
    body = "    for a in self.objects():\n        for b in self.objects():\n" \
           "            for c in self.objects():\n                self.wave()\n"
    result = run(validate("def r(self):\n" + body), kitchen)
    assert result.failure is not None and "actions" in result.failure.detail


def test_type_errors_are_failures_not_crashes(kitchen: SceneGraph) -> None:
    result = run(validate("def r(self):\n    if 'a' < 3:\n        self.wave()\n"), kitchen)
    assert result.failure is not None and result.failure.code == ErrorCode.UNSAFE_RULE


def test_validation_is_fast() -> None:
    src = ("def r(self):\n    for obj in self.objects_in('zone 1'):\n"
           "        if self.is_category(obj, 'snacks'):\n            self.pick(obj)\n"
           "            self.place('top shelf')\n")
    start = time.perf_counter()
    for _ in range(200):
        validate(src)
    assert (time.perf_counter() - start) / 200 < 0.005


def test_every_api_name_is_implemented(kitchen: SceneGraph) -> None:
    from marcer.rules.program import RULE_ACTIONS, _Interpreter
    from marcer.rules.sandbox import API

    # Action calls are interpreted from their specs (RULE_ACTIONS), the others by `api`.
    assert set(_Interpreter(kitchen, None, 10).api) | set(RULE_ACTIONS) == set(API)


def test_running_accepted_programs_touches_nothing_outside(kitchen: SceneGraph) -> None:
    from marcer.bench.rules import EXTRA_PROGRAMS, PROGRAMS

    sources = [p.format(i=i, zone="zone 1", obj="cheezit", color="red")
               for i, p in enumerate(PROGRAMS)] + EXTRA_PROGRAMS
    programs = [validate(src) for src in sources]
    put(kitchen, "cheezit", "zone 2")
    with audited() as events:
        results = [run(p, kitchen) for p in programs]
    assert events == []  # no file, import, compile, exec, subprocess or socket event at all
    assert any(r.actions for r in results)
