"""Benchmark suite `speech`: commands said in one continuous stream, as an always-on
microphone hears them.

Each condition (clean, 20 dB and 10 dB SNR white noise, mixed with sox over the whole
stream) is one long recording: every command is "hey fetch" run straight into the command
(no pause), said by one of four espeak-ng voices in turn, with a sentence of chatter (the
frozen `data/speech_chatter.yaml`) before it. The stream is cut into utterances by the same
segmenter as the live microphone, in 32 ms chunks.

Commands come from the frozen `unseen` language corpus (the test set) or, with
`--set corpus=dev`, from the development commands below, on which thresholds are tuned.
Metrics per condition: exact-intent rate (the text acted on, or asked about, gives the
expected intent), WER of that text, wake detection rate, false wakes per minute of chatter,
seconds from the end of speech to the intent (median, p90: the segmenter's wait for silence
plus recognition and choice), and the voice detectors' frame accuracy. Settings (`--set`):
corpus=unseen|dev, backends=whisper (or pocketsphinx, or both comma-separated),
commands=N (default all; quick 10), conditions=clean,20,10, vad=silero, whisper_model=NAME or a
CTranslate2 Whisper folder (as `speech.whisper_model`), and the thresholds by their speech
settings' names (wake_score=-8.0, strong_wake_score, repair_wake_score, reject_score,
sure_score). `--report FILE` writes every command
heard (n-best, choice, outcome, and which kind of miss it was) and every chatter sentence
that woke the robot (n-best, choice, whether it answered) as JSON; `--set replay=FILE` makes
such a report's choices again with the thresholds given (`bench/speech_replay.py`).
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pydantic import ValidationError

from marcer.bench.registry import BenchOptions, BenchSettingError, Metric, Progress, suite
from marcer.bench.speech_replay import read_report, replay
from marcer.bench.stats import percentile
from marcer.config import SpeechSettings
from marcer.language.corpus import Entry, load_corpus, matches
from marcer.language.intents import RuleDraftIntent
from marcer.language.interpreter import Interpreter
from marcer.language.lexicon import normalize, strip_wake_word
from marcer.language.rulegen import draft_rule
from marcer.paths import examples_dir
from marcer.scene.graph import SceneGraph
from marcer.scene.spec import SceneSpec, load_scene
from marcer.speech.audio import SAMPLE_RATE, read_wav, speech_power, write_wav
from marcer.speech.pipeline import Confidence, Heard, Hearing, Listener, candidates_of
from marcer.speech.tts import synthesize
from marcer.speech.vad import WINDOW, Segmenter, create_vad

VOICES = [("en-us", 165), ("en-us+f2", 165), ("en-us+m3", 140), ("en-us+f3", 185)]
"""espeak-ng voices and speeds (words per minute), used in turn."""
CONDITIONS = {"clean": None, "20": 20.0, "10": 10.0}
"""Noise conditions: SNR in dB of white noise against the stream's speech."""
GAP_S = 1.0
"""Silence between a chatter sentence and the command after it, and after a command."""
DEV: list[tuple[str, str]] = [(scene, text) for scene, items in {
    "blocks": ["stack the red block on the blue block", "put the green block on the table",
               "pick up the yellow block", "move the red block on the green block",
               "unstack the blue block", "where is the green block", "what is on the red block",
               "what are you holding", "build a tower of the yellow block and the red block",
               "stop", "wave hello", "go home", "put down the red block",
               "in 10 seconds put the green block on the table",
               "every 5 minutes put the blue block on the table", "open your hand"],
    "kitchen": ["put the cheezit on the top shelf", "move the pringles to zone 2",
                "pick up the mustard", "put the sponge in zone 1", "wipe the right table",
                "pour the bottle into the glass", "where is the cheezit",
                "when the cheezit is in zone 1 move it to the top shelf",
                "every day at 9 am put the mustard on the top shelf",
                "in 30 seconds put the glass on the left table", "disable the shelf rule"],
    "twins": ["pick up the big green block", "put the small green block on the yellow block",
              "pick up the left red block", "put the yellow block on the table"],
}.items() for text in items]
"""Development commands (the old template-like set): thresholds are tuned on these."""


def load_chatter() -> list[str]:
    """The frozen chatter sentences."""
    path = resources.files("marcer.bench").joinpath("data/speech_chatter.yaml")
    return [str(s) for s in yaml.safe_load(path.read_text())]


