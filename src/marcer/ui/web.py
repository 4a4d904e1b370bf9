"""The browser interface (viser): live 3D view, zones, plan preview, commands and
conversation, rules with approval, the scene graph picture.

    loop = DemoLoop(system)
    ui = WebUI(system, loop, port=8080)   # build on the loop's thread
    loop.run()                            # ticks, and syncs the UI at 20 Hz

Safety: binds 127.0.0.1 unless told otherwise; any other address is served through a
token check (access.Guard) in front of a loopback-only viser. Every browser action goes
through the System's own inputs (Say / Approve / Audio events, System.say, System.set_zone on the
loop's thread); uploaded and microphone recordings are checked before they become Audio.
"""

from __future__ import annotations

import contextlib
import io
import signal
import sys
from pathlib import Path
from typing import Literal

import viser

from marcer.config import Settings
from marcer.rules.store import RuleStore
from marcer.scene.spec import SceneSpec
from marcer.system import System
from marcer.ui.access import Guard, is_loopback, resolve_token
from marcer.ui.loop import DemoLoop
from marcer.ui.panels import (
    ApprovalPanel,
    ConversationPanel,
    GraphPanel,
    add_camera_buttons,
    set_camera,
)
from marcer.ui.preview import PlanPreview
from marcer.ui.rules_panel import RulesPanel
from marcer.ui.scene_view import SceneView, camera_presets
from marcer.ui.zone_store import FILENAME as ZONES_FILENAME
from marcer.ui.zone_store import ZoneStore
from marcer.ui.zones_panel import ZoneEditor, ZonesPanel

LOCAL_HOST = "127.0.0.1"


class WebUI:
    """Every part of the page, built on and synced from the loop's thread."""

    def __init__(self, system: System, loop: DemoLoop, host: str = LOCAL_HOST,
                 port: int = 8080, zone_store: ZoneStore | None = None,
                 token: str | None = None, always_on: bool = False):
        self.system, self.loop = system, loop
        guarded = not is_loopback(host)
        # viser prints its banner on stdout; behind the guard its loopback port is no URL to open.
        with contextlib.redirect_stdout(io.StringIO() if guarded else sys.stderr):
            # Beyond loopback viser takes any free loopback port; the guard takes the one asked.
            self.server = viser.ViserServer(host=LOCAL_HOST if guarded else host,
                                            port=0 if guarded else port, label="MARCER",
                                            verbose=False)
        self.guard: Guard | None = None
        """The token check in front of viser, when the host is not loopback."""
        if guarded:
            try:
                self.guard = Guard(host, port, int(self.server.get_port()),
                                   resolve_token(token)).start()
            except BaseException:
                self.close()
                raise
        self.server.gui.configure_theme(control_width="large", show_logo=False)
        self.editor = ZoneEditor(system, zone_store)
        self.editor.restore()
        self.conversation = ConversationPanel(self.server, system, always_on=always_on)
        self.approval = ApprovalPanel(self.server, system, self.conversation.log)
        self.rules = RulesPanel(self.server, system, loop.call, self.conversation.log)
        self.zones = ZonesPanel(self.server, system, self.editor, loop.call)
        self.graph = GraphPanel(self.server, system)
        with self.server.gui.add_folder("Settings", order=50, expand_by_default=False):
            self.show_preview = self.server.gui.add_checkbox("Show plan preview", True)
        add_camera_buttons(self.server, system)
        self.scene = SceneView(self.server, system, on_zone_drag=self.zones.dragged,
                               on_zone_resize=self.zones.resized)
        self.preview = PlanPreview(self.server, system)
        person = camera_presets(system)["person view"]

        @self.server.on_client_connect
        def _(client: viser.ClientHandle) -> None:
            set_camera(client, *person)

        @self.show_preview.on_update
        def _(_: viser.GuiEvent) -> None:
            self.preview.enabled = bool(self.show_preview.value)

        loop.views.append(self)

    @property
    def port(self) -> int:
        """The port browsers connect to."""
        return self.guard.port if self.guard else int(self.server.get_port())

    def url_to_open(self) -> str:
        """The address to print: with the token when the interface is guarded."""
        if self.guard is not None:
            return self.guard.url_to_open()
        host = self.server.get_host()
        return f"http://{'localhost' if host == LOCAL_HOST else host}:{self.port}"

    def sync(self) -> None:
        """Refresh the 3D view and the panels from the simulation (loop's thread)."""
        self.scene.sync()
        self.preview.sync()
        self.conversation.sync()
        self.approval.sync()
        self.rules.sync()
        self.zones.sync()
        self.graph.sync()

    def clients(self) -> int:
        """How many browsers are connected."""
        return len(self.server.get_clients())

    def close(self) -> None:
        """Stop the server (and its guard)."""
        if self.guard is not None:
            self.guard.stop()
        with contextlib.redirect_stdout(sys.stderr):
            self.server.stop()


def zone_store_for(settings: Settings) -> ZoneStore:
    """The zone file next to the rule store."""
    return ZoneStore(Path(settings.data_dir) / ZONES_FILENAME)


MicMode = Literal["auto", "local", "browser"]


def start_microphone(system: System, mode: MicMode = "auto") -> Literal["local", "browser"]:
    """Always-on listening: this machine's microphone ("local"), or the page's ("browser":
    the page streams what its microphone hears). "auto" takes the local one if it opens,
    and otherwise says so in one line and listens through the page."""
    from marcer.speech.audio import Microphone, NoAudioDevice
    from marcer.speech.stream import QueueSource

    if mode != "browser":
        try:
            system.speech.listen(Microphone(None, gate=system.speech.gate))
            return "local"
        except NoAudioDevice as exc:
            if mode == "local":
                raise
            print(f"marcer: no microphone on this machine ({exc}); the page's microphone "
                  "listens instead (Start listening)", file=sys.stderr)
    system.speech.listen(QueueSource(system.speech.gate))
    return "browser"


def serve(spec: SceneSpec, settings: Settings, host: str = LOCAL_HOST, port: int = 8080,
          speed: float = 1.0, mic: bool = False) -> int:
    """Run the whole system with the browser interface until Ctrl-C (the demo)."""
    store = RuleStore.open(settings)
    system = System(spec, settings, rule_store=store)
    mode = start_microphone(system) if mic else None
    loop = DemoLoop(system, speed=speed)
    ui = WebUI(system, loop, host=host, port=port, zone_store=zone_store_for(settings),
               always_on=mode == "browser")
    if ui.guard is not None:
        print(f"The interface listens on {host}:{ui.port}: it asks for the token in this URL, "
              "and anyone who has it can command the robot (plain HTTP: on a trusted network "
              "only, docs/security.md)", file=sys.stderr)
    print(f"MARCER is running: open {ui.url_to_open()} (Ctrl-C stops)", file=sys.stderr)
    signal.signal(signal.SIGTERM, lambda *_: loop.stop())
    try:
        loop.run()
    except KeyboardInterrupt:
        pass
    finally:
        ui.close()
        system.close()
        store.close()
    return 0
