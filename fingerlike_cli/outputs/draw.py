"""Graphviz diagrams of the actuator graph: G° (as written), G (directed), G* (augmented).

This module owns the drawing of a network, and nothing else: it reads the
network (:mod:`model`) and what direction assignment and augmentation decided
(:func:`torques.network_tableau`, whose ``graph`` is the :class:`graph.GraphReport`),
and writes Graphviz DOT *text* (no Graphviz Python package).  :func:`render`
turns that text into a file: ``.dot``/``.gv`` as is, ``.svg``/``.png``/``.pdf``
through the ``dot`` executable; every write is atomic.

The conventions follow figures 3 and 6 of the memo:

* the reference node is a double circle, placed at the left (``rankdir=LR``);
  mechanical nodes (the attachment sites on the mechanism) are filled grey
  boxes; actuator nodes are plain circles; nodes the tool generated (the
  middle node of each ``close_*`` and the ``hook_*`` node of appendix A) are
  drawn dashed;
* stage ``original`` (G°): the branches as written, without arrows
  (``dir=none``) except those given ``from``/``to``;
* stage ``directed`` (G): every branch with its arrow; the twigs of the
  spanning tree bold (``penwidth=3``), the links thin (``penwidth=1``);
* stage ``augmented`` (G*): G plus the augmenting displacement generators
  (``attach_*``, ``close_*``, or a directed file's ``torque_branches``) dashed;
* every edge is labelled with the branch name and a short law (the force or
  displacement value, the spring's stiffness, or ``law``); cable branches are
  coloured.

The output is deterministic: nodes and branches appear in file order (then the
generated ones, in the order they were generated), attributes in a fixed order.
"""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from ..errors import FingerlikeError, PartialOutputError, UsageError
from ..core.files import write_atomic
from ..solver.graphs import adjacency, search_tree

STAGES = ("original", "directed", "augmented")
STAGE_TITLES = {"original": "G° (as written)", "directed": "G (directed)",
                "augmented": "G* (augmented)"}
TEXT_SUFFIXES = (".dot", ".gv")
GRAPHVIZ_FORMATS = {".svg": "svg", ".png": "png", ".pdf": "pdf"}
DOT_TIMEOUT = 60  # seconds for one `dot` run
LABEL_WIDTH = 18  # longest law shown on an edge before it is cut with "…"

FONT = "DejaVu Sans"
CABLE_COLOR = "firebrick"
AUGMENTING_COLOR = "gray35"
MECHANICAL_FILL = "gray80"
PENWIDTH = {"twig": "3", "link": "1", "plain": "1.5", "augmenting": "1.5"}


class DrawError(FingerlikeError):
    """A diagram could not be written; the message says why and what to do (exit 1)."""


class OutputPathError(UsageError):
    """The output path is unusable (unknown suffix, missing folder): a usage error."""

    def __init__(self, message: str):
        super().__init__(message, "-o/--output")


class GraphvizMissing(PartialOutputError):
    """`dot` is not installed; the DOT text was written to ``dot_path`` instead (exit 4)."""

    def __init__(self, message: str, dot_path: Path):
        super().__init__(message, [dot_path])
        self.dot_path = dot_path


@dataclass(frozen=True)
class DrawNode:
    name: str
    kind: str  # "reference", "mechanical" or "actuator"
    generated: bool  # made by the tool (close_* middle node, hook_* node), not in the file


@dataclass(frozen=True)
class DrawEdge:
    name: str
    tail: str
    head: str
    directed: bool  # False: drawn without an arrow (an undirected `between` branch)
    role: str  # "twig", "link", "augmenting" or "plain"
    law: str  # the short law shown under the name
    cable: bool
    tooltip: str | None


@dataclass(frozen=True)
class Diagram:
    """What is drawn, independent of the DOT syntax (the tests and `dot_text` read it)."""

    name: str
    title: str | None
    stage: str
    reference: str
    nodes: tuple  # DrawNode
    edges: tuple  # DrawEdge
    lengths: tuple = ()  # one line per augmenting generator: its length's tree path and routes


# -- what to draw ---------------------------------------------------------------

