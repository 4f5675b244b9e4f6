"""Workspace metrics (`fingerlike design`), each against an independent computation."""

import json

import numpy
import pytest
import sympy
from click.testing import CliRunner

from fingerlike_cli import api
from fingerlike_cli.analysis import (controllability, controllability_margin, numeric_network,
                                     workspace_metrics)
from fingerlike_cli.cli import main
from fingerlike_cli.plots import workspace_figure
from fingerlike_cli.torques import actuator_torques
from test_analysis import EXAMPLE1, TWO_TENDONS, example1_at, network

BUCHNER_RANGES = [(-1.5, 0.0), (-1.7, 0.0), (-1.3, 0.0)]


@pytest.fixture(scope="module")
def buchner():
    return api.solve("buchner")


@pytest.fixture(scope="module")
def buchner_metrics(buchner):
    return workspace_metrics(buchner, BUCHNER_RANGES, 4)


def test_the_margin_of_a_one_joint_finger_matches_its_closed_form():
    # example 1: G = [-R1, g2] with g2 = R2 + 2 R2' θ, and the cable tensions are F1, F2
    # themselves (Q_c = I).  ker G is spanned by (g2, R1); scaled so that its larger entry
    # is 1, the smaller cable tension min(g2, R1)/max(g2, R1) is the margin.
    R1, R2, R2p = (float(EXAMPLE1[k]) for k in ("R1", "R2", "R2p"))
    for theta in (-0.5, 0.0, 0.7, 2.0):
        g2 = R2 + 2 * R2p * theta
        numeric = example1_at(theta)
        assert numeric.Q_c == pytest.approx(numpy.eye(2))
        assert controllability_margin(numeric) == pytest.approx(min(g2, R1) / max(g2, R1))


def test_a_margin_is_zero_exactly_where_there_is_no_certificate(buchner, buchner_metrics):
    axes = buchner_metrics.axes
    seen = set()
    for index in numpy.ndindex(*buchner_metrics.margin.shape):
        values = {name: sympy.Rational(repr(float(axis[k])))
                  for name, axis, k in zip(buchner.network.configuration, axes, index)}
        verdict = controllability(numeric_network(buchner, values))
        assert verdict.controllable == bool(buchner_metrics.controllable[index])
        assert (buchner_metrics.margin[index] > 1e-9) == verdict.controllable
        seen.add(verdict.controllable)
    assert seen == {True, False}  # the Buchner finger loses tendon controllability somewhere


def test_norms_and_condition_match_an_exact_evaluation_at_every_point(buchner, buchner_metrics):
    for index in numpy.ndindex(*buchner_metrics.margin.shape):
        values = {name: sympy.Rational(repr(float(axis[k]))) for name, axis, k in
                  zip(buchner.network.configuration, buchner_metrics.axes, index)}
        exact = numeric_network(buchner, values)  # through SymPy's evalf, not NumPy
        assert buchner_metrics.S_norm[index] == pytest.approx(numpy.linalg.norm(exact.S),
                                                              abs=1e-15)
        assert buchner_metrics.G_norm[index] == pytest.approx(numpy.linalg.norm(exact.G, 2))
        assert buchner_metrics.condition[index] == pytest.approx(numpy.linalg.cond(exact.G))
    assert buchner_metrics.S_norm[-1, -1, -1] == 0  # fully extended: the hood springs are slack
    assert (buchner_metrics.actuators, buchner_metrics.degrees_of_freedom,
            buchner_metrics.cables) == (5, 3, 5)


def test_a_joint_no_tendon_crosses_has_infinite_condition_and_no_margin():
    torques = actuator_torques(network(TWO_TENDONS.replace("L1PATH", "a*q1")
                                       .replace("L2PATH", "b*q1")))
    metrics = workspace_metrics(torques, [(-1, 1), (-1, 1)], 3)
    assert numpy.isinf(metrics.condition).all() and (metrics.rank == 1).all()
    assert (metrics.margin == 0).all() and not metrics.controllable.any()


def test_a_grid_too_large_is_refused():
    with pytest.raises(ValueError, match="at most 200000"):
        workspace_metrics(api.solve("buchner"), BUCHNER_RANGES, 100)


