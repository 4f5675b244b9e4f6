"""The text of an MJCF model: the files it is made of, and where each element is.

MuJoCo reports no source lines for what it compiles, and opens whatever file a
model names, however long that blocks.  :func:`read_model` reads the model file
and, in place, every file its ``<include file=...>`` elements name, as MuJoCo
splices them (a relative path is looked up in the model file's folder, then in the
including file's), through :func:`files.read_bounded`: regular files only (a FIFO
or a device is refused, never waited on), MAX_MODEL_BYTES in all, includes at most
MAX_INCLUDE_DEPTH deep, at most MAX_ELEMENTS elements (the ``count`` of a
``<replicate>`` or a composite multiplying what it holds), of which MAX_REPEATED
made by repeating (MuJoCo's time for them grows as their square).  Any other file a
``file*`` attribute names (meshes, textures, skins) must not be a FIFO or a device
either, wherever MuJoCo may look for it.

The text (UTF-8) is scanned as leniently as MuJoCo's own reader takes it (MyoSuite's
files have `--` in comments and attributes with no space between them, which XML
parsers refuse), into :class:`Element` records that know their place; a DTD is
skipped, no entity is ever expanded (XML's five and numeric references only).  The
numbers MuJoCo will read from the attributes that place, orient, size and weigh
bodies, joints, sites and geoms, from tendon coefficients and from equality
constraints are checked there: finite, and a length within MAX_LENGTH (the bound a
network file's points have): a site at 1e200 m overflows a tendon's length, one
at 1e300 m would hang the solver downstream.  Every problem is a located
:class:`~fingerlike_cli.errors.NetworkError`, all of them at once.

:class:`ModelSource` finds an element by kind and name, or by its order among the
children of a section (tendons, equality constraints), and where an attribute's
value is, for the messages of :mod:`mujoco_model` and :mod:`mujoco_import`.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field

from ..errors import Diagnostic, DiagnosticSink, NetworkError, SourceLocation

MAX_MODEL_BYTES = 10_000_000  # the model file and the files it includes, together
MAX_INCLUDE_DEPTH = 32  # a file that includes itself is caught here
# MyoLeg has 1052 elements; MuJoCo's time can grow as their square (50 000 sites in a second
# <worldbody> take it 7 s, 100 000 26 s)
MAX_ELEMENTS = 50_000
MAX_REPEATED = 1_000  # made by <replicate> or a composite: 1000 take MuJoCo 0.6 s, 5000 15 s

# Attributes whose numbers MuJoCo reads, by the elements that have them (also as the
# defaults of a <default> class): lengths (m) are finite and within MAX_LENGTH, the
# rest finite.  A fixed tendon's <joint coef> is m/rad (or 1 for a slide): a length too.
_LENGTHS = {
    "pos": {"body", "joint", "geom", "site", "inertial", "frame"},
    "fromto": {"geom", "site"},
    "size": {"geom", "site"},
    "coef": {"joint"},
    "anchor": {"connect", "weld"},
    "offset": {"replicate"},
}
_ORIENTED = {"body", "geom", "site", "inertial", "frame", "replicate"}
_FINITE = {
    "quat": _ORIENTED, "axisangle": _ORIENTED, "euler": _ORIENTED, "xyaxes": _ORIENTED,
    "zaxis": _ORIENTED, "axis": {"joint", "replicate"}, "range": {"joint", "fixed", "spatial"},
    "ref": {"joint"}, "springref": {"joint"}, "mass": {"inertial", "geom"},
    "diaginertia": {"inertial"}, "fullinertia": {"inertial"}, "density": {"geom"},
    "polycoef": {"joint", "tendon"}, "divisor": {"pulley"}, "relpose": {"weld"},
    "gravity": {"option"},
}
_COUNTED = {"replicate", "composite", "flexcomp"}  # their `count` repeats what they make


def max_length() -> float:
    """The largest length (m) a model may give: a network file's bound on its mechanism's
    lengths and points (:data:`via_points.MAX_COORDINATE`)."""
    from ..geometry.via_points import MAX_COORDINATE

    return MAX_COORDINATE


@dataclass(eq=False, slots=True)
class Element:
    """One element of the model as MuJoCo sees it (includes spliced in)."""

    tag: str
    attrs: dict
    loc: SourceLocation  # where its start tag's `<` is
    parent: Element | None
    section: str  # the top-level section it is in ("worldbody", "tendon", ...; "" the root)
    file: int  # which of ModelSource.files
    offset: int  # character offset of its `<` in that file's text
    in_default: bool = False
    repeats: int = 1  # how many times MuJoCo makes it (<replicate> and composites)

    @property
    def name(self) -> str | None:
        return self.attrs.get("name")


@dataclass(eq=False)
class ModelSource:
    """The model's files (path, text) and elements, in the order MuJoCo reads them."""

    path: str
    files: list = field(default_factory=list)
    elements: list = field(default_factory=list)
    _named: dict = field(default_factory=dict)

    @property
    def root(self) -> Element:
        return self.elements[0]

    def named(self, tags, name: str, section: str = "worldbody") -> Element | None:
        """The element of one of ``tags`` called ``name`` in ``section`` (not a default)."""
        for tag in (tags,) if isinstance(tags, str) else tags:
            found = self._named.get((section, tag, name))
            if found is not None:
                return found
        return None

    def children(self, section: str) -> list:
        """The elements directly in every top-level ``<section>``, in order (a
        ``<tendon>``'s tendons, an ``<equality>``'s constraints)."""
        return [e for e in self.elements if e.parent is not None and e.parent.tag == section
                and e.parent.parent is self.root and e.tag != "include"]

    def on_line(self, tag: str, line: int) -> Element | None:
        """The element ``<tag>`` that starts on ``line`` of the model file itself."""
        return next((e for e in self.elements if e.file == 0 and e.tag == tag
                     and e.loc.line == line), None)

    def attribute(self, element: Element, name: str) -> SourceLocation:
        """Where the value of ``element``'s attribute ``name`` starts (the element when it
        has none)."""
        text = self.files[element.file][1]
        pos = element.offset + 1 + len(element.tag)
        while True:  # the attributes as _scan reads them, to the one called ``name``
            pos = _SPACE.match(text, pos).end()
            key = _NAME.match(text, pos)
            value = _VALUE.match(text, key.end()) if key else None
            if value is None:
                return element.loc
            if key.group() == name:
                at = value.start(1) if value.group(1) is not None else value.start(2)
                before = text.count("\n", element.offset, at)
                if not before:
                    return element.loc.shifted(at - element.offset)
                return SourceLocation(element.loc.path, element.loc.line + before,
                                      at - text.rfind("\n", element.offset, at))
            pos = value.end()


