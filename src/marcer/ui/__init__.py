"""The browser interface (viser): live 3D view, zones, plan preview, commands, push-to-talk,
rules, approval.

`serve()` is what `marcer demo` runs; `WebUI` and `DemoLoop` build it piece by piece;
`BackgroundDemo` runs it in a thread for tests and benchmarks.
"""

from marcer.ui.harness import BackgroundDemo, launch_chromium
from marcer.ui.loop import DemoLoop
from marcer.ui.microphone import RecordingCheck, check_recording
from marcer.ui.web import WebUI, serve
from marcer.ui.zone_store import SavedZone, ZoneStore
from marcer.ui.zones_panel import ZoneEditor

__all__ = ["BackgroundDemo", "DemoLoop", "RecordingCheck", "SavedZone", "WebUI", "ZoneEditor",
           "ZoneStore", "check_recording", "launch_chromium", "serve"]
