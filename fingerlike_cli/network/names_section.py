"""The declared names of a network file: configuration, inputs, parameters, definitions.

A mix-in of the model builder (see :mod:`model`).  It declares each name once (a
reserved or twice-declared name is an error), reads the parameters' values, units
and ``latex:`` (LaTeX for a symbol's name only), and resolves ``definitions`` in
dependency order: a cycle is an error naming it, and a definition that fails
makes the names using it unusable without a second error.
"""

from __future__ import annotations

import re

from ..errors import SourceLocation
from ..core.expr import RESERVED_NAMES, ExpressionError, parse_number, size_problem, source_of, symbol
from .loader import YMap, YScalar
from .network_data import Parameter
from ..core.printing import article
from .section_reader import SectionReader

PARAMETER_KEYS = ("value", "unit", "latex", "description")

_LATEX_COMMANDS = frozenset((
    # Greek letters and their variants
    "alpha beta gamma delta epsilon varepsilon zeta eta theta vartheta iota kappa lambda mu "
    "nu xi pi varpi rho varrho sigma varsigma tau upsilon phi varphi chi psi omega Gamma "
    "Delta Theta Lambda Xi Pi Sigma Upsilon Phi Psi Omega ell partial nabla infty "
    # accents and fonts
    "hat bar tilde dot ddot vec check breve acute grave overline underline widehat "
    "widetilde prime mathrm mathit mathbf mathsf mathtt mathcal mathfrak boldsymbol bm "
    "text textrm operatorname").split())
_LATEX_TOKEN = re.compile(r"\\([A-Za-z]+)|\\([,;:! {}])|([A-Za-z0-9_^{}'\s,.+\-()\[\]|/*<>=])|(.)")


def latex_symbol_problem(text: str) -> str | None:
    """Why ``text`` is not LaTeX for a symbol's name (``R'_{2}``, ``\\hat{\\phi}_1``), or None.

    Only the characters and commands a name needs, with balanced braces: anything else
    (``\\input``, ``\\write18``, ``\\def``, ``$``, ``%``, ``#``) could read files, run
    a shell or break the document it is pasted into.
    """
    depth = 0
    for match in _LATEX_TOKEN.finditer(text):
        command, escaped, plain, other = match.groups()
        if command is not None and command not in _LATEX_COMMANDS:
            return f"uses `\\{command}`"
        if other is not None:
            return f"uses `{other}`"
        if plain == "{":
            depth += 1
        elif plain == "}":
            depth -= 1
            if depth < 0:
                return "closes a brace `}` it did not open"
    return "leaves a brace `{` open" if depth else None



