"""Reading the optional `mechanism:` section of a network file into a Mechanism.

The section describes the rigid body the network drives (Corollary 1's left-hand
side) for the common case, a planar serial chain::

    mechanism:
      angles: relative            # hinge angles (φ, the memo's) or absolute segment angles
      gravity: [0, -9.81]         # m/s², base frame (default: y up, 9.81 down)
      base_angle: 0               # rad, link 1's direction when the relative angles are 0
      links:                      # base to tip, one per configuration variable
        - {name: proximal, joint: phi1, length: 0.0436, mass: 0.0155,
           com: 0.0218, inertia: 2.83e-6, range: [-1.5708, 0]}

Every number may be an expression of the file's parameters (never of the
configuration or the inputs); a `range` needs their values.  This module is a mix-in of the model builder: it
uses the builder's located accessors, so its errors join the file's others.
"""

from __future__ import annotations

import math

from .errors import did_you_mean
from .mechanism import Link, Mechanism
from .printing import article, counted
from .section_reader import SectionReader

MECHANISM_KEYS = ("angles", "gravity", "base_angle", "links", "description")
LINK_KEYS = ("name", "joint", "length", "mass", "com", "inertia", "range", "description")
LINK_REQUIRED_KEYS = ("joint", "length", "mass", "com", "inertia")
ANGLE_CONVENTIONS = ("relative", "absolute")
DEFAULT_GRAVITY = ("0", "-9.81")
# key -> (test on a numeric value, what it must be)
_SIGNS = {"length": (lambda v: v > 0, "positive"), "mass": (lambda v: v > 0, "positive"),
          "inertia": (lambda v: v >= 0, "zero or positive")}


