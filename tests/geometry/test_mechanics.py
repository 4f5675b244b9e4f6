"""The rigid-body model (section 2.1, Corollary 1): M, C, N of a planar chain, numeric models."""

import subprocess
import sys

import numpy as np
import pytest
import sympy
from scipy.integrate import solve_ivp
from sympy.physics import mechanics as me

from fingerlike_cli.errors import SourceLocation
from fingerlike_cli.geometry.mechanics import derive_dynamics, inverse_dynamics, joint_positions, numeric_model
from fingerlike_cli.geometry.mechanism import Link, Mechanism

LOC = SourceLocation("test.yaml", 1, 1)
R = sympy.Rational
S0 = sympy.S(0)


def real(names):
    return sympy.symbols(names, real=True)


def q_symbols(n):
    return {f"q{i + 1}": sympy.Symbol(f"q{i + 1}", real=True) for i in range(n)}


def symbolic_chain(n, angles, gravity=None, base_angle=None):
    """An n-link chain whose every field is a symbol: l_i, m_i, c_i, I_i, (g_x, g_y), β."""
    links = tuple(Link(f"q{i + 1}", *real(f"l{i + 1} m{i + 1} c{i + 1} I{i + 1}"), LOC)
                  for i in range(n))
    gravity = gravity if gravity is not None else real("g_x g_y")
    base_angle = base_angle if base_angle is not None else sympy.Symbol("beta", real=True)
    return Mechanism(links, angles, tuple(gravity), base_angle, LOC)


def index_finger(angles="relative"):
    """The human index finger: proximal, middle, distal phalanx (relative hinge angles)."""
    data = [("0.0436", "1.55e-2", "2.83e-6"), ("0.0247", "6.79e-3", "4.51e-7"),
            ("0.0197", "3.91e-3", "1.70e-7")]
    links = tuple(Link(f"phi{i + 1}", R(l), R(m), R(l) / 2, R(I), LOC, name=name)
                  for i, ((l, m, I), name) in enumerate(zip(data, ("proximal", "middle", "distal"))))
    return Mechanism(links, angles, (S0, R("-9.81")), S0, LOC)


FINGER_SYMBOLS = {f"phi{i}": sympy.Symbol(f"phi{i}", real=True) for i in (1, 2, 3)}


@pytest.fixture(scope="module")
def finger():
    return numeric_model(derive_dynamics(index_finger(), FINGER_SYMBOLS), {})


# --- an independent derivation: sympy.physics.mechanics --------------------------------------

def reference_equations(mechanism, symbols, qd):
    """(mass matrix, C q̇ + N) from LagrangesMethod with frames, points and rigid bodies.

    The frames are chained by sympy's own orientation machinery: with relative angles link
    i's frame turns by q_i from link i−1's (link 1 by β + q_1 from the base frame); with
    absolute angles every frame turns by q_i from the base frame.
    """
    n = len(mechanism.links)
    t = me.dynamicsymbols._t
    qs = me.dynamicsymbols(f"r1:{n + 1}")
    base = me.ReferenceFrame("N")
    origin = point = me.Point("P0")
    point.set_vel(base, 0)
    previous, bodies = base, []
    gravity = mechanism.gravity[0] * base.x + mechanism.gravity[1] * base.y
    for i, (link, qi) in enumerate(zip(mechanism.links, qs)):
        frame = me.ReferenceFrame(f"B{i + 1}")
        if mechanism.angles == "relative":
            frame.orient_axis(previous, previous.z, qi + (mechanism.base_angle if i == 0 else 0))
        else:
            frame.orient_axis(base, base.z, qi)
        centre = point.locatenew(f"G{i + 1}", link.com * frame.x)
        centre.v2pt_theory(point, base, frame)
        body = me.RigidBody(f"L{i + 1}", centre, frame, link.mass,
                            (me.inertia(frame, 0, 0, link.inertia), centre))
        body.potential_energy = -link.mass * gravity.dot(centre.pos_from(origin))
        bodies.append(body)
        nxt = point.locatenew(f"P{i + 1}", link.length * frame.x)
        nxt.v2pt_theory(point, base, frame)
        point, previous = nxt, frame
    lagrangian = me.Lagrangian(base, *bodies)
    method = me.LagrangesMethod(lagrangian, qs)
    method.form_lagranges_equations()
    q = [symbols[link.joint] for link in mechanism.links]
    replace = {**{s.diff(t): v for s, v in zip(qs, qd)}, **dict(zip(qs, q))}
    return me.msubs(method.mass_matrix, replace), me.msubs(-method.forcing, replace)


