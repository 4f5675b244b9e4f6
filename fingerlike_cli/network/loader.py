"""YAML text -> a tree of located values (``file:line:col`` on every key and value).

The loader uses PyYAML only to *compose* the document (no object construction,
so no tags can run code); it then turns the node graph into :class:`YMap`,
:class:`YSeq` and :class:`YScalar`.  Scalars keep the text as written: numbers
and expressions are interpreted later from that text (``1e3`` is a thousand),
never by YAML's implicit typing.  Duplicate keys, explicit tags, merge keys and
alias expansion beyond a bound are errors.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..core.collector import paused
from ..errors import DiagnosticSink, NetworkError, SourceLocation

# Bounds that keep hostile input cheap (an alias bomb expands exponentially).
MAX_FILE_BYTES = 5_000_000
MAX_TREE_NODES = 200_000

_STANDARD_TAGS = {
    "tag:yaml.org,2002:str", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool", "tag:yaml.org,2002:null", "tag:yaml.org,2002:map",
    "tag:yaml.org,2002:seq", "tag:yaml.org,2002:timestamp", "tag:yaml.org,2002:binary",
    "tag:yaml.org,2002:merge", "tag:yaml.org,2002:value",
}


@dataclass(frozen=True)
class YScalar:
    """A scalar as written: ``text`` is the YAML value string, ``kind`` the YAML type."""

    text: str
    kind: str  # "str", "int", "float", "bool", "null", ...
    quoted: bool
    loc: SourceLocation
    single_line: bool = True
    block: tuple | None = None  # (first content line, indentation) of a literal `|` block

    def column_of(self, offset: int) -> SourceLocation:
        """The location of character ``offset`` of ``text`` when it is written verbatim."""
        if not self.single_line:
            return self.loc
        return self.loc.shifted(offset + (1 if self.quoted else 0))

    def describe(self) -> str:
        return "null" if self.kind == "null" else f"`{self.text}`"


@dataclass(frozen=True)
class YSeq:
    items: tuple
    loc: SourceLocation

    def describe(self) -> str:
        return "a list"


@dataclass(frozen=True)
class YMap:
    """A mapping; ``entries`` keep file order as (key scalar, value) pairs."""

    entries: tuple
    loc: SourceLocation

    def describe(self) -> str:
        return "a mapping"

    def keys(self) -> list[str]:
        return [k.text for k, _ in self.entries]

    def get(self, key: str):
        for k, v in self.entries:
            if k.text == key:
                return v
        return None

    def key_node(self, key: str):
        for k, _ in self.entries:
            if k.text == key:
                return k
        return None


def describe_type(value) -> str:
    """A phrase for error messages: 'a mapping', 'a list', '`abc`'."""
    return value.describe()


@paused()
def load_text(text: str | bytes, path: str) -> YMap:
    """Compose ``text`` and convert it; raises :class:`NetworkError` on any problem."""
    import yaml

    sink = DiagnosticSink()
    top = SourceLocation(path, 1, 1)
    if isinstance(text, bytes):
        if len(text) > MAX_FILE_BYTES:
            raise NetworkError(_too_big(top, len(text)))
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as exc:
            line = text[: exc.start].count(b"\n") + 1
            col = exc.start - (text.rfind(b"\n", 0, exc.start) + 1) + 1
            sink.error(SourceLocation(path, line, col),
                       f"the file is not valid UTF-8 (byte 0x{text[exc.start]:02x})")
            sink.raise_if_errors()
    if len(text) > MAX_FILE_BYTES:
        raise NetworkError(_too_big(top, len(text)))
    try:
        node = _composed(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        loc = SourceLocation(path, mark.line + 1, mark.column + 1) if mark else top
        problem = exc.problem or exc.context or "invalid YAML"
        context = f" ({exc.context})" if exc.context and exc.problem else ""
        raise NetworkError(_diag(loc, f"YAML syntax error: {problem}{context}")) from None
    except yaml.reader.ReaderError as exc:  # a character YAML does not allow
        line = text.count("\n", 0, exc.position) + 1
        col = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        code = exc.character if isinstance(exc.character, int) else ord(exc.character)
        raise NetworkError(_diag(SourceLocation(path, line, col), f"the character U+{code:04X} is "
                                 "not allowed in a YAML file")) from None
    except yaml.YAMLError as exc:
        raise NetworkError(_diag(top, f"YAML error: {str(exc).splitlines()[0]}")) from None
    except RecursionError:
        raise NetworkError(_diag(top, "the YAML document is nested too deeply")) from None
    if node is None:
        raise NetworkError(_diag(top, "the file is empty: expected a mapping with `fingerlike: 1`"))
    converter = _Converter(path, sink, text.splitlines())
    try:
        tree = converter.convert(node, depth=0)
    except _TooLarge as exc:
        raise NetworkError(_diag(exc.loc, exc.message)) from None
    sink.raise_if_errors()
    if not isinstance(tree, YMap):
        raise NetworkError(_diag(tree.loc, f"the document must be a mapping, not {tree.describe()}"))
    return tree


def _composed(text: str):
    """The YAML node tree of ``text``, every node with its line and column.

    libyaml's parser (PyYAML's CSafeLoader, when PyYAML was built with it) composes a
    5000-branch file ten times faster than the pure-Python one; a file it refuses is
    composed again by the pure-Python parser, whose error messages are the ones this
    tool reports (and tests), so only valid files take the fast path: so is a file with
    a character the pure-Python reader refuses, or an empty value (which the two
    parsers place one column apart).
    """
    import yaml

    fast = getattr(yaml, "CSafeLoader", None)
    if fast is not None and not yaml.reader.Reader.NON_PRINTABLE.search(text):
        try:
            node = yaml.compose(text, Loader=fast)
        except (yaml.YAMLError, RecursionError, ValueError):
            node = None
        if node is not None and not _has_empty_value(node):
            return node
    return yaml.compose(text, Loader=yaml.SafeLoader)


def _has_empty_value(node) -> bool:
    """Whether some value is empty (``key:`` with nothing after it): the two parsers place
    that null one column apart, and the error for it is the pure-Python parser's."""
    import yaml

    stack, seen = [node], set()
    while stack:
        node = stack.pop()
        if id(node) in seen:  # an alias: the node is shared, and an alias bomb is a DAG
            continue
        seen.add(id(node))
        if isinstance(node, yaml.ScalarNode):
            if node.value == "" and not node.style:
                return True
        elif isinstance(node, yaml.MappingNode):
            stack.extend(part for pair in node.value for part in pair)
        elif isinstance(node, yaml.SequenceNode):
            stack.extend(node.value)
    return False


