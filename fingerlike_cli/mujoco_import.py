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

:func:`import_arms` writes the same form from measured moment arms instead (a CSV
file, :func:`moment_fit.read_arms`): each tendon a polynomial fitted to its moment
arms alone, measured on held-out rows; it needs no MuJoCo.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from . import __version__
from .errors import Diagnostic, FingerlikeError, NetworkError, SourceLocation, UsageError
from .moment_fit import ArmErrors, arm_errors, find_jump, fit, polynomial_text

SEED = 20240611  # poses are drawn the same way on every run: the file is reproducible
HELD_OUT = 200  # poses for the figures (never used in the fit)
EXACT_TOLERANCE = 1e-9  # relative, for the exact forms
PLANAR_TOLERANCE = 1e-9  # parallel axes, joints in a line, sites in a plane (m, rad)
APPROXIMATE_AXES = 0.35  # rad: a fitted network still gets an approximate mechanism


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


@dataclass
class Imported:
    """What :func:`import_model` made: the file's text and what to tell the user."""

    text: str
    name: str
    tendons: list
    exact_agreement: float  # largest relative G error of the exact tendons (0 if none)
    warnings: list

    @property
    def report(self) -> list:
        """Lines for the user: how each tendon was imported, and how well it agrees."""
        lines = []
        for t in self.tendons:
            if t.kind == "fitted":
                lines.append(f"{t.given}: fitted ({t.reason}); {t.errors.text()}")
            else:
                lines.append(f"{t.given}: exact ({'fixed tendon' if t.kind == 'fixed' else 'via points'}"
                             f"{', a pulley element' if t.split else ''})")
        if any(t.kind != "fitted" for t in self.tendons):
            lines.append(f"exact tendons: G agrees with MuJoCo's moment arms to "
                         f"{self.exact_agreement:.1e} (relative, on {HELD_OUT} poses)")
        return lines + [f"warning: {w}" for w in self.warnings]


def identifier(text: str) -> str:
    name = re.sub(r"\W", "_", text, flags=re.A)
    return name if re.match(r"[A-Za-z_]", name) else f"_{name}"


def _float(value: float) -> str:
    """12 significant figures, in plain decimals as the rest of the file writes them."""
    import numpy as np

    text = np.format_float_positional(float(value), precision=12, unique=True,
                                      fractional=False, trim="0")
    return text + "0" if text.endswith(".") else text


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


def _link_of(mm, body: int, chain_joints) -> int:
    """0 for the base, i for link i: the deepest chosen joint at or above ``body``."""
    m = mm.model
    bodies = {int(m.jnt_bodyid[j]): i + 1 for i, j in enumerate(chain_joints)}
    while body > 0:
        if body in bodies:
            return bodies[body]
        body = int(m.body_parentid[body])
    return 0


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
    lengths.append(_tip_length(mm, order, origin, x, y, anchors[-1]))
    return Chain(order, origin, x, y, z, anchors, lengths, exact, reason), ""


