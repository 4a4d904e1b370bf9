"""Safe rule programs, part 1: parse with `ast` and accept only a small whitelist.

Nothing here executes the source. `validate()` returns a `Program` (the checked syntax
tree) that `marcer.rules.program` interprets node by node; anything outside the whitelist
is refused with `UNSAFE_RULE`, the line and a reason.

Accepted: one `def name(self):` whose body uses `if` / `elif` / `else`, `for NAME in
<expr>:` (no `else`), `pass`, `break`, `continue`, a bare `return`, string docstrings, and
expressions built from literals (str, int, float, bool, None, lists / tuples of them),
loop variables, `and` / `or` / `not`, unary minus, comparisons, f-strings over loop
variables (no format spec, no conversion), the value `self.object_list`, and calls
`self.<api>(...)` of the rule API below. MARCER's `check_condition(text, type=...,
function=...)` takes literal keywords only, and a literal condition sentence is read here
already (`marcer.rules.marcer_api`), so `marcer rules check` names a sentence it cannot read.
"""

from __future__ import annotations

import ast
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from marcer.actions import ActionSpec, specs
from marcer.errors import ErrorCode, Failure
from marcer.rules.marcer_api import (
    CHECK_CONDITION_KEYWORDS,
    SLOT,
    ConditionError,
    kind_of,
    parse_condition,
)

PROGRAM_API: dict[str, tuple[int, int, frozenset[str]]] = {
    "stack": (2, 2, frozenset()),
    "done": (0, 0, frozenset()),
}
"""Statement calls that are not action types: stack(a, b) is pick a, place on b; done() ends."""


def _call_shape(spec: ActionSpec) -> tuple[int, int, frozenset[str]]:
    n = 0 if spec.target is None else 1
    return n, n, spec.keywords


ACTION_API: dict[str, tuple[int, int, frozenset[str]]] = {
    **{spec.name: _call_shape(spec) for spec in specs() if spec.rule_call}, **PROGRAM_API}
"""Calls that add actions (or end the program): statements only. (min args, max args,
keywords), read from each action type's spec."""
QUERY_API: dict[str, tuple[int, int, frozenset[str]]] = {
    "check_condition": (0, 2, CHECK_CONDITION_KEYWORDS),
    "objects_in": (1, 1, frozenset()),
    "objects": (0, 0, frozenset({"kind", "color", "category", "size"})),
    "is_on": (2, 2, frozenset()),
    "holding": (0, 1, frozenset()),
    "is_category": (2, 2, frozenset()),
}
"""Calls that read the scene graph and give a value."""
API = {**ACTION_API, **QUERY_API}
VALUE_API: dict[str, str] = {"object_list": "the names of the objects in the scene graph"}
"""Attributes of self that are values, not calls (MARCER's `self.object_list`)."""

MAX_SOURCE_CHARS = 20_000
MAX_NODES = 3_000
MAX_DEPTH = 8
"""How deeply `if` / `for` blocks may nest (the interpreter recurses once per level)."""
MAX_EXPR_DEPTH = 20
MAX_LITERAL_ITEMS = 200
MAX_STRING_CHARS = 500

_COMPARE_OPS = (ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.In, ast.NotIn, ast.Is,
                ast.IsNot)
_UNARY_OPS = (ast.Not, ast.USub, ast.UAdd)
_DANGEROUS_CALLS = frozenset({"exec", "eval", "compile", "open", "getattr", "setattr",
                              "delattr", "globals", "locals", "vars", "__import__", "input",
                              "breakpoint", "help", "dir", "type", "object", "super", "print"})
