"""Benchmark: the Buchner finger's G and S in C, one call per configuration vs the batch.

What is measured
----------------
The Buchner finger (``networks/buchner.yaml``, 3 joints, 5 muscles, 20
parameters) is solved once and exported with ``fingerlike export --c``; the
export is compiled with ``gcc -O2 -std=c99`` (``--cflags`` to change that)
together with a driver that reads ``--points`` random configurations
θ ∈ [-1, 1]³ and one random parameter vector p ∈ [0.5, 2]²⁰ from binary files.
For each number of points the driver times, with ``clock()`` (CPU time) around
the loop only, passing over the points until about 2·10⁷ configurations are
done:

* one call per configuration: ``buchner_GS(theta + 3k, p, G + 15k, S + 3k)``
  in a C loop (and ``buchner_G`` + ``buchner_S``, as ``bench_export.py`` does);
* the batch: ``buchner_GS_batch(n, theta, p, G, S)``, which computes what
  depends on p alone once per call and then loops over the n configurations;
* the floor: ``memcpy`` of one precomputed G and S into every configuration's
  place, the 18 stores per configuration and no arithmetic; no evaluation of G
  and S into this layout can beat it.

The three are interleaved ``--repeat`` times and the medians reported, as
configurations per second (G and S both computed), with the ratio of the batch
to one ``buchner_GS`` call per configuration; the goal of issue 15 is ≥ 2×.
The default sizes are 1000 points (the 168 kB of θ, G and S stay in the
cache: the arithmetic is measured) and 200000 (27 MB: the stores of G and S
go to memory, and both ways are limited by them).  Correctness is checked in
the same run: the batch and the single calls agree entrywise to 1e-12
(relative, absolute near zero); the exit status is 1 if they do not.  Export
and compilation are not timed.  The operation counts (``sympy.count_ops``)
of the two ways are printed too.

Usage, from the root of a clone of the repository::

    PYTHONPATH=. python3 tests/benchmarks/bench_batch.py \\
        [--points 1000 200000] [--repeat 7] [--cflags "-O2 -std=c99"] [--json]
"""

from __future__ import annotations

import argparse
import json
import platform
import shlex
import statistics
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

from bench_export import FINGER, ROOT, agree, compiler_and_finger  # beside this file

GOAL = 2.0  # the batch per configuration vs one call per configuration
C_EVALUATIONS = 20_000_000  # each timed loop passes over the points until this many are done

DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "buchner.h"

#define NG (buchner_N_THETA * buchner_N_INPUTS)
#define NS buchner_N_THETA

static double seconds_since(clock_t start)
{
    return (double)(clock() - start) / CLOCKS_PER_SEC;
}

/* driver POINTS PASSES REPEAT thetas.bin p.bin single.bin batch.bin: prints one line per
   repetition, the seconds of PASSES passes over the points of (1) one buchner_GS call per
   configuration, (2) buchner_G and buchner_S per configuration, (3) buchner_GS_batch over
   them, (4) memcpy of one G and S to every configuration (the floor: the stores alone);
   writes G and S of every point from (1) and from (3). */
