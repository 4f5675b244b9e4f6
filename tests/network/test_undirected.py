"""The undirected network files (networks/example1..3.yaml, buchner.yaml).

* They reproduce the memo's printed G and S and agree with their directed
  listings (networks/listings/*.yaml, appendix C).
* G and S do not depend on arbitrary choices (docs/network-file.md, "From G° to G*":
  any tree gives the same G and S): names, the order of every list and mapping of
  the file, the order of the two sides of an incidence list, and `between` pairs
  that the rules orient anyway.  Each transformed file is compared with the result
  of the unmodified file, after the names (and the order of configuration and
  inputs) are mapped back.
* Negative controls: a real change of the network (one branch moved to the other
  side of an incidence list) changes G or S, or is rejected.
* The graph report of the Buchner finger: its twigs, links, flips and added branches.

Every transformation works on the YAML tree (``yaml.safe_load``/``yaml.safe_dump``;
the files are trusted here) and the result is loaded again through ``load_text``.
"""

from __future__ import annotations

import copy
import functools
import keyword

import pytest
import sympy
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from helpers.listings import LISTING_NAMES, assert_matrix_equal, paper_GS, rename_text, user_names
from helpers.paths import REPO_ROOT
from fingerlike_cli.errors import NetworkError
from fingerlike_cli.core.expr import RESERVED_NAMES
from fingerlike_cli.network.loader import load_text
from fingerlike_cli.network.model import build_network
from fingerlike_cli.solver.torques import actuator_torques, network_tableau

NETWORKS = REPO_ROOT / "networks"
NAMES = LISTING_NAMES  # example1, example2, example3, buchner
RAW = {name: yaml.safe_load((NETWORKS / f"{name}.yaml").read_text()) for name in NAMES}

PROPERTY = settings(max_examples=12, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])


# --------------------------------------------------------------------------------
# Loading and comparing
# --------------------------------------------------------------------------------

def dump(raw: dict) -> str:
    return yaml.safe_dump(raw, sort_keys=False, default_flow_style=False, allow_unicode=True)


def network_of(raw: dict, filename: str = "undirected.yaml"):
    return build_network(load_text(dump(raw), filename), filename)


def solve_tree(raw: dict):
    """(G, S, GraphReport) of a network tree, through the text loader."""
    network = network_of(raw)
    torques = actuator_torques(network)
    report = network_tableau(network).graph
    return sympy.Matrix(torques.G), sympy.Matrix(torques.S), report


@functools.cache
def baseline(name: str):
    """G, S and report of the unmodified undirected file (loaded through the same path)."""
    return solve_tree(RAW[name])


def differs(a, b) -> bool:
    a, b = sympy.Matrix(a), sympy.Matrix(b)
    return a.shape != b.shape or any(sympy.cancel(x - y) != 0 for x, y in zip(a, b))


def assert_same_torques(G, S, name, what, rows=None, cols=None):
    """G, S equal the unmodified file's, with its rows/columns taken in the given order."""
    G0, S0, _ = baseline(name)
    rows = list(range(G0.rows)) if rows is None else list(rows)
    cols = list(range(G0.cols)) if cols is None else list(cols)
    assert_matrix_equal(G, G0.extract(rows, cols), f"{name} G {what}")
    assert_matrix_equal(S, S0.extract(rows, [0]), f"{name} S {what}")


def names_back(matrix, inverse: dict):
    """Replace every renamed symbol by the original one (same assumptions)."""
    matrix = sympy.Matrix(matrix)
    swap = {s: sympy.Symbol(inverse[s.name], **s.assumptions0)
            for s in matrix.free_symbols if s.name in inverse}
    return matrix.xreplace(swap)


def actuator_nodes(raw: dict) -> list:
    return [n for n, spec in raw["nodes"].items() if isinstance(spec, dict) and "actuator" in spec]


# --------------------------------------------------------------------------------
# Tree transformations (all return new trees; RAW is never modified)
# --------------------------------------------------------------------------------

EXPRESSION_KEYS = ("value", "stiffness", "rest_length", "law")


