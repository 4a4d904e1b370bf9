"""Safe rule programs, part 2: interpret a validated program against the scene graph.

The interpreter walks the checked syntax tree itself (no `exec`, no `eval`, no builtins):
values are only str, int, float, bool, None and tuples of them; every node evaluated costs
one step of a budget; the rule API reads the scene graph and appends `Action`s while
tracking what the hand would hold, so manipulation constraints are checked as it goes.
"""

from __future__ import annotations

import ast
import operator
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from marcer.actions import (
    OBJECT,
    PLACE,
    PRECONDITION_CODES,
    XY,
    Action,
    ActionSpec,
    ArgKind,
    specs,
)
from marcer.errors import ErrorCode, Failure
from marcer.rules.marcer_api import (
    Condition,
    ConditionError,
    ConditionKind,
    NameError_,
    has_property,
    kind_of,
    object_names,
    parse_condition,
    place_name,
    resolve_words,
)
from marcer.rules.model import NoTrigger, TimeTrigger, Trigger
from marcer.rules.sandbox import Program

if TYPE_CHECKING:
    from marcer.scene.graph import SceneGraph

MAX_STEPS = 20_000
"""Syntax nodes one run may evaluate (a nested loop over a 30-object scene takes ~5000)."""
QUERY_STEPS = 20
"""Extra steps charged per rule API call."""
MAX_ACTIONS = 64
RULE_ACTIONS: dict[str, ActionSpec] = {s.name: s for s in specs() if s.rule_call}
"""The action types a rule program may call, by name (the sandbox allows the same)."""
ANYTHING = frozenset({"anything", "something", "everything", "any object", "an object"})

Value = str | int | float | bool | None | tuple[Any, ...]

_COMPARE: dict[type[ast.cmpop], Callable[[Any, Any], bool]] = {
    ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le,
    ast.Gt: operator.gt, ast.GtE: operator.ge, ast.Is: operator.is_, ast.IsNot: operator.is_not,
    ast.In: lambda a, b: a in b, ast.NotIn: lambda a, b: a not in b,
}


@dataclass(frozen=True)
class ProgramResult:
    """What running a rule program gave: the action list, or the failure that stopped it."""

    actions: tuple[Action, ...]
    failure: Failure | None = None
    steps: int = 0
    """Syntax nodes evaluated."""

    @property
    def ok(self) -> bool:
        """True when the program ran to the end (or to done()) without a failure."""
        return self.failure is None

    @property
    def refusal(self) -> Failure | None:
        """The failure when the program itself is wrong: outside the sandbox's limits, or an
        action's hand precondition fails along it (a second pick, a wipe with no sponge)."""
        f = self.failure
        if f is not None and (f.code is ErrorCode.UNSAFE_RULE or f.code in PRECONDITION_CODES):
            return f
        return None


class _Stop(Exception):
    """done() or return: end the program normally."""


class _Break(Exception):
    pass


class _Continue(Exception):
    pass


class _Fail(Exception):
    def __init__(self, code: ErrorCode, what: str, detail: str = ""):
        super().__init__(detail or what)
        self.failure = Failure(code, what, detail or what)


def run(program: Program, graph: SceneGraph, trigger: Trigger | None = None, *,
        max_steps: int = MAX_STEPS) -> ProgramResult:
    """Run a validated program against the scene graph; never moves the robot itself."""
    interp = _Interpreter(graph, trigger, max_steps)
    failure: Failure | None = None
    try:
        interp.block(program.body, {})
    except _Stop:
        pass
    except _Fail as exc:
        failure = exc.failure
    except (TypeError, ValueError, KeyError, RecursionError) as exc:
        # Comparing a str with an int and the like: the program is wrong, not dangerous.
        failure = Failure(ErrorCode.UNSAFE_RULE, "the program failed",
                          f"{type(exc).__name__}: {exc}")
    return ProgramResult(tuple(interp.actions), failure, interp.steps)


def condition_holds(trigger: Trigger | None, graph: SceneGraph) -> bool:
    """Whether a trigger's scene condition holds now (time triggers: always)."""
    if trigger is None or isinstance(trigger, NoTrigger | TimeTrigger):
        return True
    return bool(matching_in(graph, trigger.where, trigger.what, trigger.category))


def matching_in(graph: SceneGraph, where: str, what: str | None,
                category: str | None) -> list[str]:
    """Objects in / on `where` that are `what`, of `category`, or anything; never the held one."""
    place = place_name(graph, where)
    if place is None:
        return []
    held = graph.held()
    found = [o for o in graph.objects_in(place) if o != held]
    if what is not None and what not in ANYTHING:
        name = graph.resolve(what)
        return [o for o in found if o == name]
    if category is not None:
        return [o for o in found if is_category(graph, o, category)]
    return found


