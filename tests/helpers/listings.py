"""The paper's listings, as the tests compare with them (plain code; fixtures: conftest).

* ``PAPER``: the printed results of the memo, typed in from the text (section 4.1
  equation 7, section 4.2, section 4.3), as functions of a name -> symbol lookup,
  so they can be instantiated for renamed copies of a network.  They are written
  here independently of the ``expect:`` blocks of the listing files.
* ``IndependentTableau``: the tableau of equation (5) assembled directly from the
  raw YAML (``yaml.safe_load``), with its own incidence matrix and its own
  device-law rows; only the expression parser is shared with the library.
* YAML text/tree transformations: renaming, reordering, reversing branches,
  merging two networks at the reference.

The bundled listings loaded and solved once a session are the fixtures
``listing_network`` and ``listing_torques`` of ``tests/conftest.py``.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path

import sympy
import yaml

from fingerlike_cli.errors import SourceLocation
from fingerlike_cli.core.expr import Source, parse_equation, parse_expression

from .paths import REPO_ROOT

LISTINGS_DIR = REPO_ROOT / "networks" / "listings"
LISTING_NAMES = ("example1", "example2", "example3", "buchner")


def listing_path(name: str) -> Path:
    return LISTINGS_DIR / f"{name}.yaml"


def real(name: str):
    """Symbols are real (design); the same name and assumptions give the same symbol."""
    return sympy.Symbol(name, real=True)


# --------------------------------------------------------------------------------
# The paper's printed G and S
# --------------------------------------------------------------------------------

def _example1(s):
    # Section 4.1, equation (7): tau = (-R1, R2 + 2 R2' theta) (F1, F2)^T; S = 0.
    G = [[-s("R1"), s("R2") + 2 * s("R2p") * s("theta")]]
    S = [sympy.Integer(0)]
    return G, S


def _example3(s):
    # Section 4.2 (nonreciprocal stretch reflex).
    K1, K2, g12, g21, theta = (s(n) for n in ("K1", "K2", "g12", "g21", "theta"))
    D = K1 * K2 - g12 * g21
    G = [[-K2 * (K1 + g21) / D, K1 * (K2 + g12) / D]]
    S = [(K1 * K2 * (g12 + g21) + g12 * g21 * (K1 + K2)) / D * theta]
    return G, S


def _buchner(s):
    # Section 4.3, G_11 ... G_35 and S_1 ... S_3 as printed (a trailing p is the prime).
    n = s
    phi1, phi2, phi3 = n("phi1"), n("phi2"), n("phi3")
    Ka, Kb = n("Ka"), n("Kb")
    R = {k: n(k) for k in ("R11", "R12", "R12p", "R13", "R21", "R21p", "R22", "R22p", "R23",
                           "R23p", "R31", "R31p", "R32", "R41", "R42", "R51", "R52", "R52p")}
    G = [
        [R["R11"], -R["R21"] - 2 * R["R21p"] * phi1, -R["R31"] - 2 * R["R31p"] * phi1,
         -R["R41"], R["R21"] - R["R51"] + 2 * R["R21p"] * phi1],
        [(Ka * R["R12"] + Kb * R["R12"] - 2 * Ka * R["R12p"] * phi2) / (Ka + Kb),
         -R["R22"] - 2 * R["R22p"] * phi2, -R["R32"], R["R42"],
         R["R22"] + R["R52"] + 2 * R["R22p"] * phi2 + 2 * R["R52p"] * phi2],
        [Ka * R["R13"] / (Ka + Kb), -R["R23"] - 2 * R["R23p"] * phi3, sympy.Integer(0),
         sympy.Integer(0), R["R13"] + R["R23"] + 2 * R["R23p"] * phi3],
    ]
    S = [
        sympy.Integer(0),
        -2 * Ka * Kb * R["R12p"] * phi2 * (R["R12p"] * phi2 ** 2 - R["R13"] * phi3) / (Ka + Kb),
        -Ka * Kb * R["R13"] * (-R["R12p"] * phi2 ** 2 + R["R13"] * phi3) / (Ka + Kb),
    ]
    return G, S


PAPER = {
    "example1": _example1,
    "example2": _example1,  # section 4.1, last paragraph: the same tau as example 1
    "example3": _example3,
    "buchner": _buchner,
}


def paper_GS(name: str, lookup=real):
    """(G as a sympy Matrix, S as a column Matrix) as printed in the memo."""
    G, S = PAPER[name](lookup)
    return sympy.Matrix(G), sympy.Matrix(S)


def is_zero(expr) -> bool:
    return sympy.cancel(sympy.together(sympy.expand(expr))) == 0


def assert_matrix_equal(got, expected, what=""):
    got, expected = sympy.Matrix(got), sympy.Matrix(expected)
    assert got.shape == expected.shape, f"{what}: shape {got.shape} != {expected.shape}"
    bad = [(i, j, got[i, j], expected[i, j]) for i in range(got.rows) for j in range(got.cols)
           if sympy.cancel(got[i, j] - expected[i, j]) != 0]
    assert not bad, f"{what}: entries differ (i, j, got, expected): {bad}"


# --------------------------------------------------------------------------------
# The library's result for a file
# --------------------------------------------------------------------------------

def solve_file(path):
    from fingerlike_cli.network.model import load_network
    from fingerlike_cli.solver.torques import actuator_torques

    network = load_network(str(path))
    return network, actuator_torques(network)


# --------------------------------------------------------------------------------
# An independent tableau from the raw YAML
# --------------------------------------------------------------------------------

def _parse(text, names, branches=None, own=None):
    return parse_expression(Source(str(text), SourceLocation("<test>")), names,
                            branches=branches, own_branch=own)


class IndependentTableau:
    """Equation (5) for a directed listing, assembled from ``yaml.safe_load`` output.

    Unknowns w = (e over the non-reference nodes in file order, x over branches in
    file order, f over branches in file order).  Incidence: +1 where a branch
    enters a node (``to``), -1 where it leaves (``from``).  Device laws, table 1:
    force ``f = value``, displacement ``x = value``, spring ``f = K (x - a)``,
    law ``lhs == rhs``.
    """

    def __init__(self, path):
        raw = yaml.safe_load(Path(path).read_text())
        self.raw = raw
        self.configuration = [real(n) for n in raw["configuration"]]
        self.inputs = [real(n) for n in raw["inputs"]]
        params = raw.get("parameters") or {}
        self.parameters = [real(n) for n in params]
        names = {s.name: s for s in self.configuration + self.inputs + self.parameters}
        base = {s.name: s for s in self.configuration + self.parameters}
        # definitions: resolved in file order (the listings define before use)
        self.definitions = {}
        for key, text in (raw.get("definitions") or {}).items():
            self.definitions[key] = _parse(text, {**base, **self.definitions})
        names.update(self.definitions)
        self.reference = next(n for n, kind in raw["nodes"].items() if kind == "reference")
        self.nodes = [n for n in raw["nodes"] if n != self.reference]
        self.branches = list(raw["branches"])
        self.torque_branches = list(raw["torque_branches"])
        self.xs = {b: real(f"x({b})") for b in self.branches}
        self.fs = {b: real(f"f({b})") for b in self.branches}
        branch_names = {b: None for b in self.branches}
        self.residuals = {}
        self.values = {}
        for b, spec in raw["branches"].items():
            kind = spec["type"]
            if kind in ("force", "displacement"):
                v = _parse(spec["value"], names, branch_names, b)
                self.values[b] = v
                own = self.fs[b] if kind == "force" else self.xs[b]
                self.residuals[b] = own - v
            elif kind == "spring":
                K = _parse(spec["stiffness"], names, branch_names, b)
                a = _parse(spec.get("rest_length", 0), names, branch_names, b)
                self.residuals[b] = self.fs[b] - K * (self.xs[b] - a)
            elif kind == "law":
                self.residuals[b] = parse_equation(
                    Source(str(spec["law"]), SourceLocation("<test>")), names,
                    branches=branch_names, own_branch=b)
            else:  # pragma: no cover
                raise NotImplementedError(kind)
        self.tail = {b: spec["from"] for b, spec in raw["branches"].items()}
        self.head = {b: spec["to"] for b, spec in raw["branches"].items()}

    @property
    def all_symbols(self):
        return self.configuration + self.inputs + self.parameters

    def incidence(self, with_reference=True):
        rows = self.nodes + ([self.reference] if with_reference else [])
        return sympy.Matrix([[(1 if self.head[b] == n else 0) - (1 if self.tail[b] == n else 0)
                              for b in self.branches] for n in rows])

    @functools.cached_property
    def _symbolic_system(self):
        """(T, rhs) as SymPy matrices, with a fast numeric evaluator over ``all_symbols``."""
        nn, nb = len(self.nodes), len(self.branches)
        size = nn + 2 * nb
        T = sympy.zeros(size, size)
        rhs = sympy.zeros(size, 1)
        A = self.incidence(with_reference=False)
        T[:nn, nn + nb:] = A
        T[nn:nn + nb, :nn] = -A.T
        T[nn:nn + nb, nn:nn + nb] = sympy.eye(nb)
        variables = [(self.xs[b], nn + k) for k, b in enumerate(self.branches)] + \
                    [(self.fs[b], nn + nb + k) for k, b in enumerate(self.branches)]
        zero = {v: sympy.S.Zero for v, _ in variables}
        for k, b in enumerate(self.branches):
            r = sympy.expand(self.residuals[b])
            row = nn + nb + k
            for v, col in variables:
                c = sympy.diff(r, v)
                assert not (c.free_symbols & set(zero)), "law not affine"
                T[row, col] = c
            rhs[row] = -r.xreplace(zero)
        evaluate = sympy.lambdify(self.all_symbols, (T, rhs), modules="numpy")
        return T, rhs, evaluate

    def numeric_system(self, values: dict):
        """(T, rhs) as float arrays at ``values`` (symbol -> number) over every symbol."""
        import numpy as np

        _, _, evaluate = self._symbolic_system
        T, rhs = evaluate(*[float(values[s]) for s in self.all_symbols])
        return np.array(T, dtype=float), np.array(rhs, dtype=float).ravel()

    def solve_numeric(self, values):
        import numpy as np

        T, rhs = self.numeric_system(values)
        w = np.linalg.solve(T, rhs)
        nn, nb = len(self.nodes), len(self.branches)
        e = dict(zip(self.nodes, w[:nn]))
        x = dict(zip(self.branches, w[nn:nn + nb]))
        f = dict(zip(self.branches, w[nn + nb:]))
        return e, x, f, np.linalg.cond(T)


# --------------------------------------------------------------------------------
# YAML transformations
# --------------------------------------------------------------------------------

def user_names(raw: dict) -> list[str]:
    """Every user-chosen identifier of a network file."""
    names = list(raw["configuration"]) + list(raw["inputs"])
    names += list(raw.get("parameters") or {}) + list(raw.get("definitions") or {})
    names += list(raw["nodes"]) + list(raw["branches"])
    return names


def rename_text(text: str, mapping: dict) -> str:
    """Simultaneous whole-word substitution of identifiers in a file's text."""
    if not mapping:
        return text
    pattern = re.compile(r"(?<![A-Za-z0-9_])(" + "|".join(
        re.escape(k) for k in sorted(mapping, key=len, reverse=True)) + r")(?![A-Za-z0-9_])")
    return pattern.sub(lambda m: mapping[m.group(1)], text)