def rename_tree(raw: dict, mapping: dict) -> dict:
    """Rename every user identifier structurally: keys, lists, `between`, expressions."""
    def r(name):
        return mapping.get(name, name)

    def ex(value):  # expressions: whole-word substitution, so x(b) and f(b) follow
        return rename_text(value, mapping) if isinstance(value, str) else value

    def node(spec):
        if isinstance(spec, dict):
            spec = dict(spec)
            if spec.get("actuator") is not None:
                spec["actuator"] = [[r(b) for b in side] for side in spec["actuator"]]
            return spec
        return spec

    def branch(spec):
        out = {}
        for key, value in spec.items():
            if key == "between":
                out[key] = [r(n) for n in value]
            elif key in ("from", "to"):
                out[key] = r(value)
            elif key in EXPRESSION_KEYS:
                out[key] = ex(value)
            else:
                out[key] = copy.deepcopy(value)
        return out

    def parameter(spec):
        if isinstance(spec, dict):
            return {k: (ex(v) if k == "value" else copy.deepcopy(v)) for k, v in spec.items()}
        return spec

    def mechanism_link(spec):  # names its joint; its numbers are expressions
        return {k: (r(v) if k == "joint" else [ex(b) for b in v] if k == "range" else
                    copy.deepcopy(v) if k in ("name", "description") else ex(v))
                for k, v in spec.items()}

    out = {}
    for key, value in raw.items():
        if key in ("configuration", "inputs", "torque_branches"):
            out[key] = [r(n) for n in value]
        elif key == "parameters":
            out[key] = {r(k): parameter(v) for k, v in (value or {}).items()}
        elif key == "definitions":
            out[key] = {r(k): ex(v) for k, v in (value or {}).items()}
        elif key == "nodes":
            out[key] = {r(k): node(v) for k, v in value.items()}
        elif key == "branches":
            out[key] = {r(k): branch(v) for k, v in value.items()}
        elif key == "geometry":  # attachments keyed by node, loops keyed by branch
            out[key] = {sub: {r(k): ex(v) for k, v in (entries or {}).items()}
                        for sub, entries in value.items()}
        elif key == "hinge":
            out[key] = [[r(n) for n in group] for group in value]
        elif key == "expect":
            out[key] = {"G": [[ex(v) for v in row] for row in value["G"]],
                        "S": [ex(v) for v in value["S"]]}
        elif key == "mechanism":
            out[key] = {k: ([mechanism_link(link) for link in v] if k == "links" else
                            [ex(g) for g in v] if k == "gravity" else ex(v))
                        for k, v in value.items()}
        else:
            out[key] = copy.deepcopy(value)
    return out


def _reversed_pairs(raw: dict, section: str, key: str, names) -> dict:
    """A copy of ``raw`` with the two-element list ``raw[section][name][key]`` reversed."""
    out = copy.deepcopy(raw)
    for name in names:
        first, second = out[section][name][key]
        out[section][name][key] = [second, first]
    return out


def swap_sides(raw: dict, nodes) -> dict:
    return _reversed_pairs(raw, "nodes", "actuator", nodes)


def reverse_between(raw: dict, branches) -> dict:
    return _reversed_pairs(raw, "branches", "between", branches)


def move_to_other_side(raw: dict, node: str, branch: str) -> dict:
    out = copy.deepcopy(raw)
    sides = out["nodes"][node]["actuator"]
    k = 0 if branch in sides[0] else 1
    sides[k].remove(branch)
    sides[1 - k].append(branch)
    return out


# --------------------------------------------------------------------------------
# Strategies
# --------------------------------------------------------------------------------

def _usable(name: str) -> bool:
    return (name not in RESERVED_NAMES and not keyword.iskeyword(name)
            and not name.startswith(("attach_", "close_")))  # the generated names


IDENTIFIERS = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,9}", fullmatch=True).filter(_usable)


def all_names(raw: dict) -> list:
    return list(dict.fromkeys(user_names(raw)))


@st.composite
def renamings(draw, name):
    old = all_names(RAW[name])
    new = draw(st.lists(IDENTIFIERS, min_size=len(old), max_size=len(old), unique=True))
    return dict(zip(old, new))


