"""Benchmark: configurations per second for the Buchner finger's G and S, three ways.

What is measured
----------------
The Buchner finger (``networks/buchner.yaml``, 3 joints, 5 muscles, 20
parameters) is solved once; then, at the same ``--points`` random
configurations θ ∈ [-1, 1]³ and one random parameter vector p ∈ [0.5, 2]²⁰:

* C: ``fingerlike export --c`` compiled with ``gcc -O2 -std=c99`` together with
  a driver that reads the configurations from a binary file and calls
  ``buchner_G`` and ``buchner_S`` for each (and, separately timed,
  ``buchner_GS``); timed inside C with ``clock()`` around the loop only, which
  passes over the points until 2·10⁷ configurations are done; best of
  ``--repeat``;
* Python batched: the module of ``fingerlike export --python``, ``G(thetas, p)``
  and ``S(thetas, p)`` on the whole (N, 3) array, best of ``--repeat``;
* lambdify point by point: ``sympy.lambdify((theta, p), [G, S])`` (NumPy
  backend) called once per configuration, on the first ``--lambdify-points``
  configurations, best of ``--repeat``.

Rates are configurations per second (G and S both computed); the ratios are
per configuration against lambdify.  The goals of the export issue: C ≥ 50×,
batched Python ≥ 10×.  Correctness is checked in the same run: all three
agree entrywise (relative difference below 1e-12, absolute near zero); the
exit status is 1 if they do not.  Export and compilation are not timed.

Usage, from the root of a clone of the repository::

    PYTHONPATH=. python3 tests/benchmarks/bench_export.py \\
        [--points 200000] [--lambdify-points 20000] [--repeat 3] [--json]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import platform
import shutil
import struct
import subprocess
import sys
import tempfile
from pathlib import Path
from time import perf_counter

ROOT = Path(__file__).resolve().parents[2]
FINGER = ROOT / "networks" / "buchner.yaml"
GOALS = {"C": 50.0, "Python batched": 10.0}
C_EVALUATIONS = 20_000_000  # the C loop runs over the points until this many are done

DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "buchner.h"

#define NG (buchner_N_THETA * buchner_N_INPUTS)

/* driver POINTS PASSES REPEAT thetas.bin p.bin out.bin: prints the best seconds of
   PASSES passes of the G+S loop over the points, and of the GS loop; writes G and S
   of every point to out.bin. */
int main(int argc, char **argv)
{
    long n, k, pass, passes;
    int r, repeat;
    double *theta, *out, p[buchner_N_P], best = 1e300, best_gs = 1e300;
    FILE *f;
    if (argc != 7) return 2;
    n = atol(argv[1]);
    passes = atol(argv[2]);
    repeat = atoi(argv[3]);
    theta = malloc(sizeof(double) * (size_t)(n * buchner_N_THETA));
    out = malloc(sizeof(double) * (size_t)(n * (NG + buchner_N_THETA)));
    if (!theta || !out) return 3;
    f = fopen(argv[4], "rb");
    if (!f || fread(theta, sizeof(double), (size_t)(n * buchner_N_THETA), f)
              != (size_t)(n * buchner_N_THETA)) return 4;
    fclose(f);
    f = fopen(argv[5], "rb");
    if (!f || fread(p, sizeof(double), buchner_N_P, f) != buchner_N_P) return 4;
    fclose(f);
    for (r = 0; r < repeat; ++r) {
        clock_t start = clock();
        double seconds;
        for (pass = 0; pass < passes; ++pass)
            for (k = 0; k < n; ++k) {
                double *o = out + k * (NG + buchner_N_THETA);
                buchner_G(theta + k * buchner_N_THETA, p, o);
                buchner_S(theta + k * buchner_N_THETA, p, o + NG);
            }
        seconds = (double)(clock() - start) / CLOCKS_PER_SEC;
        if (seconds < best) best = seconds;
        start = clock();
        for (pass = 0; pass < passes; ++pass)
            for (k = 0; k < n; ++k) {
                double *o = out + k * (NG + buchner_N_THETA);
                buchner_GS(theta + k * buchner_N_THETA, p, o, o + NG);
            }
        seconds = (double)(clock() - start) / CLOCKS_PER_SEC;
        if (seconds < best_gs) best_gs = seconds;
    }
    printf("%.9g %.9g\n", best, best_gs);
    f = fopen(argv[6], "wb");
    if (!f) return 5;
    fwrite(out, sizeof(double), (size_t)(n * (NG + buchner_N_THETA)), f);
    fclose(f);
    free(theta);
    free(out);
    return 0;
}
"""


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", type=int, default=200_000,
                        help="configurations for C and batched Python (default 200000)")
    parser.add_argument("--lambdify-points", type=int, default=20_000,
                        help="configurations for point-by-point lambdify (default 20000)")
    parser.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    parser.add_argument("--seed", type=int, default=1992)
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    return parser.parse_args(argv)


def best_of(repeat, run):
    best = float("inf")
    result = None
    for _ in range(repeat):
        start = perf_counter()
        result = run()
        best = min(best, perf_counter() - start)
    return best, result


def agree(a, b) -> float:
    """The largest difference relative to |b|, or to the entry's median magnitude over all
    points where |b| is smaller (an entry that cancels to nearly zero at some θ is
    compared on the scale of its terms); absolute for entries that are zero."""
    import numpy

    typical = numpy.median(numpy.abs(b), axis=0)
    scale = numpy.maximum(numpy.abs(b), typical)
    diff = numpy.abs(a - b)
    return float(numpy.max(numpy.where(scale > 0, diff / numpy.where(scale > 0, scale, 1), diff)))