class MechanismSection(SectionReader):
    """The `mechanism:` part of the model builder (see :mod:`model`)."""

    def mechanism(self, configuration, parameters) -> Mechanism | None:
        spec = self.optional_mapping(self.tree, "mechanism", "`mechanism`")
        if spec is None:
            return None
        self.check_keys(spec, MECHANISM_KEYS, "`mechanism`", ("links",))
        self.parameter_numbers = {self.symbols[p.name]: p.value for p in parameters
                                  if p.value is not None and p.name in self.symbols}
        if spec.get("description") is not None:
            self.text(spec.get("description"), "`mechanism.description`")
        angles = "relative"
        if spec.get("angles") is not None:
            angles = self.text(spec.get("angles"), "`mechanism.angles`")
            if angles is not None and angles not in ANGLE_CONVENTIONS:
                self.error(spec.get("angles").loc, f"`mechanism.angles` must be `relative` "
                           f"(hinge angles) or `absolute` (segment angles), not `{angles}`")
        gravity = self.gravity(spec.get("gravity"))
        base = self.mechanism_number(spec.get("base_angle"), "`mechanism.base_angle`") \
            if spec.get("base_angle") is not None else self.constant("0")
        links = self.links(spec.get("links"), configuration)
        if links is None or gravity is None:
            return None
        return Mechanism(tuple(links), angles, gravity, base, spec.loc)

    def constant(self, text):
        from .expr import parse_number

        return parse_number(text)

    def mechanism_number(self, scalar, what):
        """An expression of parameters only (the mechanism does not move with θ or u)."""
        moving = {n: role for n, (role, _) in self.declared.items()
                  if role in ("configuration variable", "input")}
        forbidden = {n: f"{what} cannot depend on the {role} `{n}`" for n, role in moving.items()}
        names = {n: s for n, s in self.names_for(inputs=False).items() if n not in forbidden}
        value = self.parse(scalar, names, what, forbidden=forbidden)
        through = sorted(s.name for s in getattr(value, "free_symbols", ()) if s.name in moving)
        if through:  # a definition brought θ or u in
            self.error(scalar.loc, f"{what} cannot depend on the {moving[through[0]]} "
                       f"`{through[0]}` (through a definition it uses)")
            return None
        return value

    def gravity(self, value):
        if value is None:
            return tuple(self.constant(g) for g in DEFAULT_GRAVITY)
        seq = self.sequence(value, "`mechanism.gravity`")
        if seq is None:
            return None
        if len(seq.items) != 2:
            self.error(seq.loc, "`mechanism.gravity` must have two entries (g_x, g_y) in m/s², "
                       f"not {len(seq.items)}")
            return None
        parsed = tuple(self.mechanism_number(g, "`mechanism.gravity`") for g in seq.items)
        return None if None in parsed else parsed

    def links(self, value, configuration):
        if value is None:
            return None
        seq = self.sequence(value, "`mechanism.links`")
        if seq is None:
            return None
        links, joints = [], {}
        for item in seq.items:
            link = self.link(item, joints)
            if link is not None:
                links.append(link)
        if self.names_incomplete or self.bad_joint:
            return None  # a missing joint would only repeat the error about the bad one
        missing = [name for name in configuration if name not in joints]
        if missing:
            self.error(seq.loc, f"`mechanism.links` has no link for the configuration "
                       f"variable{'s' if len(missing) > 1 else ''} "
                       + ", ".join(f"`{m}`" for m in missing)
                       + ": a planar serial chain has one link per joint")
        return links if len(links) == len(seq.items) and not missing else None

    def link(self, item, joints) -> Link | None:
        spec = self.mapping(item, "each entry of `mechanism.links`")
        if spec is None:
            return None
        self.check_keys(spec, LINK_KEYS, "a link of `mechanism.links`", LINK_REQUIRED_KEYS)
        joint = self.link_joint(spec.get("joint"), joints)
        numbers = {}
        for key in ("length", "mass", "com", "inertia"):
            if spec.get(key) is not None:
                numbers[key] = self.mechanism_number(spec.get(key), f"the link's `{key}`")
                self.check_sign(key, numbers[key], spec.get(key))
        joint_range = self.joint_range(spec.get("range")) if spec.get("range") is not None else None
        name = self.text(spec.get("name"), "the link's `name`") if spec.get("name") is not None else None
        if spec.get("description") is not None:
            self.text(spec.get("description"), "the link's `description`")
        if joint is None or len(numbers) < 4 or None in numbers.values() or \
                (spec.get("range") is not None and joint_range is None):
            return None
        return Link(joint=joint, loc=spec.loc, name=name, range=joint_range,
                    range_loc=spec.get("range").loc if joint_range is not None else None, **numbers)

    bad_joint = False  # a link's `joint` was reported already

    def link_joint(self, value, joints):
        if value is None:
            self.bad_joint = True
            return None
        name = self.identifier(value, "the link's `joint`")
        self.bad_joint = self.bad_joint or name is None
        if name is None:
            return None
        role = self.declared.get(name, (None,))[0]
        if role != "configuration variable":
            self.bad_joint = True
            if not self.names_incomplete:
                known = [n for n, (r, _) in self.declared.items() if r == "configuration variable"]
                what = f"is {article(role)}" if role else "is not declared"
                self.error(value.loc, f"a link's `joint` must be a configuration variable; "
                           f"`{name}` {what}{did_you_mean(name, known)}")
            return None
        if name in joints:
            self.bad_joint = True
            self.error(value.loc, f"the joint `{name}` already has a link (line {joints[name].line})")
            return None
        joints[name] = value.loc
        return name

    def check_sign(self, key, value, scalar):
        if value is None or value.free_symbols or key not in _SIGNS:
            return
        test, wanted = _SIGNS[key]
        if not value.is_real or not test(value):
            self.error(scalar.loc, f"a link's `{key}` must be {wanted}, not `{scalar.text}`")

    def joint_range(self, value):
        seq = self.sequence(value, "the link's `range`")
        if seq is None:
            return None
        if len(seq.items) != 2:
            self.error(seq.loc, f"the link's `range` must be [low, high], not "
                       f"{counted(len(seq.items), 'entry', 'entries')}")
            return None
        bounds = [self.mechanism_number(b, "the link's `range`") for b in seq.items]
        if None in bounds:
            return None
        bounds = [b.xreplace(self.parameter_numbers) for b in bounds]
        if any(b.free_symbols or not b.is_real or not math.isfinite(float(b)) for b in bounds):
            self.error(seq.loc, "the link's `range` must be two finite numbers (rad), its "
                       "parameters with values")
            return None
        if not bounds[0] < bounds[1]:
            self.error(seq.loc, f"the link's `range` must be [low, high] with low < high, "
                       f"not [{bounds[0]}, {bounds[1]}]")
            return None
        return tuple(bounds)