@st.composite
def reorderings(draw, name):
    """(tree with every list and mapping permuted, configuration order, input order)."""
    raw = RAW[name]

    def perm(seq):
        return draw(st.permutations(list(seq)))

    def remap(mapping, inner=False):  # a mapping in a permuted order (and its values' keys)
        keys = perm(mapping)
        return {k: (remap(mapping[k]) if inner and isinstance(mapping[k], dict) else
                    copy.deepcopy(mapping[k])) for k in keys}

    rows = perm(range(len(raw["configuration"])))
    cols = perm(range(len(raw["inputs"])))
    out = {}
    for key in perm(raw):  # the top-level keys too
        value = raw[key]
        if key == "configuration":
            out[key] = [value[i] for i in rows]
        elif key == "inputs":
            out[key] = [value[j] for j in cols]
        elif key == "parameters":
            out[key] = remap(value or {}, inner=True)
        elif key == "definitions":
            out[key] = remap(value or {})
        elif key == "nodes":
            nodes = {}
            for n in perm(value):
                spec = copy.deepcopy(value[n])
                if isinstance(spec, dict) and "actuator" in spec:  # the inner lists
                    spec["actuator"] = [perm(side) for side in spec["actuator"]]
                nodes[n] = spec
            out[key] = nodes
        elif key == "branches":  # branch order, and the key order inside each branch
            out[key] = {b: remap(value[b]) for b in perm(value)}
        elif key == "geometry":
            out[key] = {sub: remap(value[sub] or {}) for sub in perm(value)}
        elif key == "expect":
            G, S = value["G"], value["S"]
            out[key] = {"G": [[G[i][j] for j in cols] for i in rows], "S": [S[i] for i in rows]}
        else:
            out[key] = copy.deepcopy(value)
    return out, rows, cols


def subsets(items):
    return st.sets(st.sampled_from(list(items)))


# --------------------------------------------------------------------------------
# 1. The paper's G and S, and the listings'
# --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", NAMES)
def test_undirected_file_gives_the_papers_G_and_S(name):
    G, S, _ = baseline(name)
    G_paper, S_paper = paper_GS(name)
    assert_matrix_equal(G, G_paper, f"{name} G vs paper")
    assert_matrix_equal(S, S_paper, f"{name} S vs paper")


@pytest.mark.parametrize("name", NAMES)
def test_undirected_file_agrees_with_its_listing(name, listing_network, listing_torques):
    G, S, _ = baseline(name)
    listing = listing_torques(name)
    assert listing_network(name).is_directed
    assert not network_of(RAW[name]).is_directed
    assert_matrix_equal(G, listing.G, f"{name} G vs listing")
    assert_matrix_equal(S, listing.S, f"{name} S vs listing")


@pytest.mark.parametrize("name", NAMES)
def test_undirected_file_loads_the_same_from_disk_and_from_a_dump(name):
    """The safe_dump round trip used by every property test changes nothing."""
    text = (NETWORKS / f"{name}.yaml").read_text()
    network = build_network(load_text(text, f"{name}.yaml"), f"{name}.yaml")
    torques = actuator_torques(network)
    G, S, _ = baseline(name)
    assert_matrix_equal(torques.G, G, f"{name} G")
    assert_matrix_equal(torques.S, S, f"{name} S")


# --------------------------------------------------------------------------------
# 2. Invariance
# --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", NAMES)
def test_renaming_everything_changes_nothing(name):
    _, _, report0 = baseline(name)

    @PROPERTY
    @given(renamings(name))
    def check(mapping):
        inverse = {new: old for old, new in mapping.items()}
        G, S, report = solve_tree(rename_tree(RAW[name], mapping))
        assert_same_torques(names_back(G, inverse), names_back(S, inverse), name,
                            f"renamed {mapping}")
        # the same tree, the same links, the same generated branches (renamed)
        back = lambda names: tuple(inverse[b] for b in names)  # noqa: E731
        assert back(report.twigs) == report0.twigs
        assert back(report.links) == report0.links
        assert back(report.flipped) == report0.flipped
        expected_added = tuple(f"{kind}_{mapping[rest]}" for kind, rest in
                               (a.split("_", 1) for a in report0.added))
        assert report.added == expected_added

    check()


@pytest.mark.parametrize("name", NAMES)
def test_renaming_with_tricky_names_changes_nothing(name):
    """Deterministic: names that are sympy or YAML specials, prefixes of one another."""
    specials = ["I", "S", "N", "O", "Q", "oo", "nan", "inf", "zoo", "yes", "no", "on", "off",
                "null", "true", "False_", "y", "n", "e", "i", "j", "_", "__", "a", "a1", "a_1",
                "a11", "aa", "Symbol", "Integer", "print", "__class__", "beta", "gamma", "zeta",
                "lambda_", "match", "case", "type", "xx", "fx", "x_", "f_", "sinx", "exp_"]
    old = all_names(RAW[name])
    new = (specials + [f"v{k}" for k in range(len(old))])[:len(old)]
    mapping = dict(zip(old, new))
    inverse = {v: k for k, v in mapping.items()}
    G, S, _ = solve_tree(rename_tree(RAW[name], mapping))
    assert_same_torques(names_back(G, inverse), names_back(S, inverse), name, f"renamed {mapping}")