def read_model(path) -> ModelSource:
    """The model at ``path`` and the files it includes, read, parsed and checked (see the
    module docstring); a located :class:`NetworkError` for every problem."""
    source = ModelSource(str(path))
    sink = DiagnosticSink()
    _Reader(source, sink).read_main()
    sink.raise_if_errors()
    source._named = {}
    for e in source.elements:
        if e.name is not None and not e.in_default:
            source._named.setdefault((e.section, e.tag, e.name), e)
    return source


class _Refused(Exception):
    """Stops the reading at a problem that leaves nothing more to read."""


class _Reader:
    def __init__(self, source: ModelSource, sink: DiagnosticSink):
        self.source, self.sink = source, sink
        self.folder = os.path.dirname(os.path.abspath(source.path))
        self.budget = MAX_MODEL_BYTES
        self.weight = 0  # elements, with the repeats of <replicate> and composites
        self.repeated = 0  # of those, the ones made by repeating
        self.compilers = []  # (meshdir, texturedir, assetdir) of each <compiler>
        self.named_files = []  # (element, attribute) of every file* attribute

    def read_main(self) -> None:
        path = self.source.path
        try:
            data = self._read(path, SourceLocation(path), "the model file")
            self._parse(path, data, [], depth=0)
            self._check_named_files()
        except _Refused:
            pass

    def _read(self, path: str, where: SourceLocation, what: str) -> bytes:
        from ..core.files import read_bounded

        try:
            data = read_bounded(path, self.budget)
        except OSError as exc:
            self._refuse(where, f"cannot read {what}: {exc.strerror or exc}", "unreadable")
        if len(data) > self.budget:
            self._refuse(where, f"the model and the files it includes are larger than "
                         f"{MAX_MODEL_BYTES // 1_000_000} MB together, the limit", "too-large")
        self.budget -= len(data)
        return data

    def _refuse(self, where, message, code="invalid"):
        self.sink.error(where, message, code=code)
        raise _Refused

    def _parse(self, path: str, data: bytes, ancestors: list, depth: int) -> None:
        """Scan one file; ``ancestors`` are the merged document's open elements, to which
        an included file's root gives way (its children take the place of the include)."""
        source = self.source
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            line = data.count(b"\n", 0, exc.start) + 1
            col = len(data[data.rfind(b"\n", 0, exc.start) + 1:exc.start].decode("utf-8", "replace"))
            self._refuse(SourceLocation(path, line, col + 1), "the file is not valid UTF-8 (byte "
                         f"0x{data[exc.start]:02x})", "not-utf8")
        number = len(source.files)
        source.files.append((path, text))
        try:
            self._elements(path, text, number, ancestors, depth)
        except NetworkError as exc:  # the scan's
            self.sink.extend(exc.diagnostics)
            raise _Refused from None

    def _elements(self, path, text, number, ancestors, depth) -> None:
        source = self.source
        opened = []  # per open tag of this file: (tag, its location, whether in ``ancestors``)
        for kind, at, tag, attrs, loc in _scan(path, text):
            if kind == "end":
                if not opened or opened[-1][0] != tag:
                    self._refuse(loc, f"`</{tag}>` closes " + (
                        f"`<{opened[-1][0]}>` (line {opened[-1][1].line})" if opened
                        else "nothing that is open"), "xml")
                if opened.pop()[2]:
                    ancestors.pop()
                continue
            if depth and not opened:  # an included file's root element: spliced away
                opened.append((tag, loc, False))
            else:
                parent = ancestors[-1] if ancestors else None
                section = "" if parent is None else tag if parent.parent is None else parent.section
                element = Element(tag, attrs, loc, parent, section, number, at,
                                  parent is not None and (parent.in_default or parent.tag == "default"))
                self._count(element)
                source.elements.append(element)
                self._check_numbers(element)
                if tag == "include":
                    self._include(element, ancestors, depth)
                    opened.append((tag, loc, False))
                else:
                    self.named_files += [(element, name) for name in attrs if name.startswith("file")]
                    if tag == "compiler":
                        self.compilers.append(element)
                    ancestors.append(element)
                    opened.append((tag, loc, True))
            if kind == "empty":
                if opened.pop()[2]:
                    ancestors.pop()
        if opened:
            tag, loc, _ = opened[-1]
            self._refuse(loc, f"`<{tag}>` is never closed", "xml")
        if not source.elements:
            self._refuse(SourceLocation(path, 1, 1), "the file holds no XML element", "xml")

    def _count(self, element: Element) -> None:
        outer = element.parent.repeats if element.parent is not None else 1
        count = 1
        if element.tag in _COUNTED:
            for token in element.attrs.get("count", "1").split():
                count *= max(1, int(token)) if token.isdigit() else 1
        element.repeats = outer * count  # what it holds is made that many times
        made = outer * (1 if element.tag == "replicate" else count)  # and a composite too
        self.weight += made
        if made > 1 or element.repeats > 1:
            self.repeated += made
            if self.repeated > MAX_REPEATED:
                self._refuse(element.loc, f"<replicate> and composites make more than "
                             f"{MAX_REPEATED:,} elements by here, more than fingerlike imports "
                             "from (MuJoCo's time to make them grows as their square: 10,000 "
                             "take it over a minute); write them out, or repeat fewer",
                             "too-large")
        if self.weight > MAX_ELEMENTS:
            self._refuse(element.loc, f"the model has more than {MAX_ELEMENTS:,} elements (with "
                         "what <replicate> and composites repeat), more than fingerlike imports "
                         "from", "too-large")

    def _include(self, element: Element, ancestors: list, depth: int) -> None:
        name = element.attrs.get("file")
        if name is None:
            return  # MuJoCo's own error
        where = self.source.attribute(element, "file")
        if depth + 1 > MAX_INCLUDE_DEPTH:
            self._refuse(where, f"includes nest more than {MAX_INCLUDE_DEPTH} deep (does a file "
                         "include itself?)", "include-depth")
        including = self.source.files[element.file][0]
        found = _first_existing(_candidates(name, [self.folder,
                                                   os.path.dirname(os.path.abspath(including))]))
        if found is None:
            self._refuse(where, f"the included file `{name}` is not found (looked in the model's "
                         "folder and the including file's)", "unreadable")
        self._parse(found, self._read(found, where, f"the included file `{name}`"), ancestors,
                    depth + 1)

    def _check_numbers(self, element: Element) -> None:
        limit = max_length()
        for name, text in element.attrs.items():
            length = element.tag in _LENGTHS.get(name, ())
            if not length and element.tag not in _FINITE.get(name, ()):
                continue
            for token in text.split():
                try:
                    value = float(token)
                except ValueError:
                    continue  # MuJoCo says what is wrong with it
                what = f"the `{name}` of the <{element.tag}>" + (
                    f" `{shown(element.name)}`" if element.name else "")
                if not math.isfinite(value):
                    problem = f"`{token}` is not a finite number"
                elif length and abs(value) > limit:
                    problem = (f"`{token}` is larger than {limit:g} in magnitude: lengths are in m "
                               "(a unit mistake?)")
                else:
                    continue
                self.sink.error(self.source.attribute(element, name),
                                f"{what} is `{text.strip()}`: {problem}", code="out-of-range")
                break

    def _check_named_files(self) -> None:
        """No FIFO or device where MuJoCo may look for a mesh, texture or other file."""
        import stat

        folders = [self.folder]
        for compiler in self.compilers:
            for key in ("meshdir", "texturedir", "assetdir"):
                if key in compiler.attrs:
                    folders.append(os.path.join(self.folder, compiler.attrs[key]))
        for element, attribute in self.named_files:
            for candidate in _candidates(element.attrs[attribute], folders):
                try:
                    mode = os.stat(candidate).st_mode
                except (OSError, ValueError):
                    continue
                if not (stat.S_ISREG(mode) or stat.S_ISDIR(mode)):
                    kind = "a FIFO (named pipe)" if stat.S_ISFIFO(mode) else "a device or socket"
                    self.sink.error(self.source.attribute(element, attribute),
                                    f"the file `{element.attrs[attribute]}` is {kind}, not a "
                                    "regular file: MuJoCo would wait on it", code="unreadable")
                    break


