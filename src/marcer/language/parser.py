"""The grammar backend's command parser: normalised text → goals, actions, queries, stop.

Compositional rather than whole-sentence templates: a command is split into clauses
("..., then ...", "and after that", "and <verb> ..."), each clause gets one verb frame from
the verb lexicon (`verbs.py`: object noun phrase, destination and source phrases), and noun
phrases are resolved by `reference.Resolver`. Declaratives ("I'd like the box on the top
shelf") are read as the relations they state. Deterministic and offline.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from marcer.actions import Action, Precondition
from marcer.errors import ErrorCode
from marcer.language.clauses import (
    OPENERS,
    PICK_TAIL,
    PICK_TOO,
    combine,
    moves_it,
    put_what_was_taken,
    split_clauses,
)
from marcer.language.corrections import new_destination
from marcer.language.failures import ParseError
from marcer.language.intents import ActionsIntent, GoalIntent, Intent, StopIntent
from marcer.language.lexicon import COLORS
from marcer.language.patterns import (
    COPULA,
    DECLARE_LEAD,
    DECLARE_MODAL,
    GERUNDS,
    GIVE_WIPE,
    READY,
    STOP,
    TOWER_HEAD,
    USE_SPONGE,
    WAVE,
    WIPE,
)
from marcer.language.phrases import (
    has_relation,
    head,
    listed,
    plain,
    plural,
    several,
    source_as_relation,
    split_source,
    with_relation,
)
from marcer.language.pour_wipe import pour, wipe
from marcer.language.queries import parse_query
from marcer.language.reference import Phrase, ReferenceError_, Resolver, parse_phrase
from marcer.language.towers import tower, tower_sentence
from marcer.language.verbs import PARTICLES, Frame, starts_command, verb_at
from marcer.planning.goals import Goal, Literal

_PLACE_PREPS = ("on", "in", "to", "at", "towards", "toward")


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
        self._top: str | None = None
        """The object the last clause put on top of something ("... then X on top")."""
        self._it: str | None = None
        """What "it" meant before the clause's own objects were resolved."""

    def parse(self, text: str) -> Intent:
        """The intent of a normalised command, or ParseError."""
        t = " ".join(text.split()).strip(" ,")
        if not t:
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, text)
        if STOP.match(t):
            return StopIntent()
        query = parse_query(t, self)
        if query is not None:
            return query
        tower = tower_sentence(self, t)
        if tower is not None:
            return tower
        m = re.match(r"^(?P<np>[^,]+), (?P<rest>.+)$", t)
        if m is not None and not starts_command(m.group("np").split()) and \
                starts_command(m.group("rest").split()) and \
                re.search(r"\b(?:it|that|this|them)\b", m.group("rest")):
            self.one(m.group("np"))  # "the juice box, pop that on the tray": "that" is it
            t = m.group("rest")
        clauses = put_what_was_taken(split_clauses(new_destination(t)))
        steps = [self._clause(c, moved_next=i + 1 < len(clauses) and moves_it(clauses[i + 1]))
                 for i, c in enumerate(clauses)]
        return combine(steps)

    # -- clauses ------------------------------------------------------------------------------
    def _clause(self, clause: str, moved_next: bool = False) -> GoalIntent | ActionsIntent:
        """One clause's intent; moved_next: the next clause puts "it" somewhere."""
        c = OPENERS.sub("", clause.strip(" ,")).strip(" ,")
        c = re.sub(r" (?:instead|too|as well|again|please|for now|right now|now|first)$", "", c)
        words = c.split()
        if words and words[0] in GERUNDS:
            words[0] = GERUNDS[words[0]]
            c = " ".join(words)
        if not words:
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, clause)
        if READY.match(c):
            return ActionsIntent((Action("ready"),))
        if WAVE.match(c):
            return ActionsIntent((Action("wave"),))
        m = GIVE_WIPE.match(c) or USE_SPONGE.match(c)
        if m is not None:
            if "rest" in m.groupdict():
                return self._frame(f"{m.group('rest')} with {m.group('tool')}")
            return wipe(self, m.group("surface"), m.group("tool"))
        found = verb_at(words)
        # "make sure the box is on the shelf", "get the mug onto the tray": a verb that
        # also starts a declarative
        declared = self._declarative(c) if found is None or found[0].words in ("get", "make") \
            and not moved_next else None
        if declared is not None:
            return declared
        if found is not None:
            return self._frame(c, moved_next)
        relations = self._relations(c)
        if relations is not None:
            return relations
        raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)

    def _frame(self, c: str, moved_next: bool = False) -> GoalIntent | ActionsIntent:
        words = c.split()
        found = verb_at(words)
        assert found is not None
        verb, n = found
        rest = " ".join(w for w in words[n:])
        frame = verb.frame
        if verb.bare:
            if frame is Frame.WAVE or frame is Frame.READY:
                return ActionsIntent((Action(frame.value),))
            if rest and frame in (Frame.OPEN_HAND, Frame.CLOSE_HAND):
                raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)
            if frame is Frame.STOP:
                raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)
            return ActionsIntent((Action(frame.value),))
        if frame is Frame.TOWER or (verb.words == "stack" and TOWER_HEAD.match(rest)
                                    and re.match(r"^(?:me |us )?(?:one |a |an )?\w* ?(?:tower|"
                                                 r"stack|pile)", rest)):
            m = TOWER_HEAD.match(rest)
            if m is None or not m.group("list"):
                raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)
            return tower(self, m.group("list"))
        if frame is Frame.POUR:
            return pour(self, rest, fill=verb.words.startswith(("fill", "top")))
        if frame is Frame.WIPE:
            m = WIPE.match(rest)
            if m is None:
                raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)
            return wipe(self, m.group("surface"), m.group("tool"))
        if frame is Frame.CLEAR:
            return self._clear(rest)
        if frame is Frame.UNSTACK:
            return self._unstack(rest)
        return self._move(verb.words, frame, rest, c, moved_next)

    def _move(self, verb: str, frame: Frame, rest: str, c: str,
              moved_next: bool = False) -> GoalIntent:
        """Placement, pick and put-down frames: where the object goes decides which."""
        if not rest:
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)
        if moved_next and verb in PICK_TOO:
            # "take the lemon on the tray and put it on the counter": the next clause says
            # where it goes, so "on the tray" says which lemon
            return self._pick(rest, prefer_whole=True)
        if frame is Frame.PUT_DOWN or (frame is Frame.PLACE and re.search(r" down$", rest)):
            return self._put_down(rest)
        if split_source(rest) is not None and re.search(r" off(?: of)? ", f" {rest} ") and \
                frame in (Frame.PICK, Frame.PLACE) and \
                source_as_relation(rest, self.r, keep_destination=True) == rest:
            return self._unstack(rest)
        if frame is Frame.PICK:
            return self._pick(rest, prefer_whole=True)
        if verb == "stack" and self._list_of_objects(rest):
            return tower(self, rest)
        try:
            return self._pick(rest, prefer_whole=False)
        except ParseError:
            if verb not in PICK_TOO:
                raise
            try:
                return self._holding(rest)
            except ParseError:
                pass
            raise

    # -- frames ---------------------------------------------------------------------------------
    def _pick(self, rest: str, prefer_whole: bool) -> GoalIntent:
        """ "grab A" (holding), "take A to B" / "put A on B" (placement), "take A off B"."""
        rest = PICK_TAIL.sub("", rest)
        if re.fullmatch(r"(?:it|that|this|them|that one|this one) (?:down|up)", rest):
            rest = rest.split()[0]
        if prefer_whole:
            try:
                return self._holding(rest)
            except ParseError as exc:
                first: ParseError | None = exc
        else:
            first = None
        placed = self._relations(rest)
        if placed is not None:
            return placed
        src = split_source(rest)
        if src is not None and not prefer_whole:
            return self._unstack(rest)
        if first is not None:
            raise first
        return self._holding(rest)

    def _holding(self, rest: str) -> GoalIntent:
        words = source_as_relation(rest, self.r)
        if several(words):
            raise ParseError(ErrorCode.ONE_AT_A_TIME, words, words=words)
        return GoalIntent(Goal((Literal("holding", (self.one(words),)),)))

    def _put_down(self, rest: str) -> GoalIntent:
        placed = self._relations(rest)
        if placed is not None:
            return placed
        words = re.sub(r" (?:down|there|here)$", "", rest)
        held = self.g.held()
        obj = held if words in ("it", "that", "this", "that one", "this one") and held else \
            self.one(words)
        return GoalIntent(Goal((Literal("on", (obj, self.main_table())),)))

    def _unstack(self, rest: str) -> GoalIntent:
        split = split_source(rest)
        if split is None:
            obj = self.one(rest)
            support = self.g.support_of(obj)
            if support in self.g.objects():
                return GoalIntent(Goal((Literal("on", (obj, support), negated=True),)))
            return GoalIntent(Goal((Literal("clear", (obj,)),)))
        what, src = split
        place = self.place(src)
        if place is not None:
            objs = self._many(with_relation(what, "on", src)) if what not in (
                "everything", "all", "anything", "it all") else self.g.supported_by(place)
            return GoalIntent(Goal(tuple(Literal(self._pred(place, "on"), (o, place),
                                                 negated=True) for o in objs)))
        below = self.one(src)
        obj = self.one(with_relation(what, "on", src)) if what not in ("it", "that") \
            else self.one(what)
        return GoalIntent(Goal((Literal("on", (obj, below), negated=True),)))

    def _clear(self, rest: str) -> GoalIntent:
        rest = re.sub(r"^(?:off |out |away |up )| (?:off|out|away|up)$", "", rest)
        split = split_source(rest)
        if split is not None:
            return self._unstack(rest)
        place = self.place(rest)
        if place is not None:
            inside = place in self.g.zones or self.g.regions.get(place) is not None and \
                self.g.regions[place].kind == "area"
            objs = self.g.objects_in(place) if inside else self.g.supported_by(place)
            lits = [Literal(self._pred(place, "on"), (o, place), negated=True) for o in objs]
            return GoalIntent(Goal(tuple(lits) or (Literal("handempty"),)))
        return GoalIntent(Goal((Literal("clear", (self.one(rest),)),)))

    # -- relations ------------------------------------------------------------------------------
    def _declarative(self, c: str) -> GoalIntent | None:
        m = DECLARE_LEAD.match(c)
        rest = m.group("rest") if m else None
        if rest is None:
            m2 = DECLARE_MODAL.match(c)
            if m2 is None or verb_at(c.split()) is not None:
                return None
            rest = f"{m2.group('a')} {m2.group('b')}"
        rest = re.sub(r"^(?:it so that|so that|that) ", "", rest)
        m3 = re.match(r"^nothing (?:is |sits |stays )?(?:sitting |lying |left |resting )?on "
                      r"(?P<x>.+)$", rest)
        if m3 is not None:
            return self._clear(m3.group("x"))
        m4 = re.match(r"^(?:the top of )?(?P<x>.+?) (?:to be |be |is |are )?(?:clear|empty|free|"
                      r"cleared|emptied)(?: of everything| of things)?$", rest)
        if m4 is not None:  # "I need the top of the yellow block clear"
            return self._clear(m4.group("x"))
        rest = re.sub(r"\b(?:ended|ends|end|ending) up\b", "", COPULA.sub("", rest))
        rest = " ".join(rest.split())
        return self._relations(rest)

    def _relations(self, rest: str) -> GoalIntent | None:
        """ "A on B and C on D", "all the red blocks in zone 1", "A to B"."""
        rest = re.sub(r"^(?:the )?(?:both|all) of ", "", rest)
        clauses = re.split(r",? and (?=(?:then )?(?:the |a |all |it\b|every |both ))", rest)
        if len(clauses) == 1 or not all(has_relation(x) for x in clauses):
            clauses = [rest]
        literals: list[Literal] = []
        for clause in clauses:
            found = self._placement(clause)
            if found is None:
                return None
            literals += found
        return GoalIntent(Goal(tuple(literals))) if literals else None

    def _placement(self, clause: str) -> list[Literal] | None:
        """ "A on B": every split point is tried (A or B may hold "on" themselves); the
        first that resolves wins, else the most telling error is reported."""
        clause = source_as_relation(clause, self.r, keep_destination=True)
        self._it = self.r.context.last
        errors: list[tuple[bool, ParseError]] = []
        words = clause.split()
        for i, w in enumerate(words):
            if w not in _PLACE_PREPS or i == 0 or i == len(words) - 1 or \
                    words[i - 1] in ("closest", "nearest", "next", "close", "near"):
                continue  # "the snack closest to the bottle": "to" belongs to the noun
            a_words = words[:i]
            while len(a_words) > 1 and a_words[-1] in PARTICLES and a_words[-2] != "the":
                a_words = a_words[:-1]
            a_text, b_text = " ".join(a_words), " ".join(words[i + 1:])
            if not a_text or len(a_words) > 1 and a_words[-1] in ("that", "which", "who", "is",
                                                                   "are"):
                continue  # "the block that is | on the table": the clause is not done
            try:
                objs = self._many(a_text)
                target = self._target(b_text, inherit=self.g.object(objs[0]).kind)
                out = self._place_literals(objs, target)
                self._top = objs[-1]
                return out
            except ParseError as exc:
                errors.append((self.place(b_text, ask=False) is not None, exc))
        if errors:
            ambiguous = [e for _, e in errors if e.code is ErrorCode.AMBIGUOUS_REFERENCE]
            raise next((e for placed, e in errors if placed), ambiguous[0] if ambiguous
                       else errors[0][1])
        return None

    def _place_literals(self, objs: list[str], target: Target) -> list[Literal]:
        out = []
        for o in objs:
            if o == target.name:
                raise ParseError(ErrorCode.SAME_OBJECT, o)
            out.append(Literal(self._pred(target.name, "on") if target.is_place else "on",
                               (o, target.name)))
        return out

    def _pred(self, place: str, default: str) -> str:
        """ "in" for zones and areas, "on" for tables, boards and trays."""
        zone_like = place in self.g.zones or (
            place in self.g.regions and self.g.regions[place].kind == "area")
        return "in" if zone_like else default

    # -- phrases ----------------------------------------------------------------------------------
    def _phrase(self, text: str) -> Phrase:
        return parse_phrase(text, self.g)

    def place(self, text: str, ask: bool = True) -> str | None:
        """The place the words name; several fitting places raise a question."""
        found = self.r.places(text)
        if len(found) > 1 and ask:
            raise ParseError(ErrorCode.AMBIGUOUS_REFERENCE, head(text), found, words=text)
        return found[0] if len(found) == 1 else None

    def one(self, text: str, kinds: frozenset[str] = frozenset(),
            inherit: str | None = None) -> str:
        """The one object the words name (of one of `kinds`, when given)."""
        phrase = self._phrase(text)
        try:
            name = self.r.one(phrase, inherit_kind=inherit or self.r.context.last_kind)
        except ReferenceError_ as exc:
            raise ParseError(exc.code, exc.what, exc.candidates, words=text) from None
        if kinds and self.g.object(name).kind not in kinds:
            raise ParseError(ErrorCode.UNKNOWN_OBJECT, f"the {name}")
        return name

    def held_for(self, text: str, need: Precondition) -> str:
        """The object the words name as what an action will hold: one the action's hand
        precondition accepts, else that precondition's code ("wipe it with the cup")."""
        name = self.one(text)
        if self.g.object(name).kind not in need.kinds:
            raise ParseError(need.code, need.thing, words=text, fixed=True)
        return name

    def _many(self, text: str) -> list[str]:
        text = re.sub(r"^(?:both|all|each) of ", "all ", text.strip())
        if text.startswith("any ") and self._phrase(text[4:]).category:
            text = f"all {text[4:]}"  # "move any food to the right table": all of it
        parts = listed(text)
        if len(parts) > 1:
            names: list[str] = []
            kind = None
            for p in reversed(parts):  # "the red and the green block": the kind comes last
                phrase = self._phrase(re.sub(r"^both ", "", p))
                found = self._many_one(phrase, p, kind)
                kind = kind or (self.g.object(found[0]).kind if phrase.kind else None)
                names = found + names
            self.r.context.last_set = names
            self.r.remember(names[-1])
            return names
        return self._many_one(self._phrase(text), text, None)

    def _many_one(self, phrase: Phrase, text: str, kind: str | None) -> list[str]:
        if phrase.quantifier == "the" and not plural(text):
            return [self.one(text, inherit=kind)]
        found = self.r.candidates(phrase, kind)
        if not found:
            raise ParseError(ErrorCode.UNKNOWN_OBJECT, f"the {plain(text)}", words=text)
        if phrase.count and phrase.count != len(found):
            raise ParseError(ErrorCode.AMBIGUOUS_REFERENCE, plain(text), sorted(found),
                             words=text)
        self.r.context.last_set = found
        if found:
            self.r.remember(sorted(found)[-1])
        return sorted(found)

    def _list_of_objects(self, rest: str) -> bool:
        if any(f" {p} " in f" {rest} " for p in _PLACE_PREPS):
            return False
        return len(listed(rest)) >= 2

    def _target(self, text: str, inherit: str | None) -> Target:
        text = re.sub(r" (?:instead|too|as well|again|please|for now)$", "", text.strip())
        if text in ("top", "the top", "top of it", "the top of it", "the top of the stack",
                    "top of the stack", "the top of the tower", "top of the tower"):
            if self._top is None:
                raise ParseError(ErrorCode.UNKNOWN_PLACE, "top")
            return Target(self._top, False)
        place = self.place(text)
        if place is not None:
            return Target(place, True)
        if text in ("it", "that", "that one", "this one") and self._it in self.g.objects():
            return Target(self._it, False)
        if text in ("itself", "it self", "the same one", "the same block"):
            raise ParseError(ErrorCode.SAME_OBJECT, self.r.context.last or "it")
        phrase = self._phrase(text)
        if not (phrase.name or phrase.colors or phrase.kind or phrase.generic or phrase.pronoun
                or phrase.category or phrase.extremes or phrase.ordinal):
            raise ParseError(ErrorCode.UNKNOWN_PLACE, text)
        try:
            return Target(self.r.one(phrase, inherit_kind=inherit), False)
        except ReferenceError_ as exc:
            known = phrase.name or phrase.kind or any(c in COLORS for c in phrase.colors)
            if exc.code is ErrorCode.UNKNOWN_OBJECT and not known:
                raise ParseError(ErrorCode.UNKNOWN_PLACE, text) from None
            raise ParseError(exc.code, exc.what, exc.candidates, words=text) from None

    def main_table(self) -> str:
        """The largest table: where "put it down" puts things."""
        tables = sorted((r for r in self.g.regions.values() if r.kind == "table"),
                        key=lambda r: -r.size[0] * r.size[1])
        if not tables:
            raise ParseError(ErrorCode.UNKNOWN_PLACE, "table")
        return tables[0].name
