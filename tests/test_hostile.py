"""Hostile network files from the security review: each ends in a located error or a result
that our own tools read back, never an internal error (and never unbounded work).

The located messages of most cases are in the bad-file corpus (tests/data/bad/); here are
the cases that need more than one file, a CLI option, or a look at the output.
"""

import json
import os
from pathlib import Path

import numpy as np
import pytest
import sympy

from benchmarks.bench_geometry import chain_mjcf, segment_network
from helpers.cli_process import fingerlike
from helpers.files import write
from helpers.mjcf_models import fifo_only, needs_mujoco, refused, two
from helpers.mujoco_witness import moment_arms
from fingerlike_cli import api
from fingerlike_cli import check as check_module
from fingerlike_cli.network import loader
from fingerlike_cli.check import check_file
from fingerlike_cli.errors import NetworkError, SourceLocation
from fingerlike_cli.core.expr import Source, parse_expression, symbol
from helpers.paths import REPO_ROOT
from helpers.via_points import small

EXAMPLE1 = (REPO_ROOT / "networks" / "listings" / "example1.yaml").read_text(encoding="utf-8")


def cli(*args, cwd=REPO_ROOT):
    return fingerlike(*args, cwd=cwd)


def network(tmp_path, old, new, name="net.yaml") -> Path:
    assert old in EXAMPLE1
    path = tmp_path / name
    path.write_text(EXAMPLE1.replace(old, new, 1), encoding="utf-8")
    return path


# -- case 1: every file of `check a.yaml b.yaml` gets its report --------------------------

def test_an_internal_error_is_contained_in_its_file(tmp_path, monkeypatch):
    good = network(tmp_path, "R1: {", "R1: {", "good.yaml")
    bad = network(tmp_path, "R1: {", "R1: {", "bad.yaml")
    real = check_module._check_file

    def flaky(path):
        if path.endswith("bad.yaml"):
            raise ZeroDivisionError("a bug")
        return real(path)

    monkeypatch.setattr(check_module, "_check_file", flaky)
    reports = [check_file(str(p)) for p in (bad, good)]
    (internal,) = reports[0].diagnostics
    assert internal.code == "internal-error" and reports[0].internal_error
    assert internal.format().startswith(f"{bad}: error: internal error (a bug in fingerlike")
    assert "ZeroDivisionError: a bug" in internal.message
    assert reports[1].passed() and not reports[1].internal_error


def test_check_reports_every_file_after_a_bad_parameter_value(tmp_path):
    bad = network(tmp_path, "  R1: {description: moment arm of the upper tendon}",
                  "  R1: {value: [1, 2]}", "bad.yaml")
    good = network(tmp_path, "R1: {", "R1: {", "good.yaml")
    run = cli("check", str(bad), str(good))
    assert run.returncode == 1, run.stdout + run.stderr
    assert f"{bad}:10:15: error: the value of `R1` must be a number, not a list" in run.stdout
    assert "checked 2 files: 1 passed, 1 failed" in run.stdout


# -- case 3: sign and abs differentiate away from their kink ------------------------------

@pytest.mark.parametrize("length, entry", [
    ("R1*sign(theta) + L1", "0"),  # d sign/dθ = 0, not 2*DiracDelta(θ)
    ("R1*abs(theta) + L1", "-R1*sign(theta)"),  # d|θ|/dθ = sign(θ)
])
def test_non_smooth_path_lengths_round_trip(tmp_path, length, entry):
    path = network(tmp_path, "  P1: R1*theta + L1", f"  P1: {length}")
    run = cli("solve", "--format", "json", str(path))
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert data["G"][0][0] == entry
    names = {n: symbol(n) for n in data["configuration"] + data["parameters"]}
    for text in [e for row in data["G"] for e in row] + data["S"]:  # our parser reads it back
        parse_expression(Source(text, SourceLocation("out.json", 1, 1)), names)
    out = tmp_path / "out"
    out.mkdir()
    run = cli("export", "--c", "-o", str(out), str(path))
    assert run.returncode == 0, run.stderr
    assert "DiracDelta" not in (out / "example1.c").read_text()


