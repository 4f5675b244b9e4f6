"""Names and geometry of a network file: no silent overwrite, no hang, linear cost.

* Geometry.  A straight tendon segment across n links is composed from the chain's
  kinematics (partial sums of the joint angles), never simplified: its length is
  checked against a forward kinematics written here in NumPy (no code of
  :mod:`fingerlike_cli.geometry.via_points`) at random configurations to 1e-12, its G against
  that witness's complex-step derivative, and a 6-joint MuJoCo chain's import against
  MuJoCo's own moment arms.  The work is bounded by the expression's size, which is
  tested to grow linearly (operations after common-subexpression elimination);
  ``tests/benchmarks/bench_geometry.py`` times it.  The check that a segment never
  shrinks to nothing runs whatever the number of joints it spans.
* Names.  Each way two things of a file could share a name (a link named `base`, two
  links of one name, a link named as another's joint, an attachment given under two
  hinged names, a closing branch listed twice, a pulley's side in an incidence list,
  a node named like the one appendix A's cut adds) is a located error in the
  bad-file corpus (tests/data/bad/), where main gave a result without a word; here,
  that the legitimate neighbours of those cases still work.

No test here times anything.
"""

from __future__ import annotations


import numpy as np
import pytest
import sympy

from helpers.cli_process import fingerlike
from benchmarks.bench_geometry import cse_ops, segment_network
from fingerlike_cli import api
from helpers.files import write
from helpers.paths import REPO_ROOT



def cli(*args, cwd=REPO_ROOT):
    return fingerlike(*args, cwd=cwd)


# -- an independent forward kinematics -----------------------------------------------------

def world_point(lengths, q, angles, base_angle, body, at):
    """Where the point ``at`` of ``body`` (0 the base, i link i) is in the world frame.

    Link i's frame sits at its joint, x along the link; with relative angles its
    direction is base_angle + q_1 + ... + q_i, with absolute ones q_i.  Works on complex
    numbers too (for the complex-step derivative).
    """
    origin, direction = np.zeros(2, dtype=complex), 0.0
    for i in range(body):
        if i > 0:
            origin = origin + lengths[i - 1] * np.array([np.cos(direction), np.sin(direction)])
        direction = (base_angle if i == 0 else direction) + q[i] if angles == "relative" else q[i]
    c, s = np.cos(direction), np.sin(direction)
    return origin + np.array([c * at[0] - s * at[1], s * at[0] + c * at[1]])


def witness_length(spec, q):
    lengths, angles, base_angle, near, far = spec
    d = world_point(lengths, q, angles, base_angle, *far) - world_point(lengths, q, angles,
                                                                          base_angle, *near)
    return np.sqrt(d[0] * d[0] + d[1] * d[1])


def witness_gradient(spec, q):
    """∂ℓ/∂q by the complex step: exact to rounding, no difference quotient."""
    h = 1e-30
    return np.array([(witness_length(spec, q + 1j * h * np.eye(len(q))[j])).imag / h
                     for j in range(len(q))])


def random_segment(n, angles, seed):
    rng = np.random.default_rng(seed)
    lengths = [float(v) for v in np.round(rng.uniform(0.02, 0.05, n), 4)]
    near_body = int(rng.integers(0, n))
    far_body = int(rng.integers(near_body + 1, n + 1))
    near = (near_body, tuple(float(v) for v in np.round(rng.uniform(-0.01, 0.01, 2), 4)))
    far = (far_body, tuple(float(v) for v in np.round(rng.uniform(-0.01, 0.01, 2), 4)))
    if n >= 4:  # one segment that spans every joint, whatever the draw
        near, far = (0, near[1]), (n, far[1])
    return lengths, angles, 0.3, near, far


def segment_of(tmp_path, spec):
    lengths, angles, base_angle, near, far = spec
    text = segment_network(len(lengths), lengths=lengths, near=near, far=far, angles=angles,
                           base_angle=repr(base_angle), ranges=None)
    network = api.load(str(write(tmp_path, text)))
    (route,) = network.routes
    return network, route


