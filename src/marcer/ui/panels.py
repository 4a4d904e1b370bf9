"""Side panels: commands and conversation, dispatcher state, errors, rule approval, the scene
graph picture and camera presets.

Callbacks run on viser's threads: they only submit events (the same path as speech) or hand
work to the loop with `call`. `sync()` runs on the loop's thread and reads the System.
"""

from __future__ import annotations

import copy
import logging
import tempfile
import threading
from collections.abc import Callable
from concurrent.futures import Future
from pathlib import Path
from typing import Any

import numpy as np
import viser
from PIL import Image

from marcer.errors import sentence
from marcer.events import Approve, Audio, Execute, RequireExecute, Say
from marcer.scene.graph import SceneGraph
from marcer.speech.audio import resample
from marcer.speech.stream import QueueSource
from marcer.system import System
from marcer.ui.graph_png import draw_graph
from marcer.ui.mic_page import always_on_html, push_to_talk_html
from marcer.ui.microphone import (
    MIC_FILENAME,
    STREAM_PREFIX,
    UPLOAD_LABEL,
    StreamCursor,
    check_recording,
    save_recording,
    stream_ack_html,
    stream_chunk,
    stream_position,
)
from marcer.ui.scene_view import camera_presets

log = logging.getLogger("marcer.ui")

LOG_LINES = 12
Call = Callable[[Callable[[], Any]], "Future[Any]"]
"""Runs a function on the loop's thread (DemoLoop.call)."""


def set_value(handle: object, value: object) -> None:
    """Set a GUI input's value from the server (viser's stubs mark it read-only)."""
    setattr(handle, "value", value)  # noqa: B010


