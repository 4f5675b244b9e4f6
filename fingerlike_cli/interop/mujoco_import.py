"""`fingerlike import`: a MuJoCo model's tendons as a network file (the route form).

For the chosen joints (the configuration, MuJoCo's own angles; every other joint
held at a pose) and tendons (one force input each: a `force` branch from the
reference to a node, then a zero-length displacement to the tendon's insertion),
each tendon's origin-to-insertion length ℓ(θ) is written in one of three ways:

* a ``<fixed>`` tendon: exactly, ℓ = Σ coef·q (its coefficients);
* a ``<spatial>`` tendon of sites (and ``<pulley divisor="2">`` splits), on joints
  that form a planar chain (parallel hinge axes, the joints in a line at q = 0, the
  sites in one plane): exactly, as via points on the bodies of a `mechanism:`
  section (link lengths, masses, inertias from MuJoCo's bodies); a split tendon is
  two routes through a pulley element, as MuJoCo's divisor adds its branches;
* anything else (wrapping geoms, a chain that is not planar): a polynomial of total
  degree N fitted to MuJoCo's lengths and moment arms (:mod:`moment_fit`), with
  its error on held-out poses written into the file.

The file is then read back and solved, and its G compared with MuJoCo's moment
arms at poses not used to make it (MuJoCo's moment arm is ∂L/∂q, our G column
−∂ℓ/∂θ): an exact tendon must agree to 1e-9 or it is fitted instead; a fitted
tendon's figures are those of the file as written.  :mod:`mujoco_model` talks to
MuJoCo; this module decides and writes.

What would make the file wrong is refused first, at its element in the model: an
equality constraint that ties the chosen joints (fingerlike does not honour
couplings, :func:`_check_couplings`), names that collide once made network names
(:func:`network_names`; a reserved one gets a trailing _), a range MuJoCo cannot use,
a fit past the design-matrix bound or too long for a route.  Every string from the
model or the command line reaches the file through :func:`mjcf_source.shown` (and
:func:`_quoted` in a scalar), so none ends a comment or adds a key.

:func:`import_arms` writes the same form from measured moment arms instead (a CSV
file, :func:`moment_fit.read_arms`): each tendon a polynomial fitted to its moment
arms alone, measured on held-out rows; it needs no MuJoCo.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from .. import __version__
from ..errors import Diagnostic, DiagnosticSink, FingerlikeError, NetworkError, SourceLocation, UsageError
from ..core.expr import RESERVED_NAMES
from .mjcf_source import shown
from .moment_fit import ArmErrors, arm_errors, find_jump, fit, polynomial_text
from ..core.printing import counted

SEED = 20240611  # poses are drawn the same way on every run: the file is reproducible
HELD_OUT = 200  # poses for the figures (never used in the fit)
EXACT_TOLERANCE = 1e-9  # relative, for the exact forms
PLANAR_TOLERANCE = 1e-9  # parallel axes, joints in a line, sites in a plane (m, rad)
APPROXIMATE_AXES = 0.35  # rad: a fitted network still gets an approximate mechanism
MAX_NAME_CHARS = 100  # of a network name made from a model's: a fitted length repeats them
EQUALITY_TOLERANCE = 1e-6  # m or rad: an equality constraint off by more does not hold
COUPLING_POSES = 8  # random poses (and q = 0) at which a constraint's Jacobian is read


class MujocoImportError(FingerlikeError):
    """A model whose tendons cannot be imported as asked (exit code 1)."""


@dataclass
class TendonImport:
    """How one tendon becomes routes."""

    name: str  # as in the network (the input's name)
    given: str  # as the user named it
    mujoco: str  # MuJoCo's tendon name
    index: int
    kind: str = "fitted"  # "fixed", "points" or "fitted"
    routes: list = field(default_factory=list)  # (route name, points or length text, end)
    split: bool = False  # two routes through a pulley element
    reason: str = ""  # why it is fitted
    errors: ArmErrors | None = None
    fit_poses: int = 0
    label: str = ""  # the force branch's label (default: the MuJoCo tendon's)
    where: SourceLocation | None = None  # its element in the model (or the table's header)


@dataclass
class Imported:
    """What :func:`import_model` made: the file's text and what to tell the user."""

    text: str
    name: str
    tendons: list
    exact_agreement: float  # largest relative G error of the exact tendons (0 if none)
    warnings: list  # Diagnostics (severity "warning"), located in the model or table
    renamed: list = field(default_factory=list)  # how model names became network names

    @property
    def report(self) -> list:
        """Lines for the user: :attr:`summary`, then the warnings (``file:line:col: warning: …``)."""
        return self.summary + [w.format() for w in self.warnings]

    @property
    def summary(self) -> list:
        """How each tendon was imported, and how well it agrees."""
        lines = list(self.renamed)
        for t in self.tendons:
            if t.kind == "fitted":
                lines.append(f"{shown(t.given)}: fitted ({t.reason}); {t.errors.text()}")
            else:
                lines.append(f"{shown(t.given)}: exact ("
                             f"{'fixed tendon' if t.kind == 'fixed' else 'via points'}"
                             f"{', a pulley element' if t.split else ''})")
        if any(t.kind != "fitted" for t in self.tendons):
            lines.append(f"exact tendons: G agrees with MuJoCo's moment arms to "
                         f"{self.exact_agreement:.1e} (relative, on {HELD_OUT} poses)")
        return lines


def identifier(text: str) -> str:
    name = re.sub(r"\W", "_", text, flags=re.A)
    return name if re.match(r"[A-Za-z_]", name) else f"_{name}"


def _float(value: float) -> str:
    """12 significant figures, in plain decimals as the rest of the file writes them."""
    import numpy as np

    text = np.format_float_positional(float(value), precision=12, unique=True,
                                      fractional=False, trim="0")
    return text + "0" if text.endswith(".") else text


def _exact(value: float) -> str:
    """Every figure of a double, in plain decimals: a range of [-pi, pi] written to 12
    figures, [-3.14159265359, 3.14159265359], would be more than a full turn wide."""
    import numpy as np

    return np.format_float_positional(float(value), unique=True, trim="0")


# -- the chain ----------------------------------------------------------------------

@dataclass
class Chain:
    """The chosen joints as a planar chain, at q = 0 (the held pose elsewhere)."""

    joints: list  # joint ids, base to tip
    origin: object  # joint 1's anchor (world)
    x: object
    y: object
    z: object  # the hinge axis
    anchors: list
    lengths: list
    exact: bool  # parallel axes and joints in a line: via points are exact
    reason: str  # why not exact
    links: list  # per body: the link it moves with (0 the base)


