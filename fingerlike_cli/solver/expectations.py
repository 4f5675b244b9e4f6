"""The `expect:` block: does the solved G and S equal what the file says, exactly?

Equality is decided in an exact field (:class:`~fingerlike_cli.solver.solve.RationalField`),
so it does not depend on how either side is written.
"""

from __future__ import annotations

from ..errors import Diagnostic


def compare_expectation(network, torques) -> list[Diagnostic]:
    """One diagnostic per entry of `expect:` that differs from the result (empty: all match)."""
    from .solve import RationalField

    expect = network.expect
    if expect is None:
        return []
    pairs = []
    if expect.G is not None:
        for i, row in enumerate(expect.G):
            for j, expected in enumerate(row):
                if i < torques.G.rows and j < torques.G.cols and expected is not None:
                    pairs.append((f"G[{i + 1},{j + 1}]", expected, torques.G[i, j]))
    if expect.S is not None:
        for i, expected in enumerate(expect.S):
            if i < torques.S.rows and expected is not None:
                pairs.append((f"S[{i + 1}]", expected, torques.S[i]))
    problems = []
    for label, expected, got in pairs:
        difference = expected - got
        field = RationalField([], [difference])
        if field.is_zero(difference):
            continue
        problems.append(Diagnostic(expect.locations.get(label, expect.loc),
                                   f"{label} differs from `expect`: expected "
                                   f"`{expected}`, got `{got}`", code="expect-mismatch"))
    return problems
