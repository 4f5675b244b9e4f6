"""The tableau of equation (5) and its structural well-posedness diagnostics.

For a directed network G* with nodes N (reference last) and branches B:

    ( 0     0  A )   ( e )   (    0     )
    ( -Aᵀ   I  0 ) · ( x ) = (    0     )
    ( 0     Γ  Λ )   ( f )   ( Φ u + μ  )

A_a is the incidence matrix (+1 where a branch enters a node, −1 where it
leaves), A the reduced one (the reference row dropped).  :class:`Layout` owns
every index map from names to rows and columns; nothing else computes an index.

:func:`structural_problems` finds the reasons a tableau is singular whatever
the parameter values: a part not connected to the reference, a loop of
branches whose forces no law mentions (a loop of displacement generators: the
tension circulating in it is free), a cutset of branches whose displacements
no law mentions (a cutset of force generators: the part it cuts off can move
freely).  Each is an exact null vector of T.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import Diagnostic
from .graphs import UnionFind, adjacency, components, forest_path


@dataclass(frozen=True)
class Layout:
    """Names -> indices of the tableau: rows (KCL, KVL, laws) and columns (e, x, f)."""

    nodes: tuple  # non-reference nodes: rows of A, entries of e
    reference: str
    branches: tuple
    inputs: tuple

    def __post_init__(self):
        object.__setattr__(self, "_node_index", {n: i for i, n in enumerate(self.nodes)})
        object.__setattr__(self, "_branch_index", {b: i for i, b in enumerate(self.branches)})

    @property
    def n_nodes(self) -> int:
        return len(self.nodes)

    @property
    def n_branches(self) -> int:
        return len(self.branches)

    @property
    def size(self) -> int:
        return self.n_nodes + 2 * self.n_branches

    def node_index(self, node: str) -> int:
        return self._node_index[node]

    def branch_index(self, branch: str) -> int:
        return self._branch_index[branch]

    def e_column(self, node: str) -> int:
        return self._node_index[node]

    def x_column(self, branch: str) -> int:
        return self.n_nodes + self._branch_index[branch]

    def f_column(self, branch: str) -> int:
        return self.n_nodes + self.n_branches + self._branch_index[branch]

    kcl_row = e_column  # node force balance rows share the e ordering
    kvl_row = x_column  # loop-law rows share the x ordering
    law_row = f_column  # device-law rows share the f ordering


@dataclass(frozen=True)
class Tableau:
    """The directed network's tableau in sparse form, with dense views for checking."""

    network: object
    layout: Layout
    tail: dict  # branch -> node it leaves
    head: dict  # branch -> node it enters
    laws: dict  # branch -> BranchLaw (Γ, Λ, Φ, μ rows)
    torque_branches: tuple
    graph: object = None  # GraphReport when graph.augmented_network directed and augmented it
    source: object = None  # the network as written (undirected form), when it differs

    @property
    def scales(self) -> dict:
        """Branch -> s where x = s·x′ and f = f′/s (the cut loops of appendix A)."""
        return self.graph.scales if self.graph is not None else {}

    def incidence(self, node: str, branch: str) -> int:
        if self.head[branch] == self.tail[branch]:
            return 0
        return 1 if self.head[branch] == node else (-1 if self.tail[branch] == node else 0)

    # -- dense SymPy views (for tests, the benchmark's naive solve, and display) --
    def incidence_matrix(self, reduced: bool = True):
        """A (reduced: the reference row dropped) or A_a (reference as the last row)."""
        import sympy

        rows = list(self.layout.nodes) + ([] if reduced else [self.layout.reference])
        return sympy.Matrix([[self.incidence(n, b) for b in self.layout.branches] for n in rows])

    def law_matrices(self):
        """(Γ, Λ, Φ, μ) as dense SymPy matrices, rows in branch order."""
        import sympy

        layout = self.layout
        nb, nu = layout.n_branches, len(layout.inputs)
        gamma, lam = sympy.zeros(nb, nb), sympy.zeros(nb, nb)
        phi, mu = sympy.zeros(nb, nu), sympy.zeros(nb, 1)
        for b, law in self.laws.items():
            i = layout.branch_index(b)
            for c, v in law.gamma.items():
                gamma[i, layout.branch_index(c)] = v
            for c, v in law.lam.items():
                lam[i, layout.branch_index(c)] = v
            for u, v in law.phi.items():
                phi[i, layout.inputs.index(u)] = v
            mu[i] = law.mu
        return gamma, lam, phi, mu

    def matrix(self):
        """T of equation (5), rows (KCL, KVL, laws) and columns (e, x, f) as in :class:`Layout`."""
        import sympy

        A = self.incidence_matrix()
        gamma, lam, _, _ = self.law_matrices()
        n, b = self.layout.n_nodes, self.layout.n_branches
        return sympy.BlockMatrix([
            [sympy.zeros(n, n), sympy.zeros(n, b), A],
            [-A.T, sympy.eye(b), sympy.zeros(b, b)],
            [sympy.zeros(b, n), gamma, lam]]).as_explicit()

    def rhs(self):
        """The right-hand side (0, 0, Φu + μ) of equation (5)."""
        import sympy

        _, _, phi, mu = self.law_matrices()
        u = sympy.Matrix([self.network.symbols[name] for name in self.layout.inputs])
        zeros = sympy.zeros(self.layout.n_nodes + self.layout.n_branches, 1)
        source = phi * u + mu if u.shape[0] else mu
        return zeros.col_join(source)

    def torque_displacement(self, branch: str):
        """P_a(θ) of a torque branch: the value its law gives its displacement."""
        law = self.laws[branch]
        (own, gain), = law.gamma.items()
        return law.mu / gain * self.scales.get(branch, 1)  # in the original variables