def link_table(mm, chain_joints) -> list:
    """Per body, 0 for the base, i for link i: the deepest chosen joint at or above it
    (one pass: MuJoCo numbers a body after its parent)."""
    m = mm.model
    bodies = {int(m.jnt_bodyid[j]): i + 1 for i, j in enumerate(chain_joints)}
    links = [0] * m.nbody
    for b in range(1, m.nbody):
        links[b] = bodies.get(b, links[int(m.body_parentid[b])])
    return links


def planar_chain(mm, joints):
    """The chain the joints form, or (None, why not)."""
    import numpy as np

    m, d = mm.model, mm.data
    if not all(mm.is_hinge(j) for j in joints):
        return None, "a chosen joint is a slide joint"
    depth = {}
    for j in joints:
        body = int(m.jnt_bodyid[j])
        ancestors = set()
        b = int(m.body_parentid[body])
        while True:
            ancestors.add(b)
            if b == 0:
                break
            b = int(m.body_parentid[b])
        count = sum(int(m.jnt_bodyid[k]) in ancestors for k in joints if k != j)
        same = sum(int(m.jnt_bodyid[k]) == body for k in joints if k != j)
        if same:
            return None, "two chosen joints are on one body"
        depth[j] = count
    order = sorted(joints, key=lambda j: depth[j])
    if [depth[j] for j in order] != list(range(len(order))):
        return None, "the chosen joints are not one serial chain"
    mm.set(joints, [0.0] * len(joints))
    anchors = [np.array(d.xanchor[j]) for j in order]
    axes = [np.array(d.xaxis[j]) / np.linalg.norm(d.xaxis[j]) for j in order]
    z = axes[0]
    worst = max(math.acos(max(-1.0, min(1.0, float(a @ z)))) for a in axes)
    if worst > APPROXIMATE_AXES:
        return None, f"the hinge axes differ by up to {worst:.2f} rad: not a planar chain"
    exact, reason = worst < PLANAR_TOLERANCE, "" if worst < PLANAR_TOLERANCE else \
        f"the hinge axes are not parallel (up to {worst:.3g} rad apart)"
    origin = anchors[0]

    def flat(v):
        return v - (v @ z) * z

    if len(order) > 1:
        x = flat(anchors[1] - origin)
    else:
        x = flat(np.array([1.0, 0.0, 0.0])) if abs(z[0]) < 0.9 else flat(np.array([0.0, 1.0, 0.0]))
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    lengths = []
    for i in range(len(order) - 1):
        step = flat(anchors[i + 1] - anchors[i])
        lengths.append(float(np.linalg.norm(step)))
        off = abs(float(step @ y)) + max(0.0, -float(step @ x))
        if exact and off > PLANAR_TOLERANCE * max(1.0, lengths[-1]):
            exact, reason = False, "the joints are not in a line at q = 0"
    links = link_table(mm, order)
    lengths.append(_tip_length(mm, links, len(order), anchors[-1]))
    return Chain(order, origin, x, y, z, anchors, lengths, exact, reason, links), ""


def _tip_length(mm, links, last: int, anchor) -> float:
    """The last link's length: to its farthest site or body origin (it only draws)."""
    import numpy as np

    m, d = mm.model, mm.data
    far = 0.0
    for s in range(m.nsite):
        if links[int(m.site_bodyid[s])] == last:
            far = max(far, float(np.linalg.norm(d.site_xpos[s] - anchor)))
    for b in range(1, m.nbody):
        if links[b] == last:
            far = max(far, float(np.linalg.norm(d.xpos[b] - anchor)))
    return far if far > 1e-4 else 0.01


def chain_coordinates(chain, point, link: int):
    """(x, y, z) of a world point in link ``link``'s frame (0 the base)."""
    origin = chain.origin if link == 0 else chain.anchors[link - 1]
    v = point - origin
    return float(v @ chain.x), float(v @ chain.y), float(v @ chain.z)


def mechanism_lines(mm, chain, names, ranges) -> tuple:
    """The `mechanism:` section's lines, and notes on what it approximates."""
    import numpy as np

    m, d = mm.model, mm.data
    mm.set(chain.joints, [0.0] * len(chain.joints))
    notes = []
    if not chain.exact:
        notes.append(f"approximate ({chain.reason}): the chain in the plane of the first "
                     "hinge, for the dynamics only; G comes from the routes")
    g = np.array(m.opt.gravity)
    lines = ["mechanism:", "  angles: relative",
             f"  gravity: [{_float(g @ chain.x)}, {_float(g @ chain.y)}]", "  links:"]
    for i, j in enumerate(chain.joints, start=1):
        bodies = [b for b in range(1, m.nbody) if chain.links[b] == i]
        masses = np.array([float(m.body_mass[b]) for b in bodies])
        total = float(masses.sum())
        if total <= 0:
            raise MujocoImportError(Diagnostic(mm.where("joint", j), "the bodies moved by "
                                               f"`{shown(mm.joint_names[j])}` have no mass: the "
                                               "mechanism needs one", code="no-mass"))
        com = sum(masses[k] * d.xipos[b] for k, b in enumerate(bodies)) / total
        inertia = 0.0
        for k, b in enumerate(bodies):
            rotation = np.array(d.ximat[b]).reshape(3, 3)
            tensor = rotation @ np.diag(m.body_inertia[b]) @ rotation.T
            r = d.xipos[b] - com
            inertia += float(chain.z @ tensor @ chain.z) + masses[k] * float(r @ r - (r @ chain.z) ** 2)
        cx, cy, _ = chain_coordinates(chain, com, i)
        cx = 0.0 if abs(cx) < 1e-12 else cx  # at the joint, not a rounding error behind it
        if abs(cy) > PLANAR_TOLERANCE:
            notes.append(f"link `{names[j]}`: its centre of mass is {abs(cy) * 1e3:.3g} mm off "
                         "the link's line; it is put on the line, its inertia increased by "
                         "m*offset^2 to keep the inertia about the joint")
            inertia += total * cy ** 2
        low, high = ranges[j]
        lines.append(f"    - {{joint: {names[j]}, length: {_float(chain.lengths[i - 1])}, "
                     f"mass: {_float(total)},")
        lines.append(f"       com: {_float(cx)}, inertia: {_float(inertia)}, "
                     f"range: [{_exact(low)}, {_exact(high)}]}}")
    return lines, notes


# -- the tendons --------------------------------------------------------------------

def _wraps(mm, t: int) -> list:
    """(type name, object id, parameter) of each element of a tendon's path."""
    mujoco, m = mm.mujoco, mm.model
    kinds = {int(v): k.replace("mjWRAP_", "").lower() for k, v in mujoco.mjtWrap.__members__.items()}
    start, count = int(m.tendon_adr[t]), int(m.tendon_num[t])
    return [(kinds[int(m.wrap_type[k])], int(m.wrap_objid[k]), float(m.wrap_prm[k]))
            for k in range(start, start + count)]


