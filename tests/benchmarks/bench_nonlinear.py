"""Benchmark: one solve at a point of the nonlinear Buchner finger, library vs scipy.

What is measured
----------------
``networks/buchner_toe.yaml`` (the Buchner finger with toe-region hood tendons; its
tableau has 14 node positions and 20 x and 20 f: 54 unknowns) is compiled once with
``api.newton_system`` (timed separately).  At ``--points`` random points, θ uniform in
the links' ranges and F1 log-uniform in [0.05, 50] N (the hood's toe regions end near
0.3 and 0.8 N of band force), F2..F5 ∈ [0, 20] N, each of these is timed
with ``time.perf_counter`` around one solve, ``--repeat`` times (the median kept):

* the library: ``system.solve(θ, u)`` — the linearized start, Newton's method with the
  exact Jacobian, the smoothness and uniqueness checks, and the local G = ∂τ/∂u;
* ``scipy.optimize.root`` (``hybr``, MINPACK) on the same residuals (the library's
  compiled tableau residual, no Jacobian given: finite differences), from the same
  linearized start; it returns the solution only, no G.

* the exported C (``fingerlike export buchner_toe --c``, compiled ``gcc -O2 -std=c99``
  with a driver): ``buchner_toe_newton(theta, u, p, 50, tau, G, S, &iterations)`` over
  the same points, looped until about 0.5 s of CPU time (``clock()``), as µs a solve;
  it returns τ, the local G and S, like the library.

The library and scipy must agree on every x and f to 1e-9 (relative, absolute 1e-12
near zero), and the C on τ, G and S with the library to 1e-10 (relative to the largest
entry, at least 1e-3); the exit status is 1 if they do not.  The goals of issue 16 are
≤ 10 ms a solve in the library and ≤ 5 µs in the exported C.
BLAS threads are limited to one (``OPENBLAS_NUM_THREADS=1`` is set before NumPy loads
unless already set): on a shared 2-core machine OpenBLAS's threads cost more than
the 54×54 solves they would split.

Usage, from the root of a clone of the repository::

    PYTHONPATH=. python3 tests/benchmarks/bench_nonlinear.py \\
        [--points 200] [--repeat 5] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    import numpy
    from scipy.optimize import root

    from fingerlike_cli import api

    started = time.perf_counter()
    system = api.newton_system("buchner_toe")
    compile_time = time.perf_counter() - started
    network = system.network
    ranges = network.mechanism.ranges()
    rng = random.Random(16)
    points = []
    for _ in range(args.points):
        theta = {n: rng.uniform(*ranges[n]) for n in network.configuration}
        u = {n: 10 ** rng.uniform(-1.3, 1.7) if n == "F1" else rng.uniform(0, 20)
             for n in network.inputs}
        points.append((theta, u))

    def start(theta_vector, u_vector):
        z = numpy.zeros(system.size)
        J = system.jacobian(z, theta_vector, u_vector, linear=True)
        r = system._constant @ z
        r[system.n + system.nb:] = system._linear(*system._split(z), theta_vector, u_vector)
        return numpy.linalg.solve(J, -r)

    library, plain, worst = [], [], 0.0
    for theta, u in points:
        th = numpy.array([theta[n] for n in network.configuration])
        uv = numpy.array([u[n] for n in network.inputs])
        times_lib, times_scipy = [], []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            got = system.solve(theta, u)
            times_lib.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            sol = root(lambda z: system.residual(z, th, uv), start(th, uv), method="hybr",
                       tol=1e-13)
            times_scipy.append(time.perf_counter() - t0)
        library.append(statistics.median(times_lib))
        plain.append(statistics.median(times_scipy))
        layout = system.tableau.layout
        for b in layout.branches:
            for value, column in ((got.x[b], layout.x_column(b)), (got.f[b], layout.f_column(b))):
                other = sol.x[column]
                worst = max(worst, abs(value - other) / max(abs(other), 1e-3))
    c_us, c_worst = exported_c(network, system, points)
    result = {
        "network": "buchner_toe", "unknowns": system.size, "points": args.points,
        "compile_s": compile_time,
        "library_solve_ms_median": 1e3 * statistics.median(library),
        "library_solve_ms_max": 1e3 * max(library),
        "scipy_root_ms_median": 1e3 * statistics.median(plain),
        "scipy_root_ms_max": 1e3 * max(plain),
        "largest_relative_difference": worst,
        "c_solve_us": c_us,
        "c_largest_relative_difference": c_worst,
    }
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        for key, value in result.items():
            print(f"{key:32} {value:.4g}" if isinstance(value, float) else f"{key:32} {value}")
    return 0 if worst <= 1e-9 and c_worst <= 1e-10 else 1


DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "buchner_toe_newton.h"
int main(int argc, char **argv)
{
    int n = atoi(argv[1]), np = atoi(argv[2]);
    double *theta = malloc(sizeof(double) * 3 * n), *u = malloc(sizeof(double) * 5 * n);
    double *p = malloc(sizeof(double) * np), *out = malloc(sizeof(double) * 21 * n);
    FILE *in = fopen(argv[3], "rb");
    if (fread(theta, sizeof(double), 3 * n, in) != (size_t)(3 * n) ||
        fread(u, sizeof(double), 5 * n, in) != (size_t)(5 * n) ||
        fread(p, sizeof(double), np, in) != (size_t)np) return 2;
    fclose(in);
    long done = 0; int it; clock_t start = clock(), now;
    do {
        for (int k = 0; k < n; ++k)
            if (buchner_toe_newton(theta + 3 * k, u + 5 * k, p, 50, out + 21 * k,
                                   out + 21 * k + 3, out + 21 * k + 18, &it) != 1) return 3;
        done += n;
        now = clock();
    } while (now - start < CLOCKS_PER_SEC / 2);
    printf("%.6g\n", 1e6 * (double)(now - start) / CLOCKS_PER_SEC / (double)done);
    FILE *o = fopen(argv[4], "wb");
    fwrite(out, sizeof(double), 21 * n, o);
    fclose(o);
    return 0;
}
"""


