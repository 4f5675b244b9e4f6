"""Generated networks in the route form: G and S do not depend on the tree.

Hypothesis draws small undirected networks (the reference ``o``, 1-3 mechanical
nodes ``m*``, 2-5 actuator nodes ``a*``, connected, with loops among the actuator
nodes) whose geometry is given only as tendon routes, ``geometry.routes``.  Every
case is well-posed and its routes determine every unknown *by construction*:

- Directable.  Each branch gets a direction first (away from the reference or the
  mechanical node where it touches one, at random between two actuator nodes) and
  each actuator node's incidence list is built from it: the branches entering the
  node on side 1, those leaving on side 2, the two sides swapped at random per node.
  The orientation s_n = +1 (not swapped) or −1 (swapped) then makes the incidence of
  every branch +1 at its head and −1 at its tail, opposite at its two ends, so every
  loop is consistent (the parity condition of section 3.2 holds for any tree), and the
  twigs hanging a group of actuator nodes from the reference or the mechanism all
  point outward, so the anchors agree whatever tree the tool picks.
- Well-posed.  With the reference and the mechanical nodes merged into one ground
  (the attachment generators join them), a random spanning tree T0 of that multigraph
  is drawn; displacement generators are only in T0 and muscles (force generators)
  only outside it.  So no loop is made of displacement generators alone and no
  cut set of force generators alone: a proper tree exists, and with symbolic
  stiffnesses the tableau is generically nonsingular.
- Routes determine everything.  The unknowns of the augmentation are the
  attachments e_n and the loop entries c_b, one per independent cycle of G° with
  an attachment generator o -> n added per mechanical node (H below).  A route from
  u to v closes such a cycle through o.  A cycle of H in a block that does not hold
  o is no combination of those, so reference branches are added until the candidate
  routes (every simple path from o or a mechanical node to a mechanical node, or from
  a mechanical node back to o) reach full rank; the routes are then a random independent subset of full rank (an exact
  rank test on the cycle vectors).

The configuration (1-2 variables) enters only through the route lengths, random
polynomials of degree <= 2 in θ with parameter coefficients.  The tests then check:
several random spanning trees of G°, each given as ``geometry.closing`` (the
complement of the tree), and the tool's own choice, give the same G and S; the
tool's derived attachments and loop entries agree with an independent solve of the
route equations; G and S agree, exactly at random rational points, with an
oracle that uses no tree at all (route tensions and virtual work); writing them in the old form (``geometry.attachments``/``loops``
for that tree) gives the same G and S; and a dropped or a repeated route is a
located ``missing-route``/``surplus-route`` error naming what is undetermined, or
the route, exit 1 from ``fingerlike check``.

Case counts scale with the Hypothesis profile (``conftest.py``), as in test_fuzz.
"""

from __future__ import annotations

import dataclasses
import itertools
import subprocess
import sys
from fractions import Fraction

import pytest
import sympy
import yaml
from hypothesis import Phase, assume, event, given, note, settings
from hypothesis import strategies as st

from fingerlike_cli.check import check_file
from fingerlike_cli.errors import IllPosedError, NetworkError, SourceLocation
from fingerlike_cli.solver.graph import augmented_network
from fingerlike_cli.network.model import load_network
from fingerlike_cli.solver.torques import actuator_torques

REFERENCE = "o"


def cases(share: float) -> settings:
    """``share`` times the profile's budget of examples (100 by default, 500 long), as in
    test_fuzz; no explain phase (it reruns a failing solve a hundred times)."""
    return settings(max_examples=max(1, round(share * settings.default.max_examples)),
                    phases=[p for p in Phase if p is not Phase.explain])


# -- linear algebra over Q -------------------------------------------------------------

def _reduce(basis: dict, vector: dict) -> dict:
    """``vector`` (column -> Fraction) reduced by an echelon ``basis`` (pivot -> row)."""
    vector = {c: v for c, v in vector.items() if v}
    for pivot in sorted(basis):
        factor = vector.get(pivot)
        if factor:
            for c, v in basis[pivot].items():
                vector[c] = vector.get(c, 0) - factor * v
                if not vector[c]:
                    del vector[c]
    return vector


