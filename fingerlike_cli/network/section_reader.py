"""The model builder's shared reader: the diagnostics, typed accessors and expressions.

Every section of a network file is read through this base of the builder's mix-ins
(:mod:`names_section`, :mod:`nodes_section`, :mod:`branches_section`,
:mod:`geometry_section`, :mod:`mechanism_section`): one :class:`DiagnosticSink` that
collects the file's errors, the small located accessors (a mapping, a list, a text,
a name, the allowed keys), and the parsing of an expression against the names the
file declares, so that a broken declaration is reported once and not again as an
"unknown name" wherever it is used.
"""

from __future__ import annotations

from ..errors import Diagnostic, DiagnosticSink, closest, did_you_mean, printable
from ..core.expr import ExpressionError, is_identifier, parse_expression, source_of, symbol
from .loader import YMap, YScalar, YSeq


# Stands for a declared name whose own declaration failed: an expression using it is
# dropped without a second (false) "unknown name" error.
_UNUSABLE_NAME = "⊥unusable"


def typo_targets(mapping, allowed) -> set:
    """Allowed keys that an unknown key of ``mapping`` is a likely misspelling of."""
    return {closest(key.text, allowed) for key, _ in mapping.entries
            if key.text not in allowed} - {None}


class SectionReader:
    """The state the sections share, and how they read a YAML value (see :mod:`model`).

    Set as the build goes: ``symbols`` and ``declared`` (name -> (role, location)) at
    its start, filled by :mod:`names_section`; ``resolved`` by the definitions;
    ``hinge_aliases`` by the nodes; ``declared_branches`` once the branches are read.
    """

    def __init__(self, tree: YMap, path: str):
        self.tree, self.path, self.sink = tree, path, DiagnosticSink()
        # Follow-on errors are not reported: once a declaration is broken, a later
        # "unknown" or "undeclared" would only repeat it under a false description.
        self.names_incomplete = False  # configuration/inputs/parameters/definitions malformed
        self.nodes_incomplete = False  # `nodes` missing or malformed
        self.unusable: set = set()  # declared names whose own definition failed
        self.declared_nodes: set = set()  # every node key written, valid or not
        self.branch_ends: dict = {}  # branch -> (tail, head, between) as far as they are valid
        self.sides_of: dict = {}  # a pulley's name -> its sides, as branch_types gives them
        self.torque_list_complete = False

    # -- small typed accessors; each reports a located error and returns None --
    def error(self, loc, message, **kwargs):
        self.sink.error(loc, message, **kwargs)

    def warning(self, loc, message, code="invalid"):
        """Legal but likely a mistake: reported with the errors, and kept on the Network."""
        self.sink.extend([Diagnostic(loc, message, "warning", code)])

    @property
    def warnings(self) -> tuple:
        return tuple(d for d in self.sink.diagnostics if d.severity == "warning")

    def mapping(self, value, what) -> YMap | None:
        if isinstance(value, YMap):
            return value
        self.error(value.loc, f"{what} must be a mapping, not {value.describe()}")
        return None

    def sequence(self, value, what) -> YSeq | None:
        if isinstance(value, YSeq):
            return value
        self.error(value.loc, f"{what} must be a list, not {value.describe()}")
        return None

    def text(self, value, what) -> str | None:
        if isinstance(value, YScalar) and value.kind != "null":
            return printable(value.text)  # titles and labels are echoed to terminals
        self.error(value.loc, f"{what} must be a text, not {value.describe()}")
        return None

    def identifier(self, value, what) -> str | None:
        if not isinstance(value, YScalar) or value.kind == "null" or not is_identifier(value.text):
            shown = value.describe()
            self.error(value.loc, f"{what} must be a name (letters, digits, `_`), not {shown}")
            return None
        return value.text

    def check_keys(self, mapping: YMap, allowed, what, required=()):
        for key, _ in mapping.entries:
            if key.text not in allowed:
                self.error(key.loc, f"unknown key `{key.text}` in {what}"
                           f"{did_you_mean(key.text, allowed)}")
        misspelt = typo_targets(mapping, allowed)  # reported above with "did you mean"
        missing = [f"`{key}`" for key in required if mapping.get(key) is None and key not in misspelt]
        if missing:
            keys = "key " + missing[0] if len(missing) == 1 else "keys " + ", ".join(missing)
            self.error(mapping.loc, f"{what} is missing the required {keys}")

    def names_for(self, *, inputs: bool) -> dict:
        """The SymPy objects an expression may use; inputs only in branch laws.

        Asked for each expression (every route, every branch): made again only when a
        name was declared, resolved or found unusable since (each is only ever added).
        Callers that add to it take a copy.
        """
        key = (inputs, len(self.declared), len(getattr(self, "resolved", {})), len(self.unusable))
        cached = getattr(self, "_names_for", {}).get(inputs)
        if cached is not None and cached[0] == key:
            return cached[1]
        allowed = {}
        for name, (role, _) in self.declared.items():
            if role == "input" and not inputs:
                continue
            if role == "definition":
                continue
            allowed[name] = self.symbols[name]
        allowed.update(getattr(self, "resolved", {}))
        allowed.update({name: symbol(_UNUSABLE_NAME) for name in self.unusable})
        if not hasattr(self, "_names_for"):
            self._names_for = {}
        self._names_for[inputs] = (key, allowed)
        return allowed

    def forbidden_inputs(self) -> dict:
        # asked for each expression: made again only when a name was declared since
        # (names are only ever added, each with its role for good)
        cached = getattr(self, "_forbidden_inputs", None)
        if cached is None or cached[0] != len(self.declared):
            self._forbidden_inputs = (len(self.declared), {
                n: f"the input `{n}` may only appear in branch laws"
                for n, (role, _) in self.declared.items() if role == "input"})
        return self._forbidden_inputs[1]

    def parse(self, scalar, names, what, *, parser=parse_expression, **kwargs):
        """Parse one expression-valued YAML scalar (a number or a text); None if it fails.

        An expression that uses a name whose own declaration failed is dropped
        silently: that failure was reported already.
        """
        if not isinstance(scalar, YScalar) or scalar.kind == "null":
            self.error(scalar.loc, f"{what} must be an expression, not {scalar.describe()}")
            return None
        if scalar.kind == "bool":
            self.error(scalar.loc, f"{what} must be an expression, not the boolean `{scalar.text}`")
            return None
        if scalar.kind == "timestamp":  # YAML's implicit typing: 2001-12-14 is a date
            self.error(scalar.loc, f"{what} must be an expression, but YAML reads "
                       f"`{scalar.text}` as a date, not a number")
            return None
        try:
            expr = parser(source_of(scalar), names, what=what, **kwargs)
        except ExpressionError as exc:
            self.report_expression_error(exc)
            return None
        return None if symbol(_UNUSABLE_NAME) in expr.free_symbols else expr

    def report_expression_error(self, exc: ExpressionError):
        for d in exc.diagnostics:
            if not (d.code == "unknown-name" and self.names_incomplete):
                self.sink.extend([d])

    def optional_field_text(self, spec: YMap, key: str):
        value = spec.get(key)
        return None if value is None else self.text(value, f"`{key}`")

    def optional_mapping(self, spec: YMap, key: str, what: str):
        """``spec[key]`` as a mapping; None when it is absent or (an error) not a mapping."""
        value = spec.get(key)
        return None if value is None else self.mapping(value, what)

    def flag(self, value, what) -> bool:
        if value is None:
            return False
        if isinstance(value, YScalar) and value.kind == "bool":
            return value.text.lower() in ("true", "yes", "on", "y")
        self.error(value.loc, f"{what} must be true or false, not {value.describe()}")
        return False