def exported_c(network, system, points):
    """µs a solve of the exported C over ``points``, and its largest difference."""
    import shutil
    import subprocess
    import tempfile
    from pathlib import Path

    import numpy

    from fingerlike_cli import api

    if not shutil.which("gcc"):
        return float("nan"), 0.0
    folder = Path(tempfile.mkdtemp())
    api.write(api.export_network(network, "c"), folder)
    (folder / "driver.c").write_text(DRIVER)
    subprocess.run(["gcc", "-O2", "-std=c99", "-o", str(folder / "driver"), str(folder / "driver.c"),
                    str(folder / "buchner_toe_newton.c"), "-I", str(folder), "-lm"], check=True)
    theta = numpy.array([[t[n] for n in network.configuration] for t, _ in points])
    u = numpy.array([[v[n] for n in network.inputs] for _, v in points])
    p = numpy.array([float(q.value) for q in network.parameters])
    numpy.concatenate([theta.ravel(), u.ravel(), p]).tofile(folder / "in.bin")
    run = subprocess.run([str(folder / "driver"), str(len(points)), str(len(p)),
                          str(folder / "in.bin"), str(folder / "out.bin")],
                         capture_output=True, text=True, check=True)
    out = numpy.fromfile(folder / "out.bin").reshape(len(points), 21)
    worst = 0.0
    for (t, v), row in zip(points, out):
        want = system.solve(t, v)
        for got, ref in ((row[:3], want.tau), (row[3:18].reshape(3, 5), want.G), (row[18:], want.S)):
            ref = numpy.asarray(ref)
            worst = max(worst, numpy.max(numpy.abs(got - ref)) / max(numpy.max(numpy.abs(ref)), 1e-3))
    return float(run.stdout), worst


if __name__ == "__main__":
    sys.exit(main())
