"""Benchmark: `fingerlike design buchner` and `fingerlike trajectory buchner`, old against new.

What is measured
----------------
The CPU time (user + system, from ``getrusage`` of the finished child) of each
command from the command line, as a user runs it, with ``PYTHONPATH`` pointing at an
old checkout (``--old``, e.g. a ``git worktree add ../design-base <commit>``) and
at this one (``--new``, the default), each byte-compiled first (``compileall``), as pip
leaves an installed package: without that, a machine with ``PYTHONDONTWRITEBYTECODE``
set compiles every module of the package from source on every run.  Old and new runs alternate, ``--rounds`` of
each, so that the load of a shared machine falls on both alike; the medians and
their ratio new/old are printed.

The same run checks that both write the same results: design.json, trajectory.json
and trajectory.csv byte for byte, or else the same text with every number within
``AGREEMENT`` (relative, 1 + |value|): the taut-cable inputs along the motion are a QP's
optimum, found by SLSQP in the old code and exactly on its active set in the new, so
they may differ in the last digits (the largest difference is printed).  The figures
are compared too and reported, not required.  The exit status is 1 if a result
differs beyond that.

Usage, from the root of a clone of the repository::

    git worktree add ../design-base 7ea2ee6
    python3 tests/benchmarks/bench_design.py --old ../design-base \\
        [--new .] [--rounds 5] [--network buchner]
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
COMMANDS = {"design": ("design.json",), "trajectory": ("trajectory.json", "trajectory.csv")}
AGREEMENT = 1e-9  # |old − new| ≤ AGREEMENT · (1 + max(|old|, |new|)) for every number
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def cpu_seconds(argv, env, cwd) -> float:
    """Run ``argv`` to its end; the CPU time (user + system) it and its children took."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(argv, env=env, cwd=cwd, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def run(checkout: Path, command: str, network: str, folder: Path) -> float:
    env = dict(os.environ, PYTHONPATH=str(checkout))
    # run from the output's parent: `python -m` puts the working folder before PYTHONPATH
    return cpu_seconds([sys.executable, "-m", "fingerlike_cli.cli", command, network,
                        "-o", str(folder)], env, folder.parent)


def differences(old: Path, new: Path, results) -> tuple[list, list]:
    """(results that differ, figures that differ) between two output folders."""
    differ = [name for name in results
              if (old / name).read_bytes() != (new / name).read_bytes()]
    figures = sorted(p.name for p in old.iterdir() if p.suffix in (".png", ".svg")
                     and p.read_bytes() != (new / p.name).read_bytes())
    return differ, figures


def largest_difference(old: bytes, new: bytes) -> float | None:
    """The largest |old − new| / (1 + max(|old|, |new|)) over the numbers of two texts
    that are the same apart from their numbers; None if the rest differs."""
    old_text, new_text = old.decode(), new.decode()
    if NUMBER.split(old_text) != NUMBER.split(new_text):
        return None
    pairs = zip(map(float, NUMBER.findall(old_text)), map(float, NUMBER.findall(new_text)))
    return max((abs(a - b) / (1 + max(abs(a), abs(b))) for a, b in pairs), default=0.0)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", type=Path, required=True, help="the old checkout")
    parser.add_argument("--new", type=Path, default=ROOT, help="the new checkout")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--network", default="buchner")
    args = parser.parse_args(argv)

    failed = False
    for checkout in (args.old, args.new):  # as pip leaves an installed package: byte-compiled
        subprocess.run([sys.executable, "-m", "compileall", "-q",
                        str(checkout.resolve() / "fingerlike_cli")], check=True)
    with tempfile.TemporaryDirectory() as scratch:
        scratch = Path(scratch)
        for command, results in COMMANDS.items():
            times = {"old": [], "new": []}
            for k in range(args.rounds):
                for side in ("old", "new"):
                    checkout = args.old if side == "old" else args.new
                    times[side].append(run(checkout.resolve(), command, args.network,
                                           scratch / f"{command}-{side}-{k}"))
            differ, figures = differences(scratch / f"{command}-old-0",
                                          scratch / f"{command}-new-0", results)
            old, new = (statistics.median(times[s]) for s in ("old", "new"))
            print(f"{command} {args.network}: CPU old {old:.2f} s, new {new:.2f} s "
                  f"(medians of {args.rounds} interleaved runs), new/old {new / old:.2f}; "
                  f"old runs {' '.join(f'{t:.2f}' for t in times['old'])}, "
                  f"new runs {' '.join(f'{t:.2f}' for t in times['new'])}")
            agreement = {name: largest_difference(
                (scratch / f"{command}-old-0" / name).read_bytes(),
                (scratch / f"{command}-new-0" / name).read_bytes()) for name in differ}
            beyond = [name for name, d in agreement.items() if d is None or d > AGREEMENT]
            print(f"  {', '.join(results)}: "
                  + ("identical" if not differ else ", ".join(
                      f"{name} {'DIFFERS' if d is None else f'numbers within {d:.1e}'}"
                      for name, d in agreement.items()))
                  + f"; figures: {len(figures)} differ" + (f" ({', '.join(figures)})"
                                                            if figures else ""))
            failed |= bool(beyond)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
