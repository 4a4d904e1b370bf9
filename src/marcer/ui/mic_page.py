"""The page's side of the browser microphone: push-to-talk's button and the always-on
toggle, each with its recorder in inline event handlers (`ui.microphone` says how the audio
travels and how the server checks it)."""

from __future__ import annotations

import html

from marcer.ui.microphone import (
    ACK_ID,
    CHUNK_S,
    KEEP_S,
    MAX_S,
    MIC_FILENAME,
    MIN_S,
    RESEND_MS,
    STREAM_PREFIX,
    UPLOAD_LABEL,
)

# The page's side. Inline handlers run when viser inserts the HTML (a <script> would not);
# the first press defines the helpers (window.marcerAudio) and the recorder once, later
# events call into them.
_SHARED_JS = r"""
if (!window.marcerAudio) window.marcerAudio = (function () {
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
  function secure() {
    return window.isSecureContext && navigator.mediaDevices &&
           navigator.mediaDevices.getUserMedia;
  }
  var INSECURE = 'The microphone needs a secure page: open it as http://localhost or ' +
                 'http://127.0.0.1 (or over https), or send a WAV recording below.';
  function context() {
    // A 16 kHz context lets the browser resample; Firefox refuses a mismatched rate.
    try { return new AudioContext({sampleRate: 16000}); } catch (e) { return new AudioContext(); }
  }
  function source(s, stream) {
    try { return s.ctx.createMediaStreamSource(stream); } catch (e) {
      s.ctx.close(); s.ctx = new AudioContext(); s.ctx.resume();
      return s.ctx.createMediaStreamSource(stream);
    }
  }
  async function open(s, active, limitS, onFull, onFail) {
    // Opens the microphone into s (state 'starting'); while s.state is `active`, samples
    // gather in s.chunks and onFull() runs once limitS seconds are there. The tap loads
    // while the microphone opens, so that its first words are not lost waiting for it.
    var tapped = tap(s);
    try {
      s.stream = await navigator.mediaDevices.getUserMedia({audio: {channelCount: 1,
        echoCancellation: true, noiseSuppression: false, autoGainControl: false}});
    } catch (e) { onFail(why(e)); return false; }
    if (s.state !== 'starting') { cleanup(s); return false; }
    try {
      await capture(s, tapped, function (x) {
        if (s.state !== active) return;
        s.chunks.push(new Float32Array(x)); s.n += x.length;
        if (s.n >= limitS * s.ctx.sampleRate) onFull();
      });
    } catch (e) { onFail('The microphone could not start (' + e + ').'); return false; }
    return true;
  }
  // The tap runs on the audio thread and posts 4096-sample blocks; posted messages wait
  // while the page's thread is busy (a script processor's blocks are lost then).
  var TAP = 'class MarcerTap extends AudioWorkletProcessor {' +
    'constructor() { super(); this.b = new Float32Array(4096); this.n = 0; }' +
    'process(ins) { var x = ins[0] && ins[0][0]; if (!x) return true;' +
    'for (var k = 0; k < x.length; k++) { this.b[this.n++] = x[k];' +
    'if (this.n === 4096) { this.port.postMessage(this.b); this.b = new Float32Array(4096);' +
    'this.n = 0; } } return true; } } registerProcessor("marcer-tap", MarcerTap);';
  async function tap(s) {
    if (!s.ctx.audioWorklet || !window.AudioWorkletNode) return null;
    try {
      // window.URL: inside an inline handler a bare URL is document.URL, a string.
      var url = window.URL.createObjectURL(new Blob([TAP], {type: 'application/javascript'}));
      await s.ctx.audioWorklet.addModule(url);
      return new window.AudioWorkletNode(s.ctx, 'marcer-tap', {channelCount: 1,
        channelCountMode: 'explicit'});
    } catch (e) { return null; }
  }
  async function capture(s, tapped, onData) {
    // Mono samples through a muted tap (no echo into the speakers): an AudioWorklet, else
    // (an old browser) a script processor.
    s.src = source(s, s.stream);
    s.proc = await tapped;
    if (s.proc) s.proc.port.onmessage = function (ev) { onData(ev.data); };
    else {
      s.proc = s.ctx.createScriptProcessor(4096, 1, 1);
      s.proc.onaudioprocess = function (ev) { onData(ev.inputBuffer.getChannelData(0)); };
    }
    var mute = s.ctx.createGain(); mute.gain.value = 0;
    s.src.connect(s.proc); s.proc.connect(mute); mute.connect(s.ctx.destination);
    return s.ctx.resume();
  }
  function cleanup(s) {
    if (s.proc) {
      if (s.proc.port) s.proc.port.onmessage = null;
      s.proc.onaudioprocess = null; s.proc.disconnect();
    }
    if (s.src) s.src.disconnect();
    if (s.stream) s.stream.getTracks().forEach(function (t) { t.stop(); });
    if (s.ctx) s.ctx.close();
    s.proc = s.src = s.stream = s.ctx = null;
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
  function deliver(upload, name, blob) {
    // viser's upload button keeps a hidden <input type=file> beside it: fill it and fire
    // 'change', and viser's own upload code sends the file over its websocket.
    var btn = Array.prototype.find.call(document.querySelectorAll('button'),
      function (b) { return b.textContent.trim() === upload; });
    var input = btn && btn.parentElement.querySelector('input[type=file]');
    if (!input) return false;
    var dt = new DataTransfer();
    dt.items.add(new File([blob], name, {type: 'audio/wav'}));
    input.files = dt.files;
    input.dispatchEvent(new Event('change', {bubbles: true}));
    return true;
  }
  return {secure: secure, INSECURE: INSECURE, context: context, open: open,
          cleanup: cleanup, wav: wav, deliver: deliver};
})();
"""

