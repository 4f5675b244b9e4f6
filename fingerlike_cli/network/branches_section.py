"""The branches of a network file: types, keys, endpoints, laws and `torque_branches`.

A mix-in of the model builder (see :mod:`model`).  Each branch's keys are those of
its type in :data:`branch_types.BRANCH_TYPES`; its endpoints are `between` (the
undirected form) or `from` and `to` (a directed G*, after hinging); its law is
brought to the affine form with :mod:`laws` (or, when not affine, held as a
residual with its linearization).  `torque_branches` lists the
independent displacement generators of G*, and every mechanical node must meet one.
"""

from __future__ import annotations

import dataclasses

from .branch_types import BRANCH_TYPES
from ..errors import did_you_mean
from ..core.expr import RESERVED_NAMES, parse_equation
from .laws import (LawError, NonlinearLaw, branch_law, check_configuration_use,
                   condition_problem, conditions_of, linear_residual_of, residual_of,
                   shown_value, unreal_message, unreal_part)
from .loader import YScalar
from .network_data import Branch
from .section_reader import SectionReader, typo_targets

BRANCH_COMMON_KEYS = ("type", "between", "from", "to", "cable", "label", "description")
MAX_BRANCHES = 5000  # bounded work: the sparse solve's pivot search grows with the square of a part


