"""Rule generation in MARCER's three stages: trigger, program, description.

The grammar backend does each stage with rules over the scene's vocabulary; the LLM
backend (`language.llm`) does them with prompts. Either way every draft is validated by
the rules sandbox before it is shown.
"""

from __future__ import annotations

import logging
import re

from marcer.errors import ErrorCode
from marcer.language.failures import ParseError
from marcer.language.intents import RuleDraftIntent
from marcer.language.reference import Resolver, parse_phrase
from marcer.language.rulegen.describe import describe
from marcer.language.rulegen.program import (
    LoopSource,
    build_program,
    loop_source,
    parse_actions,
)
from marcer.language.rulegen.trigger import TriggerClassifier, TriggerParse, time_trigger
from marcer.language.timeexpr import scan
from marcer.rules import Rule, UnsafeRuleError, run, validate
from marcer.rules.model import TimeTrigger, ZoneTimeTrigger, ZoneTrigger
from marcer.scene.graph import SceneGraph

__all__ = ["draft_rule", "finish_draft", "revise_draft"]
log = logging.getLogger("marcer.language")


def finish_draft(parse: TriggerParse, utterance: str, graph: SceneGraph,
                 resolver: Resolver, loop: LoopSource | None = None) -> RuleDraftIntent:
    """Stages (b) and (c) from a classified trigger; the sandbox checks the program."""
    if parse.subject_is_pronoun and isinstance(parse.trigger, ZoneTrigger):
        parse = _subject_from_action(parse, graph, resolver)
    looped = loop_source(parse.action_text, graph, resolver)
    words = looped[1] if looped else parse.action_text
    loop = looped[0] if looped else loop
    subject = None if loop else parse.subject
    actions, stand_in = parse_actions(words, graph, resolver, subject)
    if not actions:  # "when the cup is in zone 1 then": a rule that would do nothing
        raise ParseError(ErrorCode.NOT_UNDERSTOOD, parse.action_text)
    program = build_program(parse.trigger, actions, stand_in, subject, loop)
    try:
        checked = validate(program.source)
    except UnsafeRuleError as exc:
        _refused(program.name, exc.reason)
        raise ParseError(ErrorCode.UNSAFE_RULE, exc.reason) from None
    preview = run(checked, graph, parse.trigger)
    if preview.refusal is not None:
        _refused(program.name, preview.refusal.detail)
        raise ParseError(ErrorCode.UNSAFE_RULE, preview.refusal.detail)
    where = getattr(parse.trigger, "where", "")
    on_surface = where in graph.layout.shelves or (
        where in graph.regions and graph.regions[where].kind != "area")
    them = _loop_words(loop, graph) if loop and not isinstance(parse.trigger, ZoneTrigger) \
        else None
    text = describe(parse.trigger, program.actions, subject, on_surface=on_surface, them=them)
    used = program.loop
    loop_json = {"place": used.place, "category": used.category} if used else None
    rule = Rule(program.name, parse.trigger, source=program.source, actions=program.actions,
                utterance=utterance, description=text,
                extra={"subject": subject, "action_text": words, "loop": loop_json})
    return RuleDraftIntent(parse.trigger.to_json(), program.actions, program.source, text,
                           program.name, utterance, rule)


def _refused(rule: str, reason: str) -> None:
    log.warning("rule draft %s: program refused by the sandbox (%s): %s", rule,
                ErrorCode.UNSAFE_RULE.value, reason,
                extra={"rule": rule, "code": ErrorCode.UNSAFE_RULE})


def _subject_from_action(parse: TriggerParse, graph: SceneGraph,
                         resolver: Resolver) -> TriggerParse:
    """ "move the cheezit to the top shelf whenever it shows up in zone 1": "it" in the
    trigger is the object the action moves; "move fruit to the tray any time it shows up in
    zone 2": any object of the kind or category the action names."""
    several = _moved_kind(parse.action_text, graph)
    if several is not None:
        category, action = several
        t = parse.trigger
        assert isinstance(t, ZoneTrigger)
        trigger = ZoneTimeTrigger(where=t.where, category=category, seconds=t.seconds) \
            if isinstance(t, ZoneTimeTrigger) else ZoneTrigger(where=t.where, category=category)
        return TriggerParse(trigger, action)
    actions, _ = parse_actions(parse.action_text, graph, Resolver(graph), None)
    named = next((a.target for a in actions if a.op == "pick" and a.target in graph.objects()),
                 None)
    if named is None:
        return parse
    t = parse.trigger
    assert isinstance(t, ZoneTrigger)
    trigger = ZoneTimeTrigger(where=t.where, what=named, seconds=t.seconds) \
        if isinstance(t, ZoneTimeTrigger) else ZoneTrigger(where=t.where, what=named)
    return TriggerParse(trigger, parse.action_text, named)


_MOVE_WHAT = re.compile(r"^(?P<verb>(?:pick up|\w+)) (?P<what>.+?) (?P<rest>(?:on|in|to|over to|"
                        r"back to|back on|back in) .+)$")


