"""Spoken feedback with espeak-ng (Debian): every reply to a WAV file or to the speaker.

While the robot speaks, the microphone gate is closed so it never hears itself.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Literal

from marcer.speech.audio import SAMPLE_RATE, MicGate, NoAudioDevice, read_wav

ESPEAK = "espeak-ng"
DEFAULT_SPEED_WPM = 165
Mode = Literal["off", "wav", "speaker"]


def synthesize(text: str, path: str | Path, voice: str = "en-us",
               speed_wpm: int = DEFAULT_SPEED_WPM) -> Path:
    """Speak text into a WAV file with espeak-ng and return its path."""
    exe = shutil.which(ESPEAK)
    if exe is None:
        raise RuntimeError("espeak-ng is not installed (apt-get install espeak-ng)")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run([exe, "-v", voice, "-s", str(speed_wpm), "-w", str(path), text],
                   check=True, capture_output=True, timeout=60)
    return path


class Speaker:
    """Speaks replies (mode off, wav or speaker) with the microphone gate closed meanwhile."""

    def __init__(self, mode: Mode = "off", out_dir: str | Path | None = None,
                 gate: MicGate | None = None, voice: str = "en-us"):
        self.mode: Mode = mode
        self.gate = gate or MicGate()
        self.voice = voice
        self.out_dir = Path(out_dir) if out_dir else Path(tempfile.gettempdir()) / "marcer-tts"
        self.spoken: list[str] = []
        """Every sentence spoken, in order."""
        self.files: list[Path] = []
        """The WAV files written (mode wav)."""

    def speak(self, text: str) -> Path | None:
        """Say one reply; returns the WAV file in mode wav, else None."""
        text = " ".join(text.split())
        if self.mode == "off" or not text:
            return None
        with self.gate:
            self.spoken.append(text)
            if self.mode == "wav":
                path = self.out_dir / f"{len(self.files) + 1:04d}-{_slug(text)}.wav"
                self.files.append(synthesize(text, path, self.voice))
                return path
            self._play(text)
        return None

    def _play(self, text: str) -> None:
        import sounddevice as sd

        with tempfile.TemporaryDirectory() as tmp:
            samples = read_wav(synthesize(text, Path(tmp) / "say.wav", self.voice))
        try:
            sd.play(samples, SAMPLE_RATE, blocking=True)
        except sd.PortAudioError as exc:
            raise NoAudioDevice(f"no output device could be opened ({exc})") from None


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:40] or "reply"