@pytest.mark.parametrize("angles", ["relative", "absolute"])
@pytest.mark.parametrize("n", [1, 2, 3, 5, 8, 12])
def test_a_segment_s_length_is_the_forward_kinematics_distance(tmp_path, n, angles):
    spec = random_segment(n, angles, seed=100 * n + len(angles))
    network, route = segment_of(tmp_path, spec)
    q_symbols = network.configuration_symbols
    length = sympy.lambdify(q_symbols, route.length, "numpy", cse=True)
    rng = np.random.default_rng(n)
    for q in rng.uniform(-1.5, 1.5, (20, n)):
        expected = witness_length(spec, q).real
        assert length(*q) == pytest.approx(expected, rel=1e-12, abs=1e-15), q


@pytest.mark.parametrize("n, angles", [(3, "relative"), (5, "absolute"), (12, "relative")])
def test_a_long_segment_s_G_is_minus_the_length_gradient(tmp_path, n, angles):
    spec = random_segment(n, angles, seed=7 * n)
    network, _ = segment_of(tmp_path, spec)
    G = sympy.lambdify(network.configuration_symbols, api.solve(network).G, "numpy", cse=True)
    rng = np.random.default_rng(n + 1)
    for q in rng.uniform(-1.5, 1.5, (5, n)):
        got = np.array(G(*q), dtype=float)[:, 0]
        expected = -witness_gradient(spec, q)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())


def test_a_segment_s_size_grows_linearly_with_the_links(tmp_path):
    """ℓ of a segment across n links is a sum of n + 1 rotated vectors, the angles partial
    sums; after CSE its operation count is at most 10·n + 10.  (Expanded and simplified,
    it had a term for every pair of links: 49 operations at 3 links, 73 at 4.)"""
    for n in range(1, 13):
        path = write(tmp_path, segment_network(n, ranges=None), f"s{n}.yaml")
        (route,) = api.load(str(path)).routes
        ops = cse_ops(route.length)
        assert ops <= 10 * n + 10, (n, ops)




# -- the zero-length check, whatever the joints a segment spans ------------------------------

def folded(n):
    """An n-link chain whose last link's tip comes back to a point on the base: at the
    configuration ``fold`` (inside ranges of ±0.2 about it) the segment is of zero length."""
    lengths = [0.03] * n
    fold = np.array([0.1] + [2 * np.pi / n] * (n - 1))
    tip = world_point(lengths, fold, "relative", 0.0, n, (0.03, 0.0)).real
    return lengths, fold, tuple(float(v) for v in np.round(tip, 12))


@pytest.mark.parametrize("n", [4, 6])
def test_the_zero_length_check_spans_every_joint(tmp_path, n):
    lengths, fold, base_point = folded(n)
    text = segment_network(n, lengths=lengths, near=(0, base_point), far=(n, (0.03, 0.0)),
                           ranges=[(float(c) - 0.2, float(c) + 0.2) for c in fold])
    path = write(tmp_path, text)
    done = cli("check", str(path))
    assert done.returncode == 1, done.stdout
    (error,) = [line for line in done.stdout.splitlines() if ": error: " in line]
    line = next(i for i, t in enumerate(text.splitlines(), 1) if f"body: q{n}," in t)
    assert error.startswith(f"{path}:{line}:11: error: route `t`: the straight segment from the "
                            "previous point to this one shrinks to nothing near `q1` = "), error
    assert all(f"`q{i}` = " in error for i in range(1, n + 1)), error
    # straight (every joint within ±0.2 of 0) the tip stays far from that base point
    straight = write(tmp_path, segment_network(n, lengths=lengths, near=(0, base_point),
                                               far=(n, (0.03, 0.0)), ranges=(-0.2, 0.2)), "s.yaml")
    assert cli("check", str(straight)).returncode == 0


