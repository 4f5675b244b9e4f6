"""Nonlinear laws (section 3.4): the Newton solve at (θ, u) against an independent solve.

* A nonlinear extensor hood (``networks/hood_split.yaml`` with its central slip and ORL
  as toe-region ``tendon`` branches and its lateral band as an exponential ``law``) is
  solved by the library at random (θ, u) and, independently, from its mechanics written
  here: the hood node's balance Ta + Tb = F1 solved for the ED muscle's length with
  ``scipy.optimize.root`` on residuals written in this file (no library code), the
  torques by virtual work τ = −Σ (∂ℓ/∂q) t.  τ, the band tensions, and the local
  G = ∂τ/∂u (central finite differences of the independent τ) must agree.
* An affine network through the point path: ``solve --at … --inputs …`` prints exactly
  the G and S of ``solve --at …``, and Newton's method on it agrees to rounding.
* What cannot be trusted is a located error, exit 1, no traceback: non-convergence (a
  load beyond what an ``atan`` law can carry), a singular Jacobian (a cubic law at zero
  load, a slack tendon), a law not differentiable where the solution uses it (``abs``
  at its kink), and the symbolic path on a nonlinear network.
"""

from __future__ import annotations

import json
import math
import random
import shutil
from pathlib import Path

import numpy
import pytest
import sympy
from scipy.optimize import root

from fingerlike_cli import api
from fingerlike_cli.network.branch_types import tendon_force
from helpers.nonlinear import VALUES, run, series
from helpers.paths import REPO_ROOT


# -- the independent model: no library code -------------------------------------------

def toe(s, k, st):
    """Slack, a quadratic toe to st, then linear: the tendon curve, written again here."""
    if s <= 0:
        return 0.0
    return k * s * s / (2 * st) if s <= st else k * (s - st / 2)


def hand_model(q1, q2, F1, F2, v=VALUES):
    """τ and the band tensions of the nonlinear hood from its mechanics."""
    lc = v["Dc"] + v["Rc1"] * q1
    ll = v["Dl"] + v["Rl1"] * q1 + (v["Rl2"] + v["Rl2p"] * q2) * q2
    lo = v["Do"] - v["Ro1"] * q1 + (v["Rl2"] + v["Rl2p"] * q2) * q2
    dlc = (v["Rc1"], 0.0)
    dll = (v["Rl1"], v["Rl2"] + 2 * v["Rl2p"] * q2)
    dlo = (-v["Ro1"], v["Rl2"] + 2 * v["Rl2p"] * q2)
    dlp = (-v["Rp1"], -v["Rp2"])

    def bands(es):
        ta = toe(lc - v["Lc"] - es - v["rc"], v["Ka"], v["tc"])
        tb = v["Kb"] * v["tb"] * (math.exp((ll - v["Lt"] - v["Ll"] - es - v["rl"]) / v["tb"]) - 1)
        return ta, tb

    def balance(z):  # the hood node s: its two bands carry the ED's force
        ta, tb = bands(z[0])
        return [ta + tb - F1]

    guess = ((v["Ka"] * (lc - v["Lc"] - v["rc"]) + v["Kb"] * (ll - v["Lt"] - v["Ll"] - v["rl"])
              - F1) / (v["Ka"] + v["Kb"]))
    sol = root(balance, [guess], method="hybr", tol=1e-14)
    assert abs(balance(sol.x)[0]) <= 1e-11 * max(F1, 1), sol.message  # hybr may stop at xtol
    ta, tb = bands(sol.x[0])
    to = toe(lo - v["Lt"] - v["ro"], v["Ko"], v["to"])
    tau = [-(dlc[i] * ta + dll[i] * tb + dlo[i] * to + dlp[i] * F2) for i in range(2)]
    return numpy.array(tau), ta, tb, to


def random_points(count, seed):
    rng = random.Random(seed)
    return [(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(0.05, 20),
             rng.uniform(0, 10)) for _ in range(count)]


# -- agreement -------------------------------------------------------------------------

@pytest.fixture(scope="module")
def system(hood):
    return api.newton_system(str(hood))


