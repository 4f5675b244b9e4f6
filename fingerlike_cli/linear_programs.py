"""Many small linear programs on one HiGHS instance (the LPs of section 4.4's analyses).

``scipy.optimize.linprog(method="highs")`` sets HiGHS up anew on every call: it checks
its arguments, builds a sparse matrix and passes every option through a checker, which
for the workspace's 729 and the motion's 603 LPs of a handful of variables costs as
much as HiGHS's solve itself (and importing ``scipy.optimize`` costs more than all the
`design` LPs).  :class:`LinearPrograms` keeps one HiGHS instance with its options set
once and hands it each problem as linprog does (the rows A_ub then A_eq, the matrix
column by column without its zeros, presolve on, dual simplex), so HiGHS solves every
problem from scratch and gives linprog's answer; the answer is then checked against the
constraints with linprog's tolerance.  ``tests/test_analysis.py`` compares the two on
random problems.

The same instance solves the least-norm problems of the force distribution
(:meth:`LinearPrograms.least_norm`, section 4.4's taut-cable inputs) as convex QPs with
HiGHS's active-set QP solver; the answer is then made exact for the active set it ends
with (the least-norm solution of those constraints as equalities, by NumPy) and checked
against the KKT conditions.  This replaces SciPy's SLSQP from the LP's point, which
cost half of `trajectory`'s run, with its import.
"""

from __future__ import annotations

from dataclasses import dataclass

CHECK_TOLERANCE = 10 * 1e-9 ** 0.5  # scipy's check of a solution: sqrt(tol) * 10, tol 1e-9


@dataclass(frozen=True)
class LinearProgramResult:
    """linprog's ``status`` (0 solved), ``x`` and ``fun`` (None unless solved)."""

    status: int
    x: object  # numpy array, or None
    fun: float | None


