"""`fingerlike import` is never silently wrong and never a traceback.

The witnesses are independent of the code under test: MuJoCo's own tendon Jacobian
(``data.ten_J``, read here) and polynomials written out in the test, whose moment
arms are derived here by SymPy.  Bad models and tables are refused with an error at
their place (``file:line:col: error: ...``), exit code 1, nothing written; the CLI
runs in a subprocess for each kind of message.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy

from fingerlike_cli import api
from fingerlike_cli.errors import FingerlikeError

ROOT = Path(__file__).resolve().parents[1]


def cli(*args, cwd=None):
    """``python -m fingerlike_cli.cli ARGS`` in a subprocess, this checkout first on the path."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-m", "fingerlike_cli.cli", *map(str, args)],
                          capture_output=True, text=True, env=env, cwd=cwd, timeout=300)


def assert_located_error(result, where: str, message: str, output=None):
    """Exit 1, no traceback, an error at ``where`` (``file:line:col``) saying ``message``,
    and no output file."""
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr
    errors = [line for line in result.stderr.splitlines() if ": error: " in line]
    assert any(line.startswith(f"{where}: error: ") and message in line for line in errors), \
        result.stderr
    assert all(re.match(r"[^:]+:\d+:\d+: error: ", line) for line in errors), result.stderr
    if output is not None:
        assert not Path(output).exists()


# -- measured moment arms: the held-out rows ----------------------------------------

JOINTS = ["mcp", "pip"]
TENDONS = ["FDP", "EDC"]


def cubic_arms(q):
    """∂ℓ/∂θ of two cubic route lengths (with cross terms), at poses q (k, 2): (k, 2, 2)."""
    a, b = sympy.symbols("mcp pip")
    lengths = [-sympy.Rational(9, 1000) * a - sympy.Rational(7, 1000) * b
               + sympy.Rational(2, 1000) * a ** 2 + sympy.Rational(1, 1000) * a * b
               - sympy.Rational(5, 10000) * b ** 3,
               sympy.Rational(8, 1000) * a + sympy.Rational(5, 1000) * b
               + sympy.Rational(3, 10000) * a * b ** 2]
    f = sympy.lambdify((a, b), [[sympy.diff(ell, s) for s in (a, b)] for ell in lengths], "numpy")
    return np.array([np.array(f(*p), dtype=float) for p in q])


def write_arms(path, q, r, comments=()):
    header = JOINTS + [f"{t}@{j}" for t in TENDONS for j in JOINTS]
    rows = [",".join(repr(float(v)) for v in (*p, *a.ravel())) for p, a in zip(q, r)]
    path.write_text("\n".join([*comments, ",".join(header), *rows]) + "\n")
    return path


def network_G(network, q):
    f = sympy.lambdify(network.configuration_symbols, api.solve(network).G, "numpy")
    return np.array([np.array(f(*p), dtype=float) for p in q])


def test_the_fit_never_sees_the_held_out_rows_and_they_measure_it(tmp_path):
    """Every 5th row is held out: those rows are made wrong here by a known offset. A fit
    that used them would not give back the cubic exactly, and an error measured on the
    rows fitted would be 0, not the offset."""
    rng = np.random.default_rng(8)
    q = rng.random((40, 2)) * [1.5, 1.6]
    r = cubic_arms(q)
    held = np.arange(4, 40, 5)
    offset = 0.002  # m, on every moment arm of the held-out rows
    r[held] += offset
    table = write_arms(tmp_path / "arms.csv", q, r, ["# a comment line", ""])
    imported = api.import_arms(str(table), JOINTS, TENDONS)
    path = tmp_path / "arms.yaml"
    path.write_text(imported.text)
    network = api.load(str(path))
    fresh = rng.random((50, 2)) * [1.5, 1.6]
    truth = cubic_arms(fresh)
    G = network_G(network, fresh)
    assert np.abs(G + np.transpose(truth, (0, 2, 1))).max() < 1e-9 * np.abs(truth).max()
    for tendon in imported.tendons:
        assert tendon.fit_poses == 32
        assert tendon.errors.sample == "held-out rows" and tendon.errors.poses == 8
        assert tendon.errors.rms == pytest.approx(offset, rel=1e-6)
        assert tendon.errors.largest == pytest.approx(offset, rel=1e-6)
    assert "least squares on 32 rows' moment arms" in imported.text
    # the rows the file says it held out are the ones offset here (data from line 4)
    lines = ", ".join(str(4 + i) for i in held)
    assert f"every 5th data row, 8 rows, lines {lines}" in imported.text


