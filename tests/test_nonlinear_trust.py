"""Nonlinear networks, their exports and their force problems: no NaN, no crash, no hang.

Each test here failed on the code before its fix (the commit that added it says how it was
checked).  The references are hand derivations: the tendon law's values and slopes at the
ends of its toe, the exponential law's exact stretch d·ln(1 + f/(K·d)), the linear spring.
"""

from __future__ import annotations

import json
import shutil
import subprocess

import pytest
import sympy

from fingerlike_cli import api

from helpers.nonlinear import SERIES, run, series


def checked(path):
    """`fingerlike check PATH`: (exit code, output)."""
    result = run("check", str(path))
    assert "Traceback" not in result.output and "internal error" not in result.output
    return result.exit_code, result.output


# -- a tendon's toe and slack lengths ------------------------------------------------------

TENDON = 'stiffness: K, toe_length: {toe}, slack_length: {slack}'


@pytest.mark.parametrize("toe, slack, key, message", [
    ("-d", "0", "toe_length", "must be positive, not `-d` = -0.001 (d = 0.001)"),
    ("0", "0", "toe_length", "must be positive, not `0`"),
    ("d", "-d/2", "slack_length", "must be zero or positive, not `-d/2` = -0.0005 (d = 0.001)"),
    ("-0.002", "0", "toe_length", "must be positive, not `-0.002`"),
])
def test_a_negative_toe_or_slack_length_is_refused_where_it_is_written(tmp_path, toe, slack,
                                                                      key, message):
    path = series(tmp_path, "tendon", ", " + TENDON.format(toe=toe, slack=slack))
    line = open(path, encoding="utf-8").read().splitlines()[14]
    column = line.index(f"{key}: ") + len(key) + 3
    for command in ("check", "solve"):
        result = run(command, path, *(("--at", "q=0.1", "--inputs", "F=2")
                                      if command == "solve" else ()))
        assert result.exit_code == 1, result.output
        assert f"{path}:15:{column}: error: branch `element`: a tendon's `{key}` {message}: " \
            in result.output


@pytest.mark.parametrize("value, message", [
    ("t=-0.001", "a tendon's `toe_length` must be positive, not `t` = -0.001"),
    ("t=0", "a tendon's `toe_length` must be positive, not `t` = 0"),
])
def test_a_toe_length_given_when_solving_is_checked_then(tmp_path, value, message):
    """A toe length with no value in the file is checked when it gets one (``--at``)."""
    path = series(tmp_path, "tendon", ", stiffness: K, toe_length: t")
    text = open(path, encoding="utf-8").read().replace("  d: {value: 0.001}\n",
                                                       "  d: {value: 0.001}\n  t: {}\n")
    open(path, "w", encoding="utf-8").write(text)
    assert checked(path)[0] == 0  # nothing to say before t has a value
    result = run("solve", path, "--at", f"q=0.1,{value}", "--inputs", "F=2")
    assert result.exit_code == 1, result.output
    assert f"{path}:16:3: error: branch `element`: {message}: " in result.output
    assert run("solve", path, "--at", "q=0.1,t=0.001", "--inputs", "F=2").exit_code == 0


D, EPS, L = sympy.Rational(1, 1000), sympy.Rational(152, 10000), sympy.Rational(3, 100)


@pytest.mark.parametrize("toe, slack, toe_length, slack_length", [
    ("d", "0", D, 0), ("eps*L", "L", EPS * L, L), ("2*d", "d/3", 2 * D, D / 3)])