class LinearPrograms:
    """``solve(c, A_ub, b_ub, A_eq, b_eq, lower, upper)``: min c·x subject to
    A_ub x ≤ b_ub, A_eq x = b_eq and lower ≤ x ≤ upper (±inf: unbounded), on one HiGHS.

    Dense NumPy arrays in; A_ub may have no rows.  Status 0 when HiGHS finds an optimum
    that satisfies every constraint within linprog's tolerance; 2 when infeasible, 3 when
    unbounded, 4 otherwise (linprog's codes).
    """

    def __init__(self):
        import highspy

        self._highspy = highspy
        # highspy.Highs prints a banner on stdout when it is made; its base class does not
        self._highs = highspy._Highs()
        self._active = {}  # least_norm: a problem shape -> the last optimal active set
        self._bases = {}  # solve(warm=True): a problem shape -> the last final basis
        for name, value in (("output_flag", False), ("log_to_console", False),
                            ("presolve", "on"), ("simplex_strategy", 1),  # dual simplex
                            ("highs_debug_level", 0)):
            self._highs.setOptionValue(name, value)

    def solve(self, c, A_ub, b_ub, A_eq, b_eq, lower, upper,
              warm: bool = False) -> LinearProgramResult:
        """``warm``: start the dual simplex from the optimal basis of the previous warm
        problem of the same shape, without presolve (the workspace's margins, one LP per
        neighbouring grid point).  The optimum is the same; of several optimal points
        another may be found, so only callers that use the optimal value ask for it."""
        lp, checked = self._program(c, A_ub, b_ub, A_eq, b_eq, lower, upper)
        if not warm:
            return self._run(lp, checked)
        shape = (lp.num_col_, len(b_ub), len(b_eq))
        self._highs.setOptionValue("presolve", "off")
        try:
            return self._run(lp, checked, self._bases, shape)
        finally:
            self._highs.setOptionValue("presolve", "on")

    def least_norm(self, A_ub, b_ub, A_eq, b_eq, lower, upper) -> LinearProgramResult:
        """min ½‖x‖² subject to A_ub x ≤ b_ub, A_eq x = b_eq and lower ≤ x ≤ upper.

        Status and checks as :meth:`solve`'s (``fun`` is ½‖x‖²).  The answer is the
        least-norm point of an active set of constraints taken as equalities, accepted
        only when it satisfies every constraint and its multipliers have the right signs:
        the KKT conditions of this strictly convex QP, so it is the optimum, whichever
        way the active set was found.  First tried is the active set of the previous
        problem of the same shape (along a motion it rarely changes); when that fails,
        HiGHS's QP solver finds the active set.
        """
        import numpy

        highspy = self._highspy
        n = len(lower)
        inequalities = _Inequalities(A_ub, b_ub, lower, upper)
        shape = (n, len(b_ub), len(b_eq), tuple(inequalities.kept))
        guess = self._active.get(shape)
        if guess is not None:
            exact = inequalities.kkt_point(A_eq, b_eq, guess)
            if exact is not None:
                return LinearProgramResult(0, exact, 0.5 * float(exact @ exact))
        lp, checked = self._program(numpy.zeros(n), A_ub, b_ub, A_eq, b_eq, lower, upper)
        hessian = highspy.HighsHessian()
        hessian.dim_, hessian.format_ = n, highspy.HessianFormat.kTriangular
        hessian.start_ = numpy.arange(n + 1, dtype=numpy.int32)
        hessian.index_ = numpy.arange(n, dtype=numpy.int32)
        hessian.value_ = numpy.ones(n)
        model = highspy.HighsModel()
        model.lp_, model.hessian_ = lp, hessian
        result = self._run(model, checked)
        if result.status != 0:
            return result
        active = inequalities.active_at(result.x)
        exact = inequalities.kkt_point(A_eq, b_eq, active)
        if exact is None:
            return result
        self._active[shape] = active
        return LinearProgramResult(0, exact, 0.5 * float(exact @ exact))

    def _program(self, c, A_ub, b_ub, A_eq, b_eq, lower, upper):
        """(the HighsLp, a check of a point against every constraint with linprog's
        tolerance)."""
        import numpy

        highspy = self._highspy
        A = numpy.vstack((A_ub, A_eq))
        lhs = numpy.concatenate((numpy.full(len(b_ub), -numpy.inf), b_eq)).astype(float)
        rhs = numpy.concatenate((b_ub, b_eq)).astype(float)
        # column-wise nonzeros with their row indices ascending, as scipy's csc_array makes them
        columns, rows = numpy.nonzero(A.T)
        lp = highspy.HighsLp()
        lp.num_col_, lp.num_row_ = A.shape[1], A.shape[0]
        lp.a_matrix_.num_col_, lp.a_matrix_.num_row_ = A.shape[1], A.shape[0]
        lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        lp.col_cost_ = numpy.asarray(c, dtype=float)
        lower, upper = numpy.asarray(lower, dtype=float), numpy.asarray(upper, dtype=float)
        lp.col_lower_, lp.col_upper_ = lower, upper
        lp.row_lower_, lp.row_upper_ = lhs, rhs
        lp.a_matrix_.start_ = numpy.searchsorted(columns, numpy.arange(A.shape[1] + 1)) \
            .astype(numpy.int32)
        lp.a_matrix_.index_ = rows.astype(numpy.int32)
        lp.a_matrix_.value_ = A.T[columns, rows]

        def checked(x, row=None) -> bool:
            row = A @ x if row is None else row
            slack, residual = rhs[:len(b_ub)] - row[:len(b_ub)], rhs[len(b_ub):] - row[len(b_ub):]
            tol = CHECK_TOLERANCE
            return not (numpy.isnan(x).any() or numpy.isnan(row).any() or
                        (x < lower - tol).any() or (x > upper + tol).any() or
                        (slack < -tol).any() or (numpy.abs(residual) > tol).any())

        return lp, checked

    def _run(self, model, checked, bases=None, shape=None) -> LinearProgramResult:
        """Pass ``model`` (an LP or a QP) to HiGHS, run it, and check its answer; with
        ``bases``, start from ``bases[shape]`` if there is one and keep the final basis
        there."""
        import numpy

        highspy, highs = self._highspy, self._highs
        if highs.passModel(model) == highspy.HighsStatus.kError:
            return LinearProgramResult(4, None, None)
        if bases is not None and shape in bases:
            highs.setBasis(bases[shape])
        if highs.run() == highspy.HighsStatus.kError:
            return LinearProgramResult(4, None, None)
        status = highs.getModelStatus()
        if bases is not None:
            bases[shape] = highs.getBasis()
        if status != highspy.HighsModelStatus.kOptimal:
            return LinearProgramResult(_STATUS.get(status.name, 4), None, None)
        x = numpy.array(highs.getSolution().col_value)
        fun = highs.getInfo().objective_function_value
        row = numpy.array(highs.getSolution().row_value)
        if numpy.isnan(fun) or not checked(x, row):
            return LinearProgramResult(4, None, None)
        return LinearProgramResult(0, x, fun)