def _insert(basis: dict, vector: dict) -> bool:
    """Add ``vector`` to the echelon ``basis`` when independent of it; whether it was."""
    vector = _reduce(basis, vector)
    if not vector:
        return False
    pivot = min(vector)
    scale = vector[pivot]
    row = {c: v / scale for c, v in vector.items()}
    for other in basis.values():  # keep the basis reduced
        factor = other.get(pivot)
        if factor:
            for c, v in row.items():
                other[c] = other.get(c, 0) - factor * v
                if not other[c]:
                    del other[c]
    basis[pivot] = row
    return True


# -- the generated network ---------------------------------------------------------------

@dataclasses.dataclass
class Case:
    """A generated network: its graph, laws, routes, and the YAML tree it is written as."""

    mechanical: list
    actuators: list
    branches: dict  # name -> (tail, head): the direction chosen first
    types: dict  # name -> "force" | "spring" | "displacement"
    routes: dict  # name -> (origin, [branch names], length as text)
    tree: dict  # the YAML tree without `geometry`
    configuration: list
    trees: list = dataclasses.field(default_factory=list)  # spanning trees of G° to try

    @property
    def nodes(self):
        return [REFERENCE] + self.mechanical + self.actuators

    def ground(self, node) -> bool:
        return node == REFERENCE or node in self.mechanical

    def dimension(self) -> int:
        """Unknowns of the augmentation: the cycle rank of G° plus one per attachment."""
        return len(self.branches) - len(self.nodes) + 1 + len(self.mechanical)

    def document(self, routes=None, closing=None, attachments=None, loops=None) -> dict:
        tree = dict(self.tree)
        geometry = {}
        if routes is None and attachments is None:
            routes = self.routes
        if routes is not None:
            geometry["routes"] = {name: ({"path": path, "length": length} if origin == REFERENCE
                                         else {"from": origin, "path": path, "length": length})
                                  for name, (origin, path, length) in routes.items()}
        if closing is not None:
            geometry["closing"] = list(closing)
        if attachments is not None:
            geometry["attachments"] = dict(attachments)
            if loops:
                geometry["loops"] = dict(loops)
        tree["geometry"] = geometry
        return tree

    def write(self, tmp_path, name="net.yaml", **geometry):
        path = tmp_path / name
        path.write_text(yaml.safe_dump(self.document(**geometry), sort_keys=False))
        return path


def route_vector(case, origin, path) -> dict:
    """The cycle of H a route closes: its branches (±1 along/against), then o -> origin and
    back from its insertion to o along the attachment generators (columns ``@n``)."""
    vector, here = {}, origin
    for b in path:
        tail, head = case.branches[b]
        vector[b] = Fraction(1 if here == tail else -1)
        here = head if here == tail else tail
    if origin != REFERENCE:
        vector["@" + origin] = Fraction(1)
    if here != REFERENCE:
        vector["@" + here] = Fraction(-1)
    return vector


def simple_paths(case, adjacency) -> list:
    """Every simple path (origin, [branches]) through G° (nodes visited once) from o or a
    mechanical node to a mechanical node or, from a mechanical node, back to o; a path
    may pass through o or the mechanism on its way."""
    found = []

    def extend(origin, here, visited, taken):
        for other, b in adjacency[here]:
            if other in visited:
                continue
            if case.ground(other):
                found.append((origin, taken + [b]))
            extend(origin, other, visited | {other}, taken + [b])

    for origin in [REFERENCE] + case.mechanical:
        extend(origin, origin, {origin}, [])
    return found


def adjacency_of(case) -> dict:
    adjacency = {n: [] for n in case.nodes}
    for b, (u, v) in case.branches.items():
        adjacency[u].append((v, b))
        adjacency[v].append((u, b))
    for n in adjacency:
        adjacency[n].sort()
    return adjacency


