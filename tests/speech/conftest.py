"""Speech fixtures: real audio synthesised with espeak-ng, cached for the session."""

from __future__ import annotations

import re
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from marcer.speech.tts import synthesize

VOICE = "en-us"
"""The voice the fixtures speak with (espeak-ng's default)."""

needs_espeak = pytest.mark.skipif(shutil.which("espeak-ng") is None,
                                  reason="espeak-ng is not installed (scripts/system-deps.sh)")


@pytest.fixture(scope="session")
def speak(tmp_path_factory: pytest.TempPathFactory) -> Callable[..., Path]:
    """speak(text, voice=VOICE, speed=165) → a WAV file of the text."""
    folder = tmp_path_factory.mktemp("speech")

    def make(text: str, voice: str = VOICE, speed: int = 165) -> Path:
        name = re.sub(r"[^a-z0-9]+", "-", f"{voice}-{speed}-{text}".lower())[:80]
        path = folder / f"{name}.wav"
        if not path.exists():
            synthesize(text, path, voice, speed)
        return path
    return make
