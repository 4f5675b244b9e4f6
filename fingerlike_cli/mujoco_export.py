"""`fingerlike export --mjcf`: a network with a mechanism and via-point routes as a MuJoCo model.

What MuJoCo can express, one to one:

* the `mechanism:` chain (relative angles): nested bodies, a hinge about z per link
  (its `range`), the link's mass, centre of mass and inertia, gravity;
* a route's points: sites on the base (the world body) or on the links; a joint
  pulley: a cylinder geom of its radius on the joint, wrapped by the tendon on the
  side of a `sidesite` placed at the middle of the arc (MuJoCo's cylinder wrap is
  tangent, arc, tangent, as :mod:`via_points` computes it);
* each input u: a force branch from the reference, ``value: u``, pulling one
  spatial tendon, and a motor on that tendon with gear −1 (its control is the
  tendon's tension; MuJoCo's generalized force ten_Jᵀ·(−u) = −(∂ℓ/∂θ)ᵀu = G u);
* a pulley element whose axle is the node the force pulls: a ``<pulley divisor="2">``
  split of that tendon into its two routes' branches after their shared points
  (MuJoCo's length ℓ₀ + (ℓ_a + ℓ_b)/2 is the average of the two routes).

Anything else is an :class:`MjcfExportError` naming the branch and why: a spring
(MuJoCo's tendon stiffness acts on a whole tendon, not on a piece in series with
it), a controlled source (MuJoCo's actuators are driven by their own controls),
a force that is not one input, a route without points, absolute angles.
"""

from __future__ import annotations

import math

from .errors import Diagnostic, FingerlikeError


class MjcfExportError(FingerlikeError):
    """The network has something a MuJoCo model cannot express (exit code 1)."""

    def __init__(self, loc, message: str):
        super().__init__(Diagnostic(loc, message, code="mjcf"))


def _number(expr, values, loc, what) -> float:
    value = expr.xreplace(values) if hasattr(expr, "xreplace") else expr
    if getattr(value, "free_symbols", None):
        names = ", ".join(sorted(s.name for s in value.free_symbols))
        raise MjcfExportError(loc, f"{what} needs a value for {names}: a MuJoCo model is numbers")
    return float(value)


def _f(value: float) -> str:
    return repr(float(value))


def _check_branches(network) -> dict:
    """input name -> its force branch; an error for a branch MuJoCo cannot express."""
    forces = {}
    inputs = set(network.inputs)
    for b in network.branches:
        law = b.law
        if b.type == "spring":
            raise MjcfExportError(b.loc, f"branch `{b.name}` is a spring: MuJoCo's tendon "
                                  "stiffness acts on a whole tendon, not on a piece in series "
                                  "with it, so the model cannot express it")
        if b.type == "law":
            raise MjcfExportError(b.loc, f"branch `{b.name}` has a general law, which MuJoCo's "
                                  "tendons and actuators cannot express")
        if b.pulley is not None:  # a side of a pulley element: see the routes
            continue
        if law.references - {b.name}:
            raise MjcfExportError(b.loc, f"branch `{b.name}` is a controlled source (its value "
                                  "uses another branch's x or f): MuJoCo's actuators are driven "
                                  "by their own controls only")
        if b.type == "force":
            names = [getattr(u, "name", str(u)) for u in law.phi]
            gain = list(law.phi.values())[0] / law.lam.get(b.name, 1) if len(names) == 1 else None
            if len(names) != 1 or names[0] not in inputs or law.mu != 0 or gain not in (1, -1):
                raise MjcfExportError(b.loc, f"branch `{b.name}`: a force MuJoCo can drive is "
                                      "exactly one input (`value: F1`), pulled by one motor")
            forces.setdefault(names[0], b)
    return forces


