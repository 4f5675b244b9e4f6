"""A route's length from points on the mechanism: via points and joint pulleys.

Where a network file has a `mechanism:` section (a planar serial chain), a route may
give its path as points fixed to the base or to a link, as MuJoCo sites and OpenSim
path points are, with circular pulleys centred on the joints between them.  ℓ(θ) is
derived exactly from the chain's forward kinematics (the conventions of
:mod:`mechanics`: body 0 is the base, in the world frame; body i is link i, its
frame at its joint with x along the link):

* between consecutive points, the straight distance sqrt(Δx² + Δy²), computed in
  the frame of the nearer-to-base body, so only the joints between them appear;
* round a pulley of radius r centred on joint j, between a point P on the body
  before the joint and a point Q on the body after it, the two tangents and the
  arc: sqrt(d_P² − r²) + sqrt(d_Q² − r²) + r·w, where the wrap angle w is the
  joint's relative angle plus constants (counterclockwise) or minus it
  (clockwise).  P and Q are fixed in the two bodies, so the tangent lengths are
  constants and dℓ/dq_j = ±r exactly: the memo's constant moment arm (section 4).

A link-fixed via point off the joint axis gives the "variable moment arm" of
section 4.3.  Which turn of the arc the tendon makes (w modulo 2π) is decided at
the middle of the joint's range with the parameters' values, and w must stay in
(0, 2π) over the whole range, or the tendon would leave the pulley.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import SourceLocation


@dataclass(frozen=True)
class ViaPoint:
    """A point fixed in body ``body`` (0 the base, i link i), at ``at`` in its frame."""

    body: int
    at: tuple  # (x, y), SymPy expressions of parameters
    loc: SourceLocation


@dataclass(frozen=True)
class JointPulley:
    """A circular pulley centred on joint ``joint`` (1-based: between bodies joint−1, joint)."""

    joint: int
    radius: object
    turn: int  # +1: the route goes round it counterclockwise, −1 clockwise
    loc: SourceLocation


class ViaPointError(Exception):
    """A route's points are not a path the geometry can follow; ``loc`` says where."""

    def __init__(self, loc, message: str):
        super().__init__(message)
        self.loc, self.message = loc, message


class _Chain:
    """The chain's body angles and link lengths, for frames relative to one another."""

    def __init__(self, mechanism, symbols):
        import sympy

        self.lengths = [sympy.S.Zero] + [link.length for link in mechanism.links]
        self.alpha = [sympy.S.Zero]  # body 0, the base, is the world frame
        angle = mechanism.base_angle
        for link in mechanism.links:
            q = symbols[link.joint]
            angle = angle + q if mechanism.angles == "relative" else q
            self.alpha.append(angle)

    def in_frame(self, point: ViaPoint, body: int) -> tuple:
        """``point`` in the frame of ``body`` (a body nearer the base, or its own)."""
        import sympy

        x, y = sympy.S.Zero, sympy.S.Zero
        for m in range(max(body, 1), point.body):  # body m+1's origin is (L_m, 0) in body m
            turn = self.alpha[m] - self.alpha[body]
            x += self.lengths[m] * sympy.cos(turn)
            y += self.lengths[m] * sympy.sin(turn)
        turn = self.alpha[point.body] - self.alpha[body]
        c, s = sympy.cos(turn), sympy.sin(turn)
        px, py = point.at
        return x + c * px - s * py, y + s * px + c * py


def path_length(mechanism, symbols: dict, items, values: dict, ranges: dict):
    """ℓ(θ) of a route through ``items`` (ViaPoint and JointPulley, origin to insertion).

    ``values`` maps parameter symbols to numbers (for the pulley checks), ``ranges``
    joint names to (low, high).  Raises :class:`ViaPointError` located at the item.
    """
    import sympy

    chain = _Chain(mechanism, symbols)
    for end in (items[0], items[-1]):
        if not isinstance(end, ViaPoint):
            raise ViaPointError(end.loc, "a route's points must begin and end with a point "
                                "(its origin and its insertion), not a pulley")
    total = sympy.S.Zero
    for i in range(1, len(items)):
        item, before = items[i], items[i - 1]
        if isinstance(item, JointPulley):
            after = items[i + 1]
            if not isinstance(after, ViaPoint):
                raise ViaPointError(after.loc, "two pulleys in a row: put a via point between "
                                    "them, where the tendon leaves one for the other")
            total += _wrap(chain, mechanism, symbols, before, item, after, values, ranges)
        elif isinstance(before, ViaPoint):
            total += _distance(chain, mechanism, symbols, before, item, values, ranges)
    return total


def _distance(chain, mechanism, symbols, a: ViaPoint, b: ViaPoint, values, ranges):
    """The straight segment's length; it must not shrink to nothing within the joints' ranges."""
    import sympy

    near, far = (a, b) if a.body <= b.body else (b, a)
    fx, fy = chain.in_frame(far, near.body)
    dx, dy = fx - near.at[0], fy - near.at[1]
    squared = sympy.trigsimp(sympy.expand(dx ** 2 + dy ** 2))
    _check_segment(squared, mechanism, symbols, near, far, values, ranges)
    return sympy.sqrt(squared)


SAMPLES = 13  # per joint between a segment's bodies, at most 3 joints sampled together


