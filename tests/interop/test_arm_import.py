"""`fingerlike import ARMS.csv`: a network fitted to measured moment arms.

The witness is the polynomial each table is made from, here in the test: its
moment arms r = ∂ℓ/∂θ (MuJoCo's sign) written as a CSV, the imported network's G
must be −rᵀ at fresh poses to 1e-9 when the data are exact, and within what the
import reports (its own figures re-measured here from the file) when they are
noisy.  Bad tables are located errors, exit 1.  NumPy and SymPy only: no MuJoCo.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import sympy
from click.testing import CliRunner

from fingerlike_cli import api
from fingerlike_cli.cli import main

JOINTS = ["mcp", "pip"]
TENDONS = ["FDP", "EDC"]
RANGES = [(0.0, 1.5), (0.0, 1.6)]


def lengths():
    """Two route lengths of total degree 3 (m), with cross terms."""
    a, b = sympy.symbols("mcp pip")
    fdp = -sympy.Rational(9, 1000) * a - sympy.Rational(7, 1000) * b + sympy.Rational(2, 1000) * a ** 2 \
        + sympy.Rational(1, 1000) * a * b + sympy.Rational(4, 10000) * a ** 2 * b \
        - sympy.Rational(5, 10000) * b ** 3
    edc = sympy.Rational(8, 1000) * a + sympy.Rational(5, 1000) * b - sympy.Rational(15, 10000) * a ** 2 \
        + sympy.Rational(3, 10000) * a * b ** 2
    return (a, b), [fdp, edc]


def true_arms(poses):
    """r[i, t, j] = ∂ℓ_t/∂θ_j at each pose (k, tendons, joints)."""
    symbols, ls = lengths()
    f = sympy.lambdify(symbols, [[sympy.diff(ell, s) for s in symbols] for ell in ls], "numpy")
    return np.array([np.array(f(*q), dtype=float) for q in poses])


def poses(count, seed):
    rng = np.random.default_rng(seed)
    low, high = np.array(RANGES).T
    return low + (high - low) * rng.random((count, len(RANGES)))


def write_table(path, q, r, comment="# measured moment arms (m) at joint angles (rad)"):
    header = JOINTS + [f"{t}@{j}" for t in TENDONS for j in JOINTS]
    rows = [",".join(repr(float(v)) for v in (*qq, *rr.ravel())) for qq, rr in zip(q, r)]
    path.write_text("\n".join([comment, ",".join(header), *rows]) + "\n")
    return path


def network_G(network, q):
    G = api.solve(network).G
    f = sympy.lambdify(network.configuration_symbols, G, "numpy")
    return np.array([np.array(f(*p), dtype=float) for p in q])  # (k, joints, tendons)


def test_exact_moment_arms_give_back_G_exactly(tmp_path):
    table = write_table(tmp_path / "arms.csv", poses(40, 1), true_arms(poses(40, 1)))
    out = tmp_path / "arms.yaml"
    result = CliRunner().invoke(main, ["import", str(table), "--joints", ",".join(JOINTS),
                                       "--tendons", ",".join(TENDONS), "-o", str(out)])
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert f"file: {table} (40 rows, lines 3-42)" in text
    assert "polynomial of total degree 3" in text and "on 8 held-out rows" in text
    assert "FDP (columns FDP@mcp, FDP@pip)" in text and "G = -r^T" in text
    network = api.load(str(out))
    fresh = poses(60, 2)
    G = network_G(network, fresh)
    r = true_arms(fresh)
    assert np.abs(G + np.transpose(r, (0, 2, 1))).max() < 1e-9 * np.abs(r).max()
    # the constant is fixed to 0: the route lengths vanish at θ = 0
    route_lengths = re.findall(r'length: "([^"]+)"', text)
    assert len(route_lengths) == 2
    assert all(sympy.sympify(e).subs({"mcp": 0, "pip": 0}) == 0 for e in route_lengths)


def test_noisy_moment_arms_give_the_reported_error(tmp_path):
    q, noise = poses(200, 3), 2e-4  # 0.2 mm of measurement noise
    r = true_arms(q) + np.random.default_rng(4).normal(0, noise, (200, 2, 2))
    imported = api.import_arms(str(write_table(tmp_path / "noisy.csv", q, r)), JOINTS, TENDONS)
    (tmp_path / "noisy.yaml").write_text(imported.text)
    network = api.load(str(tmp_path / "noisy.yaml"))
    held = np.arange(4, 200, 5)  # every fifth row, never fitted
    G = network_G(network, q[held])
    for c, tendon in enumerate(imported.tendons):
        error = -G[:, :, c] - r[held, c, :]
        assert tendon.errors.poses == 40 and tendon.errors.sample == "held-out rows"
        assert tendon.errors.rms == pytest.approx(np.sqrt(np.mean(error ** 2)), rel=1e-9)
        assert tendon.errors.largest == pytest.approx(np.abs(error).max(), rel=1e-9)
        assert 0.7 * noise < tendon.errors.rms < 1.5 * noise  # the noise, and little else
        assert f"RMS {tendon.errors.rms * 1e3:.3g} mm" in imported.text
    truth = true_arms(poses(100, 5))
    G = network_G(network, poses(100, 5))
    assert np.sqrt(np.mean((G + np.transpose(truth, (0, 2, 1))) ** 2)) < noise


def test_few_rows_are_measured_in_sample_and_say_so(tmp_path):
    q = np.linspace(0, 1.5, 8).tolist()
    table = tmp_path / "few.csv"
    table.write_text("mcp,FDP\n" + "".join(f"{a!r},{-0.01 + 0.004 * a!r}\n" for a in q))
    result = CliRunner().invoke(main, ["import", str(table), "--joints", "mcp", "--tendons", "FDP",
                                       "--degree", "2"])
    assert result.exit_code == 0, result.output
    assert "on 8 rows, in-sample (too few rows to hold some out)" in result.output
    assert '"-0.01*mcp + 0.002*mcp**2"' in result.output  # ℓ' = r, ℓ(0) = 0


def test_joints_moved_one_at_a_time_leave_the_cross_terms_free_and_say_so(tmp_path):
    sweep = np.linspace(0, 1.5, 20)
    q = np.vstack([np.c_[sweep, 0 * sweep], np.c_[0 * sweep, sweep]])
    table = str(write_table(tmp_path / "one.csv", q, true_arms(q)))
    assert not api.import_arms(table, JOINTS, TENDONS).warnings  # degree 3: all determined
    imported = api.import_arms(table, JOINTS, TENDONS, degree=4)  # mcp²·pip² is not
    assert [w.message for w in imported.warnings] == [
        "the rows leave 1 combination of the degree-4 coefficients undetermined (joints moved "
        "one at a time leave some cross terms free): the fit is the least-squares one of least "
        "norm; lower --degree, or add rows that move several joints at once"]
    assert [(str(w.location), w.severity) for w in imported.warnings] == [(f"{table}:2:1", "warning")]  # the header
    assert "mcp**2*pip**2" not in imported.text


BAD = [
    ("", "bad.csv:1:1: error: the moment-arm file is empty: expected a header row "
         "`mcp,FDP`"),
    ("mcp,FDQ\n", "bad.csv:1:5: error: unknown column `FDQ`"),
    ("mcp,FDP,FDP\n", "bad.csv:1:9: error: the column `FDP` is given twice"),
    ("# angles\nFDP\n", "bad.csv:2:1: error: the header has no column `mcp`"),
    ("mcp,FDP\n0.1,0.01\n0.2, x\n", "bad.csv:3:6: error: `x` is not a number"),
    ("mcp,FDP\n0.1,\n", "bad.csv:2:5: error: the cell is empty"),
    # numbers as a network file writes them: float() alone takes these as 0.01, 0.1, 0.2
    ("mcp,FDP\n0.1,0.0_1\n", "bad.csv:2:5: error: `0.0_1` is not a number: digits are not grouped "
                             "with `_` (write `0.01`)"),
    ("mcp,FDP\n٠.١,0.01\n", "bad.csv:2:1: error: `٠.١` is not a number: write its digits as ASCII 0-9"),
    ("mcp,FDP\n０.２,0.01\n", "bad.csv:2:1: error: `０.２` is not a number: write its digits as ASCII 0-9"),
    ("mcp,FDP\n0.1,0.01,3\n", "bad.csv:2:10: error: this row has 3 cells, the header 2"),
    ("mcp,FDP\n45,0.01\n", "bad.csv:2:1: error: `45` is larger than 6.283 in magnitude: angles "
                           "are in rad (not degrees?)"),
    ("mcp,FDP\n0.5,12\n", "bad.csv:2:5: error: `12` is larger than 1 in magnitude: moment arms "
                          "are in m (not mm?)"),
    ("mcp,FDP\n0.5,nan\n", "bad.csv:2:5: error: `nan` is not a finite number"),
    ("mcp,FDP\n0.1,0.01\n", "bad.csv:1:1: error: only 1 data row: a degree-3 fit over 1 joint "
                            "has 3 coefficients"),
]


@pytest.mark.parametrize("content, message", BAD)
def test_a_bad_table_is_a_located_error_exit_1(tmp_path, monkeypatch, content, message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.csv").write_text(content)
    result = CliRunner().invoke(main, ["import", "bad.csv", "--joints", "mcp", "--tendons", "FDP"])
    assert result.exit_code == 1, result.output
    assert message in result.output and "Traceback" not in result.output


def test_every_bad_cell_is_reported_at_once(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.csv").write_text("mcp,FDP\n0.1,a\n0.2,0.01\n90,b\n")
    result = CliRunner().invoke(main, ["import", "bad.csv", "--joints", "mcp", "--tendons", "FDP"])
    assert result.exit_code == 1
    assert [line.split(": error")[0] for line in result.output.splitlines() if "error" in line] \
        == ["bad.csv:2:5", "bad.csv:4:1", "bad.csv:4:4"]


def test_a_table_too_large_or_not_utf8_is_an_error(tmp_path, monkeypatch):
    import fingerlike_cli.analyses.trajectory as trajectory

    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.csv").write_bytes(b"mcp,FDP\n0.1,\xff\n")
    result = CliRunner().invoke(main, ["import", "bad.csv", "--joints", "mcp", "--tendons", "FDP"])
    assert result.exit_code == 1 and "bad.csv:2:5: error: the file is not valid UTF-8" in result.output
    monkeypatch.setattr(trajectory, "MAX_CSV_BYTES", 10)  # the limit trajectories have
    result = CliRunner().invoke(main, ["import", "bad.csv", "--joints", "mcp", "--tendons", "FDP"])
    assert result.exit_code == 1 and "the moment-arm file is larger than" in result.output
    monkeypatch.setattr(trajectory, "MAX_CSV_BYTES", 1000)
    monkeypatch.setattr(trajectory, "MAX_ROWS", 2)
    (tmp_path / "bad.csv").write_text("mcp,FDP\n" + "0.1,0.01\n" * 3)
    result = CliRunner().invoke(main, ["import", "bad.csv", "--joints", "mcp", "--tendons", "FDP"])
    assert result.exit_code == 1 and "bad.csv:4:1: error: more than 2 data rows" in result.output


def test_pose_and_range_are_for_mjcf_models(tmp_path):
    table = tmp_path / "arms.csv"
    table.write_text("mcp,FDP\n" + "".join(f"{a / 10},{-0.01}\n" for a in range(10)))
    result = CliRunner().invoke(main, ["import", str(table), "--joints", "mcp", "--tendons", "FDP",
                                       "--pose", "pip=0.2"])
    assert result.exit_code == 2 and "--pose is for MJCF models" in result.output