class ConversationPanel:
    """Command box, push-to-talk, conversation log, dispatcher state, progress, error line."""

    def __init__(self, server: viser.ViserServer, system: System, always_on: bool = False):
        self.system = system
        self.log: list[str] = []
        gui = server.gui
        with gui.add_folder("Command", order=10):
            self.command = gui.add_text("Command", "", hint="Type what you would say")
            self.send = gui.add_button("Send", icon=viser.Icon.SEND)
            self.talk = gui.add_html(push_to_talk_html())
            self.always_on = gui.add_html(always_on_html(system.settings.wake_word)) \
                if always_on else None
            self.stream_ack = gui.add_html(stream_ack_html())
            """How much of the page's stream arrived: the page sends more once it changes."""
            self.microphone = gui.add_markdown("")
            """The always-on microphone's status: listening, heard …, I did not catch that."""
            self.stop = gui.add_button("Stop", color="red", icon=viser.Icon.PLAYER_STOP)
            self.gate = gui.add_checkbox("Require Execute before motion", False)
            self.execute = gui.add_button("Execute", color="green", icon=viser.Icon.PLAYER_PLAY)
            # Push-to-talk delivers its WAV through this button's file input, too.
            self.recording = gui.add_upload_button(UPLOAD_LABEL, mime_type="audio/*",
                                                   icon=viser.Icon.MICROPHONE)
            self.state = gui.add_markdown("**State:** IDLE")
            self.progress = gui.add_progress_bar(0.0, animated=False)
            self.error = gui.add_markdown("")
            self.conversation = gui.add_markdown("*No conversation yet.*")
        self._seen_replies = 0
        self._seen_heard = 0
        self._seen_recordings = 0
        self.notice = ""
        """Why the last recording was refused, shown on the error line until the next input."""
        self._shown: dict[str, str] = {}
        self.cursor = StreamCursor()
        """How much of the page's always-on stream has been taken."""
        self._stream_lock = threading.Lock()

        @self.send.on_click
        def _(_: viser.GuiEvent) -> None:
            self.say(self.command.value)
            set_value(self.command, "")

        @self.stop.on_click
        def _(_: viser.GuiEvent) -> None:
            self.say("stop")

        @self.gate.on_update
        def _(_: viser.GuiEvent) -> None:
            self.system.submit(RequireExecute(bool(self.gate.value)))

        @self.execute.on_click
        def _(_: viser.GuiEvent) -> None:
            self.system.submit(Execute())

        @self.recording.on_upload
        def _(_: viser.GuiEvent) -> None:
            upload = self.recording.value
            if upload.name.startswith(STREAM_PREFIX):
                self.stream(upload.name, upload.content)
            else:
                self.hear(upload.content, upload.name)

    def stream(self, name: str, wav: bytes) -> bool:
        """Pass a chunk of the page's always-on microphone to the live stream, each sample
        once however often it is sent, and acknowledge it (a bad one, or one while the
        stream is off, is dropped with a note)."""
        where = stream_position(name)
        chunk = stream_chunk(wav) if where is not None else f"a stream chunk's name {name!r}"
        source = getattr(self.system.speech.stream, "source", None)
        if isinstance(chunk, str) or not isinstance(source, QueueSource) or where is None:
            self.notice = f"**Microphone:** {chunk if isinstance(chunk, str) else 'not on'}."
            return False
        raw, rate = chunk
        with self._stream_lock:  # viser may run two upload callbacks at once
            lost = self.cursor.lost
            fresh = self.cursor.take(*where, np.frombuffer(raw, dtype="<i2"))
            if self.cursor.lost > lost:
                log.warning("microphone stream: %.2f s never arrived from the page",
                            (self.cursor.lost - lost) / rate)
            if len(fresh):
                source.put(resample(fresh, rate))
            self.stream_ack.content = stream_ack_html(self.cursor.stream_id, self.cursor.have)
        return True

    def hear(self, wav: bytes, name: str = "") -> bool:
        """Check a recording and pass it to the System's speech part (wake word, then speech
        to text); a refused one only shows why. Returns whether it was passed on."""
        check = check_recording(wav)
        where = "from the microphone" if name == MIC_FILENAME else "a recording"
        if not check.ok:
            self.notice = f"**Recording not used:** {check.problem}."
            self.log.append(f"**You:** ({where}) — *not used: {check.problem}*")
            return False
        settings = self.system.settings
        path = save_recording(wav, settings.recordings_dir, keep=settings.recordings_cap)
        self.notice = ""
        self.log.append(f"**You:** ({where}, {check.seconds:.1f} s)")
        self.system.submit(Audio(str(path)))
        return True

    def say(self, text: str) -> None:
        """Send typed text through the same path as a heard utterance."""
        text = " ".join(text.split())
        self.notice = ""
        if text:
            self.log.append(f"**You:** {text}")
            self.system.submit(Say(text))

    def sync(self) -> None:
        """Show what was heard, new replies, the dispatcher's state and progress, the error."""
        self._sync_heard()
        status = self.system.speech.status
        self._set(self.microphone, f"**Microphone:** {status}" if status else "")
        replies = self.system.replies
        for reply in replies[self._seen_replies:]:
            line = f"**Robot:** {reply}"
            if reply and (not self.log or self.log[-1] != line):
                self.log.append(line)
        self._seen_replies = len(replies)
        self._set(self.conversation, "\n\n".join(self.log[-LOG_LINES:]) or "*No conversation.*")
        fb = self.system.feedback[-1] if self.system.feedback else None
        state = str(self.system.dispatcher.state)
        action = f" — {fb.action}" if fb and fb.action and not fb.done else ""
        self._set(self.state, f"**State:** {state}{action}")
        value = 100.0 * (fb.progress if fb and not fb.done else 0.0)
        if abs(self.progress.value - value) > 0.5:
            set_value(self.progress, value)
        err = self.system.outcome.error
        self._set(self.error, self.notice or (
            f"**Error {err}:** {self.system.outcome.reply or sentence(err)}" if err else ""))

    def _sync_heard(self) -> None:
        """One line per woken utterance in the recordings speech has handled since."""
        speech = self.system.speech
        heard = speech.heard[self._seen_heard:]
        wake = self.system.settings.wake_word
        for h in heard:
            if getattr(h, "bare", False):
                self.log.append(f"**Heard:** “{wake}”, listening for the command")
            else:
                self.log.append(f"**Heard:** {h.heard}" if h.heard
                                else "**Heard:** the wake word, then nothing I could make out")
        if speech.recordings > self._seen_recordings and not heard:
            self.log.append(f"*No command heard: start with “{wake}”.*")
        self._seen_heard += len(heard)
        self._seen_recordings = speech.recordings

    def _set(self, handle: viser.GuiMarkdownHandle, content: str) -> None:
        key = str(id(handle))
        if self._shown.get(key) != content:
            handle.content = content
            self._shown[key] = content