def fixed_length(mm, wraps, joints, names, held: dict) -> str:
    """ℓ = Σ coef·q over the chosen joints, plus the held joints' constant part."""
    terms, constant = [], 0.0
    joint_names = mm.joint_names
    for _, j, coef in wraps:
        if j in joints:
            terms.append(f"{_float(coef)}*{names[j]}")
        else:
            constant += coef * held.get(joint_names[j], 0.0)
    text = " + ".join(terms) if terms else "0"
    if constant:
        text += f" + {_float(constant)}"
    return text.replace("+ -", "- ")


def site_routes(mm, chain, wraps):
    """The routes of a site-only spatial tendon as lists of (link, x, y), or (None, why)."""
    import numpy as np

    branches, current = [], []
    divisors = [1.0]
    for kind, obj, prm in wraps:
        if kind == "pulley":
            branches.append(current)
            current, divisors = [], divisors + [prm]
        elif kind == "site":
            current.append(obj)
        else:
            return None, f"it wraps a {kind}"
    branches.append(current)
    if len(branches) == 1:
        paths = [branches[0]]
    elif len(branches) == 3 and divisors[1:] == [2.0, 2.0] and branches[1][:1] == \
            branches[0][-1:] == branches[2][:1]:
        paths = [branches[0] + branches[1][1:], branches[0] + branches[2][1:]]
    else:
        return None, ("its pulleys are not one split into two branches of divisor 2 from the "
                      "site where the first branch ends")
    d = mm.data
    routes = []
    for sites in paths:
        if len(sites) < 2:
            return None, "a branch has fewer than two sites"
        points = []
        for s in sites:
            link = chain.links[int(mm.model.site_bodyid[s])]
            x, y, z = chain_coordinates(chain, np.array(d.site_xpos[s]), link)
            points.append((link, x, y, z))
        axial = [p[3] for p in points]
        if max(axial) - min(axial) > PLANAR_TOLERANCE:
            return None, "its sites are not in one plane across the hinge axes"
        routes.append([p[:3] for p in points])
    return routes, ""


def _point_lines(points, link_names) -> list:
    return [f"        - {{body: {link_names[link]}, at: [{_float(x)}, {_float(y)}]}}"
            for link, x, y in points]


# -- the file ---------------------------------------------------------------------

def network_text(header, name, title, description, configuration, tendons, mechanism,
                 link_names) -> str:
    """The network file: comments, the network, its routes, its mechanism."""
    lines = [f"# {line}" if line else "#" for line in header]
    lines += ["fingerlike: 1", f"name: {name}", f"title: {_quoted(title)}",
              f"description: {_quoted(description)}",
              f"configuration: [{', '.join(configuration)}]",
              f"inputs: [{', '.join(t.name for t in tendons)}]", "nodes:", "  o: reference"]
    branches, routes = [], []
    for t in tendons:
        n = t.name
        label = _quoted(t.label or f"{shown(t.given)} (MuJoCo tendon {shown(t.mujoco)})")
        branches.append(f"  M_{n}: {{type: force, value: {n}, between: [o, a_{n}], cable: true, "
                        f"label: {label}}}")
        if t.split:
            lines += [f"  a_{n}: {{actuator: [[M_{n}], [H_{n}]]}}", f"  c_{n}: mechanical",
                      f"  d_{n}: mechanical"]
            branches.append(f"  H_{n}: {{type: pulley, between: [c_{n}, d_{n}], axle: a_{n}}}")
            paths = [f"[M_{n}, H_{n}_1]", f"[M_{n}, H_{n}_2]"]
        else:
            lines += [f"  a_{n}: {{actuator: [[M_{n}], [T_{n}]]}}", f"  n_{n}: mechanical"]
            branches.append(f"  T_{n}: {{type: displacement, value: 0, between: [a_{n}, n_{n}]}}")
            paths = [f"[M_{n}, T_{n}]"]
        for (route, body), path in zip(t.routes, paths):
            if t.kind == "points":
                routes += [f"    {route}:", f"      path: {path}", "      points:"]
                routes += _point_lines(body, link_names)
            else:
                routes.append(f"    {route}: {{path: {path}, length: \"{body}\"}}")
    lines += ["branches:", *branches, "geometry:", "  routes:", *routes]
    if mechanism:
        lines += mechanism
    return "\n".join(lines) + "\n"


def _quoted(text: str) -> str:
    """A YAML double-quoted scalar that reads back as ``text``: a quote and a backslash
    escaped, and any character that is not printable written as a YAML escape (the
    strings given are :func:`mjcf_source.shown` ones, which hold none: the loader would
    drop a control character read back)."""
    out = []
    for c in text:
        if c in '"\\':
            out.append("\\" + c)
        elif c.isprintable():
            out.append(c)
        else:
            code = ord(c)
            out.append(f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}" if code < 0x10000
                       else f"\\U{code:08x}")
    return '"' + "".join(out) + '"'


# -- the import ---------------------------------------------------------------------

def _poses(rng, ranges, count):
    import numpy as np

    low = np.array([r[0] for r in ranges])
    high = np.array([r[1] for r in ranges])
    return low + (high - low) * rng.random((count, len(ranges)))


def import_model(path, joints, tendons, pose=None, degree: int = 3, ranges=None,
                 expect: bool = False, shown_path: str | None = None,
                 name: str | None = None) -> Imported:
    """Read the MJCF model at ``path`` and make the network file (see the module docstring).

    ``joints``, ``tendons``: names (a tendon may be named by its actuator); ``pose``:
    joint → value for the joints held (others 0); ``ranges``: joint → (low, high),
    overriding MuJoCo's; ``expect``: add the tool's own G and S as an `expect:` block;
    ``name``: the network's (default: the model file's name).  Anything in the model
    that would make the file wrong or unreadable is a located error in the model.
    """
    from .mujoco_model import MujocoModel

    _check_degree(degree)
    joints, tendons = given_names(joints, "--joints"), given_names(tendons, "--tendons")
    pose, ranges = parse_pose(pose), parse_joint_ranges(ranges)
    mm = MujocoModel(path)
    try:
        return _imported(mm, path, joints, tendons, pose, degree, ranges, expect, shown_path, name)
    finally:
        mm.close()