def test_the_tendon_law_is_continuous_with_a_continuous_slope_at_both_ends_of_its_toe(
        tmp_path, toe, slack, toe_length, slack_length):
    """By hand: with s = x − slack, f = 0 and f' = 0 at s = 0; f = k·toe/2 and f' = k at
    s = toe.  The law as loaded from a file, evaluated exactly a hair on either side."""
    path = series(tmp_path, "tendon", ", " + TENDON.format(toe=toe, slack=slack))
    text = open(path, encoding="utf-8").read().replace(
        "  d: {value: 0.001}\n", "  d: {value: 0.001}\n  eps: {value: 0.0152}\n"
                                 "  L: {value: 0.03}\n")
    open(path, "w", encoding="utf-8").write(text)
    network = api.load(path)
    law = network.branch("element").law
    x, f = (next(v for v in law.variables if v.name.startswith(kind)) for kind in "xf")
    values = {network.symbols[p.name]: p.value for p in network.parameters}
    force = sympy.solve(law.residual, f)[0].xreplace(values)  # f = φ(x)
    slope = sympy.diff(force, x)
    k, h = 1000, toe_length * sympy.Rational(1, 10**9)
    for end, value, rate in ((slack_length, 0, 0),
                             (slack_length + toe_length, k * toe_length / 2, k)):
        for side in (-1, 1):
            at = {x: end + side * h}
            assert abs(force.xreplace(at) - value) <= 2 * k * h  # continuous
            assert abs(slope.xreplace(at) - rate) <= 2 * k * h / toe_length  # and its slope


# -- what `check` lets through: values that are not real ----------------------------------

UNREAL = {  # element type, its keys, the text the error points at, the part it names
    "nonlinear law": ("law", ', law: "f() == K*d*(exp(x()/d) - 1) + sqrt(-d)*K*x()**2"',
                      '"f() ==', "sqrt(-d)"),
    "toe length": ("tendon", ", stiffness: K, toe_length: sqrt(-d)", "sqrt(-d)", "sqrt(-d)"),
    "slack length": ("tendon", ", stiffness: K, toe_length: d, slack_length: d*log(-d)",
                     "d*log(", "log(-d)"),
    "rest length": ("spring", ", stiffness: K, rest_length: sqrt(-d)", "sqrt(-d)", "sqrt(-d)"),
    "tangent at zero": ("law", ', law: "f() == K*d*sqrt(x()/d - 1) + K*x()"', '"f() ==', None),
}


@pytest.mark.parametrize("case", UNREAL)
def test_a_value_that_is_not_real_at_the_files_values_is_a_located_error(tmp_path, case):
    """`sqrt(-d)` with d = 0.001 is imaginary whatever θ, x, f and u are: `check` says so at
    the key, and so does every command that reads the file (`solve --at --inputs` raised
    TypeError: Cannot convert complex to float, and `check` passed)."""
    kind, keys, text, part = UNREAL[case]
    path = series(tmp_path, kind, keys)
    line = open(path, encoding="utf-8").read().splitlines()[14]
    where = f"{path}:15:{line.index(text) + 1}: error: branch `element`: "
    if part is None:
        words = ("its tangent at x = f = 0 (where Newton's method starts) is not real at the "
                 "file's parameter values: `", "(K = 1000, d = 0.001)")
    else:
        words = (f"`{part}` is not a real number at the file's parameter values: it is ",)
    code, output = checked(path)
    assert code == 1 and output.startswith(where + words[0]), output
    assert all(w in output for w in words), output
    for command in (("solve", "--at", "q=0.1", "--inputs", "F=2"),
                    ("forces", "--at", "q=0.1", "--torque", "0.01"),
                    ("export", "--python", "-o", str(tmp_path / "out"))):
        result = run(command[0], path, *command[1:])
        assert result.exit_code == 1 and where in result.output, result.output
        assert "Traceback" not in result.output
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("kind, keys", [
    ("law", ', law: "f() == K*x() + sqrt(-t)"'),  # affine: solved exactly
    ("law", ', law: "f() == K*d*(exp(x()/d) - 1) + sqrt(-t)"'),  # nonlinear: by Newton
])
def test_a_value_given_when_solving_that_makes_a_law_not_real_is_a_located_error(
        tmp_path, kind, keys):
    path = series(tmp_path, kind, keys)
    text = open(path, encoding="utf-8").read().replace("  d: {value: 0.001}\n",
                                                       "  d: {value: 0.001}\n  t: {}\n")
    open(path, "w", encoding="utf-8").write(text)
    assert checked(path)[0] == 0
    result = run("solve", path, "--at", "q=0.1,t=0.004", "--inputs", "F=2")
    assert result.exit_code == 1, result.output
    assert result.output.startswith(
        f"{path}:16:3: error: the law of branch `element` is not usable: `sqrt(-t)` is not a "
        "real number at these values: it is 0.0632456*I (t = 0.004)"), result.output
    assert run("solve", path, "--at", "q=0.1,t=-0.004", "--inputs", "F=2").exit_code == 0