@pytest.mark.parametrize("point", random_points(25, 16))
def test_newton_agrees_with_an_independent_root_solve(system, point):
    q1, q2, F1, F2 = point
    got = system.solve({"q1": q1, "q2": q2}, {"F1": F1, "F2": F2})
    tau, ta, tb, to = hand_model(q1, q2, F1, F2)
    assert numpy.allclose(got.tau, tau, rtol=1e-9, atol=1e-13)
    assert got.f["b2"] == pytest.approx(ta, rel=1e-9, abs=1e-11)
    assert got.f["b4"] == pytest.approx(tb, rel=1e-9, abs=1e-11)
    assert abs(got.f["b7"]) == pytest.approx(to, rel=1e-9, abs=1e-11)
    assert got.method == "newton" and got.iterations <= 20
    assert got.condition < 1e12 and got.uniqueness.startswith("unique: every law")


@pytest.mark.parametrize("point", random_points(10, 61))
def test_local_G_is_the_finite_difference_of_the_independent_tau(system, point):
    q1, q2, F1, F2 = point
    got = system.solve({"q1": q1, "q2": q2}, {"F1": F1, "F2": F2})
    h = 1e-5
    fd = numpy.column_stack([
        (hand_model(q1, q2, F1 + h, F2)[0] - hand_model(q1, q2, F1 - h, F2)[0]) / (2 * h),
        (hand_model(q1, q2, F1, F2 + h)[0] - hand_model(q1, q2, F1, F2 - h)[0]) / (2 * h)])
    assert numpy.allclose(got.G, fd, rtol=1e-6, atol=1e-9)
    G, u = numpy.array(got.G), numpy.array([F1, F2])
    assert numpy.allclose(got.S, numpy.array(got.tau) - G @ u, rtol=0, atol=1e-15)


def test_G_changes_with_load_in_the_toe_region(system):
    low = system.solve({"q1": 0.1, "q2": 0.1}, {"F1": 0.2})
    high = system.solve({"q1": 0.1, "q2": 0.1}, {"F1": 20})
    assert abs(low.G[0][0] - high.G[0][0]) > 0.01 * abs(high.G[0][0])


def test_the_cli_prints_the_point_solution_as_text_and_json(hood):
    result = run("solve", str(hood), "--at", "q1=0.1,q2=-0.2", "--inputs", "F1=5,F2=1",
                 "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    for key in ("configuration", "inputs", "parameters", "parameter_values", "G", "S",
                "torque_branches", "well_posed", "at", "summary", "tau"):
        assert key in data
    tau, ta, tb, _ = hand_model(0.1, -0.2, 5, 1)
    assert numpy.allclose(data["tau"], tau, rtol=1e-9)
    assert data["solution"]["f"]["b2"] == pytest.approx(ta, rel=1e-9)
    assert data["method"] == "newton" and data["nonlinear_branches"] == ["b2", "b4", "b7"]
    text = run("solve", str(hood), "--at", "q1=0.1,q2=-0.2", "--inputs", "F1=5,F2=1")
    assert text.exit_code == 0
    assert "unique: every law" in text.output and "τ =" in text.output and "b4" in text.output


# -- the affine case -------------------------------------------------------------------

def test_an_affine_network_gives_exactly_todays_numbers():
    at, inputs = "phi1=-0.3,phi2=-0.5,phi3=-0.2", "F1=10,F2=3,F3=1,F4=2,F5=1"
    buchner = str(REPO_ROOT / "networks" / "buchner.yaml")
    today = json.loads(run("solve", buchner, "--at", at, "--format", "json").output)
    point = json.loads(run("solve", buchner, "--at", at, "--inputs", inputs,
                           "--format", "json").output)
    assert point["G"] == today["G"] and point["S"] == today["S"] and point["at"] == today["at"]
    u = [10, 3, 1, 2, 1]
    assert point["tau"] == [s + sum(g * v for g, v in zip(row, u))
                            for row, s in zip(today["G"], today["S"])]
    assert point["method"] == "exact" and point["uniqueness"].startswith("unique")
    newton = api.solve_at("buchner", at, inputs, method="newton")
    # Newton's floating point against exact numbers: agreement to 1e-12 of each
    # quantity's size (an exact 0 of S comes out as round-off, ~1e-17, and how large
    # depends on the machine's LAPACK)
    for got, want in ((newton.G, today["G"]), (newton.S, today["S"]),
                      (newton.tau, point["tau"])):
        assert numpy.allclose(got, want, rtol=1e-12, atol=1e-12 * numpy.abs(want).max())
    exact = api.solve_at("buchner", at, inputs)
    assert all(newton.f[b] == pytest.approx(exact.f[b], rel=1e-12, abs=1e-14) for b in exact.f)


