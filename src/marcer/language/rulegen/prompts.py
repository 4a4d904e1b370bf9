"""What the LLM is told: the scene as text (ContextBuilder) and each stage's prompt
(PromptBuilder), with examples chosen for the trigger class found in stage (a)."""

from __future__ import annotations

import json
from typing import Any

from marcer.rules.sandbox import API
from marcer.scene.graph import SceneGraph

TRIGGER_SCHEMA: dict[str, Any] = {
    "type": "object",
    "properties": {
        "class": {"type": "string", "enum": ["none", "time", "zone", "zone_time"]},
        "where": {"type": ["string", "null"]},
        "what": {"type": ["string", "null"]},
        "category": {"type": ["string", "null"]},
        "seconds": {"type": ["number", "null"]},
        "after_s": {"type": ["number", "null"]},
        "every_s": {"type": ["number", "null"]},
        "at": {"type": ["string", "null"]},
        "actions_text": {"type": "string"},
    },
    "required": ["class", "actions_text"],
}
PROGRAM_SCHEMA: dict[str, Any] = {"type": "object", "properties": {"source": {"type": "string"}},
                                  "required": ["source"]}
DESCRIPTION_SCHEMA: dict[str, Any] = {"type": "object",
                                      "properties": {"description": {"type": "string"}},
                                      "required": ["description"]}

_TRIGGER_EXAMPLES = [
    ("put the mustard on the bottom shelf",
     {"class": "none", "actions_text": "put the mustard on the bottom shelf"}),
    ("when the cheezit is in zone 1, move it to the top shelf",
     {"class": "zone", "where": "zone 1", "what": "cheezit",
      "actions_text": "move it to the top shelf"}),
    ("in 2 minutes put the glass on the top shelf",
     {"class": "time", "after_s": 120, "actions_text": "put the glass on the top shelf"}),
    ("every day at 9 am put the glass on the top shelf",
     {"class": "time", "at": "09:00", "actions_text": "put the glass on the top shelf"}),
    ("when the pringles has been on the left table for 5 minutes, put it in zone 2",
     {"class": "zone_time", "where": "left table", "what": "pringles", "seconds": 300,
      "actions_text": "put it in zone 2"}),
    ("wave at me", {"class": "none", "actions_text": "wave at me"}),
]
"""Stage (a)'s examples: each trigger class, and commands with none (they run at once), each
key in the order the GBNF grammar writes it."""
_PROGRAMS = {
    "zone": ("when the cheezit is in zone 1, move it to the top shelf",
             "def cheezit_to_top_shelf(self):\n    if self.check_condition():\n"
             "        self.pick('cheezit')\n        self.place('top shelf')\n    self.done()\n"),
    "zone_time": ("when something has been in the dish area for 10 seconds, put it on the top "
                  "shelf",
                  "def dish_area_to_top_shelf(self):\n    for obj in self.objects_in('dish area'):"
                  "\n        self.pick(obj)\n        self.place('top shelf')\n    self.done()\n"),
    "time": ("in 2 minutes put the glass on the top shelf",
             "def glass_to_top_shelf(self):\n    self.pick('glass')\n"
             "    self.place('top shelf')\n    self.done()\n"),
    "none": ("put the mustard on the bottom shelf",
             "def mustard_to_bottom_shelf(self):\n    self.pick('mustard')\n"
             "    self.place('bottom shelf')\n    self.done()\n"),
}
"""Stage (b)'s example for each trigger class, (what was said, its program); "none" is a
command run at once."""


class ContextBuilder:
    """The scene graph as short text: objects, surfaces, boards, zones, relations, the hand."""

    def __init__(self, graph: SceneGraph):
        self.graph = graph

    def build(self) -> str:
        """One paragraph per kind of thing, in the words people use."""
        g = self.graph
        lines = ["Objects:"]
        for name in g.objects():
            o = g.object(name)
            cats = f", categories: {', '.join(o.categories)}" if o.categories else ""
            lines.append(f"- {name} ({o.color} {o.kind}{cats}) on {g.support_of(name)}")
        lines.append("Surfaces and shelf boards: " + ", ".join(
            s for s in g.surfaces() if s not in g.layout.shelves))
        lines.append("Zones: " + (", ".join(g.zones) or "none"))
        lines.append(f"The robot holds: {g.held() or 'nothing'}")
        return "\n".join(lines)


class PromptBuilder:
    """Chat messages for each stage."""

    def __init__(self, context: str):
        self.context = context

    def trigger(self, utterance: str) -> list[dict[str, str]]:
        """Stage (a): classify the trigger and split off the action words."""
        shots = [m for u, j in _TRIGGER_EXAMPLES for m in (
            {"role": "user", "content": f"Command: {u}"},
            {"role": "assistant", "content": json.dumps(j)})]
        return [{"role": "system", "content":
                 "You turn a person's request to a robot into a trigger-action rule. Trigger "
                 "classes: none (a command to do now, with no condition), time (after_s "
                 "delay, every_s period or at HH:MM), zone (an object enters a zone, area or "
                 "surface), zone_time (it stays there for seconds). Answer with JSON only.\n"
                 + self.context}, *shots, {"role": "user", "content": f"Command: {utterance}"}]

    def program(self, utterance: str, trigger: dict[str, Any]) -> list[dict[str, str]]:
        """Stage (b): the rule program, with an example of the same trigger class."""
        said, example = _PROGRAMS.get(str(trigger.get("class")), _PROGRAMS["time"])
        shown = dict(_TRIGGER_EXAMPLES).get(said, {"class": trigger.get("class")})
        return [{"role": "system", "content":
                 "Write the rule as one Python function taking self. Use only if, for, and, "
                 "or, not, comparisons, string literals and these calls on self: "
                 f"{', '.join(sorted(API))}. Pick before place; after pour, place the container "
                 "back. End with self.done(). A rule with trigger none is done at once. "
                 "Answer with JSON {\"source\": ...} only.\n" + self.context},
                {"role": "user", "content": f"Rule: {said}\nTrigger: {json.dumps(shown)}"},
                {"role": "assistant", "content": json.dumps({"source": example})},
                {"role": "user", "content":
                 f"Rule: {utterance}\nTrigger: {json.dumps(trigger)}"}]

    def description(self, utterance: str, source: str) -> list[dict[str, str]]:
        """Stage (c): one sentence for the person to approve."""
        return [{"role": "system", "content":
                 "Describe the rule in one short sentence that starts with the trigger and "
                 "says what the robot will do, e.g. \"When the cheezit is in zone 1, I will "
                 "move it to the top shelf.\" Answer with JSON {\"description\": ...} only."},
                {"role": "user", "content": f"Rule: {utterance}\nProgram:\n{source}\nJSON:"}]