# -- case 2: numbers the solution multiplies stay printable -------------------------------

def test_a_result_number_too_large_to_print_is_an_error(tmp_path):
    big = "9" * 3000
    path = network(tmp_path, "  P1: R1*theta + L1", f"  P1: {big}*theta + L1")
    text = path.read_text().replace(
        "# FingerlikeTorques", f"  b8: {{type: spring, stiffness: {big}, from: base, to: n1}}\n"
                               "# FingerlikeTorques")
    path.write_text(text)
    for command in (("solve", "--format", "json"), ("check",)):
        run = cli(*command, str(path))
        assert run.returncode == 1, run.stdout + run.stderr
        assert "S[1] holds a number too large to print" in run.stdout + run.stderr
        assert "internal error" not in run.stdout + run.stderr


# -- case 7: the file-size message gives the limit, not the bytes read --------------------

def test_too_large_file_gives_its_size_and_the_limit(tmp_path, monkeypatch):
    monkeypatch.setattr(loader, "MAX_FILE_BYTES", 100)
    path = tmp_path / "big.yaml"
    path.write_text("#" * 250)
    with pytest.raises(NetworkError) as info:
        loader.load_file(str(path))
    assert info.value.diagnostics[0].format() == (
        f"{path}:1:1: error: the file is too large (250 bytes; the limit is 100 bytes (0.0001 MB))")
    with pytest.raises(NetworkError) as info:
        loader.load_text("#" * 250, "t.yaml")
    assert "(250 bytes; the limit is 100 bytes" in info.value.diagnostics[0].message


def test_default_file_size_limit_reads_in_megabytes():
    message = loader._too_big(SourceLocation("f.yaml", 1, 1), None).message
    assert message == ("the file is too large (more than 5000000 bytes; the limit is 5000000 "
                       "bytes (5 MB))")


# -- geometry: a via point far out is bounded, never an overflow or a hang ----------------

@pytest.mark.parametrize("coordinate", ["1e300", "-1e200", "1e400"])
def test_a_via_point_far_out_is_a_located_error(tmp_path, coordinate):
    """At 1e200 the squared length overflowed (an internal error), at 1e300 `check` hung in
    trigsimp: a coordinate beyond via_points.MAX_COORDINATE (m) is refused where it is."""
    path = small(tmp_path, f"- {{body: base, at: [-0.02, -0.004]}}\n- {{body: two, at: "
                           f"[{coordinate}, -0.003]}}")
    lines = path.read_text(encoding="utf-8").splitlines()
    line = next(i for i, text in enumerate(lines, 1) if f"[{coordinate}," in text)
    column = lines[line - 1].index(coordinate) + 1
    said = f"is {float(coordinate):g}" if coordinate != "1e400" else "`1e400` is too large for a double"
    for command in (("check",), ("solve", "--format", "json")):
        run = cli(*command, str(path))
        output = run.stdout + run.stderr
        assert run.returncode == 1, output
        assert "Traceback" not in output and "internal error" not in output, output
        assert f"{path}:{line}:{column}: error: a point's `at` {said}: a mechanism's lengths " \
               "and coordinates are in m, at most 1e+06 in magnitude" in output, output


# -- case 10: a motion HiGHS cannot finish ------------------------------------------------------

def test_time_steps_below_the_resolution_of_the_times_are_refused(tmp_path):
    """1e-9 s steps at t ≈ 1e6 s are a few spacings of the doubles: their accelerations
    were noise of 1e16 rad/s² and `trajectory` never finished (stuck in HiGHS's QP)."""
    path = tmp_path / "late.csv"
    rows = [f"{999999 + k * 1e-9!r},{-0.01 * k},{-0.02 * k},0" for k in range(11)]
    path.write_text("t,phi1,phi2,phi3\n" + "\n".join(rows) + "\n", encoding="utf-8")
    run = cli("trajectory", "buchner", "--trajectory", str(path), "-o", str(tmp_path / "out"))
    assert run.returncode == 1, run.stdout + run.stderr
    assert (f"{path}:3:1: error: the time 999999.000000001 is only 1.05e-09 s after 999999.0 "
            "(line 2): times near 999999 s resolve steps of 0.000122 s or more") in run.stderr
    assert "Traceback" not in run.stderr and not (tmp_path / "out").exists()