def test_the_tendon_law_has_a_continuous_first_derivative():
    s, k, st = sympy.symbols("s k st", positive=True)
    T = tendon_force(s, k, st)
    for point in (0, st):
        left = T.subs(s, point - sympy.Rational(1, 10**9) * st)
        right = T.subs(s, point + sympy.Rational(1, 10**9) * st)
        assert abs(float((left - right).subs({k: 1000, st: 0.001}))) < 1e-8  # 2kδ
    for point, slope in ((0, 0), (st, k)):
        for side in (-1, 1):
            d = sympy.diff(T, s).subs(s, point + side * sympy.Rational(1, 10**12) * st)
            assert float((d - slope).subs({k: 1000, st: 0.001})) == pytest.approx(0, abs=1e-6)


# -- errors ----------------------------------------------------------------------------

def assert_located_error(result, path, *words):
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output and "internal error" not in result.output
    assert f"{path}:" in result.output
    for word in words:
        assert word in result.output, result.output


def test_the_series_element_solves(tmp_path):
    path = series(tmp_path, "law", ', law: "f() == K*d*(exp(x()/d) - 1)"')
    result = run("solve", path, "--at", "q=0.2", "--inputs", "F=3", "--format", "json")
    data = json.loads(result.output)
    assert data["tau"] == pytest.approx([-3 * 0.01], rel=1e-12)  # the force passes through
    assert data["solution"]["f"]["element"] == pytest.approx(3, rel=1e-12)


UNTRUSTED = {  # element type, its keys, the load where it fails, the words, a load that works
    "non-convergence": ("law", ', law: "f() == K*d*atan(x()/d)"', 5, "did not converge", None),
    "singular linearization": ("law", ', law: "f() == K*x()**3/d**2"', 0, "singular", None),
    "slack tendon": ("tendon", ", stiffness: K, toe_length: d", 0, "singular", 2),
    "not smooth where used": ("law", ', law: "f() == K*x() + K/2*abs(x())"', 0,
                              "not differentiable", 1),
}


@pytest.mark.parametrize("case", UNTRUSTED)
def test_what_cannot_be_trusted_is_a_located_error(tmp_path, case):
    """atan carries at most K*d*pi/2 = 1.57 N; K*x**3 has zero slope at zero load, as has a
    slack tendon's toe; K*x + K/2*abs(x) has a kink at zero load."""
    kind, keys, load, words, works = UNTRUSTED[case]
    path = series(tmp_path, kind, keys)
    result = run("solve", path, "--at", "q=0.1", "--inputs", f"F={load}")
    assert_located_error(result, path, words, "`element`")
    if works is not None:
        fine = run("solve", path, "--at", "q=0.1", "--inputs", f"F={works}")
        assert fine.exit_code == 0, fine.output


def test_the_symbolic_path_refuses_a_nonlinear_network(tmp_path, hood):
    result = run("solve", str(hood))
    assert_located_error(result, str(hood), "not affine", "--inputs")
    for fmt in ("latex", "json", "mjcf"):  # what the file holds: exit 1, at the nonlinear law
        result = run("export", str(hood), f"--{fmt}", "-o", str(tmp_path / "out"))
        assert_located_error(result, str(hood), "is not affine", "(--c, --python)")
        assert not (tmp_path / "out").exists()
    result = run("export", str(hood), "--c", "--template-dir", str(tmp_path), "-o", str(tmp_path))
    assert result.exit_code == 2 and "take no templates" in result.output


