"""MuJoCo as the witness of an imported network's G: its own moment arms, read here.

:func:`moment_arms` reads ∂L/∂q from ``data.ten_J`` (sparse or dense) with no code
of the library's, at poses of the joints named (every other joint at ``held``, else
0); an imported network's G must be its negative, transposed.  :func:`network_G`
evaluates a network's G at poses.
"""

from __future__ import annotations

import numpy as np


def moment_arms(xml_path, joints, tendons, poses, held=None):
    """MuJoCo's ∂L/∂q (k, tendons, joints), straight from ten_J, the other joints at ``held``
    (name → value) or 0."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(xml_path))
    d = mujoco.MjData(m)
    jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints]
    tid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, t) for t in tendons]
    fixed = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j): v for j, v in (held or {}).items()}
    out = np.zeros((len(poses), len(tid), len(jid)))
    for k, q in enumerate(poses):
        d.qpos[:] = 0
        for j, v in [*fixed.items(), *zip(jid, q)]:
            d.qpos[m.jnt_qposadr[j]] = v
        mujoco.mj_forward(m, d)
        dense = np.zeros((m.ntendon, m.nv))
        flat = np.asarray(d.ten_J).ravel()
        if hasattr(m, "ten_J_rownnz"):
            for t in range(m.ntendon):
                a, n = m.ten_J_rowadr[t], m.ten_J_rownnz[t]
                dense[t, m.ten_J_colind[a:a + n]] = flat[a:a + n]
        else:
            dense = flat.reshape(m.ntendon, m.nv)
        out[k] = dense[np.ix_(tid, [m.jnt_dofadr[j] for j in jid])]
    return out


def network_G(network, poses):
    """G of a network at each pose: (k, joints, inputs)."""
    import sympy

    from fingerlike_cli import api

    torques = api.solve(network)
    values = {network.symbols[p.name]: p.value for p in network.parameters if p.value is not None}
    f = sympy.lambdify(network.configuration_symbols, torques.G.xreplace(values), "numpy")
    return np.array([np.array(f(*q), dtype=float) for q in poses])
