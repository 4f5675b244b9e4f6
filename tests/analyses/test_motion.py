"""Forces along a motion (`fingerlike trajectory`): inverse dynamics, G and S, the memo's 4.4."""

import csv
import io
import json

import numpy
import pytest
from click.testing import CliRunner

from fingerlike_cli import api
from fingerlike_cli.analyses.analysis import compiled_network, force_distribution
from fingerlike_cli.cli import main
from fingerlike_cli.geometry.mechanics import derive_dynamics, numeric_model
from fingerlike_cli.analyses.motion import (default_amplitudes, follow, inverse_dynamics_torques,
                                            mechanism_values, scaled)
from fingerlike_cli.outputs.plots import angles_torques_figure, configurations_figure, forces_figure
from fingerlike_cli.core.resources import find_network
from fingerlike_cli.analyses.trajectory import flex_extend
from fingerlike_cli.network.model import load_network


@pytest.fixture(scope="module")
def buchner():
    return api.solve("buchner")


@pytest.fixture(scope="module")
def memo_motion(buchner):
    """The memo's figure 7 motion: rest, nearly fully flexed at 0.5 s, back at 1 s."""
    network = buchner.network
    trajectory = flex_extend(network.configuration, default_amplitudes(network), 1.0, 51)
    return follow(buchner, trajectory)


def residual(buchner, motion, inputs):
    numerics = compiled_network(buchner)(motion.trajectory.angles)
    return max(numpy.abs(n.G @ u + n.S - tau).max()
               for n, u, tau in zip(numerics, inputs, motion.torque))


def test_both_force_solutions_reproduce_the_torques_through_G_and_S(buchner, memo_motion):
    scale = numpy.abs(memo_motion.torque).max()
    assert memo_motion.feasible.all()
    assert residual(buchner, memo_motion, memo_motion.min_norm) < 1e-9 * scale
    assert residual(buchner, memo_motion, memo_motion.nonnegative) < 1e-7 * scale


def test_the_taut_solution_keeps_every_cable_taut_at_every_sample(memo_motion):
    assert memo_motion.tensions.min() >= -1e-7 * numpy.abs(memo_motion.tensions).max()
    assert memo_motion.min_norm_tensions.min() < -1.0  # while the minimum norm pushes hard


def test_the_memo_section_4_4_on_the_numeric_finger(memo_motion):
    # the minimum-norm forces ask some muscle to push at every sample; keeping the
    # cables taut raises the force range several-fold, most of all near full flexion
    assert (memo_motion.min_norm_tensions < 0).any(axis=1).all()
    span = numpy.ptp(memo_motion.min_norm)
    assert numpy.ptp(memo_motion.nonnegative) > 5 * span
    peak = memo_motion.trajectory.time[numpy.argmax(memo_motion.nonnegative.max(axis=1))]
    assert abs(peak - 0.5) < 0.05
    assert numpy.argmax(memo_motion.sensitivity) == len(memo_motion.sensitivity) // 2


def test_inverse_dynamics_does_the_work_that_changes_the_energy(buchner):
    # work-energy: ∫ τ·θ̇ dt from rest at 0 to rest at T/2 is V(θ(T/2)) − V(0)
    from scipy.integrate import simpson

    network = buchner.network
    trajectory = flex_extend(network.configuration, default_amplitudes(network), 1.0, 2001)
    torque = inverse_dynamics_torques(network, trajectory)
    half = slice(0, 1001)
    power = (torque * trajectory.velocities)[half].sum(axis=1)
    work = simpson(power, x=trajectory.time[half])
    model = numeric_model(derive_dynamics(network.mechanism, network.symbols),
                          mechanism_values(network))
    gained = model.energy(trajectory.angles[1000], trajectory.velocities[1000]) - \
        model.energy(trajectory.angles[0], trajectory.velocities[0])
    assert work == pytest.approx(gained, rel=1e-6)
    assert gained < 0  # palm down, flexing lowers the finger


