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

from marcer.actions import Action
from marcer.errors import ErrorCode
from marcer.language.intents import ActionsIntent, GoalIntent, Intent, StopIntent
from marcer.language.lexicon import COLORS
from marcer.language.queries import parse_query
from marcer.language.reference import Phrase, ReferenceError_, Resolver, parse_phrase
from marcer.language.verbs import PARTICLES, Frame, starts_command, verb_at
from marcer.planning.goals import Goal, Literal

_SEQUENCE = re.compile(r"(?:,\s*|\s)(?:and )?(?:then|after that|afterwards|after which|"
                       r"once that is done|once you are done|when you are done(?: with that)?|"
                       r"and when you are done(?: with that)?|once done|and finally|finally|"
                       r"followed by|and also|and last|lastly|, next)(?:,\s*|\s)")
_OPENERS = re.compile(r"^(?:and |then |first |firstly |next |finally |lastly |also |start by |"
                      r"to start |begin by |after that |afterwards )+")
_DECLARE_LEAD = re.compile(
    r"^(?:(?:i|we) (?:would like|would love|want|need|wish|would prefer|prefer|expect)"
    r"(?: to (?:have|see|get|find))?|(?:my|our|the) (?:goal|aim|plan|wish|idea|task|job) is "
    r"(?:to (?:have|get|see|put|make|place|move)|that|for|having|getting)|make sure(?: that)?|"
    r"ensure(?: that)?|see to it that|check that|it would be (?:nice|great|good|lovely|"
    r"ideal|cool) (?:if|to have|to see)|i would be happy if|let us have|have|let|"
    r"can we have|can we get|could we have|could we get|i would like it if)\s+(?P<rest>.+)$")
_DECLARE_MODAL = re.compile(
    r"^(?P<a>.+?) (?:should|must|needs to|need to|has to|have to|ought to|is to|are to|"
    r"is supposed to|are supposed to|can|could|will|would|goes|go|belongs|belong|lives|live)"
    r"\s+(?P<b>.+)$")
_COPULA = re.compile(r"\b(?:to be|be|is|are|were|was|sitting|standing|resting|lying|placed|"
                     r"put|set|located|positioned|ending up|end up|ends up|ended up|to go|go|"
                     r"goes|to sit|sit|sits|to stay|stay|stays|to rest|rest|rests|stand|"
                     r"stands|to end up|to end|moved|both|all)\s+(?=(?:on|in|at|to)\b)")
_GERUNDS = {"putting": "put", "moving": "move", "placing": "place", "stacking": "stack",
            "taking": "take", "getting": "get", "picking": "pick", "grabbing": "grab",
            "setting": "set", "bringing": "bring", "wiping": "wipe", "pouring": "pour",
            "clearing": "clear", "building": "build", "waving": "wave", "shifting": "shift"}
_PICK_TOO = frozenset({"take", "get", "bring", "fetch", "lift", "carry", "grab"})
"""Placement verbs that mean a pick when no destination fits ("take the one on top")."""
_PLACE_PREPS = ("on", "in", "to", "at", "towards", "toward")
_SOURCE_PREPS = ("off", "from", "out of", "off of")
_TOWER_HEAD = re.compile(r"^(?:me |us )?(?:one |a |an )?(?:tall |big |little |small |single )?"
                         r"(?:tower|stack|pile|column)(?: out)?(?: of| with| from| using)?"
                         r"(?: the)?\s*(?P<list>.*)$")
_POUR = re.compile(r"^(?:out )?(?:some |the |a little |a bit of |a drop of |all the |all )?"
                   r"(?:(?:water|liquid|juice|milk|coffee|tea|drink)s? )?(?:(?:from|out of) "
                   r"(?P<src>.+?) )?(?:in|on) (?P<dst>.+?)(?: (?:from|out of|using|with) "
                   r"(?P<src2>.+))?$")
_POUR_OBJECT = re.compile(r"^(?:out )?(?P<src>.+?) (?:in|on) (?P<dst>.+)$")
_FILL = re.compile(r"^(?:up )?(?P<dst>.+?)(?: (?:with|using) (?:some )?(?:water|liquid|juice|"
                   r"milk|coffee|tea|drink))?(?: (?:from|out of|using|with) (?P<src>.+))?$")
