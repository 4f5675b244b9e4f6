"""What a network file becomes: the frozen data classes of the model.

:class:`Network` and its parts (:class:`Parameter`, :class:`Node`, :class:`Branch`,
:class:`GeometryEntry`, :class:`Expectation`) as :mod:`model` builds them from a
file; every later stage (graph, tableau, solve, torques, exports) reads them.  The
mechanism's classes live in :mod:`mechanism`.  Nothing here parses or validates.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import SourceLocation
from .laws import BranchLaw


@dataclass(frozen=True)
class Parameter:
    name: str
    value: object  # an exact SymPy number, or None when symbolic only
    unit: str | None
    latex: str | None
    description: str | None
    loc: SourceLocation


@dataclass(frozen=True)
class Node:
    name: str
    kind: str  # "reference", "mechanical" or "actuator"
    sides: tuple | None  # the nodal incidence list: two tuples of branch names
    loc: SourceLocation
    side_locations: tuple | None = None  # where each listed branch name was written


@dataclass(frozen=True)
class Branch:
    name: str
    type: str
    tail: str | None  # `from` (after hinging); None in the undirected form
    head: str | None  # `to`
    between: tuple | None  # the undirected pair (after hinging)
    law: BranchLaw
    cable: bool
    label: str | None
    description: str | None
    loc: SourceLocation
    pulley: str | None = None  # the `pulley` element this branch is one side of
    half: int = 0  # which side: 1 (its law ties the lengths) or 2 (its law ties the tensions)


@dataclass(frozen=True)
class GeometryEntry:
    """One entry of `geometry.attachments` or `geometry.loops`: a length function of θ."""

    value: object  # SymPy expression
    loc: SourceLocation


@dataclass(frozen=True)
class Expectation:
    """The `expect:` block: the printed result a network must reproduce."""

    G: tuple | None  # rows of SymPy expressions
    S: tuple | None
    loc: SourceLocation
    locations: dict = field(default_factory=dict)  # "G[i,j]" / "S[i]" (1-based) -> location


@dataclass(frozen=True)
class Network:
    path: str
    name: str
    title: str | None
    description: str | None
    configuration: tuple  # names
    inputs: tuple
    parameters: tuple  # Parameter, in file order
    definitions: dict  # name -> resolved SymPy expression
    nodes: tuple  # Node, in file order (hinged names removed)
    branches: tuple  # Branch, in file order
    reference: str
    torque_branches: tuple | None  # None: the undirected form
    attachments: dict = field(default_factory=dict)  # node -> GeometryEntry
    loops: dict = field(default_factory=dict)  # closing branch -> GeometryEntry
    routes: tuple = ()  # routes.Route: `geometry.routes`, the tree-independent form
    closing: dict = field(default_factory=dict)  # `geometry.closing`: branch -> location
    geometry_loc: SourceLocation | None = None  # where `geometry` was written
    hinge: dict = field(default_factory=dict)  # alias -> canonical node
    expect: Expectation | None = None
    symbols: dict = field(default_factory=dict)  # every user name -> SymPy symbol
    mechanism: object = None  # mechanics.Mechanism: the `mechanism:` section, if any
    warnings: tuple = ()  # Diagnostic (severity "warning"): legal, but likely a mistake

    @property
    def is_directed(self) -> bool:
        return self.torque_branches is not None

    def branch(self, name: str) -> Branch:
        return self._branch_map()[name]

    def node(self, name: str) -> Node:
        return {n.name: n for n in self.nodes}[name]

    def _branch_map(self) -> dict:
        return {b.name: b for b in self.branches}

    @property
    def configuration_symbols(self) -> tuple:
        return tuple(self.symbols[n] for n in self.configuration)

    @property
    def input_symbols(self) -> tuple:
        return tuple(self.symbols[n] for n in self.inputs)

    @property
    def parameter_values(self) -> dict:
        return {p.name: p.value for p in self.parameters}