# Friendly reasons for the constructs people (and LLMs) most often try.
_REASONS: dict[type[ast.AST], str] = {
    ast.Import: "import is not allowed",
    ast.ImportFrom: "import is not allowed",
    ast.While: "while loops are not allowed",
    ast.Lambda: "lambda is not allowed",
    ast.ListComp: "comprehensions are not allowed",
    ast.SetComp: "comprehensions are not allowed",
    ast.DictComp: "comprehensions are not allowed",
    ast.GeneratorExp: "comprehensions are not allowed",
    ast.FunctionDef: "nested function definitions are not allowed",
    ast.AsyncFunctionDef: "async functions are not allowed",
    ast.ClassDef: "class definitions are not allowed",
    ast.Assign: "assignment is not allowed (only loop variables)",
    ast.AugAssign: "assignment is not allowed (only loop variables)",
    ast.AnnAssign: "assignment is not allowed (only loop variables)",
    ast.NamedExpr: "assignment is not allowed (only loop variables)",
    ast.Delete: "del is not allowed",
    ast.Global: "global is not allowed",
    ast.Nonlocal: "nonlocal is not allowed",
    ast.With: "with is not allowed",
    ast.AsyncWith: "with is not allowed",
    ast.AsyncFor: "async for is not allowed",
    ast.Try: "try is not allowed",
    ast.Raise: "raise is not allowed",
    ast.Assert: "assert is not allowed",
    ast.Subscript: "indexing is not allowed",
    ast.Starred: "star arguments are not allowed",
    ast.BinOp: "arithmetic is not allowed",
    ast.IfExp: "conditional expressions are not allowed",
    ast.Dict: "dictionaries are not allowed",
    ast.Set: "sets are not allowed",
    ast.Await: "await is not allowed",
    ast.Yield: "yield is not allowed",
    ast.YieldFrom: "yield is not allowed",
    ast.Slice: "indexing is not allowed",
}


class UnsafeRuleError(ValueError):
    """A rule program outside the whitelist (or not Python at all): UNSAFE_RULE at a line."""

    def __init__(self, line: int | None, reason: str):
        super().__init__(f"line {line}: {reason}" if line else reason)
        self.line = line
        self.reason = reason

    @property
    def failure(self) -> Failure:
        """The rejection as a failure value."""
        return Failure(ErrorCode.UNSAFE_RULE, self.reason,
                       f"line {self.line}: {self.reason}" if self.line else self.reason)

    def to_json(self) -> dict[str, Any]:
        """The `marcer rules check --json` object."""
        return {"ok": False, "error": ErrorCode.UNSAFE_RULE.value, "line": self.line,
                "reason": self.reason}


@dataclass(frozen=True)
class Program:
    """A validated rule program: its function name and checked body."""

    name: str
    source: str
    body: tuple[ast.stmt, ...]
    """The function's statements, every node in the whitelist."""
    nodes: int
    """How many syntax nodes it has (a size measure)."""


def validate(source: str) -> Program:
    """Parse and check rule source; raise UnsafeRuleError (with the line) if it is not allowed."""
    if not isinstance(source, str):
        raise UnsafeRuleError(None, "a rule program must be text")
    if len(source) > MAX_SOURCE_CHARS:
        raise UnsafeRuleError(None, f"program is longer than {MAX_SOURCE_CHARS} characters")
    try:
        # ast.parse only builds a syntax tree (compile with PyCF_ONLY_AST): nothing runs.
        # The empty file name stops CPython opening a file to quote a syntax error's line.
        tree = ast.parse(source, filename="", mode="exec")
    except SyntaxError as exc:
        raise UnsafeRuleError(exc.lineno, f"syntax error: {exc.msg}") from None
    except (ValueError, MemoryError, RecursionError) as exc:
        raise UnsafeRuleError(None, f"cannot parse: {type(exc).__name__}") from None
    nodes = sum(1 for _ in ast.walk(tree))
    if nodes > MAX_NODES:
        raise UnsafeRuleError(1, f"program is too large ({nodes} nodes, at most {MAX_NODES})")
    fn = _the_function(tree)
    _Checker().block(fn.body, depth=1, bound=frozenset(), loops=0)
    return Program(fn.name, source, tuple(fn.body), nodes)


def check(source: str) -> UnsafeRuleError | None:
    """The reason a program is refused, or None when it is accepted."""
    try:
        validate(source)
    except UnsafeRuleError as exc:
        return exc
    return None


def _line(node: ast.AST, default: int = 1) -> int:
    return int(getattr(node, "lineno", default) or default)


def _is_dunder(name: str) -> bool:
    return name.startswith("__") or name.endswith("__")


def _the_function(tree: ast.Module) -> ast.FunctionDef:
    body = [s for s in tree.body if not _is_docstring(s)]
    if not body:
        raise UnsafeRuleError(1, "a rule program is one function: def name(self): ...")
    first = body[0]
    if len(body) > 1:
        extra = body[1] if isinstance(first, ast.FunctionDef) else first
        raise UnsafeRuleError(_line(extra), _REASONS.get(
            type(extra), "only one function definition is allowed at the top level"))
    if not isinstance(first, ast.FunctionDef):
        raise UnsafeRuleError(_line(first), _REASONS.get(
            type(first), "a rule program is one function: def name(self): ..."))
    _check_signature(first)
    return first