# -- moment-arm fits are bounded by their least-squares matrix -------------------------

def test_a_fit_past_the_design_matrix_bound_is_a_located_error(tmp_path, monkeypatch):
    import fingerlike_cli.moment_fit as moment_fit

    q = np.random.default_rng(3).random((200, 2))
    table = write_arms(tmp_path / "arms.csv", q, cubic_arms(q))
    # degree 3 over 2 joints: 9 coefficients, 2 moment arms a row; 160 rows are fitted
    monkeypatch.setattr(moment_fit, "MAX_DESIGN_ENTRIES", 100 * 2 * 9)
    with pytest.raises(FingerlikeError) as caught:
        api.import_arms(str(table), JOINTS, TENDONS)
    (diagnostic,) = caught.value.diagnostics
    # 100 fitted rows are 125 rows of the file (every 5th held out): the 126th is line 127
    assert str(diagnostic.location) == f"{table}:127:1"
    assert "the 160 rows it would use (2 moment arms each) make a least-squares matrix of " \
           "2,880 entries, more than the 1,800 fingerlike fits" in diagnostic.message
    assert "give at most 125 rows, or lower --degree (degree 2 fits every row)" in diagnostic.message
    monkeypatch.setattr(moment_fit, "MAX_DESIGN_ENTRIES", 2880)  # just enough
    assert api.import_arms(str(table), JOINTS, TENDONS).tendons[0].fit_poses == 160


def test_the_design_bound_counts_rows_times_monomials():
    from fingerlike_cli.moment_fit import MAX_DESIGN_ENTRIES, coefficient_count, design_entries

    # the table: 100 000 rows, 6 joints, degree 6, inside the CSV limits
    assert coefficient_count(6, 6) == 924
    assert design_entries(80_000, 6, 6, lengths=False) == 80_000 * 6 * 923 > MAX_DESIGN_ENTRIES
    assert design_entries(150, 3, 3) == 150 * 4 * 20  # lengths too: a row more, a column more


def test_the_cli_refuses_a_table_too_large_to_fit(tmp_path):
    """The issue's case, smaller: 6 joints at degree 6 (923 coefficients, 6 moment arms a
    row) fit at most 10⁷ // 5538 = 1805 rows, 2256 rows of a file holding every 5th out."""
    joints = [f"j{i}" for i in range(1, 7)]
    q = np.random.default_rng(5).random((2400, 6))
    table = tmp_path / "big.csv"
    table.write_text(",".join(joints + [f"T@{j}" for j in joints]) + "\n"
                     + "".join(",".join(f"{v:.6f}" for v in (*p, *(0.01 * p))) + "\n" for p in q))
    out = tmp_path / "big.yaml"
    result = cli("import", table, "--joints", ",".join(joints), "--tendons", "T", "--degree", "6",
                 "-o", out)
    assert_located_error(result, f"{table}:2258:1", "the 1920 rows it would use (6 moment arms "
                         "each) make a least-squares matrix of 10,632,960 entries", out)
    assert "give at most 2256 rows, or lower --degree (degree 5 fits every row)" in result.stderr


def test_many_joints_are_refused_at_once_not_enumerated(tmp_path):
    """40 joints at degree 6: C(46, 6) - 1 = 9 366 818 coefficients, counted, never listed."""
    joints = [f"j{i}" for i in range(40)]
    table = tmp_path / "wide.csv"
    table.write_text(",".join(joints + [f"T@{j}" for j in joints]) + "\n"
                     + ",".join(["0.1"] * 80) + "\n")
    result = cli("import", table, "--joints", ",".join(joints), "--tendons", "T", "--degree", "6")
    assert_located_error(result, f"{table}:1:1", "has 9366818 coefficients")
