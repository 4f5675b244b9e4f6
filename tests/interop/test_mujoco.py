"""MuJoCo in and out: `fingerlike import` and `fingerlike export --mjcf`, against MuJoCo itself.

Every model is built here, in the test.  The witness is MuJoCo's tendon Jacobian
(its moment arms ∂L/∂q, read here from ``data.ten_J`` without the library's
code): the imported network's G must be its negative, transposed, at random poses
the import never saw, to 1e-9 (relative to the largest moment arm) for the exact
forms, and within the error the file reports for a fitted one.  MyoHand's index
finger (MyoSuite's model files, installed without their dependencies by .ci/run)
must fit within 3% RMS.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import sympy
from click.testing import CliRunner

mujoco = pytest.importorskip("mujoco", reason="the `mujoco` package is not installed "
                             "(pip install '.[test]' installs it)")

from fingerlike_cli import api  # noqa: E402
from fingerlike_cli.cli import main  # noqa: E402
from helpers.mujoco_witness import moment_arms, network_G  # noqa: E402
from helpers.myohand import INDEX_JOINTS, INDEX_TENDONS, myohand_model  # noqa: E402
from helpers.paths import REPO_ROOT  # noqa: E402

CHAIN = """<mujoco model="chain3">
  <compiler angle="radian"/>
  <worldbody>
    <site name="o1" pos="-0.05 -0.01 0"/><site name="o2" pos="-0.05 0.01 0"/>
    <site name="b1" pos="-0.01 -0.008 0"/>
    <body name="proximal" pos="0 0 0">
      <joint name="q1" type="hinge" axis="0 0 1" range="-1.5 0.2"/>
      <geom type="capsule" fromto="0 0 0 0.04 0 0" size="0.005" mass="0.02"/>
      <site name="p1" pos="0.012 -0.008 0"/><site name="p2" pos="0.03 -0.007 0"/>
      <site name="e1" pos="0.02 0.006 0"/><site name="hood" pos="0.03 0.005 0"/>
      <body name="middle" pos="0.04 0 0">
        <joint name="q2" type="hinge" axis="0 0 1" range="-1.6 0"/>
        <geom type="capsule" fromto="0 0 0 0.025 0 0" size="0.004" mass="0.01"/>
        <site name="m1" pos="0.012 -0.007 0"/><site name="m2" pos="0.016 -0.005 0"/>
        <site name="c1" pos="0.005 0.004 0"/>
        <body name="distal" pos="0.025 0 0">
          <joint name="q3" type="hinge" axis="0 0 1" range="-1.2 0"/>
          <geom type="capsule" fromto="0 0 0 0.02 0 0" size="0.003" mass="0.005"/>
          <site name="d1" pos="0.006 -0.005 0"/><site name="t1" pos="0.005 0.003 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="fx"><joint joint="q1" coef="0.01"/><joint joint="q2" coef="-0.004"/>
      <joint joint="q3" coef="0.0025"/></fixed>
    <spatial name="flex"><site site="o1"/><site site="b1"/><site site="p1"/><site site="p2"/>
      <site site="m1"/><site site="m2"/><site site="d1"/></spatial>
    <spatial name="split"><site site="o2"/><site site="e1"/><site site="hood"/>
      <pulley divisor="2"/><site site="hood"/><site site="c1"/>
      <pulley divisor="2"/><site site="hood"/><site site="t1"/></spatial>
  </tendon>
  <actuator><motor name="flexor" tendon="flex"/></actuator>
