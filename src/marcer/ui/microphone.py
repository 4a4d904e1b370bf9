"""Push-to-talk from the browser's microphone, and the server-side check of every recording.

viser has no microphone widget, so the button is plain HTML (`gui.add_html`) whose inline
handlers record with getUserMedia + Web Audio, encode a 16-bit mono PCM WAV in the page and
hand it to the hidden file input of the "Send a recording (WAV)" upload button. The audio
then travels over viser's own websocket like any uploaded file, and the server checks it
(`check_recording`) before it becomes an `Audio` event: the same path as a WAV upload.
"""

from __future__ import annotations

import html
import io
import os
import tempfile
import wave
from dataclasses import dataclass
from pathlib import Path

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


# The page's side. Inline handlers run when viser inserts the HTML (a <script> would not);
# the first press defines window.marcerPtt once, later events call into it.
_JS = r"""
if (!window.marcerPtt) window.marcerPtt = (function () {
  var UPLOAD = %(upload)s, NAME = %(name)s, MIN_S = %(min_s)s, MAX_S = %(max_s)s;
  var TAP_MS = 400, IDLE = 'Hold to talk';
  var s = {state: 'idle', latched: false, chunks: [], n: 0};
  function show(label, note, state) {
    var b = document.getElementById('marcer-ptt');
    var t = document.getElementById('marcer-ptt-note');
    if (b) { b.textContent = label; b.setAttribute('data-state', state || s.state); }
    if (t) t.textContent = note || '';
  }
  function cleanup() {
    if (s.proc) { s.proc.onaudioprocess = null; s.proc.disconnect(); }
    if (s.src) s.src.disconnect();
    if (s.stream) s.stream.getTracks().forEach(function (t) { t.stop(); });
    if (s.ctx) s.ctx.close();
    s.proc = s.src = s.stream = s.ctx = null;
  }
  function fail(note) { cleanup(); s.state = 'idle'; show(IDLE, note); }
  function why(e) {
    var n = e && e.name;
    if (n === 'NotAllowedError' || n === 'SecurityError')
      return 'Microphone permission was denied: allow the microphone for this page ' +
             '(the icon left of the address) and try again.';
    if (n === 'NotFoundError' || n === 'OverconstrainedError')
      return 'No microphone was found: plug one in, or send a WAV recording below.';
    if (n === 'NotReadableError') return 'The microphone is busy or could not be opened.';
    return 'The microphone could not start (' + (n || e) + ').';
  }
  function context() {
    // A 16 kHz context lets the browser resample; Firefox refuses a mismatched rate.
    try { return new AudioContext({sampleRate: 16000}); } catch (e) { return new AudioContext(); }
  }
  function source(stream) {
    try { return s.ctx.createMediaStreamSource(stream); } catch (e) {
      s.ctx.close(); s.ctx = new AudioContext(); s.ctx.resume();
      return s.ctx.createMediaStreamSource(stream);
    }
  }
  async function start() {
    if (!window.isSecureContext || !navigator.mediaDevices ||
        !navigator.mediaDevices.getUserMedia) {
      show(IDLE, 'The microphone needs a secure page: open it as http://localhost or ' +
           'http://127.0.0.1 (or over https), or send a WAV recording below.', 'idle');
      return;
    }
    s.state = 'starting'; s.chunks = []; s.n = 0;
    s.ctx = context();  // made inside the press, so the autoplay policy lets it run
    show('Listening…', 'Starting the microphone…');
    try {
      s.stream = await navigator.mediaDevices.getUserMedia(
        {audio: {channelCount: 1, echoCancellation: true, noiseSuppression: false}});
    } catch (e) { fail(why(e)); return; }
    if (s.state !== 'starting') { cleanup(); return; }
    try {
      s.src = source(s.stream);
      s.proc = s.ctx.createScriptProcessor(4096, 1, 1);
      var mute = s.ctx.createGain(); mute.gain.value = 0;
      s.proc.onaudioprocess = function (ev) {
        if (s.state !== 'recording') return;
        var x = ev.inputBuffer.getChannelData(0);
        s.chunks.push(new Float32Array(x)); s.n += x.length;
        if (s.n >= MAX_S * s.ctx.sampleRate) stop();
      };
      s.src.connect(s.proc); s.proc.connect(mute); mute.connect(s.ctx.destination);
      await s.ctx.resume();
    } catch (e) { fail('Recording failed (' + e + ').'); return; }
    s.state = 'recording';
    show(s.latched ? 'Listening… click to send' : 'Listening…',
         s.latched ? 'Speak, then click again.' : 'Speak, then let go.');
  }
  function wav(chunks, n, rate) {
    var buf = new ArrayBuffer(44 + 2 * n), v = new DataView(buf), o = 44;
    function str(at, t) { for (var i = 0; i < t.length; i++) v.setUint8(at + i, t.charCodeAt(i)); }
    str(0, 'RIFF'); v.setUint32(4, 36 + 2 * n, true); str(8, 'WAVE'); str(12, 'fmt ');
    v.setUint32(16, 16, true); v.setUint16(20, 1, true); v.setUint16(22, 1, true);
    v.setUint32(24, rate, true); v.setUint32(28, 2 * rate, true);
    v.setUint16(32, 2, true); v.setUint16(34, 16, true); str(36, 'data');
    v.setUint32(40, 2 * n, true);
    chunks.forEach(function (c) {
      for (var i = 0; i < c.length; i++, o += 2) {
        var x = Math.max(-1, Math.min(1, c[i]));
        v.setInt16(o, x < 0 ? x * 32768 : x * 32767, true);
      }
    });
    return new Blob([buf], {type: 'audio/wav'});
  }
  function deliver(blob) {
    // viser's upload button keeps a hidden <input type=file> beside it: fill it and fire
    // 'change', and viser's own upload code sends the file over its websocket.
    var btn = Array.prototype.find.call(document.querySelectorAll('button'),
      function (b) { return b.textContent.trim() === UPLOAD; });
    var input = btn && btn.parentElement.querySelector('input[type=file]');
    if (!input) return false;
    var dt = new DataTransfer();
    dt.items.add(new File([blob], NAME, {type: 'audio/wav'}));
    input.files = dt.files;
    input.dispatchEvent(new Event('change', {bubbles: true}));
    return true;
  }
  function stop() {
    if (s.state !== 'recording') return;
    var rate = s.ctx.sampleRate, chunks = s.chunks, n = s.n, secs = n / rate;
    s.state = 'sending'; cleanup(); s.chunks = [];
    if (secs < MIN_S) {
      s.state = 'idle';
      show(IDLE, 'Too short (' + secs.toFixed(1) + ' s): hold the button while you speak.');
      return;
    }
    show('Sending…', secs.toFixed(1) + ' s recorded.');
    var sent = deliver(wav(chunks, n, rate));
    setTimeout(function () {
      s.state = 'idle';
      show(IDLE, sent ? 'Sent ' + secs.toFixed(1) + ' s; what was heard appears in the ' +
           'conversation.' : 'Could not find the upload button; reload the page.');
    }, 800);
  }
  return {
    down: function (ev) {
      if (ev.type === 'keydown' && (ev.repeat || (ev.key !== ' ' && ev.key !== 'Enter'))) return;
      if (ev.preventDefault) ev.preventDefault();
      if (s.state === 'idle') {
        s.pressed = Date.now(); s.latched = false;
        if (ev.pointerId !== undefined && ev.target.setPointerCapture)
          ev.target.setPointerCapture(ev.pointerId);
        start();
      } else if (s.latched) stop();
    },
    up: function (ev) {
      if (ev.type === 'keyup' && ev.key !== ' ' && ev.key !== 'Enter') return;
      if (s.latched || (s.state !== 'starting' && s.state !== 'recording')) return;
      // A tap (or a press released while the browser still asks for permission) keeps
      // recording until the next click; a hold sends on release.
      if (s.state === 'starting' || Date.now() - s.pressed < TAP_MS) {
        s.latched = true;
        if (s.state === 'recording') show('Listening… click to send', 'Speak, then click again.');
      } else stop();
    },
    state: function () { return s.state; }
  };
})();
"""