_WIPE = re.compile(r"^(?:down |off |up )?(?P<surface>.+?)(?: (?:with|using) (?P<tool>.+))?$")
_GIVE_WIPE = re.compile(r"^give (?P<surface>.+?) a (?:quick |good |little |proper )?"
                        r"(?:wipe|clean|scrub|wipe down|once over)(?: (?:with|using) "
                        r"(?P<tool>.+))?$")
_USE_SPONGE = re.compile(r"^(?:use|take|grab) (?P<tool>(?:the |a )?sponge) (?:to|and) "
                         r"(?P<rest>.+)$")
_READY = re.compile(r"^(?:go|head|move|return|get|come|drive)(?: back| home)?(?: to)? (?:your |"
                    r"the |its )?(?:home|ready|start|starting|initial|rest|resting|neutral|"
                    r"default|original)(?: pose| position| configuration| spot| point| place)?"
                    r"$|^(?:go|head|come|get) back to where you (?:started|began|were)$")
_WAVE = re.compile(r"^(?:wave|say (?:hi|hello|goodbye|bye)|greet|dance|"
                   r"give (?:me |us |them |everyone )?a (?:little |quick |friendly |big )?wave|"
                   r"do (?:a |the )?(?:little |quick |happy |small )?(?:dance|wave|jig))\b")