# -- a jump (sign) in a nonlinear law --------------------------------------------------------

JUMP = ', law: "f() == K*x() + K*d*sign(x() - d)"'  # K = 1000, d = 0.001: a step of ±1 N at d


def test_a_law_with_a_jump_works_away_from_it_in_every_command(tmp_path):
    """f = K·x + K·d·sign(x − d), by hand: at F = 3 N (past the jump) x = (F − K·d)/K =
    0.002, τ = −R·F = −0.03 and G = −R = −0.01.  Before, the Jacobian held DiracDelta:
    `solve` and `forces` raised NameError, the exports wrote DiracDelta into the code."""
    import importlib.util

    path = series(tmp_path, "law", JUMP)
    assert checked(path)[0] == 0
    point = api.solve_at(path, "q=0.1", "F=3")
    assert point.x["element"] == pytest.approx(0.002, rel=1e-12)
    assert point.tau == pytest.approx([-0.03], rel=1e-12)
    assert point.G[0] == pytest.approx([-0.01], rel=1e-12)
    assert api.forces(path, "q=0.1", "-0.03").min_norm == pytest.approx([3], rel=1e-7)
    metrics = api.workspace(path, "q=-1:1", 3, inputs="F=3")
    assert not metrics.unsolved.any() and metrics.G_norm == pytest.approx([0.01] * 3)
    out = tmp_path / "out"
    for fmt in ("--python", "--c"):
        assert run("export", path, fmt, "-o", str(out)).exit_code == 0
    assert "Dirac" not in (out / "series_newton.py").read_text() + \
        (out / "series_newton.c").read_text()
    spec = importlib.util.spec_from_file_location("series_newton", out / "series_newton.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    tau, G, S, flag, _ = module.solve([0.1], [3.0])
    assert flag == 1 and tau == pytest.approx([-0.03]) and G[0] == pytest.approx([-0.01])
    if shutil.which("gcc"):
        subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c",
                        "-o", str(out / "jump.o"), str(out / "series_newton.c")], check=True)


def test_a_solution_on_the_jump_of_a_law_is_a_located_error(tmp_path):
    """At F = K·d = 1 N the solution is x = d, where sign jumps (sign(0) = 0 makes the law
    hold there): no local G.  A jump at zero stretch leaves the law without the tangent
    Newton's method starts from: `check` says so at the law."""
    path = series(tmp_path, "law", JUMP)
    result = run("solve", path, "--at", "q=0.1", "--inputs", "F=1")
    assert result.exit_code == 1, result.output
    assert result.output.startswith(
        f"{path}:15:3: error: the law of branch `element` is not differentiable where the "
        "solution uses it (x(element) = 0.001): it jumps there"), result.output
    at_zero = series(tmp_path, "law", ', law: "f() == K*x() + K*d*sign(x())"')
    code, output = checked(at_zero)
    assert code == 1 and output.startswith(
        f"{at_zero}:15:46: error: branch `element`: the law has no tangent at x = f = 0"), output


# -- a law that has no value is named ---------------------------------------------------------

