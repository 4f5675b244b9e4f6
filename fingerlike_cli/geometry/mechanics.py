"""The rigid-body model of the mechanism: a planar serial chain, M(θ), C(θ, θ̇), N(θ).

Corollary 1 of the memo: M(θ)θ̈ + C(θ, θ̇)θ̇ + (D_θV)ᵀ(θ) = G(θ)u + S(θ).  The
actuator network gives the right-hand side; this module gives the left, derived
symbolically by Lagrange's equations (section 2.1) from the `mechanism:` section
(its data, :class:`mechanism.Mechanism`, lives with the model).

Conventions.  The chain moves in the x-y plane of the base frame; a positive
joint variable turns its link counterclockwise (about +z).  With
``angles: relative`` link i's absolute angle is α_i = base_angle + q_1 + … + q_i
(the hinge angles, as φ in the memo); with ``angles: absolute`` it is α_i = q_i
(the segment angles θ).  Link i runs from its joint at p_i to p_{i+1} =
p_i + length_i·(cos α_i, sin α_i); its centre of mass lies at distance ``com``
from its joint along the link; ``inertia`` is about the centre of mass.
Gravity is a vector (g_x, g_y) in m/s² in the base frame.
"""

from __future__ import annotations

from dataclasses import dataclass

from .mechanism import Mechanism
from ..core.numeric import compile_columns


@dataclass(frozen=True)
class Dynamics:
    """M(q)q̈ + C(q, q̇)q̇ + N(q) = τ, the left-hand side of Corollary 1, as SymPy matrices.

    ``coordinates`` is q (base to tip), ``velocities`` the symbols of q̇ (Dummies named
    ``<joint>_dot``, so that no name of the file can be mistaken for one);
    ``M`` is n×n symmetric, ``C`` n×n from the Christoffel symbols of the first kind (so
    Ṁ − 2C is skew-symmetric), ``N`` = (∂V/∂q)ᵀ an n×1 column, ``potential`` is V(q).
    """

    coordinates: tuple
    velocities: tuple
    M: object  # sympy.ImmutableMatrix, n×n
    C: object  # sympy.ImmutableMatrix, n×n
    N: object  # sympy.ImmutableMatrix, n×1
    potential: object  # V(q), a SymPy expression

    @property
    def parameters(self) -> frozenset:
        """The free symbols of M, C, N and V other than q and q̇: the values a numeric model needs."""
        free = set().union(*(e.free_symbols for e in (self.M, self.C, self.N, self.potential)))
        return frozenset(free - set(self.coordinates) - set(self.velocities))


def derive_dynamics(mechanism: Mechanism, symbols: dict) -> Dynamics:
    """M, C, N of the chain by Lagrange's equations (section 2.1), q ordered base to tip.

    ``symbols`` maps each ``Link.joint`` to its (real) SymPy Symbol.  With T = ½ q̇ᵀ M q̇
    and V = −Σ m_i g·p_ci, the equations d/dt ∂L/∂q̇ − ∂L/∂q = τ take the form of
    Corollary 1: M q̈ + C q̇ + N = τ.  M is built in closed form rather than by
    simplifying |ṗ_ci|²: in the link angles α, T = ½ α̇ᵀ H α̇ with
    H_ij = cos(α_i − α_j) Σ_{k ≥ max(i,j)} m_k r_ik r_jk + δ_ij I_i, where r_ik is how
    far along link i the path from the base to link k's centre of mass runs (length_i for
    k > i, com_i for k = i); the angles are linear in q, α = β + A q, so M = Aᵀ H A.
    C comes from the Christoffel symbols of M, N = (∂V/∂q)ᵀ; every entry is expanded
    (cos(q_2), cos(q_2 + q_3), … terms), which takes milliseconds for a 3-link chain.
    """
    import sympy

    q = _coordinates(mechanism, symbols)
    # Dummies: no file name (a parameter or a joint called `phi1_dot`) can be taken for q̇
    velocities = tuple(sympy.Dummy(f"{link.joint}_dot", real=True) for link in mechanism.links)
    _, _, centres = _chain_points(mechanism, q)
    links = mechanism.links
    M = mass_matrix(mechanism, symbols).applyfunc(sympy.expand)
    g = sympy.Matrix(mechanism.gravity)
    V = sympy.expand(-sum((link.mass * g.dot(sympy.Matrix(p)) for link, p in zip(links, centres)),
                          sympy.S.Zero))
    N = sympy.Matrix([V.diff(qi) for qi in q])
    return Dynamics(q, velocities, sympy.ImmutableMatrix(M),
                    sympy.ImmutableMatrix(_christoffel_matrix(M, q, velocities)),
                    sympy.ImmutableMatrix(N.applyfunc(sympy.expand)), V)