def _check_segment(squared, mechanism, symbols, near, far, values, ranges):
    """A segment that passes through zero length flips its pull (a flexor turned extensor).

    Its squared length is sampled over the ranges of the joints between its two
    points' bodies and minimised from the smallest sample; where the length falls
    below a thousandth of its largest, the points meet, and the tendon would pass
    through itself there.
    """
    import itertools

    import sympy
    from scipy.optimize import minimize

    joints = [mechanism.links[j - 1].joint for j in range(near.body + 1, far.body + 1)]
    joints = [j for j in joints if j in ranges][:3]
    expr = squared.xreplace(values)
    if not joints or expr.free_symbols - {symbols[j] for j in joints}:
        return
    grids = [[low + (high - low) * k / (SAMPLES - 1) for k in range(SAMPLES)]
             for low, high in (ranges[j] for j in joints)]
    evaluate = sympy.lambdify([symbols[j] for j in joints], expr, "math")
    found = [(evaluate(*point), point) for point in itertools.product(*grids)]
    largest = max(v for v, _ in found)
    smallest, where = min(found)
    if not largest > 0:
        return
    refined = minimize(lambda q: evaluate(*q) / largest, where, method="L-BFGS-B",
                       bounds=[ranges[j] for j in joints], options={"ftol": 1e-15, "gtol": 1e-12})
    if refined.fun * largest < smallest:
        smallest, where = refined.fun * largest, tuple(refined.x)
    if smallest < 1e-6 * largest:  # the length within 0.1% of nothing (largest > 0 above)
        at = ", ".join(f"`{j}` = {q:.4g}" for j, q in zip(joints, where))
        raise ViaPointError(far.loc, f"the straight segment from the previous point to this one "
                            f"shrinks to nothing near {at}, within the joints' ranges: the "
                            "tendon would pass through itself there and its pull flip; move "
                            "a point, or narrow the range")


def _wrap(chain, mechanism, symbols, before, pulley, after, values, ranges):
    """Tangent, arc, tangent round ``pulley`` from ``before`` to ``after``."""
    import sympy

    j = pulley.joint
    joint = mechanism.links[j - 1].joint
    turn = pulley.turn
    first, second = before, after
    if (before.body, after.body) == (j, j - 1):  # walking towards the base: mirror the turn
        first, second, turn = after, before, -turn
    elif (before.body, after.body) != (j - 1, j):
        body = ["the base"] + [f"link {k}" for k in range(1, len(mechanism.links) + 1)]
        raise ViaPointError(pulley.loc, f"the pulley on joint `{joint}` must sit between a point "
                            f"on {body[j - 1]} and one on {body[j]} (the bodies the joint "
                            f"joins), not between points on {body[before.body]} and "
                            f"{body[after.body]}")
    r = pulley.radius
    centre_x = chain.lengths[j - 1] if j > 1 else sympy.S.Zero  # joint j in body j−1's frame
    px, py = first.at[0] - centre_x, first.at[1]
    qx, qy = second.at
    d_p, d_q = sympy.sqrt(px ** 2 + py ** 2), sympy.sqrt(qx ** 2 + qy ** 2)
    relative = chain.alpha[j] - chain.alpha[j - 1]
    # counterclockwise: tangent point from P at angle a + acos(r/d_P), to Q at b − acos(r/d_Q)
    offsets = sympy.acos(r / d_p) + sympy.acos(r / d_q)
    base = turn * (relative + sympy.atan2(qy, qx) - sympy.atan2(py, px)) - offsets
    for distance, point in ((d_p, first), (d_q, second)):
        d, radius = _number(distance, values), _number(r, values)
        if radius is None or d is None:
            raise ViaPointError(pulley.loc, f"the pulley on joint `{joint}` needs numbers: its "
                                "radius and its neighbouring points' coordinates must have "
                                "parameter values, to decide how the tendon wraps it")
        if not radius > 0:
            raise ViaPointError(pulley.loc, f"the pulley on joint `{joint}` has radius {radius:g}; "
                                "a pulley's radius must be positive")
        if not d > radius:
            raise ViaPointError(point.loc, f"this point is {d:g} from the axis of the pulley on "
                                f"joint `{joint}`, inside its radius {radius:g}: the tendon "
                                "cannot reach the pulley's rim from it")
    rest = _number(turn * (sympy.atan2(qy, qx) - sympy.atan2(py, px)) - offsets, values)
    low, high = _relative_range(mechanism, j, ranges, values)
    turns = math.floor((turn * (low + high) / 2 + rest) / (2 * math.pi))
    wrap = base - 2 * sympy.pi * turns
    for bound in (low, high):
        angle = turn * bound + rest - 2 * math.pi * turns
        if not 0 < angle < 2 * math.pi:
            raise ViaPointError(pulley.loc, f"at a relative angle of {bound:g} rad at joint "
                                f"`{joint}` the tendon would wrap its pulley by {angle:g} rad, "
                                "outside (0, 2π): it leaves the pulley within the joint's range; "
                                "check the `turn` and the points, or narrow the range")
    return sympy.sqrt(d_p ** 2 - r ** 2) + sympy.sqrt(d_q ** 2 - r ** 2) + r * wrap


def _relative_range(mechanism, j, ranges, values) -> tuple:
    """(low, high) of joint j's relative angle α_j − α_{j−1} (0 where no range is given)."""
    links = mechanism.links
    low, high = ranges.get(links[j - 1].joint, (0.0, 0.0))
    if mechanism.angles == "absolute" and j > 1:
        before = ranges.get(links[j - 2].joint, (0.0, 0.0))
        low, high = low - before[1], high - before[0]
    elif mechanism.angles == "relative" and j == 1:  # link 1 turns from the base angle
        shift = _number(mechanism.base_angle, values) or 0.0
        low, high = low + shift, high + shift
    return low, high


def _number(expr, values):
    """``expr`` as a float with the parameters' ``values``, or None if it is not a number."""
    value = expr.xreplace(values)
    if value.free_symbols:
        return None
    value = complex(value.evalf())
    return value.real if abs(value.imag) < 1e-12 else None