def test_a_law_with_no_value_at_an_iterate_is_named_and_not_the_first_branch(tmp_path):
    """f = K·d·ln(1 + x/d) has no value for x ≤ −d; pushed with F = −2 N the linearized
    network's x = F/K = −0.002 is there.  The message named `muscle` (the first branch: a
    math domain error made every law NaN) with the muscle's x and f."""
    path = series(tmp_path, "law", ', law: "f() == K*d*log(1 + x()/d)"')
    result = run("solve", path, "--at", "q=0.1", "--inputs", "F=-2")
    assert result.exit_code == 1, result.output
    assert result.output.startswith(f"{path}:15:3: error: the law of branch `element` has no "
                                    "finite value at x = -0.002, f = -2"), result.output


# -- design and solve agree on where the solution cannot be trusted ---------------------------

@pytest.mark.parametrize("load, unsolved", [("F1=0", 27), ("F1=0.5,F2=1", 0)])
def test_design_marks_unsolved_every_point_where_solve_reports_a_singular_jacobian(
        tmp_path, load, unsolved):
    """With F1 = 0 the hood's two bands carry nothing, so they are slack (or at their slack
    length) and the hood node is not determined at any posture: `solve` must say the
    Jacobian is singular at every grid point and `design` must leave every point null.
    Before, Newton's method crept linearly onto a band's slack length (steps halving 30
    times, then stalling at rounding, which hid the steady ratio) and both gave numbers
    (metrics at 10 of the 27 points of this grid, 50 of 125 of a 5-point one).  With a load
    both solve everywhere and ‖G‖ is that of solve's G."""
    import numpy

    from fingerlike_cli.errors import NetworkError

    out = tmp_path / "design"
    result = run("design", "buchner_toe", "--inputs", load, "--grid", "3", "-o", str(out))
    assert result.exit_code == 0, result.output
    data = json.loads((out / "design.json").read_text())
    assert data["summary"]["unsolved_points"] == unsolved
    axes = data["grid"]["axes"]
    norms = numpy.array(data["metrics"]["G_norm"], dtype=object)
    network = api.load("buchner_toe")
    for index in numpy.ndindex(norms.shape):
        at = ",".join(f"{name}={axes[name][k]!r}" for name, k in zip(axes, index))
        try:
            point = api.solve_at(network, at, load)
        except NetworkError as exc:
            assert exc.diagnostics[0].code == "singular-jacobian", exc.diagnostics[0].message
            assert norms[index] is None
            continue
        assert norms[index] == pytest.approx(numpy.linalg.norm(point.G, 2), rel=1e-9)


# -- Newton's line search --------------------------------------------------------------------

def test_newtons_line_search_lowers_the_residual_at_every_iterate(tmp_path):
    """f = K·d·(exp(x/d) − 1), solved at F = 50 N from the solution at F = −0.99 N (as a
    motion's next sample starts from the last): there x = d·ln(0.01) = −4.6·d and the slope
    is K/100, so a whole Newton step lands at x ≈ 5 m, where exp(x/d) overflows (worked by
    hand below).  The line search must shorten it, every iterate must lower the largest
    residual, and the answer is the exact d·ln(1 + F/(K·d))."""
    import math

    K, d = 1000.0, 0.001
    path = series(tmp_path, "law", ', law: "f() == K*d*(exp(x()/d) - 1)"')
    system = api.newton_system(path)
    low = system.solve({"q": 0.1}, {"F": -0.99})
    x0 = low.x["element"]
    assert x0 == pytest.approx(d * math.log(0.01), rel=1e-12)
    whole = x0 - (K * d * (math.exp(x0 / d) - 1) - 50) / (K * math.exp(x0 / d))  # by hand
    assert whole / d > 700  # exp(700) is near the largest double: the undamped step overshoots
    high = system.solve({"q": 0.1}, {"F": 50}, start=low.unknowns)
    assert high.backtracked >= 1
    assert len(high.history) == high.iterations + 1
    assert all(after < before for before, after in zip(high.history, high.history[1:])), \
        high.history
    assert high.x["element"] == pytest.approx(d * math.log(1 + 50 / (K * d)), rel=1e-12)


