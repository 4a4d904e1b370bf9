"""The extension points' names: perception modes, speech backends, voice activity detectors
and language backends.

Each name maps to where its implementation lives ("package.module:attribute"), imported at
its first use, as ROS pluginlib and Python entry points do. The CLI's choices, the settings,
ROS options and scenario files check a name here without loading the simulator, the camera
pipeline or the audio libraries, and the core names an edge's implementation without
importing it (tests/test_layers.py checks imports; tests/test_plugins.py that every target
loads and has the right type). Planner engines (`planning.engines.ENGINES`), task types
(`manipulation.tasks.TaskFactory`) and robots (`robots`) are cheap to build and register
the objects themselves.
"""

from __future__ import annotations

from marcer.registry import Plugins

PERCEPTION_MODES = Plugins("perception mode", default="mocap")
"""`perception.PerceptionMode` subclasses; each class carries its default rate."""
PERCEPTION_MODES.declare("mocap", "marcer.perception.mocap:MocapPerception",
                         "true poses with noise (the motion-capture stand-in)")
PERCEPTION_MODES.declare("rgbd", "marcer.perception.rgbd:RgbdPerception",
                         "the head camera's images through the RGB-D pipeline")

SPEECH_BACKENDS = Plugins("speech backend", default="whisper")
"""`speech.asr.Recognizer` subclasses. Whisper is the default: 0.68 exact intent on the
unseen commands heard clean in one continuous stream (`marcer bench speech`); the grammar
reached 0.33 on 40 of them heard one file each, and takes only 138 of the 315 sentences."""
SPEECH_BACKENDS.declare("pocketsphinx", "marcer.speech.asr:PocketsphinxRecognizer",
                        "a grammar of the current scene (offline)")
SPEECH_BACKENDS.declare("whisper", "marcer.speech.asr:WhisperRecognizer",
                        "faster-whisper tiny.en with a vocabulary prompt (offline)")

VOICE_ACTIVITY = Plugins("voice activity detector", default="silero")
"""`speech.vad.Vad` subclasses: what cuts the microphone's stream into utterances."""
VOICE_ACTIVITY.declare("silero", "marcer.speech.vad:SileroVad",
                       "Silero VAD v6 (the ONNX model inside faster-whisper)")
VOICE_ACTIVITY.declare("energy", "marcer.speech.vad:EnergyVad",
                       "energy over a running noise floor (no model)")

LANGUAGE_BACKENDS = Plugins("language backend", default="grammar")
"""Language backends: each target takes the Settings and returns the Interpreter's `RuleParser`."""
LANGUAGE_BACKENDS.declare("grammar", "marcer.language.backends:grammar",
                          "the built-in grammar (offline, deterministic)")
LANGUAGE_BACKENDS.declare("llm", "marcer.language.backends:llm",
                          "an OpenAI-compatible server (llm_base_url) reads every command")