def _moved_kind(action: str, graph: SceneGraph) -> tuple[str, str] | None:
    """(category or kind, the action with "it") when the action moves every object of a
    kind or category ("move cups to zone 1"), else None."""
    m = _MOVE_WHAT.match(action)
    if m is None:
        return None
    phrase = parse_phrase(m.group("what"), graph)
    group = phrase.category or phrase.kind
    if group is None or phrase.name or phrase.colors or \
            len(Resolver(graph).candidates(phrase)) < 2:
        return None
    return group, f"{m.group('verb')} it {m.group('rest')}"


def _loop_words(loop: LoopSource, graph: SceneGraph) -> str:
    prep = "in" if loop.place in graph.zones or (
        loop.place in graph.regions and graph.regions[loop.place].kind == "area") else "on"
    what = f"every {loop.category}" if loop.category else "everything"
    place = loop.place if loop.place.startswith("zone") else f"the {loop.place}"
    return f"{what} {prep} {place}"


def draft_rule(text: str, raw: str, graph: SceneGraph,
               resolver: Resolver) -> RuleDraftIntent | None:
    """A rule draft for a rule utterance (normalised text), or None when it is not a rule."""
    parse = TriggerClassifier(graph, resolver).classify(text)
    if parse is None:
        return None
    return finish_draft(parse, raw, graph, resolver)


def revise_draft(draft: RuleDraftIntent, feedback: str, graph: SceneGraph,
                 resolver: Resolver) -> RuleDraftIntent | None:
    """The draft changed as the feedback asks ("no, the bottom shelf", "make it every five
    minutes", "use zone 2 instead"), or a new draft for a full new wording; None if unclear."""
    try:
        fresh = draft_rule(feedback, feedback, graph, resolver)
    except ParseError:
        fresh = None  # not a whole new rule: read it as an edit of this one
    if fresh is not None:
        return fresh
    rule: Rule = draft.rule
    extra = dict(rule.extra)
    trigger, action_text = rule.trigger, str(extra.get("action_text", ""))
    subject = extra.get("subject")
    changed = False
    new_trigger = _revised_time(trigger, feedback)
    if new_trigger is not None:
        trigger, changed = new_trigger, True
    for place in _places_named(feedback, resolver):
        if place in graph.zones and isinstance(trigger, ZoneTrigger) and place != trigger.where:
            trigger = _with_where(trigger, place)
            changed = True
        elif place not in graph.zones:
            action_text = _new_destination(action_text, place, resolver)
            changed = True
    if not changed:
        return None
    old_loop = extra.get("loop")
    loop = LoopSource(old_loop["place"], old_loop["category"]) if old_loop else None
    if loop is not None and isinstance(trigger, ZoneTrigger) and \
            isinstance(rule.trigger, ZoneTrigger) and loop.place == rule.trigger.where:
        loop = None  # the loop follows the trigger's own place
    return finish_draft(TriggerParse(trigger, action_text, subject), draft.utterance, graph,
                        resolver, loop)


def _revised_time(trigger: object, feedback: str) -> TimeTrigger | ZoneTimeTrigger | None:
    """The time the feedback names ("make it every five minutes", "for 30 seconds")."""
    for span in scan(feedback.replace(",", " , ").split()):
        if span.kind == "duration" and isinstance(trigger, ZoneTrigger) and span.seconds:
            return ZoneTimeTrigger(where=trigger.where, what=trigger.what,
                                   category=trigger.category, seconds=span.seconds)
        found = time_trigger(span)
        if found is not None:
            return found
    return None


def _places_named(text: str, resolver: Resolver) -> list[str]:
    words = text.replace(",", " ").split()
    found: list[str] = []
    i = 0
    while i < len(words):
        for k in range(min(len(words) - i, 4), 0, -1):
            place = resolver.place(" ".join(words[i:i + k]))
            if place is not None and " ".join(words[i:i + k]) not in ("the", "a"):
                found.append(place)
                i += k - 1
                break
        i += 1
    return found


def _with_where(trigger: ZoneTrigger, place: str) -> ZoneTrigger:
    if isinstance(trigger, ZoneTimeTrigger):
        return ZoneTimeTrigger(where=place, what=trigger.what, category=trigger.category,
                               seconds=trigger.seconds)
    return ZoneTrigger(where=place, what=trigger.what, category=trigger.category)


def _new_destination(action_text: str, place: str, resolver: Resolver) -> str:
    """Replace the last place the action words name with another place."""
    names = _places_named(action_text, resolver)
    if not names:
        return f"{action_text} on the {place}"
    words = action_text.split()
    old = names[-1]
    for k in range(len(words), 0, -1):
        for i in range(len(words) - k, -1, -1):
            if resolver.place(" ".join(words[i:i + k])) == old:
                return " ".join([*words[:i], "the", place, *words[i + k:]])
    return action_text
