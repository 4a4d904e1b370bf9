"""The scene graph's node-and-edge store: a small directed graph with NetworkX's interface.

The scene graph needs a handful of operations (nodes with attributes, one relation per
edge, edges in and out of a node); NetworkX itself takes 0.12 s to import, most of a
command-line start-up that never draws the graph. `to_networkx()` gives the real thing
for drawing and analysis.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import networkx as nx


class NodeView:
    """`g.nodes`: iterate names, `g.nodes[name]` for attributes, `g.nodes(data="type")`."""

    def __init__(self, nodes: dict[str, dict[str, Any]]):
        self._nodes = nodes

    def __iter__(self) -> Iterator[str]:
        return iter(self._nodes)

    def __len__(self) -> int:
        return len(self._nodes)

    def __getitem__(self, name: str) -> dict[str, Any]:
        return self._nodes[name]

    def __call__(self, data: str) -> list[tuple[str, Any]]:
        """(name, attribute) for every node, as NetworkX's `nodes(data=...)`."""
        return [(n, attrs.get(data)) for n, attrs in self._nodes.items()]


class DiGraph:
    """Nodes with attributes and directed edges with one `relation` each."""

    def __init__(self) -> None:
        self._nodes: dict[str, dict[str, Any]] = {}
        self._out: dict[str, dict[str, str]] = {}
        self._in: dict[str, dict[str, str]] = {}

    @property
    def nodes(self) -> NodeView:
        """The nodes and their attributes."""
        return NodeView(self._nodes)

    def __contains__(self, name: object) -> bool:
        return name in self._nodes

    def has_node(self, name: str) -> bool:
        """Whether the node exists."""
        return name in self._nodes

    def add_node(self, name: str, **attrs: Any) -> None:
        """Add a node, or update its attributes."""
        self._nodes.setdefault(name, {}).update(attrs)
        self._out.setdefault(name, {})
        self._in.setdefault(name, {})

    def remove_node(self, name: str) -> None:
        """Remove a node and every edge that touches it."""
        for v in self._out.pop(name, {}):
            self._in[v].pop(name, None)
        for u in self._in.pop(name, {}):
            self._out[u].pop(name, None)
        del self._nodes[name]

    def add_edge(self, u: str, v: str, relation: str) -> None:
        """Add (or relabel) the edge u → v."""
        for n in (u, v):
            if n not in self._nodes:
                self.add_node(n)
        self._out[u][v] = relation
        self._in[v][u] = relation

    def has_edge(self, u: str, v: str) -> bool:
        """Whether the edge u → v exists."""
        return v in self._out.get(u, {})

    def remove_edge(self, u: str, v: str) -> None:
        """Remove the edge u → v (KeyError if there is none)."""
        del self._out[u][v]
        del self._in[v][u]

    def remove_edges_from(self, pairs: Iterable[tuple[str, str]]) -> None:
        """Remove those edges that exist, as NetworkX does."""
        for u, v in pairs:
            if self.has_edge(u, v):
                self.remove_edge(u, v)

    def out_edges(self, node: str, data: str = "relation") -> list[tuple[str, str, str]]:
        """(node, to, relation) for the edges out of a node."""
        return [(node, v, r) for v, r in self._out.get(node, {}).items()]

    def in_edges(self, node: str, data: str = "relation") -> list[tuple[str, str, str]]:
        """(from, node, relation) for the edges into a node."""
        return [(u, node, r) for u, r in self._in.get(node, {}).items()]

    def edges(self, data: str = "relation") -> list[tuple[str, str, str]]:
        """Every (from, to, relation) edge."""
        return [(u, v, r) for u, out in self._out.items() for v, r in out.items()]

    def copy(self) -> DiGraph:
        """An independent copy."""
        out = DiGraph()
        out._nodes = {n: dict(a) for n, a in self._nodes.items()}
        out._out = {n: dict(e) for n, e in self._out.items()}
        out._in = {n: dict(e) for n, e in self._in.items()}
        return out

    def to_networkx(self) -> nx.DiGraph:
        """The same graph as a NetworkX DiGraph (imports NetworkX)."""
        import networkx as nx

        g = nx.DiGraph()
        g.add_nodes_from(self._nodes.items())
        g.add_edges_from((u, v, {"relation": r}) for u, v, r in self.edges())
        return g
