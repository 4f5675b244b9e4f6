"""Trajectories: the analytic flex-extend motion, --trajectory specs, and measured CSV data.

The analytic derivatives are checked against finite differences of the angles;
the spline's derivatives of CSV data against the exact derivatives of the
cosine motion they were sampled from (exact, noisy, non-uniformly sampled).
"""

import math

import numpy
import pytest

from fingerlike_cli.errors import NetworkError
from fingerlike_cli.analyses.trajectory import (Trajectory, TrajectoryError, flex_extend, load_csv,
                                                parse_spec)

NAMES = ("phi1", "phi2", "phi3")
DEFAULTS = (-1.2, -0.9, -0.6)


def cosine(t, amplitude, duration):
    """θ, θ̇, θ̈ of start-at-zero flex-extend, independently of the module."""
    w = 2 * math.pi / duration
    t = numpy.asarray(t)[:, None]
    a = numpy.asarray(amplitude)[None, :]
    return a * (1 - numpy.cos(w * t)) / 2, a * w / 2 * numpy.sin(w * t), a * w ** 2 / 2 * numpy.cos(w * t)


# --- flex_extend ------------------------------------------------------------------------------

def test_flex_extend_starts_and_ends_at_rest_and_is_flexed_halfway():
    start, amplitude, T = (0.1, -0.2, 0.0), (-1.2, -0.9, -0.6), 0.8
    traj = flex_extend(NAMES, amplitude, duration=T, samples=201, start=start)
    assert traj.names == NAMES and traj.source == "cosine flex-extend, 0.8 s"
    assert traj.time.shape == (201,) and traj.angles.shape == traj.velocities.shape \
        == traj.accelerations.shape == (201, 3)
    assert traj.time == pytest.approx(numpy.linspace(0, T, 201), abs=0)
    assert traj.angles[0] == pytest.approx(start, abs=1e-15)
    assert traj.angles[100] == pytest.approx(numpy.add(start, amplitude), abs=1e-15)  # t = T/2
    assert traj.angles[-1] == pytest.approx(start, abs=1e-15)
    assert traj.velocities[0] == pytest.approx([0, 0, 0], abs=0)
    assert traj.velocities[-1] == pytest.approx([0, 0, 0], abs=1e-14)
    assert traj.accelerations[0] == pytest.approx(numpy.multiply(amplitude, 2 * math.pi ** 2 / T ** 2))
    # the fastest motion is at the quarter points, A·π/T
    assert traj.velocities[50] == pytest.approx(numpy.multiply(amplitude, math.pi / T))


def test_flex_extend_derivatives_are_those_of_its_angles():
    T, n = 1.3, 4001
    traj = flex_extend(("a", "b"), (-1.2, 0.7), duration=T, samples=n)
    h = T / (n - 1)
    th, v, a = traj.angles, traj.velocities, traj.accelerations
    # central differences: error h²/6·θ‴ (relative (2πh/T)²/6 ≈ 4e-7) plus round-off
    velocity_fd = (th[2:] - th[:-2]) / (2 * h)
    acceleration_fd = (th[2:] - 2 * th[1:-1] + th[:-2]) / h ** 2
    assert numpy.abs(velocity_fd - v[1:-1]).max() < 1e-6 * numpy.abs(v).max()
    assert numpy.abs(acceleration_fd - a[1:-1]).max() < 1e-6 * numpy.abs(a).max()
    assert numpy.abs((v[2:] - v[:-2]) / (2 * h) - a[1:-1]).max() < 1e-6 * numpy.abs(a).max()


def test_flex_extend_defaults_and_samples():
    traj = flex_extend(("q",), (1.0,))
    assert len(traj.time) == 201 and traj.time[-1] == 1.0 and traj.angles[0, 0] == 0.0
    assert len(flex_extend(("q",), (1.0,), samples=3).time) == 3


