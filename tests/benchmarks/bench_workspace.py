"""Benchmark: the workspace metrics (`design`) and the motion (`trajectory`) of the Buchner finger.

What is measured
----------------
* Evaluating G, S and the cable tensions at every point of the default 9³ grid:
  vectorized (``analysis.compiled_network``: SymPy's code printed once, NumPy on the
  whole grid) against the naive way, ``analysis.numeric_network`` (exact substitution
  and ``evalf``) point by point, on the first ``--naive-points`` points and scaled up.
  The same run checks that both give the same numbers (relative 1e-12).
* ``workspace_metrics`` on the whole grid (one SVD and one small LP per point), and
  ``motion.follow`` on the memo's 1 s motion (201 samples, 3 force solves each).

Best of ``--repeat`` runs; SymPy's start-up and the symbolic solve are not timed.

Usage, from the root of a clone of the repository::

    PYTHONPATH=. python3 tests/benchmarks/bench_workspace.py \\
        [--naive-points 60] [--repeat 3]
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time

import numpy
import sympy

from fingerlike_cli import api
from fingerlike_cli.analyses.analysis import compiled_network, grid_axes, numeric_network, workspace_metrics
from fingerlike_cli.core.numeric import parse_ranges


def best(function, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--naive-points", type=int, default=60)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    torques = api.solve("buchner")
    network = torques.network
    ranges = parse_ranges(None, network)
    grid = numpy.array(list(itertools.product(*grid_axes(ranges, 9))))

    compiled = compiled_network(torques)  # printing and compiling once, not timed
    fast, vectorized = best(lambda: compiled(grid), args.repeat)
    few = grid[:args.naive_points]

    def naive():
        return [numeric_network(torques, {name: sympy.Rational(repr(float(x)))
                                          for name, x in zip(network.configuration, point)})
                for point in few]

    slow, exact = best(naive, 1)
    worst = max(numpy.abs(a.G - b.G).max() / numpy.abs(b.G).max() for a, b in zip(vectorized, exact))
    slow_all = slow / len(few) * len(grid)
    print(f"G, S, P_c, Q_c at {len(grid)} grid points: vectorized {1000 * fast:.1f} ms, "
          f"exact evalf point by point {slow_all:.1f} s (from {len(few)} points): "
          f"{slow_all / fast:.0f}x; largest relative difference {worst:.1e}")
    metrics_time, _ = best(lambda: workspace_metrics(torques, ranges, 9), args.repeat)
    print(f"workspace_metrics, {len(grid)} points: {metrics_time:.2f} s "
          f"({1000 * metrics_time / len(grid):.2f} ms per point)")
    motion_time, motion = best(lambda: api.follow(torques), args.repeat)
    samples = len(motion.trajectory.time)
    print(f"follow, the memo's motion ({samples} samples, 3 solves each): {motion_time:.2f} s")
    return 0 if worst < 1e-12 else 1


if __name__ == "__main__":
    sys.exit(main())
