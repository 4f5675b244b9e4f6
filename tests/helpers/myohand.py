"""MyoHand's index finger as the tests (and docs/figures/make_myohand_index.py) load it.

:func:`myohand_model` writes a model of our own around MyoSuite's MyoHand assets and
body, with myo-sim's meshes (MyoSuite's scene files rely on path rewriting at import
time); it skips the test when the two packages are not installed.  ``INDEX_JOINTS`` and
``INDEX_TENDONS`` are the index finger's joints and tendons (MuJoCo's tendon names add
``_tendon``).
"""

import importlib.util
from pathlib import Path

import pytest

INDEX_TENDONS = ["FDP2", "FDS2", "EDC2", "LU_RB2", "UI_UB2"]
INDEX_JOINTS = ["mcp2_flexion", "pm2_flexion", "md2_flexion"]


def myohand_model(folder: Path) -> Path:
    """MyoHand's assets and body, wrapped in a model of our own with myo-sim's meshes."""
    found = [importlib.util.find_spec(name) for name in ("myosuite", "myo_sim")]
    if None in found:
        pytest.skip("MyoHand's model files are not installed: pip install --no-deps myosuite "
                    "myo-sim (as .ci/run does)")
    myosuite, myo_sim = (Path(spec.submodule_search_locations[0]) for spec in found)
    assets = myosuite / "envs" / "myo" / "assets" / "hand" / "assets"
    meshes = myo_sim / "models"
    wrapper = folder / "myohand.xml"
    wrapper.write_text(f"""<mujoco model="myohand">
  <include file="{assets / 'myohand_assets.xml'}"/>
  <compiler meshdir="{meshes}" texturedir="{meshes}"/>
  <worldbody><include file="{assets / 'myohand_body.xml'}"/></worldbody>
</mujoco>
""")
    return wrapper
