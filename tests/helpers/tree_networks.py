"""A random tree (:mod:`helpers.random_trees`) written as a network file: the tree form of
`mechanism:` and one route of `points:` per tendon, so that the tool reads the same model
MuJoCo reads from :func:`~helpers.random_trees.tree_mjcf`.

Every number is written with ``repr`` (the shortest decimal that reads back as the same
double): the file's exact decimals are MuJoCo's doubles to within a unit in the last place.
"""

from __future__ import annotations

import numpy as np


def _list(values) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def body_lines(body) -> list:
    """The YAML lines of one body of ``mechanism.bodies`` (orientation as `xyaxes`)."""
    r = np.array(body.rotation, dtype=float)
    lines = [f"    - name: {body.name}",
             f"      parent: {body.parent or 'base'}",
             f"      pos: {_list(body.pos)}",
             f"      xyaxes: {_list([*r[:, 0], *r[:, 1]])}"]
    if body.joints:
        lines.append("      joints:")
        for joint in body.joints:
            limits = f", range: {_list(joint.range)}" if joint.range is not None else ""
            lines.append(f"        - {{name: {joint.name}, type: {joint.kind}, axis: "
                         f"{_list(joint.axis)}, pos: {_list(joint.pos)}{limits}}}")
    if body.inertial is not None:
        i = np.array(body.inertial.inertia, dtype=float)
        full = (i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])
        lines.append(f"      inertial: {{mass: {float(body.inertial.mass)!r}, pos: "
                     f"{_list(body.inertial.com)}, fullinertia: {_list(full)}}}")
    return lines


def tree_network(tree, sites: dict, tendons: dict, couplings: dict | None = None,
                 name: str = "random_tree") -> str:
    """The network file: one input F_k and one route per tendon (name -> site names), each
    pulled by a force through a cable; ``couplings``: joint -> its `follows` text."""
    couplings = couplings or {}
    configuration = [j.name for j in tree.joints() if j.name not in couplings]
    inputs = [f"F_{t}" for t in tendons]
    nodes = ["  o: reference"]
    branches, routes = [], []
    for t, path in tendons.items():
        nodes += [f"  n_{t}: mechanical", f"  a_{t}: {{actuator: [[M_{t}], [T_{t}]]}}"]
        branches += [f"  M_{t}: {{type: force, value: F_{t}, between: [o, a_{t}], cable: true}}",
                     f"  T_{t}: {{type: displacement, value: 0, between: [a_{t}, n_{t}]}}"]
        routes += [f"    {t}:", f"      path: [M_{t}, T_{t}]", "      points:"]
        for site in path:
            body, at = sites[site]
            routes.append(f"        - {{body: {body or 'base'}, at: {_list(at)}}}")
    lines = ["fingerlike: 1", f"name: {name}", f"configuration: [{', '.join(configuration)}]",
             f"inputs: [{', '.join(inputs)}]", "nodes:", *nodes, "branches:", *branches,
             "geometry:", "  routes:", *routes, "mechanism:",
             f"  gravity: {_list(tree.gravity)}", "  bodies:"]
    for body in tree.bodies:
        lines += body_lines(body)
    if couplings:
        lines.append("  couplings:")
        lines += [f"    - {{joint: {j}, follows: \"{text}\"}}" for j, text in couplings.items()]
    return "\n".join(lines) + "\n"


def random_tendons(rng, sites: dict, count: int, low: int = 2, high: int = 4) -> dict:
    """``count`` tendons, each through ``low`` to ``high`` distinct random sites."""
    names = sorted(sites)
    return {f"t{k}": [names[i] for i in rng.choice(len(names), size=int(rng.integers(low, high + 1)),
                                                   replace=False)]
            for k in range(1, count + 1)}
