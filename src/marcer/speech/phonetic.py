"""How words sound: pronunciations from the CMU dictionary that pocketsphinx ships (espeak-ng
for words it lacks), and a distance between pronunciations that counts near sounds (b/p,
m/n, one vowel for another) as partly the same.

An open-vocabulary recogniser mishears a word as another that sounds alike ("bottle" →
"model", "tray" → "tree"); the command language's own words are found again by sound.
"""

from __future__ import annotations

import functools
import re
import shutil
import subprocess
from pathlib import Path

from marcer.speech.grammar import spoken

VOWELS = frozenset({"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY",
                    "UH", "UW"})
_CLASSES = ({"P", "B"}, {"T", "D"}, {"K", "G"}, {"F", "V"}, {"TH", "DH"}, {"S", "Z"},
            {"SH", "ZH"}, {"CH", "JH"}, {"M", "N", "NG"}, {"B", "M"}, {"D", "N"}, {"L", "R"},
            {"W", "V"}, {"TH", "F"}, {"S", "SH"}, {"CH", "SH"}, {"JH", "ZH"}, {"T", "TH"},
            {"D", "DH"}, {"G", "NG"})
"""Consonants one is often heard as the other (voicing, nasal, place or liquid pairs)."""
NEAR = 0.4
"""What swapping two near sounds costs (a whole substitution costs 1)."""
VOWEL = 0.5
"""What one vowel for another costs."""
WEAK = 0.6
"""What inserting or deleting a weak sound (a schwa, h, or a t/d/n at a word's edge) costs."""
_WEAK = frozenset({"AH", "HH", "T", "D", "N"})
Phones = tuple[str, ...]


def _cmudict() -> Path | None:
    """The dictionary file inside the pocketsphinx package, if installed."""
    try:
        import pocketsphinx
    except ImportError:
        return None
    path = Path(pocketsphinx.get_model_path()) / "en-us" / "cmudict-en-us.dict"
    return path if path.is_file() else None


# -- pronunciations for words the dictionary lacks (from espeak-ng's phonemes) -------------
_ESPEAK_TO_ARPABET = {
    "aI@": "AY ER", "aU@": "AW ER", "eI@": "EY ER", "i@3": "IY ER", "A@": "AA R",
    "e@": "EH R", "i@": "IY R", "O@": "AO R", "o@": "AO R", "U@": "UH R", "aI": "AY",
    "aU": "AW", "eI": "EY", "oU": "OW", "OI": "OY", "A:": "AA", "i:": "IY", "u:": "UW",
    "O:": "AO", "3:": "ER", "@L": "AH L", "I2": "IH", "I#": "IH", "@2": "AH", "@5": "AH",
    "a#": "AH", "tS": "CH", "dZ": "JH", "t#": "T", "n-": "N", "l-": "L", "3": "ER",
    "@": "AH", "V": "AH", "E": "EH", "I": "IH", "i": "IY", "0": "AA", "a": "AE", "U": "UH",
    "u": "UW", "O": "AO", "e": "EH", "o": "OW", "A": "AA", "T": "TH", "D": "DH", "S": "SH",
    "Z": "ZH", "N": "NG", "j": "Y", "h": "HH", "?": "T", "L": "L", "p": "P", "b": "B",
    "t": "T", "d": "D", "k": "K", "g": "G", "f": "F", "v": "V", "s": "S", "z": "Z",
    "m": "M", "n": "N", "l": "L", "r": "R", "w": "W", "x": "K",
}
_TOKENS = sorted(_ESPEAK_TO_ARPABET, key=len, reverse=True)


def pronounce(word: str) -> str | None:
    """An ARPABET pronunciation for a word, from espeak-ng's phonemes (None without it)."""
    exe = shutil.which("espeak-ng")
    if exe is None:
        return None
    out = subprocess.run([exe, "-q", "-x", "-v", "en-us", word], capture_output=True,
                         text=True, timeout=10).stdout
    s = re.sub(r"[',_;!=|\s]", "", out)  # stress marks and separators
    s = re.sub(r"(?<![Ai3uO]):", "", s)  # length marks, except in the long vowels
    phones: list[str] = []
    i = 0
    while i < len(s):
        for tok in _TOKENS:
            if s.startswith(tok, i):
                phones.append(_ESPEAK_TO_ARPABET[tok])
                i += len(tok)
                break
        else:
            i += 1
    return " ".join(phones) or None


@functools.cache
def dictionary() -> dict[str, tuple[str, ...]]:
    """Word → its first pronunciation (ARPABET phones), from the CMU dictionary."""
    path = _cmudict()
    out: dict[str, tuple[str, ...]] = {}
    if path is None:
        return out
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        word, _, phones = line.partition(" ")
        if word and "(" not in word:
            out[word] = tuple(phones.split())
    return out


@functools.cache
def phones(word: str) -> tuple[str, ...]:
    """A word's phones: the dictionary's, else espeak-ng's (empty when neither knows it)."""
    found = dictionary().get(word)
    if found is not None:
        return found
    if word.isdigit():
        return tuple(p for w in spoken(word).split() for p in phones(w))
    said = pronounce(word)
    return tuple(said.split()) if said else ()


def of_text(words: str) -> tuple[str, ...]:
    """The phones of a word string, word after word."""
    return tuple(p for w in words.split() for p in phones(w))


_NEAR_PAIRS = {(a, b): VOWEL for a in VOWELS for b in VOWELS} | {
    (a, b): NEAR for c in _CLASSES for a in c for b in c}


def _indel(p: str) -> float:
    return WEAK if p in _WEAK else 1.0


def distance(a: tuple[str, ...], b: tuple[str, ...]) -> float:
    """Weighted edit distance between two phone strings."""
    near = _NEAR_PAIRS
    prev = [0.0]
    for q in b:
        prev.append(prev[-1] + _indel(q))
    cost_b = [_indel(q) for q in b]
    for p in a:
        cost_p = _indel(p)
        cur = [prev[0] + cost_p]
        for j, q in enumerate(b, 1):
            sub = 0.0 if p == q else near.get((p, q), 1.0)
            cur.append(min(prev[j] + cost_p, cur[j - 1] + cost_b[j - 1], prev[j - 1] + sub))
        prev = cur
    return prev[-1]


def similarity_cost(a: tuple[str, ...], b: tuple[str, ...]) -> float:
    """The distance as a share of the longer pronunciation (0 same, 1 nothing alike)."""
    n = max(len(a), len(b))
    return distance(a, b) / n if n else 1.0