_STOP = re.compile(r"^(?:(?:whoa|wait|hold on|no|hey)\s*,?\s*)*(?:stop|halt|freeze|abort|"
                   r"cancel that|cancel|hold it|stop stop)\b(?:\s*(?:it|that|now|moving|"
                   r"right there|right now|what you are doing|everything|immediately|"
                   r"the robot|,))*$")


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
        self._top: str | None = None
        """The object the last clause put on top of something ("... then X on top")."""
        self._it: str | None = None
        """What "it" meant before the clause's own objects were resolved."""

    def parse(self, text: str) -> Intent:
        """The intent of a normalised command, or ParseError."""
        t = " ".join(text.split()).strip(" ,")
        if not t:
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, text)
        if _STOP.match(t):
            return StopIntent()
        query = parse_query(t, self)
        if query is not None:
            return query
        tower = self._tower_sentence(t)
        if tower is not None:
            return tower
        m = re.match(r"^(?P<np>[^,]+), (?P<rest>.+)$", t)
        if m is not None and not starts_command(m.group("np").split()) and \
                starts_command(m.group("rest").split()) and \
                re.search(r"\b(?:it|that|this|them)\b", m.group("rest")):
            self.one(m.group("np"))  # "the juice box, pop that on the tray": "that" is it
            t = m.group("rest")
        steps = [self._clause(c) for c in split_clauses(t)]
        return _combine(steps)

    # -- clauses ------------------------------------------------------------------------------
    def _clause(self, clause: str) -> GoalIntent | ActionsIntent:
        c = _OPENERS.sub("", clause.strip(" ,")).strip(" ,")
        c = re.sub(r" (?:instead|too|as well|again|please|for now|right now|now)$", "", c)
        words = c.split()
        if words and words[0] in _GERUNDS:
            words[0] = _GERUNDS[words[0]]
            c = " ".join(words)
        if not words:
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, clause)
        if _READY.match(c):
            return ActionsIntent((Action("ready"),))
        if _WAVE.match(c):
            return ActionsIntent((Action("wave"),))
        m = _GIVE_WIPE.match(c) or _USE_SPONGE.match(c)
        if m is not None:
            if "rest" in m.groupdict():
                return self._frame(f"{m.group('rest')} with {m.group('tool')}")
            return self._wipe(m.group("surface"), m.group("tool"))
        found = verb_at(words)
        # "make sure the box is on the shelf", "get the mug onto the tray": a verb that
        # also starts a declarative
        declared = self._declarative(c) if found is None or found[0].words in ("get", "make") \
            else None
        if declared is not None:
            return declared
        if found is not None:
            return self._frame(c)
        relations = self._relations(c)
        if relations is not None:
            return relations
        raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)

    def _frame(self, c: str) -> GoalIntent | ActionsIntent:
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
        if frame is Frame.TOWER or (verb.words == "stack" and _TOWER_HEAD.match(rest)
                                    and re.match(r"^(?:me |us )?(?:one |a |an )?\w* ?(?:tower|"
                                                 r"stack|pile)", rest)):
            m = _TOWER_HEAD.match(rest)
            if m is None or not m.group("list"):
                raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)
            return self._tower(m.group("list"))
        if frame is Frame.POUR:
            return self._pour(rest, fill=verb.words.startswith(("fill", "top")))
        if frame is Frame.WIPE:
            m = _WIPE.match(rest)
            if m is None:
                raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)
            return self._wipe(m.group("surface"), m.group("tool"))
        if frame is Frame.CLEAR:
            return self._clear(rest)
        if frame is Frame.UNSTACK:
            return self._unstack(rest)
        return self._move(verb.words, frame, rest, c)

    def _move(self, verb: str, frame: Frame, rest: str, c: str) -> GoalIntent:
        """Placement, pick and put-down frames: where the object goes decides which."""
        if not rest:
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, c)
        if frame is Frame.PUT_DOWN or (frame is Frame.PLACE and re.search(r" down$", rest)):
            return self._put_down(rest)
        if _split_source(rest) is not None and re.search(r" off(?: of)? ", f" {rest} ") and \
                frame in (Frame.PICK, Frame.PLACE) and \
                _source_as_relation(rest, self.r, keep_destination=True) == rest:
            return self._unstack(rest)
        if frame is Frame.PICK:
            return self._pick(rest, prefer_whole=True)
        if verb == "stack" and self._list_of_objects(rest):
            return self._tower(rest)
        try:
            return self._pick(rest, prefer_whole=False)
        except ParseError:
            if verb not in _PICK_TOO:
                raise
            try:
                return self._holding(rest)
            except ParseError:
                pass
            raise

    # -- frames ---------------------------------------------------------------------------------
    def _pick(self, rest: str, prefer_whole: bool) -> GoalIntent:
        """ "grab A" (holding), "take A to B" / "put A on B" (placement), "take A off B"."""
        rest = re.sub(r" (?:up|back|again|away)$", "", rest)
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
        src = _split_source(rest)
        if src is not None and not prefer_whole:
            return self._unstack(rest)
        if first is not None:
            raise first
        return self._holding(rest)

    def _holding(self, rest: str) -> GoalIntent:
        words = _source_as_relation(rest, self.r)
        return GoalIntent(Goal((Literal("holding", (self.one(words),)),)))

    def _put_down(self, rest: str) -> GoalIntent:
        placed = self._relations(rest)
        if placed is not None:
            return placed
        words = re.sub(r" (?:down|there|here)$", "", rest)
        held = self.g.held()
        obj = held if words in ("it", "that", "this", "that one", "this one") and held else \
            self.one(words)
        return GoalIntent(Goal((Literal("on", (obj, self._main_table())),)))

    def _unstack(self, rest: str) -> GoalIntent:
        split = _split_source(rest)
        if split is None:
            obj = self.one(rest)
            support = self.g.support_of(obj)
            if support in self.g.objects():
                return GoalIntent(Goal((Literal("on", (obj, support), negated=True),)))
            return GoalIntent(Goal((Literal("clear", (obj,)),)))
        what, src = split
        place = self.place(src)
        if place is not None:
            objs = self._many(_with_relation(what, "on", src)) if what not in (
                "everything", "all", "anything", "it all") else self.g.supported_by(place)
            return GoalIntent(Goal(tuple(Literal(self._pred(place, "on"), (o, place),
                                                 negated=True) for o in objs)))
        below = self.one(src)
        obj = self.one(_with_relation(what, "on", src)) if what not in ("it", "that") \
            else self.one(what)
        return GoalIntent(Goal((Literal("on", (obj, below), negated=True),)))

    def _clear(self, rest: str) -> GoalIntent:
        rest = re.sub(r"^(?:off |out |away |up )", "", rest)
        split = _split_source(rest)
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

    def _tower_sentence(self, t: str) -> GoalIntent | None:
        """A whole sentence that builds a tower ("build a tower of red, green and blue")."""
        m = re.match(r"^(?:(?:i )?(?:want|would like|need) |(?:build|make|stack|construct|"
                     r"create|assemble|put together|stack up|pile up) )(?:me |us )?(?:one |a |"
                     r"an )?(?:tall |big |little |small |single )?(?:tower|stack|pile|column)"
                     r"\b(?P<rest>.*)$", t)
        if m is None:
            return None
        rest = re.sub(r"^\s*(?:out of|of|with|from|using|:)\s*", "", m.group("rest").strip(" ,:"))
        return self._tower(rest)

    def _tower(self, listing: str) -> GoalIntent:
        """Objects listed bottom first, with "X at the bottom", "X on top", "in the middle"."""
        text = listing.strip(" ,:")
        text = re.sub(r",? (?:in that order|from the bottom up|from bottom to top|bottom up|"
                      r"in this order)\b", "", text)
        reverse = bool(re.search(r"\bfrom (?:the )?top (?:to (?:the )?bottom|down)\b", text))
        text = re.sub(r",? from (?:the )?top (?:to (?:the )?bottom|down)\b", "", text)
        slots: dict[str, str] = {}
        parts: list[str] = []
        for part in re.split(r",|\band\b|\bthen\b|\bwith\b|\bon top of that\b", text):
            p = re.sub(r"^(?:the |then |and )", "", part.strip())
            if not p or p == "the":
                continue
            m = re.fullmatch(r"(?P<x>.+?) (?P<role>at the bottom|as the base|as the bottom|"
                             r"on the bottom|at the base|on top|at the top|as the top|"
                             r"in the middle)", p)
            if m is None:
                parts.append(p)
                continue
            role = m.group("role")
            slots["top" if "top" in role else "middle" if "middle" in role else "bottom"] = \
                m.group("x")
        kind = None
        names: list[str] = []
        fixed = {k: self.one(v, inherit="block") for k, v in slots.items()}
        for p in parts:
            if re.fullmatch(r"(?:all |the )*(?:four |three |two )?(?:blocks|of them)", p):
                continue
            name = self.one(p, inherit=kind or "block")
            kind = self.g.object(name).kind
            if name not in fixed.values():
                names.append(name)
        names = [fixed[k] for k in ("bottom",) if k in fixed] + names + \
            [fixed[k] for k in ("middle", "top") if k in fixed]
        if reverse:
            names.reverse()
        if len(names) < 2:
            raise ParseError(ErrorCode.NOT_UNDERSTOOD, listing)
        if len(set(names)) < len(names):
            raise ParseError(ErrorCode.SAME_OBJECT, names[0])
        lits = [Literal("on", (top, below)) for below, top in zip(names, names[1:], strict=False)]
        return GoalIntent(Goal(tuple(lits)))

    def _pour(self, rest: str, fill: bool) -> ActionsIntent:
        if fill:
            m = _FILL.match(rest)
            src_text, dst = (m.group("src") or "" if m else ""), (m.group("dst") if m else rest)
        else:
            mo = _POUR_OBJECT.match(rest)
            m = None if mo is not None and self._names_object(
                re.sub(r"^(?:some of |some |a little of |a bit of )", "", mo.group("src"))) \
                else _POUR.match(rest)
            if m is not None:
                src_text, dst = (m.group("src") or m.group("src2") or ""), m.group("dst")
                if not src_text and self.r.places(dst) == [] and not self._names_object(dst):
                    m = None
            if m is None:
                m = _POUR_OBJECT.match(rest)
                if m is None:
                    raise ParseError(ErrorCode.NOT_UNDERSTOOD, rest)
                src_text, dst = m.group("src"), m.group("dst")
                src_text = re.sub(r"^(?:some of |some |a little of |a bit of )", "", src_text)
        src_text = re.sub(r"^(?:the )?(?:water|liquid|juice|milk) (?:from|in|out of) ", "",
                          src_text.strip())
        target = self.one(dst, kinds=("cup", "bottle"))  # first: "pour the juice into it"
        source = self.one(src_text, kinds=("bottle", "cup")) if src_text \
            else self._liquid()
        if source == target:
            raise ParseError(ErrorCode.SAME_OBJECT, source)
        home = self.g.support_of(source) or self._main_table()
        return ActionsIntent((Action("pick", source), Action("pour", target),
                              Action("place", home)))

    def _names_object(self, text: str) -> bool:
        """Whether the words name an object (asked without changing what "it" means)."""
        try:
            return bool(self.r.candidates(self._phrase(text)))
        except ReferenceError_:
            return False

    def _liquid(self) -> str:
        full = [o.name for o in self.g.spec.objects if o.contains and o.name in self.g.objects()]
        if len(full) != 1:
            raise ParseError(ErrorCode.AMBIGUOUS_REFERENCE if full else ErrorCode.UNKNOWN_OBJECT,
                             "container", full)
        return full[0]

    def _wipe(self, surface_text: str, tool_text: str | None) -> ActionsIntent:
        surface_text = re.sub(r" (?:down|off|up|clean)$", "", surface_text.strip())
        if tool_text and tool_text.strip() in ("it", "that"):
            tool_text = None
        surface = self.place(surface_text)
        if surface is None:
            raise ParseError(ErrorCode.UNKNOWN_PLACE, surface_text)
        tool = self.one(tool_text or "the sponge", kinds=("sponge",))
        actions = [] if self.g.held() == tool else [Action("pick", tool)]
        return ActionsIntent((*actions, Action("wipe", surface)))

    # -- relations ------------------------------------------------------------------------------
    def _declarative(self, c: str) -> GoalIntent | None:
        m = _DECLARE_LEAD.match(c)
        rest = m.group("rest") if m else None
        if rest is None:
            m2 = _DECLARE_MODAL.match(c)
            if m2 is None or verb_at(c.split()) is not None:
                return None
            rest = f"{m2.group('a')} {m2.group('b')}"
        rest = re.sub(r"^(?:it so that|so that|that) ", "", rest)
        m3 = re.match(r"^nothing (?:is |sits |stays )?(?:sitting |lying |left |resting )?on "
                      r"(?P<x>.+)$", rest)
        if m3 is not None:
            return self._clear(m3.group("x"))
        rest = re.sub(r"\b(?:ended|ends|end|ending) up\b", "", _COPULA.sub("", rest))
        rest = " ".join(rest.split())
        return self._relations(rest)

    def _relations(self, rest: str) -> GoalIntent | None:
        """ "A on B and C on D", "all the red blocks in zone 1", "A to B"."""
        rest = re.sub(r"^(?:the )?(?:both|all) of ", "", rest)
        clauses = re.split(r",? and (?=(?:then )?(?:the |a |all |it\b|every |both ))", rest)
        if len(clauses) == 1 or not all(_has_relation(x) for x in clauses):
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
        clause = _source_as_relation(clause, self.r, keep_destination=True)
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
            if not a_text:
                continue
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
            raise ParseError(ErrorCode.AMBIGUOUS_REFERENCE, _head(text), found, words=text)
        return found[0] if len(found) == 1 else None

    def one(self, text: str, kinds: tuple[str, ...] = (), inherit: str | None = None) -> str:
        phrase = self._phrase(text)
        try:
            name = self.r.one(phrase, inherit_kind=inherit or self.r.context.last_kind)
        except ReferenceError_ as exc:
            raise ParseError(exc.code, exc.what, exc.candidates, words=text) from None
        if kinds and self.g.object(name).kind not in kinds:
            raise ParseError(ErrorCode.NOT_GRASPABLE if kinds == ("sponge",) else
                             ErrorCode.UNKNOWN_OBJECT, f"the {name}")
        return name

    def _many(self, text: str) -> list[str]:
        text = re.sub(r"^(?:both|all|each) of ", "all ", text.strip())
        parts = [p for p in re.split(r",? and |, ", text) if p.strip()]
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
        if phrase.quantifier == "the" and not _plural(text):
            return [self.one(text, inherit=kind)]
        found = self.r.candidates(phrase, kind)
        if not found:
            raise ParseError(ErrorCode.UNKNOWN_OBJECT, f"the {_plain(text)}", words=text)
        if phrase.count and phrase.count != len(found):
            raise ParseError(ErrorCode.AMBIGUOUS_REFERENCE, _plain(text), sorted(found),
                             words=text)
        self.r.context.last_set = found
        if found:
            self.r.remember(sorted(found)[-1])
        return sorted(found)

    def _list_of_objects(self, rest: str) -> bool:
        if any(f" {p} " in f" {rest} " for p in _PLACE_PREPS):
            return False
        return len([p for p in re.split(r",? and |, ", rest) if p.strip()]) >= 2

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

    def _main_table(self) -> str:
        tables = sorted((r for r in self.g.regions.values() if r.kind == "table"),
                        key=lambda r: -r.size[0] * r.size[1])
        if not tables:
            raise ParseError(ErrorCode.UNKNOWN_PLACE, "table")
        return tables[0].name