</mujoco>
"""

WRAP = """<mujoco model="wrap2">
  <compiler angle="radian"/>
  <worldbody>
    <site name="o" pos="-0.05 -0.012 0"/>
    <body name="proximal">
      <joint name="q1" type="hinge" axis="0 0 1" range="-1.4 0.3"/>
      <geom name="g1" type="cylinder" size="0.008 0.005" contype="0" conaffinity="0"/>
      <geom type="capsule" fromto="0 0 0 0.04 0 0" size="0.005" contype="0" conaffinity="0"/>
      <site name="side1" pos="0 -0.02 0"/><site name="p1" pos="0.025 -0.01 0"/>
      <body name="middle" pos="0.04 0 0">
        <joint name="q2" type="hinge" axis="0 0 1" range="-1.5 0"/>
        <geom name="g2" type="cylinder" size="0.006 0.005" contype="0" conaffinity="0"/>
        <geom type="capsule" fromto="0 0 0 0.025 0 0" size="0.004" contype="0" conaffinity="0"/>
        <site name="side2" pos="0 -0.02 0"/><site name="m1" pos="0.015 -0.006 0"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="flex"><site site="o"/><geom geom="g1" sidesite="side1"/><site site="p1"/>
      <geom geom="g2" sidesite="side2"/><site site="m1"/></spatial>
  </tendon>
</mujoco>
"""


def random_poses(ranges, count=40, seed=7):
    rng = np.random.default_rng(seed)
    low, high = np.array(ranges).T
    return low + (high - low) * rng.random((count, len(ranges)))


def imported(tmp_path, xml, joints, tendons, *options):
    model = tmp_path / "model.xml"
    model.write_text(xml)
    out = tmp_path / "net.yaml"
    result = CliRunner().invoke(main, ["import", str(model), "--joints", ",".join(joints),
                                       "--tendons", ",".join(tendons), "-o", str(out), *options])
    assert result.exit_code == 0, result.output
    return model, api.load(str(out)), out.read_text(), result.output


def relative_error(G, arms):
    return np.abs(G + np.transpose(arms, (0, 2, 1))).max() / np.abs(arms).max()


CHAIN_RANGES = [(-1.5, 0.2), (-1.6, 0), (-1.2, 0)]


def test_fixed_and_site_tendons_import_exactly(tmp_path):
    joints, tendons = ["q1", "q2", "q3"], ["fx", "flex", "split"]
    model, network, text, output = imported(tmp_path, CHAIN, joints, tendons)
    assert "fixed tendon, exact" in text and "exact via points" in text
    assert "pulley element" in text and network.mechanism is not None
    assert {b.pulley for b in network.branches if b.name.startswith("H_split")} == {"H_split"}
    poses = random_poses(CHAIN_RANGES)
    G = network_G(network, poses)
    arms = moment_arms(model, joints, tendons, poses)
    assert relative_error(G, arms) < 1e-9
    assert np.abs(G[:, :, 1]).max() > 1e-3  # the flexor does pull
    # the fixed tendon's column is minus its coefficients, exactly
    torques = api.solve(network)
    assert list(torques.G[:, 0]) == [sympy.Rational(-1, 100), sympy.Rational(4, 1000),
                                     sympy.Rational(-25, 10000)]


def test_a_tendon_may_be_named_by_its_actuator_and_other_joints_are_held(tmp_path):
    model, network, text, _ = imported(tmp_path, CHAIN, ["q2", "q3"], ["flexor"], "--pose", "q1=-0.5")
    assert "q1 = -0.5" in text
    poses = random_poses(CHAIN_RANGES[1:])
    arms = moment_arms(model, ["q1", "q2", "q3"], ["flex"], [(-0.5, *q) for q in poses])[:, :, 1:]
    assert relative_error(network_G(network, poses), arms) < 1e-9


def test_a_wrapping_tendon_is_fitted_within_the_error_it_reports(tmp_path):
    joints = ["q1", "q2"]
    model, network, text, _ = imported(tmp_path, WRAP, joints, ["flex"])
    assert "polynomial of total degree 3" in text and "it wraps a cylinder" in text
    reported = float(re.search(r"RMS ([\d.]+) mm \(([\d.]+)%", text).group(1)) * 1e-3
    largest = float(re.search(r"largest ([\d.]+) mm \(", text).group(1)) * 1e-3
    poses = random_poses([(-1.4, 0.3), (-1.5, 0)], count=300, seed=11)
    error = network_G(network, poses) + np.transpose(moment_arms(model, joints, ["flex"], poses),
                                                     (0, 2, 1))
    rms = float(np.sqrt(np.mean(error ** 2)))
    assert rms < 1.5 * reported  # fresh poses: the same error, within sampling
    assert np.abs(error).max() < 2 * largest


def test_higher_degree_fits_better(tmp_path):
    joints = ["q1", "q2"]
    errors = []
    for degree in ("2", "5"):
        _, _, text, _ = imported(tmp_path, WRAP, joints, ["flex"], "--degree", degree)
        errors.append(float(re.search(r"RMS ([\d.]+) mm", text).group(1)))
    assert errors[1] < errors[0]


@pytest.mark.parametrize("args, message", [
    (["--joints", "q1,qx", "--tendons", "fx"], "the model has no joint `qx`"),
    (["--joints", "q1", "--tendons", "flx"], "no tendon `flx`"),
    (["--joints", "q1", "--tendons", "fx", "--pose", "q1=0.1"], "is a chosen joint"),
])
def test_unknown_names_are_clear_errors(tmp_path, args, message):
    model = tmp_path / "model.xml"
    model.write_text(CHAIN)
    result = CliRunner().invoke(main, ["import", str(model), *args])
    assert result.exit_code in (1, 2) and message in result.output
    assert "Traceback" not in result.output


def test_a_model_mujoco_refuses_is_an_error_exit_1(tmp_path):
    model = tmp_path / "bad.xml"
    model.write_text("<mujoco><worldbody><body><joint name='a' type='bogus'/></body></worldbody></mujoco>")
    result = CliRunner().invoke(main, ["import", str(model), "--joints", "a", "--tendons", "t"])
    assert result.exit_code == 1 and "MuJoCo cannot load this model" in result.output


JUMP = """<mujoco><compiler angle="radian"/><worldbody>
  <site name="o" pos="-0.05 0 0"/>
  <body><joint name="q" type="hinge" axis="0 0 1" range="-1.5 1.5"/>
    <geom name="ball" type="sphere" size="0.01" contype="0" conaffinity="0"/>
    <site name="i" pos="0.05 0 0"/></body></worldbody>
  <tendon><spatial name="t"><site site="o"/><geom geom="ball"/><site site="i"/></spatial></tendon>