def test_a_nonlinear_law_may_not_depend_on_the_configuration(tmp_path):
    path = series(tmp_path, "law", ', law: "f() == K*d*(exp(x()/d) - 1) + q"')
    result = run("solve", path, "--at", "q=0.1", "--inputs", "F=1")
    assert_located_error(result, path, "may not depend on the configuration")


def test_inputs_are_checked(hood):
    result = run("solve", str(hood), "--at", "q1=0,q2=0", "--inputs", "F9=1")
    assert result.exit_code == 2 and "not an input" in result.output


# -- the bundled nonlinear finger ------------------------------------------------------

def test_the_nonlinear_bundled_networks_are_the_listed_ones():
    from fingerlike_cli.core.resources import bundled_networks
    from fingerlike_cli.solver.torques import network_tableau, nonlinear_branches
    from helpers.networks import NONLINEAR_BUNDLED

    found = tuple(p.stem for p in bundled_networks()
                  if nonlinear_branches(network_tableau(api.load(str(p)))))
    assert found == NONLINEAR_BUNDLED


def test_buchner_toe_tends_to_the_linear_model_under_load():
    at = {"phi1": -0.3, "phi2": -0.5, "phi3": -0.2}
    linear = api.evaluate(api.solve("buchner"), **at)["G"]
    system = api.newton_system("buchner_toe")
    heavy = system.solve(at, {"F1": 50})
    light = system.solve(at, {"F1": 0.05})
    assert numpy.allclose(heavy.G, linear, rtol=1e-9, atol=1e-15)
    assert abs(light.G[2][0] - linear[2][0]) > 0.1 * abs(linear[2][0])  # the toe's split
    assert numpy.allclose(numpy.array(light.G)[:, 1:], numpy.array(linear)[:, 1:], rtol=1e-12)


# -- the exported Newton functions -----------------------------------------------------

def exported_points(network, count, seed):
    rng, ranges = random.Random(seed), network.mechanism.ranges()
    for _ in range(count):
        theta = numpy.array([rng.uniform(*ranges[c]) for c in network.configuration])
        low = rng.choice([0.05, 0.5, 5])
        u = numpy.array([rng.uniform(low, 10 * low) if k == "F1" else rng.uniform(0, 20)
                         for k in network.inputs])
        yield theta, u


def assert_agree(got, want, floor):
    got, want = numpy.asarray(got, dtype=float), numpy.asarray(want, dtype=float)
    assert numpy.max(numpy.abs(got - want)) <= 1e-10 * max(numpy.max(numpy.abs(want)), floor)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    folder = tmp_path_factory.mktemp("newton")
    result = run("export", "buchner_toe", "--python", "-o", str(folder))
    assert result.exit_code == 0, result.output
    result = run("export", "buchner_toe", "--c", "-o", str(folder))
    assert result.exit_code == 0, result.output
    return folder


