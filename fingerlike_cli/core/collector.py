"""Python's cyclic garbage collector, paused while a network is built and solved.

Building and solving a large network makes millions of small objects (SymPy
expressions, polynomial-ring elements, dictionaries) that stay alive, so every
collection of the oldest generation scans a heap that grows with the network: the
collector's share of the time grows with the size, which makes load and solve
superlinear (100 copies of the Buchner finger: 3.7 s with it running, 3.0 s paused;
``tests/benchmarks/bench_scale.py``).  Little of that work is garbage in cycles, so
:func:`paused` switches the automatic collector off for the duration and back on (if
it was on) afterwards, when the next automatic collection frees what did become
garbage.  Nested uses are fine: only the outermost one switches it back on.
"""

from __future__ import annotations

import contextlib
import gc


@contextlib.contextmanager
def paused():
    """The automatic cyclic collector off inside the block (or the decorated call),
    restored after it."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()
