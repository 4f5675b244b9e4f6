"""A MuJoCo model as fingerlike reads it: loading MJCF, names, poses, lengths, moment arms.

The `mujoco` package is an optional dependency (``pip install 'fingerlike[mujoco]'``);
:func:`require_mujoco` imports it or raises :class:`MujocoMissingError`.  The model's
text is read and checked first (:func:`mjcf_source.read_model`: regular files only,
bounded, its numbers finite and in range), then loaded with
``mujoco.MjModel.from_xml_path``; a file MuJoCo refuses is a :class:`MujocoModelError`
quoting MuJoCo's reason, at the element it names where that can be found, and a
compiled model is bounded by MAX_OBJECTS of each kind.  :class:`MujocoModel` resolves
joint and tendon names (a tendon may be named by the actuator that pulls it), finds
the element of any object (:meth:`MujocoModel.where`) for the messages, holds the
other joints at a pose, and returns tendon lengths L(q) and moment arms ∂L/∂q
(MuJoCo's tendon Jacobian ``data.ten_J``, sparse in recent versions, dense before)
and the equality constraints' residuals and Jacobian rows at many poses.  MuJoCo's
moment arm is ∂L/∂q; fingerlike's G column is −∂ℓ/∂θ.
"""

from __future__ import annotations

import re

from ..errors import Diagnostic, FingerlikeError, SourceLocation, closest

MAX_OBJECTS = 50_000  # bodies, joints, sites, ... of each kind, as MAX_ELEMENTS in the text
LISTED = 40  # names a message lists before "... and N more"


class MujocoMissingError(FingerlikeError):
    """The `mujoco` package is not installed."""


class MujocoModelError(FingerlikeError):
    """A model MuJoCo refuses, or a name it does not have (exit code 1), at ``location``
    (a :class:`SourceLocation`, or a path)."""

    def __init__(self, location, message: str, code: str = "mujoco"):
        if not isinstance(location, SourceLocation):
            location = SourceLocation(str(location))
        super().__init__(Diagnostic(location, message, code=code))


def listing(names) -> str:
    """```a`, `b`, `c``` (LISTED at most, then how many more), names shown safely."""
    from .mjcf_source import shown

    names = list(names)
    text = ", ".join(f"`{shown(n)}`" for n in names[:LISTED])
    return text + (f" and {len(names) - LISTED} more" if len(names) > LISTED else "")


def require_mujoco():
    """The `mujoco` module, or :class:`MujocoMissingError` saying how to install it."""
    try:
        import mujoco
    except ImportError:
        raise MujocoMissingError("this needs the `mujoco` package: pip install "
                                 "'fingerlike[mujoco]' (or pip install mujoco)") from None
    return mujoco