def test_the_torques_follow_the_configuration_order_not_the_link_order(tmp_path, buchner):
    text = find_network("buchner")[0]
    text = open(text, encoding="utf-8").read().replace("configuration: [phi1, phi2, phi3]",
                                                        "configuration: [phi3, phi1, phi2]")
    path = tmp_path / "reordered.yaml"
    path.write_text(text, encoding="utf-8")
    reordered = load_network(str(path))
    base = buchner.network
    motion = flex_extend(base.configuration, [-1.0, -1.2, -0.8], 1.0, 11)
    torque = inverse_dynamics_torques(base, motion)
    assert numpy.allclose(inverse_dynamics_torques(reordered, motion), torque[:, [2, 0, 1]])


def test_the_sensitivity_is_the_force_ratio_with_the_angles_scaled(buchner, memo_motion):
    k = 20
    ratios = []
    for factor in (1.05, 0.95):
        perturbed = scaled(memo_motion.trajectory, factor)
        tau = inverse_dynamics_torques(buchner.network, perturbed)[k]
        numeric = compiled_network(buchner)(perturbed.angles[k:k + 1])[0]
        u = force_distribution(numeric, tau).nonnegative
        ratios.append(numpy.linalg.norm(u) / numpy.linalg.norm(memo_motion.nonnegative[k]))
    assert memo_motion.sensitivity[k] == pytest.approx(max(ratios), rel=1e-6)


def test_the_figures_show_the_solution(memo_motion, buchner):
    network = buchner.network
    top, bottom = [a for a in forces_figure(memo_motion).axes]
    for axis, solution in ((top, memo_motion.min_norm), (bottom, memo_motion.nonnegative)):
        lines = [line for line in axis.get_lines() if line.get_label() in "F₁F₂F₃F₄F₅"]
        assert [line.get_label() for line in lines] == ["F₁", "F₂", "F₃", "F₄", "F₅"]
        assert numpy.allclose(numpy.array([l.get_ydata() for l in lines]).T, solution)
        assert axis.get_ylabel() == "input (N)"
    angles, torques = angles_torques_figure(memo_motion, network.configuration).axes
    assert numpy.allclose(angles.get_lines()[1].get_ydata(),
                          numpy.degrees(memo_motion.trajectory.angles[:, 1]))
    assert numpy.allclose(torques.get_lines()[0].get_ydata(), 1000 * memo_motion.torque[:, 0])
    points = numpy.zeros((51, 4, 2))
    points[:, 3, 0] = numpy.linspace(0, 1, 51)
    flexing, extending = configurations_figure(points, memo_motion.trajectory.time).axes[:2]
    assert [l.get_label() for l in flexing.get_lines()] == [f"{t:.2f} s" for t in
                                                            numpy.arange(0, 0.51, 0.1)]
    assert len(extending.get_lines()) == 6


def run(*args):
    result = CliRunner().invoke(main, list(args))
    return result.exit_code, result.stdout, result.stderr


def test_trajectory_from_the_command_line(tmp_path):
    code, out, err = run("trajectory", "buchner", "--trajectory", "flex-extend:samples=21",
                         "-o", str(tmp_path))
    assert code == 0, err
    assert "trajectory: cosine flex-extend, 1 s (21 samples)" in out
    assert "most sensitive              t=0.5 s" in out
    rows = list(csv.DictReader(io.StringIO((tmp_path / "trajectory.csv").read_text())))
    assert len(rows) == 21 and float(rows[10]["t"]) == 0.5
    assert float(rows[0]["angle_phi2"]) == 0 and float(rows[10]["angle_phi2"]) == pytest.approx(
        -0.9 * 100 * numpy.pi / 180)
    assert min(float(r[f"tension_b{k}"]) for r in rows for k in range(1, 6)) >= -1e-9
    summary = json.loads((tmp_path / "trajectory.json").read_text())
    assert summary["summary"]["infeasible_samples"] == 0
    assert summary["series"]["nonnegative_F1"][10] == pytest.approx(float(rows[10]["nonnegative_F1"]))
    for stem in ("figure7_configurations", "figure8_angles_torques", "figure9_forces",
                 "sensitivity"):
        assert (tmp_path / f"{stem}.png").read_bytes().startswith(b"\x89PNG")
        assert (tmp_path / f"{stem}.svg").stat().st_size > 10_000
    # measured data: the same motion as a CSV gives nearly the same forces
    data = tmp_path / "measured.csv"
    data.write_text("t,phi1,phi2,phi3\n" + "".join(
        f"{r['t']},{r['angle_phi1']},{r['angle_phi2']},{r['angle_phi3']}\n" for r in rows))
    code, out, err = run("trajectory", "buchner", "--trajectory", str(data), "-o",
                         str(tmp_path / "measured"))
    assert code == 0, err
    again = json.loads((tmp_path / "measured" / "trajectory.json").read_text())
    assert again["summary"]["nonnegative_range"][1] == pytest.approx(
        summary["summary"]["nonnegative_range"][1], rel=0.05)