def test_a_trajectory_is_read_only_and_checks_its_shapes():
    traj = flex_extend(("q",), (1.0,))
    with pytest.raises(ValueError):
        traj.angles[0, 0] = 1.0
    with pytest.raises(AttributeError):
        traj.source = "x"
    mine = numpy.zeros((4, 2))
    made = Trajectory(["a", "b"], numpy.arange(4.0), mine, mine, mine, "test")
    mine[0, 0] = 1.0  # the caller's arrays stay writable; the trajectory has its own copies
    assert made.names == ("a", "b") and made.angles[0, 0] == 0.0
    with pytest.raises(ValueError, match=r"velocities must have shape \(N, n\) with N = 4 "
                       r"samples and n = 2 joints, not \(4, 3\)"):
        Trajectory(("a", "b"), numpy.arange(4.0), mine, numpy.zeros((4, 3)), mine, "test")


@pytest.mark.parametrize("kwargs, message", [
    (dict(duration=0), "duration must be a positive"),
    (dict(duration=-1), "duration must be a positive"),
    (dict(samples=2), "samples must be a whole number from 3"),
    (dict(samples=10.5), "samples must be a whole number"),
])
def test_flex_extend_rejects_bad_duration_and_samples(kwargs, message):
    with pytest.raises(TrajectoryError, match=message):
        flex_extend(("q",), (1.0,), **kwargs)


# --- parse_spec -------------------------------------------------------------------------------

