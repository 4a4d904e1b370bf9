"""The scene graph drawn to PNG."""

from __future__ import annotations

from pathlib import Path

from marcer.scene.graph import SceneGraph
from marcer.scene.spec import load_scene
from marcer.ui.graph_png import COLORS, draw_graph, layout_positions
from tests.conftest import SCENES


def test_graph_png_is_written(tmp_path: Path) -> None:
    g = SceneGraph(load_scene(SCENES / "kitchen.yaml"))
    g.set_held("sponge")
    out = draw_graph(g, tmp_path / "graph.png")
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    assert set(COLORS) == {"surface", "zone", "object", "gripper"}


def test_layout_follows_the_person_and_the_stacks() -> None:
    g = SceneGraph(load_scene(SCENES / "blocks.yaml"))
    pos = layout_positions(g)
    # The person's left (-y) is drawn on the left; a stacked block above its base.
    assert pos["yellow block"][0] < pos["red block"][0]
    assert pos["green block"][1] > pos["yellow block"][1] > pos["table"][1]
    assert pos["gripper"][1] > pos["blue block"][1]