def _tip_length(mm, order, origin, x, y, anchor) -> float:
    """The last link's length: to its farthest site or body origin (it only draws)."""
    import numpy as np

    m, d = mm.model, mm.data
    far = 0.0
    for s in range(m.nsite):
        if _link_of(mm, int(m.site_bodyid[s]), order) == len(order):
            far = max(far, float(np.linalg.norm(d.site_xpos[s] - anchor)))
    for b in range(1, m.nbody):
        if _link_of(mm, b, order) == len(order):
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
        bodies = [b for b in range(1, m.nbody) if _link_of(mm, b, chain.joints) == i]
        masses = np.array([float(m.body_mass[b]) for b in bodies])
        total = float(masses.sum())
        if total <= 0:
            raise MujocoImportError(f"the bodies moved by `{mm.joint_names[j]}` have no mass: the "
                               "mechanism needs one")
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
                     f"range: [{_float(low)}, {_float(high)}]}}")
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
            link = _link_of(mm, int(mm.model.site_bodyid[s]), chain.joints)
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
        label = _quoted(t.label or f"{t.given} (MuJoCo tendon {t.mujoco})")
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
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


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
    ``name``: the network's (default: the model file's name).
    """
    import numpy as np

    from .mujoco_model import MujocoModel

    joints, tendons = _chosen(joints, tendons, degree)
    pose, ranges = parse_pose(pose), parse_joint_ranges(ranges)
    mm = MujocoModel(path)
    joint_ids = [mm.joint(j) for j in joints]
    for held in pose:
        mm.joint(held)
        if held in joints:
            raise UsageError(f"`{held}` is a chosen joint; --pose holds the others", "--pose")
    for j in ranges:
        if j not in joints:
            raise UsageError(f"--range names `{j}`, which is not one of --joints", "--range")
    mm.hold(pose)
    names, limits, warnings = {}, {}, []
    for given, j in zip(joints, joint_ids):
        names[j] = identifier(given)
        limit = ranges.get(given) or mm.joint_range(j)
        if limit is None:
            if not mm.is_hinge(j):
                raise UsageError(f"the slide joint `{given}` has no range in the model: give "
                                 "one with --range", "--range")
            limit = (-math.pi, math.pi)
            warnings.append(f"joint `{given}` is unlimited in the model: its range is taken "
                            "as [-pi, pi] (--range to change it)")
        limits[j] = tuple(float(v) for v in limit)
    if len(set(names.values())) < len(names) or len(set(tendons)) < len(tendons):
        raise UsageError("a joint or tendon is named twice", "--joints")
    items = []
    for given in tendons:
        t = mm.tendon(given)
        items.append(TendonImport(identifier(given), given, mm.tendon_names[t] or f"#{t}", t))
    taken = set(names.values())
    for item in items:
        if item.name in taken:
            raise UsageError(f"the tendon `{item.given}` has the name of a joint", "--tendons")
        taken.add(item.name)
    chain, chain_reason = planar_chain(mm, joint_ids)
    for item in items:
        _classify(mm, item, chain, chain_reason, joint_ids, names, pose)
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
                                warnings, name)
    return Imported(text, name, items, agreement, warnings)


def _chosen(joints, tendons, degree) -> tuple:
    joints, tendons = parse_names(joints, "--joints"), parse_names(tendons, "--tendons")
    if degree < 1 or degree > 6:
        raise UsageError(f"--degree must be 1 to 6, not {degree}", "--degree")
    if not joints or not tendons:
        raise UsageError("give at least one joint and one tendon", "--joints")
    return joints, tendons


def _model_name(mm, path) -> str:
    from pathlib import Path

    return Path(str(path)).stem


def _classify(mm, item, chain, chain_reason, joint_ids, names, pose):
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
    item.kind, item.split = "points", len(routes) == 2
    suffixes = ["_a", "_b"] if item.split else [""]
    item.routes = [(item.name + s, r) for s, r in zip(suffixes, routes)]


def _fit(mm, item, joint_ids, names, order, degree, rng):
    from .moment_fit import monomials

    terms = len(monomials(len(joint_ids), degree))
    count = max(15 * terms, 150)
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
        raise MujocoImportError(f"the tendon `{item.given}` ({item.mujoco}) is not smooth over the "
                           f"joints' ranges: its path jumps as `{names[joint_ids[j]]}` moves "
                           f"from {before[j]:.4g} to {after[j]:.4g} rad, near {at} (it flips "
                           "to the other side of a wrapping geom), so no polynomial fits it; "
                           "narrow the range with --range NAME=LOW:HIGH, or hold a joint with "
                           "--pose")
    item.fit_poses = count
    item.routes = [(item.name, polynomial_text(exponents, coefficients,
                                               [names[j] for j in joint_ids]))]


def _assemble(mm, path, shown_path, joints, tendons, pose, ranges, degree, items, chain, names,
              limits, joint_ids, held_out, arms, expect, warnings, name):
    """The file's text; the written file is read back, solved and measured."""
    shown = shown_path or str(path)
    mechanism, notes = None, []
    link_names = {0: "base"}
    if chain is not None:
        mechanism, notes = mechanism_lines(mm, chain, names, limits)
        for i, j in enumerate(chain.joints, start=1):
            link_names[i] = names[j]
    configuration = [names[j] for j in joint_ids]
    command = [f"fingerlike import {shown} --joints {','.join(joints)} --tendons {','.join(tendons)}"]
    if pose:
        command.append("  --pose " + ",".join(f"{k}={v:g}" for k, v in pose.items()))
    if ranges:
        command.append("  --range " + ",".join(f"{k}={a:g}:{b:g}" for k, (a, b) in ranges.items()))
    command[-1] += f" --degree {degree}" + (" --expect" if expect else "")
    def written():
        header = _header(mm, shown, command, joints, joint_ids, limits, pose, items, notes, degree)
        summary = "; ".join(_tendon_summary(t, degree) for t in items)
        description = (f"Imported from the MuJoCo model {shown} (MuJoCo {mm.version}) by "
                       f"fingerlike {__version__}: {summary}.")
        return network_text(header, name,
                            f"{len(items)} tendon{'s' * (len(items) > 1)} over {len(joints)} "
                            f"joint{'s' * (len(joints) > 1)} of the MuJoCo model "
                            f"{_model_name(mm, path)}", description,
                            configuration, items, mechanism, link_names)

    for attempt in range(2):
        text = written()
        torques, G = _solved_G(text, shown, configuration, held_out)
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


