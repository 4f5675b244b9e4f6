"""What the command line says besides its results: progress, warnings, and advice.

* progress bars are drawn on a terminal only; without one nothing is printed for them;
* counts read right when they are 1 ("1 degree of freedom");
* a misspelt bundled name gets "did you mean" and `fingerlike examples`;
* an ``--at`` angle outside its joint's `range` is a located warning;
* advice for a missing value says where that kind of value is given.
"""

import os
import subprocess
import sys
from pathlib import Path
from helpers.paths import REPO_ROOT

DESIGN_ARGS = ["design", "example1", "--grid", "3", "--range", "theta=-1:1",
               "--at", "R1=0.01,R2=0.012,R2p=0.001,K=2000,L1=0.3,L2=0.3"]


def run_module(args, cwd, **streams):
    env = {**os.environ, "PYTHONPATH": str(REPO_ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.run([sys.executable, "-m", "fingerlike_cli.cli", *args], cwd=cwd, env=env,
                          timeout=600, **streams)


def test_without_a_terminal_progress_prints_nothing(tmp_path):
    result = run_module([*DESIGN_ARGS, "-o", "out"], tmp_path, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    # stderr holds only the tool's own report lines: no bare `workspace` label of a bar
    lines = result.stderr.splitlines()
    assert lines and all(line.startswith("fingerlike: ") for line in lines), lines
    assert "fingerlike: wrote out/design.json" in lines


def test_on_a_terminal_the_progress_bar_is_drawn(tmp_path):
    import pty

    leader, follower = pty.openpty()
    try:
        process = subprocess.Popen(
            [sys.executable, "-m", "fingerlike_cli.cli", *DESIGN_ARGS, "-o", "out"], cwd=tmp_path,
            stdout=subprocess.PIPE, stderr=follower,
            env={**os.environ, "PYTHONPATH": str(REPO_ROOT), "COLUMNS": "100"})
        os.close(follower)
        seen = b""
        while True:
            try:
                chunk = os.read(leader, 4096)
            except OSError:  # the terminal closed with the process
                break
            if not chunk:
                break
            seen += chunk
        process.stdout.read()
        assert process.wait(timeout=600) == 0
    finally:
        os.close(leader)
    text = seen.decode("utf-8", "replace")
    assert "workspace" in text and "100%" in text, text


def test_api_dynamics_velocities_are_the_users_symbols():
    """`api.dynamics` names θ̇ as `fingerlike dynamics` does: a user's own
    Symbol("phi1_dot", real=True) substitutes (it used to be a Dummy, `_phi1_dot`)."""
    import sympy

    from fingerlike_cli import api

    dynamics = api.dynamics("buchner")
    mine = [sympy.Symbol(f"phi{k}_dot", real=True) for k in (1, 2, 3)]
    assert list(dynamics.velocities) == mine
    at = dict(zip(mine, (sympy.Rational(3, 2), -2, sympy.Rational(1, 2))))
    moved = dynamics.C.subs(at)
    assert moved != dynamics.C
    assert not moved.free_symbols & set(mine)
    assert moved.free_symbols <= set(dynamics.coordinates)  # the file gives every other value
    # C q̇ is the Coriolis and centrifugal torque: zero at rest, quadratic in q̇
    rate = sympy.Matrix(mine)
    assert (dynamics.C * rate).subs({s: 0 for s in mine}) == sympy.zeros(3, 1)
    doubled = (dynamics.C * rate).subs({s: 2 * v for s, v in at.items()})
    assert sympy.simplify(doubled - 4 * (dynamics.C * rate).subs(at)) == sympy.zeros(3, 1)


def test_a_missing_configuration_variable_is_not_sent_to_parameters():
    """The configuration is given when calling (keyword, --at), never in `parameters`."""
    import pytest

    from fingerlike_cli import api
    from fingerlike_cli.errors import EvaluationError

    example1 = api.solve("example1")
    values = {"R1": 0.01, "R2": 0.012, "R2p": 0.001}
    with pytest.raises(EvaluationError) as info:
        api.evaluate(example1, **values)
    (message,) = [d.message for d in info.value.diagnostics]
    assert message == ("no value for `theta` (configuration variable): give it when calling "
                       "(theta=...); a configuration variable has no value in the file, only "
                       "parameters do")
    with pytest.raises(EvaluationError) as info:
        api.evaluate(example1, R1=0.01)
    (message,) = [d.message for d in info.value.diagnostics]
    assert message == ("no value for `R2` (parameter), `R2p` (parameter), `theta` (configuration "
                       "variable): give the configuration variable when calling (theta=...), and "
                       "the parameter a `value` in `parameters` or one when calling (R2=...)")


def test_a_missing_velocity_is_given_when_calling_too(tmp_path):
    result = run_module(["dynamics", "buchner", "--at", "phi1=0,phi2=0,phi3=0"], tmp_path,
                        capture_output=True, text=True)
    assert result.returncode == 1
    assert "`phi1_dot` (velocity), `phi2_dot` (velocity), `phi3_dot` (velocity): give it when " \
           "calling (phi1_dot=...); a velocity has no value in the file" in result.stderr
    assert "note: on the command line, values are given with --at NAME=VALUE" in result.stderr
    assert "`parameters`" not in result.stderr


ONE_JOINT = """fingerlike: 1
name: one_tendon
configuration: [theta]
inputs: [F]
parameters: {R: 0.01}
nodes:
  base: reference
  n1: mechanical
branches:
  b1: {type: force, value: F, between: [base, n1], cable: true}
geometry:
  routes:
    tendon: {path: [b1], length: R*theta}
mechanism:
  links:
    - {joint: theta, length: 0.05, mass: 0.01, com: 0.025, inertia: 1e-6, range: [-1, 1]}
expect: {G: [[-R]], S: [1]}
"""


def one_joint(tmp_path, text=ONE_JOINT):
    path = tmp_path / "one_tendon.yaml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def cli(*args):
    from click.testing import CliRunner

    from fingerlike_cli.cli import main

    return CliRunner().invoke(main, [str(a) for a in args])


def test_a_count_of_one_takes_the_singular(tmp_path):
    """One joint, one tendon, one cable: every count the commands print reads right at 1."""
    import re

    path = one_joint(tmp_path)
    design = cli("design", path, "--grid", "2", "-o", tmp_path / "design")
    assert design.exit_code == 0, design.output
    assert ("1 actuator for 1 degree of freedom (redundancy 0), 1 cable, 1 augmenting source; "
            "2 configurations") in design.output
    forces = cli("forces", path, "--at", "theta=0.2", "--torque", "0.01")
    assert forces.exit_code == 0, forces.output
    assert "1 actuator for 1 joint: " in forces.output
    assert "1 joint needs at least 2 tendons" in forces.output
    solved = cli("solve", path)  # S is 0, not the file's 1: one entry differs
    assert "  expect: 1 entry differs" in solved.output
    dynamics = cli("dynamics", path)
    assert dynamics.exit_code == 0, dynamics.output
    assert "planar serial chain of 1 link (theta)" in dynamics.output
    printed = design.output + forces.output + solved.output + dynamics.output
    assert not re.findall(r"\b1 (?:degrees|actuators|cables|sources|joints|links|entries)\b",
                          printed)


def test_a_count_of_one_in_an_error_takes_the_singular(tmp_path):
    bad_range = ONE_JOINT.replace("range: [-1, 1]", "range: [1]")
    result = cli("check", one_joint(tmp_path, bad_range))
    assert "error: the link's `range` must be [low, high], not 1 entry" in result.output
    table = tmp_path / "arms.csv"
    table.write_text("mcp,FDP\n0.1\n", encoding="utf-8")
    result = cli("import", table, "--joints", "mcp", "--tendons", "FDP")
    assert "arms.csv:2:4: error: this row has 1 cell, the header 2" in result.output


def test_counted():
    from fingerlike_cli.core.printing import counted

    assert counted(1, "cable") == "1 cable" and counted(0, "cable") == "0 cables"
    assert counted(2, "entry", "entries") == "2 entries" and counted(1, "entry", "entries") == "1 entry"


def test_a_misspelt_bundled_name_gets_did_you_mean_and_the_examples_command(tmp_path):
    import pytest

    from fingerlike_cli import api
    from fingerlike_cli.errors import NetworkError

    result = run_module(["solve", "exampel1"], tmp_path, capture_output=True, text=True)
    assert result.returncode == 1 and result.stdout == ""
    assert result.stderr == ("exampel1: error: no such file, and no bundled network is called "
                             "`exampel1`; did you mean `example1`? (`fingerlike examples` lists "
                             "the bundled networks)\n")
    listed = run_module(["examples"], tmp_path, capture_output=True, text=True).stdout
    assert "example1 " in listed  # what the message points to does list it
    checked = cli("check", "listings/exmaple2.yaml", "buchnr")
    assert "did you mean `listings/example2`?" in checked.output
    assert "did you mean `buchner`?" in checked.output
    with pytest.raises(NetworkError, match="did you mean `via_finger`"):
        api.load("via_fingr")


def test_a_missing_path_elsewhere_is_only_a_missing_file(tmp_path):
    result = cli("solve", "nets/exampel1.yaml")
    assert result.exit_code == 1
    assert result.output == ("nets/exampel1.yaml: error: cannot read the file: No such file or "
                             "directory\n")


def range_location(path: Path, joint: str) -> str:
    """path:line:col of the `[` of `range:` on the link of ``joint``, found in the text."""
    lines = path.read_text(encoding="utf-8").splitlines()
    start = next(i for i, line in enumerate(lines) if f"joint: {joint}," in line)
    for number in range(start, len(lines)):
        if "range: [" in lines[number]:
            return f"{path}:{number + 1}:{lines[number].index('range: [') + len('range: ') + 1}"
    raise AssertionError(f"no range for {joint}")


VIA_FINGER = REPO_ROOT / "networks" / "via_finger.yaml"
BUCHNER = REPO_ROOT / "networks" / "buchner.yaml"


def warnings_of(result) -> list:
    return [line for line in result.stderr.splitlines() if ": warning: " in line]


def test_an_angle_outside_its_range_is_a_located_warning_naming_the_range():
    result = cli("solve", VIA_FINGER, "--at", "phi1=0.5,phi2=-0.1,phi3=0")
    assert result.exit_code == 0, result.output
    assert warnings_of(result) == [f"{range_location(VIA_FINGER, 'phi1')}: warning: `phi1` = 0.5 "
                                   "is outside its joint's range [-1.571, 0] rad"]
    assert "G =" in result.stdout  # evaluated all the same


def test_an_angle_past_two_pi_asks_whether_it_is_in_degrees():
    result = cli("solve", VIA_FINGER, "--at", "phi1=20,phi2=0,phi3=0")
    assert result.exit_code == 0, result.output
    assert warnings_of(result) == [
        f"{range_location(VIA_FINGER, 'phi1')}: warning: `phi1` = 20 is outside its joint's range "
        "[-1.571, 0] rad (degrees? its size passes 2π; angles are in radians: 20° is 0.3491 rad, "
        "and the range is -90° to 0°)"]
    dynamics = cli("dynamics", BUCHNER, "--at",
                   "phi1=-0.5,phi2=-0.5,phi3=-90,phi1_dot=1,phi2_dot=0,phi3_dot=0")
    assert dynamics.exit_code == 0, dynamics.output
    (warning,) = warnings_of(dynamics)
    assert warning.startswith(f"{range_location(BUCHNER, 'phi3')}: warning: `phi3` = -90 is "
                              "outside its joint's range [-1.396, 0] rad (degrees?")


def test_the_degrees_question_starts_past_two_pi():
    # phi2's range is [-100°, 0]: 6.2 and 6.3 are both outside it, only 6.3 past 2π
    below, above = (warnings_of(cli("solve", BUCHNER, "--at", f"phi1=0,phi2={v},phi3=0"))
                    for v in (6.2, 6.3))
    assert len(below) == len(above) == 1
    assert "(degrees?" not in below[0] and "(degrees?" in above[0]


def test_angles_within_their_ranges_and_on_their_ends_are_not_warned_about():
    for at in ("phi1=-0.5,phi2=-0.5,phi3=-0.3", "phi1=0,phi2=-100*pi/180,phi3=-80*pi/180"):
        result = cli("solve", BUCHNER, "--at", at)
        assert result.exit_code == 0 and warnings_of(result) == [], result.output


def test_forces_and_a_point_solve_warn_too():
    forces = cli("forces", BUCHNER, "--at", "phi1=0.1,phi2=-0.5,phi3=-0.3", "--torque",
                 "0.01,0.005,0.002")
    assert forces.exit_code == 0, forces.output
    assert [w.split(" warning: ")[1] for w in warnings_of(forces)] == [
        "`phi1` = 0.1 is outside its joint's range [-1.571, 0] rad"]
    toe = REPO_ROOT / "networks" / "buchner_toe.yaml"
    point = cli("solve", toe, "--at", "phi1=-0.3,phi2=-0.5,phi3=2", "--inputs", "F1=0.5,F2=2")
    assert point.exit_code == 0, point.output
    assert warnings_of(point) == [f"{range_location(toe, 'phi3')}: warning: `phi3` = 2 is outside "
                                  "its joint's range [-1.396, 0] rad"]


def test_a_reader_that_stops_reading_is_not_a_bug(tmp_path):
    """`fingerlike examples | head -1`: the pipe closes under the command; no traceback."""
    env = {**os.environ, "PYTHONPATH": str(REPO_ROOT)}
    process = subprocess.Popen([sys.executable, "-m", "fingerlike_cli.cli", "examples"],
                               cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               env=env)
    process.stdout.close()  # before the interpreter has started: its first write finds no reader
    stderr = process.stderr.read().decode()
    assert process.wait(timeout=600) == 141
    assert stderr == ""
