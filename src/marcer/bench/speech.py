"""Benchmark suite `speech`: a corpus of commands over the example scenes, synthesised with
espeak-ng in several voices and speeds, clean and with white noise at 15 dB SNR.

Speech to text is measured on the command audio (word error rate, exact-intent rate,
real-time factor per backend, voice and noise); the wake word on the same commands said
after "hey fetch" (detection rate) and on long recordings that mix commands with other
speech (false wakes per minute). Settings (`--set`): backends=pocketsphinx,whisper;
whisper_sentences=N (how many sentences Whisper hears, default 20).
"""

from __future__ import annotations

import json
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from marcer.bench.registry import BenchOptions, Metric, Progress, suite
from marcer.language.interpreter import Interpreter
from marcer.language.lexicon import normalize
from marcer.language.rulegen import draft_rule
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.speech.audio import SAMPLE_RATE, add_noise, read_wav
from marcer.speech.pipeline import Listener, interpretable
from marcer.speech.tts import synthesize

SCENES = Path(__file__).resolve().parents[3] / "examples" / "scenes"
VOICES = [("en-us", 165), ("en-us+f2", 165), ("en-us+m3", 140), ("en-us+f3", 185)]
SNR_DB = 15.0
CORPUS: dict[str, list[str]] = {
    "blocks": [
        "stack the red block on the blue block", "put the green block on the table",
        "pick up the yellow block", "put the blue block on the yellow block",
        "move the red block on the green block", "unstack the blue block",
        "where is the green block", "what is on the red block", "what are you holding",
        "build a tower of the yellow block and the red block", "stop", "wave hello",
        "go home", "put down the red block", "clear the red block",
        "put the yellow block on the red block", "pick up the blue block",
        "stack the green block on the red block", "what is on the table",
        "what rules do i have", "in 10 seconds put the green block on the table",
        "every 5 minutes put the blue block on the table", "open your hand",
        "where is the blue block",
    ],
    "kitchen": [
        "put the cheezit on the top shelf", "move the pringles to zone 2",
        "pick up the mustard", "put the sponge in zone 1", "wipe the right table",
        "pour the bottle into the glass", "where is the cheezit", "what is in zone 1",
        "when the cheezit is in zone 1 move it to the top shelf",
        "when the pringles has been in zone 2 for 10 seconds put it on the bottom shelf",
        "every day at 9 am put the mustard on the top shelf",
        "in 30 seconds put the glass on the left table",
        "put the mustard on the bottom shelf", "move the glass to the dish area",
        "pick up the pringles", "put the bottle on the right table",
        "what is on the top shelf", "disable the shelf rule", "put the cheezit in zone 2",
        "every 10 minutes put the sponge on the right table",
    ],
    "twins": [
        "pick up the big green block", "put the small green block on the yellow block",
        "stack the yellow block on the big green block", "pick up the left red block",
        "put the right red block on the small green block", "where is the yellow block",
        "move the small green block on the big green block", "pick up the red block",
        "put the yellow block on the table", "what is on the big green block",
        "stack the big green block on the left red block", "unstack the yellow block",
        "build a tower of the big green block and the small green block",
        "put the left red block on the right red block", "pick up the small green block",
        "go home", "what are you holding", "wave hello",
    ],
}
CHATTER = [
    "I had a lovely weekend at the beach with my cousins",
    "the weather is nice today, I think we should go outside",
    "my grandmother knitted a purple scarf for the winter",
    "did you see the football game last night",
    "we need to buy milk, bread and some apples",
    "the meeting was moved to thursday afternoon",
]


@dataclass
class Clip:
    """One synthesised sentence."""

    scene: str
    text: str
    voice: str
    samples: np.ndarray


def _words(text: str) -> list[str]:
    return normalize(text).replace(",", " ").split()


def word_errors(ref: str, hyp: str) -> tuple[int, int]:
    """(edit distance in words, reference length)."""
    r, h = _words(ref), _words(hyp)
    d = list(range(len(h) + 1))
    for i, rw in enumerate(r, 1):
        prev, d[0] = d[0], i
        for j, hw in enumerate(h, 1):
            prev, d[j] = d[j], min(d[j] + 1, d[j - 1] + 1, prev + (rw != hw))
    return d[len(h)], len(r)


def _intent(text: str, graph: SceneGraph) -> str | None:
    result = Interpreter(graph, rule_parser=draft_rule).interpret(text)
    if result.error is not None:
        return f"error:{result.error.code.value}"
    return json.dumps(result.to_json()["intent"], sort_keys=True)


def _synth(texts: list[tuple[str, str]], voices: list[tuple[str, int]], tmp: Path,
           prefix: str = "") -> list[Clip]:
    clips = []
    for k, (scene, text) in enumerate(texts):
        for voice, speed in voices:
            path = synthesize(prefix + text, tmp / f"{k}-{voice}-{speed}.wav", voice, speed)
            clips.append(Clip(scene, text, f"{voice}/{speed}", read_wav(path)))
    return clips


