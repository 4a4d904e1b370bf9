"""The browser interface (viser): live 3D view, zones, plan preview, commands, rules, approval.

`serve()` is what `marcer demo` runs; `WebUI` and `DemoLoop` build it piece by piece;
`BackgroundDemo` runs it in a thread for tests and benchmarks.
"""

from marcer.ui.harness import BackgroundDemo, launch_chromium
from marcer.ui.loop import DemoLoop
from marcer.ui.web import WebUI, serve
from marcer.ui.zone_store import SavedZone, ZoneStore
from marcer.ui.zones_panel import ZoneEditor

__all__ = ["BackgroundDemo", "DemoLoop", "SavedZone", "WebUI", "ZoneEditor", "ZoneStore",
           "launch_chromium", "serve"]