def test_the_exported_python_agrees_with_the_library(exported):
    import importlib.util

    spec = importlib.util.spec_from_file_location("bt", exported / "buchner_toe_newton.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    network, system = api.load("buchner_toe"), api.newton_system("buchner_toe")
    for theta, u in exported_points(network, 40, 7):
        want = system.solve(dict(zip(network.configuration, theta)), dict(zip(network.inputs, u)))
        tau, G, S, flag, iterations = module.solve(theta, u)
        assert flag == 1 and iterations <= 50
        assert_agree(tau, want.tau, 1e-3)
        assert_agree(G, want.G, 1e-3)
        assert_agree(S, want.S, 1e-3)
    *_, flag, iterations = module.solve(numpy.zeros(3), numpy.zeros(5), max_iter=3)
    assert flag != 1  # both bands slack at zero load: no convergence, flagged


@pytest.mark.skipif(not shutil.which("gcc"), reason="needs gcc")
def test_the_exported_c_agrees_with_the_library(exported):
    import ctypes
    import subprocess

    library = exported / "bt.so"
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic",
                    "-shared", "-fPIC", "-o", str(library),
                    str(exported / "buchner_toe_newton.c"), "-lm"], check=True)
    solve = ctypes.CDLL(str(library)).buchner_toe_newton
    double = ctypes.POINTER(ctypes.c_double)
    network, system = api.load("buchner_toe"), api.newton_system("buchner_toe")
    p = numpy.array([float(q.value) for q in network.parameters])
    for theta, u in exported_points(network, 40, 8):
        want = system.solve(dict(zip(network.configuration, theta)), dict(zip(network.inputs, u)))
        tau, G, S, iterations = numpy.zeros(3), numpy.zeros(15), numpy.zeros(3), ctypes.c_int()
        flag = solve(theta.ctypes.data_as(double), u.ctypes.data_as(double),
                     p.ctypes.data_as(double), 50, tau.ctypes.data_as(double),
                     G.ctypes.data_as(double), S.ctypes.data_as(double), ctypes.byref(iterations))
        assert flag == 1
        assert_agree(tau, want.tau, 1e-3)
        assert_agree(G.reshape(3, 5), want.G, 1e-3)
        assert_agree(S, want.S, 1e-3)


# -- forces ------------------------------------------------------------------------------

def test_forces_of_a_nonlinear_network_make_the_torque_with_cables_taut():
    at = {"phi1": -0.3, "phi2": -0.5, "phi3": -0.2}
    wanted = [0.01, 0.005, 0.002]
    result = api.forces("buchner_toe", at, wanted)
    assert result.nonnegative is not None and "local" in result.note
    point = api.newton_system("buchner_toe").solve(at, dict(zip(["F1", "F2", "F3", "F4", "F5"],
                                                                result.nonnegative)))
    assert numpy.allclose(point.tau, wanted, rtol=0, atol=1e-8)
    assert min(point.f[b] for b in ("b1", "b2", "b3", "b4", "b5")) >= -1e-8
    assert all(t >= -1e-8 for t in result.cable_tensions.values())
    # not the linear model's answer: the toes offset the bands' lengths (S) and split F1
    linear = api.forces(api.solve("buchner"), at, wanted)
    assert result.nonnegative != pytest.approx(linear.nonnegative, rel=1e-3)  # the toes matter
    affine = api.forces("buchner", at, wanted)
    assert affine.nonnegative == linear.nonnegative and affine.note is None


