"""A node's own copy of the scene graph, kept in step with the scene_graph node's topics.

The scene_graph node publishes the scene file once (latched) and the belief on every change;
any node that reasons about the scene (dispatcher, rule monitor, rule generator) rebuilds the
same SceneGraph from them, as tf listeners rebuild the transform tree.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping
from typing import Any

from marcer.ros import names
from marcer.ros.codec import detection_from_wire, detection_to_wire, zone_args, zone_to_wire
from marcer.ros.wire import Awaited, subscribe
from marcer.scene.graph import SceneGraph
from marcer.scene.layout import Layout, ZoneBox
from marcer.scene.spec import SceneSpec, parse_scene


def graph_state(graph: SceneGraph) -> dict[str, Any]:
    """The belief as the scene_graph node publishes it."""
    return {"time_s": graph.time_s, "held": graph.held(),
            "detections": [detection_to_wire(d) for d in graph.detections()],
            "zones": [zone_to_wire(z) for z in graph.zones.values()]}


ZoneArgs = tuple[str, tuple[float, float], tuple[float, float, float], str | None]


def zone_changes(have: Mapping[str, ZoneBox],
                 published: list[dict[str, Any]]) -> tuple[list[str], list[ZoneArgs]]:
    """The zones to remove and the ones to create or change, to match a published list."""
    wanted = [zone_args(z) for z in published]
    names = {z[0] for z in wanted}
    gone = [n for n in have if n not in names]
    changed = [z for z in wanted if (old := have.get(z[0])) is None
               or (old.center, old.size, old.on) != z[1:]]
    return gone, changed


def apply_state(graph: SceneGraph, data: dict[str, Any]) -> None:
    """Make a graph hold the published belief (zones, objects, what is held)."""
    gone, changed = zone_changes(graph.zones, data["zones"])
    detections = [detection_from_wire(d) for d in data["detections"]]
    for name in gone:
        graph.remove_zone(name)
    for name, center, size, on in changed:
        graph.set_zone(name, center, size, on)
    graph.update(detections, float(data["time_s"]))
    held = data.get("held")
    graph.set_held(held if held in graph.objects() else None)


class GraphMirror:
    """The scene (from /scene_graph/scene) and a SceneGraph following /scene_graph/state."""

    def __init__(self) -> None:
        self.lock = threading.RLock()
        """Hold it while reading the graph: updates arrive on ROS threads."""
        self.spec: SceneSpec | None = None
        self.graph: SceneGraph | None = None
        self.updates = 0
        self.ready = Awaited(f"the scene on {names.SCENE} (the scene_graph node)",
                             lambda: self.graph is not None)
        """Call to check (and log) whether the scene has arrived."""

    def start(self) -> None:
        """Subscribe to the scene and the belief."""
        subscribe(names.SCENE, "scene", self._on_scene)
        subscribe(names.GRAPH_STATE, "graph_state", self.apply)

    def _on_scene(self, data: dict[str, Any]) -> None:
        spec = parse_scene(data["scene"], file=names.SCENE)
        with self.lock:
            if spec != self.spec:
                self.spec, self.graph = spec, SceneGraph(spec, Layout(spec))

    def apply(self, data: dict[str, Any]) -> None:
        """Take one published belief (ignored until the scene is known)."""
        with self.lock:
            if self.graph is not None:
                apply_state(self.graph, data)
                self.updates += 1
