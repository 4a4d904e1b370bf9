#!/usr/bin/env python3
"""Write src/marcer/bench/data/language_corpus.yaml: commands and the intents they must give.

Expectations come from each template's meaning, never from the parser. Re-run after editing
the templates; the YAML is what the `language` benchmark and tests read.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import yaml

OUT = Path(__file__).resolve().parent.parent / "src" / "marcer" / "bench" / "data" / \
    "language_corpus.yaml"
PREFIXES = ["", "please ", "hey fetch, ", "could you ", "hello baxter, ", "now ", "robot, "]
BLOCKS = ["red block", "blue block", "green block", "yellow block"]
entries: list[dict] = []
_k = itertools.count()


def add(category: str, scene: str, text: str, expect: dict, before: list[str] | None = None):
    """One corpus entry; `before` are utterances said first (context)."""
    entry = {"category": category, "scene": scene, "text": text, "expect": expect}
    if before:
        entry["before"] = before
    entries.append(entry)


def prefix() -> str:
    return PREFIXES[next(_k) % len(PREFIXES)]


def goal(*lits: list[str]) -> dict:
    return {"type": "goal", "literals": [list(x) for x in lits]}


def actions(*acts: list[str]) -> dict:
    return {"type": "actions", "actions": [list(a) for a in acts]}


# -- stacking and placing on the blocks scene ------------------------------------------------
for a, b in itertools.permutations(BLOCKS, 2):
    for verb in ["put the {a} on the {b}", "stack the {a} on top of the {b}",
                 "place the {a} onto the {b}"]:
        add("stack", "blocks", prefix() + verb.format(a=a, b=b), goal(["on", a, b]))
for a, b in [("red block", "blue"), ("yellow block", "green"), ("green block", "red"),
             ("blue block", "yellow")]:
    add("stack", "blocks", f"stack the {a} on the {b} one", goal(["on", a, f"{b} block"]))
for a in BLOCKS:
    add("place", "blocks", prefix() + f"put the {a} on the table", goal(["on", a, "table"]))
    add("place", "blocks", f"move the {a} to the table", goal(["on", a, "table"]))
    add("pick", "blocks", prefix() + f"pick up the {a}", goal(["holding", a]))
    add("pick", "blocks", f"grab the {a}", goal(["holding", a]))
    add("clear", "blocks", f"clear the {a}", goal(["clear", a]))
    add("declarative", "blocks", f"the {a} should be on the table", goal(["on", a, "table"]))
for a, b in [("blue block", "red block"), ("green block", "yellow block")]:
    add("unstack", "blocks", f"unstack the {a}", {"type": "goal", "literals": [
        ["not", "on", a, b]]})
    add("unstack", "blocks", f"take the {a} off the {b}", {"type": "goal", "literals": [
        ["not", "on", a, b]]})
for order in [("red", "green", "blue"), ("yellow", "red", "blue"), ("blue", "yellow", "red"),
              ("green", "blue", "yellow")]:
    names = [f"{c} block" for c in order]
    lits = [["on", names[i + 1], names[i]] for i in range(len(names) - 1)]
    add("tower", "blocks", f"build a tower of {order[0]}, {order[1]} and {order[2]}", goal(*lits))
    add("tower", "blocks", f"make a stack of the {names[0]}, the {names[1]} and the {names[2]}",
        goal(*lits))
for a, b, c, d in [("yellow block", "red block", "red block", "blue block"),
                   ("green block", "blue block", "blue block", "yellow block")]:
    add("conjunction", "blocks", f"I want the {a} on top of the {b} and the {c} on the {d}",
        goal(["on", a, b], ["on", c, d]))
    add("conjunction", "blocks", f"put the {a} on the {b} and the {c} on the {d}",
        goal(["on", a, b], ["on", c, d]))
add("quantifier", "blocks", "put all the blocks on the table",
    goal(*[["on", b, "table"] for b in sorted(BLOCKS)]))
# -- the kitchen: surfaces, boards, zones, categories ------------------------------------------
KITCHEN_OBJECTS = ["cheezit", "pringles", "mustard", "glass", "bottle", "sponge"]
PLACES = ["left table", "right table", "top shelf", "bottom shelf"]
for obj, place in itertools.product(KITCHEN_OBJECTS, PLACES):
    add("place", "kitchen", prefix() + f"put the {obj} on the {place}", goal(["on", obj, place]))
for obj, zone in itertools.product(KITCHEN_OBJECTS, ["zone 1", "zone 2"]):
    add("zone", "kitchen", f"put the {obj} in {zone}", goal(["in", obj, zone]))
    add("zone", "kitchen", f"move the {obj} to {zone}", goal(["in", obj, zone]))
for obj in KITCHEN_OBJECTS:
    add("zone", "kitchen", f"put the {obj} in the dish area", goal(["in", obj, "dish area"]))
add("alias", "kitchen", "put the water bottle on the table on the right",
    goal(["on", "bottle", "right table"]))
add("alias", "kitchen", "move the bottle to the table on the left",
    goal(["on", "bottle", "left table"]))
add("category", "kitchen", "move the food to the left table",
    goal(["on", "cheezit", "left table"], ["on", "mustard", "left table"],
         ["on", "pringles", "left table"]))
add("category", "kitchen", "put the snacks in zone 2",
    goal(["in", "cheezit", "zone 2"], ["in", "pringles", "zone 2"]))
add("category", "kitchen", "put all the groceries on the right table",
    goal(["on", "cheezit", "right table"], ["on", "mustard", "right table"],
         ["on", "pringles", "right table"]))
add("category", "kitchen", "move the condiments to the top shelf",
    goal(["on", "mustard", "top shelf"]))
# -- references on the twins scene -------------------------------------------------------------
add("spatial", "twins", "put the red block on the left on the yellow block",
    goal(["on", "red block 1", "yellow block"]))
add("spatial", "twins", "put the red block on the right on the yellow block",
    goal(["on", "red block 2", "yellow block"]))
add("spatial", "twins", "pick up the red block on the far right", goal(["holding", "red block 2"]))
add("spatial", "twins", "pick up the leftmost red block", goal(["holding", "red block 1"]))
add("spatial", "twins", "pick up the closest block", goal(["holding", "small green block"]))
add("spatial", "twins", "pick up the farthest block", goal(["holding", "big green block"]))
add("size", "twins", "stack the small green block on the big one",
    goal(["on", "small green block", "big green block"]))
add("size", "twins", "put the small block on the big block",
    goal(["on", "small green block", "big green block"]))
add("size", "twins", "pick up the big green block", goal(["holding", "big green block"]))
add("relative", "twins", "put the red block left of the big green block on the yellow block",
    goal(["on", "red block 1", "yellow block"]))
add("relative", "twins", "pick up the red block right of the big green block",
    goal(["holding", "red block 2"]))
add("relative", "blocks", "pick up the block on the yellow block", goal(["holding", "green block"]))
add("relative", "blocks", "pick up the block under the blue block", goal(["holding", "red block"]))
add("relative", "blocks", "put the block on the red block on the table",
    goal(["on", "blue block", "table"]))
add("pronoun", "blocks", "put it on the table", goal(["on", "green block", "table"]),
    before=["pick up the green block"])
add("pronoun", "blocks", "stack it on the red block", goal(["on", "yellow block", "red block"]),
    before=["clear the yellow block"])
add("pronoun", "twins", "pick up the other one", goal(["holding", "red block 2"]),
    before=["pick up the red block on the left"])
add("clarify", "twins", "put the red block on the yellow block",
    {"type": "clarify", "candidates": ["red block 1", "red block 2"]})
add("clarify", "twins", "pick up the red block",
    {"type": "clarify", "candidates": ["red block 1", "red block 2"]})
add("clarify", "twins", "the left one", goal(["on", "red block 1", "yellow block"]),
    before=["put the red block on the yellow block"])
add("clarify", "twins", "the one on the right", goal(["holding", "red block 2"]),
    before=["pick up the red block"])
for obj in KITCHEN_OBJECTS:
    add("pick", "kitchen", prefix() + f"pick up the {obj}", goal(["holding", obj]))
for obj in ["pringles", "mustard", "sponge"]:
    add("query", "kitchen", f"where is the {obj}", {"type": "query", "question": "where",
                                                     "subject": obj})
add("clear", "kitchen", "clear the left table",
    goal(*[["not", "on", o, "left table"] for o in ["bottle", "cheezit", "pringles"]]))
add("clear", "kitchen", "clear off the right table",
    goal(*[["not", "on", o, "right table"] for o in ["glass", "mustard", "sponge"]]))
for a, b in [("yellow block", "small green block"), ("small green block", "yellow block"),
             ("big green block", "yellow block"), ("yellow block", "big green block")]:
    add("stack", "twins", f"put the {a} on the {b}", goal(["on", a, b]))
add("spatial", "twins", "stack the red block on the far left on the big green block",
    goal(["on", "red block 1", "big green block"]))
add("spatial", "twins", "move the red block on the right to the table",
    goal(["on", "red block 2", "table"]))
# -- primitive actions -------------------------------------------------------------------------
for text, expect in [
        ("pour the water from the bottle into the glass",
         actions(["pick", "bottle"], ["pour", "glass"], ["place", "left table"])),
        ("pour the bottle into the glass",
         actions(["pick", "bottle"], ["pour", "glass"], ["place", "left table"])),
        ("pour water into the glass",
         actions(["pick", "bottle"], ["pour", "glass"], ["place", "left table"])),
        ("wipe the right table with the sponge", actions(["pick", "sponge"], ["wipe", "right table"])),
        ("clean the left table with the sponge", actions(["pick", "sponge"], ["wipe", "left table"])),
        ("wipe the left table", actions(["pick", "sponge"], ["wipe", "left table"])),
        ("wave hi", actions(["wave"])), ("wave", actions(["wave"])), ("say hello", actions(["wave"])),
        ("go home", actions(["ready"])), ("go to the ready pose", actions(["ready"])),
        ("open your hand", actions(["open_hand"])), ("close the gripper", actions(["close_hand"])),
        ("stop", {"type": "stop"}), ("stop moving", {"type": "stop"}), ("halt", {"type": "stop"})]:
    add("actions", "kitchen", prefix() + text, expect)
# -- questions -----------------------------------------------------------------------------------
for text, q, subject in [("what is on the left table", "on", "left table"),
                         ("what's on the top shelf", "on", "top shelf"),
                         ("what is in zone 1", "on", "zone 1"),
                         ("where is the cheezit", "where", "cheezit"),
                         ("where is the glass", "where", "glass"),
                         ("where's the water bottle", "where", "bottle"),
                         ("what are you holding", "holding", None),
                         ("what rules do i have", "rules", None),
                         ("list my rules", "rules", None),
                         ("what do you see", "see", None)]:
    add("query", "kitchen", text, {"type": "query", "question": q, "subject": subject})
# -- rule administration -------------------------------------------------------------------------
for text, op, rule, value in [("disable the shelf rule", "disable", "shelf", None),
                              ("enable rule 2", "enable", "2", None),
                              ("turn off rule 1", "disable", "1", None),
                              ("delete the zone rule", "remove", "zone", None),
                              ("remove rule 3", "remove", "3", None),
                              ("move rule 2 to the top", "move", "2", "top"),
                              ("rename rule 1 to morning glass", "rename", "1", "morning glass")]:
    add("rule_admin", "kitchen", text, {"type": "rule_admin", "op": op, "rule": rule,
                                        "value": value})
# -- rule drafts (MARCER's four trigger classes) -------------------------------------------------
def draft(cls: str, where: str | None, seconds: float | None, acts: list[list[str]], **kw):
    trig = {"class": cls, "where": where, "seconds": seconds, **kw}
    return {"type": "rule_draft", "trigger": trig, "actions": acts}


for obj, zone, dest in itertools.product(["cheezit", "pringles", "mustard", "glass"],
                                         ["zone 1", "zone 2"], ["top shelf", "bottom shelf"]):
    acts = [["pick", obj], ["place", dest]]
    add("rule_zone", "kitchen", f"when the {obj} is in {zone}, move it to the {dest}",
        draft("zone", zone, None, acts, what=obj))
    add("rule_zone", "kitchen", f"when I put the {obj} in {zone} put it on the {dest}",
        draft("zone", zone, None, acts, what=obj))
for zone, dest in itertools.product(["zone 1", "zone 2", "dish area"],
                                    ["top shelf", "right table"]):
    add("rule_zone", "kitchen", f"whenever something is in the {zone} put it on the {dest}"
        .replace("the zone", "zone"),
        draft("zone", zone, None, [["pick", "it"], ["place", dest]]))
for n, unit, secs in [("30", "seconds", 30), ("2", "minutes", 120), ("ten", "seconds", 10),
                      ("five", "minutes", 300), ("half a", "minute", 30), ("an", "hour", 3600)]:
    for obj, dest in [("mustard", "bottom shelf"), ("glass", "top shelf")]:
        acts = [["pick", obj], ["place", dest]]
        add("rule_time", "kitchen", f"in {n} {unit} move the {obj} to the {dest}",
            draft("time", None, secs, acts, after_s=secs))
        add("rule_time", "kitchen", f"put the {obj} on the {dest} in {n} {unit}",
            draft("time", None, secs, acts, after_s=secs))
for n, unit, secs in [("10", "minutes", 600), ("five", "minutes", 300), ("", "hour", 3600),
                      ("30", "seconds", 30)]:
    every = f"every {n} {unit}".replace("  ", " ")
    add("rule_periodic", "kitchen", f"{every}, put anything in the dish area on the bottom shelf",
        draft("time", None, secs, [["pick", "it"], ["place", "bottom shelf"]], every_s=secs))
    add("rule_periodic", "kitchen", f"{every} wave", draft("time", None, secs, [["wave"]],
                                                         every_s=secs))
for when, at, days in [("every day at 9 am", "09:00", []), ("at 9:30 pm", "21:30", []),
                       ("every monday at 8 am", "08:00", ["mon"]),
                       ("every day at noon", "12:00", []),
                       ("on weekdays at 7:15 am", "07:15", ["mon", "tue", "wed", "thu", "fri"])]:
    add("rule_time_of_day", "kitchen", f"{when} put the glass on the top shelf",
        draft("time", None, None, [["pick", "glass"], ["place", "top shelf"]], at=at,
              weekdays=days))
for obj, place, n, unit, secs, dest in [
        ("pringles", "left table", "5", "minutes", 300, "zone 2"),
        ("something", "dish area", "15", "seconds", 15, "top shelf"),
        ("the cheezit", "zone 1", "ten", "seconds", 10, "bottom shelf"),
        ("anything", "zone 2", "a", "minute", 60, "left table"),
        ("the mustard", "right table", "two", "minutes", 120, "top shelf")]:
    what = None if obj in ("something", "anything") else obj.removeprefix("the ")
    acts = [["pick", what or "it"], ["place", dest]]
    prep = "on" if "table" in place else "in"
    subject = obj if obj in ("something", "anything") else f"the {what}"
    place_words = place if place.startswith("zone") else f"the {place}"
    add("rule_zone_time", "kitchen",
        f"when {subject} has been {prep} {place_words} for {n} {unit}, put it on the {dest}"
        .replace("on the zone", "in zone"),
        draft("zone_time", place, secs, acts, **({"what": what} if what else {})))
# -- approvals -------------------------------------------------------------------------------------
RULE = "when the cheezit is in zone 2, move it to the top shelf"
for text, answer in [("yes", "yes"), ("yeah sure", "yes"), ("no", "no"), ("cancel", "no"),
                     ("no, the bottom shelf", "feedback"), ("use zone 1 instead", "feedback")]:
    add("approval", "kitchen", text, {"type": "approval", "answer": answer}, before=[RULE])
# -- errors ----------------------------------------------------------------------------------------
for text, code in [("put the purple block on the table", "UNKNOWN_OBJECT"),
                   ("pick up the sofa", "UNKNOWN_OBJECT"),
                   ("put the red block on the moon", "UNKNOWN_PLACE"),
                   ("stack the red block on the red block", "SAME_OBJECT"),
                   ("put the red block on itself", "SAME_OBJECT"),
                   ("sing me a song", "NOT_UNDERSTOOD"), ("blah blah", "NOT_UNDERSTOOD"),
                   ("what is the meaning of life", "NOT_UNDERSTOOD"),
                   ("the weather is nice today", "NOT_UNDERSTOOD"),
                   ("", "NOT_UNDERSTOOD")]:
    add("error", "blocks", text, {"error": code})

entries = [e for e in entries if e]
OUT.parent.mkdir(parents=True, exist_ok=True)
OUT.write_text("# Generated by scripts/make_language_corpus.py: edit the templates there.\n"
               + yaml.safe_dump(entries, sort_keys=False, width=100))
print(f"{len(entries)} entries -> {OUT}")