def mix_noise(samples: np.ndarray, snr_db: float, folder: Path) -> np.ndarray:
    """White noise from sox mixed into the samples at snr_db against their speech power."""
    sox = shutil.which("sox")
    if sox is None:
        raise RuntimeError("sox is not installed (scripts/system-deps.sh)")
    clean, noise, out = folder / "clean.wav", folder / "noise.wav", folder / "mixed.wav"
    write_wav(clean, samples)
    seconds = len(samples) / SAMPLE_RATE
    subprocess.run([sox, "-R", "-n", "-r", str(SAMPLE_RATE), "-c", "1", "-b", "16", str(noise),
                    "synth", f"{seconds:.4f}", "whitenoise", "vol", "0.25"],
                   check=True, capture_output=True, timeout=300)
    # White noise is stationary: its first minute gives its level (the stream is half an hour).
    minute = read_wav(noise)[:60 * SAMPLE_RATE].astype(np.float64)
    noise_rms = math.sqrt(float(np.mean(minute ** 2)))
    want_rms = math.sqrt(speech_power(samples) / 10 ** (snr_db / 10))
    subprocess.run([sox, "-m", "-v", "1", str(clean), "-v", f"{want_rms / noise_rms:.6f}",
                    str(noise), str(out)], check=True, capture_output=True, timeout=300)
    return read_wav(out)[:len(samples)]


@dataclass
class Placed:
    """One sentence in the stream: what was said, where, and (for commands) its entry."""

    text: str
    start: int
    end: int
    entry: Entry | None = None
    voice: str = ""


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


class Scenes:
    """Scene graphs and conversations for the corpus entries."""

    def __init__(self) -> None:
        self._specs: dict[str, SceneSpec] = {}

    def graph(self, scene: str) -> SceneGraph:
        """A fresh belief of an example scene."""
        if scene not in self._specs:
            self._specs[scene] = load_scene(examples_dir() / "scenes" / f"{scene}.yaml")
        return SceneGraph(self._specs[scene])

    def interpreter(self, entry: Entry) -> Interpreter:
        """A conversation over the entry's scene after what was said before it."""
        interp = Interpreter(self.graph(entry.scene), rule_parser=draft_rule)
        for text in entry.before:
            said = interp.interpret(text)
            interp.draft_pending = isinstance(said.intent, RuleDraftIntent)
        return interp


def _corpus(corpus: str) -> list[Entry]:
    return [Entry("dev", scene, text, {}) for scene, text in DEV] if corpus == "dev" \
        else load_corpus(corpus)


def _by_text(corpus: str) -> dict[tuple[str, str], Entry]:
    """A corpus's entries by (scene, command as said in the stream: no wake word)."""
    return {(e.scene, strip_wake_word(e.text)[0]): e for e in _corpus(corpus)}


def _entries(opts: BenchOptions) -> list[Entry]:
    entries = _corpus(str(opts.extra.get("corpus", "unseen")))
    n = int(opts.extra.get("commands", 10 if opts.quick else len(entries)))
    step = len(entries) / max(1, min(n, len(entries)))
    return [entries[int(i * step)] for i in range(min(n, len(entries)))]


def build_stream(entries: list[Entry], chatter: list[str], folder: Path,
                 shift: int = 0) -> tuple[np.ndarray, list[Placed]]:
    """One recording: chatter, gap, "hey fetch <command>", gap, for every entry."""
    gap = np.zeros(int(GAP_S * SAMPLE_RATE), dtype=np.int16)
    pieces: list[np.ndarray] = []
    placed: list[Placed] = []
    at = 0
    for k, entry in enumerate(entries):
        command = strip_wake_word(entry.text)[0]
        for text, is_command in ((chatter[(k + shift) % len(chatter)], False),
                                 (f"hey fetch {command}", True)):
            voice, speed = VOICES[(k + shift + is_command) % len(VOICES)]
            path = folder / f"{voice}-{speed}-{abs(hash(text)) % 10 ** 12}.wav"
            if not path.exists():
                synthesize(text, path, voice, speed)
            audio = read_wav(path)
            placed.append(Placed(command if is_command else text, at, at + len(audio),
                                 entry if is_command else None, f"{voice}/{speed}"))
            pieces += [audio, gap]
            at += len(audio) + len(gap)
    return np.concatenate(pieces), placed