def rename_expression_text(text, mapping: dict) -> str:
    return rename_text(str(text), mapping)


def negate_branch_references(text: str, reversed_branches) -> str:
    """x(b) -> (-x(b)) and f(b) -> (-f(b)) for every reversed branch b."""
    text = str(text)
    for b in reversed_branches:
        text = re.sub(r"(?<![A-Za-z0-9_])([xf])\(\s*" + re.escape(b) + r"\s*\)",
                      r"(-\1(" + b + "))", text)
    return text


def reverse_branches(raw: dict, reversed_branches) -> dict:
    """Swap from/to of the given branches and negate x, f of each (an equivalent network).

    Force and displacement values are negated; a spring f = K (x - a) keeps K and
    negates a; every reference x(b), f(b) to a reversed branch is negated.
    """
    reversed_branches = set(reversed_branches)
    out = dict(raw)
    branches = {}
    for b, spec in raw["branches"].items():
        spec = dict(spec)
        for key in ("value", "stiffness", "rest_length", "law"):
            if key in spec:
                spec[key] = negate_branch_references(spec[key], reversed_branches)
        if b in reversed_branches:
            spec["from"], spec["to"] = spec["to"], spec["from"]
            if spec["type"] in ("force", "displacement"):
                spec["value"] = f"-({spec['value']})"
            elif spec["type"] == "spring" and "rest_length" in spec:
                spec["rest_length"] = f"-({spec['rest_length']})"
            elif spec["type"] == "law":  # pragma: no cover - not in the listings
                raise NotImplementedError
        branches[b] = spec
    out["branches"] = branches
    return out