def test_trajectory_errors(tmp_path):
    code, out, err = run("trajectory", "example1", "-o", str(tmp_path))
    assert code == 1 and "error: `example1` has no `mechanism:` section" in err
    code, _, err = run("trajectory", "buchner", "--trajectory", "flex-extend:phi4=1",
                       "-o", str(tmp_path))
    assert code == 2 and "unknown key `phi4`" in err
    bad = tmp_path / "bad.csv"
    bad.write_text("t,phi1,phi2,phi3\n0,0,0,0\n0.1,0,x,0\n")
    code, _, err = run("trajectory", "buchner", "--trajectory", str(bad), "-o", str(tmp_path))
    assert code == 1 and f"{bad}:3:7: error:" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.csv"]  # nothing written


def test_the_library_follows_the_same_motion_as_the_command(buchner, memo_motion):
    motion = api.follow(buchner, "flex-extend:samples=51")
    assert numpy.allclose(motion.nonnegative, memo_motion.nonnegative)
    assert numpy.allclose(motion.torque, memo_motion.torque)


def test_bounded_inputs_make_full_flexion_infeasible_and_say_so(tmp_path):
    code, out, err = run("trajectory", "buchner", "--trajectory", "flex-extend:samples=21",
                         "--bounds", "F1=0:20", "-o", str(tmp_path))
    assert code == 0, err
    summary = json.loads((tmp_path / "trajectory.json").read_text())
    infeasible = summary["summary"]["infeasible_samples"]
    assert 0 < infeasible < 21 and f"(infeasible at {infeasible} samples)" in out
    series = summary["series"]["nonnegative_F1"]
    assert series[10] is None and series[0] is not None  # at full flexion, not at rest
    assert max(v for v in series if v is not None) <= 20 + 1e-6
    rows = list(csv.DictReader(io.StringIO((tmp_path / "trajectory.csv").read_text())))
    assert rows[10]["nonnegative_F1"] == "" and rows[0]["nonnegative_F1"] != ""
    assert summary["series"]["sensitivity"][10] is None  # no ratio without a nominal solution
    worst = summary["summary"]["most_sensitive"]  # the worst sample that has a solution
    k = summary["series"]["t"].index(worst["time"])
    assert series[k] is not None


# --- networks built to break the command: every one is a clear error or a clean run ------

ARM = """
fingerlike: 1
name: arm
configuration: [q1, q2]
inputs: [F1, F2, F3]
parameters: {a: 0.01, b: 0.02, L2: {}}
nodes:
  o: reference
  m1: mechanical
  m2: mechanical
  m3: mechanical
  t1: {actuator: [[u1], [c1]]}
  t2: {actuator: [[u2], [c2]]}
  t3: {actuator: [[u3], [c3]]}
branches:
  u1: {type: force, value: F1, between: [o, t1], cable: true}
  c1: {type: displacement, value: 0, between: [t1, m1]}
  u2: {type: force, value: F2, between: [o, t2], cable: true}
  c2: {type: displacement, value: 0, between: [t2, m2]}
  u3: {type: force, value: F3, between: [o, t3], cable: true}
  c3: {type: displacement, value: 0, between: [t3, m3]}
geometry:
  attachments: {m1: a*q1 + b*q2, m2: -a*q1 - b*q2, m3: a*q1 - b*q2}
mechanism:
  links:
    - {joint: q1, length: 0.04, mass: 0.02, com: 0.02, inertia: 3e-6, range: [-1.5, 0]}
    - {joint: q2, length: L2, mass: 0.01, com: 0.01, inertia: 1e-6, range: [-1.5, 0]}
"""