def flexed(traj):
    """The angles at t = T/2 (the samples count is odd in these tests)."""
    return traj.angles[len(traj.time) // 2]


def test_spec_alone_takes_the_defaults():
    traj = parse_spec("flex-extend", NAMES, DEFAULTS)
    assert len(traj.time) == 201 and traj.time[-1] == 1.0
    assert flexed(traj) == pytest.approx(DEFAULTS)
    assert traj.source == "cosine flex-extend, 1 s"


def test_spec_overrides_any_subset():
    traj = parse_spec("flex-extend:duration=2,samples=101,phi1=-1.1,phi3=-0.5", NAMES, DEFAULTS)
    assert len(traj.time) == 101 and traj.time[-1] == 2.0
    assert flexed(traj) == pytest.approx([-1.1, -0.9, -0.5])
    assert traj.velocities[25] == pytest.approx(numpy.multiply([-1.1, -0.9, -0.5], math.pi / 2))


def test_spec_accepts_pi_expressions_spaces_and_a_trailing_comma():
    traj = parse_spec(" flex-extend : phi2 = -pi/2 , duration=pi/4, ", NAMES, DEFAULTS)
    assert flexed(traj)[1] == pytest.approx(-math.pi / 2, abs=1e-15)
    assert traj.time[-1] == pytest.approx(math.pi / 4, abs=1e-15)


def test_spec_missing_amplitude_must_be_given():
    with pytest.raises(TrajectoryError, match=r"no amplitude for `phi2`: give it as "
                       r"--trajectory flex-extend:phi2=\.\.\."):
        parse_spec("flex-extend:phi1=1", NAMES, (-1.2, None, -0.6))
    assert flexed(parse_spec("flex-extend:phi2=0.3", NAMES, (-1.2, None, -0.6)))[1] == pytest.approx(0.3)
    assert flexed(parse_spec("flex-extend:phi1=1", ("phi1",), None))[0] == pytest.approx(1)


@pytest.mark.parametrize("spec, messages", [
    ("flex-extnd", ["unknown trajectory `flex-extnd`", "did you mean `flex-extend`"]),
    ("cosine:phi1=1", ["unknown trajectory `cosine`", "flex-extend[:key=value,...]"]),
    ("flex-extend:phi4=1", ["unknown key `phi4` in --trajectory",
                            "the keys are duration, samples, phi1, phi2, phi3", "did you mean"]),
    ("flex-extend:durration=2", ["unknown key `durration`", "did you mean `duration`"]),
    ("flex-extend:phi1=1,phi1=2", ["`phi1` is given twice"]),
    ("flex-extend:phi1", ["`phi1` is not of the form key=value"]),
    ("flex-extend:phi1=", ["`phi1=` is not of the form key=value"]),
    ("flex-extend:phi1=abc", ["unknown name `abc`"]),
    ("flex-extend:phi1=1+", ["syntax error in the value of `phi1`"]),
    ("flex-extend:phi1=sqrt(-1)", ["`sqrt(-1)` is not a real number"]),
    ("flex-extend:phi1=1e400", ["the value of `phi1` is too large for a double (at most about 1.8e308): `1e400`"]),
    ("flex-extend:samples=2", ["samples must be a whole number from 3", "not 2"]),
    ("flex-extend:samples=50.5", ["samples must be a whole number, not `50.5`"]),
    ("flex-extend:duration=0", ["the duration must be a positive number of seconds, not 0"]),
    ("flex-extend:duration=-1", ["the duration must be a positive number", "not -1"]),
])
def test_spec_errors(spec, messages):
    with pytest.raises(TrajectoryError) as info:
        parse_spec(spec, NAMES, DEFAULTS)
    assert isinstance(info.value, ValueError)
    for message in messages:
        assert message in str(info.value)


# --- load_csv: accuracy -----------------------------------------------------------------------

def write_csv(tmp_path, header, time, angles, name="traj.csv"):
    lines = [",".join(header)]
    lines += [",".join(repr(float(x)) for x in row) for row in numpy.column_stack([time, angles])]
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


AMPLITUDE, DURATION = (-1.2, -0.9), 1.0


def errors_against_cosine(traj):
    """max |error| / peak of velocity and acceleration, inside (5 %..95 % of T) and everywhere."""
    _, v, a = cosine(traj.time, AMPLITUDE, DURATION)
    inside = (traj.time > 0.05 * DURATION) & (traj.time < 0.95 * DURATION)
    dv = numpy.abs(traj.velocities - v) / numpy.abs(v).max(axis=0)
    da = numpy.abs(traj.accelerations - a) / numpy.abs(a).max(axis=0)
    return dv[inside].max(), dv.max(), da[inside].max(), da.max()


def test_exact_cosine_data_give_its_derivatives(tmp_path):
    t = numpy.linspace(0, DURATION, 201)
    th, _, _ = cosine(t, AMPLITUDE, DURATION)
    traj = load_csv(write_csv(tmp_path, ["t", "phi1", "phi2"], t, th), ("phi1", "phi2"))
    assert traj.names == ("phi1", "phi2") and traj.source == str(tmp_path / "traj.csv")
    assert numpy.array_equal(traj.time, t)
    assert numpy.abs(traj.angles - th).max() < 1e-9
    v_in, v_all, a_in, a_all = errors_against_cosine(traj)
    # measured: 2e-9 and 3e-7 of the peaks (GCV picks λ → 0: a near-interpolation by quintics)
    assert v_all < 1e-6 and a_all < 1e-5, (v_all, a_all)


def test_noisy_data_are_smoothed(tmp_path):
    t = numpy.linspace(0, DURATION, 201)
    th, _, _ = cosine(t, AMPLITUDE, DURATION)
    noisy = th + numpy.random.default_rng(20240601).normal(0, 1e-4, th.shape)
    traj = load_csv(write_csv(tmp_path, ["t", "phi1", "phi2"], t, noisy), ("phi1", "phi2"))
    v_in, v_all, a_in, a_all = errors_against_cosine(traj)
    # measured with this seed: velocity 0.1 % of its peak inside, 0.3 % at the ends; acceleration
    # 0.8 % inside and 2.1 % at the ends (six seeds: at most 0.45 %, 0.83 % and 3.3 %).
    # For scale: a plain central difference of these data errs by 1.8 % (velocity) and 130 %
    assert v_all < 0.01 and a_in < 0.02 and a_all < 0.05, (v_in, v_all, a_in, a_all)
    h = t[1] - t[0]
    naive = (noisy[2:] - 2 * noisy[1:-1] + noisy[:-2]) / h ** 2
    _, _, a = cosine(t, AMPLITUDE, DURATION)
    assert numpy.abs(naive - a[1:-1]).max() > 1.0 * numpy.abs(a).max()  # the smoothing is needed


def test_non_uniform_sampling(tmp_path):
    rng = numpy.random.default_rng(7)
    t = numpy.sort(numpy.concatenate([[0, DURATION], rng.uniform(0, DURATION, 199)]))
    th, _, _ = cosine(t, AMPLITUDE, DURATION)
    traj = load_csv(write_csv(tmp_path, ["t", "phi1", "phi2"], t, th), ("phi1", "phi2"))
    assert numpy.array_equal(traj.time, t)
    v_in, v_all, a_in, a_all = errors_against_cosine(traj)
    # measured 2e-9 and 2.4e-7; a draw with two samples very close together at an end costs
    # about 1e-4 of the acceleration there (seed 8)
    assert v_all < 1e-6 and a_all < 1e-5, (v_all, a_all)


def test_column_order_and_time_header_do_not_matter(tmp_path):
    t = numpy.linspace(0, DURATION, 41)
    th, _, _ = cosine(t, AMPLITUDE, DURATION)
    th = th + numpy.random.default_rng(3).normal(0, 1e-3, th.shape)
    first = load_csv(write_csv(tmp_path, ["t", "phi1", "phi2"], t, th, "a.csv"), ("phi1", "phi2"))
    second = load_csv(write_csv(tmp_path, ["phi2", "time", "phi1"], th[:, 1], numpy.column_stack(
        [t, th[:, 0]]), "b.csv"), ("phi1", "phi2"))
    for name in ("time", "angles", "velocities", "accelerations"):
        assert numpy.array_equal(getattr(first, name), getattr(second, name)), name


def test_the_units_of_time_do_not_change_the_smoothing(tmp_path):
    """Milliseconds instead of seconds: velocities / 1000, accelerations / 10⁶, same fit."""
    t = numpy.linspace(0, DURATION, 101)
    th, _, _ = cosine(t, AMPLITUDE, DURATION)
    th = th + numpy.random.default_rng(5).normal(0, 1e-4, th.shape)
    seconds = load_csv(write_csv(tmp_path, ["t", "phi1", "phi2"], t, th, "s.csv"), ("phi1", "phi2"))
    millis = load_csv(write_csv(tmp_path, ["t", "phi1", "phi2"], 1000 * t + 5e4, th, "ms.csv"),
                      ("phi1", "phi2"))
    assert millis.angles == pytest.approx(seconds.angles, abs=1e-9)
    assert 1e3 * millis.velocities == pytest.approx(seconds.velocities, abs=1e-6)
    assert 1e6 * millis.accelerations == pytest.approx(seconds.accelerations, abs=1e-3)


def test_blank_lines_comments_crlf_quotes_and_bom_are_accepted(tmp_path):
    rows = "".join(f"{i / 10},{i / 100}\r\n" for i in range(8))
    path = tmp_path / "x.csv"
    path.write_bytes(("\ufeff# recorded 2024\r\n\"t\", \"q\"\r\n" + rows + "\r\n\r\n").encode("utf-8"))
    traj = load_csv(path, ("q",))
    assert traj.velocities[:, 0] == pytest.approx([0.1] * 8, abs=1e-9)  # a straight line


# --- load_csv: located errors -----------------------------------------------------------------

GOOD_ROWS = "".join(f"{i / 10},0.{i},0.{i}\n" for i in range(1, 7))


def located(tmp_path, content, names=("phi1", "phi2")):
    path = tmp_path / "bad.csv"
    path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
    with pytest.raises(NetworkError) as info:
        load_csv(path, names)
    return [(d.location.line, d.location.col, d.code, d.message) for d in info.value.diagnostics]


@pytest.mark.parametrize("content, expected", [
    ("", [(1, 1, "empty", "the trajectory file is empty: expected a header row `t,phi1,phi2`")]),
    ("\n  \n", [(1, 1, "empty", "is empty")]),
    (b"t,phi1,phi2\n0,\xff,0\n" + GOOD_ROWS.encode(), [(2, 3, "not-utf8", "not valid UTF-8 (byte 0xff)")]),
    ("t,phi1\n", [(1, 1, "missing-column", "the header has no column `phi2`")]),
    ("phi1,phi2\n", [(1, 1, "missing-column", "the header has no time column `t` (or `time`)")]),
    ("t,phi1,phi2,phi9\n" + GOOD_ROWS,
     [(1, 13, "unknown-column", "unknown column `phi9`: the columns are t (or time) and phi1, phi2 "
                                "(did you mean `phi2`?)")]),
    ("t, phi1,phi1,phi2\n", [(1, 9, "duplicate-column", "the column `phi1` is given twice")]),
    ("t,phi1,time,phi2\n", [(1, 8, "duplicate-column", "the column `time` is given twice")]),
    ("t,phi1,phi2\n" + GOOD_ROWS + "0.7, abc,0\n", [(8, 6, "not-a-number", "`abc` is not a number")]),
    ("t,phi1,phi2\n" + GOOD_ROWS + "0.7,0,\n", [(8, 7, "not-a-number", "the cell is empty: expected a number")]),
    ("t,phi1,phi2\n" + GOOD_ROWS + "0.7,nan,0\n", [(8, 5, "not-finite", "`nan` is not a finite number")]),
    ("t,phi1,phi2\n" + GOOD_ROWS + "0.7,0,-inf\n", [(8, 7, "not-finite", "`-inf` is not a finite")]),
    ("t,phi1,phi2\n" + GOOD_ROWS + "0.7,0,0,9\n", [(8, 9, "cell-count", "this row has 4 cells, the header 3")]),
    ("t,phi1,phi2\n" + GOOD_ROWS + "0.7,0\n", [(8, 6, "cell-count", "this row has 2 cells, the header 3")]),
    ("t,phi1,phi2\n" + GOOD_ROWS + "0.6,0,0\n",
     [(8, 1, "time-not-increasing", "the time 0.6 is not after 0.6 (line 7): time must increase strictly")]),
    ("t,phi1,phi2\n" + GOOD_ROWS + "  0.2,0,0\n", [(8, 3, "time-not-increasing", "0.2 is not after 0.6")]),
    ("t,phi1,phi2\n0,0,0\n0.1,0,0\n0.2,0,0\n0.3,0,0\n",
     [(1, 1, "too-few-rows", "only 4 data rows: at least 5 are needed")]),
    ("# a comment\n\nt,phi1,phi2\n0,0,0\n", [(3, 1, "too-few-rows", "only 1 data row:")]),
])
def test_csv_errors_are_located(tmp_path, content, expected):
    found = located(tmp_path, content)
    assert [(line, col, code) for line, col, code, _ in found] == [e[:3] for e in expected]
    for (_, _, _, message), (_, _, _, part) in zip(found, expected):
        assert part in message


def test_csv_errors_are_all_reported_at_once(tmp_path):
    content = "t,phi1,phi2\n0,0,0\n0.1,x,0\n0.1,0,0\n0.3,0\n0.4,0,inf\n"
    found = located(tmp_path, content)
    assert [(line, col, code) for line, col, code, _ in found] == [
        (3, 5, "not-a-number"), (4, 1, "time-not-increasing"), (5, 6, "cell-count"),
        (6, 7, "not-finite")]
    header_errors = located(tmp_path, "t,phi9,phi1,foo\n")  # phi2 missing too
    assert [(line, col, code) for line, col, code, _ in header_errors] == [
        (1, 1, "missing-column"), (1, 3, "unknown-column"), (1, 13, "unknown-column")]


def test_a_carriage_return_inside_a_line_is_a_located_error(tmp_path):
    """csv reads a lone CR as a line end: a file of old Mac line ends is said to be one."""
    found = located(tmp_path, "t,phi1,phi2\n" + GOOD_ROWS + "0.7,0\r,0\n")
    assert found == [(8, 6, "not-csv", "a carriage return inside the line: lines must end in "
                                       "LF or CRLF")]


def test_missing_file_is_a_located_error(tmp_path):
    path = tmp_path / "nowhere.csv"
    with pytest.raises(NetworkError) as info:
        load_csv(path, ("phi1",))
    diagnostic, = info.value.diagnostics
    assert diagnostic.location.path == str(path) and diagnostic.location.line == 0
    assert diagnostic.code == "unreadable"
    assert str(info.value) == f"{path}: error: cannot read the trajectory file: No such file or directory"


def test_error_text_has_path_line_and_column(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("t,phi1\n0,0\n0.1,zz\n0.2,0\n0.3,0\n0.4,0\n")
    with pytest.raises(NetworkError, match=r"bad\.csv:3:5: error: `zz` is not a number"):
        load_csv(path, ("phi1",))


def test_a_joint_named_t_leaves_the_time_column_its_other_name(tmp_path):
    path = tmp_path / "t.csv"
    rows = "".join(f"{k / 10},{k / 100},{-k / 100}\n" for k in range(8))
    path.write_text("time,t,q\n" + rows)
    motion = load_csv(str(path), ("t", "q"))
    assert motion.time[-1] == pytest.approx(0.7) and motion.angles[-1, 0] == pytest.approx(0.07)
    path.write_text("t,q\n" + "".join(f"{k / 10},{k / 100}\n" for k in range(8)))
    with pytest.raises(NetworkError) as error:
        load_csv(str(path), ("t", "q"))
    assert [d.message for d in error.value.diagnostics] == ["the header has no time column `time`"]


def test_angles_too_large_to_differentiate_are_an_error_not_zeros(tmp_path):
    path = tmp_path / "huge.csv"
    # each value is in bounds, but over steps of 1e-300 s the accelerations overflow
    path.write_text("t,q\n" + "".join(f"{k}e-300,{k}e5\n" for k in range(8)))
    with pytest.raises(NetworkError) as error:
        load_csv(str(path), ("q",))
    (diagnostic,) = error.value.diagnostics
    assert diagnostic.message == "the values of `q` are too large to differentiate in floating point"
    assert (diagnostic.location.line, diagnostic.location.col) == (1, 1)


def test_help_states_the_true_defaults_without_breaking_a_word():
    from click.testing import CliRunner

    from fingerlike_cli.analyses import trajectory as module
    from fingerlike_cli.cli import main, trajectory as command

    default = module.parse_spec("flex-extend", ("q1",), {"q1": -1.0})
    assert len(default.time) == module.DEFAULT_SAMPLES
    assert default.time[-1] == module.DEFAULT_DURATION
    shown = CliRunner().invoke(main, ["trajectory", "--help"], terminal_width=80).output
    assert f"samples (default {module.DEFAULT_SAMPLES})" in " ".join(shown.split())
    option = next(p for p in command.params if p.name == "spec")
    words = set(option.help.split())
    start = shown.index("--trajectory SPEC|FILE") + len("--trajectory SPEC|FILE")
    for word in shown[start:shown.index("[default: flex-extend]")].split():
        assert word in words, f"`{word}` is a broken word in the help"
# --- the trajectory figures (7, 8, 9, sensitivity), read from the Figure objects ------------

@pytest.fixture(scope="module")
def finger_motion():
    from fingerlike_cli import api
    from fingerlike_cli.analyses.motion import chain_points, default_amplitudes, follow

    buchner = api.solve("buchner")
    network = buchner.network
    trajectory = flex_extend(network.configuration, default_amplitudes(network), 1.0, 41)
    return network, follow(buchner, trajectory), chain_points(network, trajectory)


@pytest.fixture(scope="module")
def figures(finger_motion):
    import matplotlib.pyplot

    from fingerlike_cli.outputs.plots import (angles_torques_figure, configurations_figure,
                                              forces_figure, sensitivity_figure)

    network, motion, points = finger_motion
    made = {"7": configurations_figure(points, motion.trajectory.time, motion.trajectory.angles),
            "8": angles_torques_figure(motion, network.configuration, "relative"),
            "9": forces_figure(motion), "sensitivity": sensitivity_figure(motion)}
    yield made
    for figure in made.values():
        matplotlib.pyplot.close(figure)


def data_lines(axis):
    return [line for line in axis.get_lines() if not line.get_label().startswith("_")]


@pytest.mark.parametrize("which", ["7", "8", "9", "sensitivity"])
def test_every_title_of_a_trajectory_figure_fits_inside_it(figures, which):
    figure = figures[which]
    renderer = figure.canvas.get_renderer()
    texts = [t for t in [figure._suptitle, figure._supxlabel] + [a.title for a in figure.axes]
             if t is not None and t.get_text()]
    assert texts
    for text in texts:
        box = text.get_window_extent(renderer)
        assert box.x0 >= -0.5 and box.x1 <= figure.bbox.width + 0.5, text.get_text()
        assert box.y0 >= -0.5 and box.y1 <= figure.bbox.height + 0.5, text.get_text()


@pytest.mark.parametrize("which", ["8", "9"])
def test_legends_sit_beside_the_axes_off_the_data(figures, which):
    figure = figures[which]
    renderer = figure.canvas.get_renderer()
    for axis in figure.axes:
        legend = axis.get_legend()
        assert legend is not None
        assert legend.get_window_extent(renderer).x0 >= axis.get_window_extent(renderer).x1
        assert legend.get_window_extent(renderer).x1 <= figure.bbox.width + 0.5  # not clipped


def test_figure_7_has_a_time_colour_bar_instead_of_legends_on_the_chains(figures):
    flexing, extending, bar = figures["7"].axes
    assert flexing.get_legend() is None and extending.get_legend() is None
    assert bar.get_ylabel() == "time (s)"
    assert [l.get_label() for l in data_lines(flexing)][0] == "0.00 s"  # each chain its time


@pytest.mark.parametrize("which", ["8", "9"])
def test_series_that_coincide_still_look_different(figures, finger_motion, which):
    for axis in figures[which].axes:
        lines = data_lines(axis)
        looks = [(str(l.get_linestyle()), l.get_marker()) for l in lines]
        assert len(set(looks)) == len(lines) >= 3
        assert len({l.get_markevery() for l in lines}) == len(lines)  # staggered markers
    if which == "9":  # the taut solution keeps F3 and F5 on top of each other (0 N) mostly
        lines = data_lines(figures["9"].axes[1])
        _, motion, _ = finger_motion
        same = numpy.isclose(motion.nonnegative[:, 2], motion.nonnegative[:, 4], atol=1e-6)
        assert same.mean() > 0.5
        assert lines[2].get_linestyle() != lines[4].get_linestyle()
        assert lines[2].get_marker() != lines[4].get_marker()


def test_angles_and_torques_give_their_units_and_the_sign_convention(figures):
    figure = figures["8"]
    angles, torques = figure.axes
    assert angles.get_ylabel() == "hinge angle (degrees, + ccw)"
    assert torques.get_ylabel() == "joint torque (N·mm, + ccw)"
    note = figure._supxlabel.get_text()
    assert "hinge angles" in note and "counterclockwise" in note


def test_the_log_axis_ticks_are_plain_numbers(figures):
    figure = figures["sensitivity"]
    figure.canvas.draw()
    axis = figure.axes[0]
    labels = [t.get_text() for t in axis.yaxis.get_ticklabels(which="both") if t.get_text()]
    assert len(labels) >= 3
    for label in labels:
        assert "times" not in label and "^" not in label and "$" not in label, label
        float(label)
    # far from 1 the powers of ten stay scientific, and read as such
    from fingerlike_cli.outputs.plots import _plain_log_formatter

    formatter = _plain_log_formatter()
    formatter.set_axis(axis.yaxis)
    formatter.set_locs([1e-6, 1e-5])
    assert "10^{-6}" in formatter(1e-6) and formatter(50.0) in ("50", "")


def test_rows_and_bytes_are_bounded_by_the_reader(tmp_path, monkeypatch):
    from fingerlike_cli.analyses import trajectory as module

    t = numpy.linspace(0, 1, 12)
    path = write_csv(tmp_path, ["t", "phi1"], t, numpy.zeros((12, 1)))
    monkeypatch.setattr(module, "MAX_ROWS", 10)
    with pytest.raises(NetworkError) as info:
        load_csv(path, ("phi1",))
    assert info.value.diagnostics[0].format() == (
        f"{path}:12:1: error: more than 10 data rows: resample the motion (every row is "
        "solved for its forces)")
    monkeypatch.setattr(module, "MAX_ROWS", 100)
    monkeypatch.setattr(module, "MAX_CSV_BYTES", 2_000_000 if path.stat().st_size > 2_000_000
                        else path.stat().st_size - 1)
    with pytest.raises(NetworkError, match="larger than 0 MB, the limit"):
        load_csv(path, ("phi1",))


def test_a_fifo_is_refused_not_waited_on(tmp_path):
    import os

    fifo = tmp_path / "angles.csv"
    os.mkfifo(fifo)
    with pytest.raises(NetworkError) as info:
        load_csv(fifo, ("phi1",))  # would block for ever on a plain open()
    assert info.value.diagnostics[0].format() == (
        f"{fifo}: error: cannot read the trajectory file: it is a FIFO (named pipe), not a "
        "regular file")


def test_values_beyond_any_motion_are_located_and_the_report_is_capped(tmp_path):
    from fingerlike_cli.errors import MAX_REPORTED

    t = numpy.linspace(0, 1, 60)
    path = write_csv(tmp_path, ["t", "phi1"], t, numpy.full((60, 1), 1e308))
    with pytest.raises(NetworkError) as info:
        load_csv(path, ("phi1",))
    shown = [d.format() for d in info.value.diagnostics]
    assert len(shown) == MAX_REPORTED + 1
    assert shown[0].startswith(f"{path}:2:5: error: `1e+308` is larger")  # row 1, column 2
    assert all("is larger than 1e+06 in magnitude: times are in s and angles in rad" in m
               for m in shown[:MAX_REPORTED])
    assert shown[-1] == f"{path}: error: and 10 more problems not shown (the first 50 are above)"


def test_measuring_once_changes_no_byte_of_the_trajectory_figures(finger_motion):
    """trajectory_figures keeps Matplotlib's text and tick measurements while it draws
    (a log axis with minor labels among them); plain Matplotlib gives the same bytes."""
    from pathlib import Path

    from fingerlike_cli.outputs.plots import (angles_torques_figure, configurations_figure,
                                              forces_figure, rendered, sensitivity_figure,
                                              trajectory_figures)

    network, motion, points = finger_motion
    kept = trajectory_figures(motion, network.configuration, points, Path("t"), "relative")
    plain = {}
    for stem, figure in (
            ("figure7_configurations", configurations_figure(points, motion.trajectory.time,
                                                             motion.trajectory.angles)),
            ("figure8_angles_torques", angles_torques_figure(motion, network.configuration,
                                                             "relative")),
            ("figure9_forces", forces_figure(motion)), ("sensitivity", sensitivity_figure(motion))):
        plain.update(rendered(figure, Path("t") / stem))
    assert kept.keys() == plain.keys()
    assert [p for p in kept if kept[p] != plain[p]] == []