# -- names: one name, one thing (the clashes are in tests/data/bad/) --------------------------

def test_a_link_may_be_named_as_its_own_joint(tmp_path):
    """Not a clash: `body: q2` means link 2 either way; `tip` and `q3` both mean link 3."""
    def length(text, name):
        return api.load(str(write(tmp_path, text, name))).routes[0].length

    plain = segment_network(3, far=(3, (0.01, -0.003)), ranges=None)
    named = plain.replace("- {joint: q2,", "- {name: q2, joint: q2,").replace(
        "- {joint: q3,", "- {name: tip, joint: q3,")
    assert named != plain
    by_name = named.replace("{body: q3, at:", "{body: tip, at:")
    assert by_name != named
    assert length(named, "named.yaml") == length(by_name, "tip.yaml") == length(plain, "p.yaml")


HINGED = """fingerlike: 1
name: hinged
configuration: [theta]
inputs: [F1]
parameters: {R1: {}, K: {}, L1: {}}
nodes:
  base: reference
  n1: mechanical
  m1: mechanical
  n3: {actuator: [[b2], [b3]]}
  n4: {actuator: [[b3], [b4]]}
hinge: [[n1, m1]]
branches:
  b2: {type: force, value: F1, between: [base, n3], cable: true}
  b3: {type: spring, stiffness: K, between: [n3, n4]}
  b4: {type: displacement, value: L1, between: [n4, n1]}
geometry:
  attachments: {m1: R1*theta}
"""


def test_an_attachment_may_be_given_once_by_a_hinged_name(tmp_path):
    """`m1` is `n1`: one attachment, under either name, is the node's (twice is an error)."""
    torques = api.solve(api.load(str(write(tmp_path, HINGED))))
    assert str(torques.G[0, 0]) == "-R1"


# -- warnings: legal, but likely a mistake ------------------------------------------------

FINGER = REPO_ROOT / "networks" / "via_finger.yaml"


def finger_without_expect() -> list:
    """via_finger.yaml's lines without its `expect:` block (which a changed turn breaks)."""
    return FINGER.read_text(encoding="utf-8").split("\nexpect:")[0].splitlines()


def warnings_of(done) -> list:
    return [line for line in done.stdout.splitlines() if ": warning: " in line]


def finger_with_a_flipped_turn(tmp_path, index):
    """via_finger with the `turn` of its pulley ``index`` flipped: (path, line, column)."""
    lines = finger_without_expect()
    line = [i for i, text in enumerate(lines, 1) if "{pulley:" in text][index]
    text = lines[line - 1]
    flipped = text.replace("turn: cw", "turn: ccw") if "turn: cw" in text else \
        text.replace("turn: ccw", "turn: cw")
    lines[line - 1] = flipped
    return write(tmp_path, "\n".join(lines) + "\n", f"flipped{index}.yaml"), line, flipped.index("{") + 1


@pytest.mark.parametrize("index", range(6), ids=lambda i: f"pulley{i + 1}")
def test_a_wrong_turn_at_a_finger_pulley_warns(tmp_path, index):
    """Each of via_finger's six joint pulleys, its `turn` flipped: still a legal route (the
    wrap stays in (0, 2π)), and on main `check` passed without a word while the tendon
    pulled the joint the other way; now the file warns at that pulley (the commands that
    print it: the next test)."""
    path, line, column = finger_with_a_flipped_turn(tmp_path, index)
    (warning,) = api.load(str(path)).warnings
    assert warning.severity == "warning" and (warning.location.line, warning.location.col) == \
        (line, column), warning.format()
    assert "the long way round" in warning.message and "check the `turn`" in warning.message


