"""Benchmark: load and solve of N-finger hands, and how they grow with N (issue 15).

What is measured
----------------
For each N in ``--fingers`` (default 1, 5, 20, 40, 100) the hand of
:mod:`scale_networks` (N copies of ``networks/buchner.yaml`` on its reference) is
generated as text, then, in one process, CPU time (``time.process_time``), SymPy's
cache cleared before each run, best of ``--repeat``:

* load: text -> validated network (``loader.load_text`` + ``model.build_network``);
* solve: ``torques.actuator_torques`` (direction, augmentation, tableau, sparse exact
  solve, G and S);
* dense: ``bench_solver.dense``, the dense tableau's ``LUsolve`` and G, S the naive
  way (one run, up to ``--max-dense`` fingers);
* linsolve: ``sympy.linsolve`` of the same dense tableau, G and S as for the dense
  run (one run, up to ``--max-linsolve`` fingers).

Printed: the table, the ratios of load + solve to the smallest hand of at least five
fingers (the issue's targets: 40 fingers <= 10x, 100 fingers <= 25x the 5-finger time),
the dense and linsolve times over ours, and the growth exponent k of
time ~ N^k, fitted by least squares on log-log (over all sizes, and over N >= 5).
Every solver's G and S must equal ours (``cancel(a - b) == 0``); the exit status is 1
if one differs.

``--chains`` (default 250,500,1000,2000,4000 springs) adds the other shape: one cable
through n springs in series, a single independent part of about n branches, whose
elimination is one long sweep; load and solve per chain, their growth exponent in n,
and G = r, S = 0 checked on each.

Usage, from the root of a clone of the repository::

    PYTHONPATH=. python tests/benchmarks/bench_scale.py \\
        [--fingers 1,5,20,40,100] [--chains 250,500,1000,2000,4000] [--repeat 3]
        [--max-dense 5] [--max-linsolve 5] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
from pathlib import Path
from time import process_time

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_solver import dense, differences, hand_arguments, naive_torques  # noqa: E402
from scale_networks import (FINGER, chain_document, hand_document, load_finger,  # noqa: E402
                            network_of, text_of)


def cpu_timed(function, *args):
    """(CPU seconds, result) of one call, SymPy's cache cleared first."""
    from sympy.core.cache import clear_cache

    clear_cache()
    start = process_time()
    result = function(*args)
    return process_time() - start, result


def best(repeat: int, function, *args):
    runs = [cpu_timed(function, *args) for _ in range(repeat)]
    return min(s for s, _ in runs), runs[-1][1]


def linsolve_torques(network):
    """(seconds, G, S) with ``sympy.linsolve`` on the dense tableau."""
    import sympy

    from fingerlike_cli.solver.torques import network_tableau

    def run():
        tableau = network_tableau(network)
        T, rhs = tableau.matrix(), tableau.rhs()
        unknowns = sympy.symbols(f"w0:{T.cols}")
        (solution,) = sympy.linsolve((T, rhs), unknowns)
        return naive_torques(tableau, sympy.Matrix(solution))

    seconds, (G, S) = cpu_timed(run)
    return seconds, G, S


def measure(finger, n: int, args) -> dict:
    from fingerlike_cli.solver.torques import actuator_torques

    text = text_of(hand_document(finger, n))
    row = {"fingers": n, "load_s": None, "solve_s": None, "dense_lu_s": None,
           "dense_total_s": None, "linsolve_s": None, "problems": []}
    row["load_s"], network = best(args.repeat, network_of, text, f"<hand{n}>")
    row["branches"] = len(network.branches)
    row["solve_s"], torques = best(args.repeat, actuator_torques, network)
    row["total_s"] = row["load_s"] + row["solve_s"]
    if n <= args.max_dense:
        row["dense_lu_s"], row["dense_total_s"], G, S = dense(network)
        row["problems"] += differences("ours vs dense LUsolve", torques.G, torques.S, G, S)
    if n <= args.max_linsolve:
        row["linsolve_s"], G, S = linsolve_torques(network)
        row["problems"] += differences("ours vs linsolve", torques.G, torques.S, G, S)
    return row


def measure_chain(n: int, repeat: int) -> dict:
    import sympy

    from fingerlike_cli.solver.torques import actuator_torques

    text = text_of(chain_document(n))
    row = {"springs": n}
    row["load_s"], network = best(repeat, network_of, text, f"<chain{n}>")
    row["branches"] = len(network.branches)
    row["solve_s"], torques = best(repeat, actuator_torques, network)
    row["total_s"] = row["load_s"] + row["solve_s"]
    expected = sympy.Matrix([[network.symbols["r"]]]), sympy.Matrix([[0]])
    row["problems"] = [] if (torques.G, torques.S) == expected else [f"chain {n}: G, S wrong"]
    return row