ACTIVE_TOLERANCE = 1e-9  # relative: a constraint this close to its bound is taken as active
KKT_TOLERANCE = 1e-9  # relative: how far a KKT point may miss a constraint or a multiplier's sign


class _Inequalities:
    """Every inequality of a least-norm problem as rows of C x ≤ d: A_ub's, then the
    finite lower bounds (−x_i ≤ −l_i), then the finite upper ones; ``kept`` says which
    bounds are finite (so that problems of the same shape have the same rows)."""

    def __init__(self, A_ub, b_ub, lower, upper):
        import numpy

        n = len(lower)
        lower, upper = numpy.asarray(lower, dtype=float), numpy.asarray(upper, dtype=float)
        finite_lower, finite_upper = numpy.isfinite(lower), numpy.isfinite(upper)
        identity = numpy.eye(n)
        self.C = numpy.vstack([numpy.reshape(A_ub, (-1, n)), -identity[finite_lower],
                               identity[finite_upper]])
        self.d = numpy.concatenate([numpy.asarray(b_ub, dtype=float), -lower[finite_lower],
                                    upper[finite_upper]])
        self.kept = (*finite_lower, *finite_upper)

    def active_at(self, x):
        """The rows within ACTIVE_TOLERANCE of their bound at ``x``."""
        import numpy

        scale = (1 + numpy.abs(x).max(initial=0)) * (1 + numpy.abs(self.d))
        return numpy.flatnonzero(self.C @ x >= self.d - ACTIVE_TOLERANCE * scale)

    def kkt_point(self, A_eq, b_eq, active):
        """The least-norm x with A_eq x = b_eq and the ``active`` rows as equalities, if it
        is the QP's optimum (feasible, multipliers ≥ 0), else None.

        With E x = e those equalities, x = Eᵀy where E Eᵀ y = e; stationarity of
        ½‖x‖² + μ·(A_eq x − b_eq) + λ·(C_A x − d_A) gives x = −Eᵀ(μ, λ), so λ = −y on the
        active rows must be ≥ 0.
        """
        import numpy

        n = self.C.shape[1]
        E = numpy.vstack([numpy.reshape(A_eq, (-1, n)), self.C[active]])
        e = numpy.concatenate([numpy.asarray(b_eq, dtype=float), self.d[active]])
        if not len(E):
            x, y = numpy.zeros(n), numpy.zeros(0)
        else:
            try:
                y = numpy.linalg.solve(E @ E.T, e)
            except numpy.linalg.LinAlgError:  # dependent rows: no unique multipliers here
                return None
            x = E.T @ y
        scale = 1 + numpy.abs(x).max(initial=0)
        tol = KKT_TOLERANCE * scale
        if (y[len(b_eq):] > tol).any() or \
                (numpy.abs(E @ x - e) > tol * (1 + numpy.abs(e))).any() or \
                (self.C @ x > self.d + tol * (1 + numpy.abs(self.d))).any():
            return None
        return x


# HiGHS's model status -> linprog's status (scipy's _highs_to_scipy_status_message)
_STATUS = {"kModelError": 2, "kInfeasible": 2, "kUnbounded": 3, "kIterationLimit": 1,
           "kTimeLimit": 1}