def _owner(placed: list[Placed], start: int, end: int) -> Placed | None:
    """The sentence an utterance overlaps most."""
    best, overlap = None, 0
    for p in placed:
        o = min(end, p.end) - max(start, p.start)
        if o > overlap:
            best, overlap = p, o
    return best


@dataclass
class Tally:
    """Counts for one condition."""

    commands: int = 0
    exact: int = 0
    asked: int = 0
    woke: int = 0
    errors: int = 0
    words: int = 0
    false_wakes: int = 0
    wake_hits: int = 0
    chatter_s: float = 0.0
    audio_s: float = 0.0
    compute_s: float = 0.0
    log: list[dict[str, Any]] = field(default_factory=list)
    """Every command's hearing, for `--report`."""
    chatter_log: list[dict[str, Any]] = field(default_factory=list)
    """Every chatter sentence that woke the robot, and whether it answered, for `--report`."""


def run_stream(listener: Listener, stream: np.ndarray, placed: list[Placed],
               scenes: Scenes) -> tuple[Tally, list[float], dict[str, list[int]]]:
    """Hear the stream as the live microphone would; score every utterance."""
    tally = Tally(audio_s=len(stream) / SAMPLE_RATE)
    latencies: list[float] = []
    by_voice: dict[str, list[int]] = {}
    done: set[int] = set()
    woke: set[int] = set()
    scene = next((p.entry.scene for p in placed if p.entry), "")
    seg = listener.segmenter
    seg.reset()
    listener.awake_until = None
    hearing = Hearing(listener)
    chunk = WINDOW
    tail = np.zeros(int(seg.config.hangover_s * SAMPLE_RATE) + WINDOW, dtype=np.int16)
    for i in range(0, len(stream) + len(tail), chunk):
        piece = stream[i:i + chunk] if i < len(stream) else tail[i - len(stream):][:chunk]
        for utt in seg.feed(piece):
            t0 = time.perf_counter()
            result = hearing.on_utterance(utt)
            if result is None:  # tentative: recognised while the hangover runs
                tally.compute_s += time.perf_counter() - t0
                continue
            heard, ready_s = result
            owner = _owner(placed, utt.start, utt.start + len(utt.samples))
            entry = owner.entry if owner else None
            t1 = time.perf_counter()
            if heard is not None and not heard.bare:
                interp = scenes.interpreter(entry) if entry else Interpreter(
                    listener.graph, rule_parser=draft_rule)
                t1 = time.perf_counter()  # a fresh conversation is the benchmark's, not speech's
                listener.decide(heard, interp)
            spent = time.perf_counter() - t1
            tally.compute_s += time.perf_counter() - t0
            if owner is None or heard is None:
                continue
            if entry is None:
                # Chatter the robot answers: acts on, asks about, or says it did not catch.
                answered = not heard.ignored and not heard.bare
                tally.false_wakes += answered
                tally.wake_hits += 1
                tally.chatter_log.append({
                    "said": owner.text, "scene": scene, "n_best": heard.n_best,
                    "scores": [round(x, 3) for x in heard.scores],
                    "wake_score": round(heard.wake_score, 3), "bare": heard.bare,
                    "chosen": heard.chosen, "answered": answered})
                continue
            woke.add(id(owner))
            if heard.bare or id(owner) in done:
                continue
            done.add(id(owner))
            latencies.append(ready_s + spent)
            _score(heard, owner, entry, scenes, tally, by_voice, listener)
            tally.log[-1]["latency_s"] = round(ready_s + spent, 3)
    for p in placed:
        if p.entry is None:
            tally.chatter_s += (p.end - p.start) / SAMPLE_RATE
        else:
            tally.commands += 1
            by_voice.setdefault(p.voice, [0, 0])[1] += 1
            if id(p) not in done:
                tally.log.append({"said": p.text, "scene": p.entry.scene, "voice": p.voice,
                                  "miss": "wake" if id(p) not in woke else "bare"})
    tally.woke = len(woke)
    return tally, latencies, by_voice


def _exact(text: str, owner: Placed, entry: Entry, scenes: Scenes) -> bool:
    """Whether the text gives the command's expected intent."""
    if entry.category == "dev":
        expect = scenes.interpreter(entry).interpret(owner.text).to_json()
        got = scenes.interpreter(entry).interpret(text).to_json()
        return bool(got.get("intent") == expect.get("intent") and got.get("error") ==
                    expect.get("error"))
    return matches(entry.expect, scenes.interpreter(entry).interpret(text).to_json())


