"""Section 4.4's analyses of a network with nonlinear laws, from Newton's solutions.

A nonlinear network's G depends on the load, so `design` maps the network linearized
at each point's solution (:func:`local_networks`), and the force distribution (minimum
norm, equation 8, and the taut answer) becomes a nonlinear program solved by SQP from
the linearized network's answer (:class:`NonlinearForces`, :func:`force_distribution_at`),
whose answers are local minima and say so (:data:`LOCAL_NOTE`).  The solve at a point is
:mod:`~fingerlike_cli.solver.nonlinear`'s; the affine problems are :mod:`analysis`'s.
"""

from __future__ import annotations

from ..errors import NetworkError
from ..solver.nonlinear import NewtonSystem, symbolic_torques
from ..solver.torques import network_tableau

FTOL = 1e-12  # SLSQP's goal for ½‖u‖², relative to 1 + its value at the start: past the
# rounding of the network's solves its line search only fails, after many more of them


def local_networks(network, exact: dict, inputs: dict):
    """``points -> [NumericNetwork or None, ...]``: the network linearized at its solution
    for each configuration in ``points`` (N, n_θ) and the fixed ``inputs`` (name ->
    number, missing ones 0): the local G = ∂τ/∂u, S = τ − G u, and the cable tensions
    f_c = P_c + Q_c u with Q_c = ∂f_c/∂u there.  For `design` on a network with
    nonlinear laws, whose G depends on the load.  None where Newton's method fails (or
    its answer cannot be trusted); the system is compiled once, parameters from
    ``exact`` and the file.
    """
    import numpy

    from .analysis import NumericNetwork

    system = NewtonSystem(network_tableau(network), exact)
    cables = tuple(b.name for b in network.branches if b.cable)
    u = numpy.array([float(inputs.get(name, 0)) for name in network.inputs])
    shape = (len(network.configuration), len(u))

    def networks(points):
        found = []
        for point in numpy.atleast_2d(numpy.asarray(points, dtype=float)):
            try:
                solution = system.solve(dict(zip(network.configuration, map(float, point))),
                                        dict(zip(network.inputs, map(float, u))))
            except NetworkError:
                found.append(None)
                continue
            Q = numpy.array([solution.f_u[c] for c in cables], dtype=float) \
                .reshape(len(cables), len(u))
            tensions = numpy.array([solution.f[c] for c in cables], dtype=float)
            found.append(NumericNetwork(numpy.array(solution.G, dtype=float).reshape(shape),
                                        numpy.array(solution.S, dtype=float), cables,
                                        tensions - Q @ u, Q))
        return found

    return networks


# -- forces: inputs that make a torque, as a nonlinear program -------------------------

LOCAL_NOTE = ("nonlinear laws: these inputs are local minima of ½‖u‖² found by SQP from the "
              "linearized network's answer (along a motion, from the sample before's); "
              "another may be smaller, none found does not prove there is none, and the "
              "controllability verdict is the linearized network's")


def force_distribution_at(network, exact: dict, torque, bounds=None, linearized=None):
    """Inputs making ``torque`` at ``exact`` (θ, parameters) for a network with nonlinear
    laws (:class:`NonlinearForces`, started from the linearized network's answer;
    ``linearized``: its :func:`symbolic_torques`, when the caller has them)."""
    from .analysis import force_distribution, numeric_network

    linearized = linearized or symbolic_torques(network)
    linear = force_distribution(numeric_network(linearized, exact), torque, bounds)
    result, _, _ = NonlinearForces(network, exact).solve({}, torque, linear, bounds)
    return result