def spanning_tree(nodes, edges) -> list:
    """Kruskal on ``edges`` [(name, u, v)] in the order given: the tree's branch names."""
    parent = {n: n for n in nodes}

    def find(n):
        while parent[n] != n:
            parent[n] = parent[parent[n]]
            n = parent[n]
        return n

    tree = []
    for name, u, v in edges:
        ru, rv = find(u), find(v)
        if ru != rv:
            parent[ru] = rv
            tree.append(name)
    return tree


COEFFICIENTS = ("R1", "R2", "R3", "R4")  # shared by the routes' lengths
STIFFNESSES = ("K1", "K2", "K3")  # shared by the springs
REST_LENGTHS = ("L1", "L2")
# (the solver's exact field has one generator per parameter: a few, shared, keep a case
# at a fraction of a second; one parameter per coefficient made some cases take minutes)


def polynomial(draw, theta) -> str:
    """A random polynomial in θ of degree <= 2 with parameter coefficients (text)."""
    monomials = [sympy.Integer(1)] + list(theta) + \
        [a * b for a, b in itertools.combinations_with_replacement(theta, 2)]
    chosen = draw(st.lists(st.sampled_from(range(len(monomials))), min_size=1, max_size=3,
                           unique=True))
    terms = []
    for index in sorted(chosen):
        coefficient = sympy.Symbol(draw(st.sampled_from(COEFFICIENTS)))
        scale = draw(st.sampled_from([1, 1, -1, 2, sympy.Rational(1, 2)]))
        terms.append(scale * coefficient * monomials[index])
    if draw(st.booleans()):
        terms.append(draw(st.integers(-3, 3)) * theta[0])  # a plain number's coefficient
    return str(sympy.Add(*terms))