def load_file(path: str) -> YMap:
    """Read and load a network file; a missing or unreadable file is a :class:`NetworkError`."""
    import errno
    import os

    from ..core.files import read_bounded

    try:
        data = read_bounded(path, MAX_FILE_BYTES)  # never more: the limit bounds the work
        if len(data) > MAX_FILE_BYTES:
            size = os.stat(path).st_size
            raise NetworkError(_too_big(SourceLocation(path, 1, 1),
                                        size if size > MAX_FILE_BYTES else None))
    except OSError as exc:
        if exc.errno == errno.ENOENT:  # perhaps a misspelt bundled name
            from ..core.resources import missing_network

            raise NetworkError(_diag(SourceLocation(path), missing_network(path))) from None
        raise NetworkError(_diag(SourceLocation(path), f"cannot read the file: {exc.strerror}")) from None
    return load_text(data, path)


class _TooLarge(Exception):
    def __init__(self, loc: SourceLocation, message: str):
        self.loc, self.message = loc, message


def _diag(loc, message):
    from ..errors import Diagnostic

    return Diagnostic(loc, message)


def _too_big(loc, size):
    """``size`` is the file's real size in bytes, or None when only "more than the limit" is known."""
    limit = f"{MAX_FILE_BYTES} bytes ({MAX_FILE_BYTES / 1e6:g} MB)"
    shown = f"{size} bytes" if size is not None else f"more than {MAX_FILE_BYTES} bytes"
    return _diag(loc, f"the file is too large ({shown}; the limit is {limit})")


class _Converter:
    def __init__(self, path: str, sink: DiagnosticSink, lines: list):
        self.path, self.sink, self.count, self.lines = path, sink, 0, lines

    def loc(self, node) -> SourceLocation:
        return SourceLocation(self.path, node.start_mark.line + 1, node.start_mark.column + 1)

    def literal_block(self, node):
        """(1-based first line, indentation) of a `|` block's content, to locate inside it."""
        for index in range(node.start_mark.line + 1, min(node.end_mark.line + 1, len(self.lines))):
            line = self.lines[index]
            if line.strip():
                return (index + 1, len(line) - len(line.lstrip(" ")))
        return None

    def convert(self, node, depth: int):
        import yaml

        self.count += 1
        if self.count > MAX_TREE_NODES:
            raise _TooLarge(self.loc(node), f"the document has more than {MAX_TREE_NODES} values "
                            "(an alias expanding too often?)")
        if depth > 100:
            raise _TooLarge(self.loc(node), "the document is nested more than 100 levels deep")
        if node.tag not in _STANDARD_TAGS:
            shown = node.tag.replace("tag:yaml.org,2002:", "!!")
            self.sink.error(self.loc(node), f"YAML tags are not supported (`{shown}`)")
        if isinstance(node, yaml.ScalarNode):
            kind = node.tag.rsplit(":", 1)[-1]
            single = node.start_mark.line == node.end_mark.line and node.style in (None, "", "'", '"')
            block = self.literal_block(node) if node.style == "|" else None
            return YScalar(node.value, kind, node.style in ("'", '"'), self.loc(node), single, block)
        if isinstance(node, yaml.SequenceNode):
            return YSeq(tuple(self.convert(item, depth + 1) for item in node.value), self.loc(node))
        entries, seen = [], {}
        for key_node, value_node in node.value:
            key = self.convert(key_node, depth + 1)
            value = self.convert(value_node, depth + 1)
            if not isinstance(key, YScalar):
                self.sink.error(key.loc, "a mapping key must be a plain name, not " + key.describe())
                continue
            if key.kind == "merge":
                self.sink.error(key.loc, "YAML merge keys (`<<`) are not supported")
                continue
            if key.text in seen:
                first = seen[key.text]
                self.sink.error(key.loc, f"duplicate key `{key.text}` (first given at line {first.line})")
                continue
            seen[key.text] = key.loc
            entries.append((key, value))
        return YMap(tuple(entries), self.loc(node))