class NonlinearForces:
    """Section 4.4's force distribution for a network with nonlinear laws, at any θ.

    min ½‖u‖² s.t. τ(θ, u) = τ* (and every cable tension f_c(θ, u) ≥ 0 for the taut
    answer), by SLSQP from the linearized network's answer, with τ, G = ∂τ/∂u, f_c and
    ∂f_c/∂u from Newton's method.  The answers are local minima (the result's ``note``
    says so).  A point where the solve cannot be trusted counts as infeasible; the
    answers are solved again and checked against the torque and the cables.
    """

    def __init__(self, network, exact: dict, tolerance: float = 1e-7):
        self.network, self.tolerance = network, tolerance
        self.system = NewtonSystem(network_tableau(network), exact)
        self.cables = tuple(b.name for b in network.branches if b.cable)
        self._last = None  # the last point solved: where the next solve starts, if unique

    def _point(self, configuration, u):
        """The network solved at θ = ``configuration`` and inputs ``u`` (None if it cannot
        be), by Newton's method from the last point solved when the network's solution is
        proved unique (:mod:`uniqueness`: any start that converges finds the same one, and
        the SQP's iterates, like a motion's samples, lie close together), else, and when
        that start fails, from the linearized network."""
        inputs = dict(zip(self.network.inputs, map(float, u)))
        if self._last is not None and self.system.monotone:
            try:
                self._last = self.system.solve(configuration, inputs, self._last.unknowns)
                return self._last
            except NetworkError:
                pass
        try:
            self._last = self.system.solve(configuration, inputs)
        except NetworkError:
            return None
        return self._last

    def solve(self, configuration: dict, torque, linear, bounds=None, previous=None):
        """(ForceDistribution, point at min_norm, point at nonnegative) at θ =
        ``configuration`` (names; missing ones as given when built); ``linear``: the
        linearized network's ForceDistribution there.  The points, and the answers, are
        None when not found (no inputs the SQP finds make the torque: a tendon pushed
        slack); ``bounds`` bound the taut answer only.
        ``previous``: the ForceDistribution this gave at a neighbouring θ (the sample
        before, along a motion), whose answers, where found, are the SQP's starts instead
        of the linearized network's: they are nearer, so fewer iterations (and solves of
        the network) reach the same tolerance."""
        import numpy
        from scipy.optimize import minimize

        from .analysis import ForceDistribution, taut_rounded

        target = numpy.asarray(torque, dtype=float)
        scale = 1 + numpy.abs(target).max(initial=0)
        cache: dict = {}
        cables = self.cables

        def at(u):
            key = tuple(numpy.round(u, 15))
            if key not in cache:
                cache[key] = self._point(configuration, u)
            return cache[key]

        def value(u, get, size, bad):
            point = at(u)
            return numpy.full(size, bad) if point is None else numpy.array(get(point), dtype=float)

        gap = (lambda u: value(u, lambda p: numpy.array(p.tau) - target, len(target), 1e6),
               lambda u: value(u, lambda p: p.G, (len(target), len(u)), 0.0))
        taut = (lambda u: value(u, lambda p: [p.f[c] for c in cables], len(cables), -1e6),
                lambda u: value(u, lambda p: [p.f_u[c] for c in cables], (len(cables), len(u)), 0.0))

        def search(start, with_cables):
            """SQP from ``start``; the bounds, like the cables, only for the taut answer
            (equation 8's minimum norm is unbounded, as for an affine network)."""
            constraints = [{"type": "eq", "fun": gap[0], "jac": gap[1]}]
            if with_cables and cables:
                constraints.append({"type": "ineq", "fun": taut[0], "jac": taut[1]})
            start = numpy.asarray(start, dtype=float)
            u = minimize(lambda u: 0.5 * u @ u, start, jac=lambda u: u,
                         constraints=constraints, method="SLSQP",
                         bounds=bounds if bounds and with_cables else None,
                         options={"maxiter": 200,
                                  "ftol": FTOL * (1 + 0.5 * float(start @ start))}).x
            point = at(u)
            good = point is not None and \
                numpy.abs(numpy.array(point.tau) - target).max() <= self.tolerance * scale and \
                not (with_cables and cables and
                     min(point.f[c] for c in cables) < -self.tolerance * scale)
            return ([float(v) for v in u], point) if good else (None, point)

        starts = [linear.min_norm,
                  linear.nonnegative if linear.nonnegative is not None else linear.min_norm]
        if previous is not None:
            starts = [mine if mine is not None and numpy.all(numpy.isfinite(mine)) else start
                      for mine, start in zip((previous.min_norm, previous.nonnegative), starts)]
        min_norm, low = search(starts[0], False)
        nonnegative, point = search(starts[1], True)
        if min_norm is None and nonnegative is not None:  # the taut answer makes the
            min_norm, low = search(nonnegative, False)  # torque: a start that can reach it
        shown = point if nonnegative is not None else low  # the tensions at min_norm when
        tensions = {c: float(shown.f[c]) for c in cables} if shown is not None else {}  # infeasible
        if nonnegative is not None:  # what the check let below zero is round-off
            nonnegative = [float(v) for v in taut_rounded(nonnegative, self.tolerance * scale)]
            tensions = dict(zip(tensions, map(float, taut_rounded(list(tensions.values()),
                                                                  self.tolerance * scale))))
        return (ForceDistribution(min_norm, nonnegative, tensions, linear.controllable,
                                  LOCAL_NOTE), low, point if nonnegative is not None else None)
