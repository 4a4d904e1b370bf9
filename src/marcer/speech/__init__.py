"""Speech at the edge of the system: audio in, voice activity, wake word, speech to text,
spoken replies.

Pipeline: `audio` (WAV, PCM, microphone, mic gate) → `vad` (the detectors of
`marcer.plugins.VOICE_ACTIVITY`; the live segmenter) → `wakeword` / `asr` (the backends of
`marcer.plugins.SPEECH_BACKENDS`: whisper, which scores the wake word itself, and
pocketsphinx with the scene's `grammar`) → `repair` (scene names, words found again by
sound with `phonetic`, ranking) → `pipeline` (the hypothesis the parser can use) → `part`
(→ `SpeechPorts.say`; "Did you say …?" when unsure); `stream` runs it always on, in a
thread; `tts` speaks every reply.
"""

from marcer.speech.asr import Recognizer, Transcript, create
from marcer.speech.audio import MicGate, Microphone, NoAudioDevice, read_wav, write_wav
from marcer.speech.part import SpeechPart, SpeechPorts
from marcer.speech.pipeline import Confidence, Heard, Hearing, Listener
from marcer.speech.stream import ListeningThread, QueueSource
from marcer.speech.tts import Speaker, synthesize
from marcer.speech.vad import Segmenter, create_vad
from marcer.speech.wakeword import WakeWordSpotter

__all__ = ["Confidence", "Hearing", "Heard", "Listener", "ListeningThread", "MicGate",
           "Microphone", "NoAudioDevice", "QueueSource", "Recognizer", "Segmenter", "Speaker",
           "SpeechPart", "SpeechPorts", "Transcript", "WakeWordSpotter", "create", "create_vad",
           "read_wav", "synthesize", "write_wav"]