def _solved_G(text, shown, configuration, poses):
    """(the network ``text``'s Torques, its G at each pose: (k, rows, columns))."""
    import numpy as np
    import sympy

    from .loader import load_text
    from .model import build_network
    from .torques import actuator_torques

    network = build_network(load_text(text, shown + " (imported)"), shown + " (imported)")
    torques = actuator_torques(network)
    symbols = [network.symbols[n] for n in configuration]
    function = sympy.lambdify(symbols, torques.G, "numpy")
    return torques, np.array([np.array(function(*q), dtype=float) for q in poses])


def _expect_block(torques) -> str:
    """The `expect:` block of ``torques``' G and S (those of the text written last: it
    differs from the one solved only in comments)."""
    from .printing import file_syntax

    lines = ["# The tool's own G and S, written by `fingerlike import --expect`: a guard against",
             "# regressions, NOT a check of correctness (the witness of that is MuJoCo itself:",
             "# tests/test_mujoco.py compares G with MuJoCo's moment arms).", "expect:", "  G:"]
    for row in torques.G.tolist():
        lines.append("    - [" + ", ".join(f'"{file_syntax(e)}"' for e in row) + "]")
    lines.append("  S: [" + ", ".join(f'"{file_syntax(e)}"' for e in torques.S) + "]")
    return "\n".join(lines) + "\n"


def _tendon_summary(t, degree) -> str:
    if t.kind == "fixed":
        return f"{t.given} fixed (exact)"
    if t.kind == "points":
        return f"{t.given} via points{' with a pulley' if t.split else ''} (exact)"
    e = t.errors
    figures = f", held-out moment-arm RMS error {100 * e.rms_fraction:.2f}%" if e else ""
    return f"{t.given} fitted (degree {degree}{figures})"