# -- the uniqueness proof's test for springs ---------------------------------------------------

def spring_in_series(k) -> str:
    """SERIES with a spring of stiffness ``k`` after its exponential element:
    muscle → a → element → b → spring → m."""
    text = SERIES.format(kind="law", keys=', law: "f() == K*d*(exp(x()/d) - 1)"')
    element = next(line for line in text.splitlines() if line.startswith("  element:"))
    for old, new in (("name: series", "name: spring_series"),
                     ("  d: {value: 0.001}\n", f"  d: {{value: 0.001}}\n  k: {{value: {k}}}\n"),
                     ("  a: {actuator: [[muscle], [element]]}\n",
                      "  a: {actuator: [[muscle], [element]]}\n"
                      "  b: {actuator: [[element], [spring]]}\n"),
                     (element, element.replace("[a, m]", "[a, b]")
                      + "\n  spring: {type: spring, stiffness: k, between: [b, m]}")):
        assert old in text
        text = text.replace(old, new)
    return text


@pytest.mark.parametrize("k, verdict", [(500, "unique: every law"), (-500, "locally unique")])
def test_a_spring_of_either_sign_in_a_nonlinear_network_gets_its_uniqueness_verdict(
        tmp_path, k, verdict):
    """In series every branch carries F: by hand x(spring) = F/k, x(element) =
    d·ln(1 + F/(K·d)), τ = −R·F.  A spring of stiffness k ≥ 0 is a nondecreasing law, so
    Duffin's argument proves the solution unique; k < 0 is not, and the statement stays
    local (here the series solution happens to be unique all the same: the proof only
    does not apply).  No nonlinear test network had a spring: inverting the slope test
    for springs (uniqueness._affine_kind) changed nothing tested."""
    import math

    path = tmp_path / "spring_series.yaml"
    path.write_text(spring_in_series(k), encoding="utf-8")
    point = api.solve_at(str(path), "q=0.2", "F=3")
    assert point.x["spring"] == pytest.approx(3 / k, rel=1e-12)
    assert point.x["element"] == pytest.approx(0.001 * math.log(1 + 3 / 1), rel=1e-12)
    assert point.tau == pytest.approx([-0.03], rel=1e-12)
    assert point.uniqueness.startswith(verdict), point.uniqueness
    if k > 0:
        assert "spring" in point.uniqueness.split("(")[1]  # named among the monotone laws


# -- --bounds and the minimum-norm answer ----------------------------------------------------

AT, TORQUE = "phi1=-0.3,phi2=-0.5,phi3=-0.2", "0.01,0.005,0.002"


@pytest.mark.parametrize("network", ["buchner", "buchner_toe"])
def test_bounds_bound_the_taut_answer_and_never_the_minimum_norm_one(network):
    """One behaviour for affine and nonlinear networks: equation 8's u⁺ is the same with or
    without --bounds; the taut answer obeys them (F1 = 0 cannot pull the extensor: it is
    infeasible, null).  Before, the nonlinear one bounded u⁺ too and printed F1=nan ... and
    `--format json` crashed (ValueError: Out of range float values are not JSON compliant)."""
    answers = {}
    for bounds in ((), ("--bounds", "F1=0:0"), ("--bounds", "F1=0:5")):
        result = run("forces", network, "--at", AT, "--torque", TORQUE, "--format", "json",
                     *bounds)
        assert result.exit_code == 0 and "nan" not in result.output.lower(), result.output
        answers[bounds[1:]] = json.loads(result.output[result.output.index("{"):])
        text = run("forces", network, "--at", AT, "--torque", TORQUE, *bounds).output
        assert "nan" not in text.lower(), text
    free, zero, five = answers[()], answers[("F1=0:0",)], answers[("F1=0:5",)]
    assert zero["min_norm"] == free["min_norm"] == five["min_norm"]
    assert zero["nonnegative"] is None and free["nonnegative"]["F1"] > 3
    assert five["nonnegative"]["F1"] <= 5 + 1e-9


