"""Stage (a) of rule generation, grammar backend: which of MARCER's four trigger classes.

Finds the trigger wherever it stands in the sentence (before, after or inside the action)
and splits it from the action words: "when the cheezit is in zone 1, move it to the top
shelf", "move it to the top shelf whenever the cheezit shows up in zone 1", "in a quarter of
an hour wipe the table", "if the cup remains in zone 1 for 30 seconds, ...". Times and
durations come from `language.timeexpr`, places and objects from the resolver.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from marcer.language.lexicon import KIND_WORDS
from marcer.language.patterns import DECLARE_LEAD
from marcer.language.reference import Resolver, parse_phrase
from marcer.language.timeexpr import TimeSpan, find_duration, scan
from marcer.language.verbs import starts_command
from marcer.rules.model import NoTrigger, TimeTrigger, Trigger, ZoneTimeTrigger, ZoneTrigger
from marcer.scene.graph import SceneGraph

_MARKERS = ("as soon as", "each time", "every time", "any time", "the moment", "the minute",
            "the second", "whenever", "anytime", "when", "if", "once", "in case", "after",
            "should")
_WHO = (r"(?:i|you|someone|somebody|anyone|anybody|a person|people|we|they|he|she|the user|"
        r"a user)")
_PUT = (r"(?:put|puts|place|places|drop|drops|leave|leaves|set|sets|move|moves|bring|brings|"
        r"stick|sticks|pop|pops|have put|has put|am putting|is putting|put down|set down|"
        r"slide|slides|carry|carries|lay|lays|dump|dumps|return|returns|throw|throws|toss|"
        r"tosses)")
_SUBJECT_LEAD = re.compile(rf"^(?:there (?:is|are|has been|have been|is still|are still)|"
                           rf"{_WHO} (?:ever )?{_PUT}|{_WHO} (?:see|sees|find|finds|notice|"
                           rf"notices|spot|spots|detect|detects)|you (?:can )?(?:see|find|"
                           rf"notice|spot|detect))\s+")
_VERBISH = frozenset({"is", "are", "gets", "get", "goes", "go", "lands", "land", "appears",
                      "appear", "enters", "enter", "shows", "show", "up", "ends", "end",
                      "turns", "turn", "arrives", "arrive", "put", "placed", "left", "moved",
                      "dropped", "set", "been", "has", "have", "had", "sits", "sit", "sat",
                      "stays", "stay", "stayed", "remains", "remain", "remained", "still",
                      "sitting", "standing", "stands", "stood", "rests", "resting", "rested",
                      "lying", "lies", "comes", "come", "was", "were", "being", "getting",
                      "ever", "back", "found", "seen", "detected", "spotted", "kept",
                      "down", "again", "there", "anywhere", "somewhere", "inside", "winds",
                      "wound", "pops", "popped", "turned", "hit", "hits", "reach", "reaches",
                      "reached", "spent", "spends", "spend", "waited", "waits", "lingers",
                      "lingered", "entered", "gone"})
_ANY_WORDS = frozenset({"something", "anything", "an object", "any object", "a thing",
                        "anything at all", "stuff", "things", "objects", "any thing",
                        "some object", "an item", "any item", "something new", "whatever",
                        "any objects", "items", "any of the objects", "an object at all",
                        "anything else", "any"})
_PRONOUNS = frozenset({"it", "they", "them", "that", "this", "he", "she"})
_NOW = re.compile(r"^(?:right now|now|immediately|once now|just once)(?:,|) (?P<act>.+)$")
_JOINERS = re.compile(r"^(?:,\s*|then\s+|and\s+|so\s+|please\s+|robot\s+)+|(?:\s*,|\s+and|"
                      r"\s+then|\s+please)+$")


@dataclass(frozen=True)
class TriggerParse:
    """The trigger and the words of the actions."""

    trigger: Trigger
    action_text: str
    subject: str | None = None
    """The object the trigger is about, for "it" in the actions."""
    subject_is_pronoun: bool = False
    """The trigger said "it" ("... whenever it shows up in zone 1"): the subject is the
    object the action names."""


def _tokens(text: str) -> list[str]:
    return text.replace(",", " , ").split()


def _join(tokens: list[str]) -> str:
    return _JOINERS.sub("", " ".join(tokens).replace(" ,", ",")).strip(" ,")


def time_trigger(span: TimeSpan) -> TimeTrigger | None:
    """The TimeTrigger a delay, period or clock span means (None for a bare duration)."""
    if span.kind == "delay" and span.seconds is not None:
        return TimeTrigger(after_s=span.seconds)
    if span.kind == "period" and span.seconds:
        return TimeTrigger(every_s=span.seconds)
    if span.kind == "clock" and span.at is not None:
        return TimeTrigger(at=span.at, weekdays=span.weekdays)
    return None


class TriggerClassifier:
    """Recognises the trigger of a rule utterance over a scene's places."""

    def __init__(self, graph: SceneGraph, resolver: Resolver):
        self.graph, self.resolver = graph, resolver

    def classify(self, text: str) -> TriggerParse | None:
        """The trigger and action words, or None when the utterance is not a rule."""
        text = re.sub(r"\b(?:once|one time) (?:an?|per|each|every) (second|minute|hour|day)\b",
                      r"every \1", text)
        text = re.sub(r"\bevery (minute|hour) and a half\b", r"every one and a half \1s", text)
        toks = _tokens(text)
        spans = scan(toks)
        found = self._zone(toks, spans)
        if found is not None:
            return found
        for span in spans:
            trigger = time_trigger(span)
            if trigger is None:
                continue
            action = _join(toks[:span.start] + [","] + toks[span.end:])
            if action:
                return TriggerParse(trigger, action)
        m = _NOW.match(text)
        return TriggerParse(NoTrigger(), m.group("act")) if m else None

    # -- zone and dwell -------------------------------------------------------------------------
    def _zone(self, toks: list[str], spans: list[TimeSpan]) -> TriggerParse | None:
        starts = {s.start for s in spans if s.kind != "duration"}
        for i in range(len(toks)):
            if i in starts:
                continue
            marker = next((m for m in _MARKERS if toks[i:i + len(m.split())] == m.split()),
                          None)
            if marker is None:
                continue
            body = i + len(marker.split())
            rest = " ".join(toks[body:])
            if marker == "after" and not re.match(
                    rf"^(?:{_WHO} |.+? (?:has|have) (?:been|sat|stayed|remained|rested) )", rest):
                continue  # "after 2 minutes" is a delay; "after I put ..." a zone trigger
            if marker == "should" and i > 0:
                continue  # only "should the lemon ever ..., ..." opens a condition
            if re.match(r"^(?:you are|you have|that is|it is|you|this is|i am) (?:done|"
                        r"finished|through|ready)\b", rest):
                continue  # "when you are done with that, ...": a sequence, not a trigger
            found = self._split(toks, i, body)
            if found is not None:
                return found
        return None

    def _split(self, toks: list[str], i: int, body: int) -> TriggerParse | None:
        """The trigger clause from `body` and the action around it."""
        before = toks[:i]
        ends = [k for k in range(body + 1, len(toks) + 1)
                if k == len(toks) or toks[k] == "," or toks[k] == "then"
                or starts_command(toks[k:]) or DECLARE_LEAD.match(" ".join(toks[k:]))]
        for k in ends:
            clause = [t for t in toks[body:k] if t != ","]
            after = toks[k:]
            action_toks = before + [","] + after if before and after else before or after
            parsed = self._clause(clause)
            if parsed is None:
                continue
            where, subject, seconds = parsed
            action = _join(action_toks)
            wait = _leading_wait(action)
            if wait is not None:
                seconds, action = wait
            if not action:
                continue
            what, category, pronoun = self._subject(subject)
            trigger: ZoneTrigger = ZoneTimeTrigger(where=where, what=what, category=category,
                                                   seconds=seconds) if seconds is not None \
                else ZoneTrigger(where=where, what=what, category=category)
            return TriggerParse(trigger, action, what, pronoun)
        return None

    def _clause(self, words: list[str]) -> tuple[str, str, float | None] | None:
        """(place, subject words, dwell seconds) of "the mug is in zone 2 for 10 seconds"."""
        seconds = None
        for span in scan(words):
            if span.kind in ("duration", "delay") and span.seconds is not None:
                seconds = span.seconds
                words = words[:span.start] + words[span.end:]
                break
        else:
            bare = find_duration(words)  # said without "for": "has spent two minutes in"
            if bare is not None:
                seconds, i, j = bare
                words = words[:i] + words[j:]
        while words and words[-1] in ("again", "now", "anymore", "please", "still", "or",
                                      "longer", "more", "so"):
            words = words[:-1]
        for j in range(len(words) - 1, -1, -1):
            if words[j] not in ("in", "on", "at", "into", "onto", "inside", "to", "within",
                                "hit", "hits", "reach", "reaches", "enter", "enters"):
                continue
            where = self._place(" ".join(words[j + 1:]))
            if where is None:
                continue
            subject = words[:j]
            text = _SUBJECT_LEAD.sub("", " ".join(subject) + " ").strip()
            subject = text.split()
            while subject and subject[-1] in _VERBISH:
                subject = subject[:-1]
            return where, " ".join(subject), seconds
        return None

    def _place(self, text: str) -> str | None:
        found = self.resolver.places(text)
        return found[0] if len(found) == 1 else None

    def _kind_subject(self, words: str, w: str) -> tuple[str | None, str | None, bool] | None:
        """ "a bottle" is any bottle (even where one object is named "bottle"); "the can" is
        the one can there is, else any can; a name is that object."""
        indefinite = re.match(r"^(?:a|an|any|some|one of the|any of the) ", words)
        if indefinite and w in KIND_WORDS:
            return None, KIND_WORDS[w], False
        name = self.graph.resolve(w)
        if name is not None and name in self.graph.objects():
            return name, None, False
        kind = KIND_WORDS.get(w)
        if kind is None:
            return None
        found = self.graph.objects(kind=kind)
        if indefinite or len(found) != 1:
            return None, kind, False
        return found[0], None, False

    def _subject(self, words: str) -> tuple[str | None, str | None, bool]:
        """(object name, category, pronoun?) of the trigger's subject; (None, None) for
        anything."""
        w = re.sub(r"^(?:the|a|an|any|some|my|your|one of the|any of the) ", "", words.strip())
        if not w or words.strip() in _ANY_WORDS or w in _ANY_WORDS:
            return None, None, False
        if w in _PRONOUNS:
            return None, None, True
        by_kind = self._kind_subject(words.strip(), w)
        if by_kind is not None:
            return by_kind
        phrase = parse_phrase(words, self.graph)
        if phrase.name:
            return phrase.name, None, False
        if phrase.category:
            return None, phrase.category, False
        if phrase.kind and not phrase.colors:
            return None, phrase.kind, False
        found = self.resolver.candidates(phrase)
        if len(found) == 1:
            return found[0], None, False
        if phrase.colors and len(phrase.colors) == 1:
            return None, phrase.colors[0], False
        return None, (phrase.kind or None), False


def _leading_wait(action: str) -> tuple[float, str] | None:
    """ "wait 10 seconds and then put it ..." at the start of the action: a dwell."""
    toks = _tokens(action)
    for span in scan(toks):
        if span.start == 0 and span.kind == "delay" and span.seconds is not None and \
                toks[0] == "wait":
            return span.seconds, _join(toks[span.end:])
    return None
