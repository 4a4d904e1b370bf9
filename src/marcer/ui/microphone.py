"""Push-to-talk from the browser's microphone, and the server-side check of every recording
(the page's scripts and buttons are in `ui.mic_page`).

viser has no microphone widget, so the button is plain HTML (`gui.add_html`) whose inline
handlers record with getUserMedia + Web Audio, encode a 16-bit mono PCM WAV in the page and
hand it to the hidden file input of the "Send a recording (WAV)" upload button. The audio
then travels over viser's own websocket like any uploaded file, and the server checks it
(`check_recording`) before it becomes an `Audio` event: the same path as a WAV upload.

The always-on stream keeps every sample however slow either side is. The page captures in
an AudioWorklet (the audio thread: a busy page thread cannot lose samples, as a
ScriptProcessor's callbacks do) and keeps what it captured until the server acknowledges
it. One upload is in flight at a time, named by its stream and first sample
(`stream_name`); the next, sent as soon as the acknowledgement lands, carries everything
gathered meanwhile. One at a time because viser's upload callback reads the button's
latest value: uploads that finished before their callbacks ran (a burst after a stall) were
all read as the newest. An upload not acknowledged in RESEND_MS is sent again from the
same first sample with what gathered since, so whichever the callback reads holds the
other. The server (`StreamCursor`) takes only samples it has not had and writes
how far it got into the ack element (`stream_ack_html`).
"""

from __future__ import annotations

import html
import io
import os
import re
import tempfile
import wave
from dataclasses import dataclass
from pathlib import Path

import numpy as np

UPLOAD_LABEL = "Send a recording (WAV)"
"""The upload button the microphone's WAV goes through (the page finds it by this label)."""
MIC_FILENAME = "microphone.wav"
"""The name the page gives its recordings, so the log can say where one came from."""
MAX_BYTES = 8 * 1024 * 1024
"""Larger uploads are refused before they are parsed (30 s of 48 kHz stereo is 5.5 MB)."""
MIN_S = 0.5
"""Shorter recordings are refused: too short for "hey fetch" and a command."""
MAX_S = 30.0
"""Longer recordings are refused; the page stops recording at this length."""
RATES_HZ = (8000, 192000)
"""The sample rates accepted (inclusive)."""
WIDTHS = (1, 2, 4)
"""Sample widths in bytes that speech.audio.read_wav can convert."""
STREAM_PREFIX = "microphone-stream-"
"""How the always-on microphone's chunks are named (they feed the live stream, not Audio):
the prefix, the stream's id, its first sample's index in the stream (`stream_name`)."""
_STREAM_NAME = re.compile(r"microphone-stream-([a-z0-9]{1,16})-([0-9]{1,12})\.wav")
CHUNK_S = 0.25
"""Seconds of audio per chunk the page streams (the page rounds up to its buffer, 0.256 s)."""
KEEP_S = 20.0
"""The page keeps at most this much audio the server has not acknowledged (older is lost,
and the server logs the gap): a chunk is normally CHUNK_S, longer after a stall."""
RESEND_MS = 1000
"""A chunk not acknowledged this long is sent again with what came since: on a page whose
thread is starved an acknowledgement took 1-4.5 s to land, and waiting for it held the
audio back (a command reached the server 12 s after it was said)."""
MAX_CHUNK_BYTES = 4 * 1024 * 1024
"""A chunk holds at most KEEP_S of audio: 1.9 MB at 48 kHz."""
ACK_ID = "marcer-mic-ack"
"""The element the server writes its acknowledgement into, and the page reads it from."""


@dataclass(frozen=True)
class RecordingCheck:
    """What the server made of an uploaded recording."""

    seconds: float = 0.0
    """Its duration (s), when it could be read."""
    problem: str | None = None
    """Why it is refused (a short phrase for the UI), or None when it can be heard."""

    @property
    def ok(self) -> bool:
        """Whether the recording may be passed to speech."""
        return self.problem is None


