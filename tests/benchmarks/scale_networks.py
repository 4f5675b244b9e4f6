"""Generated network files for the scaling benchmarks: N-finger hands and long chains.

* :func:`hand_document`: N copies of one finger file on its reference node.  In
  copy k every other name the finger declares (nodes, branches, parameters,
  definitions, configuration variables, inputs) gets the suffix ``_k``, in keys
  and inside expressions; prose (labels, descriptions, units) is kept.  The
  ``expect:`` and ``mechanism:`` sections are dropped (they describe one finger).
  Works for the undirected form (``geometry:``, default ``networks/buchner.yaml``)
  and the directed form (``torque_branches:``, ``networks/listings/buchner.yaml``).
* :func:`chain_document`: one cable from a motor through ``n`` springs in series to
  a joint: one independent part of about ``n`` branches.

The loader accepts at most ``model.MAX_BRANCHES`` branches; ``--branches`` picks the
largest hand (or chain) within a branch budget.

Usage, from the root of a clone of the repository::

    PYTHONPATH=. python tests/benchmarks/scale_networks.py hand 40 -o hand40.yaml
    PYTHONPATH=. python tests/benchmarks/scale_networks.py hand --branches 5000 -o hand5000.yaml
    PYTHONPATH=. python tests/benchmarks/scale_networks.py chain --branches 5000 -o chain.yaml

Not a test (pytest does not collect ``tests/benchmarks``); the tests import it.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FINGER = ROOT / "networks" / "buchner.yaml"  # the undirected form, with `geometry:`
LISTING_FINGER = ROOT / "networks" / "listings" / "buchner.yaml"  # the directed G*

# Sections of a network file whose names are renamed per copy and merged into the hand.
MERGED_KEYS = ("configuration", "inputs", "parameters", "definitions", "nodes", "branches",
               "torque_branches", "geometry")
NAMED_SECTIONS = ("parameters", "definitions", "nodes", "branches")  # names are the keys
NAMED_LISTS = ("configuration", "inputs")  # names are the entries
PROSE_KEYS = frozenset(("label", "description", "title", "unit", "latex"))  # text, not names
IDENTIFIER = re.compile(r"\b[A-Za-z_][A-Za-z0-9_]*\b")


def load_finger(path: Path = FINGER) -> dict:
    import yaml

    return yaml.safe_load(Path(path).read_text())  # a trusted file of the repository


def reference_node(finger: dict) -> str:
    (reference,) = [n for n, kind in finger["nodes"].items() if kind == "reference"]
    return reference


def finger_names(finger: dict) -> set:
    """Every name declared by the finger except its reference node."""
    names = {name for key in NAMED_SECTIONS for name in finger.get(key) or {}}
    names |= {name for key in NAMED_LISTS for name in finger.get(key) or ()}
    return names - {reference_node(finger)}


def rename(value, mapping: dict):
    """``value`` with every identifier in ``mapping`` replaced, in keys and expressions."""
    if isinstance(value, str):
        return IDENTIFIER.sub(lambda m: mapping.get(m.group(), m.group()), value)
    if isinstance(value, list):
        return [rename(v, mapping) for v in value]
    if isinstance(value, dict):
        return {rename(k, mapping): v if k in PROSE_KEYS else rename(v, mapping)
                for k, v in value.items()}
    return value


def suffixes(finger: dict, k: int) -> dict:
    return {name: f"{name}_{k}" for name in finger_names(finger)}


def finger_copy(finger: dict, k: int) -> dict:
    """The merged sections of copy ``k``, renamed, without the shared reference node."""
    copy = rename({key: finger[key] for key in MERGED_KEYS if key in finger}, suffixes(finger, k))
    del copy["nodes"][reference_node(finger)]
    return copy


def merge(parts: list):
    """Lists are concatenated, mappings merged (recursively: ``geometry``'s two maps)."""
    if isinstance(parts[0], list):
        return [item for part in parts for item in part]
    merged: dict = {}
    for part in parts:
        for key, value in part.items():
            if isinstance(value, dict) and key in merged and isinstance(merged[key], dict):
                merged[key] = merge([merged[key], value])
            else:
                merged[key] = value
    return merged


def hand_document(finger: dict, n: int) -> dict:
    """The network file of an ``n``-finger hand, as a YAML-ready tree (no ``expect:``)."""
    reference = reference_node(finger)
    copies = [finger_copy(finger, k) for k in range(1, n + 1)]
    hand = {"fingerlike": finger["fingerlike"], "name": f"hand{n}",
            "title": f"{n} copies of {finger['name']} sharing {reference}"}
    for key in MERGED_KEYS:
        if key in finger:
            hand[key] = merge([c[key] for c in copies])
    hand["nodes"][reference] = finger["nodes"][reference]
    return hand


def fingers_within(finger: dict, branches: int) -> int:
    """The most copies of ``finger`` whose hand has at most ``branches`` branches."""
    return max(1, branches // len(finger["branches"]))


def chain_document(n: int) -> dict:
    """A motor pulling a joint through ``n`` springs in series (one part, n + 3 branches).

    G = [[r]], S = [0]: the springs carry the motor's force unchanged.  Every spring has
    the same stiffness ``k``, so the node positions stay small rational functions.
    """
    nodes = {"n0": "reference", "m": "mechanical"}
    nodes.update({f"c{i}": "actuator" for i in range(n + 1)})
    branches = {"motor": {"type": "force", "value": "F", "from": "n0", "to": "c0",
                          "cable": True}}
    for i in range(n):
        branches[f"s{i}"] = {"type": "spring", "stiffness": "k", "from": f"c{i}",
                             "to": f"c{i + 1}"}
    branches["end"] = {"type": "displacement", "value": 0, "from": f"c{n}", "to": "m"}
    branches["joint"] = {"type": "displacement", "value": "L - r*q", "from": "n0", "to": "m"}
    return {"fingerlike": 1, "name": f"chain{n}", "title": f"a cable through {n} springs",
            "configuration": ["q"], "inputs": ["F"],
            "parameters": {"k": {}, "r": {}, "L": {}},
            "nodes": nodes, "branches": branches, "torque_branches": ["joint"]}


def text_of(document: dict) -> str:
    import yaml

    return yaml.safe_dump(document, sort_keys=False, width=1000)


def hand_text(n: int, finger_path: Path = FINGER) -> str:
    return text_of(hand_document(load_finger(finger_path), n))


def network_of(text: str, path: str):
    """The :class:`~fingerlike_cli.network.model.Network` of a generated file's text."""
    from fingerlike_cli.network.loader import load_text
    from fingerlike_cli.network.model import build_network

    return build_network(load_text(text, path), path)


def hand_network(finger: dict, n: int):
    return network_of(text_of(hand_document(finger, n)), f"<hand{n}>")


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kind", choices=("hand", "chain"))
    parser.add_argument("size", nargs="?", type=int,
                        help="fingers of the hand, or springs of the chain")
    parser.add_argument("--branches", type=int,
                        help="instead of SIZE: the largest network of at most this many branches")
    parser.add_argument("--finger", type=Path, default=FINGER,
                        help="the finger file a hand copies (default networks/buchner.yaml)")
    parser.add_argument("-o", "--output", type=Path, help="write here (default: stdout)")
    args = parser.parse_args(argv)
    if (args.size is None) == (args.branches is None):
        parser.error("give SIZE or --branches, not both")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    if args.kind == "hand":
        finger = load_finger(args.finger)
        n = args.size if args.size is not None else fingers_within(finger, args.branches)
        document = hand_document(finger, n)
    else:
        n = args.size if args.size is not None else max(1, args.branches - 3)
        document = chain_document(n)
    text = text_of(document)
    if args.output is None:
        sys.stdout.write(text)
    else:
        args.output.write_text(text)
        print(f"{args.output}: {document['name']}, {len(document['branches'])} branches",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