def mjcf_text(network) -> str:
    """The MJCF model of ``network`` (see the module docstring)."""
    from .via_points import JointPulley

    mech = network.mechanism
    where = network.geometry_loc or None
    if mech is None:
        raise MjcfExportError(where, "a MuJoCo model needs the network's `mechanism:` section "
                              "(its bodies and joints)")
    if mech.angles != "relative":
        raise MjcfExportError(mech.loc, "MuJoCo's hinges measure relative angles: write the "
                              "mechanism with `angles: relative`")
    values = {network.symbols[p.name]: p.value for p in network.parameters if p.value is not None}
    forces = _check_branches(network)
    for r in network.routes:
        if not r.points:
            raise MjcfExportError(r.loc, f"route `{r.name}` gives a length, not points: MuJoCo "
                                  "derives a tendon's length from sites on its bodies")
    sites, geoms = {}, {}  # (body, x, y) -> name; (joint, radius, turn) -> (geom, side site)
    tendons = []
    for u in network.inputs:
        force = forces.get(u)
        if force is None:
            raise MjcfExportError(where, f"the input `{u}` drives no force branch")
        mine = [r for r in network.routes if r.branches[0] == force.name]
        if len(mine) == 1:
            tendons.append((u, [mine[0].points]))
        elif len(mine) == 2 and _split(network, force, mine):
            a, b = (r.points for r in mine)
            shared = 0
            while shared < min(len(a), len(b)) - 1 and _same(a[shared], b[shared]):
                shared += 1
            while shared and isinstance(a[shared - 1], JointPulley):
                shared -= 1  # split at a shared point (anywhere along the shared part: the
                # length ℓ₀ + (ℓ_a + ℓ_b)/2 is the same)
            if shared == 0:
                raise MjcfExportError(mine[0].loc, f"routes `{mine[0].name}` and `{mine[1].name}` "
                                      "split at a pulley element but share no first point")
            hood = a[shared - 1]
            tendons.append((u, [a[:shared], (hood,) + a[shared:], (hood,) + b[shared:]]))
        else:
            found = ", ".join(f"`{r.name}`" for r in mine) or "none"
            raise MjcfExportError(force.loc, f"the force `{force.name}` starts the routes {found}: "
                                  "a MuJoCo tendon is one route, or two split by a pulley "
                                  "element round the node it pulls")
    lengths = [_number(link.length, values, link.loc, "a link's length") for link in mech.links]
    body_lines = _bodies(network, mech, values, lengths, tendons, sites, geoms)
    out = [f'<mujoco model="{network.name}">',
           "  <!-- written by `fingerlike export --mjcf`: the mechanism's chain in the x-y plane,"
           " hinges about z; each motor's control is its tendon's tension (N) -->",
           '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
           f'  <option gravity="{_f(_number(mech.gravity[0], values, mech.loc, "gravity"))} '
           f'{_f(_number(mech.gravity[1], values, mech.loc, "gravity"))} 0"/>',
           "  <worldbody>", *body_lines, "  </worldbody>", "  <tendon>"]
    for u, branches in tendons:
        out.append(f'    <spatial name="{u}" width="0.0005">')
        for k, items in enumerate(branches):
            if k:
                out.append('      <pulley divisor="2"/>')
            for item in items:
                if isinstance(item, JointPulley):
                    geom, side = geoms[_pulley_key(item, values)]
                    out.append(f'      <geom geom="{geom}" sidesite="{side}"/>')
                else:
                    out.append(f'      <site site="{sites[_key(item, values)]}"/>')
        out.append("    </spatial>")
    out += ["  </tendon>", "  <actuator>"]
    out += [f'    <motor name="{u}" tendon="{u}" gear="-1"/>' for u, _ in tendons]
    out += ["  </actuator>", "</mujoco>"]
    return "\n".join(out) + "\n"


def _split(network, force, routes) -> bool:
    sides = {network.branch(r.branches[1]).pulley for r in routes if len(r.branches) == 2}
    axle = force.between[1] if force.between[0] == network.reference else force.between[0]
    return len(sides) == 1 and None not in sides and all(
        axle in r.nodes[1:2] for r in routes)


def _same(p, q) -> bool:
    return type(p) is type(q) and p.__dict__.keys() == q.__dict__.keys() and all(
        getattr(p, k) == getattr(q, k) for k in p.__dict__ if k != "loc")


def _key(point, values):
    return (point.body, *(float(c.xreplace(values)) for c in point.at))


def _pulley_key(pulley, values):
    return (pulley.joint, float(pulley.radius.xreplace(values)), pulley.turn)


