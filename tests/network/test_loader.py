"""The located YAML loader: positions, duplicate keys, and hostile documents."""

import os

import pytest

from fingerlike_cli.errors import NetworkError
from fingerlike_cli.network.loader import YMap, YScalar, YSeq, load_text


def messages(text, path="t.yaml"):
    with pytest.raises(NetworkError) as info:
        load_text(text, path)
    return [d.format() for d in info.value.diagnostics]


def test_positions_of_keys_and_values():
    tree = load_text("a: 1\nb:\n  - x\n  - {c: 0.5}\n", "t.yaml")
    assert isinstance(tree, YMap) and tree.keys() == ["a", "b"]
    assert tree.key_node("b").loc.line == 2 and tree.key_node("b").loc.col == 1
    seq = tree.get("b")
    assert isinstance(seq, YSeq)
    assert (seq.items[0].loc.line, seq.items[0].loc.col) == (3, 5)
    inner = seq.items[1].get("c")
    assert isinstance(inner, YScalar) and inner.text == "0.5" and inner.kind == "float"
    assert (inner.loc.line, inner.loc.col) == (4, 9)


def test_scalars_keep_their_text():
    tree = load_text("v: 1e3\nw: 0.10\n", "t.yaml")
    assert tree.get("v").text == "1e3" and tree.get("w").text == "0.10"


def test_duplicate_keys_are_all_reported():
    assert messages("a: 1\nb: 2\na: 3\nb: 4\n") == [
        "t.yaml:3:1: error: duplicate key `a` (first given at line 1)",
        "t.yaml:4:1: error: duplicate key `b` (first given at line 2)",
    ]


def test_syntax_error_is_located():
    assert messages("a: [1, 2\nb: 3\n") == [
        "t.yaml:2:2: error: YAML syntax error: expected ',' or ']', but got ':' "
        "(while parsing a flow sequence)"]


def test_alias_bomb_is_bounded():
    levels = ['a: &a ["x","x","x","x","x","x","x","x","x"]']
    for i, name in enumerate("bcdefgh"):
        prev = "abcdefgh"[i]
        levels.append(f"{name}: &{name} [" + ",".join([f"*{prev}"] * 9) + "]")
    (message,) = messages("\n".join(levels) + "\n")  # 9**8 values if it were expanded
    assert "more than 200000 values" in message


def test_tags_cannot_construct_objects():
    assert messages("a: !!python/object:os.system ls\n") == [
        "t.yaml:1:4: error: YAML tags are not supported (`!!python/object:os.system`)"]


def test_non_utf8_bytes_are_located():
    assert messages(b"a: 1\nname: \xff\n") == ["t.yaml:2:7: error: the file is not valid UTF-8 (byte 0xff)"]


@pytest.mark.parametrize("text, expected", [
    ("", "t.yaml:1:1: error: the file is empty: expected a mapping with `fingerlike: 1`"),
    ("- 1\n", "t.yaml:1:1: error: the document must be a mapping, not a list"),
    ("a: " + "[" * 150 + "]" * 150 + "\n", "t.yaml:1:104: error: the document is nested more than 100 levels deep"),
    ("a: 1\n<<: {b: 2}\n", "t.yaml:2:1: error: YAML merge keys (`<<`) are not supported"),
])
def test_unusable_documents(text, expected):
    assert messages(text) == [expected]


def test_a_network_with_too_many_branches_is_refused():
    from fingerlike_cli.network.model import MAX_BRANCHES, build_network

    branches = "".join(f"  b{i}: {{type: displacement, value: 0, between: [o, a]}}\n"
                       for i in range(MAX_BRANCHES + 1))
    text = ("fingerlike: 1\nname: big\nconfiguration: [q]\ninputs: []\n"
            "nodes: {o: reference, a: mechanical}\nbranches:\n" + branches)
    with pytest.raises(NetworkError) as info:
        build_network(load_text(text, "big.yaml"), "big.yaml")
    assert [d.format() for d in info.value.diagnostics] == [
        f"big.yaml:7:3: error: the network has {MAX_BRANCHES + 1} branches; this fingerlike "
        f"solves networks of at most {MAX_BRANCHES}"]


@pytest.mark.parametrize("make, message", [
    (lambda p: os.mkfifo(p), "it is a FIFO (named pipe), not a regular file"),
    (lambda p: p.mkdir(), "it is a folder, not a regular file"),
])
def test_only_a_regular_file_is_read(tmp_path, make, message):
    from fingerlike_cli.network.loader import load_file

    path = tmp_path / "net.yaml"
    make(path)
    with pytest.raises(NetworkError) as info:
        load_file(str(path))  # a FIFO would block a plain open() for ever
    assert [d.format() for d in info.value.diagnostics] == [
        f"{path}: error: cannot read the file: {message}"]


def test_a_name_too_long_for_the_system_is_a_located_error(tmp_path, monkeypatch):
    from click.testing import CliRunner

    from fingerlike_cli.cli import main

    monkeypatch.chdir(tmp_path)
    name = "n" * 300
    for command in (["check", name], ["solve", name], ["solve", name + ".yaml"]):
        result = CliRunner().invoke(main, command)
        assert result.exit_code == 1, result.output
        assert result.output.startswith(f"{name}") and "File name too long" in result.output


def test_the_fast_parsers_empty_value_scan_visits_a_shared_node_once():
    """libyaml composes aliases as shared nodes: 40 levels of [*a, *a] are 2⁴⁰ paths but
    41 nodes, and the scan for empty values must walk the nodes, not the paths (it would
    not finish otherwise)."""
    import yaml

    from fingerlike_cli.network.loader import _has_empty_value

    lines = ["l0: &a0 [x, y]"] + [f"l{k}: &a{k} [*a{k - 1}, *a{k - 1}]" for k in range(1, 41)]
    node = yaml.compose("\n".join(lines) + "\nlast: \n", Loader=yaml.SafeLoader)
    assert _has_empty_value(node)  # the empty value after every shared level is found
    node = yaml.compose("\n".join(lines) + "\n", Loader=yaml.SafeLoader)
    assert not _has_empty_value(node)