def _check_signature(fn: ast.FunctionDef) -> None:
    line = _line(fn)
    if _is_dunder(fn.name):
        raise UnsafeRuleError(line, "dunder names are not allowed")
    if fn.decorator_list:
        raise UnsafeRuleError(_line(fn.decorator_list[0]), "decorators are not allowed")
    a = fn.args
    plain = [x.arg for x in a.args]
    if (a.posonlyargs or a.vararg or a.kwarg or a.kwonlyargs or a.defaults or a.kw_defaults
            or plain != ["self"]):
        raise UnsafeRuleError(line, "the rule function takes exactly one argument, self")
    if fn.returns is not None or any(x.annotation is not None for x in a.args):
        raise UnsafeRuleError(line, "annotations are not allowed")
    if getattr(fn, "type_params", None):
        raise UnsafeRuleError(line, "type parameters are not allowed")


def _is_docstring(stmt: ast.stmt) -> bool:
    return (isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant)
            and isinstance(stmt.value.value, str))


def _refuse(node: ast.AST, fallback: str) -> UnsafeRuleError:
    return UnsafeRuleError(_line(node), _REASONS.get(type(node), fallback))


class _Checker:
    """Walks a function body; raises UnsafeRuleError at the first node outside the whitelist."""

    def block(self, stmts: list[ast.stmt], depth: int, bound: frozenset[str],
              loops: int) -> None:
        """Check a list of statements nested `depth` blocks deep."""
        if depth > MAX_DEPTH:
            raise UnsafeRuleError(_line(stmts[0]), f"blocks nest deeper than {MAX_DEPTH}")
        for stmt in stmts:
            self.stmt(stmt, depth, bound, loops)

    def stmt(self, s: ast.stmt, depth: int, bound: frozenset[str], loops: int) -> None:
        """Check one statement."""
        if isinstance(s, ast.Expr):
            self.expr_stmt(s, bound)
        elif isinstance(s, ast.If):
            self.if_(s, depth, bound, loops)
        elif isinstance(s, ast.For):
            self.for_(s, depth, bound, loops)
        elif isinstance(s, ast.Pass):
            return
        elif isinstance(s, ast.Break | ast.Continue):
            if loops == 0:
                raise UnsafeRuleError(_line(s), "break / continue outside a loop")
        elif isinstance(s, ast.Return):
            if s.value is not None and not (isinstance(s.value, ast.Constant)
                                            and s.value.value is None):
                raise UnsafeRuleError(_line(s), "return takes no value (use self.done())")
        else:
            raise _refuse(s, f"{type(s).__name__} statements are not allowed")

    def if_(self, s: ast.If, depth: int, bound: frozenset[str], loops: int) -> None:
        """`if` with any number of `elif`s, walked as a chain (no deeper per elif)."""
        node: ast.If | None = s
        while node is not None:
            self.expr(node.test, bound, 0)
            self.block(node.body, depth + 1, bound, loops)
            rest = node.orelse
            node = rest[0] if len(rest) == 1 and isinstance(rest[0], ast.If) else None
            if node is None and rest:
                self.block(rest, depth + 1, bound, loops)

    def for_(self, s: ast.For, depth: int, bound: frozenset[str], loops: int) -> None:
        """`for NAME in <expr>:` with no else."""
        if not isinstance(s.target, ast.Name):
            raise UnsafeRuleError(_line(s), "a loop variable must be a plain name")
        name = s.target.id
        if _is_dunder(name):
            raise UnsafeRuleError(_line(s), "dunder names are not allowed")
        if name == "self":
            raise UnsafeRuleError(_line(s), "self cannot be a loop variable")
        if s.orelse:
            raise UnsafeRuleError(_line(s.orelse[0]), "for ... else is not allowed")
        self.expr(s.iter, bound, 0)
        self.block(s.body, depth + 1, bound | {name}, loops + 1)

    def expr_stmt(self, s: ast.Expr, bound: frozenset[str]) -> None:
        """A statement that is an expression: a rule API call or a docstring."""
        if _is_docstring(s):
            return
        if isinstance(s.value, ast.Call):
            self.call(s.value, bound, 0, statement=True)
            return
        self.expr(s.value, bound, 0)  # a more precise reason if the expression is unsafe
        raise _refuse(s.value, "only rule API calls may stand alone as statements")

    def expr(self, e: ast.expr, bound: frozenset[str], depth: int) -> None:
        """Check an expression that produces a value."""
        if depth > MAX_EXPR_DEPTH:
            raise UnsafeRuleError(_line(e), "expression is nested too deeply")
        if isinstance(e, ast.Attribute):
            if not (isinstance(e.value, ast.Name) and e.value.id == "self"
                    and e.attr in VALUE_API):
                raise _attribute_error(e)
            return
        handler = _EXPR_CHECKS.get(type(e))
        if handler is None:
            raise _refuse(e, f"{type(e).__name__} expressions are not allowed")
        handler(self, e, bound, depth + 1)

    def constant(self, e: ast.Constant, bound: frozenset[str], depth: int) -> None:
        """A literal: str, int, float, bool or None, of bounded size."""
        _check_constant(e)

    def boolop(self, e: ast.BoolOp, bound: frozenset[str], depth: int) -> None:
        """and / or."""
        for v in e.values:
            self.expr(v, bound, depth)

    def unaryop(self, e: ast.UnaryOp, bound: frozenset[str], depth: int) -> None:
        """not, unary minus and plus."""
        if not isinstance(e.op, _UNARY_OPS):
            raise UnsafeRuleError(_line(e), "this operator is not allowed")
        self.expr(e.operand, bound, depth)

    def compare(self, e: ast.Compare, bound: frozenset[str], depth: int) -> None:
        """Comparisons, chains included."""
        if not all(isinstance(op, _COMPARE_OPS) for op in e.ops):
            raise UnsafeRuleError(_line(e), "this comparison is not allowed")
        for v in [e.left, *e.comparators]:
            self.expr(v, bound, depth)

    def sequence(self, e: ast.List | ast.Tuple, bound: frozenset[str], depth: int) -> None:
        """A literal list or tuple of allowed expressions."""
        if len(e.elts) > MAX_LITERAL_ITEMS:
            raise UnsafeRuleError(_line(e), f"literal lists hold at most {MAX_LITERAL_ITEMS}")
        for v in e.elts:
            self.expr(v, bound, depth)

    def value_call(self, e: ast.Call, bound: frozenset[str], depth: int) -> None:
        """A call inside an expression: only query calls give values."""
        self.call(e, bound, depth, statement=False)

    def name_expr(self, e: ast.Name, bound: frozenset[str], depth: int) -> None:
        """A name in an expression."""
        self.name(e, bound)

    def fstring_expr(self, e: ast.JoinedStr, bound: frozenset[str], depth: int) -> None:
        """An f-string in an expression."""
        self.fstring(e, bound)

    def name(self, e: ast.Name, bound: frozenset[str]) -> None:
        """A name may only be a loop variable in scope."""
        if _is_dunder(e.id):
            raise UnsafeRuleError(_line(e), "dunder names are not allowed")
        if e.id == "self":
            raise UnsafeRuleError(_line(e), "self may only be used to call the rule API")
        if e.id not in bound:
            raise UnsafeRuleError(_line(e), f"name {e.id!r} is not allowed (only loop "
                                            "variables and literals)")

    def fstring(self, e: ast.JoinedStr, bound: frozenset[str]) -> None:
        """f-strings may only format loop variables and literals, with no format spec."""
        for part in e.values:
            if isinstance(part, ast.Constant):
                _check_constant(part)
                continue
            if not isinstance(part, ast.FormattedValue) or part.format_spec is not None:
                raise UnsafeRuleError(_line(e), "f-string formatting is not allowed")
            if part.conversion != -1:
                # !r / !s / !a (and the {x=} debug form, which is !r) would call repr or
                # ascii on a value: not needed for names, so not allowed.
                raise UnsafeRuleError(_line(e), "f-string conversions (!r, !s, !a, =) are "
                                                "not allowed")
            if not isinstance(part.value, ast.Name | ast.Constant):
                raise UnsafeRuleError(_line(e), "f-strings may only hold names and literals")
            self.expr(part.value, bound, MAX_EXPR_DEPTH)

    def call(self, c: ast.Call, bound: frozenset[str], depth: int, statement: bool) -> None:
        """Only `self.<api>(args)` with the API's argument counts and keywords."""
        f = _callee(c)
        spec = API.get(f.attr)
        if spec is None:
            if _is_dunder(f.attr):
                raise UnsafeRuleError(_line(c), "dunder names are not allowed")
            if f.attr in VALUE_API:
                raise UnsafeRuleError(_line(c), f"self.{f.attr} is a value, not a call")
            raise UnsafeRuleError(_line(c), f"self.{f.attr} is not part of the rule API")
        if f.attr in ACTION_API and not statement:
            raise UnsafeRuleError(_line(c), f"self.{f.attr}() gives no value; call it alone")
        lo, hi, keywords = spec
        if not lo <= len(c.args) <= hi:
            raise UnsafeRuleError(_line(c), f"self.{f.attr} takes {lo}" +
                                  (f" to {hi}" if hi != lo else "") + " arguments")
        for a in c.args:
            self.expr(a, bound, depth)
        for kw in c.keywords:
            if kw.arg is None:
                raise UnsafeRuleError(_line(c), "** arguments are not allowed")
            if kw.arg not in keywords:
                raise UnsafeRuleError(_line(c), f"self.{f.attr} has no keyword {kw.arg!r}")
            self.expr(kw.value, bound, depth)
        if f.attr == "check_condition":
            _check_condition_call(c)


