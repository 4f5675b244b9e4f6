"""Joint-space trajectories θ(t), θ̇(t), θ̈(t), the input of inverse dynamics.

This module owns trajectories: the analytic flex-then-extend motion of the
memo (figure 7: at rest and fully extended at t = 0, flexed at t = T/2, back
and at rest at t = T), given on the command line as ``--trajectory
flex-extend:duration=1,phi1=-1.2``, and measured joint angles read from a CSV
file.  Both come with velocities and accelerations: exact for the analytic
one, estimated from the samples by a smoothing spline for measured data.

numpy and scipy are imported inside the functions, so importing this module
(and the package) stays cheap.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass

from ..errors import DiagnosticSink, NetworkError, SourceLocation, UsageError, did_you_mean
from ..core.printing import counted

MIN_ROWS = 5  # data rows of a CSV trajectory
MAX_ROWS = 100_000  # as many as the analytic trajectory's samples: each is three small QPs
MAX_CSV_BYTES = 10_000_000  # 100 bytes a row is room for about eight joints
MAX_CSV_MAGNITUDE = 1e6  # s or rad: beyond it a value is a unit mistake, and ±5 % overflows
DEFAULT_DURATION = 1.0  # s, the memo's motion (section 4.4)
DEFAULT_SAMPLES = 201
MAX_SAMPLES = 100_000  # of the analytic trajectory (each sample is three small QPs)
MAX_SEGMENTS = 200  # knot intervals of the smoothing spline (cost grows as their cube)
TIME_COLUMNS = ("t", "time")
MIN_STEP_SPACINGS = 2 ** 20  # a CSV's time step, in spacings of the doubles at its times


class TrajectoryError(UsageError):
    """A malformed ``--trajectory`` (a usage error, exit code 2)."""

    def __init__(self, message: str):
        super().__init__(message, "--trajectory")


@dataclass(frozen=True, eq=False)  # eq=False: numpy arrays have no truth value
class Trajectory:
    """Samples of a motion: ``angles[i, j]`` is joint ``names[j]`` at ``time[i]`` (radians, s)."""

    names: tuple
    time: object  # numpy array (N,)
    angles: object  # numpy arrays (N, n): θ, θ̇, θ̈
    velocities: object
    accelerations: object
    source: str  # "cosine flex-extend, 1 s" or the CSV file's path
    locations: tuple | None = None  # a CSV's SourceLocation of each sample's row

    def __post_init__(self):
        import numpy

        object.__setattr__(self, "names", tuple(self.names))
        shapes = {"time": (-1,), "angles": (-1, len(self.names)),
                  "velocities": (-1, len(self.names)), "accelerations": (-1, len(self.names))}
        for field, shape in shapes.items():
            array = numpy.array(getattr(self, field), dtype=float)  # a copy: frozen all the way down
            if array.ndim != len(shape) or array.shape[1:] != shape[1:] or len(array) != len(self.time):
                raise ValueError(f"{field} must have shape (N{', n' if len(shape) == 2 else ''}) with "
                                 f"N = {counted(len(self.time), 'sample')} and n = "
                                 f"{counted(len(self.names), 'joint')}, "
                                 f"not {array.shape}")
            array.setflags(write=False)
            object.__setattr__(self, field, array)


def flex_extend(names, amplitudes, duration=DEFAULT_DURATION, samples=DEFAULT_SAMPLES,
                start=None) -> Trajectory:
    """θ(t) = start + A·(1 − cos 2πt/T)/2 per joint, sampled at linspace(0, T, samples).

    θ̇ = A·π/T·sin(2πt/T) and θ̈ = A·2π²/T²·cos(2πt/T) are exact: the motion
    starts and ends at rest, reaching start + A at t = T/2.
    """
    import numpy

    names = tuple(names)
    if not duration > 0 or not math.isfinite(duration):
        raise TrajectoryError(f"the duration must be a positive number of seconds, not {duration:g}")
    if not (math.isfinite(samples) and samples == int(samples) and 3 <= samples <= MAX_SAMPLES):
        raise TrajectoryError(f"samples must be a whole number from 3 to {MAX_SAMPLES}, not {samples:g}")
    amplitude = numpy.asarray(amplitudes, dtype=float)
    offset = numpy.zeros(len(names)) if start is None else numpy.asarray(start, dtype=float)
    if amplitude.shape != (len(names),) or offset.shape != (len(names),):
        raise ValueError(f"one amplitude and one start angle per joint ({len(names)}) are needed")
    t = numpy.linspace(0.0, duration, int(samples))
    phase = 2 * numpy.pi * t[:, None] / duration
    with numpy.errstate(over="ignore", invalid="ignore"):
        motion = (offset + amplitude * (1 - numpy.cos(phase)) / 2,
                  amplitude * numpy.pi / duration * numpy.sin(phase),
                  amplitude * (2 * numpy.pi ** 2 / duration) / duration * numpy.cos(phase))
    if not all(numpy.isfinite(part).all() for part in motion):
        raise TrajectoryError(f"a flex-extend over {duration:g} s with these amplitudes is too "
                              "fast or too large for floating point")
    return Trajectory(names, t, *motion, f"cosine flex-extend, {duration:g} s")


def parse_spec(text: str, names, default_amplitudes) -> Trajectory:
    """``flex-extend`` or ``flex-extend:duration=1,samples=101,phi1=-1.2`` -> its :class:`Trajectory`.

    ``default_amplitudes`` (a sequence aligned with ``names``, or a mapping)
    gives the amplitude of each joint not in the text; None means it must be given.
    """
    from ..core.numeric import AssignmentError, _real_number, key_values

    names = tuple(names)
    if default_amplitudes is None:
        default_amplitudes = [None] * len(names)
    if not isinstance(default_amplitudes, Mapping):
        default_amplitudes = dict(zip(names, default_amplitudes))
    kind, _, rest = text.strip().partition(":")
    if kind.strip() != "flex-extend":
        raise TrajectoryError(f"unknown trajectory `{kind.strip()}`: the analytic trajectory is "
                              f"`flex-extend[:key=value,...]`{did_you_mean(kind.strip(), ['flex-extend'])}")
    keys = ("duration", "samples") + names
    values = {}
    try:
        pairs = key_values(rest, "key=value")
    except AssignmentError as exc:
        raise TrajectoryError(str(exc)) from None
    for key, value in pairs:
        if key not in keys:
            raise TrajectoryError(f"unknown key `{key}` in --trajectory: the keys are "
                                  f"{', '.join(keys)}{did_you_mean(key, keys)}")
        try:
            number = _real_number(value, "--trajectory", f"the value of `{key}`",
                                  f"the value of `{key}` must be a real number")
        except AssignmentError as exc:
            raise TrajectoryError(str(exc)) from None
        if key == "samples" and not number.is_integer:
            raise TrajectoryError(f"samples must be a whole number, not `{value}`")
        values[key] = float(number)  # finite: _real_number refuses what no double holds
    amplitudes = []
    for name in names:
        amplitude = values.get(name, default_amplitudes.get(name))
        if amplitude is None:
            raise TrajectoryError(f"no amplitude for `{name}`: give it as "
                                  f"--trajectory flex-extend:{name}=...")
        amplitudes.append(float(amplitude))
    return flex_extend(names, amplitudes, values.get("duration", DEFAULT_DURATION),
                       values.get("samples", DEFAULT_SAMPLES))


def load_trajectory(argument: str, names, default_amplitudes) -> Trajectory:
    """``--trajectory``: a CSV file (an existing file, or any name ending in .csv) or a SPEC."""
    from pathlib import Path

    from ..core.resources import is_file

    if Path(argument).suffix.lower() == ".csv" or is_file(argument):
        return load_csv(argument, names)
    return parse_spec(argument, names, default_amplitudes)


def load_csv(path, names) -> Trajectory:
    """Measured angles from a CSV file ``t,<name>,...`` (radians; any column order).

    Every problem is a located :class:`NetworkError` (``path:line:col`` of the
    offending cell, the column being where its text starts); all problems of
    the header, then all of the rows, are reported together.  Blank lines and
    lines starting with ``#`` are skipped.  Velocities and accelerations come
    from a smoothing spline (:func:`_smoothing_spline`); the angles too, so that
    the three are one consistent motion (they differ from the file's by its noise).
    """
    path, names = str(path), tuple(names)
    from ..core.files import read_text

    lines = _csv_lines(path, read_text(path, MAX_CSV_BYTES, "trajectory"), names)
    header_line, header = lines[0]
    column_of = _header_columns(path, header_line, header, names)
    rows = _data_rows(path, lines, len(header), column_of[None])
    return _fitted(path, header_line, names, rows, column_of,
                   tuple(SourceLocation(path, n, 1) for n, _ in lines[1:]))


def _csv_lines(path: str, text: str, names) -> list:
    """(line number, cells) of the lines that are not blank or comments: the header
    first; at least the header and at most MAX_ROWS data rows."""
    lines = []
    for number, line in enumerate(text.split("\n"), start=1):
        if line.strip() and not line.lstrip().startswith("#"):
            lines.append((number, csv_cells(path, number, line.rstrip("\r"))))
    if not lines:
        raise NetworkError(_diagnostic(SourceLocation(path, 1, 1), "the trajectory file is empty: "
                                       f"expected a header row `t,{','.join(names)}`", "empty"))
    if len(lines) - 1 > MAX_ROWS:
        raise NetworkError(_diagnostic(SourceLocation(path, lines[MAX_ROWS + 1][0], 1),
                                       f"more than {MAX_ROWS} data rows: resample the motion "
                                       f"(every row is solved for its forces)", "too-many-rows"))
    return lines


def csv_cells(path: str, number: int, line: str) -> list:
    """[(1-based column where the cell's text starts, text without blanks or quotes)] of
    line ``number``.  The csv module splits it (``"`` is not special to it: a quoted
    cell is one between two commas, its quotes removed here); the columns are counted
    on the line, each cell starting one past the comma before it."""
    import csv

    try:
        parts = next(csv.reader([line], quoting=csv.QUOTE_NONE))
    except csv.Error as exc:  # a carriage return inside the line, a cell over 128 KiB
        cr = line.find("\r")
        message = ("a carriage return inside the line: lines must end in LF or CRLF"
                   if cr >= 0 else f"this line is not CSV: {exc}")
        raise NetworkError(_diagnostic(SourceLocation(path, number, cr + 1 if cr >= 0 else 1),
                                       message, "not-csv")) from None
    cells, start = [], 0
    for part in parts:
        stripped = part.strip()
        if len(stripped) >= 2 and stripped[0] == stripped[-1] == '"':  # a spreadsheet's "phi1"
            stripped = stripped[1:-1].strip()
        cells.append((start + len(part) - len(part.lstrip()) + 1, stripped))
        start += len(part) + 1
    return cells


def _header_columns(path: str, line: int, header, names) -> dict:
    """name (None for the time) -> index of its column: the time column and every
    configuration variable, once, nothing else."""
    sink = DiagnosticSink()
    # a configuration variable named `t` or `time` leaves the time the other name
    time_names = tuple(c for c in TIME_COLUMNS if c not in names)
    if not time_names:
        raise NetworkError(_diagnostic(SourceLocation(path, line, 1), "the configuration "
                                       "variables `t` and `time` leave no name for the time "
                                       "column", "missing-column"))
    shown = " (or ".join(time_names) + ")" * (len(time_names) - 1)
    column_of = {}
    for index, (col, cell) in enumerate(header):
        name = None if cell in time_names else cell
        where = SourceLocation(path, line, col)
        if name in column_of:
            sink.error(where, f"the column `{cell}` is given twice", code="duplicate-column")
        elif name is not None and name not in names:
            sink.error(where, f"unknown column `{cell}`: the columns are {shown} and "
                       f"{', '.join(names)}{did_you_mean(cell, time_names + names)}",
                       code="unknown-column")
        column_of.setdefault(name, index)
    for name in (None,) + names:
        if name not in column_of:
            what = f"no time column `{time_names[0]}`" + (f" (or `{time_names[1]}`)" if
                                                          len(time_names) > 1 else "") \
                if name is None else f"no column `{name}`"
            sink.error(SourceLocation(path, line, 1), f"the header has {what}",
                       code="missing-column")
    sink.raise_if_errors()
    return column_of


def _data_rows(path: str, lines, width: int, time_index: int) -> list:
    """The values of the data rows: numbers, finite, ``width`` of them a row, the time
    (cell ``time_index``) strictly increasing; at least MIN_ROWS rows."""
    sink = DiagnosticSink()
    rows, previous = [], None  # previous: (time, line) of the last row with a valid time
    for line, cells in lines[1:]:
        if len(cells) != width:
            col = cells[width][0] if len(cells) > width else cells[-1][0] + len(cells[-1][1])
            sink.error(SourceLocation(path, line, col), f"this row has {len(cells)} cells, the "
                       f"header {width}", code="cell-count")
            continue
        row = [_number(sink, SourceLocation(path, line, col), cell) for col, cell in cells]
        t = row[time_index]
        if t is not None:
            col, cell = cells[time_index]
            if previous is not None and t <= previous[0]:
                sink.error(SourceLocation(path, line, col), f"the time {cell} is not after "
                           f"{previous[0]:g} (line {previous[1]}): time must increase strictly",
                           code="time-not-increasing")
            elif previous is not None and t - previous[0] < shortest_step(t, previous[0]):
                sink.error(SourceLocation(path, line, col), f"the time {cell} is only "
                           f"{t - previous[0]:.3g} s after {previous[0]!r} (line {previous[1]}): "
                           f"times near {max(abs(t), abs(previous[0])):g} s resolve steps of "
                           f"{shortest_step(t, previous[0]):.3g} s or more; count the times "
                           "from the motion's start, or resample it", code="time-step-too-small")
            previous = (t, line)
        rows.append(row)
    header_line = lines[0][0]
    count = len(lines) - 1
    if count < MIN_ROWS:
        sink.error(SourceLocation(path, header_line, 1), f"only {count} data row"
                   f"{'s' if count != 1 else ''}: at least {MIN_ROWS} are needed to estimate "
                   "velocities and accelerations", code="too-few-rows")
    sink.raise_if_errors()
    return rows


_DECIMAL = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")
_NOT_FINITE = re.compile(r"[+-]?(?:inf|infinity|nan)\Z", re.IGNORECASE)


def csv_number(cell: str) -> float:
    """The number a CSV cell holds, written as numbers are in network files: ASCII digits,
    an optional point and exponent (``inf`` and ``nan`` too: the caller refuses them as
    not finite).  ``float`` alone would read ``1_0`` as 10 and the Arabic-Indic or
    fullwidth digits ``١٢``, ``１２`` as 12; they are a ValueError saying why."""
    if _DECIMAL.match(cell) or _NOT_FINITE.match(cell):
        return float(cell)
    if not cell:
        raise ValueError("the cell is empty: expected a number")
    if any(c.isdigit() and not c.isascii() for c in cell):
        raise ValueError(f"`{cell}` is not a number: write its digits as ASCII 0-9")
    if "_" in cell and _DECIMAL.match(cell.replace("_", "")):
        raise ValueError(f"`{cell}` is not a number: digits are not grouped with `_` "
                         f"(write `{cell.replace('_', '')}`)")
    raise ValueError(f"`{cell}` is not a number")


def shortest_step(t: float, before: float) -> float:
    """The shortest time step from ``before`` to ``t`` that their doubles resolve: 2^20 of
    their spacing there, so the step is known to 1e-6 of itself (at t ≈ 1e6 s, 1.2e-4 s).
    A step of a few spacings (1e-9 s at 1e6 s) is mostly rounding: velocities and
    accelerations from it are noise of 1e16 rad/s², and HiGHS never finished the forces."""
    return MIN_STEP_SPACINGS * math.ulp(max(abs(t), abs(before)))


def _number(sink: DiagnosticSink, where: SourceLocation, cell: str):
    """The value of one cell, or None after reporting why it has none."""
    try:
        value = csv_number(cell)
    except ValueError as exc:
        sink.error(where, str(exc), code="not-a-number")
        return None
    if not math.isfinite(value):
        sink.error(where, f"`{cell}` is not a finite number", code="not-finite")
        return None
    if abs(value) > MAX_CSV_MAGNITUDE:
        sink.error(where, f"`{cell}` is larger than {MAX_CSV_MAGNITUDE:g} in magnitude: times "
                   "are in s and angles in rad", code="too-large")
        return None
    return value


def _fitted(path: str, header_line: int, names, rows, column_of, locations) -> Trajectory:
    """The trajectory through the rows' samples, θ̇ and θ̈ from the smoothing spline."""
    import numpy

    table = numpy.array(rows, dtype=float)
    time = table[:, column_of[None]]
    angles = table[:, [column_of[name] for name in names]]
    with numpy.errstate(all="ignore"):  # huge values overflow: found below, not printed
        smooth, velocities, accelerations = _smoothing_spline(time, angles)
    fitted = [numpy.isfinite(a).all(axis=0) for a in (smooth, velocities, accelerations)]
    unusable = [name for k, name in enumerate(names) if not all(f[k] for f in fitted)]
    if unusable or not numpy.isfinite(time[-1] - time[0]):
        raise NetworkError(_diagnostic(SourceLocation(path, header_line, 1), "the values of "
                                       + (", ".join(f"`{n}`" for n in unusable) or "`t`")
                                       + " are too large to differentiate in floating point",
                                       "not-finite"))
    return Trajectory(names, time, smooth, velocities, accelerations, path, locations)


def _diagnostic(location, message, code):
    from ..errors import Diagnostic

    return Diagnostic(location, message, code=code)


def _smoothing_spline(t, y):
    """θ, θ̇, θ̈ at the times ``t`` from samples ``y`` (N, n): a quintic P-spline, λ by GCV.

    Why this differentiator.  Inverse dynamics needs θ̈, and most of all at the
    ends of a motion that starts from rest with its largest acceleration.  A
    cubic smoothing spline (scipy's ``make_smoothing_spline``) is natural: it
    forces θ̈ = 0 at both ends (100 % error there on the figure-7 motion) and
    its θ̈ is only piecewise linear.  A quintic interpolating spline is exact on
    exact data but turns 1e-4 rad of noise into θ̈ errors larger than θ̈.  So:
    quintic B-splines on uniform knots (extended past the ends, so that the
    coefficients' differences are the spline's derivatives times h³ all the way
    to the ends) fitted by penalised least squares (Eilers & Marx's P-spline),

        min ‖y − Bc‖² + λ‖D₃c‖²,   D₃ the third-difference matrix,

    the discrete form of the quintic smoothing spline's ∫θ‴² penalty (its
    limit for strong smoothing is a parabola, not a line).  λ minimises the
    generalised cross-validation score N·RSS/(N − tr H)² (H the hat matrix),
    chosen per joint from a grid; exact data get λ → 0, a near-interpolation.
    """
    import numpy
    from scipy.interpolate import BSpline
    from scipy.linalg import LinAlgError, cho_factor, cho_solve

    k, n = 5, len(t)
    s = t - t[0]  # times from the start: large clock offsets lose no precision
    segments = max(1, min(MAX_SEGMENTS, (n - 1) // 2))
    inner = numpy.linspace(0.0, s[-1], segments + 1)
    h = inner[1]
    knots = numpy.concatenate([-h * numpy.arange(k, 0, -1), inner, s[-1] + h * numpy.arange(1, k + 1)])
    B = BSpline.design_matrix(s, knots, k).toarray()
    BtB, Bty = B.T @ B, B.T @ y
    D = numpy.diff(numpy.eye(B.shape[1]), 3, axis=0)
    P = D.T @ D
    scale = numpy.trace(BtB) / numpy.trace(P)  # makes the λ grid independent of units
    best_score = numpy.full(y.shape[1], numpy.inf)
    coefficients = numpy.zeros((B.shape[1], y.shape[1]))
    for lam in scale * numpy.logspace(-10, 8, 73):
        try:
            factor = cho_factor(BtB + lam * P)
        except LinAlgError:
            continue
        dof = numpy.trace(cho_solve(factor, BtB))  # tr H, the fit's effective parameters
        if n - dof < 1:
            continue
        c = cho_solve(factor, Bty)
        score = n * ((B @ c - y) ** 2).sum(axis=0) / (n - dof) ** 2
        better = score < best_score
        best_score[better], coefficients[:, better] = score[better], c[:, better]
    coefficients[:, ~numpy.isfinite(best_score)] = numpy.nan  # no λ gave a usable fit
    spline = BSpline(knots, coefficients, k)
    return spline(s), spline(s, nu=1), spline(s, nu=2)
