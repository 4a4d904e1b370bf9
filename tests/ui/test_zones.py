"""Zone edits without a browser: the System, the world, the planning copy and the zone file."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from marcer.scene.spec import load_scene
from marcer.system import System
from marcer.ui.zone_store import SavedZone, ZoneStore
from marcer.ui.zones_panel import ZoneEditor
from tests.conftest import SCENES


@pytest.fixture(scope="module")
def system() -> Iterator[System]:
    s = System(load_scene(SCENES / "blocks.yaml"))
    yield s
    s.close()


def test_zone_store_round_trip(tmp_path: Path) -> None:
    store = ZoneStore(tmp_path / "zones.json")
    assert store.load("blocks") is None
    zones = [SavedZone("zone 1", (0.5, -0.1), (0.1, 0.1, 0.2), "table")]
    store.save("blocks", zones)
    store.save("kitchen", [])
    assert store.load("blocks") == zones
    assert store.load("kitchen") == []


def test_unreadable_zone_file_reads_as_empty(tmp_path: Path) -> None:
    path = tmp_path / "zones.json"
    path.write_text("not json")
    assert ZoneStore(path).load("blocks") is None


def test_editor_changes_graph_world_and_planning_copy(system: System, tmp_path: Path) -> None:
    editor = ZoneEditor(system, ZoneStore(tmp_path / "zones.json"))
    name = editor.create("table")
    assert name == "zone 1"
    planning_zones = system.motion.manipulator.scene.world.zones
    assert name in system.graph.zones and name in system.world.zones and name in planning_zones
    editor.move(name, 0.45, -0.20)
    system.perceive()
    assert "yellow block" in system.graph.objects_in(name)
    assert system.world.zones[name].center == (0.45, -0.20)
    assert planning_zones[name].center == (0.45, -0.20)
    editor.resize(name, (0.2, 0.2, 0.3))
    assert system.graph.zones[name].size == (0.2, 0.2, 0.3)
    editor.rename(name, "Dish Area 2")
    assert "dish area 2" in system.graph.zones and name not in system.graph.zones
    with pytest.raises(ValueError):
        editor.rename("dish area 2", "")
    saved = ZoneStore(tmp_path / "zones.json").load("blocks")
    assert saved is not None and [z.name for z in saved] == ["dish area 2"]
    editor.delete("dish area 2")
    assert "dish area 2" not in system.graph.zones and not system.graph.g.has_node("dish area 2")
    assert "dish area 2" not in planning_zones and "dish area 2" not in system.world.zones


def test_saved_zones_are_restored(system: System, tmp_path: Path) -> None:
    store = ZoneStore(tmp_path / "zones.json")
    store.save("blocks", [SavedZone("zone 7", (0.55, 0.15), (0.1, 0.1, 0.2), "table")])
    assert ZoneEditor(system, store).restore() == 1
    assert list(system.graph.zones) == ["zone 7"]
    system.perceive()
    assert "red block" in system.graph.objects_in("zone 7")
    system.remove_zone("zone 7")