def diagram(network, stage: str = "augmented") -> Diagram:
    """The :class:`Diagram` of ``network`` at ``stage`` (original, directed or augmented).

    Stage ``original`` needs no direction assignment, so it draws even a network
    whose directions cannot be assigned; the other stages raise the
    :class:`errors.NetworkError` that direction assignment raises.
    """
    if stage not in STAGES:
        raise ValueError(f"unknown stage {stage!r}; use one of {', '.join(STAGES)}")
    if stage == "original":
        return _original(network)
    from ..solver.torques import network_tableau

    tableau = network_tableau(network)
    star = tableau.network
    if tableau.graph is not None:  # the tool directed and augmented an undirected file
        augmenting = tuple(tableau.graph.added)
        written = {n.name for n in network.nodes}
        generated = {n.name for n in star.nodes if n.name not in written}
        roles = {b: "twig" for b in tableau.graph.twigs}
        roles.update({b: "link" for b in tableau.graph.links})
    else:  # a directed G* as written: its torque branches are the augmenting ones
        augmenting = tuple(tableau.torque_branches)
        generated = set()
        roles = None
    merges = _series_merges(star, augmenting, tableau.tail, tableau.head)
    if tableau.graph is None:
        generated = {middle for _, middle in merges.values()}
    # G: the augmenting branches removed, each closing branch rejoined to its tail
    g_tail = {b.name: merges[b.name][0] if b.name in merges else tableau.tail[b.name]
              for b in star.branches if b.name not in augmenting}
    g_branches = [b for b in star.branches if b.name not in augmenting]
    if roles is None:
        roles = _spanning_tree_roles(star.reference, g_branches, g_tail, tableau.head)
    labels = {b.name: b for b in network.branches}  # the laws as written (not rescaled)
    merged_away = {middle for _, middle in merges.values()}
    if stage == "directed":
        nodes = tuple(_node(n, n.name in generated) for n in star.nodes
                      if n.name not in merged_away)
        edges = tuple(_edge(labels.get(b.name, b), g_tail[b.name], tableau.head[b.name], True,
                            roles[b.name], star) for b in g_branches)
    else:
        augmenting_set = set(augmenting)
        nodes = tuple(_node(n, n.name in generated) for n in star.nodes)
        edges = tuple(_edge(labels.get(b.name, b), tableau.tail[b.name], tableau.head[b.name],
                            True, "augmenting" if b.name in augmenting_set else roles[b.name], star)
                      for b in star.branches)
    lengths = tuple(_length_line(s) for s in tableau.graph.lengths) \
        if tableau.graph is not None and stage == "augmented" else ()
    return Diagram(network.name, network.title, stage, star.reference, _reference_first(nodes,
                   star.reference), edges, lengths)


def _length_line(source) -> str:
    """``attach_n1 = ED_terminal (b1, b8, b7, b6)``: where an augmenting length came from."""
    from ..geometry.routes import combination_text

    generator = f"attach_{source.name}" if source.kind == "attachment" else f"close_{source.name}"
    origin = f" = {combination_text(source.routes)}" if source.routes else ""
    return f"{generator}{origin} ({', '.join(source.branches)})"


def _original(network) -> Diagram:
    torque = set(network.torque_branches or ())
    edges = []
    for b in network.branches:
        if b.between is not None:
            tail, head, directed = b.between[0], b.between[1], False
        else:
            tail, head, directed = b.tail, b.head, True
        edges.append(_edge(b, tail, head, directed, "augmenting" if b.name in torque else "plain",
                           network))
    nodes = tuple(_node(n, False) for n in network.nodes)
    return Diagram(network.name, network.title, "original", network.reference,
                   _reference_first(nodes, network.reference), tuple(edges))


def _series_merges(star, augmenting, tail, head) -> dict:
    """Closing branch b -> (tail of its series generator a, middle node) for a → m → b.

    A generator ``a`` in series with a closing branch ``b`` (the ``close_b`` of
    the augmentation, or the ``b19``/``b20`` of the Buchner listing) enters a
    non-reference actuator node ``m`` that only ``a`` and ``b`` meet, and ``b``
    leaves ``m``.  In G the pair is the one branch ``b`` from a's tail.
    """
    kind = {n.name: n.kind for n in star.nodes}
    meeting: dict = {}
    for b in star.branches:
        for end in dict.fromkeys((tail[b.name], head[b.name])):
            meeting.setdefault(end, []).append(b.name)
    merges = {}
    for a in augmenting:
        middle = head[a]
        if middle == star.reference or kind.get(middle) != "actuator":
            continue
        others = [b for b in meeting.get(middle, ()) if b != a]
        if len(meeting[middle]) == 2 and len(others) == 1 and others[0] not in augmenting \
                and tail[others[0]] == middle and others[0] not in merges:
            merges[others[0]] = (tail[a], middle)
    return merges


def _spanning_tree_roles(reference, branches, tail, head) -> dict:
    """Twig or link for each branch: a breadth-first tree from the reference, in file order."""
    tree = search_tree(adjacency((b.name, tail[b.name], head[b.name]) for b in branches), reference)
    twigs = {step[1] for step in tree.values() if step is not None}
    return {b.name: "twig" if b.name in twigs else "link" for b in branches}


def _reference_first(nodes, reference) -> tuple:
    return tuple(n for n in nodes if n.name == reference) + \
        tuple(n for n in nodes if n.name != reference)


def _node(node, generated: bool) -> DrawNode:
    return DrawNode(node.name, node.kind, generated)