def _callee(c: ast.Call) -> ast.Attribute:
    """The `self.<name>` a call calls; anything else is refused."""
    f = c.func
    if isinstance(f, ast.Name):
        what = f.id
        if _is_dunder(what):
            raise UnsafeRuleError(_line(c), "dunder names are not allowed")
        kind = "builtin " if what in _DANGEROUS_CALLS else ""
        raise UnsafeRuleError(_line(c), f"calling {kind}{what} is not allowed "
                                        "(only self.<rule api>)")
    if not (isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name)
            and f.value.id == "self"):
        if isinstance(f, ast.Attribute):
            raise _attribute_error(f)
        raise UnsafeRuleError(_line(c), "only self.<rule api> may be called")
    return f


def _check_condition_call(c: ast.Call) -> None:
    """MARCER's form: one condition sentence, and `type` / `function` as literal words."""
    kw = {str(k.arg): k.value for k in c.keywords}
    if kw and len(c.args) != 1:
        raise UnsafeRuleError(_line(c), "self.check_condition(text, type=..., function=...) "
                                        "takes one condition sentence")
    words: dict[str, str] = {}
    for name, v in kw.items():
        if not (isinstance(v, ast.Constant) and isinstance(v.value, str)):
            raise UnsafeRuleError(_line(c), f"check_condition's {name}= must be a literal "
                                            "string")
        words[name] = v.value
    try:
        kind = kind_of(words["type"]) if "type" in words else None
        text = condition_text(c.args[0]) if len(c.args) == 1 else None
        if text is not None:
            parse_condition(text, kind)
    except ConditionError as exc:
        raise UnsafeRuleError(_line(c), str(exc)) from None