def _imported(mm, path, joints, tendons, pose, degree, ranges, expect, shown_path, name):
    import numpy as np

    from .mujoco_model import listing

    root = mm.source.root.loc
    if not joints:
        raise MujocoImportError(Diagnostic(root, "give --joints J1,J2,..., the joints to be the "
                                           "configuration: the model's hinge and slide joints are "
                                           + listing(mm.moving_joints), code="no-joints"))
    if not tendons:
        raise MujocoImportError(Diagnostic(root, "give --tendons T1,T2,..., the tendons to be "
                                           "the inputs: the model's tendons and the actuators on "
                                           "them are " + listing(mm.pulled_tendons),
                                           code="no-tendons"))
    joint_ids = [mm.joint(j) for j in joints]
    for held in pose:
        mm.joint(held)
        if held in joints:
            raise UsageError(f"`{shown(held)}` is a chosen joint; --pose holds the others",
                             "--pose")
    for j in ranges:
        if j not in joints:
            raise UsageError(f"--range names `{shown(j)}`, which is not one of --joints",
                             "--range")
    mm.hold(pose)
    warnings = []
    limits = {j: _limits(mm, j, given, ranges.get(given), warnings)
              for given, j in zip(joints, joint_ids)}
    items = []
    for given in tendons:
        t = mm.tendon(given)
        twice = next((i for i in items if i.index == t), None)
        if twice is not None:
            raise UsageError(f"`{shown(twice.given)}` and `{shown(given)}` are the same tendon",
                             "--tendons")
        items.append(TendonImport("", given, mm.tendon_names[t] or f"#{t}", t,
                                  where=mm.where_tendon(given)))
    made, renamed = network_names([(g, "joint", mm.where("joint", j)) for g, j in zip(joints, joint_ids)]
                                  + [(t.given, "tendon", t.where) for t in items])
    names = dict(zip(joint_ids, made))
    for item, made_name in zip(items, made[len(joints):]):
        item.name = made_name
    _check_couplings(mm, joint_ids, items, [limits[j] for j in joint_ids])
    chain, chain_reason = planar_chain(mm, joint_ids)
    if chain is not None:
        _check_turns(mm, chain, joints, joint_ids, limits, ranges)
    for item in items:
        _classify(mm, item, chain, chain_reason, joint_ids, names, pose)
    _check_generated_names(items)
    rng = np.random.default_rng(SEED)
    order = [limits[j] for j in joint_ids]
    for item in items:
        if item.kind == "fitted":
            _fit(mm, item, joint_ids, names, order, degree, rng)
    held_out = _poses(rng, order, HELD_OUT)
    lengths, arms = mm.sample(joint_ids, [t.index for t in items], held_out)
    name = identifier(name or _model_name(mm, path))
    text, agreement = _assemble(mm, path, shown_path, joints, tendons, pose, ranges, degree,
                                items, chain, names, limits, joint_ids, held_out, arms, expect,
                                warnings, name, renamed)
    warnings += [Diagnostic(root, f"MuJoCo warned: {shown(w)}", "warning", "mujoco")
                 for w in mm.warnings]
    return Imported(text, name, items, agreement, warnings, renamed)


def _check_degree(degree) -> None:
    if degree < 1 or degree > 6:
        raise UsageError(f"--degree must be 1 to 6, not {degree}", "--degree")


def given_names(text, option: str) -> list:
    """The names of ``--joints`` or ``--tendons`` (none when it is missing or names
    nothing: the caller says what it could name); a name given twice is an error."""
    names = [] if text is None or (isinstance(text, str) and not text.strip(" ,")) \
        else parse_names(text, option)
    twice = next((n for k, n in enumerate(names) if n in names[:k]), None)
    if twice is not None:
        raise UsageError(f"`{shown(twice)}` is given twice", option)
    return names


def _limits(mm, j: int, given: str, override, warnings: list) -> tuple:
    """The range a chosen joint is fitted and sampled over: ``--range``'s, else the model's.
    A range the model gives that MuJoCo cannot use is an error saying what is wrong with
    it; an unlimited hinge gets [-pi, pi] and a warning; an unlimited slide is an error."""
    from .mjcf_source import max_length

    if override is not None:
        return tuple(float(v) for v in override)
    m = mm.model
    low, high = (float(v) for v in m.jnt_range[j])
    element = mm.element("joint", j)
    text = element.attrs.get("range") if element is not None else None
    where = mm.where("joint", j, "range" if text is not None else None)
    written = f"`{shown(text.strip())}`" if text is not None else \
        f"[{low:g}, {high:g}] (from a default class)"
    fix = f"give the range it moves over in the model, or with --range {shown(given)}=LOW:HIGH"
    if not max(abs(low), abs(high)) <= max_length():
        raise MujocoImportError(Diagnostic(where, f"the range {written} of the joint "
                                           f"`{shown(given)}` is larger than {max_length():g} in "
                                           f"magnitude; {fix}", code="bad-range"))
    if low < high:
        if not bool(m.jnt_limited[j]):  # limited="false", or autolimits off: MuJoCo ignores it
            warnings.append(Diagnostic(where, f"the joint `{shown(given)}` is not limited in the "
                                       f"model, so MuJoCo does not keep it in its range {written}; "
                                       f"the import uses that range all the same (--range "
                                       f"{shown(given)}=LOW:HIGH to change it)", "warning",
                                       "unlimited"))
        return low, high
    if text is not None or (low, high) != (0.0, 0.0):
        problem = "is empty (its two ends are equal)" if low == high else \
            "has its low end above its high end"
        raise MujocoImportError(Diagnostic(where, f"the range {written} of the joint "
                                           f"`{shown(given)}` {problem}, so MuJoCo takes the "
                                           f"joint as unlimited; {fix}", code="bad-range"))
    if not mm.is_hinge(j):
        raise MujocoImportError(Diagnostic(where, f"the slide joint `{shown(given)}` has no range "
                                           f"in the model: {fix}", code="no-range"))
    warnings.append(Diagnostic(where, f"the joint `{shown(given)}` is unlimited in the model: its "
                               "range is taken as [-pi, pi] (--range to change it)", "warning",
                               "unlimited"))
    return -math.pi, math.pi


def _check_turns(mm, chain, joints, joint_ids, limits, ranges) -> None:
    """A link of the planar chain written turns at most once: a wider range is an error
    at the joint's range (or of --range), saying how to narrow it."""
    for j in chain.joints:
        low, high = limits[j]
        if high - low <= 2 * math.pi:
            continue
        given = joints[joint_ids.index(j)]
        problem = (f"[{low:g}, {high:g}] is {high - low:.4g} rad wide, more than the full turn "
                   f"(2π) a link of the planar chain written may turn")
        if given in ranges:
            raise UsageError(f"the range of `{shown(given)}` {problem}", "--range")
        raise MujocoImportError(Diagnostic(mm.where("joint", j, "range"), f"the range of the hinge "
                                           f"`{shown(given)}` {problem}: give a narrower one with "
                                           f"--range {shown(given)}=LOW:HIGH", code="bad-range"))