def _edge(branch, tail, head, directed, role, network) -> DrawEdge:
    tooltip = branch.label if branch.label and branch.label != "augmenting" else branch.description
    return DrawEdge(branch.name, tail, head, directed, role, law_label(branch, network),
                    branch.cable, tooltip)


# -- the short law on an edge ------------------------------------------------------

def law_label(branch, network) -> str:
    """A few characters for ``branch``'s law: the value of a source, a spring's stiffness.

    ``F₁`` for a force generator of value F1, ``L₂`` for a displacement
    generator, ``Ka`` for a spring (``Ka, L₀`` with a rest length), ``law`` for
    a general law; a value equal to a named definition (±) is shown by its name
    (``P₁`` rather than the quadratic it stands for).  Long values are cut.
    """
    from ..network.branch_types import BRANCH_TYPES

    law, own = branch.law, branch.name
    diagram = BRANCH_TYPES[branch.type].diagram
    if diagram in ("law", "pulley"):  # a pulley's side: its element's name says the rest
        return "law" if diagram == "law" else f"pulley {branch.pulley}"
    if diagram == "spring":
        gain, lam = law.gamma.get(own), law.lam.get(own)
        if gain is None or lam is None or set(law.references) != {own} or law.phi:
            return "law"
        text = _short(-gain / lam, network)
        if law.mu != 0:
            text += ", " + _short(law.mu / gain, network)
        return text
    from ..core.expr import branch_variable

    coefficients = law.lam if diagram == "force" else law.gamma
    own_coefficient = coefficients.get(own)
    if own_coefficient is None:
        return "law"
    value = law.mu + sum(c * network.symbols[u] for u, c in law.phi.items())
    for kind, terms in (("x", law.gamma), ("f", law.lam)):
        for other, c in terms.items():
            if not (other == own and terms is coefficients):
                value -= c * branch_variable(kind, other)
    return _short(value / own_coefficient, network)


def _short(expr, network) -> str:
    import sympy

    from ..core.printing import unicode_name, unicode_text

    expr = sympy.sympify(expr)
    for name, definition in (network.definitions.items() if expr.free_symbols else ()):
        for sign in (1, -1):
            if expr == sign * definition or sympy.expand(expr - sign * definition) == 0:
                return ("-" if sign < 0 else "") + unicode_name(name)
    text = unicode_text(expr)
    return text if len(text) <= LABEL_WIDTH else text[:LABEL_WIDTH - 1] + "…"


# -- DOT text --------------------------------------------------------------------

def network_dot(network, stage: str = "augmented") -> str:
    """The DOT text of ``network`` at ``stage``."""
    return dot_text(diagram(network, stage))