def split_clauses(text: str) -> list[str]:
    """Sequence clauses: "..., then ...", "and after that", "and <verb> ...", ", <verb> ..."."""
    parts = [p for p in _SEQUENCE.split(f" {text} ") if p and p.strip(" ,")]
    out: list[str] = []
    for part in parts:
        words = part.strip(" ,").split()
        start = 0
        for i in range(1, len(words)):
            prev = words[i - 1]
            said = words[start:i - 1] if prev in ("and", ",") else words[start:i]
            if (prev in ("and", ",") or prev.endswith(",")) and starts_command(words[i:]) \
                    and len(said) >= 2:  # a verb and something after it
                out.append(" ".join(words[start:i]).rstrip(" ,").removesuffix(" and"))
                start = i
        out.append(" ".join(words[start:]))
    return [o.strip(" ,") for o in out if o.strip(" ,")]


def _combine(steps: list[GoalIntent | ActionsIntent]) -> Intent:
    """One goal when every clause is a placement; otherwise actions, each goal an `achieve`."""
    if len(steps) == 1:
        return steps[0]
    if all(isinstance(s, GoalIntent) for s in steps):
        lits: list[Literal] = []
        for s in steps:
            assert isinstance(s, GoalIntent)
            lits += [lit for lit in s.goal.literals if lit not in lits]
        placed = {lit.args[0] for lit in lits if lit.predicate in ("on", "in") and lit.args}
        # "grab the glass and put it on the shelf": holding it is a step, not the goal
        lits = [lit for lit in lits if not (lit.predicate == "holding" and lit.args[0] in placed)]
        return GoalIntent(Goal(tuple(lits)))
    actions: list[Action] = []
    for i, s in enumerate(steps):
        if isinstance(s, GoalIntent):
            nxt = steps[i + 1] if i + 1 < len(steps) else None
            held = [lit.args[0] for lit in s.goal.literals if lit.predicate == "holding"]
            if held and isinstance(nxt, ActionsIntent) and nxt.actions and \
                    nxt.actions[0] == Action("pick", held[0]):
                continue  # "grab the sponge and wipe the table": the wipe picks it
            actions.append(Action("achieve", goal=s.goal))
        else:
            actions += s.actions
    return ActionsIntent(tuple(actions))