def test_a_minimum_norm_answer_that_is_not_found_is_null_and_said_so(tmp_path):
    """A tendon cannot push: by hand τ = −R·f with f ≥ 0, so τ = +0.03 has no inputs at
    all; SQP finds none and says so, no NaN (it printed F=nan)."""
    path = series(tmp_path, "tendon", ", stiffness: K, toe_length: d")
    result = run("forces", path, "--at", "q=0.1", "--torque", "0.03", "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["min_norm"] is None and data["nonnegative"] is None
    text = run("forces", path, "--at", "q=0.1", "--torque", "0.03").output
    assert "minimum norm (equation 8):  not found" in text and "nan" not in text


def test_a_nonlinear_motion_keeps_its_minimum_norm_cells_under_bounds(tmp_path):
    """trajectory buchner_toe --bounds F1=0:0 left every min_norm_* cell empty (its SQP was
    bounded and failed); now they are those of the unbounded run, and only the taut-cable
    cells are empty (infeasible)."""
    import csv

    out = tmp_path / "run"
    result = run("trajectory", "buchner_toe", "--trajectory", "flex-extend:samples=5",
                 "--bounds", "F1=0:0", "-o", str(out))
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader((out / "trajectory.csv").open(encoding="utf-8")))
    free = api.follow("buchner_toe", "flex-extend:samples=5")
    for k, row in enumerate(rows):
        got = [float(row[f"min_norm_{u}"]) for u in free.inputs]
        assert got == pytest.approx(list(free.min_norm[k]), rel=1e-6, abs=1e-9)
        assert all(row[f"nonnegative_{u}"] == "" for u in free.inputs)


# -- a taut cable's force is never printed negative --------------------------------------------

def test_a_nonlinear_motions_taut_forces_are_never_negative(tmp_path):
    """trajectory buchner_toe printed taut-cable forces of −1.27e-11 N (−7.99e-15 N at 5
    samples): SQP's round-off within the tolerance its answer was accepted by."""
    import csv

    out = tmp_path / "run"
    result = run("trajectory", "buchner_toe", "--trajectory", "flex-extend:samples=5", "-o",
                 str(out))
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader((out / "trajectory.csv").open(encoding="utf-8")))
    taut = [float(row[k]) for row in rows for k in row
            if k.startswith(("nonnegative_", "tension_")) and row[k] != ""]
    assert len(taut) >= 30 and min(taut) == 0  # some cable is slack, none pushes
    data = json.loads((out / "trajectory.json").read_text())
    assert data["summary"]["least_cable_tension"] == 0


@pytest.mark.parametrize("constant, feasible", [(-1e-11, True), (-5e-8, True), (-1e-6, False)])
def test_round_off_below_zero_is_shown_as_zero_and_a_real_push_stays_infeasible(constant,
                                                                             feasible):
    """One input making the torque (G = 1, so u = τ = 1 by hand) and a cable whose tension
    is the constant P_c whatever the input: −1e-11 N and −5e-8 N are round-off (the check's
    tolerance is 1e-7·(1 + |τ|) = 2e-7 N) and shown as 0 (−5e-8 was printed); −1e-6 N is a
    push, so no input keeps it taut."""
    import numpy

    from fingerlike_cli.analyses.analysis import NumericNetwork, force_distribution

    numeric = NumericNetwork(numpy.array([[1.0]]), numpy.array([0.0]), ("c",),
                             numpy.array([constant]), numpy.array([[0.0]]))
    result = force_distribution(numeric, [1.0])
    if feasible:
        assert result.nonnegative == [1.0] and result.cable_tensions == {"c": 0.0}
    else:
        assert result.nonnegative is None and result.cable_tensions == {"c": constant}


