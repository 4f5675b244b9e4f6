"""Benchmark: the structured tableau solver against a naive dense LUsolve, on N-finger hands.

What is measured
----------------
For each N in ``--fingers`` (default 1..5) a hand is generated: N copies of the
Buchner finger (``networks/listings/buchner.yaml``) sharing only the reference
node.  In copy k every other name (nodes, branches, parameters, definitions,
configuration variables, inputs) gets the suffix ``_k``, inside expressions
too; the ``expect:`` block is dropped.  Then, in one process:

* ours: ``torques.actuator_torques(network)`` (tableau, sparse exact solve,
  G and S), wall time, best of ``--repeat`` runs;
* dense: the dense SymPy tableau of equation (5), ``w = T.LUsolve(rhs)``, then
  G and S the naive way: f_a = w[f_column(a)] at the torque branches,
  tau = (D_theta P_a)^T f_a with ``sympy.diff``, G = d tau / d u,
  S = tau at u = 0, every entry through ``sympy.cancel``.  One run, timed as
  "LUsolve alone" and as "tableau + LUsolve + G,S"; skipped above
  ``--max-dense`` fingers.

Parsing the network is not timed.  SymPy's cache is cleared before every timed
run, so neither solver profits from work the other did.

Correctness is checked in the same run: ours must equal the dense G and S
entrywise (``sympy.cancel(a - b) == 0``), and, for every N, ours must equal the
block-diagonal assembly of the one-finger result (renamed per copy).  The exit
status is 1 if any check fails.

Usage, from the root of a clone of the repository::

    PYTHONPATH=. python3 tests/benchmarks/bench_solver.py \
        [--fingers 1,2,3,4,5] [--max-dense 5] [--repeat 3] [--json]
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
from pathlib import Path
from time import perf_counter

sys.path.insert(0, str(Path(__file__).resolve().parent))
from scale_networks import LISTING_FINGER as FINGER  # noqa: E402
from scale_networks import hand_network, load_finger  # noqa: E402  (the hand generator)


# -- the two solvers ------------------------------------------------------------

def timed(function, *args):
    """(seconds, result) of one call, SymPy's cache cleared first."""
    from sympy.core.cache import clear_cache

    clear_cache()
    start = perf_counter()
    result = function(*args)
    return perf_counter() - start, result


def ours(network, repeat: int):
    """(best seconds, G, S) of the structured solver."""
    from fingerlike_cli.solver.torques import actuator_torques

    runs = [timed(actuator_torques, network) for _ in range(repeat)]
    seconds = min(s for s, _ in runs)
    torques = runs[-1][1]
    return seconds, torques.G, torques.S


def naive_torques(tableau, w):
    """G, S from the dense solution: tau = (D_theta P_a)^T f_a, G = d tau/du, S = tau(u=0)."""
    import sympy

    network = tableau.network
    theta, u = list(network.configuration_symbols), list(network.input_symbols)
    branches = tableau.torque_branches
    P = sympy.Matrix([tableau.torque_displacement(a) for a in branches])
    f = sympy.Matrix([w[tableau.layout.f_column(a)] for a in branches])
    D = sympy.Matrix(len(branches), len(theta), lambda i, j: sympy.diff(P[i], theta[j]))
    tau = D.T * f
    G = tau.jacobian(u).applyfunc(sympy.cancel)
    S = tau.xreplace({v: 0 for v in u}).applyfunc(sympy.cancel)
    return G, S


def dense(network):
    """(LUsolve seconds, total seconds, G, S) of the naive dense baseline."""
    from fingerlike_cli.solver.torques import network_tableau

    def run():
        tableau = network_tableau(network)
        T, rhs = tableau.matrix(), tableau.rhs()
        start = perf_counter()
        w = T.LUsolve(rhs)
        lu_seconds = perf_counter() - start
        return lu_seconds, naive_torques(tableau, w)

    total, (lu_seconds, (G, S)) = timed(run)
    return lu_seconds, total, G, S


# -- checks ---------------------------------------------------------------------

def differences(label: str, G, S, G_ref, S_ref) -> list:
    """Entries of (G, S) that differ from the reference (``cancel(a - b) != 0``)."""
    import sympy

    if G.shape != G_ref.shape or S.shape != S_ref.shape:
        return [f"{label}: shapes {G.shape}, {S.shape} vs {G_ref.shape}, {S_ref.shape}"]
    pairs = [(f"G[{i + 1},{j + 1}]", G[i, j], G_ref[i, j])
             for i in range(G.rows) for j in range(G.cols)]
    pairs += [(f"S[{i + 1}]", S[i], S_ref[i]) for i in range(S.rows)]
    return [f"{label}: {name} = {a}, expected {b}"
            for name, a, b in pairs if sympy.cancel(a - b) != 0]