def test_a_motion_too_fast_for_highs_ends_at_its_limit_naming_the_sample(tmp_path):
    """A 1e-9 s flex-extend asks for torques near 1e13 N·m; HiGHS's QP never finished
    (over 90 s); its iteration limit ends it, an error naming the sample."""
    run = cli("trajectory", "buchner", "--trajectory", "flex-extend:duration=1e-9,samples=11",
              "-o", str(tmp_path / "out"))
    assert run.returncode == 1, run.stdout + run.stderr
    assert (": error: sample 1 of 11 (t = 0 s) of cosine flex-extend, 1e-09 s: HiGHS stopped its "
            "QP at the limit of 100000 iterations or 60 s, without an answer") in run.stderr
    assert "Traceback" not in run.stderr and not (tmp_path / "out").exists()


# -- geometry and models that hung: a segment across many joints, FIFOs -------------------

def test_check_of_a_12_link_straight_segment_passes(tmp_path):
    """A straight segment from the base to the tip of 12 links (`check` took 505 s at 6, all
    in trigsimp): the length is composed link by link, its size linear in the links
    (test_names_geometry_trust bounds its operation count)."""
    path = write(tmp_path, segment_network(12))
    done = cli("check", str(path))
    assert done.returncode == 0, done.stdout + done.stderr
    assert "checked 1 file: 1 passed, 0 failed (0 errors, 0 warnings)" in done.stdout


def test_import_of_a_6_joint_mjcf_chain_finishes_and_matches_mujoco(tmp_path):
    """Its tendon is two sites, on the world and on the last link: one segment across six
    joints (the import hung in `trigsimp` there)."""
    pytest.importorskip("mujoco")
    model = write(tmp_path, chain_mjcf(6), "chain6.xml")
    out = tmp_path / "chain6.yaml"
    joints = [f"q{i}" for i in range(1, 7)]
    done = cli("import", str(model), "--joints", ",".join(joints), "--tendons", "flex",
               "-o", str(out))
    assert done.returncode == 0, done.stdout + done.stderr
    network = api.load(str(out))
    G = sympy.lambdify(network.configuration_symbols, api.solve(network).G, "numpy", cse=True)
    poses = np.random.default_rng(6).uniform(-0.3, 0.3, (10, 6))
    arms = moment_arms(model, joints, ["flex"], poses)[:, 0, :]
    got = np.array([np.array(G(*q), dtype=float)[:, 0] for q in poses])
    np.testing.assert_allclose(got, -arms, rtol=0, atol=1e-12 * np.abs(arms).max())


@needs_mujoco
@fifo_only
def test_a_fifo_given_as_the_model_is_refused_not_waited_on(tmp_path):
    """MuJoCo opened it and waited for a writer for ever: files.read_bounded refuses it."""
    fifo = tmp_path / "pipe.xml"
    os.mkfifo(fifo)
    result = cli("import", fifo, "--joints", "q1", "--tendons", "fx", "-o", tmp_path / "out.yaml")
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert result.stderr.startswith(f"{fifo}: error: cannot read the model file: it is a FIFO "
                                    "(named pipe), not a regular file")
    assert not (tmp_path / "out.yaml").exists()


@needs_mujoco
@fifo_only
@pytest.mark.parametrize("element, attribute", [
    ('<include file="pipe.xml"/>', "the included file `pipe.xml`: it is a FIFO"),
    ('<asset><mesh name="m" file="pipe.xml"/></asset>', "the file `pipe.xml` is a FIFO"),
    ('<include file="/dev/zero"/>', "the included file `/dev/zero`: it is a device"),
])
def test_a_fifo_or_device_a_model_names_is_refused_where_it_is_named(tmp_path, element, attribute):
    os.mkfifo(tmp_path / "pipe.xml")
    text = two(element)
    value = text.index(element) + element.index('file="') + len('file="')
    refused(tmp_path, text, "q1", "fx", value, attribute)