@st.composite
def networks(draw, min_actuators=2, max_actuators=5, max_mechanical=3) -> Case:
    n_mech = draw(st.integers(1, max_mechanical))
    n_act = draw(st.integers(min_actuators, max_actuators))
    mechanical = [f"m{i}" for i in range(1, n_mech + 1)]
    actuators = [f"a{i}" for i in range(1, n_act + 1)]
    case = Case(mechanical, actuators, {}, {}, {}, {}, [])
    pairs = []  # undirected pairs, no parallel branches

    def add(u, v):
        """A branch between u and v, directed away from the ground (o or a mechanical
        node) where it touches it, else at random."""
        if u == v or {u, v} in pairs:
            return False
        pairs.append({u, v})
        if case.ground(v):
            u, v = v, u
        elif not case.ground(u) and draw(st.booleans()):
            u, v = v, u
        case.branches[f"b{len(pairs)}"] = (u, v)
        return True

    for i in range(1, n_act):  # a random tree of the actuator nodes
        add(actuators[i], actuators[draw(st.integers(0, i - 1))])
    spare = [p for p in itertools.combinations(actuators, 2) if set(p) not in pairs]
    if spare:  # loops among the actuator nodes: at least one where there is room
        extra = draw(st.lists(st.sampled_from(spare), min_size=1, max_size=min(3, len(spare)),
                              unique=True))
        for u, v in extra:
            add(u, v)
    add(REFERENCE, draw(st.sampled_from(actuators)))
    for m in mechanical:
        add(m, draw(st.sampled_from(actuators)))
    for _ in range(draw(st.integers(0, 3))):  # more muscles' origins and insertions
        add(draw(st.sampled_from([REFERENCE] + mechanical)), draw(st.sampled_from(actuators)))
    # routes must be able to reach every cycle of H: add reference branches until they can
    while True:
        adjacency = adjacency_of(case)
        basis = {}
        for origin, path in simple_paths(case, adjacency):
            _insert(basis, route_vector(case, origin, path))
        if len(basis) == case.dimension():
            break
        free = [a for a in actuators if {REFERENCE, a} not in pairs]
        add(REFERENCE, draw(st.sampled_from(free)))
    candidates = simple_paths(case, adjacency)

    # types: a proper tree T0 of the grounded multigraph holds the displacement generators
    names = list(case.branches)
    grounded = [(b, *("G" if case.ground(n) else n for n in case.branches[b])) for b in names]
    order = draw(st.permutations(grounded))
    t0 = set(spanning_tree(["G"] + actuators, order))
    others = [b for b in names if b not in t0]
    forces = set(draw(st.lists(st.sampled_from(others), min_size=1, unique=True)))
    displacements = {b for b in t0 if draw(st.integers(0, 2)) == 0}
    case.types = {b: "force" if b in forces else "displacement" if b in displacements
                  else "spring" for b in names}

    n_theta = draw(st.integers(1, 2))
    configuration = ["theta", "phi"][:n_theta]
    theta = [sympy.Symbol(t) for t in configuration]
    inputs, yaml_branches = [], {}
    for b in names:
        tail, head = case.branches[b]
        between = [tail, head] if draw(st.booleans()) else [head, tail]
        kind = case.types[b]
        if kind == "force":
            u = f"F{len(inputs) + 1}"
            inputs.append(u)
            value = draw(st.sampled_from([u, u, f"2*{u}", f"-{u}"]))
            spec = {"type": "force", "value": value, "between": between, "cable": True}
        elif kind == "spring":
            spec = {"type": "spring", "stiffness": draw(st.sampled_from(STIFFNESSES)),
                    "between": between}
            if draw(st.booleans()):
                spec["rest_length"] = draw(st.sampled_from(REST_LENGTHS))
        else:
            spec = {"type": "displacement", "value": draw(st.integers(0, 3)), "between": between}
        yaml_branches[b] = spec

    nodes = {REFERENCE: "reference"}
    for m in mechanical:
        nodes[m] = "mechanical"
    for a in actuators:
        entering = [b for b, (t, h) in case.branches.items() if h == a]
        leaving = [b for b, (t, h) in case.branches.items() if t == a]
        sides = [entering, leaving]
        if draw(st.booleans()):
            sides.reverse()
        nodes[a] = {"actuator": [draw(st.permutations(s)) for s in sides]}

    # routes: one at a time, at random among the candidates independent of those taken
    basis, routes = {}, {}
    while len(basis) < case.dimension():
        independent = [c for c in candidates if _reduce(basis, route_vector(case, *c))]
        origin, path = draw(st.sampled_from(independent))
        _insert(basis, route_vector(case, origin, path))
        routes[f"r{len(routes) + 1}"] = (origin, path, polynomial(draw, theta))
    case.routes = routes
    case.configuration = configuration

    case.tree = {
        "fingerlike": 1, "name": "generated", "configuration": configuration,
        "inputs": inputs,
        "parameters": {p: None for p in COEFFICIENTS + STIFFNESSES + REST_LENGTHS},
        "nodes": nodes,
        "branches": yaml_branches,
    }
    # spanning trees of G° to give as `geometry.closing` (their complements)
    for _ in range(draw(st.integers(2, 3))):
        order = draw(st.permutations([(b, *case.branches[b]) for b in names]))
        case.trees.append(spanning_tree(case.nodes, order))
    return case


# -- solving and comparing ---------------------------------------------------------------

COUNTS = {"tried": 0, "solved": 0, "trees": 0}


def solved(network):
    """G and S of ``network``, or None (counted) when the tool finds it ill-posed."""
    try:
        return actuator_torques(network)
    except IllPosedError as exc:  # generic stiffnesses: not expected, but not this test's point
        event("ill-posed")
        note(f"ill-posed: {exc}")
        return None


def same_matrix(a, b) -> bool:
    return a.shape == b.shape and all(sympy.cancel(x - y) == 0 for x, y in zip(a, b))


def with_closing(network, case, tree):
    """``network`` with the complement of ``tree`` as its closing branches."""
    loc = SourceLocation(network.path, 1, 1)
    return dataclasses.replace(network, closing={b: loc for b in case.branches if b not in tree})


def assert_directions_kept(directed, case):
    """The tool keeps the directions the incidence lists were built from."""
    for b, (tail, head) in case.branches.items():
        branch = directed.branch(b)
        if branch.tail.startswith("close_"):  # a closing branch starts at its generator
            tail_of = next(x.tail for x in directed.branches if x.name == branch.tail)
            assert (tail_of, branch.head) == (tail, head), b
        else:
            assert (branch.tail, branch.head) == (tail, head), b


