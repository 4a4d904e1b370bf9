"""Zones the person edited, saved as JSON next to the rule store, one list per scene.

Rules name zones ("when something is in zone 1"), so a zone dragged in the browser keeps
its new place after a restart and the rule's trigger follows it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from marcer.atomic import write_atomic
from marcer.scene.layout import ZoneBox

FILENAME = "zones.json"


@dataclass(frozen=True)
class SavedZone:
    """One zone as saved: name, centre (m, world x y), size (m) and the surface it rests on."""

    name: str
    center: tuple[float, float]
    size: tuple[float, float, float]
    on: str | None = None

    def to_json(self) -> dict[str, Any]:
        """The zone as a JSON object."""
        return {"name": self.name, "center": list(self.center), "size": list(self.size),
                "on": self.on}

    @classmethod
    def from_box(cls, zone: ZoneBox) -> SavedZone:
        """The saved form of a scene-graph zone."""
        return cls(zone.name, (zone.center[0], zone.center[1]),
                   (zone.size[0], zone.size[1], zone.size[2]), zone.on)


class ZoneStore:
    """The person's zones per scene, in one JSON file (written atomically)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)

    def _read(self) -> dict[str, Any]:
        try:
            data = json.loads(self.path.read_text())
        except (OSError, ValueError):
            return {}
        return data if isinstance(data, dict) else {}

    def load(self, scene: str) -> list[SavedZone] | None:
        """The saved zones of a scene, or None when none were ever saved for it."""
        rows = self._read().get(scene)
        if not isinstance(rows, list):
            return None
        out = []
        for r in rows:
            try:
                c, s = r["center"], r["size"]
                out.append(SavedZone(str(r["name"]), (float(c[0]), float(c[1])),
                                     (float(s[0]), float(s[1]), float(s[2])), r.get("on")))
            except (KeyError, TypeError, ValueError, IndexError):
                continue
        return out

    def save(self, scene: str, zones: list[SavedZone]) -> None:
        """Replace a scene's saved zones."""
        data = self._read()
        data[scene] = [z.to_json() for z in zones]
        write_atomic(self.path, json.dumps(data, indent=1))