def block_diagonal(single, G1, S1, hand, n: int):
    """The hand's G and S assembled from the one-finger G1, S1, renamed for each copy."""
    import sympy

    rows, cols = G1.shape
    G, S = sympy.zeros(rows * n, cols * n), sympy.zeros(rows * n, 1)
    for k in range(1, n + 1):
        symbols = {single.symbols[name]: hand.symbols[f"{name}_{k}"]
                   for name in single.symbols if f"{name}_{k}" in hand.symbols}
        G[(k - 1) * rows:k * rows, (k - 1) * cols:k * cols] = G1.xreplace(symbols)
        S[(k - 1) * rows:k * rows, 0] = S1.xreplace(symbols)
    return G, S


# -- the benchmark ----------------------------------------------------------------

def measure(finger, single_result, n: int, args) -> dict:
    from fingerlike_cli.solver.torques import network_tableau

    network = hand_network(finger, n)
    layout = network_tableau(network).layout
    row = {"fingers": n, "branches": layout.n_branches, "tableau": layout.size,
           "ours_s": None, "dense_lu_s": None, "dense_total_s": None, "problems": []}
    row["ours_s"], G, S = ours(network, args.repeat)
    G_ref, S_ref = block_diagonal(*single_result, network, n)
    row["problems"] += differences("ours vs block-diagonal one-finger", G, S, G_ref, S_ref)
    if n <= args.max_dense:
        row["dense_lu_s"], row["dense_total_s"], G_dense, S_dense = dense(network)
        row["problems"] += differences("ours vs dense", G, S, G_dense, S_dense)
    return row


def add_ratios(rows: list) -> None:
    first = rows[0]
    for row in rows:
        for key, dense_key in (("lu_ratio", "dense_lu_s"), ("total_ratio", "dense_total_s")):
            row[key] = row[dense_key] / row["ours_s"] if row[dense_key] is not None else None
        row["growth"] = row["ours_s"] / first["ours_s"]  # ours_N / ours_first
        row["growth_per_finger"] = row["growth"] * first["fingers"] / row["fingers"]


def cell(value, spec: str) -> str:
    return "-" if value is None else format(value, spec)


def table(rows: list) -> str:
    first = rows[0]["fingers"]
    header = ("fingers", "branches", "tableau", "ours (ms)", "dense LU (s)", "dense LU+G,S (s)",
              "LU/ours", "(LU+G,S)/ours", f"ours/ours_{first}", "per finger", "check")
    lines = [header]
    for r in rows:
        lines.append((str(r["fingers"]), str(r["branches"]), f"{r['tableau']}x{r['tableau']}",
                      cell(1000 * r["ours_s"], ".1f"), cell(r["dense_lu_s"], ".2f"),
                      cell(r["dense_total_s"], ".2f"), cell(r["lu_ratio"], ".0f"),
                      cell(r["total_ratio"], ".0f"), cell(r["growth"], ".2f"),
                      cell(r["growth_per_finger"], ".2f"),
                      "ok" if not r["problems"] else f"{len(r['problems'])} DIFFER"))
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    return "\n".join("  ".join(c.rjust(w) for c, w in zip(line, widths)) for line in lines)


def summary(rows: list) -> str:
    spread = [r["growth_per_finger"] for r in rows]
    linear = all(0.5 <= g <= 2 for g in spread)
    return (f"ours vs fingers: (ours_N/ours_{rows[0]['fingers']}) * {rows[0]['fingers']}/N "
            f"ranges {min(spread):.2f}..{max(spread):.2f} "
            f"({'~linear' if linear else 'NOT linear'}; 1.00 is exactly linear)")


def hand_arguments(parser, fingers: str, repeated: str):
    """The options both hand benchmarks take: --fingers, --max-dense, --repeat, --json."""
    parser.add_argument("--fingers", default=fingers,
                        type=lambda s: sorted({int(n) for n in s.split(",")}),
                        help=f"comma-separated hand sizes (default {fingers})")
    parser.add_argument("--max-dense", type=int, default=5,
                        help="skip the dense baseline above this many fingers (default 5)")
    parser.add_argument("--repeat", type=int, default=3,
                        help=f"runs of {repeated} per size; the best is kept (default 3)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of the table")
    return parser


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    return hand_arguments(parser, "1,2,3,4,5", "our solver").parse_args(argv)


def main(argv=None) -> int:
    import sympy

    from fingerlike_cli.network.model import load_network
    from fingerlike_cli.solver.torques import actuator_torques

    args = parse_args(argv)
    finger = load_finger(FINGER)
    single = load_network(str(FINGER))
    one = actuator_torques(single)
    rows = []
    for n in args.fingers:
        print(f"[bench] {n} finger(s) ...", file=sys.stderr, flush=True)
        rows.append(measure(finger, (single, one.G, one.S), n, args))
    add_ratios(rows)
    problems = [p for r in rows for p in r["problems"]]
    if args.json:
        meta = {"python": platform.python_version(), "sympy": sympy.__version__,
                "repeat": args.repeat, "max_dense": args.max_dense, "ok": not problems}
        print(json.dumps({"meta": meta, "rows": rows}, indent=2))
    else:
        print(table(rows))
        print(summary(rows))
    for p in problems:
        print(f"MISMATCH {p}", file=sys.stderr)
    if problems:
        print(f"FAILED: {len(problems)} entries differ", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
