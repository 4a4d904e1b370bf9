"""The scene_graph node: the belief from detections, its relations, queries and zones."""

from __future__ import annotations

import threading
from typing import Any

from marcer.ros import names
from marcer.ros.codec import detection_from_wire, zone_args, zone_to_wire
from marcer.ros.mirror import graph_state
from marcer.ros.node import Part
from marcer.ros.wire import JsonPublisher, call, serve, subscribe
from marcer.scene.graph import SceneGraph
from marcer.scene.layout import Layout
from marcer.scene.spec import SceneSpec


class SceneGraphPart(Part):
    """Owns the SceneGraph; publishes the scene (latched), the belief and its relations."""

    name = "scene_graph"
    rate_hz = 1.0
    """Purely reactive; its topics are latched, so a restarted subscriber catches up."""

    def __init__(self, spec: SceneSpec):
        self.spec = spec
        self.graph = SceneGraph(spec, Layout(spec))
        self.lock = threading.Lock()
        self._edges: list[tuple[str, str, str]] | None = None

    def start(self) -> None:
        """Topics and services; the scene goes out at once, latched for late joiners."""
        self.scene_pub = JsonPublisher(names.SCENE, "scene", latch=True)
        self.state_pub = JsonPublisher(names.GRAPH_STATE, "graph_state", latch=True)
        self.rel_pub = JsonPublisher(names.RELATIONS, "relations", latch=True)
        self.scene_pub.publish({"scene": self.spec.model_dump(mode="json")})
        subscribe(names.DETECTIONS, "detections", self.take, queue_size=2)
        serve(names.GRAPH_QUERY, "query", self._query)
        serve(names.GRAPH_REFRESH, "refresh", self._refresh)
        serve(names.SET_ZONE, "set_zone", self._set_zone)
        serve(names.REMOVE_ZONE, "remove_zone", self._remove_zone)
        with self.lock:
            self._publish()

    def take(self, d: dict[str, Any]) -> dict[str, Any]:
        """One perception frame into the belief; returns the belief published."""
        detections = [detection_from_wire(x) for x in d["detections"]]
        held = d.get("held")
        with self.lock:
            self.graph.update(detections, float(d["time_s"]))
            if held != self.graph.held() and (held is None or held in self.graph.objects()):
                self.graph.set_held(held)
            return self._publish()

    def _publish(self) -> dict[str, Any]:
        state = graph_state(self.graph)
        self.state_pub.publish(state)
        edges = self.graph.edges()
        if edges != self._edges:
            self._edges = edges
            self.rel_pub.publish({"time_s": self.graph.time_s, "edges": [
                {"from": u, "to": v, "relation": r} for u, v, r in edges]})
        return state

    def _refresh(self, d: dict[str, Any]) -> dict[str, Any]:
        return self.take(call(names.DETECT, "detect", {}))

    def _query(self, d: dict[str, Any]) -> dict[str, Any]:
        what = d.get("what", "snapshot")
        with self.lock:
            if what == "snapshot":
                return self.graph.snapshot()
            if what == "relations":
                return {"edges": [{"from": u, "to": v, "relation": r}
                                  for u, v, r in self.graph.edges(d.get("relation"))]}
            if what == "resolve":
                return {"name": self.graph.resolve(str(d["word"]))}
            if what == "object":
                name = str(d["name"])
                for o in self.graph.snapshot()["objects"]:
                    if o["name"] == name:
                        return dict(o)
                raise KeyError(f"no object named {name!r}")
        raise ValueError(f"unknown query {what!r} (snapshot, relations, resolve or object)")

    def _set_zone(self, d: dict[str, Any]) -> dict[str, Any]:
        with self.lock:
            zone = self.graph.set_zone(*zone_args(d))
            self._publish()
        return zone_to_wire(zone)

    def _remove_zone(self, d: dict[str, Any]) -> dict[str, Any]:
        name = str(d["name"])
        with self.lock:
            if name not in self.graph.zones:
                raise KeyError(f"no zone named {name!r}")
            self.graph.remove_zone(name)
            self._publish()
        return {}