def network_names(entries) -> tuple:
    """The network's name for each (given name, "joint" or "tendon", where it is written),
    and lines saying which differ from the given ones.  A name is made of ASCII letters,
    digits and _; one the expressions reserve (`E`, `pi`, `sqrt`, `x`, `lambda`, ...), or
    a joint called `base` (the mechanism's base), gets a trailing _.  Two names that
    become one, or a name over MAX_NAME_CHARS, are errors where they are written."""
    taken, renamed = {}, []

    def named(given, kind, where):
        name = identifier(given)
        if len(name) > MAX_NAME_CHARS:
            raise MujocoImportError(Diagnostic(where, f"the {kind} `{shown(given[:40])}...` has a "
                                               f"name of {len(given)} characters, more than the "
                                               f"{MAX_NAME_CHARS} of a network name (a fitted "
                                               "route length writes it in every term): shorten "
                                               "it in a copy of the model", code="long-name"))
        if name in RESERVED_NAMES or (kind == "joint" and name == "base"):
            renamed.append(f"the {kind} `{shown(given)}` is `{name}_` in the network: `{name}` is "
                           + ("the mechanism's base" if name == "base" else "reserved (a function, "
                              "constant or keyword of the expressions)"))
            name += "_"
        elif name != given:
            renamed.append(f"the {kind} `{shown(given)}` is `{name}` in the network (names are "
                           "ASCII letters, digits and _)")
        if name in taken:
            other_kind, other, loc = taken[name]
            raise MujocoImportError(Diagnostic(where, f"the {other_kind} `{shown(other)}` (at "
                                               f"{loc}) and the {kind} `{shown(given)}` both become "
                                               f"`{name}` in the network (names are ASCII letters, "
                                               "digits and _, and a reserved one gets a trailing "
                                               "_): import them into separate files, or name a "
                                               "tendon by an actuator that pulls it",
                                               code="name-collision"))
        taken[name] = (kind, given, where)
        return name

    return [named(*entry) for entry in entries], renamed


def _check_generated_names(items) -> None:
    """The nodes, branches and routes made for the tendons are distinct: a split tendon
    `b` makes routes `b_a`, `b_b` and a pulley `H_b` of parts `H_b_1`, `H_b_2`, which a
    tendon called `b_a` or `b_1` would make too."""
    made = {}
    for item in items:
        n = item.name
        parts = [f"M_{n}", f"a_{n}"] + ([f"H_{n}", f"H_{n}_1", f"H_{n}_2", f"c_{n}", f"d_{n}"]
                                        if item.split else [f"T_{n}", f"n_{n}"])
        for made_name in parts + [f"route {route}" for route, _ in item.routes]:
            other = made.setdefault(made_name, item)
            if other is not item:
                raise MujocoImportError(Diagnostic(item.where, f"the tendons `{shown(other.given)}` "
                                                   f"and `{shown(item.given)}` would both make "
                                                   f"`{made_name.removeprefix('route ')}` in the "
                                                   "network (a tendon split by a pulley makes its "
                                                   "name with _a, _b, _1, _2): import them into "
                                                   "separate files", code="name-collision"))


def _check_couplings(mm, joint_ids, items, ranges) -> None:
    """Equality constraints the import would not honour are errors at their elements.

    fingerlike moves each chosen joint on its own and holds the others, so MuJoCo's
    equality constraints are not followed (MyoLeg's patella follows the knee by one: an
    import that ignored it made the rectus femoris a knee flexor).  An active constraint
    ties the import when its Jacobian (read at q = 0 and COUPLING_POSES random poses)
    moves a chosen joint, when it is a tendon constraint on a chosen tendon, or when it
    does not hold where the joints are held (off by more than EQUALITY_TOLERANCE) and
    moves a joint the chosen tendons' lengths depend on.  MuJoCo's kinematics ignore
    the constraints, so its own moment arms would not show the difference.
    """
    import numpy as np

    m = mm.model
    if not m.neq:
        return
    rng = np.random.default_rng(SEED - 1)
    poses = np.vstack([np.zeros((1, len(joint_ids))), _poses(rng, ranges, COUPLING_POSES)])
    residual, moved = mm.constraint_rows(joint_ids, poses)
    tendons = [t.index for t in items]
    pulled = mm.tendon_dofs(joint_ids, tendons, poses)
    chosen = {int(m.jnt_dofadr[j]): j for j in joint_ids}
    sink = DiagnosticSink()
    for e, dofs in moved.items():
        what = mm.describe_equality(e)
        tied = [mm.joint_names[chosen[d]] for d in sorted(dofs) if d in chosen]
        others = sorted({mm.joint_names[int(m.dof_jntid[d])] for d in dofs if d not in chosen})
        fix = ("fingerlike does not honour MuJoCo's equality constraints yet, so the imported G "
               "would be that of the joints moving independently, not the model's; choose joints "
               "it does not tie, or, if the coupling does not matter, import a copy of the model "
               "without it")
        if tied:
            message = (f"the equality constraint {what} ties the chosen joint"
                       f"{'s' * (len(tied) > 1)} {_names(tied)}"
                       + (f" to {_names(others)}" if others else "") + f": {fix}")
        elif mm.equality_tendons(e) & set(tendons):
            message = f"the equality constraint {what} ties a chosen tendon: {fix}"
        elif residual[e] > EQUALITY_TOLERANCE and dofs & pulled:
            moving = sorted({mm.joint_names[int(m.dof_jntid[d])] for d in dofs & pulled})
            message = (f"the equality constraint {what} does not hold where the joints are held "
                       f"(it is off by {residual[e]:.3g}), and it moves {_names(moving)}, on which "
                       "the chosen tendons' lengths depend: fingerlike does not honour equality "
                       "constraints yet; " + (mm.equality_pose(e) or "hold its joints where it "
                                              "holds with --pose"))
        else:
            continue
        sink.error(mm.where("equality", e), message, code="coupled")
    sink.raise_if_errors(MujocoImportError)


def _names(names) -> str:
    return ", ".join(f"`{shown(n)}`" for n in names)


def _model_name(mm, path) -> str:
    from pathlib import Path

    return Path(str(path)).stem


def _classify(mm, item, chain, chain_reason, joint_ids, names, pose):
    from ..network.route_section import MAX_ROUTE_POINTS

    wraps = _wraps(mm, item.index)
    if wraps and wraps[0][0] == "joint":
        item.kind = "fixed"
        item.routes = [(item.name, fixed_length(mm, wraps, joint_ids, names, pose))]
        return
    if chain is None or not chain.exact:
        item.reason = chain_reason or chain.reason
        return
    routes, why = site_routes(mm, chain, wraps)
    if routes is None:
        item.reason = why
        return
    longest = max(len(r) for r in routes)
    if longest > MAX_ROUTE_POINTS:
        item.reason = f"its path has {longest} sites, more than the {MAX_ROUTE_POINTS} of a route"
        return
    item.kind, item.split = "points", len(routes) == 2
    suffixes = ["_a", "_b"] if item.split else [""]
    item.routes = [(item.name + s, r) for s, r in zip(suffixes, routes)]


MIN_FIT_ROWS = 10  # equations per coefficient a fit to MuJoCo's samples has at least