_JS = r"""
if (!window.marcerPtt) window.marcerPtt = (function () {
  var A = window.marcerAudio;
  var UPLOAD = %(upload)s, NAME = %(name)s, MIN_S = %(min_s)s, MAX_S = %(max_s)s;
  var TAP_MS = 400, IDLE = 'Hold to talk';
  var s = {state: 'idle', latched: false, chunks: [], n: 0};
  function show(label, note, state) {
    var b = document.getElementById('marcer-ptt');
    var t = document.getElementById('marcer-ptt-note');
    if (b) { b.textContent = label; b.setAttribute('data-state', state || s.state); }
    if (t) t.textContent = note || '';
  }
  function fail(note) { A.cleanup(s); s.state = 'idle'; show(IDLE, note); }
  async function start() {
    if (!A.secure()) { show(IDLE, A.INSECURE, 'idle'); return; }
    s.state = 'starting'; s.chunks = []; s.n = 0;
    s.ctx = A.context();  // made inside the press, so the autoplay policy lets it run
    show('Listening…', 'Starting the microphone…');
    if (!await A.open(s, 'recording', MAX_S, stop, fail)) return;
    s.state = 'recording';
    show(s.latched ? 'Listening… click to send' : 'Listening…',
         s.latched ? 'Speak, then click again.' : 'Speak, then let go.');
  }
  function stop() {
    if (s.state !== 'recording') return;
    var rate = s.ctx.sampleRate, chunks = s.chunks, n = s.n, secs = n / rate;
    s.state = 'sending'; A.cleanup(s); s.chunks = [];
    if (secs < MIN_S) {
      s.state = 'idle';
      show(IDLE, 'Too short (' + secs.toFixed(1) + ' s): hold the button while you speak.');
      return;
    }
    show('Sending…', secs.toFixed(1) + ' s recorded.');
    var sent = A.deliver(UPLOAD, NAME, A.wav(chunks, n, rate));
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

_ALWAYS_ON_JS = r"""
if (!window.marcerMic) window.marcerMic = (function () {
  var A = window.marcerAudio;
  var UPLOAD = %(upload)s, PREFIX = %(prefix)s, ACK = %(ack)s, CHUNK_S = %(chunk_s)s;
  var KEEP_S = %(keep_s)s, RESEND_MS = %(resend_ms)s;
  var OFF = 'Start listening', ON = 'Listening (click to stop)';
  // chunks: the samples not yet acknowledged, from stream sample `base`; flight: the
  // upload the server has not acknowledged yet (one at a time); watch: the ack's observer.
  var s = {state: 'off', chunks: [], n: 0, base: 0, id: '', flight: null, lost: 0,
           watch: null};
  function show(label, note) {
    var b = document.getElementById('marcer-mic');
    var t = document.getElementById('marcer-mic-note');
    if (b) { b.textContent = label; b.setAttribute('data-state', s.state); }
    if (t && note !== undefined) t.textContent = note;
  }
  function off(note) {
    if (s.watch) s.watch.disconnect();
    A.cleanup(s); s.state = 'off'; s.chunks = []; s.n = 0; s.flight = null; s.watch = null;
    document.body.classList.remove('marcer-streaming'); show(OFF, note || '');
  }
  function acked() {
    var e = document.getElementById(ACK);
    return e && e.getAttribute('data-stream') === s.id ? Number(e.getAttribute('data-have')) : 0;
  }
  function forget(upto) {
    // Drop the kept samples before stream sample `upto`.
    while (s.chunks.length && s.base + s.chunks[0].length <= upto) {
      s.base += s.chunks[0].length; s.n -= s.chunks[0].length; s.chunks.shift();
    }
    if (s.chunks.length && s.base < upto) {
      var k = upto - s.base;
      s.chunks[0] = s.chunks[0].subarray(k); s.base = upto; s.n -= k;
    }
  }
  function pump() {
    var have = acked(), now = Date.now(), rate = s.ctx.sampleRate;
    forget(have);
    if (s.flight && (have >= s.flight.end || now - s.flight.at > RESEND_MS)) s.flight = null;
    var over = s.n - Math.floor(KEEP_S * rate);
    if (over > 0) { s.lost += over; forget(s.base + over); }
    if (s.flight || s.n < CHUNK_S * rate) return;
    if (A.deliver(UPLOAD, PREFIX + s.id + '-' + s.base + '.wav', A.wav(s.chunks, s.n, rate)))
      s.flight = {end: s.base + s.n, at: now};
    else off('Could not find the upload button; reload the page.');
  }
  function watch() {
    // An acknowledgement sends what gathered meanwhile at once, not at the next block.
    var e = document.getElementById(ACK);
    if (!e || !window.MutationObserver) return null;
    var w = new MutationObserver(function () { if (s.state === 'on') pump(); });
    w.observe(e.parentElement, {childList: true, subtree: true, attributes: true});
    return w;
  }
  async function start() {
    if (!A.secure()) { show(OFF, A.INSECURE); return; }
    s.state = 'starting'; s.ctx = A.context();
    s.id = Math.random().toString(36).slice(2, 10) || 'mic'; s.base = 0; s.lost = 0;
    show('Starting…', 'Starting the microphone…');
    if (!await A.open(s, 'on', CHUNK_S, pump, off)) return;
    s.state = 'on'; s.watch = watch();
    // Each chunk is an upload; their progress notices would bury the page.
    document.body.classList.add('marcer-streaming');
    show(ON, 'Say “%(wake)s” and a command, any time.');
  }
  return {
    toggle: function (ev) {
      if (ev.type === 'keydown' && ev.key !== ' ' && ev.key !== 'Enter') return;
      if (ev.preventDefault) ev.preventDefault();
      if (s.state === 'off') start(); else off();
    },
    state: function () { return s.state; },
    // How many CHUNK_S chunks' worth of audio the server has acknowledged.
    sent: function () { return s.ctx ? Math.floor(acked() / (CHUNK_S * s.ctx.sampleRate)) : 0; },
    lost: function () { return s.lost; },
    // What captures: 'worklet' (the audio thread) or 'script' (an old browser's fallback).
    tap: function () { return s.proc ? (s.proc.port ? 'worklet' : 'script') : ''; }
  };
})();
"""

_STYLE = ("width:100%;height:2.6em;border:none;border-radius:4px;font-weight:600;"
          "font-size:0.9em;color:white;background:#228be6;cursor:pointer;user-select:none;"
          "touch-action:none;")


def _handler(*scripts: str, call: str, **values: object) -> str:
    """Scripts that define the page's helpers once, then a call, as an attribute value."""
    js = "\n".join(line.strip() for script in scripts for line in script.strip().splitlines()
                   if line.strip())
    return html.escape(js % values + call, quote=True)