def _split_source(rest: str) -> tuple[str, str] | None:
    """ "A off B" / "A from B" → (A, B)."""
    m = re.match(r"^(?P<a>.+?) (?:off of|off|from|out of|away from)(?: the top of)? (?P<b>.+)$",
                 rest)
    return None if m is None else (m.group("a"), m.group("b"))


def _source_as_relation(text: str, resolver: Resolver, keep_destination: bool = False) -> str:
    """ "the block from the yellow one to the table" → "the block on the yellow one to ...":
    a source phrase identifies the object, as a support relation."""
    m = re.match(r"^(?P<a>.+?) (?:from|off of|off|out of) (?P<b>.+?)(?: and)?(?P<dest> (?:on|in|"
                 r"to|at) .+)?$", text)
    if m is None or (keep_destination and not m.group("dest")):
        return text
    b = m.group("b")
    if b in ("me", "you", "us", "the robot", "yourself", "here", "there"):
        return text
    places = resolver.places(b)
    rel = "in" if places and (places[0] in resolver.graph.zones) else "on"
    return f"{m.group('a')} {rel} {b}{m.group('dest') or ''}"


def _with_relation(what: str, rel: str, other: str) -> str:
    if what in ("it", "that", "this", "them"):
        return what
    return f"{what} {rel} {other}"


def _has_relation(clause: str) -> bool:
    return re.search(r"\s(on|in|to)\s", f" {clause} ") is not None


def _head(text: str) -> str:
    words = [w for w in text.split() if w not in ("the", "a", "an", "this", "that", "my")]
    return " ".join(words) or "place"


def _plain(text: str) -> str:
    words = [w for w in text.lower().split() if w not in ("the", "a", "an", "all", "every",
                                                           "each", "both", "of")]
    return " ".join(words) or "object"


def _plural(text: str) -> bool:
    words = text.lower().split()
    return any(w in ("all", "every", "both", "each", "everything", "anything") for w in words) \
        or any(w.endswith("s") and w[:-1] in ("block", "box", "cup", "bottle", "sponge",
                                              "cylinder", "object", "thing", "item", "can",
                                              "one", "brick", "cube", "mug", "snack")
               for w in words) or any(w.endswith("es") and w[:-2] in ("box",) for w in words)
