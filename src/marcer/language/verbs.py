"""The verb lexicon: what each command verb (with its particles) asks the robot to do.

One table, read by the parser (verb frames), the README's "What you can say" check and the
speech grammar. Longer phrases win ("pick up" before "pick", "take off" before "take").
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from marcer.actions import close_hand, open_hand, ready, wave


class Frame(StrEnum):
    """The kinds of verb frame a command clause can have."""

    PLACE = "place"
    """Move an object to a destination ("put A on B"); without one, a pick."""
    PICK = "pick"
    """Hold an object ("grab A"); with a destination, a place."""
    PUT_DOWN = "put_down"
    """Set the held (or named) object down on the main table."""
    UNSTACK = "unstack"
    """Take an object off what it stands on ("unstack A", "take A off B")."""
    CLEAR = "clear"
    """Nothing on top of an object, or nothing on a place ("clear the tray")."""
    TOWER = "tower"
    """A tower of the listed objects, first at the bottom."""
    POUR = "pour"
    WIPE = "wipe"
    # A bare gesture's frame is the action type it commands (the parser makes that action).
    WAVE = wave.SPEC.name
    READY = ready.SPEC.name
    OPEN_HAND = open_hand.SPEC.name
    CLOSE_HAND = close_hand.SPEC.name
    STOP = "stop"


@dataclass(frozen=True)
class Verb:
    """A verb phrase and its frame; `bare` verbs are whole commands ("wave", "go home")."""

    words: str
    frame: Frame
    bare: bool = False


_PLACE = ("put", "place", "set", "move", "stack", "bring", "carry", "transfer", "shift", "pop",
          "stick", "plonk", "lay", "position", "relocate", "slide", "stand", "chuck", "toss",
          "throw", "take", "get", "leave", "return", "load", "park", "deposit",
          "bring back", "put back", "move back", "place back", "set back", "shove", "push",
          "drag", "nudge", "plop", "dump")
_PICK = ("pick up", "pick", "grab", "grasp", "lift", "lift up", "hold", "fetch", "seize",
         "collect", "take hold of", "get hold of", "grab hold of", "hand me", "bring me",
         "get me", "pass me", "give me", "snatch", "raise")
_PUT_DOWN = ("put down", "set down", "lay down", "place down", "drop", "let go of", "release")
_UNSTACK = ("unstack", "take off", "remove", "get off", "lift off", "knock off", "pull off",
            "take down", "destack")
_CLEAR = ("clear", "clear off", "clear up", "free up", "uncover", "empty", "clean off",
          "clear away")
_TOWER = ("build", "make", "stack up", "construct", "assemble", "pile up", "create")
_POUR = ("pour", "pour out", "fill", "fill up", "top up", "empty out")
_WIPE = ("wipe", "wipe down", "wipe off", "clean", "clean up", "scrub", "wash", "dust", "mop",
         "polish", "sponge", "wipe up", "give a wipe")
_WAVE = ("wave", "wave hi", "wave hello", "wave goodbye", "wave bye", "wave at me",
         "wave at us", "wave your hand", "wave to me", "wave to us", "say hi", "say hello",
         "say goodbye", "say bye", "greet me", "greet us", "greet everyone", "hello", "hi",
         "hello there", "hi there", "give me a wave", "give us a wave", "give a wave",
         "do a dance", "do a little dance", "dance", "do a wave", "wave hi to me",
         "wave hello to me", "show me a wave", "greet", "do a little wave", "wave at everyone",
         "say hi to me", "say hello to me", "bye", "goodbye")
_READY = ("go home", "go back home", "return home", "head home", "head back home", "home",
          "get ready", "reset", "ready", "go to ready", "go back to ready", "get back home",
          "return to home", "go back to start", "back to start", "return to start",
          "go to your start position", "go back to where you started", "go to home position",
          "move home", "come home", "back home", "go to ready pose", "ready up",
          "return to where you started", "head back to where you started")
_OPEN = ("open your hand", "open the hand", "open the gripper", "open your gripper",
         "open hand", "open gripper", "open your fingers", "open the fingers", "open up",
         "open your claw", "let go", "open")
_CLOSE = ("close your hand", "close the hand", "close the gripper", "close your gripper",
          "close hand", "close gripper", "close your fingers", "close the fingers",
          "shut your hand", "shut the gripper", "shut your gripper", "make a fist",
          "close your claw", "close", "shut")
_STOP = ("stop", "halt", "freeze", "stop moving", "stop it", "stop that", "cancel", "abort",
         "emergency stop", "wait stop", "stop now", "stop right there", "hold it",
         "stop what you are doing", "cancel that", "stop everything", "that is enough",
         "quit it", "stop stop", "whoa", "whoa stop", "hold on stop", "abort abort",
         "never mind stop", "stop the robot", "hold up", "cut it out", "enough")

VERBS: tuple[Verb, ...] = tuple(sorted(
    [Verb(w, Frame.PLACE) for w in _PLACE] + [Verb(w, Frame.PICK) for w in _PICK]
    + [Verb(w, Frame.PUT_DOWN) for w in _PUT_DOWN] + [Verb(w, Frame.UNSTACK) for w in _UNSTACK]
    + [Verb(w, Frame.CLEAR) for w in _CLEAR] + [Verb(w, Frame.TOWER) for w in _TOWER]
    + [Verb(w, Frame.POUR) for w in _POUR] + [Verb(w, Frame.WIPE) for w in _WIPE]
    + [Verb(w, Frame.WAVE, bare=True) for w in _WAVE]
    + [Verb(w, Frame.READY, bare=True) for w in _READY]
    + [Verb(w, Frame.OPEN_HAND, bare=True) for w in _OPEN]
    + [Verb(w, Frame.CLOSE_HAND, bare=True) for w in _CLOSE]
    + [Verb(w, Frame.STOP, bare=True) for w in _STOP],
    key=lambda v: (-len(v.words.split()), v.words)))
"""Every verb phrase, longest first, so the first match is the most specific."""

PARTICLES = frozenset({"back", "over", "up", "down", "across", "away", "carefully", "gently",
                       "again", "out"})
"""Words between an object and its destination that add nothing ("put it back on")."""

DESTINATION_WORDS = ("on", "in", "to", "at", "over to", "onto", "into", "inside", "towards",
                     "toward", "onto the top of", "up on", "down on", "over on")


def verb_at(words: list[str]) -> tuple[Verb, int] | None:
    """The verb phrase that starts the words, and how many words it takes."""
    for verb in VERBS:
        vw = verb.words.split()
        if words[:len(vw)] == vw:
            return verb, len(vw)
    return None


def starts_command(words: list[str]) -> bool:
    """Whether the words start like an imperative (a verb of the lexicon)."""
    found = verb_at(words)
    return found is not None and (not found[0].bare or len(words) == found[1]
                                  or found[0].frame in (Frame.WAVE, Frame.READY))