def dot_text(d: Diagram) -> str:
    """The Graphviz DOT text of a :class:`Diagram` (deterministic, one edge a line)."""
    caption = f"{d.title or d.name}\n{STAGE_TITLES[d.stage]}"
    if d.stage == "directed":
        caption += ": bold = tree twigs, thin = links"
    elif d.stage == "augmented":
        caption += ": bold = tree twigs, thin = links, dashed = augmenting"
    label = _quote(caption)
    if d.lengths:  # the augmenting lengths, with the routes and the tree path or loop of each
        label = label[:-1] + "\\n" + "".join(
            _escape(line) + "\\l" for line in ("lengths (routes, tree path or loop):", *d.lengths)) + '"'
    lines = [
        f"// fingerlike draw {d.name} --stage {d.stage}",
        f"digraph {_quote(d.name)} {{",
        f"  graph [rankdir=LR, label={label}, labelloc=t, fontname={_quote(FONT)}, "
        "fontsize=14, nodesep=0.45, ranksep=0.9];",
        f"  node [fontname={_quote(FONT)}, fontsize=12];",
        f"  edge [fontname={_quote(FONT)}, fontsize=10, arrowsize=0.8];",
        f"  {{ rank=min; {_quote(d.reference)}; }}",
    ]
    column = _attachment_column(d)
    if column:  # the attachment sites in one column at the right, in file order (figure 6)
        chain = " -> ".join(_quote(n) for n in column)
        invisible = f" {chain} [style=invis];" if len(column) > 1 else ""
        lines.append(f"  {{ rank=max; {'; '.join(_quote(n) for n in column)};{invisible} }}")
    for node in d.nodes:
        lines.append(f"  {_quote(node.name)} [{_attributes(_node_style(node))}];")
    for edge in d.edges:
        lines.append(f"  {_quote(edge.tail)} -> {_quote(edge.head)} "
                     f"[{_attributes(_edge_style(edge))}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _attachment_column(d: Diagram) -> list:
    """The mechanical nodes no drawn branch leaves (augmenting ones aside): the right column."""
    leaving = {e.tail for e in d.edges if e.role != "augmenting"}
    return [n.name for n in d.nodes if n.kind == "mechanical" and n.name not in leaving]


def _node_style(node: DrawNode) -> list:
    label = [("label", _quote(node.name))]
    if node.kind == "reference":
        style = [("shape", "doublecircle"), ("style", "bold"), ("width", "0.55")]
    elif node.kind == "mechanical":
        fill = "filled,dashed" if node.generated else "filled"
        style = [("shape", "box"), ("style", _quote(fill)), ("fillcolor", MECHANICAL_FILL)]
    elif node.generated:
        style = [("shape", "ellipse"), ("style", "dashed"), ("fontsize", "10"),
                 ("color", AUGMENTING_COLOR), ("fontcolor", AUGMENTING_COLOR)]
    else:
        style = [("shape", "circle"), ("width", "0.55"), ("fixedsize", "false")]
    return label + style + [("tooltip", _quote(f"{node.name}: {node.kind}"
                                               + (" (generated)" if node.generated else "")))]


def _edge_style(edge: DrawEdge) -> list:
    style = [("label", _label(edge.name, edge.law)), ("penwidth", PENWIDTH[edge.role])]
    if not edge.directed:
        style.append(("dir", "none"))
    if edge.role == "augmenting":
        style.append(("style", "dashed"))
    if edge.cable:
        style += [("color", CABLE_COLOR), ("fontcolor", CABLE_COLOR)]
    elif edge.role == "augmenting":
        style += [("color", AUGMENTING_COLOR), ("fontcolor", AUGMENTING_COLOR)]
    if edge.tooltip:
        style.append(("tooltip", _quote(f"{edge.name}: {edge.tooltip}")))
    return style


def _attributes(pairs) -> str:
    return ", ".join(f"{k}={v}" for k, v in pairs)


def _escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def _quote(text: str) -> str:
    return f'"{_escape(text)}"'


def _label(*lines: str) -> str:
    return '"' + "\\n".join(_escape(line) for line in lines) + '"'


# -- files -----------------------------------------------------------------------

def output_kind(path) -> str | None:
    """The Graphviz format for ``path`` (None: DOT text); raises :class:`OutputPathError`."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in TEXT_SUFFIXES and suffix not in GRAPHVIZ_FORMATS:
        known = ", ".join(TEXT_SUFFIXES + tuple(GRAPHVIZ_FORMATS))
        raise OutputPathError(f"cannot tell the format of `{path}` from its suffix "
                              f"`{path.suffix or '(none)'}`: use one of {known}")
    folder = path.parent
    if not folder.is_dir():
        raise OutputPathError(f"the folder `{folder}` of `{path}` does not exist")
    return GRAPHVIZ_FORMATS.get(suffix)


def render(text: str, path, *, timeout: float = DOT_TIMEOUT) -> Path:
    """Write ``text`` (DOT) to ``path``: as is for .dot/.gv, through `dot` for .svg/.png/.pdf.

    The file appears whole or not at all (a temporary file in the same folder,
    then :func:`os.replace`).  Without `dot`, the DOT text is written next to
    ``path`` with the suffix ``.dot`` and :class:`GraphvizMissing` says how to
    install Graphviz and render it.  Returns the path written.
    """
    path = Path(path)
    fmt = output_kind(path)
    if fmt is None:
        write_atomic(path, lambda tmp: tmp.write_bytes(text.encode("utf-8")))
        return path
    dot = shutil.which("dot")
    if dot is None:
        fallback = path.with_suffix(".dot")
        write_atomic(fallback, lambda tmp: tmp.write_bytes(text.encode("utf-8")))
        raise GraphvizMissing(
            f"Graphviz `dot` was not found, so `{path}` was not drawn; the DOT text is in "
            f"`{fallback}`.  Install Graphviz (Debian/Ubuntu: `apt-get install graphviz`; "
            f"macOS: `brew install graphviz`) and run: dot -T{fmt} {fallback} -o {path}",
            fallback)

    def run_dot(tmp: Path):
        try:
            result = subprocess.run([dot, f"-T{fmt}", "-o", str(tmp)], input=text.encode("utf-8"),
                                    capture_output=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise DrawError(f"Graphviz `dot` took longer than {timeout:g} s to draw `{path}`; "
                            "nothing was written") from None
        except OSError as exc:
            raise DrawError(f"cannot run Graphviz `{dot}`: {exc}") from None
        if result.returncode != 0:
            message = result.stderr.decode("utf-8", "replace").strip()
            message = message or f"exit status {result.returncode}"
            raise DrawError(f"Graphviz `dot` failed to draw `{path}`: {message}")
        if not tmp.is_file() or tmp.stat().st_size == 0:
            raise DrawError(f"Graphviz `dot` wrote nothing for `{path}`")

    write_atomic(path, run_dot)  # a WriteError is located at the path (exit 1)
    return path
