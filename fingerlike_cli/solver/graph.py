"""The actuator graph of section 3.2: G° (undirected) -> G (directed) -> G* (augmented).

:func:`augmented_network` takes a network in the undirected form (`between:`
branches, nodal incidence lists, `geometry`) and returns the equivalent directed
G* (every branch `from`/`to`, augmenting branches added, `torque_branches`
listed), which the tableau solves as written.  The steps, as the design states
them:

1. G° after hinging; a part not connected to the reference is an error.
2. The spanning tree: G° without the closing branches of `geometry.loops` and
   without all but one member of each group of parallel branches.
3. Directions.  Each actuator node's orientation s_n is a ±1 unknown; a branch
   b on side k of node n's incidence list has incidence σ_k·s_n there (σ = +1
   for the first side, −1 for the second), so a branch between two actuator
   nodes ties their orientations (a signed graph).  It is consistent exactly
   when every loop of actuator nodes has an even number of nodes where the loop
   turns back (its two branches on the same side); a loop with an odd number is
   undirectable and reported with those nodes.  Each connected group is then
   oriented by its anchors: fixed `from`/`to` branches, and the twigs hanging it
   from the reference or a mechanical node, which point outward.  Anchors that
   disagree are an error, never a silent reversal.  Branches with no actuator
   end are twigs (outward), parallel twins, or take their `between` order.
4. An isolated undirectable loop (appendix A, figures 10 and 11) is cut open at
   its hook node h: one of its two ends moves to a new mechanical node h′
   attached at C(θ), and the loop's variables are rescaled, x′ = x/2 and
   f′ = 2f, so that the hook constraint e_h + (Σ x)/2 = C(θ) and the tension
   f = f_h/2 hold (figure 11).  The pipeline then restarts on the cut graph.
5. Augmentation: a displacement generator ``attach_<n>`` from the reference to
   every mechanical node, ``close_<b>`` in series with every closing branch.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from ..errors import Diagnostic, DiagnosticSink, NetworkError
from .graphs import (UnionFind, adjacency, forest_path, search_tree, tree_path,
                     tree_path_between, walk)
from ..network.branch_types import BRANCH_TYPES
from ..network.laws import BranchLaw, NonlinearLaw
from ..network.model import Branch, GeometryEntry, Network, Node
from ..geometry.routes import Route, derive_lengths, describe_unknown, same_function

HOOK_SCALE = 2  # x = 2x′ and f = f′/2 on the branches of a cut isolated loop (appendix A)


@dataclass(frozen=True)
class GraphReport:
    """What direction assignment and augmentation did, for `solve` and `draw` to show."""

    twigs: tuple  # branches of the spanning tree
    links: tuple  # the others: closing branches and parallel members
    flipped: tuple  # branches directed against their `between` order
    unforced: tuple  # links no rule decided: directed by their `between` order
    added: tuple  # generated augmenting branches (attach_*, close_*), in order
    hooks: tuple = ()  # (closing branch, hook node, loop branches) cut per appendix A
    scales: dict = field(default_factory=dict)  # branch -> s: x = s·x′, f = f′/s
    lengths: tuple = ()  # LengthSource: where each attachment and loop entry came from


@dataclass(frozen=True)
class LengthSource:
    """An augmenting generator's length: the branches it spans and the routes it came from."""

    kind: str  # "attachment" (e_n, node n) or "loop" (c_b, closing branch b)
    name: str
    branches: tuple  # the tree path from the reference to n, or b's loop (b first)
    routes: tuple = ()  # (coefficient, route name): the value is Σ coefficient·ℓ(route)


def augmented_network(network: Network) -> tuple[Network, GraphReport]:
    """The directed G* of an undirected network, with a report of what was decided."""
    hooks, scales = [], {}
    while True:
        graph = _Graph(network)
        hook = graph.direct()
        if hook is None:
            directed, added = graph.augment()
            report = GraphReport(
                twigs=tuple(graph.twigs), links=tuple(graph.links),
                flipped=tuple(b for b in graph.order if graph.was_flipped(b)),
                unforced=tuple(graph.unforced), added=added, hooks=tuple(hooks), scales=scales,
                lengths=graph.length_sources())
            return directed, report
        network = _cut_hook(network, *hook, scales)
        hooks.append(hook)