def check_recording(data: bytes) -> RecordingCheck:
    """Parse an uploaded WAV without trusting it: size, format, rate and duration limits."""
    if len(data) > MAX_BYTES:
        return RecordingCheck(problem=f"it is too large ({len(data) / 1e6:.1f} MB; "
                                      f"at most {MAX_BYTES / 1e6:.1f} MB)")
    try:
        with wave.open(io.BytesIO(data), "rb") as w:
            rate, channels, width = w.getframerate(), w.getnchannels(), w.getsampwidth()
            frames = w.getnframes()
            raw = w.readframes(frames)
    except (wave.Error, EOFError, ValueError) as exc:  # not RIFF, truncated, not PCM
        return RecordingCheck(problem=f"it is not a readable PCM WAV file ({exc or 'empty'})")
    if not RATES_HZ[0] <= rate <= RATES_HZ[1] or channels not in (1, 2) or width not in WIDTHS:
        return RecordingCheck(problem=f"its format is not supported ({rate} Hz, {channels} "
                                      f"channel(s), {8 * width}-bit)")
    seconds = len(raw) // (channels * width) / rate
    if seconds < MIN_S:
        return RecordingCheck(seconds, f"it is too short ({seconds:.1f} s; hold the button "
                                       "while you speak)")
    if seconds > MAX_S:
        return RecordingCheck(seconds, f"it is too long ({seconds:.0f} s; at most "
                                       f"{MAX_S:.0f} s)")
    return RecordingCheck(seconds)


UPLOAD_PREFIX = "marcer-upload-"
"""Saved recordings are named so that pruning touches only them, never a neighbour's file."""


def save_recording(wav: bytes, folder: Path | None = None, keep: int = 20) -> Path:
    """Write an accepted recording for speech to read, then delete all but the newest `keep`."""
    where = folder or Path(tempfile.gettempdir())
    where.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=UPLOAD_PREFIX, suffix=".wav", dir=where)
    with os.fdopen(fd, "wb") as f:
        f.write(wav)
    path = Path(name)
    prune_recordings(where, keep, spare=path)
    return path


def prune_recordings(folder: Path, keep: int, spare: Path | None = None) -> int:
    """Delete saved recordings in folder beyond the newest `keep` (spare always stays, and
    counts as one of them); return how many were deleted."""
    def age(p: Path) -> float:
        try:
            return p.stat().st_mtime
        except FileNotFoundError:  # another process pruned it meanwhile
            return 0.0

    others = sorted((p for p in folder.glob(f"{UPLOAD_PREFIX}*.wav") if p != spare),
                    key=age, reverse=True)
    gone = others[max(0, keep - (spare is not None)):]
    for old in gone:
        old.unlink(missing_ok=True)
    return len(gone)


def stream_name(stream_id: str, first: int) -> str:
    """The file name of a stream chunk whose first sample is the stream's sample `first`."""
    return f"{STREAM_PREFIX}{stream_id}-{first}.wav"


def stream_position(name: str) -> tuple[str, int] | None:
    """(stream id, first sample) from a stream chunk's name; None for any other name."""
    m = _STREAM_NAME.fullmatch(name)
    return (m.group(1), int(m.group(2))) if m else None


def stream_ack_html(stream_id: str = "", have: int = 0) -> str:
    """The hidden element that tells the page how many samples of its stream arrived."""
    return (f'<span id="{ACK_ID}" data-stream="{html.escape(stream_id)}" '
            f'data-have="{int(have)}" style="display:none"></span>')


@dataclass
class StreamCursor:
    """How much of the page's stream the server has taken (samples at the page's rate), so
    that chunks sent again or overlapping are taken once and gaps are counted."""

    stream_id: str = ""
    have: int = 0
    """Samples of the stream taken so far (the next one expected)."""
    lost: int = 0
    """Samples that never arrived (the page gave up keeping them)."""

    def take(self, stream_id: str, first: int, samples: np.ndarray) -> np.ndarray:
        """The samples of a chunk not taken before (a new stream id starts afresh)."""
        if stream_id != self.stream_id:
            self.stream_id, self.have, self.lost = stream_id, 0, 0
        if first > self.have:
            self.lost += first - self.have
            self.have = first
        fresh = samples[self.have - first:]
        self.have += len(fresh)
        return fresh


def stream_chunk(data: bytes) -> tuple[bytes, int] | str:
    """A chunk of the page's always-on stream as (16-bit mono PCM, rate), or why it is not
    used (it is parsed without trusting it, like a recording)."""
    if len(data) > MAX_CHUNK_BYTES:
        return f"a stream chunk is too large ({len(data)} bytes)"
    try:
        with wave.open(io.BytesIO(data), "rb") as w:
            rate, channels, width = w.getframerate(), w.getnchannels(), w.getsampwidth()
            raw = w.readframes(w.getnframes())
    except (wave.Error, EOFError, ValueError) as exc:
        return f"a stream chunk is not a readable PCM WAV ({exc or 'empty'})"
    if not RATES_HZ[0] <= rate <= RATES_HZ[1] or channels != 1 or width != 2:
        return f"a stream chunk's format is not supported ({rate} Hz, {channels} channel(s), " \
               f"{8 * width}-bit)"
    return raw, rate
