"""The Jinja side of ``fingerlike export``: the environment, the text filters, rendering.

This module owns how templates are found and rendered, and :class:`ExportError`,
the error of every export step (it lives here, at the bottom of the export
modules, so that :mod:`codegen` and :mod:`export` can both raise it).

* **Environment** (:func:`environment`): a Jinja2 environment over the bundled
  ``templates/`` folder (shipped in the wheel); ``template_dir`` overrides any
  template by name, and the bundled ones stay reachable as ``bundled/NAME``.
  ``StrictUndefined``: a variable a template uses but the exporter does not
  provide is an :class:`ExportError` naming the template, its line and the
  variable.  Templates, the user's too, run in Jinja's immutable sandbox.
* **Filters**: text made safe for a C comment, a Python docstring, LaTeX's
  text mode (:func:`c_comment`, :func:`python_docstring`, :func:`latex_text`,
  :func:`latex_unit`, ...).
* **Rendering** (:func:`render_template`): every failure of a template is a
  located :class:`ExportError`; a bundled template that fails is a bug.
"""

from __future__ import annotations

import re
from pathlib import Path

from ..errors import Diagnostic, FingerlikeError, SourceLocation

BUNDLED_PREFIX = "bundled"  # `{% extends "bundled/c_source.c.j2" %}` in a user template


class ExportError(FingerlikeError):
    """An export failed: a template is broken, an expression cannot be printed, a file
    cannot be written.  Nothing partial is left behind."""


# -- text filters ------------------------------------------------------------------------

def c_comment(text) -> str:
    """Text that is safe inside a C block comment, on one line."""
    text = " ".join(str(text).split())
    return text.replace("*/", "* /").replace("/*", "/ *").replace("??", "? ?")


def python_docstring(text) -> str:
    """Text that is safe inside a triple-quoted Python docstring, on one line."""
    text = " ".join(str(text).split()).replace("\\", "\\\\").replace('"', '\\"')
    return text


def python_literal(value) -> str:
    """A Python literal for a string, number, None or a tuple/list of them."""
    return repr(value)


_LATEX_SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&",
                  "#": r"\#", "^": r"\textasciicircum{}", "_": r"\_", "%": r"\%",
                  "~": r"\textasciitilde{}", "<": r"\textless{}", ">": r"\textgreater{}",
                  "|": r"\textbar{}"}
_LATEX_UNICODE = {"–": "--", "—": "---", "‘": "`", "’": "'", "“": "``", "”": "''",
                  "…": r"\ldots{}", "·": r"\ensuremath{\cdot}", "⋅": r"\ensuremath{\cdot}",
                  "×": r"\ensuremath{\times}", "°": r"\ensuremath{^\circ}",
                  "′": r"\ensuremath{'}", "≥": r"\ensuremath{\geq}", "≤": r"\ensuremath{\leq}",
                  "→": r"\ensuremath{\to}", "←": r"\ensuremath{\leftarrow}",
                  "≠": r"\ensuremath{\neq}", "±": r"\ensuremath{\pm}", "−": "-",
                  "\u00a0": "~", "é": r"\'e", "è": r"\`e", "ä": r"\"a", "ö": r"\"o",
                  "ü": r"\"u", "ß": r"\ss{}"}


def latex_comment(text) -> str:
    """Text for a LaTeX ``%`` comment: one line."""
    return " ".join(str(text).split())


def latex_text(text) -> str:
    """Text for LaTeX's text mode: specials escaped, Greek letters and common symbols
    as commands, any other non-ASCII character as ``?`` (pdflatex cannot typeset it)."""
    from ..core.printing import GREEK

    greek = {letter: rf"\ensuremath{{\{name}}}" for name, letter in GREEK.items()}
    out = []
    for ch in " ".join(str(text).split()):
        if ch in _LATEX_SPECIAL:
            out.append(_LATEX_SPECIAL[ch])
        elif ch.isascii():
            out.append(ch)
        elif ch in greek:
            out.append(greek[ch])
        elif ch in _LATEX_UNICODE:
            out.append(_LATEX_UNICODE[ch])
        elif "\u2080" <= ch <= "\u2089":
            out.append(rf"\ensuremath{{_{ord(ch) - 0x2080}}}")
        else:
            out.append("?")
    return "".join(out)


_UNIT_POWER = re.compile(r"(?:\^|\*\*)\{?(-?\d+(?:\.\d+)?)\}?")


def latex_unit(text) -> str:
    """A unit as written in a file (``m/rad^2``, ``N*m``, ``kg m**2``) for LaTeX's text mode:
    powers as superscripts, ``*`` as a centred dot, everything else as :func:`latex_text`."""
    out, start = [], 0
    text = str(text)
    for match in _UNIT_POWER.finditer(text):
        out.append(latex_text(text[start:match.start()].replace("*", "·")))
        power = match.group(1).replace("-", r"\ensuremath{-}")
        out.append(rf"\textsuperscript{{{power}}}")
        start = match.end()
    out.append(latex_text(text[start:].replace("*", "·")))
    return "".join(out)


