"""The grammar backend's command parser: normalised text → goals, actions, queries, stop.

Deterministic and offline. Noun phrases are resolved by `reference.Resolver` against the
scene graph; ambiguity raises a clarification that the next utterance can answer.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

from marcer.actions import Action
from marcer.errors import ErrorCode
from marcer.language.intents import ActionsIntent, GoalIntent, Intent, QueryIntent, StopIntent
from marcer.language.lexicon import COLORS
from marcer.language.reference import Phrase, ReferenceError_, Resolver, parse_phrase
from marcer.planning.goals import Goal, Literal

_STOP = re.compile(r"^(?:stop|halt|freeze|stop moving|stop it|stop that|cancel|abort|"
                   r"emergency stop|wait stop)$")
_READY = re.compile(r"^(?:go (?:back )?(?:home|to (?:the )?(?:home|ready|start)(?: pose| "
                    r"position)?)|get ready|ready(?: pose)?|home(?: position)?|reset)$")
_WAVE = re.compile(r"^(?:wave(?: hi| hello| goodbye| bye| at me| your hand)?|say (?:hi|hello)|"
                   r"greet me|hello|hi)$")
_HAND = re.compile(r"^(?P<op>open|close|shut) (?:your |the )?(?:hand|gripper|fingers)$")
_POUR = re.compile(r"^pour (?:out )?(?:some |the |a little )?(?:(?:water|liquid|juice|milk|"
                   r"coffee|tea) )?(?:from |out of )?(?P<src>.*?)\s*\b(?:in|on) (?P<dst>.+)$")
_WIPE = re.compile(r"^(?:wipe|clean|scrub)(?: down)? (?P<surface>.+?)(?: with (?P<tool>.+))?$")
_PICK = re.compile(r"^(?:pick up|get|hold|fetch) (?P<a>.+)$")
_PUT_DOWN = re.compile(r"^put down(?: (?P<a>.+))?$|^put (?P<b>.+) down$")
_UNSTACK = re.compile(r"^(?:unstack|take off|remove|take|get|lift) (?P<a>.+?)(?: (?:from|off)"
                      r"(?: of)? (?P<b>(?:(?!\bto\b).)+))?$")
_CLEAR = re.compile(r"^(?:clear(?: off)?|free up|uncover) (?P<a>.+)$")
_TOWER = re.compile(r"^(?:build|make|stack) (?:a |me a )?(?:tower|stack|pile)(?: of| with| from)? "
                    r"(?P<list>.+)$")
_MOVE_VERB = re.compile(r"^(?:put|stack|move|bring|carry|take|transfer|get|i want|i'd like|"
                        r"make sure|make|have|let|place|i need)\s+(?P<rest>.+)$")
_DECLARE = re.compile(r"^(?P<rest>.+?) (?:should|must|needs to|has to|ought to) (?:be|end up|go|"
                      r"stay|sit)\s+(?P<tail>.+)$")
_QUERY_ON = re.compile(r"^what(?:'s| is| are|s)? (?:on|in) (?P<p>.+)$")
_QUERY_WHERE = re.compile(r"^where(?:'s| is| are|s) (?P<a>.+)$")
_QUERY_HOLD = re.compile(r"^what (?:are you|do you have in your hand|are you holding|do you hold)"
                         r"(?: holding| carrying)?$|^what(?:'s| is) in your hand$")
_QUERY_SEE = re.compile(r"^what (?:do you see|can you see|is there|objects are there)$")
_QUERY_RULES = re.compile(r"^(?:what (?:rules|are my rules|rules do i have)|list (?:my |the |all )?"
                          r"rules|show (?:me )?(?:my |the )?rules|which rules do i have)(?: .*)?$")


class ParseError(ValueError):
    """An utterance the grammar does not cover, or whose words name nothing known."""

    def __init__(self, code: ErrorCode, what: str, candidates: list[str] | None = None,
                 words: str = ""):
        self.code, self.what, self.candidates, self.words = code, what, candidates or [], words
        super().__init__(f"{code.value}: {what}")


@dataclass
class Target:
    """Where something should go: a place, or an object to rest on."""

    name: str
    is_place: bool


class CommandParser:
    """Parses one normalised command against the scene graph."""

    def __init__(self, resolver: Resolver):
        self.r = resolver
        self.g = resolver.graph

    def parse(self, text: str) -> Intent:
        """The intent of a normalised command, or ParseError."""
        tower = self._tower(text)
        if tower is not None:
            return tower
        t = " ".join(text.replace(",", " ").split())
        if _STOP.match(t):
            return StopIntent()
        for handler in self._handlers():
            intent = handler(t)
            if intent is not None:
                return intent
        raise ParseError(ErrorCode.NOT_UNDERSTOOD, t)

    def _handlers(self) -> list[Callable[[str], Intent | None]]:
        return [self._query, self._simple_actions, self._pour, self._wipe, self._put_down,
                self._pick, self._unstack, self._clear, self._declarative, self._move]

    # -- queries --------------------------------------------------------------------------
    def _query(self, t: str) -> Intent | None:
        if _QUERY_HOLD.match(t):
            return QueryIntent("holding")
        if _QUERY_SEE.match(t):
            return QueryIntent("see")
        if _QUERY_RULES.match(t):
            return QueryIntent("rules")
        m = _QUERY_ON.match(t)
        if m:
            place = self.r.place(m.group("p"))
            if place is None:
                obj = self._one(m.group("p"))
                return QueryIntent("on", obj)
            return QueryIntent("on", place)
        m = _QUERY_WHERE.match(t)
        if m:
            return QueryIntent("where", self._one(m.group("a")))
        return None

    # -- primitive actions ----------------------------------------------------------------
    def _simple_actions(self, t: str) -> Intent | None:
        if _READY.match(t):
            return ActionsIntent((Action("ready"),))
        if _WAVE.match(t):
            return ActionsIntent((Action("wave"),))
        m = _HAND.match(t)
        if m:
            op = "open_hand" if m.group("op") == "open" else "close_hand"
            return ActionsIntent((Action(op),))
        return None

    def _pour(self, t: str) -> Intent | None:
        m = _POUR.match(t)
        if not m:
            return None
        src_text = m.group("src").strip()
        source = self._one(src_text, kinds=("bottle", "cup")) if src_text else self._liquid()
        target = self._one(m.group("dst"), kinds=("cup", "bottle"))
        if source == target:
            raise ParseError(ErrorCode.SAME_OBJECT, source)
        home = self.g.support_of(source) or self._main_table()
        return ActionsIntent((Action("pick", source), Action("pour", target),
                              Action("place", home)))

    def _liquid(self) -> str:
        full = [o.name for o in self.g.spec.objects if o.contains and o.name in self.g.objects()]
        if len(full) != 1:
            raise ParseError(ErrorCode.AMBIGUOUS_REFERENCE if full else ErrorCode.UNKNOWN_OBJECT,
                             "container", full)
        return full[0]

    def _wipe(self, t: str) -> Intent | None:
        m = _WIPE.match(t)
        if not m:
            return None
        surface = self.r.place(m.group("surface"))
        if surface is None:
            raise ParseError(ErrorCode.UNKNOWN_PLACE, m.group("surface"))
        tool = self._one(m.group("tool") or "the sponge", kinds=("sponge",))
        actions = [] if self.g.held() == tool else [Action("pick", tool)]
        return ActionsIntent((*actions, Action("wipe", surface)))

    # -- goals ----------------------------------------------------------------------------
    def _pick(self, t: str) -> Intent | None:
        m = _PICK.match(t)
        if not m or " on " in f" {m.group('a')} " and self._split_ok(m.group("a")):
            return None
        return GoalIntent(Goal((Literal("holding", (self._one(m.group("a")),)),)))

    def _put_down(self, t: str) -> Intent | None:
        m = _PUT_DOWN.match(t)
        if not m:
            return None
        words = m.group("a") or m.group("b") or "it"
        held = self.g.held()
        obj = held if words in ("it", "that", "this") and held else self._one(words)
        return GoalIntent(Goal((Literal("on", (obj, self._main_table())),)))

    def _unstack(self, t: str) -> Intent | None:
        m = _UNSTACK.match(t)
        if not m or (not m.group("b") and t.split()[0] in ("take", "get", "lift")):
            return None
        obj = self._one(m.group("a"))
        support = self.g.support_of(obj)
        if support in self.g.objects():
            return GoalIntent(Goal((Literal("on", (obj, support), negated=True),)))
        return GoalIntent(Goal((Literal("clear", (obj,)),)))

    def _clear(self, t: str) -> Intent | None:
        m = _CLEAR.match(t)
        if not m:
            return None
        place = self.r.place(m.group("a"))
        if place is not None:
            lits = [Literal("on", (o, place), negated=True) for o in self.g.supported_by(place)]
            return GoalIntent(Goal(tuple(lits) or (Literal("handempty"),)))
        return GoalIntent(Goal((Literal("clear", (self._one(m.group("a")),)),)))

    def _tower(self, t: str) -> Intent | None:
        m = _TOWER.match(t)
        if not m:
            return None
        parts = [p.strip() for p in re.split(r",|\s+and\s+|\s+then\s+", m.group("list"))
                 if p.strip()]
        if len(parts) < 2:
            return None
        kind = None
        names: list[str] = []
        for p in parts:
            name = self._one(p, inherit=kind or "block")
            kind = self.g.object(name).kind
            names.append(name)
        if len(set(names)) < len(names):
            raise ParseError(ErrorCode.SAME_OBJECT, names[0])
        lits = [Literal("on", (top, below)) for below, top in zip(names, names[1:], strict=False)]
        return GoalIntent(Goal(tuple(lits)))

    def _declarative(self, t: str) -> Intent | None:
        m = _DECLARE.match(t)
        if not m:
            return None
        return self._relations(f"{m.group('rest')} {m.group('tail')}")

    def _move(self, t: str) -> Intent | None:
        m = _MOVE_VERB.match(t)
        rest = m.group("rest") if m else t
        rest = re.sub(r"^(?:it so that|so that|that) ", "", rest)
        return self._relations(rest, verb=bool(m))

    def _relations(self, rest: str, verb: bool = True) -> Intent | None:
        """ "A on B and C on D", "all the red blocks in zone 1", "A to B"."""
        clauses = re.split(r"\s+and\s+(?=(?:the |a |all |it\b|every ))", rest)
        if len(clauses) == 1 or not all(_has_relation(c) for c in clauses):
            clauses = [rest]
        literals: list[Literal] = []
        for clause in clauses:
            found = self._clause(clause)
            if found is None:
                return None
            literals += found
        return GoalIntent(Goal(tuple(literals))) if literals else None

    def _clause(self, clause: str) -> list[Literal] | None:
        """ "A on B": every split point is tried (A or B may hold "on" themselves); the
        first that resolves wins, else the first split's error is reported."""
        errors: list[tuple[bool, ParseError]] = []
        for m in re.finditer(r"\s(on|in|to|at|onto|over to|over)\s", f" {clause} "):
            a_text, b_text = clause[:m.start()].strip(), clause[m.end() - 1:].strip()
            if not a_text or not b_text:
                continue
            try:
                objs = self._many(a_text)
                target = self._target(b_text, inherit=self.g.object(objs[0]).kind)
                return self._place_literals(objs, target, m.group(1))
            except ParseError as exc:
                errors.append((self.r.place(b_text) is not None, exc))
        if errors:
            # Report the reading whose destination is a real place, if there is one.
            raise next((e for placed, e in errors if placed), errors[0][1])
        return None

    def _split_ok(self, text: str) -> bool:
        try:
            return bool(self._clause(text))
        except ParseError:
            return False

    def _place_literals(self, objs: list[str], target: Target, word: str) -> list[Literal]:
        out = []
        for o in objs:
            if o == target.name:
                raise ParseError(ErrorCode.SAME_OBJECT, o)
            zone_like = target.name in self.g.zones or (
                target.name in self.g.regions and self.g.regions[target.name].kind == "area")
            pred = "in" if target.is_place and (zone_like and word in ("in", "to", "at")
                                                 or word == "in") else "on"
            out.append(Literal(pred, (o, target.name)))
        return out

    # -- phrases --------------------------------------------------------------------------
    def _phrase(self, text: str) -> Phrase:
        return parse_phrase(text, self.g)

    def _one(self, text: str, kinds: tuple[str, ...] = (), inherit: str | None = None) -> str:
        phrase = self._phrase(text)
        try:
            name = self.r.one(phrase, inherit_kind=inherit or self.r.context.last_kind)
        except ReferenceError_ as exc:
            raise ParseError(exc.code, exc.what, exc.candidates, words=text) from None
        if kinds and self.g.object(name).kind not in kinds:
            raise ParseError(ErrorCode.NOT_GRASPABLE if kinds == ("sponge",) else
                             ErrorCode.UNKNOWN_OBJECT, f"{name} (a {self.g.object(name).kind})")
        return name

    def _many(self, text: str) -> list[str]:
        phrase = self._phrase(text)
        if phrase.quantifier == "the" and not _plural(text):
            return [self._one(text)]
        found = self.r.candidates(phrase)
        if not found:
            raise ParseError(ErrorCode.UNKNOWN_OBJECT, text)
        self.r.context.last_set = found
        return sorted(found)

    def _target(self, text: str, inherit: str | None) -> Target:
        place = self.r.place(text)
        if place is not None:
            return Target(place, True)
        if text in ("itself", "it self", "the same one", "the same block"):
            raise ParseError(ErrorCode.SAME_OBJECT, self.r.context.last or "it")
        phrase = self._phrase(text)
        if not (phrase.name or phrase.colors or phrase.kind or phrase.generic or phrase.pronoun
                or phrase.category or phrase.extremes):
            raise ParseError(ErrorCode.UNKNOWN_PLACE, text)
        try:
            return Target(self.r.one(phrase, inherit_kind=inherit), False)
        except ReferenceError_ as exc:
            known = phrase.name or phrase.kind or any(c in COLORS for c in phrase.colors)
            if exc.code is ErrorCode.UNKNOWN_OBJECT and not known:
                raise ParseError(ErrorCode.UNKNOWN_PLACE, text) from None
            raise ParseError(exc.code, exc.what, exc.candidates, words=text) from None

    def _main_table(self) -> str:
        tables = sorted((r for r in self.g.regions.values() if r.kind in ("table", "tray")),
                        key=lambda r: -r.size[0] * r.size[1])
        if not tables:
            raise ParseError(ErrorCode.UNKNOWN_PLACE, "table")
        return tables[0].name


def _has_relation(clause: str) -> bool:
    return re.search(r"\s(on|in|to)\s", f" {clause} ") is not None


def _plural(text: str) -> bool:
    words = text.lower().split()
    return any(w in ("all", "every", "both", "each") for w in words) or any(
        w.endswith("s") and w[:-1] in ("block", "box", "cup", "bottle", "sponge", "cylinder",
                                       "object", "thing", "item", "can", "one")
        for w in words)
