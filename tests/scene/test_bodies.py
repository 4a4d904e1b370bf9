"""Static boxes from a hand-built layout (no simulator): what each surface kind is made of."""

from __future__ import annotations

from collections import Counter

import pytest

from marcer.scene.bodies import (
    AREA_RGBA,
    SHELF_WOOD,
    TRAY_RGBA,
    WOOD,
    StaticBox,
    static_boxes,
)
from marcer.scene.layout import (
    SHELF_PANEL_M,
    TABLE_THICKNESS_M,
    TRAY_RIM_HEIGHT_M,
    TRAY_RIM_M,
    Layout,
)
from marcer.scene.spec import parse_scene


@pytest.fixture(scope="module")
def layout() -> Layout:
    return Layout(parse_scene({"name": "workshop", "surfaces": [
        {"name": "patch", "kind": "area", "on": "bench", "center": [0.5, -0.3],
         "size": [0.1, 0.1]},
        {"name": "bench", "kind": "table", "center": [0.5, -0.3], "size": [0.4, 0.4]},
        {"name": "tray", "kind": "tray", "center": [0.5, 0.3], "size": [0.3, 0.25], "top": 0.02},
        {"name": "rack", "kind": "shelf", "center": [0.1, 0.6], "size": [0.36, 0.3],
         "levels": [{"name": "high board", "top": 0.3, "depth": 0.14},
                    {"name": "low board", "top": 0.02}]}]}))


def _of(boxes: list[StaticBox], name: str) -> list[StaticBox]:
    return [b for b in boxes if b.name == name]


def test_surfaces_in_spec_order_then_areas(layout: Layout) -> None:
    names = [b.name for b in static_boxes(layout)]
    assert list(dict.fromkeys(names)) == ["bench", "tray", "rack", "patch"]
    assert Counter(names) == {"bench": 1, "tray": 5, "rack": 5, "patch": 1}


def test_table_top_is_the_region_top(layout: Layout) -> None:
    (top,) = _of(static_boxes(layout), "bench")
    region = layout.regions["bench"]
    assert top.center[2] + top.size[2] / 2 == pytest.approx(region.top)
    assert top.size == (*region.size, TABLE_THICKNESS_M)
    assert top.rgba == WOOD and top.collide


def test_tray_is_a_bottom_and_four_rims_around_its_inside(layout: Layout) -> None:
    bottom, *rims = _of(static_boxes(layout), "tray")
    assert bottom.center[2] + bottom.size[2] / 2 == pytest.approx(0.02)
    assert all(b.rgba == TRAY_RGBA and b.collide for b in (bottom, *rims))
    assert all(r.size[2] == TRAY_RIM_HEIGHT_M and min(r.size[:2]) == TRAY_RIM_M for r in rims)
    inside = layout.regions["tray"]
    for r in rims:  # each rim's inner face touches the region objects rest in
        along = 0 if r.size[0] == TRAY_RIM_M else 1
        inner = abs(r.center[along] - inside.center[along]) - TRAY_RIM_M / 2
        assert inner == pytest.approx(inside.size[along] / 2)


def test_shelf_is_its_boards_low_to_high_then_three_panels(layout: Layout) -> None:
    boxes = _of(static_boxes(layout), "rack")
    boards, panels = boxes[:2], boxes[2:]
    assert [b.center[2] + b.size[2] / 2 for b in boards] == pytest.approx([0.02, 0.3])
    assert [b.size[:2] for b in boards] == [layout.regions[n].size
                                            for n in ("low board", "high board")]
    assert len(panels) == 3
    assert all(min(p.size[:2]) == SHELF_PANEL_M and p.size[2] == pytest.approx(0.3)
               for p in panels)
    assert all(b.rgba == SHELF_WOOD and b.collide for b in boxes)


def test_areas_are_drawn_only_just_above_their_support(layout: Layout) -> None:
    (patch,) = _of(static_boxes(layout), "patch")
    assert not patch.collide and patch.rgba == AREA_RGBA
    assert patch.center[2] - patch.size[2] / 2 > layout.regions["bench"].top - 1e-9
    assert [b.name for b in static_boxes(layout) if not b.collide] == ["patch"]