def is_category(graph: SceneGraph, name: str, category: str) -> bool:
    """An object has the category (or the kind, or colour word) asked for."""
    b = graph.object(name)
    c = category.lower()
    return c in b.categories or c == b.kind or c == b.color or c.rstrip("s") == b.kind


def _not_word(v: Value) -> str:
    raise _Fail(ErrorCode.NOT_UNDERSTOOD, str(v), "filters are words")


class _Interpreter:
    """Evaluates statements and expressions of a checked tree, one budgeted step per node."""

    def __init__(self, graph: SceneGraph, trigger: Trigger | None, max_steps: int):
        self.graph = graph
        self.trigger = trigger
        self.max_steps = max_steps
        self.steps = 0
        self.actions: list[Action] = []
        self.hand: str | None = graph.held()
        self.api: dict[str, Callable[..., Value]] = {
            "stack": self.stack, "done": self.done,
            "check_condition": self.check_condition, "objects_in": self.objects_in,
            "objects": self.objects, "is_on": self.is_on, "holding": self.holding,
            "is_category": self.is_category}

    def step(self) -> None:
        """Charge one step; fail when the budget is spent (huge or runaway loops)."""
        self.steps += 1
        if self.steps > self.max_steps:
            raise _Fail(ErrorCode.UNSAFE_RULE, "it runs too long",
                        f"step budget of {self.max_steps} exceeded")

    # -- statements -----------------------------------------------------------------------
    def block(self, stmts: tuple[ast.stmt, ...] | list[ast.stmt], env: dict[str, Value]) -> None:
        """Run statements in order."""
        for s in stmts:
            self.stmt(s, env)

    def stmt(self, s: ast.stmt, env: dict[str, Value]) -> None:
        """Run one statement (only the kinds the sandbox accepts reach here)."""
        self.step()
        if isinstance(s, ast.Expr):
            if isinstance(s.value, ast.Call):
                self.expr(s.value, env)
        elif isinstance(s, ast.If):
            self.if_(s, env)
        elif isinstance(s, ast.For):
            self.for_(s, env)
        elif isinstance(s, ast.Break):
            raise _Break
        elif isinstance(s, ast.Continue):
            raise _Continue
        elif isinstance(s, ast.Return):
            raise _Stop
        elif not isinstance(s, ast.Pass):
            raise _Fail(ErrorCode.UNSAFE_RULE, "it is not allowed",
                        f"unexpected {type(s).__name__}")

    def if_(self, s: ast.If, env: dict[str, Value]) -> None:
        """if / elif / else, walked as a chain."""
        node = s
        while True:
            if self.expr(node.test, env):
                self.block(node.body, env)
                return
            rest = node.orelse
            if len(rest) == 1 and isinstance(rest[0], ast.If):
                node = rest[0]
                self.step()
                continue
            self.block(rest, env)
            return

    def for_(self, s: ast.For, env: dict[str, Value]) -> None:
        """for NAME in a tuple or string of values."""
        items = self.expr(s.iter, env)
        if not isinstance(items, tuple | str):
            raise _Fail(ErrorCode.UNSAFE_RULE, "it loops over something that is not a list",
                        f"cannot loop over {type(items).__name__}")
        assert isinstance(s.target, ast.Name)
        inner = dict(env)
        for item in items:
            self.step()
            inner[s.target.id] = item
            try:
                self.block(s.body, inner)
            except _Break:
                break
            except _Continue:
                continue

    # -- expressions ----------------------------------------------------------------------
    def expr(self, e: ast.expr, env: dict[str, Value]) -> Value:
        """Evaluate an expression to a plain value."""
        self.step()
        if isinstance(e, ast.Constant):
            v: Value = e.value  # type: ignore[assignment]  # the sandbox allows only plain literals
            return v
        if isinstance(e, ast.Name):
            return env[e.id]
        if isinstance(e, ast.BoolOp):
            return self.boolop(e, env)
        if isinstance(e, ast.UnaryOp):
            v = self.expr(e.operand, env)
            if isinstance(e.op, ast.Not):
                return not v
            if not isinstance(v, int | float):
                raise TypeError("unary minus needs a number")
            return -v if isinstance(e.op, ast.USub) else v
        if isinstance(e, ast.Compare):
            return self.compare(e, env)
        if isinstance(e, ast.Call):
            return self.call(e, env)
        if isinstance(e, ast.List | ast.Tuple):
            return tuple(self.expr(x, env) for x in e.elts)
        if isinstance(e, ast.JoinedStr):
            return "".join(self.fpart(p, env) for p in e.values)
        if isinstance(e, ast.Attribute):  # the sandbox allows only self.object_list
            return self.object_list()
        raise _Fail(ErrorCode.UNSAFE_RULE, "it is not allowed", f"unexpected {type(e).__name__}")

    def boolop(self, e: ast.BoolOp, env: dict[str, Value]) -> Value:
        """and / or with Python's short-circuit values."""
        is_and = isinstance(e.op, ast.And)
        v: Value = None
        for x in e.values:
            v = self.expr(x, env)
            if bool(v) != is_and:
                return v
        return v

    def compare(self, e: ast.Compare, env: dict[str, Value]) -> bool:
        """A comparison chain, evaluated left to right."""
        left = self.expr(e.left, env)
        for op, right_e in zip(e.ops, e.comparators, strict=True):
            right = self.expr(right_e, env)
            if not _COMPARE[type(op)](left, right):
                return False
            left = right
        return True

    def fpart(self, p: ast.expr, env: dict[str, Value]) -> str:
        """One piece of an f-string: a literal or a formatted plain value."""
        if isinstance(p, ast.Constant):
            return str(p.value)
        assert isinstance(p, ast.FormattedValue)
        return str(self.expr(p.value, env))

    def call(self, c: ast.Call, env: dict[str, Value]) -> Value:
        """Call the rule API (the sandbox guarantees the name and the argument counts)."""
        assert isinstance(c.func, ast.Attribute)
        # A scene query costs far more than a node: charge it, so a budget-sized program
        # cannot stall the tick with thousands of graph searches.
        self.steps += QUERY_STEPS
        args = [self.expr(a, env) for a in c.args]
        kwargs = {str(k.arg): self.expr(k.value, env) for k in c.keywords}
        spec = RULE_ACTIONS.get(c.func.attr)
        if spec is not None:
            self.act(spec, *args, **kwargs)
            return None
        return self.api[c.func.attr](*args, **kwargs)

    # -- the rule API ---------------------------------------------------------------------
    def _emit(self, action: Action) -> None:
        if len(self.actions) >= MAX_ACTIONS:
            raise _Fail(ErrorCode.UNSAFE_RULE, "it makes too many actions",
                        f"more than {MAX_ACTIONS} actions")
        self.actions.append(action)

    def act(self, spec: ActionSpec, *args: Value, **kwargs: Value) -> None:
        """Add one action: its arguments resolved by kind, then its hand precondition checked
        against what the program has left in the hand (the one code the spec declares)."""
        arg = spec.target
        target = self._arg(arg.kind, args[0]) if arg is not None and args else None
        xy = kwargs.get("xy")
        spot = self._xy(xy) if xy is not None else None
        held_kind = self.graph.object(self.hand).kind if self.hand is not None else None
        unmet = spec.unmet(self.hand, held_kind)
        if unmet is not None:
            raise _Fail(unmet.code, unmet.what, unmet.detail)
        if arg is not None and arg.kind.not_held and target == self.hand:
            raise _Fail(ErrorCode.SAME_OBJECT, str(target))
        self._emit(Action(spec.name, target, xy=spot))
        self.hand = spec.effect.hand_after(self.hand, target)

    def _arg(self, kind: ArgKind, v: Value) -> str:
        """A name resolved in the scene graph, or the argument kind's code when it does not fit."""
        if not isinstance(v, str) or not v:
            raise _Fail(kind.unknown, str(v), f"expected a name, got {type(v).__name__}")
        node = self._resolve(kind, v)
        if node is None:
            if kind.words_ok:
                return v
            raise _Fail(kind.unknown, v)
        if kind.object_only is not None:
            try:
                self.graph.object(node)
            except KeyError:
                raise _Fail(kind.object_only, node, f"{node} is not an object") from None
        return node

    def _resolve(self, kind: ArgKind, words: str) -> str | None:
        """The scene name MARCER's words mean (`marcer_api.resolve_words`)."""
        try:
            return resolve_words(self.graph, words, object_only=kind.object_only is not None)
        except NameError_ as exc:
            raise _Fail(exc.code, words, f"{words} could be {', '.join(exc.candidates)}"
                        ) from None

    @staticmethod
    def _xy(v: Value) -> tuple[float, float]:
        if not (isinstance(v, tuple) and len(v) == 2
                and all(isinstance(c, int | float) and not isinstance(c, bool) for c in v)):
            raise _Fail(XY.unknown, str(v), "xy must be [x, y] in metres")
        return float(v[0]), float(v[1])

    def stack(self, a: Value, b: Value) -> None:
        """Put a on b: pick a, then place it on b."""
        self.act(RULE_ACTIONS["pick"], a)
        self.act(RULE_ACTIONS["place"], b)

    def done(self) -> None:
        """End the program here."""
        raise _Stop

    def check_condition(self, what: Value = None, where: Value = None,
                        **marcer: Value) -> bool:
        """No arguments: the rule's trigger condition now; (what, where): what is in / on
        where; one sentence (MARCER's form, `type=` optional): what the sentence says."""
        if what is None and where is None:
            return condition_holds(self.trigger, self.graph)
        if where is None:
            return self.sentence_holds(what, marcer.get("type"))
        if not isinstance(what, str) or not isinstance(where, str):
            raise _Fail(ErrorCode.NOT_UNDERSTOOD, "the condition",
                        "check_condition(what, where) takes two names")
        place = self._arg(PLACE, where)
        if what.lower() in ANYTHING:
            return bool(matching_in(self.graph, place, None, None))
        if self.graph.resolve(what) is not None:
            return bool(matching_in(self.graph, place, what, None))
        return bool(matching_in(self.graph, place, None, what))

    def sentence_holds(self, text: Value, kind: Value) -> bool:
        """MARCER's check_condition("cup is in zone 2", type="location") now."""
        if not isinstance(text, str) or not isinstance(kind, str | None):
            raise _Fail(ErrorCode.NOT_UNDERSTOOD, "the condition",
                        "check_condition takes a sentence, and type= a word")
        try:
            cond = parse_condition(text, kind_of(kind) if kind is not None else None)
        except ConditionError as exc:
            raise _Fail(ErrorCode.NOT_UNDERSTOOD, text, str(exc)) from None
        self.steps += len(self.graph.objects())
        return self.holds(cond)

    def holds(self, cond: Condition) -> bool:
        """A condition against the scene now. A time condition holds when the rule fired at
        that time of day (its time trigger): programs run when their trigger fires."""
        if cond.kind is ConditionKind.TIME:
            return isinstance(self.trigger, TimeTrigger) and self.trigger.at == cond.at
        names = object_names(self.graph, cond.subject)
        if cond.kind is ConditionKind.PROPERTY:
            if not names:
                raise _Fail(ErrorCode.UNKNOWN_OBJECT, str(cond.subject), cond.text)
            return all(has_property(self.graph, n, cond.prop or "") for n in names)
        place = self._arg(PLACE, cond.place)
        # "for 10 seconds": the dwell is the rule's zone_time trigger's to wait for; here
        # the object must be there still.
        return bool(set(names) & set(matching_in(self.graph, place, None, None)))

    def object_list(self) -> tuple[str, ...]:
        """MARCER's self.object_list: the names of every object in the scene graph."""
        found = tuple(self.graph.objects())
        self.steps += QUERY_STEPS + len(found)
        return found

    def objects_in(self, place: Value) -> tuple[str, ...]:
        """Objects inside a zone or area, or stacked on a surface."""
        name = self._arg(PLACE, place)
        held = self.graph.held()
        found = tuple(o for o in self.graph.objects_in(name) if o != held)
        self.steps += len(found)
        return found

    def objects(self, kind: Value = None, color: Value = None, category: Value = None,
                size: Value = None) -> tuple[str, ...]:
        """Objects matching every filter given."""
        words = [v if isinstance(v, str) or v is None else _not_word(v)
                 for v in (kind, color, category)]
        if size is not None and not isinstance(size, str | int | float):
            raise _Fail(ErrorCode.NOT_UNDERSTOOD, str(size), "size is a word or metres")
        found = tuple(self.graph.objects(kind=words[0], color=words[1], category=words[2],
                                         size=size))
        self.steps += len(found)
        return found

    def is_on(self, a: Value, b: Value) -> bool:
        """a rests on b, or is inside / stacked on it."""
        obj = self._arg(OBJECT, a)
        place = self._arg(PLACE, b)
        return self.graph.support_of(obj) == place or obj in self.graph.objects_in(place)

    def holding(self, obj: Value = None) -> bool:
        """The hand holds something (or the object named), as the program has left it."""
        if obj is None:
            return self.hand is not None
        return self.hand is not None and self.hand == self.graph.resolve(str(obj))

    def is_category(self, obj: Value, category: Value) -> bool:
        """The object has this category, kind or colour."""
        if not isinstance(category, str):
            raise _Fail(ErrorCode.NOT_UNDERSTOOD, str(category), "a category is a word")
        return is_category(self.graph, self._arg(OBJECT, obj), category)
