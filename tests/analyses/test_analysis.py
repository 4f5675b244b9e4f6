"""Force distribution and tendon controllability, each against an independent computation."""


import numpy
import pytest
import sympy

from fingerlike_cli import api
from fingerlike_cli.analyses.analysis import (controllability, force_distribution, numeric_network)
from fingerlike_cli.solver.torques import actuator_torques

from helpers.analysis import TWO_TENDONS, example1_at, network
from helpers.listings import paper_GS


def brute_force_nonnegative(G, b):
    """min ‖u‖ on {G u = b, u ≥ 0} for one equation in two unknowns, by a fine scan of the line."""
    (g1, g2), = G
    best = None
    for u1 in numpy.linspace(0, 50, 200001):
        u2 = (b[0] - g1 * u1) / g2
        if u2 >= 0 and (best is None or u1 ** 2 + u2 ** 2 < sum(x ** 2 for x in best)):
            best = (u1, u2)
    return best


@pytest.mark.parametrize("theta, tau", [(0.3, 0.05), (-0.4, -0.08), (1.0, 0.01), (0.0, 0.0)])
def test_nonnegative_qp_agrees_with_a_brute_force_scan(theta, tau):
    numeric = example1_at(theta)
    result = force_distribution(numeric, [tau])
    expected = brute_force_nonnegative(numeric.G, [tau])
    assert result.nonnegative == pytest.approx(expected, abs=1e-3)
    assert numeric.G @ numpy.array(result.nonnegative) == pytest.approx([tau], abs=1e-9)
    assert all(t >= -1e-9 for t in result.cable_tensions.values())


def test_min_norm_is_the_pseudoinverse_solution():
    numeric = example1_at(0.3)
    result = force_distribution(numeric, [0.05])
    u = numpy.array(result.min_norm)
    assert numeric.G @ u == pytest.approx([0.05])
    # u is orthogonal to ker G: the smallest of all solutions
    null = numpy.array([numeric.G[0, 1], -numeric.G[0, 0]])
    assert abs(u @ null) < 1e-12
    assert u[0] < 0  # the memo's point: the minimum-norm solution asks a muscle to push


BUCHNER_POSE = {"phi1": "-0.4", "phi2": "-0.6", "phi3": "-0.3"}
BUCHNER_TAU = [0.002, -0.001, 0.001]  # N m, the size of the hood springs' S here


def test_min_norm_with_springs_is_the_pseudoinverse_of_tau_minus_S():
    """Equation (8) with S ≠ 0: u = G⁺(τ − S), so G u + S = τ and u ⟂ ker G.

    G and S are the memo's printed ones (section 4.3) at the file's values, evaluated
    here, independently of the solver; the hood springs make S as large as τ.
    """
    torques = api.solve("buchner")
    network = torques.network
    values = {network.symbols[k]: v for k, v in network.parameter_values.items()}
    values.update({network.symbols[k]: sympy.Rational(v) for k, v in BUCHNER_POSE.items()})
    G_paper, S_paper = paper_GS("buchner", lambda name: network.symbols[name])
    G = numpy.array(G_paper.xreplace(values), dtype=float)
    S = numpy.array(S_paper.xreplace(values), dtype=float).ravel()
    tau = numpy.array(BUCHNER_TAU)
    assert numpy.abs(S).max() > numpy.abs(tau).max()  # S matters at this pose
    expected = numpy.linalg.pinv(G) @ (tau - S)
    assert numpy.abs(expected - numpy.linalg.pinv(G) @ tau).max() > 0.1  # N: ignoring S shows
    numeric = numeric_network(torques, {k: sympy.Rational(v) for k, v in BUCHNER_POSE.items()})
    u = numpy.array(force_distribution(numeric, tau).min_norm)
    assert G @ u + S == pytest.approx(tau, rel=1e-9, abs=1e-12)
    _, _, vt = numpy.linalg.svd(G)
    null = vt[numpy.linalg.matrix_rank(G):]  # rows span ker G (dimension 5 - 3 = 2)
    assert null.shape == (2, 5) and numpy.abs(null @ u).max() < 1e-9 * numpy.abs(u).max()
    assert u == pytest.approx(expected, rel=1e-9, abs=1e-12)
    # the command line gives the same inputs
    import json

    at = ",".join(f"{k}={v}" for k, v in BUCHNER_POSE.items())
    result = run_cli("forces", "buchner", "--at", at, "--torque",
                     ",".join(str(t) for t in BUCHNER_TAU), "--format", "json")
    assert result.exit_code == 0, result.output
    min_norm = json.loads(result.stdout)["min_norm"]
    assert [min_norm[name] for name in network.inputs] == pytest.approx(expected, rel=1e-9)