def test_python_keywords_are_reserved_names():
    """An expression could never use `lambda` or `None`, so they cannot name anything."""
    with pytest.raises(NetworkError) as info:
        solve_tree(rename_tree(RAW["example1"], {"R1": "lambda"}))
    assert any("`lambda` is reserved and cannot name a parameter" in d.message
               for d in info.value.diagnostics)


@pytest.mark.parametrize("name", NAMES)
def test_reordering_every_list_and_mapping_changes_nothing(name):
    loops = set((RAW[name].get("geometry") or {}).get("loops") or {})

    @PROPERTY
    @given(reorderings(name))
    def check(drawn):
        raw, rows, cols = drawn
        G, S, report = solve_tree(raw)
        # permuting the configuration permutes G's rows and S, the inputs G's columns
        assert_same_torques(G, S, name, f"reordered rows={rows} cols={cols}:\n{dump(raw)}",
                            rows=rows, cols=cols)
        assert loops <= set(report.links)
        assert not report.unforced

    check()


@pytest.mark.parametrize("name", NAMES)
def test_swapping_the_sides_of_incidence_lists_changes_nothing(name):
    _, _, report0 = baseline(name)

    @PROPERTY
    @given(subsets(actuator_nodes(RAW[name])))
    def check(nodes):
        G, S, report = solve_tree(swap_sides(RAW[name], nodes))
        assert_same_torques(G, S, name, f"sides swapped at {sorted(nodes)}")
        assert report.flipped == report0.flipped
        assert (report.twigs, report.links) == (report0.twigs, report0.links)

    check()


@pytest.mark.parametrize("name", NAMES)
def test_reversing_between_pairs_changes_nothing(name):
    _, _, report0 = baseline(name)

    @PROPERTY
    @given(subsets(RAW[name]["branches"]))
    def check(branches):
        G, S, report = solve_tree(reverse_between(RAW[name], branches))
        assert_same_torques(G, S, name, f"between reversed for {sorted(branches)}")
        # the rules decide every direction: exactly the reversed branches now read flipped
        assert set(report.flipped) == set(report0.flipped) ^ set(branches)
        assert not report.unforced

    check()


@pytest.mark.parametrize("name", NAMES)
def test_all_transformations_at_once_change_nothing(name):
    @settings(PROPERTY, max_examples=8)
    @given(reorderings(name), subsets(actuator_nodes(RAW[name])),
           subsets(RAW[name]["branches"]), renamings(name))
    def check(drawn, sides, reversed_, mapping):
        raw, rows, cols = drawn
        raw = rename_tree(reverse_between(swap_sides(raw, sides), reversed_), mapping)
        inverse = {new: old for old, new in mapping.items()}
        G, S, _ = solve_tree(raw)
        assert_same_torques(names_back(G, inverse), names_back(S, inverse), name,
                            f"transformed:\n{dump(raw)}", rows=rows, cols=cols)

    check()


# --------------------------------------------------------------------------------
# 3. Negative controls: the comparisons can fail
# --------------------------------------------------------------------------------

# Moving one branch to the other side of an incidence list changes the network.
# (Not every move does: at a node with only two branches, moving one leaves a side
# empty and merely reverses the chain beyond it, which with odd laws and constant
# lengths gives the same G and S; these moves do change it.)
REAL_CHANGES = [
    ("example2", "n5", "b6"),    # the lower tendon's cable now pulls the other way
    ("example3", "n1", "b1"),    # the agonist's drive opposes its reflex
    ("example3", "n2", "b7"),
    ("buchner", "n5", "b13"),    # the lumbrical joins the ED terminal tendon from the other side
    ("buchner", "n12", "b9"),    # the extensor hood's second spring on the muscle's side
    ("buchner", "n10", "b5"),
]


@pytest.mark.parametrize("name, node, branch", REAL_CHANGES)
def test_moving_one_branch_to_the_other_side_changes_the_result_or_is_rejected(name, node,
                                                                                 branch):
    raw = move_to_other_side(RAW[name], node, branch)
    G0, S0, _ = baseline(name)
    try:
        G, S, _ = solve_tree(raw)
    except NetworkError:
        return  # rejected: fine
    assert differs(G, G0) or differs(S, S0), f"{name}: moving {branch} at {node} changed nothing"
    with pytest.raises(AssertionError):  # and the invariance check would have caught it
        assert_same_torques(G, S, name, f"{branch} moved at {node}")


