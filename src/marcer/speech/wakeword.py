"""Wake word: find "hey fetch" (or the configured phrase) at the start of an utterance.

An utterance's first stretch of speech before a short pause is the wake candidate. Two
pocketsphinx checks vote on it: keyphrase spotting (threshold from the settings) and a
small grammar in which the phrase competes with common sentence openings. After a wake,
the command is the speech that follows, up to the end of the utterance (a long pause).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from marcer.speech.audio import SAMPLE_RATE, Samples, Segment, add_noise, speech_segments

MAX_WAKE_S = 1.3
"""The longest a spoken wake phrase may take (s)."""
MIN_WAKE_S = 0.25
PAUSE_S = 0.12
"""A pause this long ends the wake phrase."""
UTTERANCE_GAP_S = 0.7
"""A pause this long ends an utterance."""
_DECOYS = ("i", "the", "we", "they", "it", "it's", "what", "well", "so", "and", "but", "hello",
           "hi", "okay", "yes", "no", "this", "that", "there", "my", "you", "he", "she",
           "today", "yesterday", "tomorrow", "when", "if", "please", "put", "pick up", "stack",
           "move", "hey there", "hey you", "hey jack", "hey", "they said", "i think", "i had",
           "i was", "the weather", "a friend", "we went", "let's", "maybe", "actually",
           "anyway", "fetch it", "fresh fish", "they fetched", "his face", "stay", "play",
           "say", "hay")


@dataclass(frozen=True)
class Wake:
    """A wake phrase found in an utterance, and where its command starts and ends."""

    wake: Segment
    command: Segment


def _candidates(samples: Samples, utterance: Segment) -> tuple[Segment, Segment] | None:
    """(wake chunk, rest of the utterance), when the utterance starts with a short chunk."""
    part = samples[utterance.start:utterance.end]
    chunks = speech_segments(part, max_gap_s=PAUSE_S, min_speech_s=0.05)
    if len(chunks) < 2:
        return None
    first = chunks[0]
    if not MIN_WAKE_S <= first.seconds <= MAX_WAKE_S:
        return None
    pad = int(0.1 * SAMPLE_RATE)
    wake = Segment(utterance.start + max(0, first.start - pad), utterance.start + first.end)
    command = Segment(utterance.start + max(first.end, chunks[1].start - pad), utterance.end)
    return wake, command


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

    def utterances(self, samples: Samples) -> list[Segment]:
        """The utterances in a recording (speech between long pauses)."""
        return speech_segments(samples, max_gap_s=UTTERANCE_GAP_S)

    def find(self, samples: Samples, utterance: Segment) -> Wake | None:
        """The wake phrase at the start of the utterance, or None."""
        found = _candidates(samples, utterance)
        if found is None:
            return None
        wake, command = found
        clip = add_noise(samples[wake.start:wake.end + int(0.05 * SAMPLE_RATE)], 40.0)
        if self.heard_phrase(clip) or self.spotted(clip):
            return Wake(wake, command)
        return None

    def heard_phrase(self, clip: Samples) -> bool:
        """Whether the small grammar prefers the wake phrase to every decoy."""
        d = self.check
        d.start_utt()
        d.process_raw(np.asarray(clip, dtype=np.int16).tobytes(), full_utt=True)
        d.end_utt()
        hyp = d.hyp()
        return hyp is not None and hyp.hypstr == self.phrase

    def spotted(self, clip: Samples) -> bool:
        """Whether keyphrase spotting fires on the clip."""
        d = self.kws
        d.start_utt()
        quiet = np.zeros(int(0.2 * SAMPLE_RATE), dtype=np.int16)
        d.process_raw(np.concatenate([quiet, clip, quiet]).tobytes(), full_utt=True)
        hit = d.hyp() is not None
        d.end_utt()
        return hit
