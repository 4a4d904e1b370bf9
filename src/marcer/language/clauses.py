"""A command's clauses: where one action ends and the next begins ("..., then ...", "and after
that", "and <verb> ..."), and how their intents combine into one."""

from __future__ import annotations

import re

from marcer.actions import Action
from marcer.language.intents import ActionsIntent, GoalIntent, Intent
from marcer.language.phrases import several
from marcer.language.verbs import Frame, starts_command, verb_at
from marcer.planning.goals import Goal, Literal

SEQUENCE = re.compile(r"(?:,\s*|\s)(?:and )?(?:then|after that|afterwards|after which|"
                       r"once that is done|once you are done|when you are done(?: with that)?|"
                       r"and when you are done(?: with that)?|once done|and finally|finally|"
                       r"followed by|and also|and last|lastly|next(?! to\b))(?:,\s*|\s)")
OPENERS = re.compile(r"^(?:and |then |first |firstly |next |finally |lastly |also |start by |"
                      r"to start |begin by |after that |afterwards )+")

PICK_TOO = frozenset({"take", "get", "bring", "fetch", "lift", "carry", "grab"})
"""Placement verbs that mean a pick when no destination fits ("take the one on top")."""


def split_clauses(text: str) -> list[str]:
    """Sequence clauses: "..., then ...", "and after that", "and <verb> ...", ", <verb> ..."."""
    parts = [p for p in SEQUENCE.split(f" {text} ") if p and p.strip(" ,")]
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


def combine(steps: list[GoalIntent | ActionsIntent]) -> Intent:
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


PICK_TAIL = re.compile(r" (?:up|back|again|away)$")
"""Words that end a pick's object phrase and add nothing ("pick the mug up again")."""


def moves_it(clause: str) -> bool:
    """Whether the clause puts "it" somewhere ("and put it on the counter")."""
    words = OPENERS.sub("", clause).split()
    found = verb_at(words)
    return found is not None and found[0].frame in (Frame.PLACE, Frame.PUT_DOWN) and \
        words[found[1]:found[1] + 1] in (["it"], ["them"], ["that"], ["this"])


def put_what_was_taken(clauses: list[str]) -> list[str]:
    """ "pick up the mug and the bowl and put them on the tray" is one placement of both: the
    hand cannot hold them together, but the person only said how to carry them."""
    out: list[str] = []
    for c in clauses:
        several = _several_taken(out[-1]) if out and moves_it(c) else None
        if several is None:
            out.append(c)
            continue
        words = OPENERS.sub("", c).split()
        found = verb_at(words)
        assert found is not None  # moves_it found the verb
        out[-1] = " ".join([*words[:found[1]], several, *words[found[1] + 1:]])
    return out


def _several_taken(clause: str) -> str | None:
    """The objects a pick clause names, when it names several ("grab the mug and the bowl")."""
    words = OPENERS.sub("", clause).split()
    found = verb_at(words)
    if found is None or not (found[0].frame is Frame.PICK or found[0].words in PICK_TOO):
        return None
    objects = PICK_TAIL.sub("", " ".join(words[found[1]:]))
    return objects if several(objects) else None