def numerically(expr, values):
    return np.array(sympy.Matrix(expr).xreplace({k: sympy.Float(v) for k, v in values.items()})
                    .evalf(), dtype=float)


@pytest.mark.parametrize("n", [2, 3])
@pytest.mark.parametrize("angles", ["relative", "absolute"])
def test_chain_agrees_symbolically_with_sympy_mechanics(angles, n):
    # every field a symbol, gravity (g_x, g_y) and base angle β too; the differences vanish
    # identically once sines and cosines of sums are expanded
    mechanism = symbolic_chain(n, angles)
    d = derive_dynamics(mechanism, q_symbols(n))
    mass, forcing = reference_equations(mechanism, q_symbols(n), d.velocities)
    qd = sympy.Matrix(d.velocities)
    vanishes = lambda e: sympy.expand(sympy.expand_trig(e)) == 0  # noqa: E731
    assert all(vanishes(e) for e in d.M - mass)
    assert all(vanishes(e) for e in d.C * qd + d.N - forcing)
    assert d.C != sympy.zeros(n, n) and any(s in d.N.free_symbols for s in mechanism.gravity)


# --- results by hand ---------------------------------------------------------------------------

@pytest.mark.parametrize("angles", ["relative", "absolute"])
def test_single_pendulum(angles):
    # V = m g c sin α for gravity (0, -g): N = m g c cos α, M = m c² + I, no Coriolis term
    m, c, I, l, g, beta = real("m c I l g beta")
    mechanism = Mechanism((Link("q1", l, m, c, I, LOC),), angles, (S0, -g), beta, LOC)
    q1 = sympy.Symbol("q1", real=True)
    d = derive_dynamics(mechanism, {"q1": q1})
    alpha = beta + q1 if angles == "relative" else q1
    assert sympy.expand(d.M[0, 0] - (m * c**2 + I)) == 0
    assert d.C == sympy.zeros(1, 1)
    assert sympy.expand(d.N[0] - m * g * c * sympy.cos(alpha)) == 0
    assert sympy.expand(d.potential - m * g * c * sympy.sin(alpha)) == 0
    assert [v.name for v in d.velocities] == ["q1_dot"]


def test_textbook_two_link_arm():
    # relative angles, gravity (0, -g), base angle 0: e.g. Spong, Hutchinson & Vidyasagar §7.3
    mechanism = symbolic_chain(2, "relative", gravity=(S0, -sympy.Symbol("g", real=True)),
                               base_angle=S0)
    q = q_symbols(2)
    d = derive_dynamics(mechanism, q)
    l1, m1, c1, I1, l2, m2, c2, I2, g = real("l1 m1 c1 I1 l2 m2 c2 I2 g")
    q1, q2 = q["q1"], q["q2"]
    qd1, qd2 = d.velocities
    cos2 = sympy.cos(q2)
    M = sympy.Matrix([[m1 * c1**2 + I1 + m2 * (l1**2 + c2**2 + 2 * l1 * c2 * cos2) + I2,
                       m2 * (c2**2 + l1 * c2 * cos2) + I2],
                      [m2 * (c2**2 + l1 * c2 * cos2) + I2, m2 * c2**2 + I2]])
    h = -m2 * l1 * c2 * sympy.sin(q2)
    C = sympy.Matrix([[h * qd2, h * (qd1 + qd2)], [-h * qd1, 0]])
    N = sympy.Matrix([(m1 * c1 + m2 * l1) * g * sympy.cos(q1) + m2 * c2 * g * sympy.cos(q1 + q2),
                      m2 * c2 * g * sympy.cos(q1 + q2)])
    assert (d.M - M).applyfunc(sympy.expand) == sympy.zeros(2, 2)
    assert (d.C - C).applyfunc(sympy.expand) == sympy.zeros(2, 2)
    assert (d.N - N).applyfunc(sympy.expand) == sympy.zeros(2, 1)
    assert d.coordinates == (q1, q2)
    assert d.parameters == {l1, m1, c1, I1, m2, c2, I2, g}  # l2 moves no mass


# --- properties --------------------------------------------------------------------------------

@pytest.mark.parametrize("angles", ["relative", "absolute"])
def test_M_dot_minus_2C_is_skew_symmetric(angles):
    d = derive_dynamics(symbolic_chain(3, angles), q_symbols(3))
    M_dot = sum((d.M.diff(q) * v for q, v in zip(d.coordinates, d.velocities)), sympy.zeros(3, 3))
    K = M_dot - 2 * d.C
    assert (K + K.T).applyfunc(sympy.expand) == sympy.zeros(3, 3)
    assert K.applyfunc(sympy.expand) != sympy.zeros(3, 3)  # the test is not vacuous
    assert (d.M - d.M.T) == sympy.zeros(3, 3)