def test_controllability_certificate_checks_by_substitution():
    numeric = example1_at(0.3)
    verdict = controllability(numeric)
    assert verdict.controllable and verdict.reason is None
    c = numpy.array(verdict.certificate)
    assert numpy.abs(numeric.G @ c).max() < 1e-9
    assert (numeric.Q_c @ c).min() >= 1 - 1e-9


def test_bounds_can_make_the_torque_infeasible():
    numeric = example1_at(0.3)
    result = force_distribution(numeric, [0.05], bounds=[(0, 1), (0, 1)])
    assert result.nonnegative is None  # F2 would need 3.97 N
    assert result.min_norm == pytest.approx(force_distribution(numeric, [0.05]).min_norm)


@pytest.mark.parametrize("paths, reason", [
    (("a*q1", "b*q1"), "no tendon crosses joint 2 (its row of G is zero)"),
    (("a*q1 + a*q2", "b*q1 + b*q2"), "G does not have full row rank: some torques cannot be "
                                     "produced at all"),
])
def test_controllability_fails_for_a_joint_no_tendon_can_drive(paths, reason):
    text = TWO_TENDONS.replace("L1PATH", paths[0]).replace("L2PATH", paths[1])
    numeric = numeric_network(actuator_torques(network(text)), {"q1": 0, "q2": 0})
    verdict = controllability(numeric)
    assert (verdict.controllable, verdict.reason) == (False, reason)


def test_controllability_fails_with_more_joints_than_tendons():
    text = TWO_TENDONS.replace("L1PATH", "a*q1").replace("L2PATH", "b*q2") \
        .replace("configuration: [q1, q2]", "configuration: [q1, q2, q3]")
    numeric = numeric_network(actuator_torques(network(text)), {"q1": 0, "q2": 0, "q3": 0})
    assert controllability(numeric).reason == "more degrees of freedom (3) than actuators (2)"


def test_controllability_fails_when_both_tendons_pull_the_same_way():
    text = TWO_TENDONS.replace("configuration: [q1, q2]", "configuration: [q1]") \
        .replace("L1PATH", "a*q1").replace("L2PATH", "b*q1")
    numeric = numeric_network(actuator_torques(network(text)), {"q1": 0})
    verdict = controllability(numeric)
    assert not verdict.controllable and verdict.certificate is None
    assert verdict.reason == ("no input in ker G pulls every cable taut: the tendons' sign "
                              "pattern cannot be balanced")
    # and a torque that needs one of them to push is infeasible with taut cables
    G = numeric.G[0]
    assert force_distribution(numeric, [-1.0 if G[0] > 0 else 1.0]).nonnegative is None
    assert force_distribution(numeric, [1.0 if G[0] > 0 else -1.0]).nonnegative is not None


AT = "theta=0.3,R1=0.01,R2=0.012,R2p=0.001,K=2000,L1=0.3,L2=0.3"


def run_cli(*args):
    from click.testing import CliRunner

    from fingerlike_cli.cli import main

    return CliRunner().invoke(main, list(args))


