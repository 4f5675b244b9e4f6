"""Errors and diagnostics: the one exception hierarchy of fingerlike.

Everything a user can get wrong is reported as a :class:`Diagnostic` with a
:class:`SourceLocation` (``path:line:col``, both 1-based).  Stages collect
their diagnostics in a :class:`DiagnosticSink` so that one run reports every
problem it can find, then raise a single :class:`NetworkError`.

Every error raised on purpose is a :class:`FingerlikeError` and carries its exit
code: 1 for what is wrong with a file (the default), 2 for a :class:`UsageError`
(a value given on the command line or to an ``api`` function), 4 for a
:class:`PartialOutputError` (some files written, a tool missing).  The CLI maps
them in one place; anything else is a bug, exit code 3.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True, order=True)
class SourceLocation:
    """A place in a network file: 1-based line and column."""

    path: str
    line: int = 0
    col: int = 0

    def shifted(self, columns: int) -> "SourceLocation":
        """The location ``columns`` characters further along the same line."""
        return SourceLocation(self.path, self.line, self.col + columns)

    def __str__(self) -> str:
        if self.line <= 0:
            return self.path
        return f"{self.path}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Diagnostic:
    """One problem found in a network: where, how bad, what."""

    location: SourceLocation | None
    message: str
    severity: str = "error"  # "error" or "warning"
    code: str = "invalid"  # a short machine-readable kind, e.g. "ill-posed"
    notes: tuple[str, ...] = field(default=())

    def format(self) -> str:
        where = f"{self.location}: " if self.location is not None else ""
        text = f"{where}{self.severity}: {self.message}"
        for note in self.notes:
            text += f"\n    note: {note}"
        return printable(text)  # messages quote the file, which may hold escapes

    def to_json(self) -> dict:
        loc = self.location
        return {
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
            "file": loc.path if loc else None,
            "line": loc.line if loc else None,
            "col": loc.col if loc else None,
            "notes": list(self.notes),
        }


_HIDDEN = {c: None for c in [*range(0x00, 0x09), *range(0x0b, 0x20), *range(0x7f, 0xa0),
                            *range(0x202a, 0x202f), *range(0x2066, 0x206a)]}


def printable(text: str) -> str:
    """``text`` without control characters (terminal escapes, bidi overrides), which a
    file could use to rewrite what a terminal shows; line breaks and tabs are kept."""
    return text.translate(_HIDDEN)


class FingerlikeError(Exception):
    """Base of every error fingerlike raises on purpose (exit code 1)."""

    exit_code = 1

    def __init__(self, diagnostics: list[Diagnostic] | Diagnostic | str):
        if isinstance(diagnostics, str):
            diagnostics = [Diagnostic(None, diagnostics)]
        elif isinstance(diagnostics, Diagnostic):
            diagnostics = [diagnostics]
        self.diagnostics = list(diagnostics)
        super().__init__("\n".join(d.format() for d in self.diagnostics))


class NetworkError(FingerlikeError):
    """The network file is invalid: syntax, schema, names, expressions, laws."""


class UsageError(FingerlikeError, ValueError):
    """A value given by the caller is unusable (``--at x=``, a range with low > high): exit 2.

    ``option`` names the command-line option it came in, for the CLI's message; ``str()``
    is the bare message, as for any ValueError.
    """

    exit_code = 2

    def __init__(self, message: str, option: str | None = None):
        super().__init__(message)
        self.message, self.option = message, option

    def __str__(self) -> str:
        return self.message


class PartialOutputError(FingerlikeError):
    """Some of the output was written (``written``), the rest could not be: exit 4."""

    exit_code = 4

    def __init__(self, message: str, written=()):
        super().__init__(message)
        self.message, self.written = message, list(written)


class IllPosedError(FingerlikeError):
    """The tableau of the network is singular: no unique solution (section 3.2)."""


class EvaluationError(FingerlikeError):
    """A numeric evaluation is impossible: a symbol has no value, a value is not finite."""


MAX_REPORTED = 50  # diagnostics of one stage shown in full


class DiagnosticSink:
    """Collects diagnostics of one stage, then raises them all at once."""

    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []

    def error(self, location: SourceLocation | None, message: str, *, code: str = "invalid",
              notes: tuple[str, ...] = ()) -> None:
        self.diagnostics.append(Diagnostic(location, message, "error", code, notes))

    def extend(self, diagnostics: list[Diagnostic]) -> None:
        self.diagnostics.extend(diagnostics)

    @property
    def has_errors(self) -> bool:
        return any(d.severity == "error" for d in self.diagnostics)

    def raise_if_errors(self, error_type: type[FingerlikeError] = NetworkError) -> None:
        if self.has_errors:
            ordered = sorted(self.diagnostics, key=_diagnostic_order)
            if len(ordered) > MAX_REPORTED:  # a file of 10⁵ bad cells: the first ones say it
                rest = len(ordered) - MAX_REPORTED
                last = ordered[MAX_REPORTED - 1].location
                ordered = ordered[:MAX_REPORTED] + [Diagnostic(
                    SourceLocation(last.path) if last else None,
                    f"and {rest} more problem{'s' if rest != 1 else ''} not shown (the first "
                    f"{MAX_REPORTED} are above)", code="more")]
            raise error_type(ordered)


def _diagnostic_order(d: Diagnostic):
    loc = d.location
    return (loc.path, loc.line, loc.col) if loc else ("", 0, 0)


def closest(name: str, candidates) -> str | None:
    """The candidate ``name`` most likely misspells, or None when none is close."""
    import difflib

    close = difflib.get_close_matches(name, sorted(candidates), n=1, cutoff=0.6)
    return close[0] if close else None


def did_you_mean(name: str, candidates) -> str:
    """`` (did you mean `x`?)`` for the closest candidate, or an empty string."""
    match = closest(name, candidates)
    return f" (did you mean `{match}`?)" if match else ""
