"""The nodes of a network file: their kinds, the reference, `hinge` and incidence lists.

A mix-in of the model builder (see :mod:`model`).  It reads `nodes` (one reference,
mechanical and actuator nodes, an actuator's nodal incidence list of two sides),
joins the `hinge` groups into one node each, and, once the branches are read,
checks that every incidence list partitions its node's branches and, in a directed
G*, that its sides agree with the branches' directions.
"""

from __future__ import annotations

from ..errors import closest, did_you_mean
from .loader import YMap, YScalar
from .network_data import Node
from .section_reader import SectionReader

NODE_KINDS = ("reference", "mechanical", "actuator")


class NodesSection(SectionReader):
    """The `nodes` and `hinge` of the model builder, and the incidence-list checks."""

    def nodes(self):
        value = self.tree.get("nodes")
        nodes: dict[str, Node] = {}
        self.hinge_aliases = {}
        mapping = self.mapping(value, "`nodes`") if value is not None else None
        if mapping is None:
            self.nodes_incomplete = True
            return nodes, "", {}
        for key, spec in mapping.entries:
            self.declared_nodes.add(key.text)
            name = self.identifier(key, "a node")
            if name is None:
                continue
            node = self.node(name, key, spec)
            if node is not None:
                nodes[name] = node
        hinge = self.hinge(nodes)
        self.hinge_aliases = hinge
        for alias in hinge:
            nodes.pop(alias, None)
        references = [n for n in nodes.values() if n.kind == "reference"]
        if not references and len(nodes) == len(mapping.entries):  # else a bad node may be it
            self.error(mapping.loc, "no reference node: mark exactly one node `reference`")
        for extra in references[1:]:
            self.error(extra.loc, f"a second reference node `{extra.name}` (the reference is "
                       f"`{references[0].name}`); join them with `hinge:` if they are one")
        return nodes, (references[0].name if references else ""), hinge

    def node(self, name, key, spec) -> Node | None:
        if isinstance(spec, YScalar) and spec.kind == "str":
            if spec.text in NODE_KINDS:
                return Node(name, spec.text, None, key.loc)
            self.error(spec.loc, f"unknown node kind `{spec.text}` for node `{name}`"
                       f"{did_you_mean(spec.text, NODE_KINDS)}; use reference, mechanical or actuator")
            return None
        if isinstance(spec, YMap):
            self.check_keys(spec, ("actuator",), f"node `{name}`", ("actuator",))
            lists = spec.get("actuator")
            listed = self.incidence_list(lists, name) if lists is not None else None
            if listed is None:
                return Node(name, "actuator", None, key.loc)
            sides = tuple(tuple(n for n, _ in side) for side in listed)
            locations = tuple(tuple(loc for _, loc in side) for side in listed)
            return Node(name, "actuator", sides, key.loc, locations)
        self.error(spec.loc, f"node `{name}` must be `reference`, `mechanical`, `actuator` or "
                   "`{actuator: [[...], [...]]}`, not " + spec.describe())
        return None

    def incidence_list(self, value, node) -> tuple | None:
        seq = self.sequence(value, f"the incidence list of `{node}`")
        if seq is None:
            return None
        if len(seq.items) != 2:
            self.error(seq.loc, f"the incidence list of `{node}` must have two sides, "
                       f"[[...], [...]], not {len(seq.items)}")
            return None
        sides = []
        for side in seq.items:
            side_seq = self.sequence(side, f"a side of the incidence list of `{node}`")
            if side_seq is None:
                return None
            names = []
            for item in side_seq.items:
                branch = self.identifier(item, f"a branch in the incidence list of `{node}`")
                if branch is not None:
                    names.append((branch, item.loc))
            sides.append(tuple(names))
        return tuple(sides)

    def hinge(self, nodes) -> dict:
        value = self.tree.get("hinge")
        if value is None:
            return {}
        seq = self.sequence(value, "`hinge`")
        aliases: dict[str, str] = {}
        for group in (seq.items if seq else ()):
            group_seq = self.sequence(group, "each `hinge` group")
            if group_seq is None:
                continue
            members = []
            for item in group_seq.items:
                name = self.identifier(item, "a hinged node")
                if name is None:
                    continue
                if name not in nodes:
                    self.error(item.loc, f"unknown node `{name}` in `hinge`{did_you_mean(name, nodes)}")
                elif name in aliases or any(name == m for m, _ in members) or name in aliases.values():
                    self.error(item.loc, f"node `{name}` is hinged twice")
                else:
                    members.append((name, item.loc))
            if len(group_seq.items) < 2:
                self.error(group_seq.loc, "a `hinge` group joins at least two nodes")
                continue
            if len(members) < 2:
                continue
            first = members[0][0]
            for name, loc in members[1:]:
                if nodes[name].kind == "reference":
                    self.error(loc, f"the reference `{name}` must come first in its `hinge` group")
                    continue
                if nodes[name].sides is not None:
                    self.error(loc, f"`{name}` has an incidence list and cannot be hinged onto `{first}`")
                aliases[name] = first
        return aliases

    def check_incidence_lists(self, nodes, branches, directed):
        """Each list partitions the node's branches; in G* the sides have opposite signs."""
        at_node: dict[str, list[str]] = {n: [] for n in nodes}
        unknown_ends = set()  # branches whose endpoints are themselves in error
        for name, (tail, head, between) in self.branch_ends.items():
            ends = (tail, head) if between is None else between
            if None in ends:
                unknown_ends.add(name)
            for end in ends:
                if end in at_node and name not in at_node[end]:
                    at_node[end].append(name)
        for node in nodes.values():
            if node.kind == "actuator" and node.sides is None and not directed:
                self.error(node.loc, f"actuator node `{node.name}` needs its nodal incidence list "
                           f"in the undirected form: `{node.name}: {{actuator: [[...], [...]]}}`")
            if node.sides is None or node.kind != "actuator":
                continue
            listed = [(n, loc) for side, locs in zip(node.sides, node.side_locations)
                      for n, loc in zip(side, locs)]
            seen, meant = set(), set()  # meant: what a misspelt entry most likely names
            declared = getattr(self, "declared_branches", None)
            side_of = {side: (pulley, ends) for pulley, sides in self.sides_of.items()
                       for side, ends, _ in sides}
            for name, loc in listed:
                if name in side_of:  # the list would name that branch twice, or where it is not
                    pulley, ends = side_of[name]
                    why = f": name the pulley, `{pulley}`, which stands for its sides at " \
                        f"`{node.name}`" if node.name in ends else f" and joins {ends[0]} and " \
                        f"{ends[1]}, not `{node.name}`: an incidence list names a pulley, by its " \
                        "own name, at the nodes its sides join"
                    self.error(loc, f"`{name}` in the incidence list of `{node.name}` is a side of "
                               f"the pulley `{pulley}`{why}")
                    meant.add(pulley)
                elif name in seen:
                    self.error(loc, f"branch `{name}` appears twice in the incidence list of `{node.name}`")
                elif name not in self.branch_ends and (declared is None or name not in declared):
                    # one error for a misspelling, not also "missing branch" for the one meant
                    self.error(loc, f"unknown branch `{name}` in the incidence list of "
                               f"`{node.name}`{did_you_mean(name, at_node[node.name])}")
                    meant.add(closest(name, at_node[node.name]))
                elif name in self.branch_ends and name not in at_node[node.name] \
                        and name not in unknown_ends:
                    self.error(loc, f"branch `{name}` in the incidence list of `{node.name}` is "
                               f"not incident on `{node.name}`")
                seen.add(name)
            for name in at_node[node.name]:
                if name not in seen and name not in meant:
                    self.error(node.loc, f"the incidence list of `{node.name}` is missing branch `{name}`")
            if directed:
                self.check_sides(node, branches)

    def check_sides(self, node, branches):
        signs = []
        for side_index, side in enumerate(node.sides):
            for name in side:
                b = branches.get(name)
                if b is None or b.tail is None:
                    continue
                sign = 1 if b.head == node.name else -1
                signs.append((side_index, sign, name))
        if not signs:
            return
        first_side, first_sign, first = signs[0]
        for side_index, sign, name in signs[1:]:
            expected = first_sign if side_index == first_side else -first_sign
            if sign != expected:
                relation = "the same side as" if side_index == first_side else "the other side from"
                enters = lambda s: "enters" if s > 0 else "leaves"  # noqa: E731
                self.error(node.loc, f"directions contradict the incidence list of `{node.name}`: "
                           f"`{first}` {enters(first_sign)} it and `{name}` {enters(sign)} it, but "
                           f"`{name}` is on {relation} `{first}`")
                return