def test_renaming_only_the_declaration_is_rejected():
    """A rename that misses the expressions leaves unknown names: an error, not a new result."""
    raw = copy.deepcopy(RAW["buchner"])
    raw["parameters"]["R11_renamed"] = raw["parameters"].pop("R11")
    with pytest.raises(NetworkError, match="R11"):
        network_of(raw)


def test_swapping_the_configuration_without_mapping_back_is_detected():
    """The row mapping matters: comparing unpermuted rows of a permuted file fails."""
    raw = copy.deepcopy(RAW["buchner"])
    raw["configuration"] = ["phi2", "phi1", "phi3"]
    raw["expect"]["G"] = [raw["expect"]["G"][i] for i in (1, 0, 2)]
    raw["expect"]["S"] = [raw["expect"]["S"][i] for i in (1, 0, 2)]
    G, S, _ = solve_tree(raw)
    assert_same_torques(G, S, "buchner", "rows mapped back", rows=[1, 0, 2])
    with pytest.raises(AssertionError):
        assert_same_torques(G, S, "buchner", "rows not mapped back")


# --------------------------------------------------------------------------------
# 4. The graph report of the Buchner finger
# --------------------------------------------------------------------------------

BUCHNER_BRANCHES = [f"b{k}" for k in range(1, 15)]


def test_buchner_report_twigs_links_added():
    raw = RAW["buchner"]
    assert list(raw["branches"]) == BUCHNER_BRANCHES
    _, _, report = baseline("buchner")
    loops = set(raw["geometry"]["loops"])
    assert loops == {"b10", "b13"}
    assert set(report.links) == loops and len(report.links) == 2
    assert set(report.twigs) == set(BUCHNER_BRANCHES) - loops and len(report.twigs) == 12
    assert set(report.added) == {"attach_n1", "attach_n2", "attach_n3", "attach_n4",
                                 "close_b10", "close_b13"}
    assert len(report.added) == 6
    assert report.flipped == ()
    assert report.unforced == ()
    assert report.hooks == ()


def test_buchner_between_pairs_are_written_in_the_listings_direction():
    """So 'nothing flipped' above means: the rules give the listing's directions.

    The listing (appendix C.4) splits each closing branch with a node of its own
    (n13 for b10, n14 for b13) behind its loop generator (b20: n7 -> n13, b19:
    n11 -> n14); the tool's G* does the same with the nodes close_b10, close_b13.
    """
    listing = yaml.safe_load((NETWORKS / "listings" / "buchner.yaml").read_text())
    lb = listing["branches"]
    assert (lb["b20"]["from"], lb["b20"]["to"], lb["b19"]["from"], lb["b19"]["to"]) == \
        ("n7", "n13", "n11", "n14")
    collapse = {"n13": "n7", "n14": "n11"}  # the listing's loop nodes, merged back
    as_tool = {"n13": "close_b10", "n14": "close_b13"}  # and their names in the tool's G*
    undirected = RAW["buchner"]
    for b, spec in undirected["branches"].items():
        written = [collapse.get(lb[b][end], lb[b][end]) for end in ("from", "to")]
        assert spec["between"] == written, b
    # and the directed G* the tool builds has exactly the listing's directions
    directed = network_tableau(network_of(undirected)).network
    ends = {br.name: (br.tail, br.head) for br in directed.branches}
    for b in BUCHNER_BRANCHES:
        expected = tuple(as_tool.get(lb[b][end], lb[b][end]) for end in ("from", "to"))
        assert ends[b] == expected, b
    assert ends["close_b10"] == ("n7", "close_b10") and ends["close_b13"] == ("n11", "close_b13")
    assert {ends[f"attach_n{k}"] for k in range(1, 5)} == {("n0", f"n{k}") for k in range(1, 5)}


@pytest.mark.parametrize("branch", BUCHNER_BRANCHES)
def test_buchner_reversed_between_pair_is_reported_flipped(branch):
    G, S, report = solve_tree(reverse_between(RAW["buchner"], [branch]))
    assert report.flipped == (branch,)
    _, _, report0 = baseline("buchner")
    assert (report.twigs, report.links, report.added) == \
        (report0.twigs, report0.links, report0.added)
    assert_same_torques(G, S, "buchner", f"between of {branch} reversed")