_MARKUP = re.compile(r"<(!--|!\[CDATA\[|\?|!|/)?")
_CLOSERS = {"!--": "-->", "![CDATA[": "]]>", "?": "?>", "!": ">"}
_NAME = re.compile(r"[^\s/>=\"'<]+")
_SPACE = re.compile(r"\s*")
_VALUE = re.compile(r"\s*=\s*(?:\"([^\"]*)\"|'([^']*)')")
_REFERENCE = re.compile(r"&(?:#(\d+)|#[xX]([0-9A-Fa-f]+)|(lt|gt|amp|quot|apos));")
_ENTITIES = {"lt": "<", "gt": ">", "amp": "&", "quot": '"', "apos": "'"}


def _scan(path: str, text: str):
    """(kind, offset, tag, attributes, location) of each tag of ``text``, kind "start",
    "empty" or "end": as leniently as MuJoCo's own reader (tinyxml2) takes a file, which
    allows `--` in comments and attributes with no space between them; comments, CDATA,
    `<?...?>` and `<!...>` are skipped, entity references beyond XML's five and numeric
    ones are left as they are."""
    line, line_start, at = 1, 1 if text.startswith("\ufeff") else 0, 0

    def location(offset):
        nonlocal line, line_start, at
        breaks = text.count("\n", at, offset)
        if breaks:
            line += breaks
            line_start = text.rfind("\n", at, offset) + 1
        at = offset
        return SourceLocation(path, line, offset - line_start + 1)

    def refuse(offset, message):
        raise NetworkError(Diagnostic(location(offset), message, code="xml"))

    pos = 0
    while True:
        found = _MARKUP.search(text, pos)
        if found is None:
            return
        begin, opener = found.start(), found.group(1)
        if opener in _CLOSERS:
            close = text.find(_CLOSERS[opener], found.end())
            if close < 0:
                refuse(begin, f"`<{opener}` is never closed by `{_CLOSERS[opener]}`")
            pos = close + len(_CLOSERS[opener])
            continue
        name = _NAME.match(text, found.end())
        if name is None:
            refuse(begin, "`<` does not start a tag (write `&lt;` for the character)")
        loc = location(begin)
        pos = _SPACE.match(text, name.end()).end()
        if opener == "/":
            if not text.startswith(">", pos):
                refuse(pos, f"the end tag `</{name.group()}` is not closed by `>`")
            yield "end", begin, name.group(), None, loc
            pos += 1
            continue
        attrs = {}
        while not text.startswith((">", "/>"), pos):
            key = _NAME.match(text, pos)
            value = _VALUE.match(text, key.end()) if key else None
            if value is None:
                refuse(pos, f"malformed attribute in `<{name.group()}>`: expected name=\"value\"")
            raw = value.group(1) if value.group(1) is not None else value.group(2)
            attrs[key.group()] = _REFERENCE.sub(_character, raw) if "&" in raw else raw
            pos = _SPACE.match(text, value.end()).end()
        empty = text.startswith("/>", pos)
        yield "empty" if empty else "start", begin, name.group(), attrs, loc
        pos += 2 if empty else 1


