"""Wake word: find "hey fetch" (or the configured phrase) at the start of an utterance, with
or without a pause after it.

For grammar backends, keyphrase spotting (pocketsphinx, threshold from the settings) runs
over the utterance's first seconds and gives where the phrase ends; a small grammar in which
the phrase competes with common sentence openings must agree on the audio up to that point.
Spotting needs a short pause after the phrase (on espeak audio it finds none run into the
command); the grammar decode of the whole utterance finds those (`heard_in_text`). Whisper
scores the phrase itself (`asr.WhisperRecognizer`, a forced alignment).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from marcer.language.lexicon import WAKE_WORDS
from marcer.speech.audio import SAMPLE_RATE, Samples, add_noise, speech_frames

WAKE_WITHIN_S = 1.6
"""The phrase must end this soon after the utterance starts (it comes first)."""
PAUSE_S = 0.1
"""Grammar backends: the pause after the phrase that spotting needs."""
MIN_WAKE_S, MAX_WAKE_S = 0.25, 1.3
"""How long a spoken wake phrase takes (s)."""
_DECOYS = ("i", "the", "we", "they", "it", "it's", "what", "well", "so", "and", "but", "hello",
           "hi", "okay", "yes", "no", "this", "that", "there", "my", "you", "he", "she",
           "today", "yesterday", "tomorrow", "when", "if", "please", "put", "pick up", "stack",
           "move", "hey there", "hey you", "hey jack", "hey", "they said", "i think", "i had",
           "i was", "the weather", "a friend", "we went", "let's", "maybe", "actually",
           "anyway", "fetch it", "fresh fish", "they fetched", "his face", "stay", "play",
           "say", "hay")
_SOUNDS_LIKE = {"hey fetch": ("hey fetch", "hay fetch", "a fetch", "hey fitch", "hey fetched",
                              "hey fetch's", "hey, fetch", "hey fletch", "he fetch")}
"""Open-vocabulary recognisers' spellings of a phrase (said by espeak's voices and people)."""


@dataclass(frozen=True)
class WakeHit:
    """The wake phrase in an utterance, and where the command after it starts."""

    end: int
    """Sample index within the utterance where the command's audio begins."""


class WakeWordSpotter:
    """Keyphrase spotting plus a competing-grammar check on each utterance's first words."""

    def __init__(self, phrase: str = "hey fetch", threshold: float = 1e-60):
        from pocketsphinx import Config, Decoder

        self.phrase = " ".join(phrase.lower().split())
        self.threshold = threshold
        self.kws = Decoder(Config(loglevel="FATAL", lm=None, dither=True, keyphrase=self.phrase,
                                  kws_threshold=threshold))
        self.check = Decoder(Config(loglevel="FATAL", lm=None, dither=True))
        decoys = " | ".join(d for d in _DECOYS if d != self.phrase)
        self.check.add_jsgf_string("wake", "#JSGF V1.0;\ngrammar wake;\npublic <w> = "
                                   f"{self.phrase} | {decoys};\n")
        self.check.activate_search("wake")

    def find(self, utterance: Samples) -> WakeHit | None:
        """The wake phrase at the start of the utterance, followed by a short pause, or None:
        spotting must fire and the small grammar must prefer the phrase on the speech before
        the pause."""
        head = np.asarray(utterance[:int(WAKE_WITHIN_S * SAMPLE_RATE)], dtype=np.int16)
        found = _first_words(head)
        if found is None or self.spotted(add_noise(head, 40.0)) is None:
            return None
        end, command = found
        # The small grammar settles on the phrase only with silence after it.
        clip = np.concatenate([head[:end], np.zeros(int(0.3 * SAMPLE_RATE), dtype=np.int16)])
        return WakeHit(command) if self.heard_phrase(add_noise(clip, 40.0)) else None

    def heard_phrase(self, clip: Samples) -> bool:
        """Whether the small grammar prefers the wake phrase to every decoy."""
        d = self.check
        d.start_utt()
        d.process_raw(np.asarray(clip, dtype=np.int16).tobytes(), full_utt=True)
        d.end_utt()
        hyp = d.hyp()
        return hyp is not None and hyp.hypstr == self.phrase

    def spotted(self, clip: Samples) -> int | None:
        """Where keyphrase spotting finds the phrase end (a sample index), or None."""
        d = self.kws
        quiet = np.zeros(int(0.2 * SAMPLE_RATE), dtype=np.int16)
        d.start_utt()
        d.process_raw(np.concatenate([quiet, clip, quiet]).tobytes(), full_utt=True)
        d.end_utt()
        ends = [s.end_frame for s in d.seg() or () if s.word == self.phrase]
        if d.hyp() is None or not ends:
            return None
        end = int((ends[0] + 1) * SAMPLE_RATE / 100) - len(quiet)
        return min(max(end, 0), len(clip))


def _first_words(clip: Samples) -> tuple[int, int] | None:
    """(end of the first stretch of speech before a PAUSE_S pause, where the next speech
    starts less 0.1 s), in samples, when that first stretch is as long as a wake phrase; the
    whole clip may be the phrase alone (a bare wake word)."""
    frames = np.flatnonzero(speech_frames(clip))
    if frames.size == 0:
        return None
    gaps = np.flatnonzero(np.diff(frames) > PAUSE_S / 0.01)
    last = int(frames[gaps[0]]) if gaps.size else int(frames[-1])
    if not MIN_WAKE_S <= (last - frames[0]) * 0.01 <= MAX_WAKE_S:
        return None
    end = (last + 1) * SAMPLE_RATE // 100 + int(0.05 * SAMPLE_RATE)
    if not gaps.size:
        return end, end
    after = int(frames[gaps[0] + 1]) * SAMPLE_RATE // 100 - int(0.1 * SAMPLE_RATE)
    return end, max(end, after)


def heard_in_text(text: str, phrase: str) -> tuple[str, bool]:
    """The text after the wake phrase and whether it starts with it (as a recogniser may
    spell it: "Hey, Fetch", "hay fetch"); also "hello baxter" and the lexicon's wake words."""
    plain = " ".join(re.sub(r"[^a-z0-9' ]+", " ", text.lower()).split())
    spellings = {*_SOUNDS_LIKE.get(phrase, (phrase,)), phrase, *WAKE_WORDS}
    for s in sorted(spellings, key=len, reverse=True):
        s = " ".join(re.sub(r"[^a-z0-9' ]+", " ", s).split())
        if plain == s or plain.startswith(s + " "):
            return _after_words(text, len(s.split())), True
    return text, False


def _after_words(text: str, n: int) -> str:
    """The text after its first n words (punctuation after them dropped)."""
    words = list(re.finditer(r"[A-Za-z0-9']+", text))
    if len(words) < n:
        return ""
    return text[words[n - 1].end():].lstrip(" ,.!?:;-")