def push_to_talk_html() -> str:
    """The button and its status line, with the recorder in inline event handlers."""
    values = {"upload": repr(UPLOAD_LABEL), "name": repr(MIC_FILENAME), "min_s": MIN_S,
              "max_s": MAX_S}
    down = _handler(_SHARED_JS.replace("%", "%%"), _JS, call="marcerPtt.down(event);",
                    **values)
    up = html.escape("window.marcerPtt && marcerPtt.up(event);", quote=True)
    return (f'<div style="padding:0 0.75em 0.5em 0.75em">'
            f'<button id="marcer-ptt" type="button" data-state="idle" style="{_STYLE}" '
            f'onpointerdown="{down}" onkeydown="{down}" '
            f'onpointerup="{up}" onpointercancel="{up}" onkeyup="{up}" '
            f'oncontextmenu="return false">Hold to talk</button>'
            f'<div id="marcer-ptt-note" style="font-size:0.8em;opacity:0.75;'
            f'margin-top:0.3em"></div></div>')


def always_on_html(wake_word: str) -> str:
    """The always-on microphone's toggle: the page streams CHUNK_S chunks while it is on."""
    values = {"upload": repr(UPLOAD_LABEL), "prefix": repr(STREAM_PREFIX), "ack": repr(ACK_ID),
              "chunk_s": CHUNK_S, "keep_s": KEEP_S, "resend_ms": RESEND_MS,
              "wake": html.escape(wake_word)}
    toggle = _handler(_SHARED_JS.replace("%", "%%"), _ALWAYS_ON_JS, call="marcerMic.toggle(event);",
                      **values)
    return (f'<style>body.marcer-streaming .mantine-Notifications-root'
            f'{{display:none}}</style>'
            f'<div style="padding:0 0.75em 0.5em 0.75em">'
            f'<button id="marcer-mic" type="button" data-state="off" style="{_STYLE}" '
            f'onclick="{toggle}" onkeydown="{toggle}">Start listening</button>'
            f'<div id="marcer-mic-note" style="font-size:0.8em;opacity:0.75;'
            f'margin-top:0.3em"></div></div>')