class NamesSection(SectionReader):
    """The `configuration`, `inputs`, `parameters` and `definitions` of the model builder."""

    def name_list(self, key: str, what: str) -> list[tuple[str, SourceLocation]]:
        value = self.tree.get(key)
        if value is None:
            self.names_incomplete = True
            return []
        seq = self.sequence(value, f"`{key}`")
        if seq is None:
            self.names_incomplete = True
            return []
        names = []
        for item in seq.items:
            name = self.identifier(item, f"each entry of `{key}`")
            if name is not None:
                names.append((name, item.loc))
        return names


    def declare(self, names, role) -> list[str]:
        kept = []
        for name, loc in names:
            if name in RESERVED_NAMES:
                self.error(loc, f"`{name}` is reserved and cannot name {article(role)}")
                continue
            if name in self.declared:
                other_role, other_loc = self.declared[name]
                self.error(loc, f"`{name}` is already declared as {article(other_role)} "
                           f"(line {other_loc.line})")
                continue
            self.declared[name] = (role, loc)
            self.symbols[name] = symbol(name)
            kept.append(name)
        return kept

    def parameters(self) -> list[Parameter]:
        value = self.tree.get("parameters")
        if value is None:
            return []
        mapping = self.mapping(value, "`parameters`")
        if mapping is None:
            self.names_incomplete = True
            return []
        names = [(k.text, k.loc) for k, _ in mapping.entries if self.identifier(k, "a parameter")]
        declared = set(self.declare(names, "parameter"))
        result = []
        for key, spec in mapping.entries:
            if key.text not in declared:
                continue
            number, unit, latex, description = None, None, None, None
            if isinstance(spec, YMap):
                self.check_keys(spec, PARAMETER_KEYS, f"parameter `{key.text}`")
                given = spec.get("value")
                if given is not None and not isinstance(given, YScalar):
                    self.error(given.loc, f"the value of `{key.text}` must be a number, not "
                               f"{given.describe()}")
                elif given is not None and given.kind != "null":
                    number = self.parameter_value(given, key.text)
                unit = self.optional_field_text(spec, "unit")
                latex = self.symbol_latex(spec, key.text)
                description = self.optional_field_text(spec, "description")
            elif isinstance(spec, YScalar):
                if spec.kind != "null":
                    number = self.parameter_value(spec, key.text)
            else:
                self.error(spec.loc, f"parameter `{key.text}` must be a number or a mapping "
                           "with `value`, `unit`, `latex`, `description`")
            result.append(Parameter(key.text, number, unit, latex, description, key.loc))
        return result

    def symbol_latex(self, spec: YMap, name: str):
        """A parameter's `latex:`, LaTeX for a symbol's name only: it reaches the exported
        document as it is, so a file, shell or definition primitive is refused."""
        text = self.optional_field_text(spec, "latex")
        if text is None:
            return None
        problem = latex_symbol_problem(text)
        if problem:
            self.error(spec.get("latex").loc, f"the `latex:` of `{name}` {problem}; it may use "
                       "letters, digits, _ ^ { } ' and commands for Greek letters, accents and "
                       "fonts (\\alpha, \\hat, \\mathrm, ...)")
            return None
        return text

    def parameter_value(self, scalar, name):
        """A parameter's value: an exact number, possibly written as `pi/180` or `1e3`."""
        if isinstance(scalar, YScalar) and scalar.kind in ("int", "float"):
            try:
                return self.finite_value(parse_number(scalar.text, source_of(scalar)), scalar, name)
            except ExpressionError:
                pass
        everything = {n: f"the value of `{name}` must be a number (it may use `pi`, `E` and "
                         f"functions), but `{n}` is {article(role)}"
                      for n, (role, _) in self.declared.items()}
        value = self.parse(scalar, {}, f"the value of `{name}`", forbidden=everything)
        return self.finite_value(value, scalar, name)

    def finite_value(self, value, scalar, name):
        """A value is used as a double (exports, --at, numeric analyses): it must be one.

        ``1e400`` and ``exp(1000)`` are exact numbers, but as doubles they are infinite.
        """
        import math

        if value is None:
            return None
        try:
            number = float(value)
        except (OverflowError, ValueError, TypeError, MemoryError, RecursionError):
            number = math.inf
        if not math.isfinite(number):
            self.error(scalar.loc, f"the value of `{name}` is too large: `{scalar.text}` is not a "
                       "finite double (at most about 1.8e308 in magnitude)")
            return None
        return value

    def definitions(self) -> dict:
        self.resolved = {}
        value = self.tree.get("definitions")
        if value is None:
            return {}
        mapping = self.mapping(value, "`definitions`")
        if mapping is None:
            self.names_incomplete = True
            return {}
        names = [(k.text, k.loc) for k, _ in mapping.entries
                 if self.identifier(k, "a definition")]
        declared = set(self.declare(names, "definition"))
        placeholders = {n: symbol(n) for n in declared}
        allowed = dict(self.names_for(inputs=False))
        allowed.update(placeholders)
        parsed, where = {}, {}
        for key, spec in mapping.entries:
            if key.text in declared:
                expr = self.parse(spec, allowed, f"the definition of `{key.text}`",
                                  forbidden=self.forbidden_inputs())
                if expr is not None:
                    parsed[key.text], where[key.text] = expr, key.loc
                else:
                    self.unusable.add(key.text)
        order = self.definition_order(parsed, placeholders, where)
        self.unusable |= set(parsed) - set(order)
        for name in order:
            uses = self.uses(parsed[name], placeholders)
            if any(d in self.unusable for d in uses):  # an error was reported at that one
                self.unusable.add(name)
                continue
            resolved = parsed[name].xreplace({placeholders[d]: self.resolved[d] for d in uses})
            problem = size_problem(resolved, f"the definition of `{name}`")
            if problem:  # D2: D1*D1 + theta, D3: D2*D2 + theta, ...: each doubles the last
                self.error(where[name], problem)
                self.unusable.add(name)
                continue
            self.resolved[name] = resolved
        return dict(self.resolved)

    @staticmethod
    def uses(expr, placeholders) -> list[str]:
        """The definitions ``expr`` uses (its own symbols looked up, not every definition)."""
        return sorted(s.name for s in expr.free_symbols if placeholders.get(s.name) == s)

    def definition_order(self, parsed, placeholders, where) -> list[str]:
        """Topological order of the usable definitions; each cycle is an error naming it.

        A definition on a cycle, or using one, or using a definition that failed to
        parse, is left out of the order (and so becomes unusable, silently).
        """
        order, state = [], {}

        def visit(name, trail) -> bool:
            if state.get(name) in ("done", "bad"):
                return state[name] == "done"
            if state.get(name) == "active":
                cycle = trail[trail.index(name):] + [name]
                self.error(where[cycle[0]], "circular definition: " + " -> ".join(cycle))
                for member in cycle:
                    state[member] = "bad"
                return False
            state[name] = "active"
            good = True
            for dep in self.uses(parsed[name], placeholders):
                if dep not in parsed or not visit(dep, trail + [name]):
                    good = False
            if state[name] == "active":
                state[name] = "done" if good else "bad"
            if state[name] == "done":
                order.append(name)
            return state[name] == "done"

        for name in parsed:
            visit(name, [])
        return order