_STYLE = ("width:100%;height:2.6em;border:none;border-radius:4px;font-weight:600;"
          "font-size:0.9em;color:white;background:#228be6;cursor:pointer;user-select:none;"
          "touch-action:none;")


def push_to_talk_html() -> str:
    """The button and its status line, with the recorder in inline event handlers."""
    js = "\n".join(line.strip() for line in _JS.strip().splitlines() if line.strip())
    js %= {"upload": repr(UPLOAD_LABEL), "name": repr(MIC_FILENAME), "min_s": MIN_S,
           "max_s": MAX_S}
    define = html.escape(js, quote=True)
    down = html.escape("marcerPtt.down(event);", quote=True)
    up = html.escape("window.marcerPtt && marcerPtt.up(event);", quote=True)
    return (f'<div style="padding:0 0.75em 0.5em 0.75em">'
            f'<button id="marcer-ptt" type="button" data-state="idle" style="{_STYLE}" '
            f'onpointerdown="{define}{down}" onkeydown="{define}{down}" '
            f'onpointerup="{up}" onpointercancel="{up}" onkeyup="{up}" '
            f'oncontextmenu="return false">Hold to talk</button>'
            f'<div id="marcer-ptt-note" style="font-size:0.8em;opacity:0.75;'
            f'margin-top:0.3em"></div></div>')