def _score(heard: Heard, owner: Placed, entry: Entry, scenes: Scenes, tally: Tally,
           by_voice: dict[str, list[int]], listener: Listener) -> None:
    text = heard.chosen or heard.heard
    errs, n = word_errors(owner.text, text)
    tally.errors += errs
    tally.words += n
    exact = heard.chosen is not None and _exact(heard.chosen, owner, entry, scenes)
    tally.exact += exact
    tally.asked += heard.unsure
    by_voice.setdefault(owner.voice, [0, 0])[0] += exact
    row: dict[str, Any] = {
        "said": owner.text, "scene": entry.scene, "voice": owner.voice,
        "n_best": heard.n_best, "scores": [round(x, 3) for x in heard.scores],
        "wake_score": round(heard.wake_score, 3), "chosen": heard.chosen,
        "unsure": heard.unsure, "word_errors": errs, "exact": exact}
    if not exact:
        # A miss is the recogniser's (no hypothesis gives the intent), the chooser's (one
        # did, another or none was taken) or the parser's (the words were right).
        ranked = candidates_of(heard, listener.words(scenes.graph(entry.scene)),
                               listener.confidence)
        right = [t for t, _ in ranked if _exact(t, owner, entry, scenes)]
        words_right = any(word_errors(owner.text, t)[0] == 0 for t, _ in ranked)
        row["right_hypotheses"] = right
        row["miss"] = "parser" if words_right and not right else (
            "chooser" if right else "recogniser")
    tally.log.append(row)


def _vad_rows(stream: np.ndarray, clean: np.ndarray, condition: str) -> list[Metric]:
    """Frame accuracy of each detector against the clean stream's speech frames."""
    n = min(len(stream), 120 * SAMPLE_RATE) // WINDOW * WINDOW
    frames = clean[:n].astype(np.float64).reshape(-1, WINDOW)
    truth = np.sqrt((frames ** 2).mean(axis=1)) > 100.0  # espeak's silence is digital zero
    rows = []
    for name in ("silero", "energy"):
        seg = Segmenter(create_vad(name))
        seg.record_probabilities = True
        seg.feed(stream[:n])
        said = np.asarray(seg.probabilities) >= seg.config.on
        rows.append(Metric("vad_frame_accuracy", round(float(np.mean(said == truth)), 4),
                           "ratio", {"vad": name, "noise": condition}))
    return rows


@suite("speech")
def run(opts: BenchOptions, progress: Progress) -> list[Metric]:
    """The speech suite (see the module docstring)."""
    entries = _entries(opts)
    chatter = load_chatter()
    backend = str(opts.extra.get("backends", "whisper"))
    conditions = str(opts.extra.get("conditions", "clean,10" if opts.quick else
                                    "clean,20,10")).split(",")
    scenes = Scenes()
    options: dict[str, Any] = {"model_path": opts.extra["whisper_model"]} if opts.extra.get(
        "whisper_model") else {}
    confidence = Confidence.of(_speech_settings(opts))
    report_in = read_report(str(opts.extra["replay"])) if opts.extra.get("replay") else None
    listener = Listener(scenes.graph("blocks"), backend, vad=str(opts.extra.get("vad",
                                                                              "silero")),
                        confidence=confidence, **options)
    if report_in is not None:
        corpus = str(report_in["settings"].get("corpus", "unseen"))
        return replay(report_in, listener, _by_text(corpus), scenes,
                      lambda text, said, entry: _exact(text, Placed(said, 0, 0, entry), entry,
                                                       scenes),
                      {"backend": backend, "corpus": corpus})
    report: dict[str, Any] = {"settings": {k: v for k, v in opts.extra.items()
                                           if k != "report"}, "conditions": {}}
    rows: list[Metric] = []
    progress.start("speech", len(conditions))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for shift, condition in enumerate(conditions):
            clean, placed = build_stream(entries, chatter, folder, shift)
            snr = CONDITIONS[condition]
            stream = clean if snr is None else mix_noise(clean, snr, folder)
            rows += _vad_rows(stream, clean, condition)
            tally, lat, by_voice = _run_by_scene(listener, stream, placed, scenes)
            rows += _rows(tally, lat, by_voice, {"backend": backend, "noise": condition,
                                                 "corpus": opts.extra.get("corpus", "unseen")})
            report["conditions"][condition] = {"misses": _miss_counts(tally.log),
                                               "commands": tally.log,
                                               "chatter_woke": tally.chatter_log,
                                               "chatter_s": round(tally.chatter_s, 2)}
            progress.advance()
    if opts.extra.get("report"):
        Path(str(opts.extra["report"])).write_text(json.dumps(report, indent=1) + "\n")
    return rows