@pytest.mark.parametrize("angles", ["relative", "absolute"])
def test_mass_matrix_is_symmetric_positive_definite(angles):
    rng = np.random.default_rng(7)
    model = numeric_model(derive_dynamics(index_finger(angles), FINGER_SYMBOLS), {})
    M = model.mass_matrix(rng.uniform(-np.pi, np.pi, size=(50, 3)))
    assert M.shape == (50, 3, 3)
    np.testing.assert_array_equal(M, np.swapaxes(M, 1, 2))
    assert np.linalg.eigvalsh(M).min() > 0


def simulate(model, q0, tau, duration=1.0):
    n = len(q0)

    def rhs(_, x):
        q, qd = x[:n], x[n:]
        qdd = np.linalg.solve(model.mass_matrix(q), tau - model.coriolis(q, qd) @ qd - model.gravity(q))
        return np.concatenate([qd, qdd])

    return solve_ivp(rhs, (0.0, duration), np.concatenate([q0, np.zeros(n)]),
                     method="DOP853", rtol=1e-10, atol=1e-12, dense_output=False)


def test_free_swing_conserves_energy(finger):
    q0 = np.array([-1.0, 0.5, 0.5])  # the hanging equilibrium is (-pi/2, 0, 0)
    run = simulate(finger, q0, np.zeros(3))
    assert run.success
    q, qd = run.y[:3].T, run.y[3:].T
    E = finger.energy(q, qd)
    kinetic = E - finger.energy(q, np.zeros_like(qd))
    assert kinetic.max() > 1e-3 * abs(E[0])  # it really swings
    assert np.abs(E - E[0]).max() < 1e-6 * (kinetic.max())


def test_work_of_a_constant_torque_is_the_energy_change(finger):
    tau = np.array([5e-4, -2e-4, 1e-4])
    q0 = np.array([0.3, 0.2, 0.1])
    run = simulate(finger, q0, tau, duration=0.5)
    q, qd = run.y[:3].T, run.y[3:].T
    gained = finger.energy(q, qd) - finger.energy(q0, np.zeros(3))
    work = (q - q0) @ tau
    assert np.abs(work).max() > 1e-4
    np.testing.assert_allclose(gained, work, rtol=0, atol=1e-8 * np.abs(work).max())


# --- numeric models ----------------------------------------------------------------------------

def test_torque_on_a_batch_equals_a_loop_and_the_symbolic_value(finger):
    rng = np.random.default_rng(11)
    q, qd, qdd = (rng.uniform(-2, 2, size=(20, 3)) for _ in range(3))
    tau = finger.torque(q, qd, qdd)
    assert tau.shape == (20, 3) and tau.dtype == float
    loop = np.array([finger.torque(*row) for row in zip(q, qd, qdd)])
    np.testing.assert_allclose(tau, loop, rtol=1e-14)
    d = derive_dynamics(index_finger(), FINGER_SYMBOLS)
    point = {**dict(zip(d.coordinates, q[0])), **dict(zip(d.velocities, qd[0]))}
    exact = numerically(d.M * sympy.Matrix(qdd[0]) + d.C * sympy.Matrix(d.velocities) + d.N, point)
    np.testing.assert_allclose(tau[0], exact[:, 0], rtol=1e-12)
    np.testing.assert_allclose(inverse_dynamics(d, {})(q, qd, qdd), tau, rtol=1e-14)


def test_constant_entries_broadcast_over_the_batch():
    # absolute angles: M_ii and the whole of a single link's model are constants
    m, c, I, l = real("m c I l")
    mechanism = Mechanism((Link("q1", l, m, c, I, LOC),), "absolute", (S0, S0), S0, LOC)
    model = numeric_model(derive_dynamics(mechanism, q_symbols(1)), {m: 2, c: 0.5, I: 0.1, l: 1})
    q = np.zeros((5, 1))
    np.testing.assert_allclose(model.mass_matrix(q), np.full((5, 1, 1), 0.6))
    np.testing.assert_array_equal(model.gravity(q), np.zeros((5, 1)))
    np.testing.assert_array_equal(model.coriolis(q, q), np.zeros((5, 1, 1)))
    np.testing.assert_allclose(model.torque(q, q, np.ones((5, 1))), np.full((5, 1), 0.6))
    np.testing.assert_allclose(model.energy(q, np.ones((5, 1))), np.full(5, 0.3))


