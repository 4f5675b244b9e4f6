"""Graph routines, one of each: adjacency lists, breadth-first search, union-find.

The actuator graph (:mod:`graph`), the tableau's structural diagnostics
(:mod:`tableau`), the solver's independent parts (:mod:`solve`) and the diagrams
(:mod:`draw`) all search the same kind of graph: an undirected multigraph whose
nodes and edges are names (an edge is a branch, so two parallel branches are two
edges).  Everything here keeps the order it is given: neighbours in the order
their edges were listed, nodes in the order a search first reaches them, so the
results (and the messages built from them) are the same on every run.

Standard library only, imported by nothing heavy: a graph library would cost more
to import than these few lines cost to read.
"""

from __future__ import annotations

from collections import deque


def adjacency(edges, nodes=()) -> dict:
    """{node: [(neighbour, edge), ...]} of the undirected multigraph of ``edges``.

    ``edges`` are (edge, u, v) triples; each edge is listed at both ends, in the
    order given, and a self-loop (u == v) once.  ``nodes`` start the map, so that a
    node no edge meets has an (empty) entry; the searches below accept a node with
    no entry too.
    """
    adjacent: dict = {n: [] for n in nodes}
    for edge, u, v in edges:
        adjacent.setdefault(u, []).append((v, edge))
        if v != u:
            adjacent.setdefault(v, []).append((u, edge))
    return adjacent


def walk(adjacent: dict, start, follow=None):
    """Breadth-first from ``start``: every edge looked at, as (node, neighbour, edge, first).

    ``first`` is True when the search reaches ``neighbour`` for the first time,
    through this edge (then it goes on from there); an edge to a node already
    reached is yielded too, with ``first`` False, which is what a caller checking
    a constraint around every loop needs.  ``follow(neighbour, edge)``, when
    given, restricts the search to the edges it accepts.
    """
    seen, queue = {start}, deque([start])
    while queue:
        n = queue.popleft()
        for m, edge in adjacent.get(n, ()):
            if follow is not None and not follow(m, edge):
                continue
            first = m not in seen
            if first:
                seen.add(m)
                queue.append(m)
            yield n, m, edge, first


def search_tree(adjacent: dict, start, follow=None) -> dict:
    """{node: (parent, edge)} of the breadth-first tree from ``start``; ``start`` maps to None.

    The keys are the nodes reachable from ``start`` (through the edges ``follow``
    accepts, see :func:`walk`), in the order the search reaches them; each node's
    depth is one more than its parent's.
    """
    tree = {start: None}
    for n, m, edge, first in walk(adjacent, start, follow):
        if first:
            tree[m] = (n, edge)
    return tree


def tree_path(tree: dict, node) -> tuple[list, list]:
    """(nodes, edges) from the root of a :func:`search_tree` down to ``node``.

    ``nodes`` runs root ... node, ``edges`` are the edges between them (one fewer).
    """
    nodes, edges = [node], []
    while tree[node] is not None:
        node, edge = tree[node]
        nodes.append(node)
        edges.append(edge)
    return nodes[::-1], edges[::-1]


def tree_path_between(tree: dict, a, b) -> tuple[list, list]:
    """(nodes a ... b, the edges between) in a :func:`search_tree`, through their nearest
    common ancestor: up from ``a`` to it, then down to ``b``."""
    nodes_a, edges_a = tree_path(tree, a)
    nodes_b, edges_b = tree_path(tree, b)
    shared = 0  # the root ... nearest common ancestor prefix of both paths
    while shared < min(len(nodes_a), len(nodes_b)) and nodes_a[shared] == nodes_b[shared]:
        shared += 1
    return (nodes_a[shared - 1:][::-1] + nodes_b[shared:],
            edges_a[shared - 1:][::-1] + edges_b[shared - 1:])


def forest_path(adjacent: dict, start, goal) -> tuple[list, list]:
    """(nodes start ... goal, the edges between) along the one path of a forest.

    ``goal`` must be reachable from ``start``.  In a graph with loops this is the
    breadth-first (fewest edges) path.
    """
    return tree_path(search_tree(adjacent, start), goal)


def components(adjacent: dict, nodes) -> list[list]:
    """The connected components of the graph, as lists of nodes.

    One component per node of ``nodes`` not already in an earlier one, in that
    order; each lists its nodes in breadth-first order from its first node.
    """
    seen, found = set(), []
    for start in nodes:
        if start not in seen:
            component = list(search_tree(adjacent, start))
            seen.update(component)
            found.append(component)
    return found


class UnionFind:
    """Disjoint sets of hashable items, each item alone in its set until joined.

    :meth:`find` names a set by one of its items (with path halving, so that a long
    run of joins stays cheap); :meth:`union` joins two sets and says whether they
    were apart, which is how a spanning forest is grown and a loop detected.
    """

    def __init__(self, items=()):
        self.parent = {item: item for item in items}

    def find(self, item):
        """The representative of ``item``'s set (an item never seen is its own set)."""
        parent = self.parent
        while parent.get(item, item) != item:
            parent[item] = parent.get(parent[item], parent[item])
            item = parent[item]
        return item

    def union(self, a, b) -> bool:
        """Join the sets of ``a`` and ``b``; False if they already were one set."""
        root_a, root_b = self.find(a), self.find(b)
        if root_a == root_b:
            return False
        self.parent[root_a] = root_b
        return True

    def connected(self, a, b) -> bool:
        return self.find(a) == self.find(b)

    def groups(self, items) -> list[list]:
        """``items`` partitioned by set, each group and the groups in the order of ``items``."""
        found: dict = {}
        for item in items:
            found.setdefault(self.find(item), []).append(item)
        return list(found.values())