def _fit(mm, item, joint_ids, names, order, degree, rng):
    from .moment_fit import MAX_DESIGN_ENTRIES, coefficient_count, most_rows

    n = len(joint_ids)
    terms = coefficient_count(n, degree)
    count = min(max(15 * terms, 150), most_rows(n, degree))  # within MAX_DESIGN_ENTRIES
    if count * (n + 1) < MIN_FIT_ROWS * terms:
        raise MujocoImportError(Diagnostic(item.where, f"the tendon `{shown(item.given)}` is too "
                                           f"large to fit: a degree-{degree} polynomial over {n} "
                                           f"joints has {terms} coefficients, and fitting them "
                                           f"needs a least-squares matrix of more than the "
                                           f"{MAX_DESIGN_ENTRIES:,} entries fingerlike fits: lower "
                                           "--degree, or choose fewer joints", code="fit-too-large"))
    poses = _poses(rng, order, count)
    lengths, arms = mm.sample(joint_ids, [item.index], poses)
    exponents, coefficients = fit(poses, lengths[:, 0], arms[:, 0, :], degree)

    def sample(q):
        found, moments = mm.sample(joint_ids, [item.index], q)
        return found[:, 0], moments[:, 0, :]

    jump = find_jump(sample, order, _poses(rng, order, 6))
    if jump is not None:
        j, before, after = jump
        at = ", ".join(f"{names[k]} = {v:.4g}" for k, v in zip(joint_ids, (before + after) / 2))
        raise MujocoImportError(Diagnostic(
            item.where, f"the tendon `{shown(item.given)}` ({shown(item.mujoco)}) is not smooth over "
            f"the joints' ranges: its path jumps as `{names[joint_ids[j]]}` moves from "
            f"{before[j]:.4g} to {after[j]:.4g} rad, near {at} (it flips to the other side of a "
            "wrapping geom), so no polynomial fits it; narrow the range with --range "
            "NAME=LOW:HIGH, or hold a joint with --pose", code="not-smooth"))
    item.fit_poses = count
    item.routes = [(item.name, _length_text(exponents, coefficients, [names[j] for j in joint_ids],
                                            item, degree))]


def _length_text(exponents, coefficients, names, item, degree) -> str:
    """The fitted polynomial as a route length, or an error where it is too long to be one."""
    from ..core.expr import MAX_EXPRESSION_CHARS

    text = polynomial_text(exponents, coefficients, names)
    if len(text) > MAX_EXPRESSION_CHARS:
        raise MujocoImportError(Diagnostic(item.where, f"the degree-{degree} polynomial fitted to "
                                           f"`{shown(item.given)}` is {len(text):,} characters "
                                           f"long, more than the {MAX_EXPRESSION_CHARS:,} a route "
                                           "length may have: lower --degree, or choose fewer "
                                           "joints", code="fit-too-long"))
    return text


def _assemble(mm, path, shown_path, joints, tendons, pose, ranges, degree, items, chain, names,
              limits, joint_ids, held_out, arms, expect, warnings, name, renamed):
    """The file's text; the written file is read back, solved and measured."""
    model = shown(shown_path or str(path))
    mechanism, notes = None, []
    link_names = {0: "base"}
    if chain is not None:
        mechanism, notes = mechanism_lines(mm, chain, names, limits)
        for i, j in enumerate(chain.joints, start=1):
            link_names[i] = names[j]
    configuration = [names[j] for j in joint_ids]
    command = [f"fingerlike import {model} --joints {','.join(map(shown, joints))} "
               f"--tendons {','.join(map(shown, tendons))}"]
    if pose:
        command.append("  --pose " + ",".join(f"{shown(k)}={v:g}" for k, v in pose.items()))
    if ranges:
        command.append("  --range " + ",".join(f"{shown(k)}={a:g}:{b:g}"
                                               for k, (a, b) in ranges.items()))
    command[-1] += f" --degree {degree}" + (" --expect" if expect else "")

    def written():
        header = _header(mm, model, command, joints, joint_ids, limits, pose, items, notes, degree,
                         renamed)
        summary = "; ".join(_tendon_summary(t, degree) for t in items)
        description = (f"Imported from the MuJoCo model {model} (MuJoCo {mm.version}) by "
                       f"fingerlike {__version__}: {summary}.")
        return network_text(header, name,
                            f"{len(items)} tendon{'s' * (len(items) > 1)} over {len(joints)} "
                            f"joint{'s' * (len(joints) > 1)} of the MuJoCo model "
                            f"{shown(_model_name(mm, path))}", description,
                            configuration, items, mechanism, link_names)

    for attempt in range(2):
        text = written()
        torques, G = _solved_G(text, mm.source.root.loc, configuration, held_out)
        refit = False
        agreement = 0.0
        for c, t in enumerate(items):
            predicted = -G[:, :, c]
            if t.kind == "fitted":
                t.errors = arm_errors(predicted, arms[:, c, :])
                continue
            scale = max(float(abs(arms[:, c, :]).max()), 1e-300)
            worst = float(abs(predicted - arms[:, c, :]).max()) / scale
            agreement = max(agreement, worst)
            if worst > EXACT_TOLERANCE and attempt == 0:  # not what it seemed: fit it
                t.kind, t.split, t.reason = "fitted", False, \
                    f"its exact form disagreed with MuJoCo by {worst:.2g} (relative)"
                import numpy as np

                _fit(mm, t, joint_ids, names, [limits[j] for j in joint_ids], degree,
                     np.random.default_rng(SEED + c))
                refit = True
        if not refit:
            break
    text = written()  # now with the figures measured on it (comments only: G is the same)
    if expect:
        text += _expect_block(torques)
    return text, agreement


WRITTEN = "the network file made"  # the name the written text is read back under


def _solved_G(text, where, configuration, poses):
    """(the network ``text``'s Torques, its G at each pose: (k, rows, columns)).

    The text is what the import writes; every model string in it has been checked, so
    a problem reading it back is a bug, reported at ``where`` (the model or the table)
    with the line of the text it is on, never at a file that does not exist.
    """
    import numpy as np
    import sympy

    from ..network.loader import load_text
    from ..network.model import build_network
    from ..solver.torques import actuator_torques

    try:
        network = build_network(load_text(text, WRITTEN), WRITTEN)
        torques = actuator_torques(network)
    except FingerlikeError as exc:
        first = exc.diagnostics[0]
        line = f" (line {first.location.line})" if first.location and first.location.line else ""
        raise MujocoImportError(Diagnostic(where, "the network file made from this does not read "
                                           f"back{line}: {first.message}; this is a bug in "
                                           "fingerlike import, please report it",
                                           code="internal")) from None
    symbols = [network.symbols[n] for n in configuration]
    function = sympy.lambdify(symbols, torques.G, "numpy", cse=True)  # shared terms: a long segment
    return torques, np.array([np.array(function(*q), dtype=float) for q in poses])


