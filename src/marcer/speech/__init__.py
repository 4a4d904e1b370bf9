"""Speech at the edge of the system: audio in, wake word, speech to text, spoken replies.

Pipeline: `audio` (WAV, PCM, microphone, mic gate) → `wakeword` (hey fetch) → `asr`
(the backends of `marcer.plugins.SPEECH_BACKENDS`: pocketsphinx with the scene's `grammar`,
whisper) → `pipeline` (best interpretable hypothesis → `SpeechPorts.say`); `tts` speaks
every reply.
"""

from marcer.speech.asr import Recognizer, Transcript, create
from marcer.speech.audio import MicGate, Microphone, NoAudioDevice, read_wav, write_wav
from marcer.speech.pipeline import Heard, Listener, SpeechPart, SpeechPorts
from marcer.speech.tts import Speaker, synthesize
from marcer.speech.wakeword import WakeWordSpotter

__all__ = ["Heard", "Listener", "MicGate", "Microphone", "NoAudioDevice", "Recognizer",
           "Speaker", "SpeechPart", "SpeechPorts", "Transcript", "WakeWordSpotter", "create",
           "read_wav", "synthesize", "write_wav"]