def route_equations(case, tree, symbols, routes=None):
    """The route equations for ``tree`` in the memo's unknowns, derived from potentials:
    a route's length is the sum of its branches' x, each along the way it walks them, and
    x_b = p_head − p_tail − c_b (c_b only for a closing branch, in series with it), with
    p_o = 0 and p_n = e_n at a mechanical node.  Returns (equations, unknown symbols)."""
    routes = case.routes if routes is None else routes
    e = {m: sympy.Symbol(f"e_{m}") for m in case.mechanical}
    c = {b: sympy.Symbol(f"c_{b}") for b in case.branches if b not in tree}
    p = {REFERENCE: sympy.Integer(0), **e, **{a: sympy.Symbol(f"p_{a}") for a in case.actuators}}
    equations = []
    for name, (origin, path, length) in routes.items():
        total, here = sympy.Integer(0), origin
        for b in path:
            tail, head = case.branches[b]
            x = p[head] - p[tail] - c.get(b, 0)
            total += x if here == tail else -x
            here = head if here == tail else tail
        equations.append(sympy.expand(total) - sympy.sympify(length, locals=symbols))
    return equations, list(e.values()) + list(c.values())


def derived_lengths(case, tree, symbols):
    """(attachments, loop entries) the routes give for ``tree``, solved independently."""
    equations, unknowns = route_equations(case, tree, symbols)
    solution = sympy.solve(equations, unknowns, dict=True)
    assert len(solution) == 1 and set(solution[0]) == set(unknowns)
    value = {str(k): sympy.expand(v) for k, v in solution[0].items()}
    attachments = {m: value[f"e_{m}"] for m in case.mechanical}
    loops = {b: value[f"c_{b}"] for b in case.branches if b not in tree}
    return attachments, loops


def route_lengths(case, symbols):
    """The routes' lengths in the network's own symbols (which carry its assumptions)."""
    return {name: sympy.sympify(length, locals=symbols)
            for name, (_, _, length) in case.routes.items()}


def virtual_work_torques(case, symbols, point):
    """G and S at ``point`` (symbol -> Rational), solved without trees, augmentation or
    tableau: an independent oracle, exact in rationals.

    Unknowns: every branch's x, and one tension λ_R per route.  The routes' constraints
    Σ_R ±x_b = ℓ_R(θ) hold; the branch forces are what the route tensions make,
    f = Σ_R λ_R·R (the routes span the forces that balance at every actuator node, the
    rank test having made them a basis); each branch obeys its law in the direction
    chosen first.  By virtual work (Tellegen), the torque is τ = −Σ_R λ_R ∂ℓ_R/∂θ.
    τ is affine in the inputs u: S solves with u = 0, G's column j with the part of the
    right-hand side that u_j multiplies.
    """
    from sympy.polys.matrices import DomainMatrix

    names, routes = list(case.branches), list(case.routes)
    inputs = [symbols[u] for u in case.tree["inputs"]]
    theta = [symbols[t] for t in case.configuration]
    vectors = {r: route_vector(case, *case.routes[r][:2]) for r in routes}
    lengths = route_lengths(case, symbols)
    x = {b: i for i, b in enumerate(names)}
    lam = {r: len(names) + i for i, r in enumerate(routes)}
    size = len(names) + len(routes)
    rows, rhs = [], []  # rhs: an affine expression in the inputs, at the point

    def number(text):
        return sympy.sympify(text, locals=symbols).xreplace(point)

    for b in names:
        spec, row = case.tree["branches"][b], [0] * size
        if spec["type"] == "displacement":
            row[x[b]] = 1
            rows.append(row)
            rhs.append(number(spec["value"]))
            continue
        for r in routes:  # f_b = Σ_R λ_R R[b]
            row[lam[r]] = int(vectors[r].get(b, 0))
        if spec["type"] == "force":
            rhs.append(number(spec["value"]))
        else:  # f − k·x = −k·rest
            k = number(spec["stiffness"])
            row[x[b]] = -k
            rhs.append(-k * number(spec.get("rest_length", 0)))
        rows.append(row)
    for r in routes:
        row = [0] * size
        for b, v in vectors[r].items():
            if b in x:
                row[x[b]] = int(v)
        rows.append(row)
        rhs.append(lengths[r].xreplace(point))
    columns = [[sympy.sympify(e).xreplace({u: 0 for u in inputs}) for e in rhs]] + \
        [[sympy.diff(e, u) for e in rhs] for u in inputs]
    A = DomainMatrix.from_Matrix(sympy.Matrix(rows)).convert_to(sympy.QQ)
    B = DomainMatrix.from_Matrix(sympy.Matrix(columns).T).convert_to(sympy.QQ)
    X = A.lu_solve(B).to_Matrix()
    slopes = [[sympy.diff(lengths[r], t).xreplace(point) for r in routes] for t in theta]

    def torque(column):
        return [-sum(X[lam[r], column] * slope[i] for i, r in enumerate(routes))
                for slope in slopes]

    S = sympy.Matrix(torque(0))
    G = sympy.Matrix([torque(j + 1) for j in range(len(inputs))]).T \
        if inputs else sympy.zeros(len(theta), 0)
    return G.reshape(len(theta), len(inputs)), S