class BranchesSection(SectionReader):
    """The `branches` and `torque_branches` of the model builder."""

    def branch_entries(self) -> list:
        mapping = self.optional_mapping(self.tree, "branches", "`branches`")
        if mapping is None:
            return []
        if len(mapping.entries) > MAX_BRANCHES:
            self.error(mapping.loc, f"the network has {len(mapping.entries)} branches; this "
                       f"fingerlike solves networks of at most {MAX_BRANCHES}")
            return []
        entries = []
        for key, spec in mapping.entries:
            name = self.identifier(key, "a branch")
            if name is None:
                continue
            if name in RESERVED_NAMES:
                self.error(key.loc, f"`{name}` is reserved and cannot name a branch")
                continue
            spec_map = self.mapping(spec, f"branch `{name}`")
            if spec_map is not None:
                entries.append((name, key, spec_map))
        if not entries and not self.sink.has_errors:
            self.error(mapping.loc, "the network has no branches")
        return entries

    def branches(self, entries, nodes, hinge, directed) -> dict:
        names = {name: None for name, _, _ in entries}
        law_names = dict(self.names_for(inputs=True))
        configuration_symbols = {self.symbols[n] for n, (r, _) in self.declared.items()
                                 if r == "configuration variable"}
        input_symbols = {self.symbols[n]: i for i, n in enumerate(
            n for n, (r, _) in self.declared.items() if r == "input")}  # looked up, in order
        result = {}
        for name, key, spec in entries:
            branch_type = self.branch_type(name, spec)
            if branch_type is None:
                continue
            kind = BRANCH_TYPES[branch_type]
            required, optional = kind.required, kind.optional
            allowed = BRANCH_COMMON_KEYS + kind.keys
            for k, _ in spec.entries:
                if k.text in allowed:
                    continue
                owner = [t.name for t in BRANCH_TYPES.values() if k.text in t.keys]
                if owner:
                    self.error(k.loc, f"`{k.text}` is not a key of a `{branch_type}` branch "
                               f"(it belongs to `{owner[0]}`)")
                else:
                    self.error(k.loc, f"unknown key `{k.text}` in branch `{name}`"
                               f"{did_you_mean(k.text, allowed)}")
            misspelt = typo_targets(spec, allowed)
            for k in required:
                if spec.get(k) is None and k not in misspelt:
                    self.error(spec.loc, f"branch `{name}` ({branch_type}) is missing `{k}`")
            if kind.sides and spec.get("between") is None:
                given = spec.get("from") or spec.get("to")
                self.error((given or spec).loc, f"the {kind.name} `{name}` needs `between: [a, b]`, "
                           f"the two ends of its cable, " + ("not `from`/`to`: its sides are "
                           "directed by the tool" if given else "and its `axle`"))
                continue
            tail, head, between = self.endpoints(name, spec, nodes, hinge, directed and not kind.sides)
            at = {k: self.branch_node(name, spec.get(k), f"`{k}`", nodes, hinge)
                  for k in kind.node_keys if spec.get(k) is not None}
            self.branch_ends[name] = (tail, head, between + tuple(at.values())
                                      if between and kind.sides else between)
            exprs = {}
            for k in required + optional:
                if spec.get(k) is None or k in kind.node_keys:
                    continue
                what = f"the {k.replace('_', ' ')} of branch `{name}`"
                if k in kind.equation_keys:
                    exprs[k] = self.parse_law(spec.get(k), law_names, names, name)
                else:
                    exprs[k] = self.parse(spec.get(k), law_names, what, branches=names, own_branch=name)
            if any((at if k in kind.node_keys else exprs).get(k) is None for k in required) or \
                    None in exprs.values() or None in at.values():
                continue
            if not self.values_usable(name, branch_type, exprs, spec):
                continue
            cable = self.flag(spec.get("cable"), "`cable`")
            label = self.optional_field_text(spec, "label")
            description = self.optional_field_text(spec, "description")
            if kind.sides:
                if between is not None and None not in between:
                    result.update(self.side_branches(name, key, spec, kind, between, at, exprs,
                                                     names, input_symbols, configuration_symbols,
                                                     directed, (cable, label, description)))
                continue
            law = self.branch_law(name, branch_type, exprs, spec, names,
                                  input_symbols, configuration_symbols)
            if law is None:
                continue
            result[name] = Branch(name, branch_type, tail, head, between, law, cable, label,
                                  description, key.loc)
        return result

    def side_branches(self, name, key, spec, kind, ends, at, exprs, names, inputs,
                      configuration, directed, common) -> dict:
        """The branches one entry of a type with ``sides`` stands for (a pulley's two sides)."""
        sides = kind.sides(name, ends, at, exprs)
        result = {}
        for side, (end, other), _ in sides:
            if side in names:
                self.error(key.loc, f"the {kind.name} `{name}` is written as branches "
                           + " and ".join(f"`{s[0]}`" for s in sides) + f"; the name `{side}` "
                           "is taken: rename one of them")
                return {}
            if end == other:
                self.error(spec.get(kind.node_keys[0]).loc, f"the {kind.name} `{name}`: its "
                           f"`{kind.node_keys[0]}` `{other}` is also an end of its cable; a "
                           "cable's ends are not on the axle it runs round")
                return {}
        side_names = {**names, **{s[0]: None for s in sides}}
        for index, (side, (end, other), residual) in enumerate(sides, start=1):
            law = self.branch_law(name, kind.name, exprs, spec, side_names, inputs,
                                  configuration, side=(side, residual))
            if law is None:
                return {}
            tail, head, between = (end, other, None) if directed else (None, None, (end, other))
            result[side] = Branch(side, kind.name, tail, head, between, law, *common, key.loc,
                                  pulley=name, half=index)
        self.sides_of[name] = tuple(sides)
        return result

    def expand_sides(self, nodes) -> dict:
        """Incidence lists name a pulley by its own name: put its sides there instead."""
        result = {}
        for node in nodes.values():
            if node.sides is None or not self.sides_of:
                result[node.name] = node
                continue
            written = node.side_locations or tuple((None,) * len(side) for side in node.sides)
            sides, locations = [], []
            for names, locs in zip(node.sides, written):
                pairs = [(part, loc) for n, loc in zip(names, locs)
                         for part in self.sides_at(n, node.name)]
                sides.append(tuple(part for part, _ in pairs))
                locations.append(tuple(loc for _, loc in pairs))
            result[node.name] = dataclasses.replace(
                node, sides=tuple(sides),
                side_locations=tuple(locations) if node.side_locations else None)
        return result

    def sides_at(self, name, node) -> list:
        """The branches that ``name`` in ``node``'s incidence list stands for there."""
        if name not in self.sides_of:
            return [name]
        return [side for side, (end, other), _ in self.sides_of[name] if node in (end, other)]

    def branch_node(self, name, value, what, nodes, hinge):
        """The node a branch's key names (after hinging), or None with the error reported."""
        ident = self.identifier(value, what)
        if ident is None:
            return None
        canonical = hinge.get(ident, ident)
        if canonical not in nodes:
            if ident not in self.declared_nodes and not self.nodes_incomplete:
                self.error(value.loc, f"branch `{name}` is on undeclared node `{ident}`"
                           f"{did_you_mean(ident, nodes)}")
            return None
        return canonical

    def branch_type(self, name, spec) -> str | None:
        value = spec.get("type")
        if value is None:
            self.error(spec.loc, f"branch `{name}` has no `type` (one of "
                       + ", ".join(BRANCH_TYPES) + ")")
            return None
        text = value.text if isinstance(value, YScalar) else None
        if text not in BRANCH_TYPES:
            shown = value.describe()
            hint = did_you_mean(text, BRANCH_TYPES) if text else ""
            self.error(value.loc, f"unknown branch type {shown} for `{name}`{hint}; use "
                       + ", ".join(BRANCH_TYPES))
            return None
        return text

    def parse_law(self, scalar, names, branches, own):
        if not isinstance(scalar, YScalar) or scalar.kind == "null":
            self.error(scalar.loc, f"the law of branch `{own}` must be a text `lhs == rhs`")
            return None
        return self.parse(scalar, names, f"the law of branch `{own}`", parser=parse_equation,
                          branches=branches, own_branch=own)

    def branch_law(self, name, branch_type, exprs, spec, names, inputs, configuration,
                   side=None):
        """The law of branch ``name``, or None with its error reported at the key it is in.

        ``side``: (name, residual) of one of the branches a type with ``sides`` stands
        for; its errors name the entry ``name`` as written.
        """
        own, residual = side or (name, residual_of(branch_type, name, exprs))
        loc = spec.get(BRANCH_TYPES[branch_type].main_key).loc
        try:
            law = branch_law(own, residual, names, inputs,
                             None if side else linear_residual_of(branch_type, name, exprs),
                             conditions_of(branch_type, exprs))
            check_configuration_use(branch_type, own, law, exprs, configuration)
        except LawError as exc:
            if exc.key is not None and spec.get(exc.key) is not None:
                loc = spec.get(exc.key).loc
            self.error(loc, f"branch `{name}`: {exc.message}")
            return None
        if isinstance(law, NonlinearLaw):  # its tangent at zero, where Newton's method starts
            linear = law.linear
            values = self.parameter_numbers
            for part in (linear.mu, *linear.phi.values(), *linear.gamma.values(),
                         *linear.lam.values()):
                if unreal_part(part, values) is not None:
                    self.error(loc, f"branch `{name}`: its tangent at x = f = 0 (where Newton's "
                               "method starts) is not real at the file's parameter values: "
                               + shown_value(part, part.xreplace(values), values)
                               + "; write the law so that it is real at zero stretch and force")
                    return None
        return law

    def values_usable(self, name, branch_type, exprs, spec) -> bool:
        """Every key's expression real at the file's parameter values, and the values its
        type asks for (a tendon's toe length positive) where they are numbers; the errors
        reported at the keys.  What depends on a symbol without a value is checked when
        it has one (:mod:`nonlinear`)."""
        values, usable = self.parameter_numbers, True
        for key, expr in exprs.items():
            found = unreal_part(expr, values)
            if found is not None:
                self.error(spec.get(key).loc, f"branch `{name}`: " + unreal_message(
                    found, values, "at the file's parameter values"))
                usable = False
        for key, expr, sign in conditions_of(branch_type, exprs) if usable else ():
            problem = condition_problem(branch_type, key, expr, sign, values)
            if problem:
                self.error(spec.get(key).loc, f"branch `{name}`: {problem}")
                usable = False
        return usable

    def endpoints(self, name, spec, nodes, hinge, directed):
        between, tail, head = spec.get("between"), spec.get("from"), spec.get("to")

        def node_name(value, what):
            return self.branch_node(name, value, what, nodes, hinge)

        if between is not None and (tail is not None or head is not None):
            self.error(between.loc, f"branch `{name}` has both `between` and `from`/`to`; give one")
            return None, None, None
        if between is not None:
            if directed:
                self.error(between.loc, f"branch `{name}` uses `between`, but a file with "
                           "`torque_branches` is a directed G*: give `from` and `to`")
            seq = self.sequence(between, f"`between` of branch `{name}`")
            if seq is None:
                return None, None, None
            if len(seq.items) != 2:
                self.error(seq.loc, f"`between` of branch `{name}` must name two nodes")
                return None, None, None
            pair = tuple(node_name(v, "a node") for v in seq.items)
            return None, None, pair
        if tail is None or head is None:
            missing = "`from`" if tail is None else "`to`"
            if tail is None and head is None:
                missing = "`between` (or `from` and `to`)"
            self.error(spec.loc, f"branch `{name}` is missing {missing}")
            return None, None, None
        tail_name, head_name = node_name(tail, "`from`"), node_name(head, "`to`")
        if tail_name is not None and tail_name == head_name and directed:
            self.error(tail.loc, f"branch `{name}` starts and ends at node `{tail_name}`")
        return tail_name, head_name, None

    def torque_branches(self, branches) -> tuple:
        value = self.tree.get("torque_branches")
        seq = self.sequence(value, "`torque_branches`")
        if seq is None:
            return ()
        result, complete = [], True
        for item in seq.items:
            name = self.identifier(item, "a torque branch")
            if name is None:
                complete = False
                continue
            if name in result:
                self.error(item.loc, f"torque branch `{name}` is listed twice")
                continue
            complete = complete and name in branches
            if name not in branches:
                if name not in self.declared_branches:  # else its own error was reported
                    self.error(item.loc, f"unknown torque branch `{name}`"
                               f"{did_you_mean(name, self.declared_branches)}")
                continue
            if not branches[name].law.is_independent_displacement:
                self.error(item.loc, f"torque branch `{name}` must be an independent displacement "
                           "generator (Theorem 2: x = P(θ))")
                continue
            result.append(name)
        self.torque_list_complete = complete
        if not result and not self.sink.has_errors:
            self.error(seq.loc, "`torque_branches` must name at least one branch")
        if not complete:  # what the list lacks would only be guessed at
            return tuple(result)
        configuration = {self.symbols[n] for n, (r, _) in self.declared.items()
                         if r == "configuration variable"}
        for branch in branches.values():
            if branch.name not in result and branch.law.is_independent_displacement and \
                    branch.law.mu.free_symbols & configuration:
                self.error(branch.loc, f"branch `{branch.name}` depends on the configuration but "
                           "is not in `torque_branches`: its power would be missing from τ")
        return tuple(result)

    def check_mechanical_nodes(self, nodes, branches, torque):
        """In G* every mechanical node meets a torque branch (section 3.2, augmentation)."""
        touched = {end for name in torque for end in (branches[name].tail, branches[name].head)}
        for node in nodes.values():
            if node.kind == "mechanical" and node.name not in touched:
                self.error(node.loc, f"mechanical node `{node.name}` meets no torque branch: in G* "
                           "each mechanical node is tied to the reference by an augmenting "
                           "displacement generator listed in `torque_branches`")