def _bodies(network, mech, values, lengths, tendons, sites, geoms) -> list:
    from .via_points import ViaPoint

    per_body = {k: [] for k in range(len(mech.links) + 1)}
    for u, branches in tendons:
        for items in branches:
            for i, item in enumerate(items):
                if isinstance(item, ViaPoint):
                    key = _key(item, values)
                    if key not in sites:
                        sites[key] = f"s{len(sites)}"
                        per_body[item.body].append(
                            f'<site name="{sites[key]}" pos="{_f(key[1])} {_f(key[2])} 0" '
                            'size="0.0008"/>')
                elif _pulley_key(item, values) not in geoms:
                    before, after = items[i - 1], items[i + 1]
                    per_body[item.joint - 1].extend(
                        _pulley_lines(network, mech, values, lengths, item, before, after, geoms))
    lines, indent = [], "    "
    per_body[0] = [indent + line for line in per_body[0]]
    lines += per_body[0]
    base = _number(mech.base_angle, values, mech.loc, "the base angle")
    for i, link in enumerate(mech.links, start=1):
        pad = indent + "  " * (i - 1)
        pos = "0 0 0" if i == 1 else f"{_f(lengths[i - 2])} 0 0"
        turn = f' euler="0 0 {_f(base)}"' if i == 1 and base else ""
        lines.append(f'{pad}<body name="{link.name or link.joint}" pos="{pos}"{turn}>')
        limits = ""
        if link.range is not None:
            low, high = (float(v) for v in link.range)
            limits = f' range="{_f(low)} {_f(high)}"'
        lines.append(f'{pad}  <joint name="{link.joint}" type="hinge" axis="0 0 1"{limits}/>')
        mass = _number(link.mass, values, link.loc, "a link's mass")
        com = _number(link.com, values, link.loc, "a link's com")
        inertia = max(_number(link.inertia, values, link.loc, "a link's inertia"), 1e-12)
        lines.append(f'{pad}  <inertial pos="{_f(com)} 0 0" mass="{_f(mass)}" '
                     f'diaginertia="{_f(inertia)} {_f(inertia)} {_f(inertia)}"/>')
        lines.append(f'{pad}  <geom type="capsule" fromto="0 0 0 {_f(lengths[i - 1])} 0 0" '
                     'size="0.002" contype="0" conaffinity="0"/>')
        lines += [f"{pad}  {line}" for line in per_body[i]]
    for i in range(len(mech.links), 0, -1):
        lines.append(f'{indent + "  " * (i - 1)}</body>')
    return lines


def _pulley_lines(network, mech, values, lengths, pulley, before, after, geoms) -> list:
    """A cylinder on the joint, in the frame of the body before it, and its side site."""
    j = pulley.joint
    centre = lengths[j - 2] if j > 1 else 0.0
    radius = _number(pulley.radius, values, pulley.loc, "a pulley's radius")
    first, second, turn = before, after, pulley.turn
    if before.body == j:  # walking towards the base: mirror
        first, second, turn = after, before, -turn
    link = mech.links[j - 1]
    low, high = (float(v) for v in link.range) if link.range is not None else (0.0, 0.0)
    mid = (low + high) / 2
    px, py = (float(c.xreplace(values)) for c in first.at)
    qx, qy = (float(c.xreplace(values)) for c in second.at)
    a = math.atan2(py, px - centre)
    b = math.atan2(qy, qx) + mid + (float(mech.base_angle.xreplace(values)) if j == 1 else 0.0)
    sweep = (b - a) % (2 * math.pi) if turn > 0 else -((a - b) % (2 * math.pi))
    middle = a + sweep / 2
    name = f"pulley{len(geoms)}_{link.joint}"
    geoms[_pulley_key(pulley, values)] = (name, f"{name}_side")
    side = 2.0 * radius
    return [f'<geom name="{name}" type="cylinder" pos="{_f(centre)} 0 0" size="{_f(radius)} '
            f'0.002" contype="0" conaffinity="0" rgba=".3 .9 .3 .4"/>',
            f'<site name="{name}_side" pos="{_f(centre + side * math.cos(middle))} '
            f'{_f(side * math.sin(middle))} 0" size="0.0005"/>']


def mjcf_files(network) -> dict:
    """``{NAME.xml: bytes}``: the model, checked by MuJoCo when it is installed."""
    text = mjcf_text(network)
    try:
        import mujoco
    except ImportError:
        mujoco = None
    if mujoco is not None:
        try:
            mujoco.MjModel.from_xml_string(text)
        except ValueError as exc:  # pragma: no cover - a bug here, said as such
            raise RuntimeError(f"the MJCF written for {network.name} does not load: {exc}") from None
    return {f"{network.name}.xml": text.encode("utf-8")}
