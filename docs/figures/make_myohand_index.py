"""Draw docs/figures/myohand_index_mcp.png: MyoHand's index-finger moment arms at the MCP,
MuJoCo's against those of the bundled networks/myohand_index.yaml (its degree-3 fit).

Run from the repository: ``python docs/figures/make_myohand_index.py``.  Needs
`mujoco`, matplotlib and MyoHand's model files (``pip install --no-deps myosuite
myo-sim``); the model wrapper and MuJoCo's moment arms (read from ``data.ten_J``)
are the tests' own (tests/helpers/myohand.py, tests/helpers/mujoco_witness.py).
"""

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
from helpers.mujoco_witness import moment_arms, network_G  # noqa: E402
from helpers.myohand import INDEX_JOINTS, INDEX_TENDONS, myohand_model  # noqa: E402

from fingerlike_cli import api  # noqa: E402


def main():
    mcp = np.linspace(0, np.pi / 2, 91)
    poses = np.c_[mcp, np.zeros((len(mcp), 2))]  # the MCP flexes, PIP and DIP straight
    with tempfile.TemporaryDirectory() as folder:
        arms = moment_arms(myohand_model(Path(folder)), INDEX_JOINTS,
                           [f"{t}_tendon" for t in INDEX_TENDONS], poses)[:, :, 0]
    fitted = -network_G(api.load("myohand_index"), poses)[:, 0, :]
    figure, axis = plt.subplots(figsize=(5.6, 3.4), layout="constrained")
    for c, tendon in enumerate(INDEX_TENDONS):
        line, = axis.plot(mcp, 1e3 * arms[:, c], lw=2, alpha=0.45, label=tendon)
        axis.plot(mcp, 1e3 * fitted[:, c], "--", color=line.get_color(), lw=1.2)
    axis.plot([], [], "k-", lw=2, alpha=0.45, label="MuJoCo")
    axis.plot([], [], "k--", lw=1.2, label="fitted network")
    axis.axhline(0, color="0.8", lw=0.8, zorder=0)
    axis.set_xlabel("mcp2_flexion (rad), PIP and DIP at 0")
    axis.set_ylabel("moment arm ∂L/∂θ at the MCP (mm)")
    axis.set_title("MyoHand index finger: MuJoCo vs networks/myohand_index.yaml", fontsize=9)
    axis.legend(fontsize=7, ncol=4, loc="center", bbox_to_anchor=(0.5, 0.68), frameon=False)
    out = ROOT / "docs" / "figures" / "myohand_index_mcp.png"
    figure.savefig(out, dpi=110, metadata={"Software": None})
    print(f"wrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
