"""Equivalent formulations give the same G and S (design: 'G and S do not depend on
arbitrary choices'), and independent parts give a block-diagonal G.

Every transformed network is compared with the paper's printed result (after the
names are mapped back), not with the library's result for the original file.
"""

import pytest
import sympy
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from helpers.listings import (LISTING_NAMES, assert_matrix_equal, listing_path,
                              merge_at_reference, paper_GS, real, rename_text, renamed_copy,
                              reorder, reverse_branches, solve_file, user_names)

RAW = {name: yaml.safe_load(listing_path(name).read_text()) for name in LISTING_NAMES}
FAST = settings(max_examples=6, deadline=None, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


def _solve_tree(raw, tmp_path, filename="net.yaml", rename=None):
    text = yaml.safe_dump(raw, sort_keys=False)
    if rename:
        text = rename_text(text, rename)
    path = tmp_path / filename
    path.write_text(text)
    return solve_file(path)


def _back(matrix, rename):
    """Map renamed symbols back to the original names."""
    inverse = {real(new): real(old) for old, new in (rename or {}).items()}
    return matrix.xreplace(inverse)


@st.composite
def transformations(draw, name):
    raw = RAW[name]
    names = user_names(raw)
    labels = draw(st.permutations(range(len(names))))
    rename = {n: f"v{k}" for n, k in zip(names, labels)}
    return dict(
        nodes=draw(st.permutations(list(raw["nodes"]))),
        branches=draw(st.permutations(list(raw["branches"]))),
        parameters=draw(st.permutations(list(raw.get("parameters") or {}))),
        definitions=draw(st.permutations(list(raw.get("definitions") or {}))),
        torque_branches=draw(st.permutations(list(raw["torque_branches"]))),
        reversed=draw(st.sets(st.sampled_from(list(raw["branches"])))),
        rename=rename if draw(st.booleans()) else None,
    )


def _transformed(name, t):
    raw = reverse_branches(RAW[name], t["reversed"])
    for key in ("nodes", "branches", "parameters", "definitions", "torque_branches"):
        if raw.get(key):
            raw = reorder(raw, key, t[key])
    return raw


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_equivalent_formulations_give_the_papers_G_and_S(name, tmp_path):
    @FAST
    @given(transformations(name))
    def check(t):
        raw = _transformed(name, t)
        network, torques = _solve_tree(raw, tmp_path, rename=t["rename"])
        G, S = paper_GS(name)
        assert_matrix_equal(_back(torques.G, t["rename"]), G, f"{name} G {t}")
        assert_matrix_equal(_back(torques.S, t["rename"]), S, f"{name} S {t}")

    check()


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_renaming_everything_gives_the_papers_G_and_S(name, tmp_path):
    """Deterministic: every name replaced (text substitution on the file), order kept."""
    text = listing_path(name).read_text()
    rename = {n: f"q_{n}_{i}" for i, n in enumerate(reversed(user_names(RAW[name])))}
    path = tmp_path / "renamed.yaml"
    path.write_text(rename_text(text, rename))
    network, torques = solve_file(path)
    assert set(network.symbols) >= {rename[n] for n in RAW[name]["configuration"]}
    G, S = paper_GS(name)
    assert_matrix_equal(_back(torques.G, rename), G, "G")
    assert_matrix_equal(_back(torques.S, rename), S, "S")


@pytest.mark.parametrize("name", LISTING_NAMES)
def test_reordering_inputs_and_configuration_permutes_G(name, tmp_path):
    @FAST
    @given(st.permutations(RAW[name]["inputs"]), st.permutations(RAW[name]["configuration"]))
    def check(inputs, configuration):
        raw = dict(RAW[name], inputs=list(inputs), configuration=list(configuration))
        raw.pop("expect", None)  # its rows and columns follow the original order
        _, torques = _solve_tree(raw, tmp_path)
        G, S = paper_GS(name)
        rows = [RAW[name]["configuration"].index(c) for c in configuration]
        cols = [RAW[name]["inputs"].index(u) for u in inputs]
        assert_matrix_equal(torques.G, G.extract(rows, cols), "G")
        assert_matrix_equal(torques.S, S.extract(rows, [0]), "S")

    check()


def test_reversing_the_upper_muscle_with_negated_value_keeps_tau(tmp_path):
    """example1's b2 (force F1, base -> n3) written n3 -> base with value -F1."""
    raw = reverse_branches(RAW["example1"], {"b2"})
    assert raw["branches"]["b2"]["from"] == "n3" and raw["branches"]["b2"]["to"] == "base"
    assert raw["branches"]["b2"]["value"] == "-(F1)"
    _, torques = _solve_tree(raw, tmp_path)
    G, S = paper_GS("example1")
    assert_matrix_equal(torques.G, G, "G")
    assert_matrix_equal(torques.S, S, "S")


def test_reversing_the_upper_muscle_alone_flips_its_torque(tmp_path):
    """Control: reversing b2 but keeping f = F1 makes the muscle push (by hand:
    KCL at n3 gives f3 = -F1, so f1 = F1 and τ's F1 column becomes +R1)."""
    raw = yaml.safe_load(listing_path("example1").read_text())
    raw["branches"]["b2"].update({"from": "n3", "to": "base"})
    _, torques = _solve_tree(raw, tmp_path)
    R1, R2, R2p, theta = (real(n) for n in ("R1", "R2", "R2p", "theta"))
    assert_matrix_equal(torques.G, sympy.Matrix([[R1, R2 + 2 * R2p * theta]]), "G")


def test_reversing_a_referenced_branch_of_example3(tmp_path):
    """b5 (F2, referenced by b2's law g12*x(b5)) and b1 (referenced by b6) reversed."""
    raw = reverse_branches(RAW["example3"], {"b1", "b5"})
    assert raw["branches"]["b2"]["value"] == "g12*(-x(b5))"
    assert raw["branches"]["b6"]["value"] == "g21*(-x(b1))"
    _, torques = _solve_tree(raw, tmp_path)
    G, S = paper_GS("example3")
    assert_matrix_equal(torques.G, G, "G")
    assert_matrix_equal(torques.S, S, "S")


# -- independent parts -------------------------------------------------------------

PAIRS = [("example1", "example1"), ("example3", "example1"), ("buchner", "example3")]


def _reference(raw):
    return next(n for n, kind in raw["nodes"].items() if kind == "reference")


@pytest.mark.parametrize("first,second", PAIRS)
def test_independent_parts_give_a_block_diagonal_G(first, second, tmp_path):
    a = RAW[first]
    ref = _reference(a)
    b, rename = renamed_copy(RAW[second], "_2", overrides={_reference(RAW[second]): ref})
    merged = merge_at_reference(a, b, "two_parts")
    network, torques = _solve_tree(merged, tmp_path)
    Ga, Sa = paper_GS(first)
    Gb, Sb = paper_GS(second, lambda n: real(rename.get(n, n)))
    G = sympy.diag(Ga, Gb)
    S = Sa.col_join(Sb)
    assert torques.G.shape == G.shape
    assert_matrix_equal(torques.G, G, "G")
    assert_matrix_equal(torques.S, S, "S")
    # the off-diagonal blocks are exactly zero (not merely cancelling)
    na, ma = Ga.shape
    assert torques.G[:na, ma:] == sympy.zeros(na, G.cols - ma)
    assert torques.G[na:, :ma] == sympy.zeros(G.rows - na, ma)


def test_hinged_muscle_origins_give_the_same_G_and_S(tmp_path):
    """The design's `hinge`: separate origin nodes joined to the reference are one node."""
    raw = yaml.safe_load(listing_path("example1").read_text())
    raw["nodes"] = {**raw["nodes"], "o1": "mechanical", "o2": "mechanical"}
    raw["hinge"] = [["base", "o1", "o2"]]
    raw["branches"]["b2"]["from"] = "o1"
    raw["branches"]["b5"]["from"] = "o2"
    network, torques = _solve_tree(raw, tmp_path)
    assert {n.name for n in network.nodes} == {"n1", "n2", "n3", "n4", "n5", "base"}
    G, S = paper_GS("example1")
    assert_matrix_equal(torques.G, G, "G")
    assert_matrix_equal(torques.S, S, "S")


def test_torque_branch_written_in_reverse(tmp_path):
    """b7 written n2 -> base with value -P2: its force and DθP change sign together."""
    raw = reverse_branches(RAW["example1"], {"b7"})
    assert raw["branches"]["b7"] == {**RAW["example1"]["branches"]["b7"], "from": "n2",
                                     "to": "base", "value": "-(P2)"}
    network, torques = _solve_tree(raw, tmp_path)
    F2 = real("F2")
    assert sympy.cancel(torques.solution.f["b7"] - F2) == 0  # by hand: KCL at n2, f6 - f7 = 0
    G, S = paper_GS("example1")
    assert_matrix_equal(torques.G, G, "G")
    assert_matrix_equal(torques.S, S, "S")


# -- fields of parts that share symbols ------------------------------------------------

SHARED_SYMBOLS = """\
fingerlike: 1
name: shared
configuration: [q0, q1, q2, q3]
inputs: [F0, F1, F2, F3]
parameters:
  r: {value: 0.01, unit: m}
  c: {value: 0.002, unit: m}
  K: {value: 200, unit: N/m}
  K2: {value: 300, unit: N/m}
  K3: {value: 400, unit: N/m}
nodes:
  n0: reference
%(nodes)s
branches:
%(branches)s
geometry:
  attachments:
    a0: r*q0
    a1: r*q1 + c*sin(q1)
    a2: (r + c)*q2**2
    a3: %(a3)s
"""


def shared_symbols_network(tmp_path, a3="r*sin(q3)*q3", stiffness=("K", "K", "K2", "K3")):
    """Four independent parts (one per joint) that share parameters in different roles:
    r and c only in the geometry (ring symbols); K a spring's stiffness (a gain: of the
    coefficient field) in parts 0 and 1; K2 and K3 one part's each."""
    nodes = "".join(f"  a{j}: mechanical\n  m{j}:\n    actuator:\n    - - s{j}\n    - - k{j}\n"
                    f"  h{j}:\n    actuator:\n    - - k{j}\n    - - d{j}\n" for j in range(4))
    branches = "".join(
        f"  s{j}: {{type: force, value: F{j}, between: [n0, m{j}], cable: true}}\n"
        f"  k{j}: {{type: spring, stiffness: {stiffness[j]}, between: [m{j}, h{j}]}}\n"
        f"  d{j}: {{type: displacement, value: 0, between: [h{j}, a{j}]}}\n" for j in range(4))
    path = tmp_path / "shared.yaml"
    path.write_text(SHARED_SYMBOLS % {"nodes": nodes.rstrip("\n"),
                                      "branches": branches.rstrip("\n"), "a3": a3})
    return path


def _one_field(groups):
    """Every part in a single field, as the solver did before parts were grouped."""
    parts, gains, others, names = [], [], [], None
    for group_parts, group_gains, group_others, names in groups:
        parts += group_parts
        gains += group_gains
        others += group_others
    return [(parts, gains, others, names)]


@pytest.mark.parametrize("a3, groups", [("r*sin(q3)*q3", 3),  # K ties parts 0 and 1
                                        ("K*q3", 2),  # K, a gain there, ties part 3 to them
                                        ("r*q3/(K3 + c)", 1)])  # c under a denominator
def test_parts_sharing_only_ring_symbols_get_fields_of_their_own_and_the_same_answers(
        tmp_path, monkeypatch, a3, groups):
    """Fields of their own for parts that share only symbols of the ring (r, c here):
    every expression is the same, term for term, as when one field holds them all."""
    from fingerlike_cli.solver import solve as solver

    path = shared_symbols_network(tmp_path, a3)
    original = solver._field_groups
    seen = []
    monkeypatch.setattr(solver, "_field_groups",
                        lambda *a: seen.append(original(*a)) or seen[-1])
    _, apart = solve_file(path)
    assert len(seen[-1]) == groups
    monkeypatch.setattr(solver, "_field_groups", lambda *a: _one_field(original(*a)))
    _, together = solve_file(path)
    for name in ("G", "S"):
        assert sympy.srepr(getattr(apart, name)) == sympy.srepr(getattr(together, name)), name
    for kind in ("e", "x", "f"):
        mine, theirs = getattr(apart.solution, kind), getattr(together.solution, kind)
        assert mine.keys() == theirs.keys()
        assert all(sympy.srepr(mine[k]) == sympy.srepr(theirs[k]) for k in mine), kind