def test_a_wrong_turn_is_said_by_check_and_solve(tmp_path):
    path, line, column = finger_with_a_flipped_turn(tmp_path, 0)
    done = cli("check", str(path))
    assert done.returncode == 0, done.stdout + done.stderr
    (warning,) = warnings_of(done)
    assert warning.startswith(f"{path}:{line}:{column}: warning: route `"), warning
    assert "1 passed, 0 failed (0 errors, 1 warning)" in done.stdout
    assert cli("check", "--strict", str(path)).returncode == 1
    solved = cli("solve", str(path))  # solve says it too, on stderr, and solves
    assert solved.returncode == 0 and solved.stderr.count(": warning: ") == 1, solved.stderr
    assert warning in solved.stderr.splitlines(), solved.stderr


def test_a_wrap_of_more_than_half_a_turn_warns(tmp_path):
    """Points just off the rim on the dorsal side, 150° and 30° round the axis, and a route
    under the pulley: a wrap of 3.24 rad at q1 = 0 (360° − 120° swept, less 27.3° at each
    tangent), shrinking in flexion."""
    text = segment_network(2, ranges=(-1.0, 0.0)).replace(
        "        - {body: q2, at: [0.01, -0.003]}",
        "        - {body: base, at: [-0.003897, 0.00225]}\n"
        "        - {pulley: q1, radius: 0.004, turn: ccw}\n"
        "        - {body: q1, at: [0.003897, 0.00225]}").replace("at: [-0.02, -0.004]",
                                                            "at: [-0.02, 0.00225]")
    path = write(tmp_path, text)
    done = cli("check", str(path))
    assert done.returncode == 0, done.stdout + done.stderr
    (warning,) = warnings_of(done)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "pulley: q1" in t)
    assert warning.startswith(f"{path}:{line}:11: warning: route `t`: the tendon wraps the pulley "
                              "on joint `q1` by 3.24 rad at a relative angle of 0 rad, more than "
                              "half a turn (π): check the `turn` (`ccw`: the route goes round "
                              "the joint counterclockwise)"), warning


def test_a_point_or_radius_in_millimetres_warns(tmp_path):
    lines = finger_without_expect()
    point = next(i for i, t in enumerate(lines) if "{body: proximal, at: [0.0356, 0.004]}" in t)
    lines[point] = lines[point].replace("[0.0356, 0.004]", "[35.6, 4]")
    path = write(tmp_path, "\n".join(lines) + "\n")
    done = cli("check", str(path))
    assert f"{path}:{point + 1}:11: warning: route `extensor`: this point is 35.824 from its " \
           "link's joint, farther than the longest link is long (0.0436): lengths are in m " \
           "(millimetres?)" in done.stdout, done.stdout
    text = segment_network(2, ranges=None).replace(
        "        - {body: q2, at: [0.01, -0.003]}",
        "        - {body: base, at: [-0.2, 0]}\n"
        "        - {pulley: q1, radius: 0.05, turn: cw}\n"
        "        - {body: q1, at: [0.03, 0.1]}")
    path = write(tmp_path, text, "radius.yaml")
    done = cli("check", str(path))
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "pulley: q1" in t)
    assert f"{path}:{line}:11: warning: route `t`: the pulley's radius 0.05 is larger than the " \
           "longest link is long (0.035): lengths are in m (millimetres?)" in done.stdout, done.stdout


def test_no_bundled_network_warns_of_its_geometry():
    from fingerlike_cli.core.resources import bundled_networks

    for path in bundled_networks():
        assert api.load(str(path)).warnings == (), path.name


def test_warnings_reach_check_s_json(tmp_path):
    lines = finger_without_expect()
    line = next(i for i, t in enumerate(lines) if "{pulley: phi1" in t)
    lines[line] = lines[line].replace("turn: cw", "turn: ccw")
    path = write(tmp_path, "\n".join(lines) + "\n")
    import json

    report = json.loads(cli("check", "--format", "json", str(path)).stdout)
    (diagnostic,) = report["files"][0]["diagnostics"]
    assert (diagnostic["severity"], diagnostic["code"], diagnostic["line"]) == \
        ("warning", "pulley-wrap", line + 1)
    assert report["passed"] is True