def test_single_states_and_bad_shapes(finger):
    assert finger.torque(np.zeros(3), np.zeros(3), np.zeros(3)).shape == (3,)
    assert finger.mass_matrix(np.zeros(3)).shape == (3, 3)
    assert finger.energy(np.zeros(3), np.zeros(3)).shape == ()
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        finger.torque(np.zeros((4, 3)), np.zeros((4, 2)), np.zeros((4, 3)))


def test_a_missing_parameter_value_is_named():
    mechanism = symbolic_chain(2, "relative", gravity=(S0, -sympy.Symbol("g", real=True)),
                               base_angle=S0)
    d = derive_dynamics(mechanism, q_symbols(2))
    values = dict(zip(real("l1 m1 c1 I1 m2 c2 I2 g"), [1, 1, 0.5, 0.1, 1, 0.5, 0.1, 9.81]))
    numeric_model(d, values)  # complete (l2 is not needed)
    del values[sympy.Symbol("c2", real=True)]
    del values[sympy.Symbol("g", real=True)]
    with pytest.raises(ValueError, match=r"no value given for symbol\(s\): c2, g$"):
        inverse_dynamics(d, values)
    by_name = {s.name: v for s, v in values.items()}
    model = numeric_model(d, {**by_name, "c2": 0.5, "g": 9.81})  # names work as keys too
    assert model.gravity(np.zeros(2))[1] == pytest.approx(0.5 * 9.81)


def test_derive_rejects_a_missing_joint_symbol_and_no_name_is_taken_by_the_velocities():
    with pytest.raises(ValueError, match="no symbol given for joint variable.*q2"):
        derive_dynamics(symbolic_chain(2, "relative"), {"q1": sympy.Symbol("q1", real=True)})
    # a parameter, or a second joint, may be called `q1_dot`: the velocities are not names
    m = sympy.Symbol("q1_dot", real=True)
    mechanism = Mechanism((Link("q1", S0 + 1, m, R(1, 2), R(1, 10), LOC),), "relative",
                          (S0, -S0 - 10), S0, LOC)
    d = derive_dynamics(mechanism, q_symbols(1))
    assert d.parameters == {m}
    model = numeric_model(d, {"q1_dot": 2.0})
    assert model.torque([0.0], [3.0], [0.0]) == pytest.approx([2.0 * 10 * 0.5])
    two = {"q1": sympy.Symbol("q1", real=True), "q1_dot": sympy.Symbol("q1_dot", real=True)}
    chain = Mechanism((Link("q1", S0 + 1, S0 + 1, R(1, 2), S0, LOC),
                       Link("q1_dot", S0 + 1, S0 + 1, R(1, 2), S0, LOC)), "relative",
                      (S0, S0), S0, LOC)
    numeric_model(derive_dynamics(chain, two), {}).torque([0.1, 0.2], [0.3, 0.4], [0, 0])


# --- joint positions ---------------------------------------------------------------------------

def test_joint_positions_at_zero_lie_along_the_base_angle():
    mechanism = symbolic_chain(3, "relative")
    l1, l2, l3, beta = real("l1 l2 l3 beta")
    points = joint_positions(mechanism, {l1: 1.0, l2: 2.0, l3: 0.5, beta: np.pi / 6})
    p = points(np.zeros((2, 3)))
    assert p.shape == (2, 4, 2)
    along = np.array([np.cos(np.pi / 6), np.sin(np.pi / 6)])
    np.testing.assert_allclose(p[1], np.outer([0, 1, 3, 3.5], along), atol=1e-15)


def test_joint_positions_at_right_angles():
    finger = index_finger()
    l1, l2, l3 = 0.0436, 0.0247, 0.0197
    p = joint_positions(finger, {})(np.array([np.pi / 2, -np.pi / 2, -np.pi / 2]))
    np.testing.assert_allclose(p, [[0, 0], [0, l1], [l2, l1], [l2, l1 - l3]], atol=1e-15)
    p = joint_positions(index_finger("absolute"), {})(np.array([np.pi / 2, 0, np.pi]))
    np.testing.assert_allclose(p, [[0, 0], [0, l1], [l2, l1], [l2 - l3, l1]], atol=1e-15)
    with pytest.raises(ValueError, match="l2"):
        joint_positions(symbolic_chain(2, "absolute", base_angle=S0), {"l1": 1})


def test_importing_the_module_does_not_import_sympy():
    code = "import sys, fingerlike_cli.geometry.mechanics; print('sympy' in sys.modules, 'numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