def _header(mm, shown, command, joints, joint_ids, limits, pose, items, notes, degree) -> list:
    lines = [f"Imported from a MuJoCo model by `fingerlike import` (fingerlike {__version__}, "
             f"MuJoCo {mm.version}):", f"  model: {shown}", "  command:"]
    lines += [f"    {c}" for c in command]
    lines.append("Configuration: MuJoCo's joint angles (rad), over these ranges:")
    for given, j in zip(joints, joint_ids):
        low, high = limits[j]
        lines.append(f"  {given}: [{low:.6g}, {high:.6g}]")
    held = ", ".join(f"{k} = {v:g}" for k, v in pose.items())
    lines.append("Every other joint is held at 0" + (f", except {held}." if held else "."))
    lines += ["Each tendon is a force input (its tension, N) pulling from the reference; its",
              "route length is MuJoCo's tendon length L(q), so G = -dL/dq^T: MuJoCo's moment",
              "arm dL/dq (ten_J) with the opposite sign.", "Tendons:"]
    for t in items:
        lines.append(f"  {t.given} (MuJoCo `{t.mujoco}`): " + {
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

    from .moment_fit import coefficient_count, read_arms, undetermined

    joints, tendons = _chosen(joints, tendons, degree)
    configuration, inputs = [identifier(j) for j in joints], [identifier(t) for t in tendons]
    if len(set(configuration + inputs)) < len(joints) + len(tendons):
        raise UsageError("a joint or tendon is named twice (or a tendon like a joint)", "--joints")
    shown = shown_path or str(path)
    data = read_arms(path, joints, tendons)
    k, n = data.angles.shape
    unknowns = coefficient_count(n, degree) - 1
    if k * n < unknowns:
        raise NetworkError(Diagnostic(SourceLocation(data.path, data.header_line, 1),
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
        warnings.append(f"the rows leave {free} combination{'s' * (free > 1)} of the "
                        f"degree-{degree} coefficients undetermined (joints moved one at a time "
                        "leave some cross terms free): the fit is the least-squares one of least "
                        "norm; lower --degree, or add rows that move several joints at once")
    items = []
    for c, (given, input_name) in enumerate(zip(tendons, inputs)):
        exponents, coefficients = fit(data.angles[used], None, data.arms[used, c, :], degree)
        item = TendonImport(input_name, given, "", c, label=f"{given} (measured moment arms)",
                            reason=f"degree {degree} on {len(used)} rows' moment arms",
                            fit_poses=len(used))
        item.routes = [(input_name, polynomial_text(exponents, coefficients, configuration))]
        items.append(item)
    stem = Path(shown).stem
    name = identifier(name or stem)
    command = (f"fingerlike import {shown} --joints {','.join(joints)} --tendons "
               f"{','.join(tendons)} --degree {degree}" + (" --expect" if expect else ""))

    def written():
        header = _arms_header(data, shown, command, joints, tendons, items, degree,
                              held if sample == "held-out rows" else None)
        summary = "; ".join(f"{t.given} degree {degree}, moment-arm RMS error "
                            f"{100 * t.errors.rms_fraction:.2f}%" for t in items if t.errors)
        description = (f"Fitted to the measured moment arms of {shown} ({k} rows) by fingerlike "
                       f"{__version__}" + (f": {summary} ({sample.split(' (')[0]})." if summary
                                           else "."))
        title = (f"{len(items)} tendon{'s' * (len(items) > 1)} over {n} joint{'s' * (n > 1)} "
                 f"fitted to measured moment arms ({stem})")
        return network_text(header, name, title, description, configuration, items, None,
                            {0: "base"})

    torques, G = _solved_G(written(), shown, configuration, data.angles[held])
    for c, item in enumerate(items):
        item.errors = arm_errors(-G[:, :, c], data.arms[held, c, :], sample)
    text = written()
    if expect:
        text += _expect_block(torques)
    return Imported(text, name, items, 0.0, warnings)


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


def _arms_header(data, shown, command, joints, tendons, items, degree, held) -> list:
    from .moment_fit import arm_column

    k = len(data.lines)
    lines = [f"Fitted to measured moment arms by `fingerlike import` (fingerlike {__version__}):",
             f"  file: {shown} ({k} rows, lines {data.lines[0]}-{data.lines[-1]})", "  command:",
             f"    {command}", "Configuration: the file's joint angles (rad), measured over:"]
    for i, joint in enumerate(joints):
        lines.append(f"  {joint}: [{data.angles[:, i].min():.6g}, {data.angles[:, i].max():.6g}]")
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
        columns = ", ".join(arm_column(t.given, j, joints) for j in joints)
        lines.append(f"  {t.given} (column{'s' * (len(joints) > 1)} {columns}): polynomial of total "
                     f"degree {degree}, least squares on {t.fit_poses} rows' moment arms")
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
    from .numeric import _real_number, key_values

    if text is None or not isinstance(text, str):
        return {k: float(v) for k, v in (text or {}).items()}
    return {name: float(_real_number(value, "--pose", f"the value of `{name}`",
                                     f"the value of `{name}` must be a real number"))
            for name, value in key_values(text)}


def parse_joint_ranges(text) -> dict:
    """``"q1=-1:0"`` -> {name: (low, high)} (a mapping passes through)."""
    from .numeric import AssignmentError, key_values, parse_interval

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