int main(int argc, char **argv)
{
    long n, k, pass, passes;
    int r, repeat;
    double *theta, *G, *S, *Gb, *Sb, p[buchner_N_P], g[NG], s[NS];
    FILE *f;
    if (argc != 8) return 2;
    n = atol(argv[1]);
    passes = atol(argv[2]);
    repeat = atoi(argv[3]);
    theta = malloc(sizeof(double) * (size_t)(n * buchner_N_THETA));
    G = malloc(sizeof(double) * (size_t)(n * NG));
    S = malloc(sizeof(double) * (size_t)(n * NS));
    Gb = malloc(sizeof(double) * (size_t)(n * NG));
    Sb = malloc(sizeof(double) * (size_t)(n * NS));
    if (!theta || !G || !S || !Gb || !Sb) return 3;
    f = fopen(argv[4], "rb");
    if (!f || fread(theta, sizeof(double), (size_t)(n * buchner_N_THETA), f)
              != (size_t)(n * buchner_N_THETA)) return 4;
    fclose(f);
    f = fopen(argv[5], "rb");
    if (!f || fread(p, sizeof(double), buchner_N_P, f) != buchner_N_P) return 4;
    fclose(f);
    for (r = 0; r < repeat; ++r) {
        clock_t start = clock();
        double single, separate, batch, stores;
        for (pass = 0; pass < passes; ++pass)
            for (k = 0; k < n; ++k)
                buchner_GS(theta + k * buchner_N_THETA, p, G + k * NG, S + k * NS);
        single = seconds_since(start);
        start = clock();
        for (pass = 0; pass < passes; ++pass)
            for (k = 0; k < n; ++k) {
                buchner_G(theta + k * buchner_N_THETA, p, G + k * NG);
                buchner_S(theta + k * buchner_N_THETA, p, S + k * NS);
            }
        separate = seconds_since(start);
        start = clock();
        for (pass = 0; pass < passes; ++pass)
            buchner_GS_batch((size_t)n, theta, p, Gb, Sb);
        batch = seconds_since(start);
        memcpy(g, Gb, sizeof g);
        memcpy(s, Sb, sizeof s);
        start = clock();
        for (pass = 0; pass < passes; ++pass)
            for (k = 0; k < n; ++k) {
                memcpy(G + k * NG, g, sizeof g);
                memcpy(S + k * NS, s, sizeof s);
            }
        stores = seconds_since(start);
        for (k = 0; k < n; ++k)  /* (1) once more, untimed: its values are written out */
            buchner_GS(theta + k * buchner_N_THETA, p, G + k * NG, S + k * NS);
        printf("%.9g %.9g %.9g %.9g\n", single, separate, batch, stores);
    }
    f = fopen(argv[6], "wb");
    if (!f) return 5;
    fwrite(G, sizeof(double), (size_t)(n * NG), f);
    fwrite(S, sizeof(double), (size_t)(n * NS), f);
    fclose(f);
    f = fopen(argv[7], "wb");
    if (!f) return 5;
    fwrite(Gb, sizeof(double), (size_t)(n * NG), f);
    fwrite(Sb, sizeof(double), (size_t)(n * NS), f);
    fclose(f);
    free(theta);
    free(G);
    free(S);
    free(Gb);
    free(Sb);
    return 0;
}
"""


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", type=int, nargs="+", default=[1000, 200_000],
                        help="numbers of configurations, one measurement each "
                             "(default 1000 200000)")
    parser.add_argument("--repeat", type=int, default=7,
                        help="interleaved runs, the median reported (default 7)")
    parser.add_argument("--cflags", default="-O2 -std=c99",
                        help='compiler flags (default "-O2 -std=c99")')
    parser.add_argument("--seed", type=int, default=1992)
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    return parser.parse_args(argv)


def operations(torques) -> dict:
    """``sympy.count_ops`` of NAME_GS and of NAME_GS_batch (per configuration, once)."""
    import sympy

    from fingerlike_cli.outputs import codegen

    lay = codegen.layout(torques.network)
    blocks = codegen._blocks(torques, lay)

    def count(pairs):
        return sum(int(sympy.count_ops(expr)) for expr in pairs)

    single, batch = blocks["GS"], blocks["GS_batch"]
    return {"GS per configuration": count([e for _, e in single.temporaries]
                                          + [e.expr for e in single.entries]),
            "GS_batch per configuration": count([e for _, e in batch.temporaries]
                                                + [e.expr for e in batch.entries]),
            "GS_batch once per call": count([e for _, e in batch.constants])}


def measure(folder: Path, points: int, repeat: int, rng, rows, cols, p) -> dict:
    import numpy

    thetas = rng.uniform(-1.0, 1.0, size=(points, rows))
    (folder / "thetas.bin").write_bytes(numpy.ascontiguousarray(thetas).tobytes())
    (folder / "p.bin").write_bytes(struct.pack(f"{len(p)}d", *p))
    passes = max(1, C_EVALUATIONS // points)
    result = subprocess.run([str(folder / "bench"), str(points), str(passes), str(repeat),
                             "thetas.bin", "p.bin", "single.bin", "batch.bin"], cwd=folder,
                            check=True, capture_output=True, text=True)
    runs = [[float(v) for v in line.split()] for line in result.stdout.splitlines()]
    done = points * passes
    rates = {"GS, one call per configuration": [done / r[0] for r in runs],
             "G + S, one call each per configuration": [done / r[1] for r in runs],
             "GS_batch": [done / r[2] for r in runs],
             "stores alone (memcpy of one G, S)": [done / r[3] for r in runs]}
    medians = {k: statistics.median(v) for k, v in rates.items()}
    ng = points * rows * cols
    single = numpy.fromfile(folder / "single.bin")
    batch = numpy.fromfile(folder / "batch.bin")
    difference = max(agree(batch[:ng].reshape(points, -1), single[:ng].reshape(points, -1)),
                     agree(batch[ng:].reshape(points, -1), single[ng:].reshape(points, -1)))
    return {"points": points, "passes": passes, "configurations_per_second": medians,
            "ranges": {k: [min(v), max(v)] for k, v in rates.items()},
            "batch_vs_one_call": medians["GS_batch"] / medians["GS, one call per configuration"],
            "stores_alone_vs_one_call": (medians["stores alone (memcpy of one G, S)"]
                                         / medians["GS, one call per configuration"]),
            "max_relative_difference": difference}


def main(argv=None) -> int:
    import numpy
    import sympy

    from fingerlike_cli import __version__
    from fingerlike_cli.outputs import export

    args = parse_args(argv)
    found = compiler_and_finger("bench_batch")
    if found is None:
        return 2
    gcc, torques = found
    rows, cols = torques.G.shape
    rng = numpy.random.default_rng(args.seed)
    p = rng.uniform(0.5, 2.0, size=len(torques.network.parameters))
    with tempfile.TemporaryDirectory(prefix="bench_batch_") as tmp:
        folder = Path(tmp)
        export.export(torques, "c", folder)
        (folder / "bench.c").write_text(DRIVER)
        subprocess.run([gcc, *shlex.split(args.cflags), "-Wall", "-Wextra", "-pedantic",
                        "bench.c", "buchner.c", "-o", "bench", "-lm"], cwd=folder, check=True)
        results = [measure(folder, n, args.repeat, rng, rows, cols, p) for n in args.points]
    compiler = subprocess.run([gcc, "--version"], capture_output=True,
                              text=True).stdout.splitlines()[0]
    figures = {
        "meta": {"network": str(FINGER.relative_to(ROOT)), "fingerlike": __version__,
                 "sympy": sympy.__version__, "python": platform.python_version(),
                 "machine": platform.machine(), "compiler": compiler, "cflags": args.cflags,
                 "repeat": args.repeat},
        "operations": operations(torques),
        "results": results,
        "goal_met": {str(r["points"]): r["batch_vs_one_call"] >= GOAL for r in results},
    }
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        meta = figures["meta"]
        print(f"Buchner finger G ({rows}x{cols}) and S ({rows}) in C: {compiler}, "
              f"{meta['cflags']}; CPU time (clock()), median of {meta['repeat']} interleaved runs")
        ops = figures["operations"]
        print(f"operations (sympy.count_ops): buchner_GS {ops['GS per configuration']} per "
              f"configuration; buchner_GS_batch {ops['GS_batch per configuration']} per "
              f"configuration + {ops['GS_batch once per call']} once per call")
        for r in results:
            print(f"\n{r['points']} configurations, {r['passes']} passes over them:")
            print(f"  {'method':<40} {'configurations/s':>18} {'ns/configuration':>17} "
                  f"{'range (M/s)':>15}")
            for key, value in r["configurations_per_second"].items():
                low, high = r["ranges"][key]
                print(f"  {key:<40} {value:>18,.0f} {1e9 / value:>17.2f} "
                      f"{low / 1e6:>7.1f}-{high / 1e6:<7.1f}")
            met = "met" if r["batch_vs_one_call"] >= GOAL else "MISSED"
            print(f"  batch / one GS call per configuration: {r['batch_vs_one_call']:.2f}x "
                  f"(goal >= {GOAL:g}x: {met}); the stores alone: "
                  f"{r['stores_alone_vs_one_call']:.2f}x; max relative difference "
                  f"{r['max_relative_difference']:.1e}")
    if max(r["max_relative_difference"] for r in results) > 1e-12:
        print("\nFAILED: the batch and the single calls disagree", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