def _character(match) -> str:
    decimal, hexadecimal, entity = match.groups()
    if entity:
        return _ENTITIES[entity]
    code = int(decimal) if decimal else int(hexadecimal, 16)
    return chr(code) if code <= 0x10FFFF else match.group()


def _candidates(name: str, folders) -> list:
    if os.path.isabs(name):
        return [name]
    found = []
    for folder in folders:
        path = os.path.join(folder, name)
        if path not in found:
            found.append(path)
    return found


def _first_existing(paths):
    return next((p for p in paths if os.path.exists(p)), None)


def shown(text: str) -> str:
    """A model's string as messages, comments and YAML strings show it: every character
    that could end a line, a comment or a scalar, or hide (line and paragraph separators,
    NEL, controls, bidi and other format characters), written as Python escapes it
    (``\\n``, ``\\x85``, ``\\u2028``), and a backslash doubled; ``shown(a) == shown(b)``
    only when ``a == b``.  Plain names come through as they are."""
    if text.isprintable() and "\\" not in text:
        return text
    out = []
    for c in text:
        if c == "\\":
            out.append("\\\\")
        elif c.isprintable():
            out.append(c)
        else:
            out.append({"\n": "\\n", "\r": "\\r", "\t": "\\t"}.get(c) or (
                f"\\x{ord(c):02x}" if ord(c) < 0x100 else f"\\u{ord(c):04x}" if ord(c) < 0x10000
                else f"\\U{ord(c):08x}"))
    return "".join(out)