def _expect_block(torques) -> str:
    """The `expect:` block of ``torques``' G and S (those of the text written last: it
    differs from the one solved only in comments)."""
    from ..core.printing import file_syntax

    lines = ["# The tool's own G and S, written by `fingerlike import --expect`: a guard against",
             "# regressions, NOT a check of correctness (the witness of that is MuJoCo itself:",
             "# tests/interop/test_mujoco.py compares G with MuJoCo's moment arms).", "expect:", "  G:"]
    for row in torques.G.tolist():
        lines.append("    - [" + ", ".join(f'"{file_syntax(e)}"' for e in row) + "]")
    lines.append("  S: [" + ", ".join(f'"{file_syntax(e)}"' for e in torques.S) + "]")
    return "\n".join(lines) + "\n"


def _tendon_summary(t, degree) -> str:
    given = shown(t.given)
    if t.kind == "fixed":
        return f"{given} fixed (exact)"
    if t.kind == "points":
        return f"{given} via points{' with a pulley' if t.split else ''} (exact)"
    e = t.errors
    figures = f", held-out moment-arm RMS error {100 * e.rms_fraction:.2f}%" if e else ""
    return f"{given} fitted (degree {degree}{figures})"


def _header(mm, model, command, joints, joint_ids, limits, pose, items, notes, degree,
            renamed) -> list:
    """The file's comments (every model string in them :func:`shown`)."""
    lines = [f"Imported from a MuJoCo model by `fingerlike import` (fingerlike {__version__}, "
             f"MuJoCo {mm.version}):", f"  model: {model}", "  command:"]
    lines += [f"    {c}" for c in command]
    lines += [f"Names: {r}" for r in renamed]
    lines.append("Configuration: MuJoCo's joint angles (rad), over these ranges:")
    for given, j in zip(joints, joint_ids):
        low, high = limits[j]
        lines.append(f"  {shown(given)}: [{low:.6g}, {high:.6g}]")
    held = ", ".join(f"{shown(k)} = {v:g}" for k, v in pose.items())
    lines.append("Every other joint is held at 0" + (f", except {held}." if held else "."))
    lines += ["Each tendon is a force input (its tension, N) pulling from the reference; its",
              "route length is MuJoCo's tendon length L(q), so G = -dL/dq^T: MuJoCo's moment",
              "arm dL/dq (ten_J) with the opposite sign.", "Tendons:"]
    for t in items:
        lines.append(f"  {shown(t.given)} (MuJoCo `{shown(t.mujoco)}`): " + {
            "fixed": "fixed tendon, exact (its coefficients)",
            "points": "spatial, sites on a planar chain: exact via points"
                      + (", split by a divisor-2 pulley: a pulley element" if t.split else ""),
            "fitted": f"polynomial of total degree {degree}, least squares on {t.fit_poses} "
                      f"poses' lengths and moment arms ({t.reason})"}[t.kind])
        if t.errors is not None:
            lines.append(f"    {t.errors.text()}")
    lines += [f"Mechanism: {n}" for n in notes]
    return lines


# -- measured moment arms ----------------------------------------------------------

HOLD_OUT_EVERY = 5  # every 5th row of a moment-arm file measures the fit, unused by it
MIN_HELD_OUT = 5  # rows; with fewer (or too few left to fit), the error is in-sample


def import_arms(path, joints, tendons, degree: int = 3, expect: bool = False,
                shown_path: str | None = None, name: str | None = None) -> Imported:
    """A network file fitted to measured moment arms (a CSV file: :func:`moment_fit.read_arms`).

    Each tendon's ℓ(θ) is a polynomial of total degree ``degree`` fitted to its
    moment arms alone, so its constant is 0 (moment arms do not fix it; G does not
    depend on it).  Every HOLD_OUT_EVERY-th row is held out to measure the file's G
    when that leaves MIN_HELD_OUT rows and twice the equations the fit needs;
    otherwise the error is measured on the rows fitted, and says so.
    """
    from pathlib import Path

    import numpy as np

    from .moment_fit import coefficient_count, read_arms, table_header, undetermined

    _check_degree(degree)
    joints, tendons = given_names(joints, "--joints"), given_names(tendons, "--tendons")
    if not joints or not tendons:
        line, columns = table_header(path)
        raise NetworkError(Diagnostic(SourceLocation(str(path), line, 1), "give --joints (the "
                                      "angle columns) and --tendons (the tendons whose moment "
                                      "arms it has): the header's columns are "
                                      + _names(columns[:40]) + (" ..." if len(columns) > 40 else ""),
                                      code="no-joints"))
    table = shown(shown_path or str(path))
    data = read_arms(path, joints, tendons)
    header = SourceLocation(data.path, data.header_line, 1)
    made, renamed = network_names([(g, "joint", header) for g in joints]
                                  + [(t, "tendon", header) for t in tendons])
    configuration, inputs = made[:len(joints)], made[len(joints):]
    k, n = data.angles.shape
    unknowns = coefficient_count(n, degree) - 1
    if k * n < unknowns:
        raise NetworkError(Diagnostic(header,
                                      f"only {k} data row{'s' * (k != 1)}: a degree-{degree} fit "
                                      f"over {n} joint{'s' * (n != 1)} has {unknowns} coefficients "
                                      f"and each row gives {n} moment arm{'s' * (n != 1)}; give "
                                      f"at least {-(-unknowns // n)} rows or lower --degree",
                                      code="too-few-rows"))
    rows = np.arange(k)
    held = rows[HOLD_OUT_EVERY - 1::HOLD_OUT_EVERY]
    used = np.setdiff1d(rows, held)
    sample = "held-out rows"
    if len(held) < MIN_HELD_OUT or len(used) * n < 2 * unknowns:
        held = used = rows
        sample = "rows, in-sample (too few rows to hold some out)"
    _check_fit_size(data, len(used), n, degree, sample == "held-out rows")
    warnings = []
    free = undetermined(data.angles[used], np.zeros((len(used), n)), degree)
    if free:
        warnings.append(Diagnostic(header, f"the rows leave {free} combination{'s' * (free > 1)} "
                                   f"of the degree-{degree} coefficients undetermined (joints "
                                   "moved one at a time leave some cross terms free): the fit is "
                                   "the least-squares one of least norm; lower --degree, or add "
                                   "rows that move several joints at once", "warning",
                                   "undetermined"))
    items = []
    for c, (given, input_name) in enumerate(zip(tendons, inputs)):
        exponents, coefficients = fit(data.angles[used], None, data.arms[used, c, :], degree)
        item = TendonImport(input_name, given, "", c, label=f"{shown(given)} (measured moment arms)",
                            reason=f"degree {degree} on the moment arms of {counted(len(used), 'row')}",
                            fit_poses=len(used), where=header)
        item.routes = [(input_name, _length_text(exponents, coefficients, configuration, item,
                                                 degree))]
        items.append(item)
    stem = Path(str(path)).stem
    name = identifier(name or stem)
    command = (f"fingerlike import {table} --joints {','.join(map(shown, joints))} --tendons "
               f"{','.join(map(shown, tendons))} --degree {degree}" + (" --expect" if expect else ""))

    def written():
        lines = _arms_header(data, table, command, joints, tendons, items, degree,
                             held if sample == "held-out rows" else None, renamed)
        summary = "; ".join(f"{shown(t.given)} degree {degree}, moment-arm RMS error "
                            f"{100 * t.errors.rms_fraction:.2f}%" for t in items if t.errors)
        description = (f"Fitted to the measured moment arms of {table} ({counted(k, 'row')}) by fingerlike "
                       f"{__version__}" + (f": {summary} ({sample.split(' (')[0]})." if summary
                                           else "."))
        title = (f"{len(items)} tendon{'s' * (len(items) > 1)} over {n} joint{'s' * (n > 1)} "
                 f"fitted to measured moment arms ({shown(stem)})")
        return network_text(lines, name, title, description, configuration, items, None,
                            {0: "base"})

    torques, G = _solved_G(written(), header, configuration, data.angles[held])
    for c, item in enumerate(items):
        item.errors = arm_errors(-G[:, :, c], data.arms[held, c, :], sample)
    text = written()
    if expect:
        text += _expect_block(torques)
    return Imported(text, name, items, 0.0, warnings, renamed)