def arm_file(tmp_path, text=ARM, **replacements):
    for old, new in replacements.items():
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "arm.yaml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_a_length_only_the_drawing_needs_is_still_asked_for(tmp_path):
    path = arm_file(tmp_path)
    code, out, err = run("trajectory", path, "--trajectory", "flex-extend:samples=5",
                         "-o", str(tmp_path / "out"))
    assert code == 1 and out == ""
    assert ("error: the link of `q2` uses `L2` without a value: give it a `value` in "
            "`parameters`, or one when calling (L2=...)\n"
            "    note: on the command line, values are given with --at NAME=VALUE,...") in err
    assert not (tmp_path / "out").exists()
    code, out, err = run("trajectory", path, "--trajectory", "flex-extend:samples=5",
                         "--at", "L2=0.03", "-o", str(tmp_path / "out"))
    assert code == 0, err


def test_a_joint_called_t_does_not_take_the_time_column(tmp_path):
    text = ARM.replace("q1", "t").replace("L2: {}", "L2: 0.03")
    code, _, err = run("trajectory", arm_file(tmp_path, text), "--trajectory",
                       "flex-extend:samples=5", "-o", str(tmp_path))
    assert code == 0, err
    header, first, *_ = (tmp_path / "trajectory.csv").read_text().splitlines()
    assert header.split(",")[:3] == ["t", "angle_t", "angle_q2"] and first.startswith("0.0,0.0,")


def test_networks_without_cables_or_inputs_run_cleanly(tmp_path):
    no_cables = ARM.replace(", cable: true", "").replace("L2: {}", "L2: 0.03")
    code, out, err = run("trajectory", arm_file(tmp_path, no_cables), "--trajectory",
                         "flex-extend:samples=5", "-o", str(tmp_path / "a"))
    assert code == 0, err
    assert "(some cable pushes at 0 samples)" in out
    code, out, err = run("design", arm_file(tmp_path, no_cables), "--grid", "3",
                         "-o", str(tmp_path / "b"))
    assert code == 0 and "tendon controllable     at 100.0%" in out, err
    passive = (ARM.replace("inputs: [F1, F2, F3]", "inputs: []").replace("L2: {}", "L2: 0.03")
               .replace("value: F1", "value: 0").replace("value: F2", "value: 0")
               .replace("value: F3", "value: 0"))
    code, out, err = run("design", arm_file(tmp_path, passive), "--grid", "3",
                         "-o", str(tmp_path / "c"))
    assert code == 0 and "0 actuators for 2 degrees of freedom" in out, err
    assert "tendon controllable     at 0.0%" in out
    code, out, err = run("trajectory", arm_file(tmp_path, passive), "--trajectory",
                         "flex-extend:samples=5", "-o", str(tmp_path / "d"))
    assert code == 0 and "(infeasible at 5 samples)" in out, err  # gravity wants a torque


def test_a_motion_too_fast_for_floating_point_is_an_error(tmp_path):
    code, out, err = run("trajectory", "buchner", "--trajectory",
                         "flex-extend:duration=1e-200,samples=5", "-o", str(tmp_path))
    assert code == 2 and "too fast or too large for floating point" in err
    code, out, err = run("trajectory", "buchner", "--trajectory",
                         "flex-extend:phi1=1e200,samples=5", "-o", str(tmp_path))
    assert code == 1 and "inverse dynamics gives torques that are not finite numbers" in err
    assert list(tmp_path.iterdir()) == []


def test_a_failed_write_leaves_no_new_file_beside_old_ones(tmp_path):
    (tmp_path / "sensitivity.svg").mkdir()
    code, _, err = run("trajectory", "buchner", "--trajectory", "flex-extend:samples=5",
                       "-o", str(tmp_path))
    assert code == 1 and "a folder of that name is in the way" in err
    assert [p.name for p in tmp_path.iterdir()] == ["sensitivity.svg"]
