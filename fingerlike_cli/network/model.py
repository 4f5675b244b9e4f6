"""The network model: a network file's located YAML tree, validated, as a Network.

:func:`build_network` reads the tree of :mod:`loader` section by section with the
mix-ins composed into its builder, each owning one part of the schema of the
design: :mod:`names_section` (configuration, inputs, parameters, definitions, which
are resolved, cycles being errors), :mod:`nodes_section` (one reference node,
hinges, incidence lists), :mod:`branches_section` (branch endpoints, laws brought
to their affine form with :mod:`laws`, torque branches), :mod:`geometry_section`
(`geometry`, `expect`) and :mod:`mechanism_section`, all reading through
:mod:`section_reader` (required and unknown keys, types, names; every expression
parsed with :mod:`expr`).  This module checks the top level and the whole, and
keeps the order of the build.  All problems of a file are collected and raised
together as one :class:`NetworkError`.  What a file becomes, :class:`Network` and
its parts, is in :mod:`network_data`; their names are importable from here too.
"""

from __future__ import annotations

from .branches_section import BRANCH_COMMON_KEYS, MAX_BRANCHES, BranchesSection
from ..core.collector import paused
from ..errors import SourceLocation
from .geometry_section import GeometrySection, entries
from .loader import YMap, YScalar
from .mechanism_section import MechanismSection
from .names_section import PARAMETER_KEYS, NamesSection, latex_symbol_problem
from .network_data import Branch, Expectation, GeometryEntry, Network, Node, Parameter
from .nodes_section import NODE_KINDS, NodesSection
from .route_section import RouteSection
from .section_reader import typo_targets

__all__ = ["BRANCH_COMMON_KEYS", "MAX_BRANCHES", "MAX_DISTINCT_FUNCTIONS", "NODE_KINDS",
           "PARAMETER_KEYS", "REQUIRED_TOP_KEYS", "TOP_KEYS", "Branch", "Expectation",
           "GeometryEntry", "Network", "Node", "Parameter", "build_network", "entries",
           "latex_symbol_problem", "load_network", "typo_targets"]

TOP_KEYS = ("fingerlike", "name", "title", "description", "configuration", "inputs",
            "parameters", "definitions", "nodes", "branches", "geometry", "hinge",
            "torque_branches", "expect", "mechanism")
REQUIRED_TOP_KEYS = ("fingerlike", "name", "configuration", "inputs", "nodes", "branches")
MAX_DISTINCT_FUNCTIONS = 1000  # sin(θ), sqrt(...), ...: generators of the solver's ring


@paused()
def build_network(tree: YMap, path: str) -> Network:
    """Validate ``tree`` and build the :class:`Network`; raises :class:`NetworkError`."""
    return _Builder(tree, path).build()


def load_network(path: str) -> Network:
    """Load and validate the network file at ``path``."""
    from .loader import load_file

    return build_network(load_file(path), path)


class _Builder(NamesSection, NodesSection, BranchesSection, GeometrySection, MechanismSection,
               RouteSection):
    """Reads a file's tree section by section (the mix-ins above), in the order below."""

    def build(self) -> Network:
        tree = self.tree
        self.check_keys(tree, TOP_KEYS, "the network file", REQUIRED_TOP_KEYS)
        self.check_version()
        name = self.network_name()
        title = self.optional_field_text(tree, "title")
        description = self.optional_field_text(tree, "description")
        self.symbols: dict = {}
        self.declared: dict = {}  # name -> (role, loc)
        configuration = self.declare(self.name_list("configuration", "configuration variable"),
                                     "configuration variable")
        inputs = self.declare(self.name_list("inputs", "input"), "input")
        if tree.get("configuration") is not None and not configuration and not self.sink.has_errors:
            self.error(tree.get("configuration").loc, "`configuration` must name at least one variable")
        parameters = self.parameters()
        self.parameter_numbers = {self.symbols[p.name]: p.value for p in parameters
                                  if p.value is not None and p.name in self.symbols}
        definitions = self.definitions()
        nodes, reference, hinge = self.nodes()
        branch_entries = self.branch_entries()
        directed = tree.get("torque_branches") is not None
        branches = self.branches(branch_entries, nodes, hinge, directed)
        self.declared_branches = {name for name, _, _ in branch_entries} | \
            {side[0] for sides in self.sides_of.values() for side in sides}
        torque = self.torque_branches(branches) if directed else None
        if torque and self.torque_list_complete:
            self.check_mechanical_nodes(nodes, branches, torque)
        self.reference_name = reference
        mechanism = self.parsed_mechanism = self.mechanism(configuration, parameters)
        attachments, loops = self.geometry(directed, nodes, branches)
        self.check_incidence_lists(nodes, branches, directed)
        nodes = self.expand_sides(nodes)
        expect = self.expectation(len(configuration), len(inputs))
        self.check_function_count(branches, attachments, loops)
        self.sink.raise_if_errors()
        return Network(
            path=self.path, name=name, title=title, description=description,
            configuration=tuple(configuration), inputs=tuple(inputs),
            parameters=tuple(parameters), definitions=definitions,
            nodes=tuple(nodes.values()), branches=tuple(branches.values()),
            reference=reference, torque_branches=torque, attachments=attachments,
            loops=loops, hinge=hinge, expect=expect, symbols=dict(self.symbols),
            mechanism=mechanism, warnings=self.warnings, **self.route_fields())

    def check_function_count(self, branches, attachments, loops):
        """At most MAX_DISTINCT_FUNCTIONS distinct sin(…), sqrt(…), … in the laws and the
        geometry: each is a generator of the solver's exact arithmetic (and its derivative
        another), whose cost grows with the square of their number."""
        import sympy

        exprs = [*(e.value for e in attachments.values()), *(e.value for e in loops.values())]
        for branch in branches.values():
            law = branch.law
            exprs += [law.mu, *law.phi.values(), *law.gamma.values(), *law.lam.values()]
        found = set()
        for expr in exprs:
            found |= {a for a in sympy.sympify(expr).atoms(sympy.Function, sympy.Pow)
                      if not (a.is_Pow and a.exp.is_Integer)}
            if len(found) > MAX_DISTINCT_FUNCTIONS:
                where = self.tree.key_node("geometry") or self.tree.key_node("branches")
                shown = ", ".join(sorted(str(a) for a in found)[:3])
                self.error(where.loc if where else SourceLocation(self.path, 1, 1),
                           f"the network's expressions hold more than {MAX_DISTINCT_FUNCTIONS} "
                           f"distinct functions ({shown}, …): each is a generator of the "
                           "solver's exact arithmetic, whose work grows as their square")
                return

    def check_version(self):
        value = self.tree.get("fingerlike")
        if value is None:
            return
        if isinstance(value, YScalar) and value.kind == "str" and value.text.strip() == "1":
            self.error(value.loc, "the schema version is the number 1, not the text \"1\": "
                       "write `fingerlike: 1` without quotes")
        elif not (isinstance(value, YScalar) and value.kind == "int" and value.text.strip() == "1"):
            self.error(value.loc, f"unsupported schema version {value.describe()}: "
                       "this fingerlike reads `fingerlike: 1`")

    def network_name(self) -> str:
        value = self.tree.get("name")
        if value is None:
            return "network"
        name = self.identifier(value, "`name`")
        return name or "network"

    def optional_text(self, key):
        value = self.tree.get(key)
        return None if value is None else self.text(value, f"`{key}`")