class _Graph:
    """Direction assignment on one undirected network (raises NetworkError on failure)."""

    def __init__(self, network: Network):
        self.network = network
        self.reference = network.reference
        self.kind = {n.name: n.kind for n in network.nodes}
        self.order = [b.name for b in network.branches]
        self.branch = {b.name: b for b in network.branches}
        self.ends = {b.name: (b.between if b.between is not None else (b.tail, b.head))
                     for b in network.branches}
        self.fixed = {b.name for b in network.branches if b.between is None}
        self.has_pulleys = any(b.pulley for b in network.branches)
        self.side = {}  # (node, branch) -> +1 (first side) or -1 (second side)
        for node in network.nodes:
            for sign, names in zip((1, -1), node.sides or ()):
                for name in names:
                    self.side[node.name, name] = sign
        self.adjacent = adjacency(((b, *self.ends[b]) for b in self.order),
                                  (n.name for n in network.nodes))
        self.direction: dict = {}  # branch -> (tail, head)
        self.orientation: dict = {}  # actuator node -> ±1
        self.twigs, self.links, self.unforced = [], [], []
        self.parent: dict = {}  # node -> (parent node, twig)
        self.depth: dict = {}

    # -- 1. connectivity ------------------------------------------------------
    def check_connected(self):
        seen = search_tree(self.adjacent, self.reference)
        floating = [n.name for n in self.network.nodes if n.name not in seen]
        if not floating:
            return
        sink = DiagnosticSink()
        while floating:
            part = search_tree(self.adjacent, floating[0])
            names = [n for n in floating if n in part]
            floating = [n for n in floating if n not in part]
            branches = [b for b in self.order if self.ends[b][0] in part]
            what = f"node `{names[0]}` is" if len(names) == 1 else \
                "nodes " + ", ".join(f"`{n}`" for n in names) + " are"
            via = f" (branches {', '.join(branches)})" if branches else ""
            sink.error(self.network.node(names[0]).loc,
                       f"{what} not connected to the reference `{self.reference}`{via}; if this "
                       f"part hangs from the reference frame, join it there with "
                       f"`hinge: [[{self.reference}, {names[0]}]]`", code="floating")
        sink.raise_if_errors()

    # -- 2. the spanning tree -------------------------------------------------
    def spanning_tree(self):
        """The tree of G°: every branch but the links, which close its loops.

        Links are the closing branches (named in `geometry.loops`, or in route form
        `geometry.closing` and then whichever branch closes a loop first, in file
        order), all but one of each group of parallel branches, and a branch whose loop
        runs round a pulley (through both its sides).  The last two close with zero
        length and get no entry.
        """
        network = self.network
        routed = bool(network.routes)
        preferred = dict(network.loops) if network.loops or not routed else dict(network.closing)
        sink = DiagnosticSink()
        for b in self.order:
            u, v = self.ends[b]
            if u == v:
                sink.error(self.branch[b].loc, f"branch `{b}` starts and ends at node `{u}` "
                           "(a self-loop); write the loop with a second node, or, for a cable "
                           "round a pulley or hook, as a `pulley` branch", code="self-loop")
        sink.raise_if_errors()
        kept_parallel, candidates = {}, []
        for b in self.order:
            if b in preferred:
                continue
            key = frozenset(self.ends[b])
            if key in kept_parallel:
                continue  # a parallel member: a link
            kept_parallel[key] = b
            candidates.append(b)
        forest = UnionFind(self.adjacent)
        tree, chosen = [], []
        for b in candidates:
            u, v = self.ends[b]
            if forest.union(u, v):
                tree.append(b)
            elif self.has_pulleys and self._closes_at_axle(self._cycle_with(b, tree)):
                continue
            elif routed and not network.loops:
                chosen.append(b)
            else:
                cycle = self._cycle_with(b, tree)
                sink.error(self.branch[b].loc, f"the loop {', '.join(cycle)} has no closing branch: "
                           "name one of its branches in `geometry.loops` with the length that "
                           "closes it", code="loop-without-entry")
        sink.raise_if_errors()
        tree_set = set(tree)
        reached = search_tree(self.adjacent, self.reference, lambda m, b: b in tree_set)
        spanned = set(reached)
        for b, entry in preferred.items():
            if (self.ends[b][0] in spanned) != (self.ends[b][1] in spanned):
                cut = sorted(set(self.ends[b]) - spanned)
                key = "geometry.loops" if b in network.loops else "geometry.closing"
                sink.error(getattr(entry, "loc", entry), f"`{b}` closes no loop: it is the only "
                           f"path to {', '.join(cut)}, so it cannot be a closing branch; remove "
                           f"its `{key}` entry", code="bridge")
        sink.raise_if_errors()
        self.twigs = [b for b in self.order if b in tree_set]
        self.links = [b for b in self.order if b not in tree_set]
        self.kept_parallel = kept_parallel
        # parents and depths, breadth first from the reference
        for n, step in reached.items():
            if step is None:
                self.depth[n] = 0
            else:
                self.parent[n] = step
                self.depth[n] = self.depth[step[0]] + 1
        closing = set(preferred) | set(chosen)
        if routed and not network.loops:  # a chosen branch whose loop has no length has no entry
            parents = self.parent_tree()
            closing = {b for b in closing if not self._zero_loop(self._loop_in(b, tree, parents))}
        self.closing = [b for b in self.order if b in closing]  # the links with a loop entry

    def _zero_loop(self, cycle) -> bool:
        """Whether the loop ``cycle`` (its closing branch first) has zero length: a branch
        and its parallel twin, or a loop round a pulley."""
        parallel = len(cycle) == 2 and frozenset(self.ends[cycle[0]]) == frozenset(self.ends[cycle[1]])
        return parallel or (self.has_pulleys and self._closes_at_axle(cycle))

    def _closes_at_axle(self, cycle) -> bool:
        """Whether the loop ``cycle`` runs round a pulley: in by one side, out by the other.

        Such a loop only says where the cable sits on the pulley (x₁ − x₂, which
        nothing else fixes: the pulley's law ties x₁ + x₂), so it closes with zero
        length, like parallel branches, and needs no entry.
        """
        sides: dict = {}
        for b in cycle:
            if self.branch[b].pulley is not None:
                sides.setdefault(self.branch[b].pulley, set()).add(self.branch[b].half)
        return any(len(halves) == 2 for halves in sides.values())

    def _cycle_with(self, branch, tree) -> list:
        """The loop ``branch`` closes in ``tree`` (a tree still being built): the
        closing branch, then back from v to u."""
        u, v = self.ends[branch]
        _, branches = forest_path(adjacency((b, *self.ends[b]) for b in tree), u, v)
        return [branch] + branches[::-1]

    def _loop_in(self, branch, tree, parents) -> list:
        """:meth:`_cycle_with` in the finished tree, by its parents (:meth:`parent_tree`):
        the path walks up to the nearest common ancestor, not over the whole tree."""
        u, v = self.ends[branch]
        if u not in parents or v not in parents:
            return self._cycle_with(branch, tree)
        return [branch] + tree_path_between(parents, v, u)[1]

    # -- 3. directions --------------------------------------------------------
    def orient_at(self, branch, node):
        """The direction an actuator node's list gives ``branch`` once the node is oriented."""
        sign = self.side[node, branch] * self.orientation[node]
        other = self.ends[branch][1] if self.ends[branch][0] == node else self.ends[branch][0]
        return (other, node) if sign > 0 else (node, other)

    def fixed_direction(self, branch):
        b = self.branch[branch]
        return (b.tail, b.head)

    def direct(self):
        """Assign every direction; returns a hook to cut (appendix A), or None when done.

        As in the memo's G^m, a branch that ends on a mechanical node (or the
        reference) imposes no side there: only actuator nodes constrain, and a
        loop through the mechanism is no parity loop.  Each connected group of
        actuator nodes is oriented from its anchors (fixed branches, and the
        twigs hanging it from the reference or a mechanical node, which point
        outward), which must agree.
        """
        self.check_connected()
        self.spanning_tree()
        sink = DiagnosticSink()
        position = {n.name: i for i, n in enumerate(self.network.nodes)}
        actuators = sorted((n for n, k in self.kind.items() if k == "actuator"),
                           key=lambda n: (self.depth[n], position[n]))
        for start in actuators:
            if start in self.orientation:
                continue
            component = self.orient_component(start)
            if isinstance(component, tuple):  # an odd loop: undirectable
                return self.undirectable(*component, sink)
            self.anchor_component(start, component, sink)
        sink.raise_if_errors()
        for b in self.order:
            self.direction[b] = self.decided_direction(b, sink)
        sink.raise_if_errors()
        return None

    def orient_component(self, start):
        """Tentative orientations of one actuator group (s_start = +1), or an odd loop found."""
        self.orientation[start] = 1
        self.constraint_parent = {start: None}
        component = [start]
        for n, m, b, first in walk(self.adjacent, start, lambda m, b: self.kind[m] == "actuator"):
            # incidence σ_n·s_n at n and σ_m·s_m at m are opposite: s_m = −σ_n σ_m s_n
            expected = -self.side[n, b] * self.side[m, b] * self.orientation[n]
            if first:
                self.orientation[m] = expected
                self.constraint_parent[m] = (n, b)
                component.append(m)
            elif self.orientation[m] != expected:
                return (b, n, m)
        return component

    def anchor_component(self, start, component, sink):
        """Flip a group's orientations to honour its anchors, and check that they agree.

        Anchors are the fixed `from`/`to` branches, the branches from the reference
        (twigs or not: a muscle's origin does not depend on the tree) and, for a group
        the reference does not reach, the twigs that hang it from a mechanical node;
        all point outward (design rule 2).
        Anchors that disagree would silently reverse a branch (a muscle pushing
        instead of pulling), so they are an error naming the loop between them.
        """
        members = set(component)
        anchors = []  # (branch, actuator node, orientation that anchor asks for)
        for n in component:
            for other, b in self.adjacent[n]:
                if b in self.fixed:
                    tail, head = self.fixed_direction(b)
                    anchors.append((b, n, (1 if head == n else -1) * self.side[n, b]))
                elif other == self.reference or (self.kind[other] != "actuator"
                                                 and self.parent.get(n) == (other, b)):
                    anchors.append((b, n, self.side[n, b]))  # outward: enters n
        # a group the reference (or a fixed branch) orients ignores the twigs that hang it
        # from the mechanism: they are insertions, not origins, on a tree through a bone
        strong = [a for a in anchors if a[0] in self.fixed or
                  self.reference in self.ends[a[0]]]
        anchors = strong or anchors
        anchors.sort(key=lambda a: (a[0] not in self.fixed, self.order.index(a[0])))
        if not anchors:
            return
        b0, n0, wanted = anchors[0]
        flip = wanted * self.orientation[n0]
        reported = set()
        for b, n, wanted_n in anchors[1:]:
            if flip * self.orientation[n] == wanted_n or b in reported or b == b0:
                continue
            reported.add(b)
            sink.error(self.branch[b].loc, self._anchor_clash(b0, n0, b, n, members),
                       code="undirectable")
        for n in component:
            self.orientation[n] *= flip

    def _anchor_clash(self, b0, n0, b, n, members) -> str:
        def why(branch):
            return "is fixed" if branch in self.fixed else "runs outward from " \
                f"`{self._outer_end(branch)}`"

        if n == n0:
            via = f"the incidence list of `{n}` gives"
        else:
            nodes, _ = self._constraint_path(n0, n)
            via = "the incidence lists of " + ", ".join(f"`{x}`" for x in nodes) + " give"
        advice = ("check the sides of the lists and the `from`/`to` directions"
                  if b0 in self.fixed or b in self.fixed else
                  "check the sides of those lists (or fix a direction with `from`/`to`)")
        return (f"undirectable: `{b0}` {why(b0)} and `{b}` {why(b)}, but {via} them opposite "
                f"directions; {advice}")

    def _outer_end(self, branch) -> str:
        u, v = self.ends[branch]
        return u if self.kind[u] != "actuator" else v

    def _constraint_path(self, n, m):
        """Nodes and branches from n to m along the orientation tree of their group."""
        return tree_path_between(self.constraint_parent, n, m)

    def decided_direction(self, b, sink):
        if b in self.fixed:
            return self.fixed_direction(b)
        u, v = self.ends[b]
        for n in (u, v):
            if self.kind[n] == "actuator":
                return self.orient_at(b, n)
        if b in self.twigs:
            return (u, v) if self.depth[u] < self.depth[v] else (v, u)  # outward
        twin = self.kept_parallel.get(frozenset((u, v)))
        if twin is not None and twin != b:
            return self.decided_direction(twin, sink)
        self.unforced.append(b)
        return (u, v)

    def undirectable(self, link, n, m, sink):
        """An odd loop among actuator nodes: cut it if isolated (appendix A), else report it."""
        nodes, path = self._constraint_path(n, m)
        branches = path + [link]  # around the loop, back to n
        at_node = {x: (branches[i - 1], branches[i]) for i, x in enumerate(nodes)}
        turns = [x for x, (a, c) in at_node.items() if self.side[x, a] == self.side[x, c]]
        hook = min(nodes, key=lambda x: self.depth[x])
        isolated = all(len(self.adjacent[x]) == 2 for x in nodes if x != hook) and \
            turns == [hook]
        entry = next((b for b in branches if b in self.network.loops), None)
        if isolated and entry is not None:
            return (entry, hook, tuple(branches))
        loop = " -> ".join(nodes + [nodes[0]])
        where = ", ".join(f"`{x}`" for x in turns)
        reason = ("it is isolated, but no branch of it has a `geometry.loops` entry for the hook "
                  "constraint C(θ) (appendix A)" if isolated else
                  "only an isolated loop (no branches at its nodes but its own, except at the hook "
                  "node nearest the reference) can be transformed (appendix A)")
        sink.error(self.branch[link].loc,
                   f"undirectable loop {loop} ({', '.join(branches)}): at {where} its two branches "
                   f"are on the same side of the incidence list, so its directions cannot agree "
                   f"all the way round; {reason}. If the cable turns at {where} round a pulley "
                   f"or a hook, write that turn as a `pulley` branch (`between` the cable's two "
                   f"ends, `axle` the node it turns round): a pulley's two sides pull its axle "
                   f"the same way, so the loop is directable",
                   code="undirectable")
        sink.raise_if_errors()
        return None

    def was_flipped(self, b) -> bool:
        return b not in self.fixed and self.direction[b] != tuple(self.ends[b])

    def directed_law(self, b) -> BranchLaw:
        """``b``'s law in the directions assigned.

        A law is written in the directions the tool assigns, except a pulley's: its
        sides' laws are written from each cable end to the axle (the `between` order),
        so a side directed the other way has its x and f negated there.  The cable's
        `length` is measured the way the first side is directed (outward, as a tendon
        runs): x₁ + x₂ = length in the directions assigned, whether the axle is beyond
        the cable's ends (a pulley on the mechanism) or before them (a hook).  A tendon's
        law is written in its `between` order too (x its elongation from the first node to
        the second), as it is not the same law the other way round.
        """
        law = self.branch[b].law
        if isinstance(law, NonlinearLaw) and BRANCH_TYPES[self.branch[b].type].between_order:
            return law.rescaled({b}, -1) if self.was_flipped(b) else law  # x, f negated
        if self.branch[b].pulley is None:
            return law
        sign = {c: -1 if self.was_flipped(c) else 1 for c in law.references}
        first = next(c for c in law.references if self.branch[c].half == 1)
        return dataclasses.replace(law, gamma={c: g * sign[c] for c, g in law.gamma.items()},
                                   lam={c: g * sign[c] for c, g in law.lam.items()},
                                   mu=law.mu * sign[first] if law.mu != 0 else law.mu)

    def length_sources(self) -> tuple:
        """For each attachment and loop entry: the branches it spans, the routes it came from."""
        routes = {(d.kind, d.name): d.routes for d in self.derived}
        tree, found = self.parent_tree(), []
        for node in self.network.nodes:
            if node.kind == "mechanical" and node.name in self.depth:
                _, path = tree_path(tree, node.name)
                found.append(LengthSource("attachment", node.name, tuple(path),
                                          routes.get(("attachment", node.name), ())))
        for b in self.closing:  # b, then the tree path back from its second end to its first
            u, v = self.ends[b]
            _, back = tree_path_between(tree, v, u)
            found.append(LengthSource("loop", b, (b, *back), routes.get(("loop", b), ())))
        return tuple(found)

    def zero_loops(self) -> list:
        """The loops that close with zero length, as closed routes of length 0.

        Each parallel branch with the twin kept in the tree, and, for each pulley, the
        walk in by one side, out by the other and back along the tree: their equations
        join the routes' (a closing branch may be any of the branches in such a loop).
        """
        import sympy

        found, first_of = [], {}
        for b in self.order:
            u, v = self.ends[b]
            twin = first_of.setdefault(frozenset((u, v)), b)
            if twin != b and u != v:
                found.append(Route(f"({twin} || {b})", (twin, b), (u, v, u), sympy.S.Zero,
                                   self.branch[b].loc))
        sides: dict = {}
        for b in self.order:
            if self.branch[b].pulley is not None:
                sides.setdefault(self.branch[b].pulley, []).append(b)
        tree = self.parent_tree()
        for pulley, (first, second) in sides.items():
            (a, axle), (b, _) = self.ends[first], self.ends[second]
            nodes, branches = tree_path_between(tree, b, a) if a != b else ([a], [])
            found.append(Route(f"(round {pulley})", (first, second, *branches),
                               (a, axle, *nodes), sympy.S.Zero, self.branch[first].loc))
        return found

    def parent_tree(self) -> dict:
        """The spanning tree as a :func:`graphs.search_tree` map (node -> (parent, twig))."""
        return {n: self.parent.get(n) for n in self.depth}

    # -- 4½. the lengths of the augmenting generators ----------------------------
    def lengths(self) -> tuple[dict, dict]:
        """(attachments, loop entries) for this tree: as the file gives them, or from its routes."""
        network = self.network
        self.derived = ()
        if not network.routes:
            return network.attachments, network.loops
        mechanical = [n.name for n in network.nodes if n.kind == "mechanical"]
        self.derived = tuple(derive_lengths(
            network.routes, mechanical, self.reference, self.closing,
            {b: self.direction[b] for b in self.closing}, network.geometry_loc,
            self.zero_loops()))
        first_route = {r.name: r for r in network.routes}
        found = {"attachment": {}, "loop": {}}
        for d in self.derived:  # located at the first route it came from
            loc = first_route[d.routes[0][1]].loc if d.routes else network.geometry_loc
            found[d.kind][d.name] = GeometryEntry(d.value, loc)
        sink = DiagnosticSink()
        for kind, given in (("attachment", network.attachments), ("loop", network.loops)):
            for name, entry in given.items():
                derived = found[kind].get(name)
                if derived is not None and not same_function(entry.value, derived.value):
                    key = "attachments" if kind == "attachment" else "loops"
                    sink.error(entry.loc, f"`geometry.{key}.{name}` is {entry.value}, but the "
                               f"routes give {describe_unknown(kind, name)} = {derived.value}",
                               code="routes-disagree")
        sink.raise_if_errors()
        return found["attachment"], found["loop"]

    # -- 5. augmentation ------------------------------------------------------
    def augment(self) -> tuple[Network, tuple]:
        network, sink = self.network, DiagnosticSink()
        attachments, loops = self.lengths()
        taken_branches = set(self.order)
        taken_nodes = set(self.kind)
        new_branches = {b: dataclasses.replace(self.branch[b], tail=t, head=h, between=None,
                                               law=self.directed_law(b))
                        for b, (t, h) in self.direction.items()}
        added, new_nodes = [], []

        def generated(name, value, tail, head, loc):
            if name in taken_branches:
                sink.error(self.branch[name].loc, f"the branch name `{name}` is taken by a "
                           "generated augmenting branch; rename it", code="name-clash")
                return
            law = BranchLaw(name, {name: 1}, {}, {}, value)
            new_branches[name] = Branch(name, "displacement", tail, head, None, law, False,
                                        "augmenting", None, loc)
            added.append(name)

        for node in network.nodes:
            if node.kind == "mechanical":
                entry = attachments.get(node.name)
                if entry is None:
                    sink.error(node.loc, f"mechanical node `{node.name}` has no entry in "
                               "`geometry.attachments` (the length from the reference to it, "
                               f"e_{node.name}(θ))", code="missing-attachment")
                    continue
                generated(f"attach_{node.name}", entry.value, self.reference, node.name, entry.loc)
        for name, entry in attachments.items():
            if self.kind.get(name) != "mechanical":
                kind = self.kind.get(name) or "unknown"
                sink.error(entry.loc, f"`geometry.attachments` names `{name}`, which is "
                           f"{'an' if kind[0] in 'aeiou' else 'a'} {kind} node; only mechanical "
                           "nodes are attached", code="bad-attachment")
        for b, entry in loops.items():
            tail, head = self.direction[b]
            middle = f"close_{b}"
            if middle in taken_nodes:
                sink.error(network.node(middle).loc, f"the node name `{middle}` is taken by a "
                           "generated node; rename it", code="name-clash")
                continue
            new_nodes.append(Node(middle, "actuator", None, entry.loc))
            new_branches[b] = dataclasses.replace(new_branches[b], tail=middle)
            generated(f"close_{b}", entry.value, tail, middle, entry.loc)
        sink.raise_if_errors()
        theta = set(network.configuration_symbols)
        own_torque = [b for b in self.order if new_branches[b].law.is_independent_displacement
                      and new_branches[b].law.mu.free_symbols & theta]
        branches = tuple(new_branches[b] for b in self.order) + tuple(new_branches[a] for a in added)
        directed = dataclasses.replace(
            network, branches=branches, nodes=tuple(network.nodes) + tuple(new_nodes),
            torque_branches=tuple(added) + tuple(own_torque), attachments={}, loops={})
        return directed, tuple(added)