@st.composite
def points(draw, symbols):
    """Random exact values: stiffnesses positive, every other symbol a small rational."""
    values = {}
    for name, symbol in sorted(symbols.items()):
        if name in STIFFNESSES:
            values[symbol] = sympy.Rational(draw(st.integers(1, 9)), draw(st.integers(1, 5)))
        else:
            values[symbol] = sympy.Rational(draw(st.integers(-9, 9)), draw(st.integers(1, 5)))
    return values


# -- the tests ----------------------------------------------------------------------------

def test_every_choice_of_closing_branches_gives_the_same_G_and_S(tmp_path):
    """The generated cases, then a check that they were not vacuous: in one test, so that
    the counts are this run's whatever worker (pytest-xdist) runs it."""
    COUNTS.update(tried=0, solved=0, trees=0)
    closing_choices_agree(tmp_path)
    assert COUNTS["tried"], COUNTS
    assert COUNTS["solved"] >= 0.95 * COUNTS["tried"], COUNTS
    assert COUNTS["trees"] >= 2 * COUNTS["solved"], COUNTS


@cases(0.4)
@given(case=networks(), data=st.data())
def closing_choices_agree(tmp_path, case, data):
    note(yaml.safe_dump(case.document(), sort_keys=False))
    first_tree = case.trees[0]
    path = case.write(tmp_path, closing=[b for b in case.branches if b not in first_tree])
    network = load_network(str(path))
    # the two random points first: a draw that overruns Hypothesis's buffer discards the
    # example, which must not have been counted yet (the counts below were then short)
    drawn = [data.draw(points({n: s for n, s in network.symbols.items()
                               if n not in case.tree["inputs"]})) for _ in range(2)]
    COUNTS["tried"] += 1
    assert set(network.closing) == set(case.branches) - set(first_tree)
    reference = solved(network)
    assume(reference is not None)
    COUNTS["solved"] += 1
    directed, report = augmented_network(network)
    assert set(report.twigs) == set(first_tree)
    assert_directions_kept(directed, case)
    for point in drawn:  # against the oracle, exactly, at two random points
        G, S = virtual_work_torques(case, network.symbols, point)
        assert reference.G.xreplace(point) == G, (point, reference.G, G)
        assert reference.S.xreplace(point) == S, (point, reference.S, S)
    event(f"{len(case.branches) - len(case.nodes) + 1} loops, {len(case.mechanical)} "
          f"mechanical, {len(case.routes)} routes")
    plain = load_network(str(case.write(tmp_path, "plain.yaml")))  # the tool's own tree
    variants = [plain] + [with_closing(network, case, tree) for tree in case.trees[1:]]
    for variant, tree in zip(variants, [None] + case.trees[1:]):
        if tree is not None:
            assert set(augmented_network(variant)[1].twigs) == set(tree)
        other = solved(variant)
        assert other is not None, "ill-posed for one tree but not for another"
        COUNTS["trees"] += 1
        assert same_matrix(other.G, reference.G), (tree, other.G, reference.G)
        assert same_matrix(other.S, reference.S), (tree, other.S, reference.S)