def test_the_forces_command_says_the_answer_is_local():
    result = run("forces", str(REPO_ROOT / "networks" / "buchner_toe.yaml"), "--at",
                 "phi1=-0.3,phi2=-0.5,phi3=-0.2", "--torque", "0.01,0.005,0.002",
                 "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert "local minima" in data["note"] and data["nonnegative"] is not None


def test_a_motion_of_the_nonlinear_finger_is_solved_sample_by_sample():
    motion = api.follow("buchner_toe", "flex-extend:samples=7")
    assert "local minima" in motion.note
    system = api.newton_system("buchner_toe")
    names = motion.trajectory.names
    for k in range(len(motion.trajectory.time)):
        if not motion.feasible[k]:
            continue
        at = {n: float(motion.trajectory.angles[k, names.index(n)]) for n in names}
        point = system.solve(at, dict(zip(motion.inputs, motion.nonnegative[k])))
        assert numpy.allclose(point.tau, motion.torque[k], rtol=0, atol=1e-8)
        assert numpy.allclose([point.f[c] for c in motion.cables], motion.tensions[k], atol=1e-9)
        assert min(motion.tensions[k]) >= -1e-8
    assert motion.feasible.sum() >= 5


def test_a_tendon_law_is_written_in_its_between_order(tmp_path):
    """Written [a, m] it is stretched by the muscle's pull; written [m, a] the tool directs it
    a -> m all the same (flipped), so its law is negated there: it is stretched by a push."""
    from fingerlike_cli.solver.torques import network_tableau

    forward = series(tmp_path, "tendon", ", stiffness: K, toe_length: d")
    backward = str(tmp_path / "backward.yaml")
    Path(backward).write_text(Path(forward).read_text().replace("between: [a, m]",
                                                                "between: [m, a]"))
    assert network_tableau(api.load(backward)).graph.flipped == ("element",)
    pulled = api.solve_at(forward, "q=0.1", "F=0.5")
    assert pulled.f["element"] == pytest.approx(0.5) and pulled.x["element"] > 0
    pushed = api.solve_at(backward, "q=0.1", "F=-0.5")
    assert pushed.f["element"] == pytest.approx(-0.5) and pushed.x["element"] < 0
    assert_located_error(run("solve", backward, "--at", "q=0.1", "--inputs", "F=0.5"),
                         backward, "`element`")


def test_a_motions_min_norm_inputs_are_stationary_points_of_the_norm():
    """min ½‖u‖² s.t. τ(θ, u) = τ*: at a (local) minimum u lies in the row space of the
    local G = ∂τ/∂u (u = Gᵀλ).  From the linearized network's answer the SQP fails on the
    toe finger where the linear model pushes on a tendon, and a fallback to the taut
    answer is no stationary point; started from the sample before's answer it holds at
    every sample."""
    motion = api.follow("buchner_toe", "flex-extend:samples=41")
    system = api.newton_system("buchner_toe")
    names = motion.trajectory.names
    for k in range(len(motion.trajectory.time)):
        at = {n: float(motion.trajectory.angles[k, names.index(n)]) for n in names}
        u = numpy.array(motion.min_norm[k])
        point = system.solve(at, dict(zip(motion.inputs, u)))
        assert numpy.allclose(point.tau, motion.torque[k], rtol=0, atol=1e-8)
        G = numpy.array(point.G)
        off_rows = u - G.T @ numpy.linalg.lstsq(G.T, u, rcond=None)[0]
        assert numpy.linalg.norm(off_rows) <= 1e-6 * max(numpy.linalg.norm(u), 1e-12), k
        if motion.feasible[k]:
            assert numpy.linalg.norm(u) <= numpy.linalg.norm(motion.nonnegative[k]) + 1e-9


def test_newton_started_from_a_neighbouring_solution_finds_the_same_one():
    """The SQP's solves start from the point solved before, where the network's solution
    is proved unique (buchner_toe): the same solution as from the linearized network."""
    from fingerlike_cli.analyses.nonlinear_forces import NonlinearForces

    forces = NonlinearForces(api.load("buchner_toe"), {})
    assert forces.system.monotone
    rng = numpy.random.default_rng(7)
    starts = []
    original = forces.system.solve

    def recorded(configuration=None, inputs=None, start=None):
        starts.append(start is not None)
        return original(configuration, inputs, start)

    forces.system.solve = recorded
    at = {"phi1": -0.4, "phi2": -0.6, "phi3": -0.3}
    for _ in range(20):
        u = rng.uniform(0, 20, 5)
        warm = forces._point(at, u)
        cold = original(at, dict(zip(forces.network.inputs, u)))
        assert numpy.allclose(warm.unknowns, cold.unknowns, rtol=1e-12, atol=1e-14)
        assert numpy.allclose(warm.G, cold.G, rtol=1e-10, atol=1e-14)
    assert starts[0] is False and all(starts[1:])


def test_a_network_not_proved_unique_starts_every_solve_from_the_linearized_network(hood):
    """Another start might find another solution of a network whose laws are not shown
    monotone: there each solve starts where a lone solve would."""
    from fingerlike_cli.analyses.nonlinear_forces import NonlinearForces

    forces = NonlinearForces(api.load(str(hood)), {})
    forces.system.__dict__["monotone"] = None  # as for a law not shown monotone
    starts = []
    original = forces.system.solve

    def recorded(configuration=None, inputs=None, start=None):
        starts.append(start)
        return original(configuration, inputs, start)

    forces.system.solve = recorded
    at = {n: 0.1 for n in forces.network.configuration}
    for scale in (1.0, 1.1, 1.2):
        forces._point(at, [scale] * len(forces.network.inputs))
    assert starts == [None, None, None]
