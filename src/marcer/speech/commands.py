"""What `marcer listen` and `marcer say-test` do (cli.py parses the arguments)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from marcer.errors import ErrorCode, sentence

EXIT_OK, EXIT_FAILED, EXIT_UNUSABLE = 0, 1, 2
DEFAULT_SCENE = Path("examples/scenes/blocks.yaml")


def _emit(obj: dict[str, Any], as_json: bool, text: str) -> None:
    if as_json:
        sys.stdout.write(json.dumps(obj) + "\n")
    else:
        print(text)


def listen(args: argparse.Namespace) -> int:
    """Hear one recording (or the microphone) and print what was heard and meant."""
    from marcer.config import load_settings
    from marcer.language.interpreter import Interpreter
    from marcer.language.rulegen import draft_rule
    from marcer.scene.graph import SceneGraph
    from marcer.scene.spec import SceneError, load_scene
    from marcer.speech.audio import Microphone, NoAudioDevice, read_wav
    from marcer.speech.pipeline import Listener

    settings = load_settings()
    try:
        graph = SceneGraph(load_scene(args.scene or DEFAULT_SCENE))
    except (SceneError, OSError) as exc:
        print(f"marcer listen: {exc}", file=sys.stderr)
        return EXIT_UNUSABLE
    t0 = time.perf_counter()
    try:
        samples = read_wav(args.wav) if args.wav else Microphone(args.seconds).read_all()
    except NoAudioDevice as exc:
        print(f"marcer listen: {exc.failure.sentence}", file=sys.stderr)
        _emit({"woke": False, "heard": "", "n_best": [], "intent": None,
               "error": ErrorCode.NO_AUDIO_DEVICE.value, "reason": str(exc),
               "seconds": 0.0}, args.json, f"NO_AUDIO_DEVICE: {exc}")
        return EXIT_FAILED
    except (OSError, EOFError) as exc:
        print(f"marcer listen: cannot read {args.wav}: {exc}", file=sys.stderr)
        return EXIT_UNUSABLE
    listener = Listener.for_settings(graph, settings, backend=args.backend)
    interpreter = Interpreter(graph, wake_word=settings.wake_word, rule_parser=draft_rule)
    found = listener.hear(samples, interpreter)
    out: dict[str, Any] = {"woke": False, "heard": "", "n_best": [], "intent": None,
                           "error": None}
    if found:
        heard = found[0]
        out.update(heard.to_json())
        if heard.chosen is not None:
            result = interpreter.interpret(heard.chosen)
            out["intent"] = result.to_json()["intent"]
            out["reply"] = result.reply
    out["seconds"] = round(time.perf_counter() - t0, 3)
    out["backend"] = listener.backend
    _emit(out, args.json, _describe(out))
    return EXIT_OK if out["woke"] and out["error"] is None else EXIT_FAILED


def _describe(out: dict[str, Any]) -> str:
    if not out["woke"]:
        return "no wake word heard"
    lines = [f"heard:  {out['heard']!r}", f"n-best: {out['n_best']}"]
    lines.append(f"intent: {json.dumps(out['intent'])}" if out["intent"] else
                 f"error:  {out['error']}")
    return "\n".join(lines)


def say_test(args: argparse.Namespace) -> int:
    """Speak every error sentence (to WAV files with --wav-dir, else to the speaker)."""
    from marcer.speech.audio import NoAudioDevice, wav_seconds
    from marcer.speech.tts import Speaker

    speaker = Speaker("wav" if args.wav_dir else "speaker", args.wav_dir)
    spoken: list[dict[str, Any]] = []
    for code in ErrorCode:
        text = sentence(code)
        try:
            path = speaker.speak(text)
        except NoAudioDevice as exc:
            print(f"marcer say-test: {exc.failure.sentence}", file=sys.stderr)
            _emit({"spoken": spoken, "error": ErrorCode.NO_AUDIO_DEVICE.value,
                   "reason": str(exc)}, args.json, f"NO_AUDIO_DEVICE: {exc}")
            return EXIT_FAILED
        except RuntimeError as exc:
            print(f"marcer say-test: {exc}", file=sys.stderr)
            return EXIT_UNUSABLE
        entry = {"code": code.value, "sentence": text, "wav": str(path) if path else None,
                 "seconds": round(wav_seconds(path), 3) if path else None}
        spoken.append(entry)
        if not args.json:
            print(f"{code.value:<24} {text}" + (f"  → {path}" if path else ""))
    if args.json:
        _emit({"spoken": spoken, "error": None}, True, "")
    return EXIT_OK
