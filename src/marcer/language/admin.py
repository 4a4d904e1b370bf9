"""Rule administration in words: "switch off the first rule", "remove every rule",
"put rule 2 first", "enable the third rule again", "rename rule 1 to morning glass"."""

from __future__ import annotations

import re

from marcer.language.intents import RuleAdminIntent
from marcer.language.lexicon import NUMBER_WORDS, ORDINALS

_OPS = {"enable": "enable", "turn on": "enable", "switch on": "enable", "activate": "enable",
        "reactivate": "enable", "resume": "enable", "unpause": "enable", "re enable": "enable",
        "restart": "enable", "bring back": "enable",
        "disable": "disable", "turn off": "disable", "switch off": "disable",
        "deactivate": "disable", "pause": "disable", "suspend": "disable", "stop": "disable",
        "mute": "disable",
        "delete": "remove", "remove": "remove", "forget": "remove", "drop": "remove",
        "get rid of": "remove", "erase": "remove", "cancel": "remove", "clear": "remove",
        "scrap": "remove", "discard": "remove", "wipe": "remove"}
_OP = "|".join(sorted(_OPS, key=len, reverse=True))
_PARTICLE_OPS = {"on": "enable", "off": "disable", "back on": "enable"}
# A reference to a rule: "rule 2", "the first rule", "all my rules", "the shelf rule".
_RULE = (r"(?:the |my )?(?:(?P<all>all|every|each)(?: of)?(?: the| my)? rules?|rule (?:number )?"
         r"(?P<num>\w+)|(?P<ord>\w+) rule|(?P<words>.+?) rule|rule about (?P<about>.+?))")
_TAIL = r"(?: (?:again|please|for now|for me|now|as well|too))*$"
_ADMIN = re.compile(rf"^(?P<op>{_OP}) {_RULE}{_TAIL}")
_ADMIN_AFTER = re.compile(rf"^(?P<verb>turn|switch|put|set) {_RULE} (?P<part>back on|on|off)"
                          rf"{_TAIL}")
_MOVE = re.compile(rf"^(?:move|put|place|make|shift|bump|send|push) {_RULE} "
                   rf"(?:to |at |up to |down to )?"
                   rf"(?:the )?(?:very )?(?:position )?(?P<to>top|bottom|first|last|front|end|"
                   rf"start|beginning|back|\w+)(?: one| of the list| place| in the list|"
                   rf" rule)*{_TAIL}")
_RENAME = re.compile(rf"^(?:rename|call|name) {_RULE} (?:to |as )?(?P<to>.+)$")


def parse_admin(text: str) -> RuleAdminIntent | None:
    """The rule-admin intent of a normalised utterance, or None."""
    m = _RENAME.match(text)
    if m is not None and _ref(m) is not None:
        return RuleAdminIntent("rename", _ref(m), m.group("to").strip())
    m = _ADMIN_AFTER.match(text)
    if m is not None and _ref(m) is not None:
        return RuleAdminIntent(_PARTICLE_OPS[m.group("part")], _ref(m))
    m = _MOVE.match(text)
    if m is not None and _ref(m) is not None and _position(m.group("to")) is not None:
        return RuleAdminIntent("move", _ref(m), _position(m.group("to")))
    m = _ADMIN.match(text)
    if m is not None and _ref(m) is not None:
        return RuleAdminIntent(_OPS[m.group("op")], _ref(m))
    return None


def _ref(m: re.Match[str]) -> str | None:
    """ "2" for rule 2 / the second rule, "all", or the words that name the rule."""
    if m.group("all"):
        return "all"
    for key in ("num", "ord"):
        word = m.group(key)
        if word is None:
            continue
        if (n := _count(word)) is not None:
            return n
        if key == "ord":
            return word if word not in ("the", "a", "this", "that", "my") else None
        return None
    words = m.group("words") or m.group("about")
    if words is None:
        return None
    words = re.sub(r"^(?:the|my|a) ", "", words.strip())
    return words if words and len(words.split()) <= 4 else None


def _position(word: str) -> str | None:
    if word in ("top", "first", "front", "start", "beginning"):
        return "top"
    if word in ("bottom", "last", "end", "back"):
        return "bottom"
    return _count(word)


def _count(word: str) -> str | None:
    """ "2", "two", "second" → "2"."""
    if word.isdigit():
        return word
    if word in ORDINALS:
        return str(ORDINALS[word])
    if word in NUMBER_WORDS and word not in ("a", "an"):
        return str(NUMBER_WORDS[word])
    return None