def _cut_hook(network: Network, entry: str, hook: str, loop: tuple, scales: dict) -> Network:
    """Figure 11: open an isolated undirectable loop at its hook node h onto a new node h′."""
    ends = {b.name: (b.between if b.between is not None else (b.tail, b.head))
            for b in network.branches}
    at_hook = [b for b in loop if hook in ends[b]]
    moved = at_hook[-1]  # this end of the loop moves to h′
    new_node = f"hook_{entry}"
    taken = next((n for n in network.nodes if n.name == new_node), None)
    if taken is not None:
        raise NetworkError(Diagnostic(taken.loc, f"the node name `{new_node}` is taken by the "
                                      f"node that opens the isolated loop of `{entry}` at its "
                                      f"hook `{hook}` (appendix A); rename it", code="name-clash"))
    for b in loop:
        scales[b] = scales.get(b, 1) * HOOK_SCALE
    loop_set = set(loop)

    def rescaled(law: BranchLaw) -> BranchLaw:
        if isinstance(law, NonlinearLaw):
            return law.rescaled(loop_set, HOOK_SCALE)
        # columns of the loop's branches: x_b = 2x′_b, f_b = f′_b/2 (x′ = Hx, f′ = H⁻¹f)
        gamma = {c: g * HOOK_SCALE if c in loop_set else g for c, g in law.gamma.items()}
        lam = {c: g / HOOK_SCALE if c in loop_set else g for c, g in law.lam.items()}
        return dataclasses.replace(law, gamma=gamma, lam=lam)

    branches = []
    for b in network.branches:
        law = rescaled(b.law)
        if b.name == moved:
            u, v = ends[b.name]
            pair = (new_node, v) if u == hook else (u, new_node)
            if b.between is not None:
                b = dataclasses.replace(b, between=pair, law=law)
            else:
                b = dataclasses.replace(b, tail=pair[0], head=pair[1], law=law)
        else:
            b = dataclasses.replace(b, law=law)
        branches.append(b)
    nodes = []
    for node in network.nodes:
        if node.name == hook:
            sides = tuple(tuple(n for n in side if n != moved) for side in node.sides)
            node = dataclasses.replace(node, sides=sides, side_locations=None)
        nodes.append(node)
    constraint = network.loops[entry]
    nodes.append(Node(new_node, "mechanical", None, constraint.loc))
    loops = {b: e for b, e in network.loops.items() if b != entry}
    attachments = dict(network.attachments)
    attachments[new_node] = GeometryEntry(constraint.value, constraint.loc)
    return dataclasses.replace(network, branches=tuple(branches), nodes=tuple(nodes),
                               loops=loops, attachments=attachments)