class MujocoModel:
    """One MJCF model, its joints held at ``pose`` (name → value) except those moved."""

    def __init__(self, path):
        from .mjcf_source import read_model

        mujoco = require_mujoco()
        self.mujoco, self.path = mujoco, str(path)
        self.source = read_model(path)  # before MuJoCo opens any of its files
        # MuJoCo's warnings come here, not into a MUJOCO_LOG.TXT in the user's folder
        self.warnings, self._previous = [], mujoco.get_mju_user_warning()
        mujoco.set_mju_user_warning(self._warned)
        try:
            self.model = mujoco.MjModel.from_xml_path(self.path)
        except (ValueError, OSError) as exc:
            self.close()
            reason = "; ".join(line.strip() for line in str(exc).splitlines() if line.strip())
            raise MujocoModelError(self._mujoco_place(reason), "MuJoCo cannot load this model: "
                                   f"{reason}") from None
        m = self.model
        for what, count in (("bodies", m.nbody), ("joints", m.njnt), ("geoms", m.ngeom),
                            ("sites", m.nsite), ("tendons", m.ntendon),
                            ("tendon path elements", m.nwrap), ("equality constraints", m.neq)):
            if count > MAX_OBJECTS:
                self.close()
                raise MujocoModelError(self.source.root.loc, f"the model has {count:,} {what}, "
                                       f"more than the {MAX_OBJECTS:,} fingerlike imports from",
                                       "too-large")
        self.data = mujoco.MjData(self.model)
        self.version = mujoco.__version__
        self.held = {}  # qpos address -> value

    def _warned(self, message: str) -> None:
        if message not in self.warnings:
            self.warnings.append(message)

    def close(self) -> None:
        """MuJoCo's warnings go where they went before."""
        self.mujoco.set_mju_user_warning(self._previous)

    def _mujoco_place(self, reason: str) -> SourceLocation:
        """The element MuJoCo's message names (``Element 'joint', line 3``), when it is on
        that line of the model file; else the model's root element."""
        line = re.search(r"\bline (\d+)", reason)
        tag = re.search(r"Element '([^']+)'", reason)
        if line and int(line.group(1)) > 0:
            number = int(line.group(1))
            found = self.source.on_line(tag.group(1), number) if tag else next(
                (e for e in self.source.elements if e.file == 0 and e.loc.line == number), None)
            if found is not None:
                return found.loc
        return self.source.root.loc

    # -- where things are in the model's text ------------------------------------------
    _SECTIONS = {"joint": ("worldbody", ("joint",)), "site": ("worldbody", ("site",)),
                 "body": ("worldbody", ("body",)), "geom": ("worldbody", ("geom",)),
                 "tendon": ("tendon", ("spatial", "fixed")), "actuator": ("actuator", None),
                 "equality": ("equality", None)}

    def element(self, kind: str, index: int):
        """The element that made object ``index`` of ``kind`` ("joint", "tendon", "site",
        "body", "geom", "actuator", "equality"), or None when it cannot be told."""
        source = self.source
        section, tags = self._SECTIONS[kind]
        if kind == "body" and index == 0:
            return next((e for e in source.elements if e.tag == "worldbody"), None)
        if kind in ("tendon", "equality", "actuator"):  # in order, when every one is written out
            ordered = [e for e in source.children(section) if tags is None or e.tag in tags]
            count = {"tendon": self.model.ntendon, "equality": self.model.neq,
                     "actuator": self.model.nu}[kind]
            if len(ordered) == count:
                return ordered[index]
        name = self.mujoco.mj_id2name(self.model, getattr(self.mujoco.mjtObj, f"mjOBJ_{kind.upper()}"),
                                      index)
        return source.named(tags, name, section) if name else None

    def where(self, kind: str, index: int, attribute: str | None = None) -> SourceLocation:
        """Where object ``index`` of ``kind`` (its ``attribute``) is written: the model's root
        element when it cannot be told."""
        element = self.element(kind, index)
        if element is None:
            return self.source.root.loc
        return self.source.attribute(element, attribute) if attribute else element.loc

    # -- names -----------------------------------------------------------------------
    def _names(self, kind: str, count: int) -> list:
        return [self.mujoco.mj_id2name(self.model, kind, i) or "" for i in range(count)]

    @property
    def joint_names(self) -> list:
        return self._names(self.mujoco.mjtObj.mjOBJ_JOINT, self.model.njnt)

    @property
    def tendon_names(self) -> list:
        return self._names(self.mujoco.mjtObj.mjOBJ_TENDON, self.model.ntendon)

    @property
    def moving_joints(self) -> list:
        """The names of the hinge and slide joints: those that can be configuration variables."""
        return [n for j, n in enumerate(self.joint_names) if n and self.one_dof(j)]

    @property
    def pulled_tendons(self) -> list:
        """The names of the tendons, then of the actuators that pull one."""
        actuators = self._names(self.mujoco.mjtObj.mjOBJ_ACTUATOR, self.model.nu)
        tendon = int(self.mujoco.mjtTrn.mjTRN_TENDON)
        return [n for n in self.tendon_names if n] + [
            n for a, n in enumerate(actuators) if n and int(self.model.actuator_trntype[a]) == tendon]

    def one_dof(self, j: int) -> bool:
        return int(self.model.jnt_type[j]) in (int(self.mujoco.mjtJoint.mjJNT_HINGE),
                                               int(self.mujoco.mjtJoint.mjJNT_SLIDE))

    def _unknown(self, name: str, what: str, candidates: list, listed: str, locate, nor=""):
        """No ``what`` ``name``: an error at the element of the one it most likely misspells
        (``locate(name)``), else at the model's root element, listing the ``candidates``."""
        from .mjcf_source import shown

        match = closest(name, candidates)
        if match is not None:
            return MujocoModelError(locate(match), f"the model has no {what} `{shown(name)}`{nor} "
                                    f"(did you mean `{shown(match)}`?)", "unknown-name")
        return MujocoModelError(self.source.root.loc, f"the model has no {what} `{shown(name)}`{nor}; "
                                + (f"{listed} are {listing(candidates)}" if candidates
                                   else f"it has no {listed}"), "unknown-name")

    def where_tendon(self, name: str) -> SourceLocation:
        """Where the tendon, or the actuator on a tendon, called ``name`` is written."""
        return self._tendon_or_actuator(name)

    def _tendon_or_actuator(self, name: str) -> SourceLocation:
        if name in self.tendon_names:
            return self.where("tendon", self.tendon_names.index(name))
        actuators = self._names(self.mujoco.mjtObj.mjOBJ_ACTUATOR, self.model.nu)
        return self.where("actuator", actuators.index(name))

    def joint(self, name: str) -> int:
        """The id of a hinge or slide joint (one degree of freedom) named ``name``."""
        names = self.joint_names
        if name not in names:
            raise self._unknown(name, "joint", self.moving_joints, "its hinge and slide joints",
                                lambda n: self.where("joint", names.index(n)))
        j = names.index(name)
        if not self.one_dof(j):
            raise MujocoModelError(self.where("joint", j), f"the joint `{name}` is a ball or free "
                                   "joint; only hinge and slide joints (one angle each) can be "
                                   "configuration variables")
        return j

    def tendon(self, name: str) -> int:
        """The id of the tendon ``name``, or of the tendon the actuator ``name`` pulls."""
        names = self.tendon_names
        if name in names:
            return names.index(name)
        actuators = self._names(self.mujoco.mjtObj.mjOBJ_ACTUATOR, self.model.nu)
        if name in actuators:
            a = actuators.index(name)
            if int(self.model.actuator_trntype[a]) == int(self.mujoco.mjtTrn.mjTRN_TENDON):
                return int(self.model.actuator_trnid[a, 0])
            raise MujocoModelError(self.where("actuator", a), f"the actuator `{name}` does not "
                                   "pull a tendon")
        raise self._unknown(name, "tendon", self.pulled_tendons,
                            "its tendons and the actuators on them", self._tendon_or_actuator,
                            " (nor an actuator of that name on a tendon)")

    def is_hinge(self, j: int) -> bool:
        return int(self.model.jnt_type[j]) == int(self.mujoco.mjtJoint.mjJNT_HINGE)

    def joint_range(self, j: int):
        """(low, high) of a limited joint, None for an unlimited one."""
        if not bool(self.model.jnt_limited[j]):
            return None
        low, high = (float(v) for v in self.model.jnt_range[j])
        return (low, high) if low < high else None

    # -- poses -----------------------------------------------------------------------
    def hold(self, pose: dict) -> None:
        """Hold joints (name → value) where they are put by :meth:`set`; others at 0."""
        self.held = {int(self.model.jnt_qposadr[self.joint(n)]): float(v) for n, v in pose.items()}

    def set(self, joints, values) -> None:
        """qpos: the held pose, ``joints`` (ids) at ``values``; then the kinematics."""
        qpos = self.data.qpos
        qpos[:] = 0.0
        for address, value in self.held.items():
            qpos[address] = value
        for j, value in zip(joints, values):
            qpos[int(self.model.jnt_qposadr[j])] = value
        self.mujoco.mj_forward(self.model, self.data)

    def tendon_jacobian(self):
        """ten_J as a dense (ntendon, nv) array, whatever storage this MuJoCo uses."""
        import numpy as np

        m, d = self.model, self.data
        flat = np.asarray(d.ten_J).ravel()
        if flat.size == m.ntendon * m.nv and not hasattr(m, "ten_J_rownnz"):
            return flat.reshape(m.ntendon, m.nv)
        dense = np.zeros((m.ntendon, m.nv))
        rowadr, rownnz, colind = m.ten_J_rowadr, m.ten_J_rownnz, m.ten_J_colind
        for t in range(m.ntendon):
            start, count = int(rowadr[t]), int(rownnz[t])
            dense[t, colind[start:start + count]] = flat[start:start + count]
        return dense

    def sample(self, joints, tendons, poses):
        """(L, J) at each pose (rows of values of ``joints``): L (k, t) lengths, J (k, t, n)
        moment arms ∂L/∂q of ``tendons`` about ``joints``."""
        import numpy as np

        dofs = [int(self.model.jnt_dofadr[j]) for j in joints]
        lengths = np.zeros((len(poses), len(tendons)))
        arms = np.zeros((len(poses), len(tendons), len(joints)))
        for k, pose in enumerate(poses):
            self.set(joints, pose)
            lengths[k] = self.data.ten_length[list(tendons)]
            arms[k] = self.tendon_jacobian()[np.ix_(list(tendons), dofs)]
        return lengths, arms

    # -- equality constraints -------------------------------------------------------------
    def _constraint_jacobian(self, flat, rows: int):
        """efc_J as a dense (rows, nv) array, whichever way this model stores it."""
        import numpy as np

        m, d = self.model, self.data
        flat = np.asarray(flat).ravel()
        if flat.size == rows * m.nv and not self.mujoco.mj_isSparse(m):
            return flat.reshape(rows, m.nv)
        dense = np.zeros((rows, m.nv))
        for r in range(rows):
            start, count = int(d.efc_J_rowadr[r]), int(d.efc_J_rownnz[r])
            dense[r, d.efc_J_colind[start:start + count]] = flat[start:start + count]
        return dense

    def constraint_rows(self, joints, poses) -> tuple:
        """For each active equality constraint MuJoCo enforces: its largest residual at the
        first pose (|efc_pos|), and the dofs its Jacobian rows move at any of the poses."""
        import numpy as np

        equality = int(self.mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        residual, moved = {}, {}
        for k, pose in enumerate(poses):
            self.set(joints, pose)
            d = self.data
            rows = [r for r in range(d.nefc) if int(d.efc_type[r]) == equality]
            if not rows:
                continue
            J = self._constraint_jacobian(d.efc_J, d.nefc)
            for r in rows:
                e = int(d.efc_id[r])
                moved.setdefault(e, set()).update(int(c) for c in np.flatnonzero(J[r]))
                if k == 0:
                    residual[e] = max(residual.get(e, 0.0), abs(float(d.efc_pos[r])))
        return residual, moved

    def tendon_dofs(self, joints, tendons, poses) -> set:
        """The dofs the tendons' lengths depend on at any of the poses (ten_J's columns)."""
        import numpy as np

        found = set()
        for pose in poses:
            self.set(joints, pose)
            J = self.tendon_jacobian()[list(tendons)]
            found.update(int(c) for c in np.flatnonzero(np.any(J != 0, axis=0)))
        return found

    def _equality_objects(self, e: int) -> tuple:
        """(type name, names of its two objects: joints, tendons, bodies or sites)."""
        mujoco, m = self.mujoco, self.model
        kind = int(m.eq_type[e])
        types = {int(v): k.replace("mjEQ_", "").lower() for k, v in mujoco.mjtEq.__members__.items()}
        name = types.get(kind, "constraint")
        objects = {"joint": mujoco.mjtObj.mjOBJ_JOINT, "tendon": mujoco.mjtObj.mjOBJ_TENDON}
        if name in objects:
            obj = objects[name]
        elif hasattr(m, "eq_objtype"):
            obj = mujoco.mjtObj(int(m.eq_objtype[e]))
        else:
            obj = mujoco.mjtObj.mjOBJ_BODY
        found = []
        for i in (int(m.eq_obj1id[e]), int(m.eq_obj2id[e])):
            found.append(mujoco.mj_id2name(m, obj, i) or f"#{i}" if i >= 0 else None)
        return name, found

    def describe_equality(self, e: int) -> str:
        """```name` (joint `a` follows `b`)`` and the like, for messages."""
        from .mjcf_source import shown

        name = self.mujoco.mj_id2name(self.model, self.mujoco.mjtObj.mjOBJ_EQUALITY, e)
        kind, (one, two) = self._equality_objects(e)
        if kind in ("joint", "tendon"):
            what = f"{kind} `{shown(one)}` " + (f"follows `{shown(two)}`" if two else "held constant")
        elif kind in ("connect", "weld"):
            what = f"a {kind} of `{shown(one)}` to " + (f"`{shown(two)}`" if two else "the world")
        else:
            what = f"a {kind} constraint"
        return (f"`{shown(name)}`" if name else f"#{e}") + f" ({what})"

    def equality_tendons(self, e: int) -> set:
        """The tendons a tendon constraint ties (none for the other kinds)."""
        if int(self.model.eq_type[e]) != int(self.mujoco.mjtEq.mjEQ_TENDON):
            return set()
        return {int(i) for i in (self.model.eq_obj1id[e], self.model.eq_obj2id[e]) if i >= 0}

    def equality_pose(self, e: int) -> str | None:
        """For a joint constraint that does not hold at the held pose: the --pose of its
        first joint that makes it hold (MuJoCo's residual is linear in that joint)."""
        from .mjcf_source import shown

        m, d = self.model, self.data
        if int(m.eq_type[e]) != int(self.mujoco.mjtEq.mjEQ_JOINT):
            return None
        j = int(m.eq_obj1id[e])
        dof = int(m.jnt_dofadr[j])
        self.set([], [])
        equality = int(self.mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        J = self._constraint_jacobian(d.efc_J, d.nefc)
        for r in range(d.nefc):
            if int(d.efc_type[r]) == equality and int(d.efc_id[r]) == e and J[r, dof]:
                value = float(d.qpos[int(m.jnt_qposadr[j])]) - float(d.efc_pos[r]) / J[r, dof]
                name = shown(self.joint_names[j])
                return f"hold `{name}` where it holds it with --pose {name}={value:.10g}"
        return None