</mujoco>"""


def test_a_tendon_that_jumps_is_named_with_where(tmp_path):
    model = tmp_path / "jump.xml"
    model.write_text(JUMP)
    result = CliRunner().invoke(main, ["import", str(model), "--joints", "q", "--tendons", "t"])
    assert result.exit_code == 1, result.output
    assert "the tendon `t`" in result.output and "--range" in result.output
    assert result.output.startswith(f"{model}:6:11: error: the tendon `t`")  # at its element
    assert re.search(r"near q = -?0\.0\d*", result.output)


# -- export ---------------------------------------------------------------------------

def exported(tmp_path, network_name):
    result = CliRunner().invoke(main, ["export", network_name, "--mjcf", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    (written,) = tmp_path.glob("*.xml")  # named after the network
    return written


def test_the_exported_via_finger_reproduces_G(tmp_path):
    xml = exported(tmp_path, "via_finger")
    network = api.load("via_finger")
    ranges = [network.mechanism.ranges()[n] for n in network.configuration]
    poses = random_poses(ranges, count=60)
    arms = moment_arms(xml, list(network.configuration), list(network.inputs), poses)
    assert relative_error(network_G(network, poses), arms) < 1e-9


def test_export_then_import_gives_back_G(tmp_path):
    joints = ["q1", "q2", "q3"]
    _, first, _, _ = imported(tmp_path, CHAIN, joints, ["flex", "split"])
    (tmp_path / "first.yaml").write_text((tmp_path / "net.yaml").read_text())
    xml = exported(tmp_path / "out", str(tmp_path / "first.yaml"))
    second_yaml = tmp_path / "second.yaml"
    result = CliRunner().invoke(main, ["import", str(xml), "--joints", ",".join(joints),
                                       "--tendons", "flex,split", "-o", str(second_yaml)])
    assert result.exit_code == 0, result.output
    assert "exact via points" in second_yaml.read_text()
    poses = random_poses(CHAIN_RANGES)
    a, b = network_G(first, poses), network_G(api.load(str(second_yaml)), poses)
    assert np.abs(a - b).max() < 1e-9 * np.abs(a).max()


def test_a_spring_in_series_cannot_be_exported(tmp_path):
    text = (REPO_ROOT / "networks" / "via_finger.yaml").read_text()
    text = text.replace("Tf: {type: displacement, value: 0, between: [af, nf]}",
                        "Tf: {type: spring, stiffness: 1000, between: [af, nf]}")
    text = text.split("expect:")[0]
    path = tmp_path / "springy.yaml"
    path.write_text(text)
    result = CliRunner().invoke(main, ["export", str(path), "--mjcf", "-o", str(tmp_path)])
    assert result.exit_code == 1
    assert "branch `Tf` is a spring" in result.output
    assert not (tmp_path / "springy.xml").exists()


def test_a_network_without_points_cannot_be_exported(tmp_path):
    result = CliRunner().invoke(main, ["export", "buchner", "--mjcf", "-o", str(tmp_path)])
    assert result.exit_code == 1 and "MuJoCo" in result.output


# -- MyoHand (its model: helpers.myohand) --------------------------------------------

def test_myohand_index_finger_fits_within_3_percent(tmp_path):
    model = myohand_model(tmp_path)
    imported = api.import_mujoco(str(model), INDEX_JOINTS, INDEX_TENDONS)
    path = tmp_path / "index.yaml"
    path.write_text(imported.text)
    network = api.load(str(path))
    poses = random_poses([(0, 1.5708)] * 3, count=150, seed=3)
    tendon_names = [f"{t}_tendon" for t in INDEX_TENDONS]
    arms = moment_arms(model, INDEX_JOINTS, tendon_names, poses)
    G = network_G(network, poses)
    for c, tendon in enumerate(INDEX_TENDONS):
        error = G[:, :, c] + arms[:, c, :]
        rms = np.sqrt(np.mean(error ** 2)) / np.abs(arms[:, c, :]).max()
        assert rms < 0.03, f"{tendon}: RMS moment-arm error {100 * rms:.2f}%"


def test_the_bundled_myohand_network_matches_its_model(tmp_path):
    model = myohand_model(tmp_path)
    network = api.load("myohand_index")
    poses = random_poses([(0, 1.5708)] * 3, count=100, seed=5)
    arms = moment_arms(model, INDEX_JOINTS, [f"{t}_tendon" for t in INDEX_TENDONS], poses)
    G = network_G(network, poses)
    for c, tendon in enumerate(INDEX_TENDONS):
        rms = np.sqrt(np.mean((G[:, :, c] + arms[:, c, :]) ** 2)) / np.abs(arms[:, c, :]).max()
        assert rms < 0.03, f"{tendon}: RMS moment-arm error {100 * rms:.2f}%"


@pytest.mark.parametrize("xml, joints, tendons", [(CHAIN, ["q1", "q2", "q3"], ["flex", "split"]),
                                                   (WRAP, ["q1", "q2"], ["flex"])])
def test_the_expect_block_an_import_writes_is_the_files_own_G_and_S(tmp_path, xml, joints,
                                                                    tendons):
    """`import --expect` (exact and fitted tendons): the file checks against its own block,
    and the block holds G and S as the solver gives them for the file."""
    _, network, text, _ = imported(tmp_path, xml, joints, tendons, "--expect")
    assert "\nexpect:\n" in text
    torques = api.solve(network)
    assert api.expectation_problems(torques) == []
    G = sympy.Matrix(network.expect.G)
    assert G.shape == torques.G.shape and sympy.simplify(G - torques.G) == sympy.zeros(*G.shape)
