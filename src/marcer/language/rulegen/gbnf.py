"""llama.cpp GBNF grammars for the three LLM stages, over one scene's names.

A server that takes a `grammar` (llama.cpp's server, llama-cpp-python's) can then only
write JSON of the stage's shape, and only names that are in the scene: a trigger over its
places and objects, a program that picks before it places, a one-sentence description.
The grammar narrows what the model may say; it does not replace the checks: every program
still goes through the sandbox and the scene check before it is offered.
"""

from __future__ import annotations

import re

from marcer.actions import specs
from marcer.scene.graph import SceneGraph

_SAFE_NAME = re.compile(r"^[a-z0-9][a-z0-9 _-]*$")
"""Names that need no escaping inside a Python literal inside a JSON string."""
_TEXT = r'[^"\\\n]'
"""One character of a JSON string with no escapes."""


def _lit(text: str) -> str:
    """A GBNF literal that matches exactly `text`."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{escaped}"'


def _src(text: str) -> str:
    """A GBNF literal for program text inside a JSON string: its newlines written `\\n`."""
    return _lit(text.replace("\n", "\\n"))


def _alts(names: list[str], wrap: str = "") -> str:
    """Alternatives, one per name, each written inside `wrap` quotes."""
    return " | ".join(_lit(f"{wrap}{n}{wrap}") for n in names)


def _names(graph: SceneGraph) -> tuple[list[str], list[str]]:
    """(objects, places) of the scene that a grammar can spell."""
    objects = [n for n in graph.objects() if _SAFE_NAME.match(n)]
    places = sorted({*graph.surfaces(), *graph.zones, *graph.regions} - set(graph.layout.shelves))
    return objects, [p for p in places if _SAFE_NAME.match(p)]


def trigger_grammar(graph: SceneGraph) -> str:
    """Stage (a): one of MARCER's four trigger classes, with the scene's places and objects."""
    objects, places = _names(graph)
    rules = {
        "root": "none | time | zone | zonetime",
        "none": _lit('{"class": "none", "actions_text": ') + " text " + _lit("}"),
        "time": _lit('{"class": "time", ') + " when " + _lit(', "actions_text": ') + " text "
                + _lit("}"),
        "when": _lit('"after_s": ') + " num | " + _lit('"every_s": ') + " num | "
                + _lit('"at": "') + ' [0-2] [0-9] ":" [0-5] [0-9] ' + _lit('"'),
        "zone": _lit('{"class": "zone", "where": ') + " place " + _lit(', "what": ') + " what "
                + _lit(', "actions_text": ') + " text " + _lit("}"),
        "zonetime": _lit('{"class": "zone_time", "where": ') + " place " + _lit(', "what": ')
                    + " what " + _lit(', "seconds": ') + " num " + _lit(', "actions_text": ')
                    + " text " + _lit("}"),
        "place": _alts(places, '"'),
        "what": _alts(objects, '"') + ' | "null"',
        "num": "[1-9] [0-9]{0,5}",
        "text": f'"\\"" {_TEXT}{{1,160}} "\\""',
    }
    return _grammar(rules)


def program_grammar(graph: SceneGraph, trigger_class: str) -> str:
    """Stage (b): `{"source": ...}` holding one rule function over the scene's names.

    A zone trigger's body runs under `if self.check_condition():` (MARCER's shape) or
    loops over what is in a place; the others are straight-line. Every pick is followed by
    what the held object is for (pour, wipe) and a place, so the hand precondition of each
    call holds by construction.
    """
    objects, places = _names(graph)
    zone = trigger_class in ("zone", "zone_time")
    ind = "        " if zone else "    "
    rules = {
        "root": _src('{"source": "def ') + " fname " + _src("(self):\n") + " body "
                + _src("    self.done()\n") + _src('"}'),
        "fname": "[a-z] [a-z_]{0,30}",
        "body": (_src("    if self.check_condition():\n") + " steps | loop") if zone
                else "steps",
        "steps": "step step? step?",
        "step": "carry | gesture",
        "carry": _src(f"{ind}self.pick('") + " obj " + _src("')\n") + " use? "
                 + _src(f"{ind}self.place('") + " place " + _src("')\n"),
        "use": _src(f"{ind}self.pour('") + " obj " + _src("')\n") + " | "
               + _src(f"{ind}self.wipe('") + " place " + _src("')\n"),
        "gesture": " | ".join(_src(f"{ind}self.{s.name}()\n") for s in specs() if s.gesture),
        "loop": _src("    for obj in self.objects_in('") + " place " + _src("'):\n")
                + " " + _src("        self.pick(obj)\n") + " "
                + _src("        self.place('") + " place " + _src("')\n"),
        "obj": _alts(objects),
        "place": _alts(places + objects),
    }
    return _grammar(rules)


def description_grammar() -> str:
    """Stage (c): `{"description": ...}`, one sentence of plain words."""
    return _grammar({"root": _lit('{"description": "') + f' [A-Z] {_TEXT}{{8,200}} '
                     + _lit('"}')})


def _grammar(rules: dict[str, str]) -> str:
    return "\n".join(f"{name} ::= {body}" for name, body in rules.items()) + "\n"