def compiler_and_finger(program: str):
    """(the C compiler, the solved Buchner finger), or None (said on stderr) without gcc."""
    from fingerlike_cli.network.model import load_network
    from fingerlike_cli.solver.torques import actuator_torques

    gcc = shutil.which("gcc") or shutil.which("cc")
    if gcc is None:
        print(f"{program}: no C compiler (gcc) found", file=sys.stderr)
        return None
    return gcc, actuator_torques(load_network(str(FINGER)))


def main(argv=None) -> int:
    import numpy
    import sympy

    from fingerlike_cli import __version__
    from fingerlike_cli.outputs import export

    args = parse_args(argv)
    found = compiler_and_finger("bench_export")
    if found is None:
        return 2
    gcc, torques = found
    network = torques.network
    rows, cols = torques.G.shape
    rng = numpy.random.default_rng(args.seed)
    thetas = rng.uniform(-1.0, 1.0, size=(args.points, rows))
    p = rng.uniform(0.5, 2.0, size=len(network.parameters))
    figures = {}
    with tempfile.TemporaryDirectory(prefix="bench_export_") as tmp:
        folder = Path(tmp)
        # C
        export.export(torques, "c", folder)
        (folder / "bench.c").write_text(DRIVER)
        subprocess.run([gcc, "-O2", "-std=c99", "-Wall", "-Wextra", "-pedantic", "bench.c",
                        "buchner.c", "-o", "bench", "-lm"], cwd=folder, check=True)
        (folder / "thetas.bin").write_bytes(numpy.ascontiguousarray(thetas).tobytes())
        (folder / "p.bin").write_bytes(struct.pack(f"{len(p)}d", *p))
        passes = max(1, C_EVALUATIONS // args.points)  # long enough for clock()
        result = subprocess.run([str(folder / "bench"), str(args.points), str(passes),
                                 str(args.repeat),
                                 "thetas.bin", "p.bin", "out.bin"], cwd=folder, check=True,
                                capture_output=True, text=True)
        c_seconds, c_gs_seconds = (float(v) for v in result.stdout.split())
        c_out = numpy.fromfile(folder / "out.bin").reshape(args.points, rows * cols + rows)
        c_G, c_S = c_out[:, :rows * cols].reshape(-1, rows, cols), c_out[:, rows * cols:]
        # Python, batched
        (module_path,) = export.export(torques, "python", folder)
        spec = importlib.util.spec_from_file_location("buchner_generated", module_path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        py_seconds, (py_G, py_S) = best_of(args.repeat,
                                           lambda: (module.G(thetas, p), module.S(thetas, p)))
    # lambdify, point by point
    theta_symbols = list(network.configuration_symbols)
    p_symbols = [network.symbols[q.name] for q in network.parameters]
    f = sympy.lambdify((theta_symbols, p_symbols), [torques.G, torques.S], modules="numpy")
    m = min(args.lambdify_points, args.points)

    def pointwise():
        return [f(thetas[k], p) for k in range(m)]

    lam_seconds, lam = best_of(args.repeat, pointwise)
    lam_G = numpy.array([g for g, _ in lam], dtype=float)
    lam_S = numpy.array([s for _, s in lam], dtype=float).reshape(m, rows)

    c_points = args.points * passes
    rate = {"C (G, S)": c_points / c_seconds, "C (GS)": c_points / c_gs_seconds,
            "Python batched": args.points / py_seconds, "lambdify pointwise": m / lam_seconds}
    ratio = {k: v / rate["lambdify pointwise"] for k, v in rate.items()}
    differences = {
        "C vs Python": max(agree(c_G, py_G), agree(c_S, py_S)),
        "C vs lambdify": max(agree(c_G[:m], lam_G), agree(c_S[:m], lam_S)),
        "Python vs lambdify": max(agree(py_G[:m], lam_G), agree(py_S[:m], lam_S)),
    }
    goals = {"C": ratio["C (G, S)"] >= GOALS["C"],
             "Python batched": ratio["Python batched"] >= GOALS["Python batched"]}
    figures = {
        "meta": {"network": str(FINGER.relative_to(ROOT)), "fingerlike": __version__,
                 "sympy": sympy.__version__, "numpy": numpy.__version__,
                 "python": platform.python_version(), "machine": platform.machine(),
                 "compiler": subprocess.run([gcc, "--version"], capture_output=True,
                                            text=True).stdout.splitlines()[0],
                 "points": args.points, "c_passes": passes, "lambdify_points": m,
                 "repeat": args.repeat},
        "configurations_per_second": rate, "speedup_vs_lambdify": ratio,
        "max_relative_difference": differences, "goals_met": goals,
    }
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        meta = figures["meta"]
        print(f"Buchner finger G ({rows}x{cols}) and S ({rows}): {meta['points']} configurations "
              f"(C: {passes} passes over them; lambdify: {m}), best of {meta['repeat']}; "
              f"{meta['compiler']}, "
              f"Python {meta['python']}, SymPy {meta['sympy']}, NumPy {meta['numpy']}")
        print(f"{'method':<20} {'configurations/s':>18} {'µs/configuration':>17} "
              f"{'× lambdify':>11}")
        for key, value in rate.items():
            print(f"{key:<20} {value:>18,.0f} {1e6 / value:>17.3f} {ratio[key]:>11.1f}")
        for key, value in differences.items():
            print(f"max relative difference, {key}: {value:.2e}")
        for key, met in goals.items():
            print(f"goal {key} ≥ {GOALS[key]:g}× lambdify: {'met' if met else 'MISSED'}")
    if max(differences.values()) > 1e-12:
        print("FAILED: the three evaluations disagree", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