def mass_matrix(mechanism: Mechanism, symbols: dict):
    """M(q) = Aᵀ H A in the closed form of :func:`derive_dynamics`, not expanded: cheap to
    evaluate at one configuration (``check`` asks whether M(0) is singular), where the
    expanded M, C and N of a 12-link chain take a minute."""
    import sympy

    q = _coordinates(mechanism, symbols)
    alpha, _, _ = _chain_points(mechanism, q)
    links = mechanism.links
    n = len(links)

    def reach(i, k):  # r_ik
        return links[i].length if k > i else links[i].com

    H = sympy.Matrix(n, n, lambda i, j: sympy.cos(alpha[i] - alpha[j])
                     * sum(links[k].mass * reach(i, k) * reach(j, k) for k in range(max(i, j), n))
                     + (links[i].inertia if i == j else 0))
    A = sympy.Matrix(alpha).jacobian(q)
    return A.T * H * A


def _christoffel_matrix(M, q, qd):
    """C_kj = Σ_i Γ_ijk q̇_i, Γ_ijk = ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k): Ṁ − 2C skew."""
    import sympy

    dM = [M.diff(qi) for qi in q]
    n = len(q)
    return sympy.Matrix(n, n, lambda k, j: sympy.expand(sum(
        (dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * qd[i] for i in range(n)) / 2))


def _coordinates(mechanism: Mechanism, symbols: dict) -> tuple:
    """q: the symbols of the links' joints, base to tip; the chain is checked on the way."""
    if mechanism.angles not in ("relative", "absolute"):
        raise ValueError(f"angles must be 'relative' or 'absolute', not {mechanism.angles!r}")
    joints = [link.joint for link in mechanism.links]
    if not joints:
        raise ValueError("the mechanism has no links")
    repeated = sorted({j for j in joints if joints.count(j) > 1})
    if repeated:
        raise ValueError(f"joint variable(s) used by more than one link: {', '.join(repeated)}")
    missing = [j for j in joints if j not in symbols]
    if missing:
        raise ValueError(f"no symbol given for joint variable(s): {', '.join(missing)}")
    return tuple(symbols[j] for j in joints)


def _chain_points(mechanism: Mechanism, q) -> tuple:
    """(α_1..α_n, joints p_1..p_{n+1}, centres of mass p_c1..p_cn) as SymPy expressions.

    The conventions of the module docstring: α_i = base_angle + q_1 + … + q_i (relative)
    or α_i = q_i (absolute); p_1 = 0, p_{i+1} = p_i + length_i·(cos α_i, sin α_i),
    p_ci = p_i + com_i·(cos α_i, sin α_i).
    """
    import sympy

    alpha, joints, centres = [], [(sympy.S.Zero, sympy.S.Zero)], []
    angle = mechanism.base_angle
    for link, qi in zip(mechanism.links, q):
        angle = angle + qi if mechanism.angles == "relative" else qi
        alpha.append(angle)
        x, y = joints[-1]
        c, s = sympy.cos(angle), sympy.sin(angle)
        centres.append((x + link.com * c, y + link.com * s))
        joints.append((x + link.length * c, y + link.length * s))
    return alpha, joints, centres


def _bind(exprs, values: dict, variables) -> list:
    """``exprs`` with ``values`` substituted; every free symbol not in ``variables`` needs a value.

    Keys of ``values`` are SymPy Symbols or their names; values are real numbers.
    """
    import sympy

    exprs = [sympy.sympify(e) for e in exprs]
    variables = set(variables)
    free = set().union(*(e.free_symbols for e in exprs)) - variables
    by_name = {(k if isinstance(k, str) else k.name): k for k in values}
    substitution, missing = {}, []
    for s in sorted(free, key=lambda s: s.name):
        key = s if s in values else by_name.get(s.name)
        if key is None:
            missing.append(s.name)
            continue
        value = sympy.sympify(values[key])
        if value.free_symbols or value.is_real is False:
            raise ValueError(f"the value of `{s.name}` must be a real number, not {values[key]!r}")
        substitution[s] = value
    if missing:
        raise ValueError(f"no value given for symbol(s): {', '.join(missing)}")
    return [e.xreplace(substitution) for e in exprs]


def _batch(n: int, *arrays):
    """Arrays of shape (N, n) or (n,) as float (N, n) arrays, and whether the input was one point."""
    import numpy

    arrays = [numpy.asarray(a, dtype=float) for a in arrays]
    single = arrays[0].ndim == 1
    for a in arrays:
        if a.ndim != arrays[0].ndim or a.ndim not in (1, 2) or a.shape[-1] != n \
                or a.shape != arrays[0].shape:
            raise ValueError(f"expected arrays of shape (N, {n}) or ({n},), all alike; "
                             f"got {', '.join(str(b.shape) for b in arrays)}")
    return [numpy.atleast_2d(a) for a in arrays], single


class NumericModel:
    """M, C, N, τ and the energy of a :class:`Dynamics` at given parameter values, vectorized.

    Every method takes arrays of shape (N, n) (one row per state) or a single (n,) state,
    and returns numpy floats with a leading N axis, or without it for a single state.
    """

    def __init__(self, dynamics: Dynamics, values: dict):
        q, qd = dynamics.coordinates, dynamics.velocities
        n = self.n = len(q)
        M, C, N, V = _split(_bind([*dynamics.M, *dynamics.C, *dynamics.N, dynamics.potential],
                                  values, (*q, *qd)), n * n, n * n, n)
        self._M, self._C = compile_columns(q, M), compile_columns((*q, *qd), C)
        self._N, self._V = compile_columns(q, N), compile_columns(q, V)

    def mass_matrix(self, q):
        """M(q): (N, n, n), symmetric positive definite."""
        (q,), single = _batch(self.n, q)
        return _unbatch(self._M(*q.T).reshape(-1, self.n, self.n), single)

    def coriolis(self, q, qd):
        """C(q, q̇): (N, n, n), so that the Coriolis and centrifugal torques are C q̇."""
        (q, qd), single = _batch(self.n, q, qd)
        return _unbatch(self._C(*q.T, *qd.T).reshape(-1, self.n, self.n), single)

    def gravity(self, q):
        """N(q) = (∂V/∂q)ᵀ: (N, n)."""
        (q,), single = _batch(self.n, q)
        return _unbatch(self._N(*q.T), single)

    def torque(self, q, qd, qdd):
        """Inverse dynamics, Corollary 1's left-hand side: τ = M q̈ + C q̇ + N, (N, n)."""
        import numpy

        (q, qd, qdd), single = _batch(self.n, q, qd, qdd)
        M = self._M(*q.T).reshape(-1, self.n, self.n)
        C = self._C(*q.T, *qd.T).reshape(-1, self.n, self.n)
        tau = numpy.einsum("kij,kj->ki", M, qdd) + numpy.einsum("kij,kj->ki", C, qd) + self._N(*q.T)
        return _unbatch(tau, single)

    def energy(self, q, qd):
        """Total energy T + V = ½ q̇ᵀ M q̇ + V(q): (N,)."""
        import numpy

        (q, qd), single = _batch(self.n, q, qd)
        M = self._M(*q.T).reshape(-1, self.n, self.n)
        E = 0.5 * numpy.einsum("ki,kij,kj->k", qd, M, qd) + self._V(*q.T)[:, 0]
        return _unbatch(E, single)


def _split(items: list, *sizes) -> list:
    """``items`` cut into consecutive pieces of the given sizes, the rest last."""
    pieces, start = [], 0
    for size in sizes:
        pieces.append(items[start:start + size])
        start += size
    return pieces + [items[start:]]


def _unbatch(array, single: bool):
    """Drop the leading batch axis again when the caller gave one point."""
    return array[0] if single else array


def numeric_model(dynamics: Dynamics, values: dict) -> NumericModel:
    """The numeric M(q), C(q, q̇), N(q), τ and energy at ``values`` (Symbol or name -> number).

    Every free symbol of the dynamics other than q and q̇ needs a value, else ValueError
    naming the missing ones; the model is what a forward simulation of Corollary 1 needs.
    """
    return NumericModel(dynamics, values)


def inverse_dynamics(dynamics: Dynamics, values: dict):
    """τ(q, q̇, q̈) = M q̈ + C q̇ + N (Corollary 1), a vectorized callable: (N, n) arrays -> (N, n)."""
    return numeric_model(dynamics, values).torque


def joint_positions(mechanism: Mechanism, values: dict):
    """A callable q -> the chain's points p_1 = (0, 0), …, p_{n+1} (the tip), for drawing.

    q has shape (N, n) (or (n,)) in the mechanism's angle convention; the result has
    shape (N, n+1, 2) (or (n+1, 2)).  ``values`` gives the lengths and base angle.
    """
    import sympy

    q = tuple(sympy.Dummy(link.joint, real=True) for link in mechanism.links)
    _coordinates(mechanism, {link.joint: s for link, s in zip(mechanism.links, q)})
    _, joints, _ = _chain_points(mechanism, q)
    points = compile_columns(q, _bind([c for p in joints for c in p], values, q))
    n = len(q)

    def positions(angles):
        (angles,), single = _batch(n, angles)
        return _unbatch(points(*angles.T).reshape(-1, n + 1, 2), single)

    return positions