def test_each_panel_is_the_worst_case_over_the_hidden_variable(buchner_metrics):
    figure = workspace_figure(buchner_metrics, "condition")
    panels = [a for a in figure.axes if a.get_title()]
    assert [(a.get_xlabel(), a.get_ylabel(), a.get_title()) for a in panels] == [
        ("φ₂", "φ₁", "max over φ₃"), ("φ₃", "φ₁", "max over φ₂"), ("φ₃", "φ₂", "max over φ₁")]
    shown = panels[0].collections[0].get_array().reshape(4, 4)
    assert numpy.allclose(shown, buchner_metrics.condition.max(axis=2))
    assert len(figure.axes) == 4  # three panels and the colour bar


def run(*args):
    result = CliRunner().invoke(main, list(args))
    return result.exit_code, result.stdout, result.stderr


def test_design_writes_the_json_and_every_figure(tmp_path):
    code, out, err = run("design", "buchner", "--grid", "3", "-o", str(tmp_path))
    assert code == 0, err
    assert "5 actuators for 3 degrees of freedom (redundancy 2), 5 cables, 6 augmenting sources; 27 configurations" in out
    summary = json.loads((tmp_path / "design.json").read_text())
    assert summary["grid"]["axes"]["phi2"] == pytest.approx(
        numpy.linspace(-100 * numpy.pi / 180, 0, 3))  # the mechanism's ranges
    assert numpy.array(summary["metrics"]["condition"]).shape == (3, 3, 3)
    worst = summary["summary"]["condition"]
    assert worst["max"] == pytest.approx(numpy.nanmax(
        numpy.array(summary["metrics"]["condition"], dtype=float)))
    for metric in ("S_norm", "G_norm", "condition", "margin"):
        png = (tmp_path / f"workspace_{metric}.png").read_bytes()
        assert png.startswith(b"\x89PNG") and len(png) > 10_000
        assert (tmp_path / f"workspace_{metric}.svg").read_text().startswith("<?xml")
    first = (tmp_path / "workspace_margin.svg").read_bytes()
    assert run("design", "buchner", "--grid", "3", "-o", str(tmp_path))[0] == 0
    assert (tmp_path / "workspace_margin.svg").read_bytes() == first  # reproducible
    reported = [line for line in err.splitlines() if line.startswith("fingerlike: wrote ")]
    assert sorted(reported) == sorted(f"fingerlike: wrote {p}" for p in tmp_path.iterdir())


@pytest.mark.parametrize("args, message", [
    (("--range", "phi1=0:-1"), "the range of `phi1` must have low < high, not 0:-1"),
    (("--range", "ph1=-1:0"), "`ph1` is not a configuration variable of `buchner` (did you mean"),
    (("--range", "phi1=-1"), "`phi1=-1` is not of the form name=low:high"),
    (("--range", "phi1=-1e400:0"), "the bounds of `phi1` must be finite numbers"),
    (("--at", "phi1=0"), "--at gives parameters only"),
    (("--grid", "101"), "101^3 grid points is more than 200000"),
])
def test_design_usage_errors(tmp_path, args, message):
    code, out, err = run("design", "buchner", "-o", str(tmp_path), *args)
    assert code == 2 and message in err and out == ""
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_design_without_ranges_says_where_to_give_them(tmp_path):
    code, _, err = run("design", "example1", "-o", str(tmp_path), "--at",
                       ",".join(f"{k}={v}" for k, v in EXAMPLE1.items()))
    assert code == 2 and "no range for `theta`: give --range theta=LOW:HIGH" in err
    code, out, err = run("design", "example1", "-o", str(tmp_path), "--grid", "5",
                         "--range", "theta=-1:1", "--at",
                         ",".join(f"{k}={v}" for k, v in EXAMPLE1.items()))
    assert code == 0, err
    assert "tendon controllable     at 100.0% of the configurations" in out


def test_the_library_takes_the_ranges_from_the_mechanism(buchner):
    metrics = api.workspace(buchner, points=2)
    ends = numpy.array([(a[0], a[-1]) for a in metrics.axes])
    assert numpy.allclose(ends, [(-numpy.pi / 2, 0), (-100 * numpy.pi / 180, 0),
                                 (-80 * numpy.pi / 180, 0)], rtol=1e-12, atol=0)