class ApprovalPanel:
    """The dialog for a pending rule draft: its description, Approve, Reject, feedback."""

    def __init__(self, server: viser.ViserServer, system: System, log: list[str]):
        self.system, self.log = system, log
        gui = server.gui
        self.folder = gui.add_folder("Approve this rule?", order=5, visible=False)
        with self.folder:
            self.description = gui.add_markdown("")
            self.approve = gui.add_button("Approve", color="green", icon=viser.Icon.CHECK)
            self.reject = gui.add_button("Reject", color="red", icon=viser.Icon.X)
            self.feedback = gui.add_text("Feedback", "", hint="e.g. no, the bottom shelf")
            self.send_feedback = gui.add_button("Send feedback")
        self._draft: object | None = None

        @self.approve.on_click
        def _(_: viser.GuiEvent) -> None:
            self.answer("yes")

        @self.reject.on_click
        def _(_: viser.GuiEvent) -> None:
            self.answer("no")

        @self.send_feedback.on_click
        def _(_: viser.GuiEvent) -> None:
            self.answer(self.feedback.value)
            set_value(self.feedback, "")

    def answer(self, text: str) -> None:
        """Answer the pending draft, as a spoken answer would."""
        text = " ".join(text.split())
        if text:
            self.log.append(f"**You:** {text}")
            self.system.submit(Approve(text))

    def sync(self) -> None:
        """Show the dialog while a draft waits for an answer."""
        draft = self.system.approval.pending
        if draft is self._draft:
            return
        self._draft = draft
        if draft is None:
            self.folder.visible = False
            return
        trig = ", ".join(f"{k}: {v}" for k, v in draft.trigger.items() if v is not None)
        self.description.content = (f"{draft.description}\n\n*Trigger:* {trig}\n\n"
                                    f"```python\n{draft.source}\n```")
        self.folder.visible = True


class GraphPanel:
    """The scene graph as a picture, redrawn (off the loop's thread) when relations change."""

    def __init__(self, server: viser.ViserServer, system: System):
        self.system = system
        with server.gui.add_folder("Scene graph", order=40, expand_by_default=False):
            self.image = server.gui.add_image(np.full((60, 120, 3), 255, np.uint8),
                                              label="relations", format="png")
        self._edges: frozenset[tuple[str, str, str]] | None = None
        self._busy = threading.Lock()
        self._dir = Path(tempfile.mkdtemp(prefix="marcer-graph-"))

    def sync(self) -> None:
        """Start a redraw when the set of relations changed and no redraw is running."""
        graph = self.system.graph
        edges = frozenset((u, v, str(r)) for u, v, r in graph.g.edges(data="relation"))
        if edges == self._edges or not self._busy.acquire(blocking=False):
            return
        self._edges = edges
        snapshot = _graph_copy(graph)
        threading.Thread(target=self._draw, args=(snapshot,), daemon=True).start()

    def _draw(self, graph: SceneGraph) -> None:
        try:
            path = draw_graph(graph, self._dir / "graph.png")
            with Image.open(path) as img:
                self.image.image = np.asarray(img.convert("RGB"))
        finally:
            self._busy.release()


def _graph_copy(graph: SceneGraph) -> SceneGraph:
    """A copy the drawing thread can read while the loop goes on changing the original."""
    out = copy.copy(graph)
    out.g = graph.g.copy()
    out.zones = dict(graph.zones)
    for attr in ("_objects",):
        if hasattr(graph, attr):
            setattr(out, attr, dict(getattr(graph, attr)))
    return out


def add_camera_buttons(server: viser.ViserServer, system: System) -> None:
    """Buttons that move the clicking browser's camera to a preset view."""
    presets = camera_presets(system)
    with server.gui.add_folder("View", order=1, expand_by_default=False):
        for label, (position, look_at) in presets.items():
            button = server.gui.add_button(label.capitalize())

            def move(event: viser.GuiEvent, position: Any = position,
                     look_at: Any = look_at) -> None:
                if event.client is not None:
                    set_camera(event.client, position, look_at)

            button.on_click(move)


def set_camera(client: viser.ClientHandle, position: tuple[float, float, float],
               look_at: tuple[float, float, float]) -> None:
    """Point one browser's camera (z up)."""
    with client.atomic():
        client.camera.up_direction = (0.0, 0.0, 1.0)
        client.camera.position = position
        client.camera.look_at = look_at