# -- the environment and rendering --------------------------------------------------------

def environment(template_dir=None, records=()):
    """The Jinja2 environment: ``template_dir`` (if given) first, then the bundled
    templates; the bundled ones are also ``bundled/NAME``.  ``records``: frozen
    dataclasses of plain data (text, numbers, tuples of them) whose fields the sandbox
    lets through at once (:func:`_sandbox`)."""
    import jinja2

    from ..core.resources import bundled_directory

    bundled = jinja2.FileSystemLoader(str(bundled_directory("templates")))
    loaders = [jinja2.FileSystemLoader(str(template_dir))] if template_dir is not None else []
    loaders += [bundled, jinja2.PrefixLoader({BUNDLED_PREFIX: bundled}, delimiter="/")]
    # the sandbox: a template (the user's too) reads the context, it cannot reach Python's
    # internals (`cycler.__init__.__globals__.os`) nor change what it is given
    env = _sandbox(records)(loader=jinja2.ChoiceLoader(loaders),
                            undefined=jinja2.StrictUndefined, autoescape=False,
                            keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)
    env.filters.update(c_comment=c_comment, python_docstring=python_docstring,
                       python_literal=python_literal, latex_text=latex_text,
                       latex_unit=latex_unit, latex_comment=latex_comment)
    return env


def _sandbox(records=()):
    """Jinja's immutable sandbox, with the fields of ``records`` let through at once (the
    exporter's own: codegen's Function and Assignment, frozen dataclasses of text and
    tuples, which the sandbox's general check, is it internal, does it change a known
    mutable type, passes anyway).  Rendering a large network's code reads them millions
    of times; every other attribute is checked as before."""
    from dataclasses import fields

    from jinja2.sandbox import ImmutableSandboxedEnvironment

    plain = {record: frozenset(f.name for f in fields(record)) for record in records}

    class Sandbox(ImmutableSandboxedEnvironment):
        def is_safe_attribute(self, obj, attr, value):
            if attr in plain.get(type(obj), ()):
                return True
            return super().is_safe_attribute(obj, attr, value)

    return Sandbox


def _template_line(exc) -> tuple:
    """(file, line) of the innermost template frame of a rendering error."""
    import os

    where = (None, 0)
    tb = exc.__traceback__
    while tb is not None:
        filename = tb.tb_frame.f_code.co_filename
        if not filename.endswith(".py") and os.path.isfile(filename):
            where = (filename, tb.tb_lineno)
        tb = tb.tb_next
    return where


def _is_bundled(filename: str) -> bool:
    from ..core.resources import bundled_directory

    return Path(filename).resolve().is_relative_to(bundled_directory("templates").resolve())


def render_template(env, name: str, context: dict) -> str:
    """Render one template; every failure is an :class:`ExportError` naming it."""
    import jinja2

    try:
        template = env.get_template(name)
    except jinja2.TemplateSyntaxError as exc:
        raise ExportError(Diagnostic(SourceLocation(exc.filename or name, exc.lineno or 0, 1),
                                     f"template `{name}`: {exc.message}", code="template"))
    except jinja2.TemplateError as exc:
        raise ExportError(f"template `{name}`: {exc}")
    try:
        return template.render(context)
    except jinja2.UndefinedError as exc:
        filename, line = _template_line(exc)
        undefined = re.fullmatch(r"'(.+)' is undefined", str(exc))
        what = (f"the variable `{undefined.group(1)}` is not defined" if undefined
                else str(exc))
        known = ", ".join(sorted(context))
        raise ExportError(Diagnostic(
            SourceLocation(filename or template.filename or name, line, 1 if line else 0),
            f"template `{name}`: {what}", code="template",
            notes=(f"the variables of `{name}` are: {known}",)))
    except jinja2.TemplateError as exc:
        filename, line = _template_line(exc)
        raise ExportError(Diagnostic(
            SourceLocation(filename or template.filename or name, line, 1 if line else 0),
            f"template `{name}`: {exc}", code="template"))
    except RecursionError:
        raise ExportError(Diagnostic(SourceLocation(template.filename or name), f"template "
                                     f"`{name}` recurses without end (a template that includes, "
                                     "extends or calls itself)", code="template")) from None
    except (ArithmeticError, AttributeError, LookupError, TypeError, ValueError) as exc:
        filename, line = _template_line(exc)
        if filename is None or _is_bundled(filename):
            raise  # a bundled template that fails is a bug (exit code 3), not a user error
        raise ExportError(Diagnostic(
            SourceLocation(filename or template.filename or name, line, 1 if line else 0),
            f"template `{name}` failed: {type(exc).__name__}: {exc}", code="template"))