def reorder(raw: dict, key: str, order) -> dict:
    out = dict(raw)
    if isinstance(raw[key], dict):
        out[key] = {k: raw[key][k] for k in order}
    else:
        out[key] = list(order)
    return out


def dump(raw: dict, path: Path) -> Path:
    path.write_text(yaml.safe_dump(raw, sort_keys=False, default_flow_style=False))
    return path


def renamed_copy(raw: dict, suffix: str, keep=(), overrides=None) -> tuple[dict, dict]:
    """``raw`` with every user name n renamed n + suffix; (tree, mapping).

    Names in ``keep`` stay; ``overrides`` gives explicit new names.
    """
    mapping = {n: n + suffix for n in user_names(raw) if n not in keep}
    mapping.update(overrides or {})
    text = yaml.safe_dump(raw, sort_keys=False)
    return yaml.safe_load(rename_text(text, mapping)), mapping


def merge_at_reference(first: dict, second: dict, name: str) -> dict:
    """Two directed networks sharing their (identically named) reference node."""
    merged = {"fingerlike": 1, "name": name}
    for key in ("configuration", "inputs", "torque_branches"):
        merged[key] = list(first[key]) + list(second[key])
    for key in ("parameters", "definitions", "nodes", "branches"):
        a, b = first.get(key) or {}, second.get(key) or {}
        shared = set(a) & set(b)
        if key == "nodes":
            shared -= {n for n, kind in a.items() if kind == "reference"}
        assert not shared, f"name clash in {key}: {shared}"
        merged[key] = {**a, **b}
    return merged
