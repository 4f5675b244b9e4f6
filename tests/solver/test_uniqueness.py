"""Global uniqueness of a nonlinear network's solution (fingerlike_cli.solver.uniqueness).

The statement is Duffin's argument (Tellegen's theorem for the difference of two
solutions, every law a source or nondecreasing in its own x and f).  Checked here:
the proof of φ' ≥ 0 on the laws it must accept and refuse; a monotone network solved
from many random starts (by ``scipy.optimize.root`` on the tableau's residuals) never
gives another solution, while a network with a law that is not monotone has two
solutions at one (θ, u), found from two starts, and is said only locally unique; a
controlled source also leaves the statement local.
"""

from __future__ import annotations

import numpy
import pytest
import sympy
from scipy.optimize import root

from fingerlike_cli import api
from fingerlike_cli.network.branch_types import tendon_force
from fingerlike_cli.solver.uniqueness import _nonnegative_everywhere

from helpers.nonlinear import series

X = sympy.Dummy("x", real=True)


@pytest.mark.parametrize("slope, proved", [
    (sympy.diff(tendon_force(X - 0.002, 1000, sympy.Rational(1, 2000)), X), True),
    (3 * sympy.exp(X / 5), True),  # an exponential law's slope
    (sympy.Integer(0), True),
    (2 * X, False),  # negative for x < 0
    (sympy.Piecewise((1, X < 0), (1 - X, X < 2), (0, True)), False),  # −1 just below 2
    (sympy.Piecewise((1, X < 0), (1 - X / 2, X < 2), (0, True)), True),  # 0 at 2, not below
    (sympy.Piecewise((1, X < 0), (2, X < 1)), False),  # undefined beyond 1
    (X ** 2, True),
    ((X - 1) ** 2 - 1 + 1, True),
    (X ** 2 - 2 * X + 1, False),  # (x − 1)² ≥ 0, but not proved this way: it stays local
])
def test_the_slope_proof_accepts_and_refuses_what_it_should(slope, proved):
    assert _nonnegative_everywhere(slope, X) is proved


def test_a_monotone_network_has_no_other_solution_from_any_start(hood):
    """The nonlinear hood (tendons and an exponential band): said unique, and 40 random
    starts of a root finder on its residuals find its solution or nothing else."""
    system = api.newton_system(str(hood))
    theta, u = [0.1, -0.2], [5.0, 1.0]
    point = system.solve({"q1": theta[0], "q2": theta[1]}, {"F1": u[0], "F2": u[1]})
    assert point.uniqueness.startswith("unique: every law is an independent source")
    layout = system.tableau.layout
    reference = numpy.array([point.e[n] for n in layout.nodes]
                            + [point.x[b] / system.tableau.scales.get(b, 1) for b in layout.branches]
                            + [point.f[b] * system.tableau.scales.get(b, 1) for b in layout.branches])
    rng, found = numpy.random.default_rng(7), 0
    for _ in range(40):
        start = reference + rng.normal(scale=0.02, size=reference.size) * (1 + abs(reference))
        sol = root(lambda z: system.residual(z, theta, u), start, method="hybr", tol=1e-14)
        if sol.success and numpy.abs(system.residual(sol.x, theta, u)).max() < 1e-9:
            found += 1
            assert sol.x == pytest.approx(reference, rel=1e-6, abs=1e-9)
    assert found >= 10  # enough starts converged to mean something


CUBIC = ', law: "f() == K*(x()**3/d**2 - x())"'  # decreasing on |x| < d/√3: not monotone


def test_a_law_that_is_not_monotone_is_only_locally_unique_and_has_two_solutions(tmp_path):
    """f = K(x³/d² − x) carries a small force at three stretches: Newton's method from
    the linearized network finds one and says it is only locally unique; a root finder
    started beyond d finds another solution of the same (θ, u)."""
    system = api.newton_system(series(tmp_path, "law", CUBIC))
    point = system.solve({"q": 0.1}, {"F": 0.05})
    assert point.uniqueness.startswith("locally unique")
    layout = system.tableau.layout
    reference = numpy.array([point.e[n] for n in layout.nodes]
                            + [point.x[b] for b in layout.branches]
                            + [point.f[b] for b in layout.branches])
    # a start at the far root of K(x³/d² − x) = f, the rest as Newton's method found it
    K, d, f = 1000.0, 0.001, point.f["element"]
    far = max(r.real for r in numpy.roots([K / d ** 2, 0, -K, -f]) if abs(r.imag) < 1e-12)
    start = reference.copy()
    start[layout.x_column("element")] = far
    sol = root(lambda z: system.residual(z, [0.1], [0.05]), start, method="hybr", tol=1e-14)
    assert numpy.abs(system.residual(sol.x, [0.1], [0.05])).max() < 1e-10, sol.message
    other = sol.x[layout.x_column("element")]
    assert abs(other - point.x["element"]) > 1e-4  # another solution: the local statement was right


def test_a_tendon_in_series_is_unique_and_a_controlled_source_leaves_it_local(tmp_path):
    tendon = api.newton_system(series(tmp_path, "tendon", ", stiffness: K, toe_length: d"))
    assert tendon.solve({"q": 0.1}, {"F": 2}).uniqueness.startswith("unique: every law")
    controlled = api.newton_system(series(
        tmp_path, "law", ', law: "f() == K*d*(exp(x()/d) - 1) + f(muscle)/2"'))
    assert controlled.monotone is None
    assert controlled.solve({"q": 0.1}, {"F": 2}).uniqueness.startswith("locally unique")