def _speech_settings(opts: BenchOptions) -> SpeechSettings:
    """The speech settings with the thresholds given by `--set`, checked as in a TOML file."""
    try:
        return SpeechSettings(**{key: opts.extra[key] for key in Confidence.SETTINGS.values()
                                 if key in opts.extra})
    except ValidationError as exc:
        raise BenchSettingError("; ".join(f"--set {'.'.join(map(str, e['loc']))}={e['input']}: "
                                          f"{e['msg']}" for e in exc.errors())) from None


def _miss_counts(log: list[dict[str, Any]]) -> dict[str, int]:
    """How many commands were missed, by kind."""
    counts: dict[str, int] = {}
    for row in log:
        if "miss" in row:
            counts[row["miss"]] = counts.get(row["miss"], 0) + 1
    return counts


def _run_by_scene(listener: Listener, stream: np.ndarray, placed: list[Placed],
                  scenes: Scenes) -> tuple[Tally, list[float], dict[str, list[int]]]:
    """The stream heard with each command's own scene vocabulary (the prompt or grammar)."""
    total = Tally()
    lat: list[float] = []
    by_voice: dict[str, list[int]] = {}
    cut = 0
    scene_of = [p.entry.scene if p.entry else None for p in placed]
    i = 0
    while i < len(placed):
        scene = next((s for s in scene_of[i:] if s), "blocks")
        j = i
        while j < len(placed) and (scene_of[j] in (None, scene)):
            j += 1
        part = placed[i:j]
        end = part[-1].end + int(GAP_S * SAMPLE_RATE)
        listener.refresh(scenes.graph(scene))
        t, la, bv = run_stream(listener, stream[cut:end],
                               [Placed(p.text, p.start - cut, p.end - cut, p.entry, p.voice)
                                for p in part], scenes)
        for f in Tally.__dataclass_fields__:
            setattr(total, f, getattr(total, f) + getattr(t, f))
        lat += la
        for v, (a, b) in bv.items():
            by_voice.setdefault(v, [0, 0])
            by_voice[v][0] += a
            by_voice[v][1] += b
        cut, i = end, j
    return total, lat, by_voice


def _rows(t: Tally, lat: list[float], by_voice: dict[str, list[int]],
          params: dict[str, object]) -> list[Metric]:
    minutes = t.chatter_s / 60.0
    median = float(np.median(lat)) if lat else math.nan
    rows = [
        Metric("exact_intent_rate", round(t.exact / max(t.commands, 1), 4), "ratio",
               {**params, "voice": "all", "commands": t.commands}),
        Metric("asked_rate", round(t.asked / max(t.commands, 1), 4), "ratio", params),
        Metric("word_error_rate", round(t.errors / max(t.words, 1), 4), "ratio", params),
        Metric("wake_detection_rate", round(t.woke / max(t.commands, 1), 4), "ratio", params),
        Metric("false_wakes_per_minute", round(t.false_wakes / max(minutes, 1e-9), 3), "1/min",
               {**params, "minutes_of_other_speech": round(minutes, 2)}),
        Metric("chatter_wakes_per_minute", round(t.wake_hits / max(minutes, 1e-9), 3), "1/min",
               {**params, "minutes_of_other_speech": round(minutes, 2)}),
        Metric("end_of_speech_to_intent_s", round(median, 3), "s",
               {**params, "stat": "median"}),
        Metric("end_of_speech_to_intent_s",
               round(percentile(lat, 0.9), 3), "s",
               {**params, "stat": "p90"}),
        Metric("realtime_factor", round(t.compute_s / max(t.audio_s, 1e-9), 4), "ratio",
               params),
    ]
    rows += [Metric("exact_intent_rate", round(a / max(b, 1), 4), "ratio",
                    {**params, "voice": v, "commands": b}) for v, (a, b) in sorted(
                        by_voice.items())]
    return rows