def _asr_rows(backend: str, clips: list[Clip], listeners: dict[str, Listener],
              graphs: dict[str, SceneGraph], noise: float | None,
              progress: Progress) -> list[Metric]:
    """WER, exact intent and real-time factor per voice, and over all voices."""
    stats: dict[str, list[float]] = {}
    for i, clip in enumerate(clips):
        audio = clip.samples if noise is None else add_noise(clip.samples, noise, seed=i)
        lis = listeners[clip.scene]
        t0 = time.perf_counter()
        tr = lis.asr.transcribe(audio)
        texts = lis._texts(tr, audio)  # noqa: SLF001 - the pipeline's own rejection
        interp = Interpreter(graphs[clip.scene], rule_parser=draft_rule)
        chosen = next((t for t in texts if interpretable(t, interp)), texts[0] if texts else "")
        spent = time.perf_counter() - t0
        errs, n = word_errors(clip.text, chosen)
        exact = float(bool(chosen) and _intent(chosen, graphs[clip.scene]) ==
                      _intent(clip.text, graphs[clip.scene]))
        for key in (clip.voice, "all"):
            s = stats.setdefault(key, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
            s[0] += errs
            s[1] += n
            s[2] += exact
            s[3] += 1
            s[4] += spent
            s[5] += len(audio) / SAMPLE_RATE
        progress.advance()
    rows = []
    for voice, s in stats.items():
        params = {"backend": backend, "voice": voice, "noise": "clean" if noise is None else
                  f"{noise:g}dB"}
        rows += [Metric("word_error_rate", round(s[0] / max(s[1], 1), 4), "ratio", params),
                 Metric("exact_intent_rate", round(s[2] / max(s[3], 1), 4), "ratio", params),
                 Metric("realtime_factor", round(s[4] / max(s[5], 1e-9), 4), "ratio", params)]
    return rows


def _wake_rows(clips: list[Clip], chatter: list[Clip], lis: Listener,
               progress: Progress) -> list[Metric]:
    """Detection rate on wake + command clips; false wakes on long mixed recordings."""
    found = 0
    for clip in clips:
        utts = lis.spotter.utterances(clip.samples)
        found += bool(utts) and lis.spotter.find(clip.samples, utts[0]) is not None
        progress.advance()
    gap = np.zeros(SAMPLE_RATE, dtype=np.int16)
    pieces, commands, at = [], [], 0
    for c in chatter:
        if c.text.startswith("hey fetch"):
            commands.append((at, at + len(c.samples)))
        pieces += [c.samples, gap]
        at += len(c.samples) + len(gap)
    long = np.concatenate(pieces)
    false = sum(lis.spotter.find(long, u) is not None and
                not any(a <= u.start < b for a, b in commands)
                for u in lis.spotter.utterances(long))
    minutes = (len(long) - sum(b - a for a, b in commands)) / SAMPLE_RATE / 60.0
    return [Metric("wake_detection_rate", round(found / max(len(clips), 1), 4), "ratio",
                   {"phrase": lis.wake_word, "clips": len(clips)}),
            Metric("false_wakes_per_minute", round(false / max(minutes, 1e-9), 3), "1/min",
                   {"phrase": lis.wake_word, "minutes_of_other_speech": round(minutes, 2)})]


@suite("speech")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """The speech suite (see the module docstring)."""
    voices = VOICES[:2] if opts.quick else VOICES
    per_scene = 3 if opts.quick else None
    texts = [(scene, t) for scene, items in CORPUS.items() for t in items[:per_scene]]
    backends = str(opts.extra.get("backends", "pocketsphinx,whisper")).split(",")
    n_whisper = int(opts.extra.get("whisper_sentences", 4 if opts.quick else 20))
    graphs = {s: SceneGraph(load_scene(SCENES / f"{s}.yaml")) for s in CORPUS}
    rows: list[Metric] = []
    with tempfile.TemporaryDirectory() as tmp:
        clips = _synth(texts, voices, Path(tmp))
        wake_clips = _synth(texts, voices, Path(tmp), prefix="hey fetch, ")
        chatter = _synth([("blocks", c) for c in CHATTER] +
                         [("blocks", f"hey fetch, {t}") for t in CORPUS["blocks"][:3]] +
                         [("blocks", c) for c in CHATTER[::-1]], voices[:1], Path(tmp) / "c")
        progress.start("speech", len(clips) * 2 + len(wake_clips))
        for backend in backends:
            listeners = {s: Listener(g, backend) for s, g in graphs.items()}
            sub = clips if backend == "pocketsphinx" else _spread(clips, n_whisper)
            for noise in (None, SNR_DB):
                rows += _asr_rows(backend, sub, listeners, graphs, noise, progress)
            if backend == "pocketsphinx":
                commands = [c for c in chatter if c.text.startswith("hey fetch")]
                rows += _wake_rows(wake_clips, [c for c in chatter if c not in commands] +
                                   commands, listeners["blocks"], progress)
    return rows


def _spread(clips: list[Clip], n: int) -> list[Clip]:
    """n clips spread over the corpus and the voices."""
    step = max(1, len(clips) // max(n, 1))
    return [clips[(i * step + i) % len(clips)] for i in range(min(n, len(clips)))]