# -- the Newton exports: parameters without a value, names that differ only in case -----------

EXPONENTIAL = ', law: "f() == K*d*(exp(x()/d) - 1)"'


def load_module(path, name):
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_newton_python_export_with_a_parameter_without_value_asks_for_p(tmp_path):
    """As the affine export: the module imports, solve(theta, u) without p says which
    parameter has no value, and with p it solves (by hand τ = −R·F; G as the library's at
    that value).  Before, P_DEFAULT held `nan`: NameError on import."""
    import numpy

    path = series(tmp_path, "law", EXPONENTIAL)
    text = open(path, encoding="utf-8").read().replace("  d: {value: 0.001}", "  d: {}")
    open(path, "w", encoding="utf-8").write(text)
    out = tmp_path / "out"
    assert run("export", path, "--python", "-o", str(out)).exit_code == 0
    module = load_module(out / "series_newton.py", "series_newton")
    with pytest.raises(ValueError) as info:
        module.solve([0.1], [3.0])
    message = "the network file gives no value for d: pass p, in the order of PARAMETERS"
    assert str(info.value) == message
    assert module.PARAMETERS == ("R", "K", "d") and module.P_DEFAULT is None
    tau, G, S, flag, _ = module.solve([0.1], [3.0], [0.01, 1000, 0.001])
    want = api.solve_at(path, "q=0.1,d=0.001", "F=3")
    assert flag == 1 and tau == pytest.approx([-0.03], rel=1e-12)
    assert numpy.allclose(G, want.G, rtol=1e-12) and numpy.allclose(S, want.S, atol=1e-15)
    affine = tmp_path / "affine"  # the affine export of example1, whose parameters have none
    assert run("export", "example1", "--python", "-o", str(affine)).exit_code == 0
    with pytest.raises(ValueError) as info:
        load_module(affine / "example1.py", "example1").G([0.1])
    assert str(info.value).startswith("the network file gives no value for ")
    assert str(info.value).endswith(": pass p, in the order of PARAMETERS")


@pytest.mark.skipif(not shutil.which("gcc"), reason="needs gcc")
def test_newton_c_exports_of_hand_and_HAND_share_a_program(tmp_path):
    """Their guards and macros keep the network's case, as the affine C export's: before,
    both headers were HAND_NEWTON_H with HAND_NEWTON_N, so the second was skipped."""
    for name, R in (("hand", "0.01"), ("HAND", "0.02")):
        text = SERIES.format(kind="law", keys=EXPONENTIAL).replace("name: series", f"name: {name}")
        path = tmp_path / f"{name}.yaml"
        path.write_text(text.replace("R: {value: 0.01}", f"R: {{value: {R}}}"), encoding="utf-8")
        assert run("export", str(path), "--c", "-o", str(tmp_path)).exit_code == 0
    (tmp_path / "both.c").write_text("""\
#include <stdio.h>
#include "hand_newton.h"
#include "HAND_newton.h"
int main(void)
{
    double theta[hand_NEWTON_N] = {0.1}, u[HAND_NEWTON_M] = {3.0}, tau[1], G[1], S[1];
    double p1[hand_NEWTON_P] = {0.01, 1000, 0.001}, p2[HAND_NEWTON_P] = {0.02, 1000, 0.001};
    int it, ok = hand_newton(theta, u, p1, 50, tau, G, S, &it) == 1;
    printf("%.17g ", tau[0]);
    ok = ok && HAND_newton(theta, u, p2, 50, tau, G, S, &it) == 1;
    printf("%.17g\\n", tau[0]);
    return ok ? 0 : 1;
}
""")
    build = subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic",
                            "both.c", "hand_newton.c", "HAND_newton.c", "-o", "both", "-lm"],
                           cwd=tmp_path, capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    done = subprocess.run([str(tmp_path / "both")], capture_output=True, text=True)
    assert done.returncode == 0
    assert [float(v) for v in done.stdout.split()] == pytest.approx([-0.03, -0.06], rel=1e-12)


