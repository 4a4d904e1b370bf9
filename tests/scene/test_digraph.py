"""The scene graph's own digraph behaves as NetworkX's DiGraph on the operations it offers."""

from __future__ import annotations

import random

import networkx as nx

from marcer.scene.digraph import DiGraph


def test_random_operations_match_networkx() -> None:
    rng = random.Random(7)
    ours, theirs = DiGraph(), nx.DiGraph()
    names = [f"n{i}" for i in range(12)]
    for _ in range(2000):
        op = rng.random()
        u, v = rng.sample(names, 2)
        if op < 0.3:
            ours.add_node(u, type="object", kind="block")
            theirs.add_node(u, type="object", kind="block")
        elif op < 0.6:
            rel = rng.choice(["supports", "has_inside"])
            ours.add_edge(u, v, relation=rel)
            theirs.add_edge(u, v, relation=rel)
        elif op < 0.8:
            ours.remove_edges_from([(u, v)])
            theirs.remove_edges_from([(u, v)])
        elif u in theirs:
            ours.remove_node(u)
            theirs.remove_node(u)
        assert sorted(ours.edges()) == sorted(theirs.edges(data="relation"))
        assert sorted(ours.nodes) == sorted(theirs.nodes)
        assert ours.has_node(u) == theirs.has_node(u)
    for n in theirs.nodes:
        assert sorted(ours.out_edges(n)) == sorted(theirs.out_edges(n, data="relation"))
        assert sorted(ours.in_edges(n)) == sorted(theirs.in_edges(n, data="relation"))
        assert ours.nodes[n] == theirs.nodes[n]
    copy = ours.to_networkx()
    assert sorted(copy.edges(data="relation")) == sorted(theirs.edges(data="relation"))
    clone = ours.copy()
    clone.add_edge("x", "y", relation="holds")
    assert not ours.has_edge("x", "y") and "x" not in ours
