"""Draw a scene graph to PNG: surfaces brown, zones blue, objects green, edges labelled.

Nodes are laid out as the person sees the scene: their left on the left, surfaces at
the bottom, zones and areas above them, objects stacked by how they rest, the gripper on top.
The interface's graph panel shows it. It lives with the interface, which may read the
person's frame from the language layer (the scene layer, below language, may not).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display, no GUI toolkit

import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402

from marcer.language.spatial import PersonView  # noqa: E402
from marcer.scene.graph import GRIPPER, SceneGraph  # noqa: E402

COLORS = {"surface": "#8b5a2b", "zone": "#3a7bff", "object": "#3cb44b", "gripper": "#8c8c8c"}
MIN_GAP = 0.9
"""Smallest horizontal distance between two nodes of one row (plot units)."""


def _lateral(graph: SceneGraph, view: PersonView, name: str) -> float:
    """How far to the person's right a node is (m): the x of the plot."""
    if name in graph.zones:
        x, y = graph.zones[name].center
    elif name in graph.regions:
        x, y = graph.regions[name].center
    elif name in graph.layout.shelves:
        x, y = graph.layout.shelves[name].center
    elif name == GRIPPER:
        return 0.0
    else:
        return -view.frame(name)[0]
    return -view.coords(x, y)[0]


def _level(graph: SceneGraph, name: str) -> int:
    kind = graph.g.nodes[name].get("kind")
    node_type = graph.g.nodes[name].get("type")
    if node_type == "surface":
        return 0 if kind in ("shelf", "table", "tray") else 1
    if node_type == "zone":
        return 1
    if node_type == "gripper":
        return 2 + max((_level(graph, n) - 2 for n in graph.objects()), default=0) + 1
    depth, here, seen = 2, name, {name}
    while (below := graph.support_of(here)) is not None and below in graph.objects():
        if below in seen:
            break
        seen.add(below)
        depth, here = depth + 1, below
    return depth


def layout_positions(graph: SceneGraph) -> dict[str, tuple[float, float]]:
    """Plot coordinates of every node: x from the person's view, y by level, spread apart."""
    rows: dict[int, list[tuple[float, str]]] = {}
    view = PersonView(graph)
    for name in graph.g.nodes:
        rows.setdefault(_level(graph, name), []).append((_lateral(graph, view, name) * 8.0,
                                                         name))
    pos: dict[str, tuple[float, float]] = {}
    for level, items in rows.items():
        items.sort()
        last = -1e9
        for x, name in items:
            x = max(x, last + MIN_GAP)
            pos[name] = (x, float(level))
            last = x
    return pos


def draw_graph(graph: SceneGraph, path: str | Path, title: str | None = None) -> Path:
    """Render the graph to a PNG file and return its path."""
    path = Path(path)
    pos = layout_positions(graph)
    g = graph.g.to_networkx()
    colors = [COLORS.get(g.nodes[n].get("type", ""), "#cccccc") for n in g.nodes]
    xs = [p[0] for p in pos.values()]
    width = max(6.0, min(24.0, (max(xs) - min(xs)) * 1.3 + 3.0))
    fig, ax = plt.subplots(figsize=(width, 6.0))
    try:
        nx.draw_networkx_nodes(g, pos, ax=ax, node_color=colors, node_size=1400, alpha=0.9)
        nx.draw_networkx_labels(g, pos, ax=ax, font_size=7,
                                labels={n: n.replace(" ", "\n", 1) for n in g.nodes})
        # Curved edges, the more the longer: a zone's edge to a stacked object would
        # otherwise run straight through the object below it.
        for long in (False, True):
            edges = [(u, v, r) for u, v, r in g.edges(data="relation")
                     if (abs(pos[u][1] - pos[v][1]) > 1.5) == long]
            style = f"arc3,rad={0.45 if long else 0.1}"
            nx.draw_networkx_edges(g, pos, ax=ax, edgelist=[(u, v) for u, v, _ in edges],
                                   arrows=True, arrowsize=14, node_size=1400,
                                   edge_color="#555555", connectionstyle=style)
            nx.draw_networkx_edge_labels(g, pos, ax=ax, font_size=6, connectionstyle=style,
                                         edge_labels={(u, v): r for u, v, r in edges})
        ax.set_title(title or f"scene graph: {graph.spec.name}")
        ax.axis("off")
        fig.tight_layout()
        fig.savefig(path, dpi=110)
    finally:
        plt.close(fig)
    return path
