"""Speech at the edge of the system: audio in, wake word, speech to text, spoken replies.

Pipeline: `audio` (WAV, PCM, microphone, mic gate) → `wakeword` (hey fetch) → `asr`
(backend registry: pocketsphinx with the scene's `grammar`, whisper) → `pipeline`
(best interpretable hypothesis → System.say) ; `tts` speaks every reply.
"""

from marcer.speech.asr import BACKENDS, Recognizer, Transcript, create, register
from marcer.speech.audio import MicGate, Microphone, NoAudioDevice, read_wav, write_wav
from marcer.speech.pipeline import Heard, Listener, SpeechPart
from marcer.speech.tts import Speaker, synthesize
from marcer.speech.wakeword import WakeWordSpotter

__all__ = ["BACKENDS", "Heard", "Listener", "MicGate", "Microphone", "NoAudioDevice",
           "Recognizer", "Speaker", "SpeechPart", "Transcript", "WakeWordSpotter", "create",
           "read_wav", "register", "synthesize", "write_wav"]