def test_forces_command_json_contract():
    import json

    result = run_cli("forces", "example1", "--at", AT, "--torque", "0.05", "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert set(data) >= {"min_norm", "nonnegative", "cable_tensions", "controllable", "certificate"}
    assert data["nonnegative"] == pytest.approx({"F1": 0.0, "F2": 0.05 / 0.0126})
    assert data["controllable"] is True
    bounded = run_cli("forces", "example1", "--at", AT, "--torque", "0.05", "--bounds", "F2=0:1",
                      "--format", "json")
    assert json.loads(bounded.stdout)["nonnegative"] is None


@pytest.mark.parametrize("args, code", [
    (["--at", AT, "--torque", "0.05,1"], 2),       # one torque per configuration variable
    (["--at", AT, "--torque", "0.05", "--bounds", "F9=0:1"], 2),
    (["--at", AT, "--torque", "x"], 2),
    (["--at", "theta=0.3", "--torque", "0.05"], 1),  # no value for R1...: names them
])
def test_forces_command_errors(args, code):
    result = run_cli("forces", "example1", *args)
    assert result.exit_code == code, result.output
    assert "Traceback" not in result.output


@pytest.mark.parametrize("args, message", [
    (["--torque", "1e400"], "`1e400` is too large for a double (at most about 1.8e308): `1e400`"),
    (["--torque", "0.05", "--bounds", "F1=nan:nan"], "unknown name `nan`"),
    (["--torque", "0.05", "--bounds", "F1=5:1"], "the bounds of `F1` must have low <= high, "
                                                 "not `5:1`"),
    (["--torque", "0.05", "--bounds", "F1=0:1e999"], "the number `1e999` is too large to work with"),
    (["--torque", "0.05", "--bounds", "F1=0:1e309"], "a bound of `F1` is too large for a double"),
])
def test_numbers_no_double_holds_are_usage_errors(args, message):
    result = run_cli("forces", "example1", "--at", AT, *args)
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output


def test_bounds_may_leave_a_side_open():
    from fingerlike_cli.core.numeric import parse_bounds

    assert parse_bounds("F1=:5, F2=0:", ["F1", "F2"]) == [(None, 5.0), (0.0, None)]
    assert parse_bounds("F2=pi/2:pi", ["F1", "F2"]) == [(None, None), (1.5707963267948966,
                                                                       3.141592653589793)]


def test_numeric_buchner_finger_shows_what_section_4_4_reports():
    """Minimum-norm forces ask muscles to push; taut cables need a several-fold range."""
    torques = api.solve("buchner")
    largest_min_norm, largest_taut, pushing, cases = 0.0, 0.0, 0, 0
    for s in numpy.linspace(0, 1, 11):  # from extended to flexed (φ < 0 is flexion)
        pose = {"phi1": -0.8 * s, "phi2": -1.2 * s, "phi3": -0.6 * s}
        numeric = numeric_network(torques, {k: sympy.Rational(str(round(v, 6)))
                                            for k, v in pose.items()})
        assert controllability(numeric).controllable
        for tau in ([-0.03, -0.02, -0.01], [0.01, 0.005, 0.002], [-0.02, 0.005, -0.003]):
            result = force_distribution(numeric, tau)
            assert result.nonnegative is not None
            assert numeric.G @ numpy.array(result.nonnegative) + numeric.S == pytest.approx(tau)
            assert min(result.cable_tensions.values()) >= 0
            cases += 1
            pushing += min(result.min_norm) < 0
            largest_min_norm = max(largest_min_norm, max(abs(v) for v in result.min_norm))
            largest_taut = max(largest_taut, max(result.nonnegative))
    assert pushing == cases  # some muscle pushes in every minimum-norm solution here
    assert largest_taut >= 3 * largest_min_norm  # measured 4.7x (the memo: about 10x)

def test_as_many_tendons_as_joints_is_told_as_such():
    # G = diag(a, -b) is invertible: ker G = {0}, so no internal tension exists at all;
    # the reason is the count of tendons, not their sign pattern
    text = TWO_TENDONS.replace("L1PATH", "a*q1").replace("L2PATH", "-b*q2")
    numeric = numeric_network(actuator_torques(network(text)), {"q1": 0, "q2": 0})
    assert numpy.linalg.matrix_rank(numeric.G) == 2
    verdict = controllability(numeric)
    assert (verdict.controllable, verdict.certificate) == (False, None)
    assert verdict.reason == ("2 actuators for 2 joints: with as many as joints, the only "
                              "input making no torque is zero, so no cable can be kept taut; "
                              "2 joints need at least 3 tendons")


def random_linear_program(rng):
    """A small LP like section 4.4's: up to 6 variables, free, boxed or nonnegative,
    inequality and equality rows, some zeros in the matrix, a cost or none."""
    n, m_ub, m_eq = int(rng.integers(1, 7)), int(rng.integers(0, 6)), int(rng.integers(0, 4))
    A_ub, A_eq = rng.normal(size=(m_ub, n)), rng.normal(size=(m_eq, n))
    A_ub[rng.random(A_ub.shape) < 0.2] = 0.0
    c = rng.normal(size=n) if rng.random() < 0.6 else numpy.zeros(n)
    lower, upper = [(numpy.full(n, -numpy.inf), numpy.full(n, numpy.inf)),
                    (-numpy.ones(n), numpy.ones(n)),
                    (numpy.zeros(n), numpy.full(n, numpy.inf))][int(rng.integers(0, 3))]
    return c, A_ub, rng.normal(size=m_ub), A_eq, rng.normal(size=m_eq), lower, upper


def test_the_reused_highs_model_answers_as_scipy_linprog():
    """One HiGHS instance for every LP gives scipy's linprog(method="highs") answers: the
    same verdict, the same optimum, a point within the constraints; with the same HiGHS
    inside both, the very same point (a zero cost has many optimal points)."""
    import highspy
    from scipy.optimize import linprog
    from scipy.optimize._highspy import _core as scipy_highs

    from fingerlike_cli.analyses.linear_programs import LinearPrograms

    same_highs = highspy._Highs().version() == scipy_highs._Highs().version()
    solver, rng, solved = LinearPrograms(), numpy.random.default_rng(15), 0
    for _ in range(400):
        c, A_ub, b_ub, A_eq, b_eq, lower, upper = random_linear_program(rng)
        bounds = [(None if numpy.isinf(lo) else lo, None if numpy.isinf(hi) else hi)
                  for lo, hi in zip(lower, upper)]
        theirs = linprog(c, A_ub=A_ub if len(A_ub) else None, b_ub=b_ub if len(A_ub) else None,
                         A_eq=A_eq if len(A_eq) else None, b_eq=b_eq if len(A_eq) else None,
                         bounds=bounds, method="highs")
        ours = solver.solve(c, A_ub, b_ub, A_eq, b_eq, lower, upper)
        assert (ours.status == 0) == (theirs.status == 0)
        if ours.status != 0:
            continue
        solved += 1
        assert ours.fun == pytest.approx(theirs.fun, rel=1e-9, abs=1e-9)
        assert (A_ub @ ours.x <= b_ub + 1e-7).all() and numpy.allclose(A_eq @ ours.x, b_eq)
        assert (lower - 1e-9 <= ours.x).all() and (ours.x <= upper + 1e-9).all()
        if same_highs:
            assert numpy.array_equal(ours.x, theirs.x) and ours.fun == theirs.fun
    assert solved > 100  # enough of them feasible and bounded to mean something


def least_norm_by_enumeration(A_ub, b_ub, A_eq, b_eq, lower, upper):
    """min ½‖x‖² by trying every set of inequalities as equalities: the optimum is the
    least-norm point of its active set, so it is the smallest feasible one of those points
    (None when none is feasible).  Exponential, independent of HiGHS and of any KKT test."""
    import itertools

    n = A_ub.shape[1] if A_ub.size else len(lower)
    finite_lower, finite_upper = numpy.isfinite(lower), numpy.isfinite(upper)
    C = numpy.vstack([A_ub.reshape(-1, n), -numpy.eye(n)[finite_lower], numpy.eye(n)[finite_upper]])
    d = numpy.concatenate([b_ub, -lower[finite_lower], upper[finite_upper]])
    best = None  # random rows: more than n − len(A_eq) active ones have no common point
    for size in range(min(len(C), n - len(b_eq)) + 1):
        for rows in itertools.combinations(range(len(C)), size):
            E = numpy.vstack([A_eq.reshape(-1, n), C[list(rows)]])
            e = numpy.concatenate([b_eq, d[list(rows)]])
            x = numpy.linalg.pinv(E) @ e if len(E) else numpy.zeros(n)
            if len(E) and numpy.abs(E @ x - e).max() > 1e-9:
                continue  # dependent rows with no common point
            if (C @ x <= d + 1e-9).all() and (best is None or x @ x < best @ best - 1e-15):
                best = x
    return best


def test_least_norm_is_the_enumerated_optimum_and_a_wrong_guess_is_not_taken():
    """LinearPrograms.least_norm (HiGHS's QP, made exact on its active set; or the previous
    problem's active set when its KKT test passes) against every active set tried, on
    random problems shaped like the force distribution's.  Consecutive problems share a
    shape, so the remembered active set is tried on problems it does not fit: only the
    KKT test stands between it and a wrong answer."""
    from fingerlike_cli.analyses.linear_programs import LinearPrograms

    solver, rng = LinearPrograms(), numpy.random.default_rng(16)
    feasible = warm_wrong = 0
    for _ in range(300):
        n = 5
        A_ub, A_eq = rng.normal(size=(5, n)), rng.normal(size=(3, n))
        b_ub, b_eq = rng.normal(size=5), rng.normal(size=3)
        lower, upper = [(numpy.full(n, -numpy.inf), numpy.full(n, numpy.inf)),
                        (numpy.full(n, -2.0), numpy.full(n, 2.0))][int(rng.integers(0, 2))]
        guess = solver._active.get((n, 5, 3, (*numpy.isfinite(lower), *numpy.isfinite(upper))))
        ours = solver.least_norm(A_ub, b_ub, A_eq, b_eq, lower, upper)
        expected = least_norm_by_enumeration(A_ub, b_ub, A_eq, b_eq, lower, upper)
        assert (ours.status == 0) == (expected is not None)
        if expected is None:
            continue
        feasible += 1
        assert ours.x == pytest.approx(expected, rel=1e-7, abs=1e-9)
        assert ours.fun == pytest.approx(0.5 * expected @ expected, rel=1e-7, abs=1e-12)
        slack = A_ub @ expected - b_ub
        if guess is not None and not numpy.array_equal(
                numpy.sort(guess[guess < 5]), numpy.flatnonzero(slack > -1e-9)):
            warm_wrong += 1  # the remembered set was not this problem's: it had to be refused
    assert feasible > 50 and warm_wrong > 20


@pytest.mark.parametrize("case", ["a bound repeats a row", "a fixed variable", "large rows",
                                  "a stray HiGHS point"])
def test_least_norm_is_exact_where_rows_repeat_scale_or_highs_stops_off(case):
    """The cases a review found: dependent active rows (a cable row −u ≤ 0 and the bound
    u ≥ 0; lower = upper) must still give the exact KKT point and a remembered active set;
    a row of length 1e4 must not pass a wrong-signed multiplier; and where HiGHS's QP
    stops 1e-4 off its active set the point is mended to the exact optimum."""
    from fingerlike_cli.analyses.linear_programs import LinearPrograms

    inf = numpy.inf
    problems = {  # A_ub, b_ub, A_eq, b_eq, lower, upper, the optimum
        "a bound repeats a row": (-numpy.eye(2), numpy.zeros(2), numpy.array([[1.0, -1.0]]),
                                  numpy.array([-1.0]), numpy.zeros(2), numpy.full(2, inf),
                                  [0.0, 1.0]),
        "a fixed variable": (numpy.zeros((0, 2)), numpy.zeros(0), numpy.array([[1.0, 1.0]]),
                             numpy.array([1.0]), numpy.array([0.5, -inf]),
                             numpy.array([0.5, inf]), [0.5, 0.5]),
        "large rows": (numpy.array([[0.0, -1e4]]), numpy.array([-1e4 * -1e-5]),
                       numpy.array([[1.0, 0.0]]), numpy.array([10.0]), numpy.full(2, -inf),
                       numpy.full(2, inf), [10.0, 0.0]),
        "a stray HiGHS point": (
            numpy.array([[1.98501359, 0.78107817, -0.06496827],
                         [-0.98800926, 0.35043837, 1.67943642]]),
            numpy.array([0.79974252, -1.06453262]), numpy.zeros((0, 3)), numpy.zeros(0),
            numpy.array([-inf, -0.90179944, -inf]), numpy.full(3, inf), None),
    }
    *problem, optimum = problems[case]
    if optimum is None:
        optimum = least_norm_by_enumeration(*problem)
    solver = LinearPrograms()
    for _ in range(2):  # cold, then warm from the remembered active set
        result = solver.least_norm(*problem)
        assert result.status == 0
        assert result.x == pytest.approx(optimum, rel=1e-12, abs=1e-14)
        assert len(solver._active) == 1


def test_least_norm_refuses_a_nan_problem_warm_or_cold():
    from fingerlike_cli.analyses.linear_programs import LinearPrograms

    inf, solver = numpy.inf, LinearPrograms()

    def problem(target):
        return (numpy.array([[-1.0, 0.0]]), numpy.array([-1.0]), numpy.array([[1.0, 1.0]]),
                numpy.array([target]), numpy.full(2, -inf), numpy.full(2, inf))

    assert solver.least_norm(*problem(3.0)).x == pytest.approx([1.5, 1.5])
    assert solver.least_norm(*problem(numpy.nan)).status != 0  # warm
    assert LinearPrograms().least_norm(*problem(numpy.nan)).status != 0  # cold
