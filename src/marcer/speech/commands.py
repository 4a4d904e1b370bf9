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
    from marcer.scene.graph import SceneGraph
    from marcer.scene.spec import SceneError, load_scene
    from marcer.speech.audio import Microphone, read_wav
    settings = load_settings()
    try:
        graph = SceneGraph(load_scene(args.scene or DEFAULT_SCENE))
    except (SceneError, OSError) as exc:
        print(f"marcer listen: {exc}", file=sys.stderr)
        return EXIT_UNUSABLE
    if args.continuous:
        return listen_continuously(args, graph, settings)
    t0 = time.perf_counter()
    samples = _open(args, lambda: read_wav(args.wav) if args.wav else
                    Microphone(args.seconds).read_all())
    if isinstance(samples, int):
        return samples
    listener, interpreter = _conversation(graph, args.backend, settings)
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


def _open(args: argparse.Namespace, opener: Any) -> Any:
    """What opener() gives (the recording or the microphone), or the exit code after one
    line on stderr (and the JSON error line with --json)."""
    from marcer.speech.audio import NoAudioDevice

    try:
        return opener()
    except NoAudioDevice as exc:
        print(f"marcer listen: {exc.failure.sentence}", file=sys.stderr)
        _emit({"woke": False, "heard": "", "n_best": [], "intent": None,
               "error": ErrorCode.NO_AUDIO_DEVICE.value, "reason": str(exc),
               "seconds": 0.0}, args.json, f"NO_AUDIO_DEVICE: {exc}")
        return EXIT_FAILED
    except (OSError, EOFError) as exc:
        print(f"marcer listen: cannot read {args.wav}: {exc}", file=sys.stderr)
        return EXIT_UNUSABLE


def _conversation(graph: Any, backend: str | None, settings: Any) -> tuple[Any, Any]:
    """A listener by the settings, and a conversation over the scene."""
    from marcer.language.interpreter import Interpreter
    from marcer.language.rulegen import draft_rule
    from marcer.speech.pipeline import Listener

    return (Listener.for_settings(graph, settings, backend=backend),
            Interpreter(graph, wake_word=settings.wake_word, rule_parser=draft_rule))


def listen_continuously(args: argparse.Namespace, graph: Any, settings: Any) -> int:
    """The always-on microphone (or a WAV heard as a live stream): one line per utterance
    addressed to the robot, until Ctrl-C or the end of the recording."""
    import queue

    from marcer.speech.audio import Microphone, WavSource
    from marcer.speech.stream import ListeningThread

    source = _open(args, lambda: WavSource(args.wav) if args.wav else Microphone(None))
    if isinstance(source, int):
        return source
    listener, interpreter = _conversation(graph, args.backend, settings)
    heard_q: queue.Queue[Any] = queue.Queue()
    thread = ListeningThread(source, listener, lambda h, at: heard_q.put((h, at)))
    if not args.json:
        print(f"listening for “{listener.wake_word}” (Ctrl-C stops)", file=sys.stderr)
    thread.start()
    try:
        while thread.is_alive() or not heard_q.empty():
            try:
                heard, spoken_at = heard_q.get(timeout=0.2)
            except queue.Empty:
                continue
            _report(listener.decide(heard, interpreter), interpreter, spoken_at, args.json)
    except KeyboardInterrupt:
        pass
    finally:
        thread.stop()
    if thread.failure is not None:
        print(f"marcer listen: {thread.failure.failure.sentence} ({thread.failure})",
              file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


def _report(heard: Any, interpreter: Any, spoken_at: float, as_json: bool) -> None:
    out: dict[str, Any] = {**heard.to_json(), "intent": None,
                           "latency_s": round(time.monotonic() - spoken_at, 3)}
    if heard.ignored:
        return
    if heard.chosen is not None and not heard.unsure:
        result = interpreter.interpret(heard.chosen)
        out["intent"] = result.to_json()["intent"]
        out["reply"] = result.reply
    _emit(out, as_json, "(wake word; listening for the command)" if heard.bare
          else _describe(out))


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