# -- numbers in trajectory CSVs ----------------------------------------------------------------

@pytest.mark.parametrize("cell, message", [
    ("1_0", "`1_0` is not a number: digits are not grouped with `_` (write `10`)"),
    ("\u0661\u0662", "`\u0661\u0662` is not a number: write its digits as ASCII 0-9"),  # ١٢
    ("\uff11", "`\uff11` is not a number: write its digits as ASCII 0-9"),  # fullwidth １
    ("0.\u0665", "`0.\u0665` is not a number: write its digits as ASCII 0-9"),
])
def test_a_trajectory_csv_refuses_numbers_a_network_file_refuses(tmp_path, cell, message):
    """Python's float reads `1_0` as 10 and `١٢` as 12: they passed as angles."""
    path = tmp_path / "motion.csv"
    rows = ["t,phi1,phi2,phi3"] + [f"{k / 10},0,{cell if k == 2 else 0},0" for k in range(6)]
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")
    result = run("trajectory", "buchner", "--trajectory", str(path), "-o", str(tmp_path / "o"))
    assert result.exit_code == 1, result.output
    assert f"{path}:4:7: error: {message}" in result.output
    assert not (tmp_path / "o").exists()


# -- every HiGHS run is bounded ----------------------------------------------------------------

@pytest.fixture
def no_iterations(monkeypatch):
    """HiGHS's iteration limit lowered to 0 (a fresh instance reads it): every LP and QP
    that needs HiGHS stops at once, as a stuck one stops at the real limit."""
    from fingerlike_cli.analyses import analysis, linear_programs

    monkeypatch.setattr(linear_programs, "ITERATION_LIMIT", 0)
    monkeypatch.setattr(analysis, "_LINEAR_PROGRAMS", None)


LIMIT = "HiGHS stopped its {} at the limit of 0 iterations or 60 s, without an answer"


def test_a_stuck_lp_is_an_error_naming_the_sample_the_grid_point_or_the_configuration(
        tmp_path, no_iterations):
    """Before, a run at HiGHS's limit was status 1, read as infeasible (no taut answer, no
    certificate, a zero margin); with no limit at all, a 1e-9 s flex-extend never ended."""
    from fingerlike_cli.errors import EvaluationError

    path = api.load("buchner").path
    csv = tmp_path / "motion.csv"
    csv.write_text("t,phi1,phi2,phi3\n" + "".join(f"{k / 10},{-k / 20},{-k / 10},{-k / 30}\n"
                                                   for k in range(6)), encoding="utf-8")
    cases = [
        (lambda: api.follow("buchner", "flex-extend:samples=5"),
         f"{path}: error: sample 1 of 5 (t = 0 s) of cosine flex-extend, 1 s: " + LIMIT.format("QP")),
        (lambda: api.follow("buchner", str(csv)),
         f"{csv}:2:1: error: sample 1 of 6 (t = 0 s) of {csv}: " + LIMIT.format("QP")),
        (lambda: api.workspace("buchner", None, 3),
         f"{path}: error: the grid point phi1=-1.5708, phi2=-1.74533, phi3=-1.39626: "
         + LIMIT.format("LP")),
        (lambda: api.forces("buchner", AT, TORQUE),
         f"{path}: error: at the configuration given: " + LIMIT.format("QP")),
        (lambda: api.forces("buchner_toe", AT, TORQUE),
         f"{api.load('buchner_toe').path}: error: at the configuration given: "
         + LIMIT.format("QP")),
    ]
    for call, message in cases:
        with pytest.raises(EvaluationError) as info:
            call()
        assert info.value.diagnostics[0].format().splitlines()[0] == message
