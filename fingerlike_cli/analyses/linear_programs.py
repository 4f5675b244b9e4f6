"""Many small linear programs on one HiGHS instance (the LPs of section 4.4's analyses).

``scipy.optimize.linprog(method="highs")`` sets HiGHS up anew on every call: it checks
its arguments, builds a sparse matrix and passes every option through a checker, which
for the workspace's 729 and the motion's 603 LPs of a handful of variables costs as
much as HiGHS's solve itself (and importing ``scipy.optimize`` costs more than all the
`design` LPs).  :class:`LinearPrograms` keeps one HiGHS instance with its options set
once and hands it each problem as linprog does (the rows A_ub then A_eq, the matrix
column by column without its zeros, presolve on, dual simplex), so HiGHS solves every
problem from scratch and gives linprog's answer; the answer is then checked against the
constraints with linprog's tolerance.  ``tests/analyses/test_analysis.py`` compares the
two on random problems.

The same instance solves the least-norm problems of the force distribution
(:meth:`LinearPrograms.least_norm`, section 4.4's taut-cable inputs) as convex QPs with
HiGHS's active-set QP solver; the answer is then made exact for the active set it ends
with (the least-norm solution of those constraints as equalities, by NumPy) and checked
against the KKT conditions.  This replaces SciPy's SLSQP from the LP's point, which
cost half of `trajectory`'s run, with its import.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import EvaluationError

CHECK_TOLERANCE = 10 * 1e-9 ** 0.5  # scipy's check of a solution: sqrt(tol) * 10, tol 1e-9
# every HiGHS run is bounded: the problems here have a handful of rows and columns and take
# tens of iterations; one holding 1e12-N torques (a CSV's 1e-9 s steps) ran for ever in its
# QP.  Past the limit the run is a ProgramLimitError; the time limit is a backstop only
ITERATION_LIMIT = 100_000  # simplex, QP and interior-point iterations of one run
TIME_LIMIT = 60.0  # seconds of one run


class ProgramLimitError(EvaluationError):
    """HiGHS stopped a problem at its iteration or time limit; unlocated until a caller
    says where (:meth:`at`: the sample of a motion, the grid point, the configuration)."""

    def __init__(self, message: str, location=None, what: str | None = None):
        from ..errors import Diagnostic

        super().__init__(Diagnostic(location, f"{what}: {message}" if what else message,
                                    code="lp-limit", notes=(
            "the numbers are likely out of scale (a motion too fast: torques of 1e12 N m); "
            "check the input that led here",)))
        self.message = message  # without the where

    def at(self, location, what: str) -> ProgramLimitError:
        """The error located at ``location``, its message saying ``what`` stuck (in place
        of where a caller further in located it)."""
        return ProgramLimitError(self.message, location, what)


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
    unbounded, 4 otherwise (linprog's codes).  A run that reaches ITERATION_LIMIT or
    TIME_LIMIT (read when the instance is made) is a :class:`ProgramLimitError`: it
    decides nothing, so it is neither infeasible nor an answer.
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
                            ("highs_debug_level", 0), ("time_limit", float(TIME_LIMIT)),
                            *((f"{kind}_iteration_limit", int(ITERATION_LIMIT))
                              for kind in ("simplex", "qp", "ipm"))):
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
        guess = self._active.pop(shape, None)
        if guess is not None:
            exact = inequalities.kkt_point(A_eq, b_eq, guess)
            if exact is not None:
                self._active[shape] = guess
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
        for tolerance in ACTIVE_TOLERANCES:
            active = inequalities.active_at(result.x, tolerance)
            exact = inequalities.kkt_point(A_eq, b_eq, active, repairs=REPAIRS)
            if exact is not None:
                self._active[shape] = inequalities.active_at(exact, ACTIVE_TOLERANCES[0])
                return LinearProgramResult(0, exact, 0.5 * float(exact @ exact))
        return result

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
        if status.name in ("kIterationLimit", "kTimeLimit"):
            kind = "QP" if isinstance(model, highspy.HighsModel) else "LP"
            raise ProgramLimitError(f"HiGHS stopped its {kind} at the limit of "
                                    f"{ITERATION_LIMIT} iterations or {TIME_LIMIT:g} s, "
                                    "without an answer")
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


ACTIVE_TOLERANCES = (1e-9, 1e-7, 1e-5, 1e-3)  # relative: how close to its bound a row at
# HiGHS's point must be to be taken as active, tried in turn (its QP may stop a little off)
KKT_TOLERANCE = 1e-9  # relative: how far a KKT point may miss a constraint or a multiplier's sign
REPAIRS = 8  # mends of the active set found at HiGHS's point (one row dropped or added each)
INDEPENDENT = 1e-10  # a unit row closer than this to the span of the rows before it is dependent


class _Inequalities:
    """Every inequality of a least-norm problem as rows of C x ≤ d, each scaled to unit
    length (so that multipliers compare in one unit): A_ub's, then the finite lower
    bounds (−x_i ≤ −l_i), then the finite upper ones.  ``kept`` says which bounds are
    finite (so that problems of the same shape have the same rows); ``empty`` marks rows
    no variable enters (0 ≤ d), which are checked but never active."""

    def __init__(self, A_ub, b_ub, lower, upper):
        import numpy

        n = len(lower)
        lower, upper = numpy.asarray(lower, dtype=float), numpy.asarray(upper, dtype=float)
        finite_lower, finite_upper = numpy.isfinite(lower), numpy.isfinite(upper)
        identity = numpy.eye(n)
        self.C, self.d, self.empty = _unit_rows(
            numpy.vstack([numpy.reshape(A_ub, (-1, n)), -identity[finite_lower],
                          identity[finite_upper]]),
            numpy.concatenate([numpy.asarray(b_ub, dtype=float), -lower[finite_lower],
                               upper[finite_upper]]))
        self.kept = (*finite_lower, *finite_upper)

    def active_at(self, x, tolerance: float):
        """The rows within ``tolerance`` (relative) of their bound at ``x``."""
        import numpy

        scale = (1 + numpy.abs(x).max(initial=0)) * (1 + numpy.abs(self.d))
        return numpy.flatnonzero((self.C @ x >= self.d - tolerance * scale) & ~self.empty)

    def kkt_point(self, A_eq, b_eq, active, repairs: int = 0):
        """The least-norm x with A_eq x = b_eq and the ``active`` rows as equalities, if it
        is the QP's optimum (finite, feasible, multipliers ≥ 0), else None; with
        ``repairs``, up to that many times the active set is mended first (the row with the
        most negative multiplier dropped, or else the most violated row added).

        With E x = e the independent ones of those equalities (a row in the span of the
        rows before it, a bound that repeats a cable's row, say, is dropped: its
        multiplier is 0), x = Eᵀy where E Eᵀ y = e; stationarity of
        ½‖x‖² + μ·(A_eq x − b_eq) + λ·(C_A x − d_A) gives x = −Eᵀ(μ, λ), so λ = −y on the
        active rows must be ≥ 0.  Every active row, dropped or not, must hold as an equality.
        """
        import numpy

        n = self.C.shape[1]
        A, b, empty = _unit_rows(numpy.reshape(A_eq, (-1, n)), numpy.asarray(b_eq, dtype=float))
        equalities = numpy.flatnonzero(~empty)
        active = list(active)
        for _ in range(repairs + 1):
            E = numpy.vstack([A[equalities], self.C[active]])
            e = numpy.concatenate([b[equalities], self.d[active]])
            keep = _independent(E)
            x, y = numpy.zeros(n), numpy.zeros(0)
            if len(keep):
                try:
                    y = numpy.linalg.solve(E[keep] @ E[keep].T, e[keep])
                except numpy.linalg.LinAlgError:
                    return None
                x = E[keep].T @ y
            if not numpy.isfinite(x).all():
                return None
            tol = KKT_TOLERANCE * (1 + numpy.abs(x).max(initial=0))
            if (numpy.abs(E @ x - e) > tol * (1 + numpy.abs(e))).any() or \
                    (numpy.abs(A @ x - b) > tol * (1 + numpy.abs(b))).any():
                return None  # the equalities have no common point
            wrong = [(y[k], active[row - len(equalities)]) for k, row in enumerate(keep)
                     if row >= len(equalities) and y[k] > tol]
            violation = self.C @ x - self.d - tol * (1 + numpy.abs(self.d))
            if not wrong and not (violation > 0).any():
                return x
            if wrong:
                active.remove(max(wrong)[1])
            else:
                active.append(int(numpy.argmax(violation)))
        return None


def _unit_rows(M, v):
    """(M, v) with every nonzero row of M and its entry of v divided by the row's length,
    and which rows are zero."""
    import numpy

    lengths = numpy.linalg.norm(M, axis=1)
    empty = lengths == 0
    lengths = numpy.where(empty, 1.0, lengths)
    return M / lengths[:, None], v / lengths, empty


def _independent(E) -> list:
    """The rows of E (unit rows) not in the span of the rows kept before them, in order
    (Gram–Schmidt)."""
    import numpy

    basis, keep = [], []
    for k, row in enumerate(E):
        rest = row - sum((q @ row) * q for q in basis) if basis else row
        size = numpy.linalg.norm(rest)
        if size > INDEPENDENT:
            basis.append(rest / size)
            keep.append(k)
    return keep


# HiGHS's model status -> linprog's status (scipy's _highs_to_scipy_status_message)
_STATUS = {"kModelError": 2, "kInfeasible": 2, "kUnbounded": 3, "kIterationLimit": 1,
           "kTimeLimit": 1}