def chain_table(rows: list) -> str:
    lines = [("springs", "branches", "load (s)", "solve (s)", "load+solve (s)", "check")]
    for r in rows:
        lines.append((str(r["springs"]), str(r["branches"]), f"{r['load_s']:.3f}",
                      f"{r['solve_s']:.3f}", f"{r['total_s']:.3f}",
                      "ok" if not r["problems"] else "DIFFERS"))
    widths = [max(len(line[i]) for line in lines) for i in range(len(lines[0]))]
    text = "\n".join("  ".join(c.rjust(w) for c, w in zip(line, widths)) for line in lines)
    k = {key: slope(rows, key, size="springs") for key in ("load_s", "solve_s", "total_s")}
    return text + (f"\ngrowth exponent in n: load {cell(k['load_s'], '.2f')}, solve "
                   f"{cell(k['solve_s'], '.2f')}, load+solve {cell(k['total_s'], '.2f')}"
                   " (1.00 is linear)")


def slope(rows: list, key: str, smallest: int = 1, size: str = "fingers"):
    """k of time ~ N^k by least squares on (log N, log time); None for fewer than 2 sizes."""
    points = [(math.log(r[size]), math.log(r[key])) for r in rows
              if r[size] >= smallest and r[key]]
    if len(points) < 2:
        return None
    mx = sum(x for x, _ in points) / len(points)
    my = sum(y for _, y in points) / len(points)
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx else None


def add_ratios(rows: list) -> dict:
    base = next((r for r in rows if r["fingers"] >= 5), rows[0])
    for r in rows:
        r["vs_base"] = r["total_s"] / base["total_s"]
        r["lu_ratio"] = r["dense_lu_s"] / r["solve_s"] if r["dense_lu_s"] else None
        r["dense_ratio"] = r["dense_total_s"] / r["solve_s"] if r["dense_total_s"] else None
        r["linsolve_ratio"] = r["linsolve_s"] / r["solve_s"] if r["linsolve_s"] else None
    return {"base_fingers": base["fingers"],
            "exponent_all": {k: slope(rows, k) for k in ("load_s", "solve_s", "total_s")},
            "exponent_from_5": {k: slope(rows, k, 5) for k in ("load_s", "solve_s", "total_s")}}


def cell(value, spec: str) -> str:
    return "-" if value is None else format(value, spec)


def table(rows: list, fit: dict) -> str:
    header = ("fingers", "branches", "load (s)", "solve (s)", "load+solve (s)",
              f"/ {fit['base_fingers']}-finger", "LU (s)", "LU/solve", "LU+G,S/solve",
              "linsolve (s)", "linsolve/solve", "check")
    lines = [header]
    for r in rows:
        lines.append((str(r["fingers"]), str(r["branches"]), cell(r["load_s"], ".3f"),
                      cell(r["solve_s"], ".3f"), cell(r["total_s"], ".3f"),
                      cell(r["vs_base"], ".2f"), cell(r["dense_lu_s"], ".2f"),
                      cell(r["lu_ratio"], ".0f"), cell(r["dense_ratio"], ".0f"),
                      cell(r["linsolve_s"], ".2f"), cell(r["linsolve_ratio"], ".0f"),
                      "ok" if not r["problems"] else f"{len(r['problems'])} DIFFER"))
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    text = "\n".join("  ".join(c.rjust(w) for c, w in zip(line, widths)) for line in lines)
    for label, key in (("all sizes", "exponent_all"), ("N >= 5", "exponent_from_5")):
        k = fit[key]
        text += (f"\ngrowth exponent ({label}): load {cell(k['load_s'], '.2f')}, "
                 f"solve {cell(k['solve_s'], '.2f')}, load+solve {cell(k['total_s'], '.2f')}"
                 " (1.00 is linear)")
    return text


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    hand_arguments(parser, "1,5,20,40,100", "load and of solve")
    parser.add_argument("--max-linsolve", type=int, default=5,
                        help="skip sympy.linsolve above this many fingers (default 5)")
    parser.add_argument("--chains", default="250,500,1000,2000,4000",
                        type=lambda text: [int(v) for v in text.split(",") if v],
                        help="springs in series, one chain each (default "
                             "250,500,1000,2000,4000; '' for none)")
    return parser.parse_args(argv)


def main(argv=None) -> int:
    import sympy

    args = parse_args(argv)
    finger = load_finger(FINGER)
    rows = []
    for n in args.fingers:
        print(f"[bench] {n} finger(s) ...", file=sys.stderr, flush=True)
        rows.append(measure(finger, n, args))
    fit = add_ratios(rows)
    chains = []
    for n in args.chains:
        print(f"[bench] a chain of {n} springs ...", file=sys.stderr, flush=True)
        chains.append(measure_chain(n, args.repeat))
    problems = [p for r in rows + chains for p in r["problems"]]
    if args.json:
        meta = {"python": platform.python_version(), "sympy": sympy.__version__,
                "repeat": args.repeat, "max_dense": args.max_dense,
                "max_linsolve": args.max_linsolve, "ok": not problems}
        print(json.dumps({"meta": meta, "fit": fit, "rows": rows, "chains": chains}, indent=2))
    else:
        print(table(rows, fit))
        if chains:
            print(chain_table(chains))
    for p in problems:
        print(f"MISMATCH {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