def _check_fit_size(data, used: int, n: int, degree: int, holding_out: bool) -> None:
    """A located error when fitting ``used`` rows would pass MAX_DESIGN_ENTRIES: at the first
    row past the most that fit, saying how many rows, or which degree, would."""
    from .moment_fit import MAX_DESIGN_ENTRIES, coefficient_count, design_entries, most_rows

    entries = design_entries(used, n, degree, lengths=False)
    if entries <= MAX_DESIGN_ENTRIES:
        return
    fitted = most_rows(n, degree, lengths=False)  # rows the fit may use
    rows = fitted  # rows of the file that give that many fitted ones
    if holding_out:
        rows = fitted * HOLD_OUT_EVERY // (HOLD_OUT_EVERY - 1) + 1
        while rows - rows // HOLD_OUT_EVERY > fitted:
            rows -= 1
    lower = next((d for d in range(degree - 1, 0, -1)
                  if design_entries(used, n, d, lengths=False) <= MAX_DESIGN_ENTRIES), None)
    how = f"give at most {rows} rows" if rows >= 1 else "fit fewer joints at once"
    if lower:
        how += f", or lower --degree (degree {lower} fits every row)"
    raise NetworkError(Diagnostic(
        SourceLocation(data.path, data.lines[min(rows, len(data.lines) - 1)], 1),
        f"too many rows to fit: a degree-{degree} fit over {n} joint{'s' * (n != 1)} has "
        f"{coefficient_count(n, degree) - 1} coefficients, and the {used} rows it would use "
        f"({n} moment arm{'s' * (n != 1)} each) make a least-squares matrix of {entries:,} "
        f"entries, more than the {MAX_DESIGN_ENTRIES:,} fingerlike fits (its memory and time "
        f"grow with it); this is the first row past the {rows} that fit: {how}",
        code="fit-too-large"))


def _arms_header(data, table, command, joints, tendons, items, degree, held, renamed) -> list:
    from .moment_fit import arm_column

    k = len(data.lines)
    lines = [f"Fitted to measured moment arms by `fingerlike import` (fingerlike {__version__}):",
             f"  file: {table} ({counted(k, 'row')}, "
             + (f"line {data.lines[0]})" if k == 1 else f"lines {data.lines[0]}-{data.lines[-1]})"),
             "  command:",
             f"    {command}", *[f"Names: {r}" for r in renamed],
             "Configuration: the file's joint angles (rad), measured over:"]
    for i, joint in enumerate(joints):
        lines.append(f"  {shown(joint)}: [{data.angles[:, i].min():.6g}, "
                     f"{data.angles[:, i].max():.6g}]")
    if held is not None:  # which rows measure the fit: the fit never saw them
        shown_lines = [str(data.lines[r]) for r in held]
        if len(shown_lines) > 12:
            shown_lines = shown_lines[:10] + ["...", shown_lines[-1]]
        lines.append(f"Held out (never fitted, they measure the fit): every {HOLD_OUT_EVERY}th data "
                     f"row, {len(held)} rows, lines {', '.join(shown_lines)}")
    lines += ["Each tendon is a force input (its tension, N) pulling from the reference. Its",
              f"route length l(theta) is a polynomial of total degree {degree}, fitted by least",
              "squares to the file's moment arms r = dL/dtheta (m; MuJoCo's sign: positive where",
              "the tendon lengthens as the joint turns), so G = -r^T. Moment arms do not fix the",
              "constant of l: it is 0 (G does not depend on it), l is the length change from",
              "theta = 0.", "Tendons:"]
    for t in items:
        columns = ", ".join(shown(arm_column(t.given, j, joints)) for j in joints)
        lines.append(f"  {shown(t.given)} (column{'s' * (len(joints) > 1)} {columns}): polynomial of total "
                     f"degree {degree}, least squares on the moment arms of "
                     f"{counted(t.fit_poses, 'row')}")
        if t.errors is not None:
            lines.append(f"    {t.errors.text()}")
    return lines


# -- the command line's lists ---------------------------------------------------------

def parse_names(text, option: str) -> list:
    """``"a,b"`` -> ["a", "b"] (a list passes through)."""
    if not isinstance(text, str):
        return list(text)
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise UsageError(f"{option} names nothing", option)
    return names


def parse_pose(text) -> dict:
    """``"wrist=0.2,mcp3=pi/6"`` -> {name: float} (a mapping passes through)."""
    from ..core.numeric import _real_number, key_values

    if text is None or not isinstance(text, str):
        return {k: float(v) for k, v in (text or {}).items()}
    return {name: float(_real_number(value, "--pose", f"the value of `{name}`",
                                     f"the value of `{name}` must be a real number"))
            for name, value in key_values(text)}


def parse_joint_ranges(text) -> dict:
    """``"q1=-1:0"`` -> {name: (low, high)} (a mapping passes through)."""
    from ..core.numeric import AssignmentError, key_values, parse_interval

    if text is None or not isinstance(text, str):
        return {k: (float(a), float(b)) for k, (a, b) in (text or {}).items()}
    found = {}
    for name, interval in key_values(text, "name=low:high"):
        try:
            found[name] = parse_interval(name, interval)
        except AssignmentError as exc:
            exc.option = "--range"
            raise
    return found