@cases(0.3)
@given(case=networks())
def test_the_old_form_with_the_derived_lengths_gives_the_same_G_and_S(tmp_path, case):
    note(yaml.safe_dump(case.document(), sort_keys=False))
    tree = case.trees[0]
    closing = [b for b in case.branches if b not in tree]
    network = load_network(str(case.write(tmp_path, closing=closing)))
    routed = solved(network)
    assume(routed is not None)
    directed, report = augmented_network(network)
    # the tool's lengths: its report's routes, its generators' values, and an independent solve
    attachments, loops = derived_lengths(case, tree, network.symbols)
    lengths = route_lengths(case, network.symbols)
    sources = {(s.kind, s.name): s for s in report.lengths}
    assert set(sources) == {("attachment", m) for m in case.mechanical} | \
        {("loop", b) for b in closing}
    tool = {}
    for (kind, name), source in sources.items():
        combination = sympy.Add(*(sympy.Rational(c.numerator, c.denominator) * lengths[r]
                                  for c, r in source.routes))
        generator = directed.branch(f"attach_{name}" if kind == "attachment" else f"close_{name}")
        mine = attachments[name] if kind == "attachment" else loops[name]
        assert sympy.expand(combination - mine) == 0, (kind, name, combination, mine)
        assert sympy.expand(generator.law.mu - mine) == 0, (kind, name, generator.law.mu, mine)
        tool[kind, name] = generator.law.mu
    old = case.write(tmp_path, "old.yaml", attachments={m: str(tool["attachment", m])
                                                        for m in case.mechanical},
                     loops={b: str(tool["loop", b]) for b in closing})
    old_network = load_network(str(old))
    assert not old_network.routes and set(old_network.loops) == set(closing)
    written = solved(old_network)
    assert written is not None
    assert set(augmented_network(old_network)[1].twigs) == set(tree)
    assert same_matrix(written.G, routed.G), (written.G, routed.G)
    assert same_matrix(written.S, routed.S), (written.S, routed.S)


def undetermined(case, tree, routes) -> list:
    """The unknowns ("attachment", n) / ("loop", b) that ``routes`` leave undetermined."""
    equations, unknowns = route_equations(case, tree, {}, routes)
    column = {u: i for i, u in enumerate(unknowns)}
    basis = {}
    for eq in equations:
        _insert(basis, {column[u]: Fraction(int(eq.coeff(u))) for u in unknowns if eq.coeff(u)})
    found = []
    for u in unknowns:
        if _reduce(basis, {column[u]: Fraction(1)}):
            kind, name = ("attachment", str(u)[2:]) if str(u).startswith("e_") else \
                ("loop", str(u)[2:])
            found.append((kind, name))
    return found


def describe(kind, name) -> str:
    return f"the attachment of `{name}`" if kind == "attachment" else \
        f"the loop closed by `{name}`"


def key_line(path, key) -> int:
    """The 1-based line where ``key:`` is written in the dumped file."""
    lines = path.read_text().splitlines()
    return next(i for i, line in enumerate(lines, start=1) if line.strip().startswith(f"{key}:"))


