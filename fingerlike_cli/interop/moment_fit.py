"""Polynomial route lengths fitted to lengths and moment arms, and how good the fit is.

A tendon whose length has no closed form here (it wraps geoms, or its joints are not
a planar chain) gets a polynomial ℓ(θ) of total degree N in the configuration
variables, fitted by linear least squares to sampled lengths L(q) and moment arms
∂L/∂q together: the moment arms fix every coefficient but the constant, the lengths
fix the constant.  G = −∂ℓ/∂θ is then a polynomial of degree N − 1.

:func:`fit` returns the coefficients; :func:`arm_errors` measures the fitted moment
arms against others (poses not used in the fit): RMS and largest error, absolute and
as a fraction of the tendon's largest moment arm.  :func:`find_jump` looks along
each joint for a place where the moment arm (or the length) changes faster than a
smooth path allows, which is where a path flips to the other side of a wrapping
geom.  NumPy only; the samples come from :mod:`mujoco_model`, or from a table of
measured moment arms (:func:`read_arms`, a CSV file as cadaver studies publish them,
fitted to its moment arms alone: ``fit(q, None, arms, N)``, the constant 0).

A fit's memory and time grow with its least-squares matrix, rows × monomials
(:func:`design_entries`), not with the data's size alone: 100 000 rows of 6 joints
at degree 6 would be 5·10⁸ entries, 4 GB a copy.  MAX_DESIGN_ENTRIES bounds it;
the callers check it first (:func:`most_rows`) and say how to stay within it.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from ..core.printing import counted


# entries of one fit's least-squares matrix (rows × monomials): 80 MB a copy, and lstsq
# makes a few; 10⁷ entries fit in about 0.4 GB and 3 s (6 joints, degree 6, 1800 rows)
MAX_DESIGN_ENTRIES = 10_000_000


def coefficient_count(n: int, degree: int) -> int:
    """How many monomials of total degree ≤ ``degree`` ``n`` variables have: C(n + N, N)."""
    return math.comb(n + degree, degree)


def design_entries(rows: int, n: int, degree: int, lengths: bool = True) -> int:
    """Entries of the least-squares matrix of a fit to ``rows`` poses over ``n`` joints:
    a row per moment arm (and per length, with ``lengths``) by a column per coefficient
    (the constant's only with lengths)."""
    m = coefficient_count(n, degree)
    return rows * (n + 1) * m if lengths else rows * n * (m - 1)


def most_rows(n: int, degree: int, lengths: bool = True) -> int:
    """The most poses a fit may use within MAX_DESIGN_ENTRIES (0: not even one)."""
    return MAX_DESIGN_ENTRIES // max(1, design_entries(1, n, degree, lengths))


def monomials(n: int, degree: int) -> list:
    """Exponent tuples of every monomial of total degree ≤ ``degree`` in ``n`` variables,
    constant first, then by degree (within one, the exponents in descending order)."""
    found = []
    for total in range(degree + 1):  # each monomial once: C(n + N, N) of them, not (N + 1)^n
        for factors in itertools.combinations_with_replacement(range(n), total):
            exponents = [0] * n
            for j in factors:
                exponents[j] += 1
            found.append(tuple(exponents))
    return sorted(found, key=lambda e: (sum(e), [-x for x in e]))


def _design(q, exponents):
    """Rows of the monomials at ``q`` (k, n) and of their derivatives (k, n, m)."""
    import numpy as np

    q = np.asarray(q, dtype=float)
    k, n = q.shape
    values = np.ones((k, len(exponents)))
    slopes = np.zeros((k, n, len(exponents)))
    for m, e in enumerate(exponents):
        values[:, m] = np.prod(q ** np.array(e), axis=1)
        for j in range(n):
            if e[j]:
                lowered = np.array(e)
                lowered[j] -= 1
                slopes[:, j, m] = e[j] * np.prod(q ** lowered, axis=1)
    return values, slopes


def fit(q, lengths, arms, degree: int):
    """Coefficients (one per :func:`monomials` entry) fitting ``lengths`` (k,) and ``arms``
    (k, n) at the poses ``q`` (k, n) in the least-squares sense.

    ``lengths`` None fits the moment arms alone: the constant, which they do not
    fix, is 0.  Coefficients the data do not determine (joints moved one at a time
    leave the cross terms free) get the least-squares solution of least norm;
    :func:`undetermined` counts them.
    """
    exponents, solution, _ = _solve(q, lengths, arms, degree)
    return exponents, solution


def undetermined(q, arms, degree: int) -> int:
    """How many combinations of the non-constant coefficients moment arms at ``q`` leave free."""
    return _solve(q, None, arms, degree)[2]


def _solve(q, lengths, arms, degree):
    import numpy as np

    k, n = np.asarray(q).shape
    if design_entries(k, n, degree, lengths is not None) > MAX_DESIGN_ENTRIES:  # the callers check
        raise ValueError(f"a fit of {k} poses over {n} joints at degree {degree} is past "
                         f"MAX_DESIGN_ENTRIES")
    exponents = monomials(n, degree)
    values, slopes = _design(q, exponents)
    k, n, m = slopes.shape
    rows = [slopes.reshape(k * n, m)]
    target = [np.asarray(arms, float).reshape(k * n)]
    if lengths is not None:
        rows.insert(0, values)
        target.insert(0, np.asarray(lengths, float))
    else:  # no constant: its column of moment arms is zero
        rows = [rows[0][:, 1:]]
    matrix, target = np.vstack(rows), np.concatenate(target)
    scale = np.linalg.norm(matrix, axis=0)
    scale[scale == 0] = 1.0
    solution, _, rank, _ = np.linalg.lstsq(matrix / scale, target, rcond=None)
    solution = solution / scale
    if lengths is None:
        solution = np.concatenate([[0.0], solution])
    return exponents, solution, matrix.shape[1] - int(rank)


def fitted_arms(exponents, coefficients, q):
    """∂ℓ/∂q of the polynomial at the poses ``q``: (k, n)."""
    _, slopes = _design(q, exponents)
    return slopes @ coefficients


@dataclass(frozen=True)
class ArmErrors:
    """Moment-arm errors of a fit on poses it was not fitted to (m, m/rad for a slide)."""

    rms: float
    largest: float
    largest_arm: float  # the tendon's largest |moment arm| on those poses
    poses: int
    sample: str = "held-out poses"  # what the poses are: "held-out rows", ...

    @property
    def rms_fraction(self) -> float:
        return self.rms / self.largest_arm if self.largest_arm > 0 else 0.0

    @property
    def largest_fraction(self) -> float:
        return self.largest / self.largest_arm if self.largest_arm > 0 else 0.0

    def text(self) -> str:
        return (f"moment-arm error on {self.poses} {self.sample}: RMS {self.rms * 1e3:.3g} mm "
                f"({100 * self.rms_fraction:.2f}% of its largest moment arm, "
                f"{self.largest_arm * 1e3:.3g} mm), largest {self.largest * 1e3:.3g} mm "
                f"({100 * self.largest_fraction:.2f}%)")


def arm_errors(predicted, measured, sample: str = "held-out poses") -> ArmErrors:
    """Errors of ``predicted`` moment arms against ``measured`` ones, both (k, n)."""
    import numpy as np

    predicted, measured = np.asarray(predicted, float), np.asarray(measured, float)
    error = predicted - measured
    return ArmErrors(float(np.sqrt(np.mean(error ** 2))), float(np.max(np.abs(error))),
                     float(np.max(np.abs(measured))), int(measured.shape[0]), sample)


JUMP_STEPS = 200  # samples along each joint's range
JUMP_FRACTION = 0.25  # a moment arm that changes by a quarter of its largest in one step


def find_jump(sample, ranges, others):
    """Where a tendon's path jumps: (joint index, pose before, pose after) or None.

    ``sample(poses)`` returns (lengths (k,), arms (k, n)); ``ranges`` the (low, high)
    of each joint; ``others`` the poses (rows) at which each joint is swept over its
    range with the others fixed.  A step of 1/JUMP_STEPS of the range in which the
    moment arm changes by more than JUMP_FRACTION of the largest one, or the length
    changes by more than the moment arms on either side allow, is a jump.
    """
    import numpy as np

    for base in others:
        for j, (low, high) in enumerate(ranges):
            poses = np.repeat(np.asarray(base, float)[None, :], JUMP_STEPS + 1, axis=0)
            poses[:, j] = np.linspace(low, high, JUMP_STEPS + 1)
            lengths, arms = sample(poses)
            largest = np.max(np.abs(arms))
            if largest == 0:
                continue
            step = (high - low) / JUMP_STEPS
            arm_change = np.abs(np.diff(arms[:, j]))
            allowed = 2 * step * np.maximum(np.abs(arms[:-1, j]), np.abs(arms[1:, j])) + \
                1e-3 * largest * step
            bad = np.flatnonzero((arm_change > JUMP_FRACTION * largest) |
                                 (np.abs(np.diff(lengths)) > allowed))
            if bad.size:
                k = int(bad[0])
                return j, poses[k], poses[k + 1]
    return None


def polynomial_text(exponents, coefficients, names, digits: int = 10) -> str:
    """The polynomial as a network file's expression, coefficients to ``digits`` figures."""
    terms = []
    for e, c in zip(exponents, coefficients):
        if c == 0:
            continue
        factors = [f"{names[j]}" + (f"**{p}" if p > 1 else "") for j, p in enumerate(e) if p]
        number = f"{abs(c):.{digits}g}"
        if "e" in number:  # the parser reads 1.5e-05; keep the text plain all the same
            number = f"{abs(c):.{digits + 6}f}".rstrip("0").rstrip(".")
        if number == "0":  # below the plain text's last digit
            continue
        body = "*".join([number] + factors)
        terms.append(("- " if c < 0 else "+ ") + body)
    if not terms:
        return "0"
    text = " ".join(terms)
    return text[2:] if text.startswith("+ ") else "-" + text[2:]


# -- measured moment arms: a CSV file ------------------------------------------------

MAX_ANGLE = 2 * math.pi  # rad: beyond it an angle is in degrees
MAX_ARM = 1.0  # m: beyond it a moment arm is in mm


@dataclass(frozen=True, eq=False)  # eq=False: numpy arrays have no truth value
class MeasuredArms:
    """A table of measured moment arms: ``arms[i, t, j]`` = ∂L_t/∂θ_j at ``angles[i]``."""

    path: str
    header_line: int
    lines: tuple  # the file's line number of each row
    angles: object  # (k, n), rad
    arms: object  # (k, tendons, n), m


def arm_column(tendon: str, joint: str, joints) -> str:
    """The header of tendon's moment arm at joint: ``T`` over one joint, else ``T@J``."""
    return tendon if len(joints) == 1 else f"{tendon}@{joint}"


def read_arms(path, joints, tendons) -> MeasuredArms:
    """Measured moment arms from a CSV file: a header row naming each joint's angle
    column (rad) and each tendon's moment-arm column at each joint (m, ∂L/∂θ as
    MuJoCo's: see :func:`arm_column`), in any order, then one row a pose.

    Bounded as trajectories are (:mod:`trajectory`'s MAX_CSV_BYTES and MAX_ROWS);
    blank lines and lines starting with ``#`` are skipped.  Every problem is a
    located :class:`NetworkError` (``path:line:col``); those of the header, then all
    of the rows', are reported together.
    """
    import numpy as np

    from ..errors import DiagnosticSink, NetworkError, SourceLocation, did_you_mean
    from ..analyses.trajectory import MAX_ROWS, csv_cells

    path, joints, tendons = str(path), list(joints), list(tendons)
    wanted = {j: ("angle", i) for i, j in enumerate(joints)}
    for t, tendon in enumerate(tendons):
        for i, joint in enumerate(joints):
            wanted[arm_column(tendon, joint, joints)] = ("arm", t, i)
    shown = ",".join(wanted)
    lines = _table_lines(path)
    if not lines:
        raise NetworkError(_located(SourceLocation(path, 1, 1), "the moment-arm file is empty: "
                                    f"expected a header row `{shown}`", "empty"))
    if len(lines) - 1 > MAX_ROWS:
        raise NetworkError(_located(SourceLocation(path, lines[MAX_ROWS + 1][0], 1),
                                    f"more than {MAX_ROWS} data rows", "too-many-rows"))
    sink = DiagnosticSink()
    header_line, header = lines[0][0], csv_cells(path, lines[0][0], lines[0][1])
    meaning = []
    for col, cell in header:
        where = SourceLocation(path, header_line, col)
        if cell not in wanted:
            sink.error(where, f"unknown column `{cell}`: the columns are {shown}"
                       + did_you_mean(cell, list(wanted)), code="unknown-column")
        elif wanted[cell] in meaning:
            sink.error(where, f"the column `{cell}` is given twice", code="duplicate-column")
        meaning.append(wanted.get(cell))
    for name, role in wanted.items():
        if role not in meaning:
            sink.error(SourceLocation(path, header_line, 1), f"the header has no column `{name}`",
                       code="missing-column")
    sink.raise_if_errors()
    angles = np.zeros((len(lines) - 1, len(joints)))
    arms = np.zeros((len(lines) - 1, len(tendons), len(joints)))
    for row, (number, text) in enumerate(lines[1:]):
        cells = csv_cells(path, number, text)
        if len(cells) != len(header):
            col = cells[len(header)][0] if len(cells) > len(header) else len(text) + 1
            sink.error(SourceLocation(path, number, col), f"this row has "
                       f"{counted(len(cells), 'cell')}, the header {len(header)}", code="cell-count")
            continue
        for role, (col, cell) in zip(meaning, cells):
            value = _arm_value(sink, SourceLocation(path, number, col), cell, role[0])
            if role[0] == "angle":
                angles[row, role[1]] = value
            else:
                arms[row, role[1], role[2]] = value
    sink.raise_if_errors()
    return MeasuredArms(path, header_line, tuple(n for n, _ in lines[1:]), angles, arms)


def _table_lines(path: str) -> list:
    """(line number, text) of the table's lines that are not blank or comments."""
    from ..core.files import read_text
    from ..analyses.trajectory import MAX_CSV_BYTES

    text = read_text(path, MAX_CSV_BYTES, "moment-arm")
    return [(number, line.rstrip("\r")) for number, line in enumerate(text.split("\n"), 1)
            if line.strip() and not line.lstrip().startswith("#")]


def table_header(path) -> tuple:
    """(its line, the names of its columns) of a moment-arm table's header row."""
    from ..analyses.trajectory import csv_cells

    lines = _table_lines(str(path))
    if not lines:
        return 1, []
    return lines[0][0], [cell for _, cell in csv_cells(str(path), *lines[0])]


def _arm_value(sink, where, cell: str, kind: str) -> float:
    """One cell's number (0 after reporting why it is not one)."""
    from ..analyses.trajectory import csv_number

    try:
        value = csv_number(cell)  # as a network file writes numbers: not 1_0, nor ١٢ or １２
    except ValueError as exc:
        sink.error(where, str(exc), code="not-a-number")
        return 0.0
    limit, what = (MAX_ANGLE, "angles are in rad (not degrees?)") if kind == "angle" else \
        (MAX_ARM, "moment arms are in m (not mm?)")
    if not abs(value) <= limit:  # nan and inf too
        sink.error(where, f"`{cell}` is not a finite number" if not math.isfinite(value) else
                   f"`{cell}` is larger than {limit:.4g} in magnitude: {what}", code="out-of-range")
        return 0.0
    return value


def _located(location, message, code):
    from ..errors import Diagnostic

    return Diagnostic(location, message, code=code)