def condition_text(e: ast.expr) -> str | None:
    """A condition sentence as written: a literal, or an f-string with SLOT for each value."""
    if isinstance(e, ast.Constant) and isinstance(e.value, str):
        return e.value
    if isinstance(e, ast.JoinedStr):
        return "".join(str(p.value) if isinstance(p, ast.Constant) else SLOT for p in e.values)
    return None


_EXPR_CHECKS: dict[type[ast.expr], Callable[[_Checker, Any, frozenset[str], int], None]] = {
    ast.Constant: _Checker.constant, ast.Name: _Checker.name_expr, ast.BoolOp: _Checker.boolop,
    ast.UnaryOp: _Checker.unaryop, ast.Compare: _Checker.compare, ast.Call: _Checker.value_call,
    ast.List: _Checker.sequence, ast.Tuple: _Checker.sequence,
    ast.JoinedStr: _Checker.fstring_expr,
}


def _attribute_error(e: ast.Attribute) -> UnsafeRuleError:
    if _is_dunder(e.attr):
        return UnsafeRuleError(_line(e), "dunder names are not allowed")
    return UnsafeRuleError(_line(e), "attribute access is not allowed (only self.<api> calls)")


def _check_constant(e: ast.Constant) -> None:
    v = e.value
    if isinstance(v, bool) or v is None or isinstance(v, int | float):
        if isinstance(v, int) and not isinstance(v, bool) and abs(v) > 10**12:
            raise UnsafeRuleError(_line(e), "number is too large")
        return
    if isinstance(v, str):
        if len(v) > MAX_STRING_CHARS:
            raise UnsafeRuleError(_line(e), f"string is longer than {MAX_STRING_CHARS}")
        return
    raise UnsafeRuleError(_line(e), f"{type(v).__name__} literals are not allowed")
