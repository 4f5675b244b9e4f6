"""The mechanism as a spatial kinematic tree: bodies, joints and inertia, as MJCF states them.

Plain frozen dataclasses, the tree form of the `mechanism:` section (the planar
`links:` form is :mod:`mechanism`'s).  Every number is a SymPy expression (exact, as
the file writes it) or a Python number; nothing here computes.  The kinematics
(:mod:`tree_kinematics`) and the dynamics (:mod:`tree_dynamics`) read these classes.

Conventions, MuJoCo's (``mj_kinematics``), so that a tree and its MJCF export mean the
same motion:

* **Frames.** The base (MuJoCo's world body) has the identity frame.  A body's frame,
  with all its joints at 0, is its parent's frame moved by ``pos`` and turned by
  ``rotation``: a point p of the body is at ``pos`` + R p in the parent's frame, R the
  3×3 rotation matrix (a tuple of its rows; its columns are the body's axes in the
  parent's frame).  The file's quaternion, axis-angle, Euler angles or z-axis are
  turned into R when read (:mod:`rotations`).
* **Joints.** A body's joints act in the order given, each in the body's frame as the
  joints before it left it: a hinge turns the frame by its variable (rad, right hand
  about ``axis``) about the line through ``pos`` along ``axis``; a slide moves it by its
  variable (m) along ``axis``.  ``axis`` is a unit vector and ``pos`` a point, both in
  the body's own frame.  A body with no joints is welded to its parent.
* **Inertia.** ``mass`` (kg) at ``com`` (body frame), ``inertia`` the 3×3 tensor about
  the centre of mass in the body frame (kg·m²).
* **Gravity** is a vector in the base frame (m/s²), MuJoCo's default [0, 0, −9.81].
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import SourceLocation


@dataclass(frozen=True)
class TreeJoint:
    """A hinge or slide of a body; its variable is ``name``, a configuration variable
    unless a coupling makes it follow others."""

    name: str
    kind: str  # "hinge" or "slide"
    axis: tuple  # 3 numbers, a unit vector in the body's frame
    pos: tuple  # 3 numbers, a point of the axis in the body's frame (m)
    loc: SourceLocation
    range: tuple | None = None  # (low, high) in rad (hinge) or m (slide), or None
    range_loc: SourceLocation | None = None


@dataclass(frozen=True)
class Inertial:
    mass: object  # kg
    com: tuple  # 3 numbers, body frame (m)
    inertia: tuple  # 3 rows of 3: the tensor about the centre of mass, body frame (kg·m²)
    loc: SourceLocation


@dataclass(frozen=True)
class Body:
    name: str
    parent: str | None  # the parent body's name; None: the base
    pos: tuple  # 3 numbers, the body's origin in the parent's frame (m)
    rotation: tuple  # R, 3 rows of 3: a body point p is at pos + R p in the parent's frame
    joints: tuple  # TreeJoint, in the order they act
    loc: SourceLocation
    inertial: Inertial | None = None  # None: massless (a frame that carries others)


@dataclass(frozen=True)
class Coupling:
    """``joint`` follows the configuration: q_joint = ``follows``(θ), a SymPy expression
    of configuration variables (MuJoCo's ``<equality joint polycoef>``, OpenSim's
    CoordinateCouplerConstraint)."""

    joint: str
    follows: object
    loc: SourceLocation


@dataclass(frozen=True)
class Tree:
    """The tree form of `mechanism:`: bodies in an order where each parent comes before
    its children."""

    bodies: tuple  # Body
    gravity: tuple  # 3 numbers, base frame (m/s²)
    couplings: tuple  # Coupling
    loc: SourceLocation

    def joints(self) -> list:
        """Every TreeJoint, body by body, in the order the bodies and their joints are given."""
        return [j for body in self.bodies for j in body.joints]

    def coupled(self) -> dict:
        """Joint name -> its Coupling, for the joints that follow others."""
        return {c.joint: c for c in self.couplings}