def build_tableau(network, graph=None, source=None) -> Tableau:
    """The tableau of a directed network G*: as written, or as :func:`graph.augmented_network`
    made it from ``source`` (the undirected network) with the report ``graph``.

    :func:`torques.network_tableau` does both steps for a network of either form.
    """
    if not network.is_directed:
        raise ValueError(f"network `{network.name}` is undirected: direct and augment it "
                         "first (graph.augmented_network, or torques.network_tableau)")
    nodes = tuple(n.name for n in network.nodes if n.name != network.reference)
    branches = tuple(b.name for b in network.branches)
    layout = Layout(nodes, network.reference, branches, tuple(network.inputs))
    return Tableau(
        network=network, layout=layout,
        tail={b.name: b.tail for b in network.branches},
        head={b.name: b.head for b in network.branches},
        laws={b.name: b.law for b in network.branches},
        torque_branches=tuple(network.torque_branches), graph=graph, source=source)


# -- structural well-posedness --------------------------------------------------

def structural_problems(tableau: Tableau) -> list[Diagnostic]:
    """Reasons T is singular for every parameter value, each naming branches and nodes."""
    network = tableau.network
    problems = _floating_parts(tableau)
    if problems:
        return problems
    force_mentioned = {c for law in tableau.laws.values() for c in law.lam}
    displacement_mentioned = {c for law in tableau.laws.values() for c in law.gamma}
    free_force = [b for b in tableau.layout.branches if b not in force_mentioned]
    loop = _find_loop(tableau, free_force)
    if loop is not None:
        nodes, branches = loop
        what = _generators(network, branches, "displacement", "branches whose forces no law determines")
        problems.append(_ill_posed(network, branches[0], (
            f"the loop {' -> '.join(nodes)} ({', '.join(branches)}) is made only of {what}: "
            "the tension circulating in it is undetermined, and the lengths around it must sum "
            "to zero"), ("break the loop, or make one branch of it compliant (a spring)",)))
    fixed_free = [b for b in tableau.layout.branches if b not in displacement_mentioned]
    cut = _find_cutset(tableau, fixed_free)
    if cut is not None:
        side, branches = cut
        what = _generators(network, branches, "force", "branches whose displacements no law determines")
        problems.append(_ill_posed(network, branches[0], (
            f"the branches {', '.join(branches)} form a cutset made only of {what}: they "
            f"separate {', '.join(side)} from the reference, so the position of that part is "
            "undetermined and the forces on it must balance"),
            ("connect that part to the reference through a displacement generator or a spring",)))
    return problems


def _generators(network, branches, branch_type, otherwise) -> str:
    """'force generators' when every branch is of that type, else the general phrase."""
    types = {network.branch(b).type for b in branches}
    return f"{branch_type} generators" if types == {branch_type} else otherwise


def _ill_posed(network, branch, message, notes=()):
    return Diagnostic(network.branch(branch).loc, f"ill-posed: {message}", code="ill-posed",
                      notes=tuple(notes))


def _adjacency(tableau, branches) -> dict:
    """The undirected adjacency of ``branches``, with an entry for every node of the tableau."""
    return adjacency(((b, tableau.tail[b], tableau.head[b]) for b in branches),
                     (tableau.layout.reference,) + tableau.layout.nodes)


def _floating_parts(tableau) -> list[Diagnostic]:
    network = tableau.network
    adjacent = _adjacency(tableau, tableau.layout.branches)
    all_nodes = [tableau.layout.reference] + list(tableau.layout.nodes)
    problems = []
    for component in components(adjacent, all_nodes):
        if tableau.layout.reference in component:
            continue
        names = sorted(component, key=all_nodes.index)
        branches = sorted({b for n in component for _, b in adjacent[n]},
                          key=tableau.layout.branch_index)
        loc = network.node(names[0]).loc
        if len(names) == 1:
            what, whose = f"node `{names[0]}` is", "its"
        else:
            what, whose = "nodes " + ", ".join(f"`{n}`" for n in names) + " are", "their"
        via = f" ({whose} branches: {', '.join(branches)})" if branches else " (no branch reaches it)"
        hint = (f"if this part hangs from the reference frame, join it there with "
                f"`hinge: [[{tableau.layout.reference}, {names[0]}]]`")
        problems.append(Diagnostic(loc, f"ill-posed: {what} not connected to the reference "
                                   f"`{tableau.layout.reference}`{via}", code="ill-posed",
                                   notes=(hint,)))
    return problems


def _find_loop(tableau, branches):
    """A cycle among ``branches``: (node walk, branch list), or None.

    The first branch (in the order given) that closes a loop of the earlier ones,
    and the path of the forest they form back round it.
    """
    forest, kept = UnionFind(), []
    for b in branches:
        t, h = tableau.tail[b], tableau.head[b]
        if t == h:
            return [t, t], [b]
        if not forest.union(t, h):
            nodes, path = forest_path(_adjacency(tableau, kept), h, t)
            return [t] + nodes, [b] + path
        kept.append(b)
    return None


def _find_cutset(tableau, free_branches):
    """A set of branches from ``free_branches`` cutting a part off the reference, or None."""
    free = set(free_branches)
    kept = [b for b in tableau.layout.branches if b not in free]
    all_nodes = [tableau.layout.reference] + list(tableau.layout.nodes)
    for component in components(_adjacency(tableau, kept), all_nodes):
        if tableau.layout.reference in component:
            continue
        inside = set(component)
        cut = [b for b in tableau.layout.branches
               if (tableau.tail[b] in inside) != (tableau.head[b] in inside)]
        if cut:
            return sorted(component, key=all_nodes.index), cut
    return None
