"""The graph routines every search of the package uses (:mod:`fingerlike_cli.solver.graphs`)."""

from fingerlike_cli.solver.graphs import (UnionFind, adjacency, components, forest_path, search_tree,
                                          tree_path_between, walk)

#   r --a-- x --b-- y        z (alone)
#           |  \
#           c   d (parallel to c)
#           |  /
#           w
EDGES = [("a", "r", "x"), ("b", "x", "y"), ("c", "x", "w"), ("d", "x", "w"), ("s", "y", "y")]


def test_adjacency_lists_each_edge_at_both_ends_in_order_and_a_self_loop_once():
    adjacent = adjacency(EDGES, ("z",))
    assert adjacent == {"z": [], "r": [("x", "a")], "x": [("r", "a"), ("y", "b"), ("w", "c"), ("w", "d")],
                        "y": [("x", "b"), ("y", "s")], "w": [("x", "c"), ("x", "d")]}


def test_walk_yields_every_edge_looked_at_and_whether_it_reached_a_new_node():
    steps = list(walk(adjacency(EDGES), "r"))
    assert [(n, m, e) for n, m, e, first in steps if first] == [("r", "x", "a"), ("x", "y", "b"),
                                                                 ("x", "w", "c")]
    assert ("x", "w", "d", False) in steps and ("y", "y", "s", False) in steps
    restricted = [(n, m, e) for n, m, e, _ in walk(adjacency(EDGES), "r", lambda m, e: e != "b")]
    assert ("x", "y", "b") not in restricted


def test_search_tree_is_breadth_first_and_paths_run_through_it():
    tree = search_tree(adjacency(EDGES), "r")
    assert tree == {"r": None, "x": ("r", "a"), "y": ("x", "b"), "w": ("x", "c")}
    assert search_tree(adjacency(EDGES), "z") == {"z": None}  # a node with no entry
    assert tree_path_between(tree, "y", "w") == (["y", "x", "w"], ["b", "c"])
    assert tree_path_between(tree, "w", "r") == (["w", "x", "r"], ["c", "a"])
    assert tree_path_between(tree, "y", "y") == (["y"], [])
    assert forest_path(adjacency(EDGES[:3]), "y", "r") == (["y", "x", "r"], ["b", "a"])


def test_components_in_order_of_their_first_node():
    assert components(adjacency(EDGES, ("z",)), ["z", "w", "r", "y"]) == [["z"], ["w", "x", "r", "y"]]


def test_union_find_joins_sets_and_groups_items_in_order():
    sets = UnionFind("abc")
    assert sets.union("a", "b") and not sets.union("b", "a")
    assert sets.union("d", "e")  # items never seen are sets of their own
    assert sets.connected("a", "b") and not sets.connected("a", "c") and not sets.connected("a", "d")
    assert sets.groups("abcde") == [["a", "b"], ["c"], ["d", "e"]]
    chain = UnionFind(range(1000))
    for i in range(999):
        chain.union(i, i + 1)
    assert chain.connected(0, 999) and len(chain.groups(range(1000))) == 1
