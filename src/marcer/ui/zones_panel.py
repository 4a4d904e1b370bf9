"""Zones: create on a chosen surface, drag (gizmo) or type a new centre, drag the corner
gizmo or type a new size, rename, delete. Every edit runs on the loop's thread through
System.set_zone / remove_zone and is saved with the rule store, so zone triggers follow the
zone."""

from __future__ import annotations

from collections.abc import Callable

import viser

from marcer.system import System
from marcer.ui.panels import Call, set_value
from marcer.ui.zone_store import SavedZone, ZoneStore

DEFAULT_SIZE_M = (0.12, 0.12, 0.20)
SURFACE_KINDS = ("table", "board", "tray")


class ZoneEditor:
    """Zone edits applied to the System and saved (call these on the loop's thread)."""

    def __init__(self, system: System, store: ZoneStore | None = None):
        self.system, self.store = system, store

    def restore(self) -> int:
        """Replace the scene's zones by the saved ones; how many were restored."""
        saved = self.store.load(self.system.spec.name) if self.store else None
        if saved is None:
            return 0
        for name in list(self.system.graph.zones):
            self.system.remove_zone(name)
        for z in saved:
            self.system.set_zone(z.name, z.center, z.size, z.on)
        return len(saved)

    def _save(self) -> None:
        if self.store is not None:
            self.store.save(self.system.spec.name,
                            [SavedZone.from_box(z) for z in self.system.graph.zones.values()])

    def create(self, surface: str) -> str:
        """A new zone ("zone N") at the centre of a surface; returns its name."""
        region = self.system.layout.regions[surface]
        taken = set(self.system.graph.zones)
        n = 1
        while f"zone {n}" in taken:
            n += 1
        name = f"zone {n}"
        self.system.set_zone(name, region.center, DEFAULT_SIZE_M, surface)
        self._save()
        return name

    def move(self, name: str, x: float, y: float) -> None:
        """Put a zone's centre at x, y (m), keeping its size and surface."""
        zone = self.system.graph.zones[name]
        self.system.set_zone(name, (x, y), zone.size, zone.on)
        self._save()

    def resize(self, name: str, size: tuple[float, float, float]) -> None:
        """Give a zone new extents (m), each at least 1 cm."""
        zone = self.system.graph.zones[name]
        dims = (max(0.01, size[0]), max(0.01, size[1]), max(0.01, size[2]))
        self.system.set_zone(name, zone.center, dims, zone.on)
        self._save()

    def rename(self, old: str, new: str) -> None:
        """Give a zone a new, unused name."""
        new = " ".join(new.lower().split())
        if not new or new in self.system.graph.zones:
            raise ValueError(f"cannot rename {old!r} to {new!r}")
        zone = self.system.graph.zones[old]
        self.system.remove_zone(old)
        self.system.set_zone(new, zone.center, zone.size, zone.on)
        self._save()

    def delete(self, name: str) -> None:
        """Remove a zone."""
        self.system.remove_zone(name)
        self._save()


class ZonesPanel:
    """GUI for the ZoneEditor; each action is handed to the loop with `call`."""

    def __init__(self, server: viser.ViserServer, system: System, editor: ZoneEditor,
                 call: Call):
        self.system, self.editor, self.call = system, editor, call
        surfaces = [n for n, r in system.layout.regions.items() if r.kind in SURFACE_KINDS]
        gui = server.gui
        with gui.add_folder("Zones", order=30):
            self.zone = gui.add_dropdown("Zone", options=["(none)"])
            self.center = gui.add_vector2("Center (m)", (0.0, 0.0), step=0.01)
            self.size = gui.add_vector3("Size (m)", DEFAULT_SIZE_M, step=0.01)
            self.apply = gui.add_button("Move / resize")
            self.new_name = gui.add_text("New name", "")
            self.rename = gui.add_button("Rename")
            self.delete = gui.add_button("Delete zone", color="red")
            self.surface = gui.add_dropdown("On surface", options=surfaces or ["(none)"])
            self.create = gui.add_button("New zone", icon=viser.Icon.PLUS)
            self.message = gui.add_markdown("")
        self._names: tuple[str, ...] | None = None
        self._shown: tuple[str, object] | None = None
        self._pending: str | None = None
        self._wire()

    def _wire(self) -> None:
        @self.create.on_click
        def _(_: viser.GuiEvent) -> None:
            surface = self.surface.value
            self._run(lambda: self._select(self.editor.create(surface)))

        @self.apply.on_click
        def _(_: viser.GuiEvent) -> None:
            name, (x, y), size = self.zone.value, self.center.value, self.size.value
            def edit() -> None:
                self.editor.move(name, x, y)
                self.editor.resize(name, size)

            self._run(edit)

        @self.rename.on_click
        def _(_: viser.GuiEvent) -> None:
            old, new = self.zone.value, self.new_name.value
            self._run(lambda: self._select(self._rename(old, new)))

        @self.delete.on_click
        def _(_: viser.GuiEvent) -> None:
            name = self.zone.value
            self._run(lambda: self.editor.delete(name))

    def _rename(self, old: str, new: str) -> str:
        self.editor.rename(old, new)
        return " ".join(new.lower().split())

    def _select(self, name: str) -> None:
        self._names = None  # refresh the options on the next sync
        self._pending = name

    def dragged(self, name: str, x: float, y: float) -> None:
        """A gizmo moved a zone (called from a viser thread)."""
        self._run(lambda: self.editor.move(name, x, y))

    def resized(self, name: str, size_x: float, size_y: float) -> None:
        """A corner gizmo gave a zone new x, y extents (called from a viser thread)."""
        def edit() -> None:
            height = self.system.graph.zones[name].size[2]
            self.editor.resize(name, (size_x, size_y, height))

        self._run(edit)

    def _run(self, edit: Callable[[], object]) -> None:
        def run() -> None:
            try:
                edit()
                self.message.content = ""
            except (KeyError, ValueError) as exc:
                self.message.content = f"**Zone edit failed:** {exc}"

        self.call(run)

    def sync(self) -> None:
        """Keep the zone list and the selected zone's fields in step with the scene graph."""
        zones = self.system.graph.zones
        names = tuple(zones)
        if names != self._names:
            self._names = names
            pending = self._pending
            current = pending if pending in zones else self.zone.value
            self.zone.options = list(names) or ["(none)"]
            set_value(self.zone, current if current in zones else (names[0] if names else "(none)"))
            self._pending = None
        zone = zones.get(self.zone.value)
        if zone is not None and self._shown != (zone.name, zone):
            self._shown = (zone.name, zone)
            set_value(self.center, (round(zone.center[0], 3), round(zone.center[1], 3)))
            set_value(self.size, tuple(round(v, 3) for v in zone.size))