def bad_route_files(tmp_path, case, draw):
    """(missing file, its undetermined unknowns, surplus file, the surplus route, what its
    equation follows from, whether its length agrees) for one generated case."""
    tree = case.trees[0]
    closing = [b for b in case.branches if b not in tree]
    missing = lost = None
    if len(case.routes) > 1:  # (no route at all is another error: `routes` names none)
        dropped = draw(st.sampled_from(sorted(case.routes)))
        fewer = {k: v for k, v in case.routes.items() if k != dropped}
        missing = case.write(tmp_path, "missing.yaml", routes=fewer, closing=closing)
        lost = undetermined(case, tree, fewer)
        assert lost  # one route fewer than the unknowns
    # a surplus route: any candidate path; its length the others' combination, or not
    origin, path = draw(st.sampled_from(simple_paths(case, adjacency_of(case))))
    vector = route_vector(case, origin, path)
    columns = sorted({c for name in case.routes for c in route_vector(
        case, case.routes[name][0], case.routes[name][1])} | set(vector))
    names = sorted(case.routes)
    A = sympy.Matrix([[route_vector(case, *case.routes[n][:2]).get(c, 0) for n in names]
                      for c in columns])
    coefficients, params = A.gauss_jordan_solve(sympy.Matrix([vector.get(c, 0) for c in columns]))
    assert not params
    lengths = route_lengths(case, {})
    agrees = draw(st.booleans())
    implied = sympy.Add(*(k * lengths[n] for k, n in zip(coefficients, names)))
    length = implied if agrees else implied + sympy.Symbol("theta")
    extra = dict(case.routes)
    extra["extra"] = (origin, path, str(length))
    surplus = case.write(tmp_path, "surplus.yaml", routes=extra, closing=closing)
    follows = {n for k, n in zip(coefficients, names) if k}
    return missing, lost, surplus, follows, agrees


def assert_missing_reported(diagnostics, path, lost):
    assert len(diagnostics) == 1, [d.format() for d in diagnostics]
    d = diagnostics[0]
    assert d.code == "missing-route" and d.severity == "error"
    assert d.location.path == str(path) and d.location.line == key_line(path, "geometry") + 1
    for kind, name in lost[:6]:
        assert describe(kind, name) in d.message, (describe(kind, name), d.message)
    if len(lost) > 6:
        assert f"and {len(lost) - 6} more" in d.message
    return d


def assert_surplus_reported(diagnostics, path, follows, agrees):
    assert len(diagnostics) == 1, [d.format() for d in diagnostics]
    d = diagnostics[0]
    assert d.code == "surplus-route" and d.severity == "error"
    assert d.location.path == str(path) and d.location.line == key_line(path, "extra")
    assert d.message.startswith("route `extra` is surplus")
    for name in follows:
        assert f"`{name}`" in d.message
    assert ("agrees with theirs" in d.message) == agrees, d.message
    assert ("differs" in d.message) == (not agrees), d.message
    return d


@cases(0.3)
@given(case=networks(), data=st.data())
def test_a_missing_or_surplus_route_is_a_located_error(tmp_path, case, data):
    note(yaml.safe_dump(case.document(), sort_keys=False))
    missing, lost, surplus, follows, agrees = bad_route_files(tmp_path, case, data.draw)
    note(f"undetermined: {lost}; surplus follows from {follows}")
    checks = [(surplus, lambda ds: assert_surplus_reported(ds, surplus, follows, agrees))]
    if missing is not None:
        checks.append((missing, lambda ds: assert_missing_reported(ds, missing, lost)))
    event("missing and surplus" if missing is not None else "surplus only (one route)")
    for path, check in checks:
        with pytest.raises(NetworkError) as caught:
            actuator_torques(load_network(str(path)))
        check(caught.value.diagnostics)
        report = check_file(str(path))
        assert not report.internal_error
        check(report.errors)


@settings(max_examples=3, phases=[p for p in Phase if p is not Phase.explain])
@given(case=networks(min_actuators=3, max_actuators=4, max_mechanical=2), data=st.data())
def test_the_cli_check_exits_1_naming_the_route_or_the_unknown(tmp_path, case, data):
    missing, lost, surplus, follows, agrees = bad_route_files(tmp_path, case, data.draw)
    run = subprocess.run([sys.executable, "-m", "fingerlike_cli.cli", "check", str(missing),
                          str(surplus)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 1, run.stdout + run.stderr
    assert "Traceback" not in run.stdout + run.stderr
    out = run.stdout + run.stderr
    line = key_line(missing, "geometry") + 1
    assert f"{missing}:{line}:" in out and "the routes do not determine" in out, out
    for kind, name in lost[:6]:
        assert describe(kind, name) in out
    assert f"{surplus}:{key_line(surplus, 'extra')}:" in out, out
    assert "route `extra` is surplus" in out

