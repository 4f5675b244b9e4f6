"""The length functions and the expected result of a network file: `geometry`, `expect`.

A mix-in of the model builder (see :mod:`model`).  `geometry` (the undirected form
only) gives the length functions of θ: `attachments` per node and `loops` per
closing branch, from which :mod:`graph` builds G*.  `expect` is the printed G and S
a network must reproduce, their shapes checked against the configuration and the
inputs; neither may use an input.
"""

from __future__ import annotations

from ..errors import did_you_mean
from .network_data import Expectation, GeometryEntry
from .section_reader import SectionReader


GEOMETRY_KEYS = ("attachments", "loops", "routes", "closing")


def entries(count: int, noun: str = "entry", plural: str = "entries") -> str:
    return f"{count} {noun if count == 1 else plural}"



class GeometrySection(SectionReader):
    """The `geometry` and `expect` of the model builder."""

    def geometry(self, directed, nodes, branches):
        value = self.tree.get("geometry")
        if value is None:
            return {}, {}
        if directed:
            self.error(self.tree.key_node("geometry").loc, "`geometry` belongs to the undirected "
                       "form; a file with `torque_branches` is a directed G* with its augmenting "
                       "branches written out")
            return {}, {}
        mapping = self.mapping(value, "`geometry`")
        if mapping is None:
            return {}, {}
        self.check_keys(mapping, GEOMETRY_KEYS, "`geometry`")
        self.route_form = ()
        if mapping.get("routes") is not None:
            self.route_form = (self.routes(mapping.get("routes"), nodes, branches,
                                           self.reference_name, self.parsed_mechanism),
                               self.closing(mapping.get("closing"), branches)
                               if mapping.get("closing") is not None else {}, mapping.loc)
        elif mapping.get("closing") is not None:
            self.error(mapping.key_node("closing").loc, "`geometry.closing` chooses the closing "
                       "branches of the route form; without `routes`, the closing branches are "
                       "the keys of `geometry.loops`")
        if mapping.get("closing") is not None and mapping.get("loops") is not None:
            self.error(mapping.key_node("closing").loc, "give `geometry.closing` or "
                       "`geometry.loops`, not both: the keys of `loops` are the closing branches")
        hinge = getattr(self, "hinge_aliases", {})
        names = self.names_for(inputs=False)
        parts = []
        for key, known in (("attachments", nodes), ("loops", self.declared_branches)):
            entries, given = {}, {}  # given: node -> the key that gave it (hinged names are one)
            sub_map = self.optional_mapping(mapping, key, f"`geometry.{key}`")
            for k, v in (sub_map.entries if sub_map else ()):
                name = hinge.get(k.text, k.text) if key == "attachments" else k.text
                if name not in known:
                    kind = "node" if key == "attachments" else "branch"
                    self.error(k.loc, f"unknown {kind} `{k.text}` in `geometry.{key}`"
                               f"{did_you_mean(k.text, known)}")
                    continue
                if name in given:  # `n1` and `m1` with `hinge: [[n1, m1]]`
                    self.error(k.loc, f"the attachment of `{name}` is given twice: here as "
                               f"`{k.text}` and on line {given[name].loc.line} as "
                               f"`{given[name].text}` (hinged nodes are one node); give it once")
                    continue
                given[name] = k
                expr = self.parse(v, names, f"the entry `geometry.{key}.{k.text}`",
                                  forbidden=self.forbidden_inputs())
                if expr is not None and (key == "attachments" or name in branches):
                    entries[name] = GeometryEntry(expr, k.loc)
            parts.append(entries)
        return parts[0], parts[1]

    def route_fields(self) -> dict:
        """The route form's fields of the Network, when the file gives `geometry.routes`."""
        if not getattr(self, "route_form", ()):
            return {}
        routes, closing, loc = self.route_form
        return {"routes": routes, "closing": closing, "geometry_loc": loc}

    def expectation(self, n_config, n_inputs) -> Expectation | None:
        mapping = self.optional_mapping(self.tree, "expect", "`expect`")
        if mapping is None:
            return None
        self.check_keys(mapping, ("G", "S"), "`expect`")
        names = self.names_for(inputs=False)
        forbidden = {n: f"the input `{n}` cannot appear in G or S"
                     for n, (role, _) in self.declared.items() if role == "input"}
        G = S = None
        locations: dict = {}
        if mapping.get("G") is not None:
            rows = self.sequence(mapping.get("G"), "`expect.G`")
            if rows is not None:
                if len(rows.items) != n_config:
                    self.error(rows.loc, f"`expect.G` has {entries(len(rows.items), 'row', 'rows')}; "
                               f"G has one per configuration variable ({n_config})")
                parsed_rows = []
                for i, row in enumerate(rows.items, start=1):
                    row_seq = self.sequence(row, "a row of `expect.G`")
                    if row_seq is None:
                        continue
                    if len(row_seq.items) != n_inputs:
                        self.error(row_seq.loc, f"this row of `expect.G` has "
                                   f"{entries(len(row_seq.items))}; G has one column per input "
                                   f"({n_inputs})")
                    parsed_rows.append(tuple(self.parse(e, names, "an entry of `expect.G`",
                                                        forbidden=forbidden) for e in row_seq.items))
                    locations.update({f"G[{i},{j}]": e.loc for j, e in enumerate(row_seq.items, 1)})
                G = tuple(parsed_rows)
        if mapping.get("S") is not None:
            seq = self.sequence(mapping.get("S"), "`expect.S`")
            if seq is not None:
                if len(seq.items) != n_config:
                    self.error(seq.loc, f"`expect.S` has {entries(len(seq.items))}; S has one per "
                               f"configuration variable ({n_config})")
                S = tuple(self.parse(e, names, "an entry of `expect.S`", forbidden=forbidden)
                          for e in seq.items)
                locations.update({f"S[{i}]": e.loc for i, e in enumerate(seq.items, 1)})
        return Expectation(G, S, mapping.loc, locations)
