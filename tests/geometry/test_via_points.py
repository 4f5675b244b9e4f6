"""Route lengths from points on the mechanism: via points, joint pulleys, the pulley element.

The bundled ``networks/via_finger.yaml`` gives every tendon as points on the bones.
Its G is checked against an independent computation written here: a planar forward
kinematics in NumPy (world coordinates of every point), straight-segment distances,
and for each joint pulley the tangent points found from the geometry (the two
tangents from a point to a circle, the one the tendon's sense of travel takes) with
the arc between them, differentiated by central differences with Richardson
extrapolation.  Nothing of :mod:`fingerlike_cli.geometry.via_points` is used for it: only the
file's numbers, read with PyYAML.  Then the exact cases (a route on one body, a
joint pulley's ±r) and the located errors of bad points, through the CLI as a user
runs it.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy
import yaml

from fingerlike_cli import api
from helpers.paths import REPO_ROOT
from helpers.via_points import BASE, small

FINGER = REPO_ROOT / "networks" / "via_finger.yaml"
RTOL, ATOL = 1e-9, 1e-12  # G entries are moment arms of a few mm (1e-3 m)


# -- an independent model of the file's geometry --------------------------------------

class Chain:
    """The file's planar serial chain: link lengths, joints, ranges (relative angles)."""

    def __init__(self, document):
        mechanism = document["mechanism"]
        assert mechanism.get("angles", "relative") == "relative"
        assert float(sympy.sympify(mechanism.get("base_angle", 0))) == 0.0
        links = mechanism["links"]
        self.joints = [link["joint"] for link in links]
        self.lengths = [float(link["length"]) for link in links]
        self.ranges = [tuple(float(sympy.sympify(b)) for b in link["range"]) for link in links]
        self.bodies = {"base": 0}
        for i, link in enumerate(links, start=1):
            self.bodies[link["joint"]] = i
            if "name" in link:
                self.bodies[link["name"]] = i

    def frames(self, q):
        """(origin, angle) in world coordinates of body 0 (the base) and of each link."""
        origins, angles = [np.zeros(2)], [0.0]
        position, angle = np.zeros(2), 0.0  # joint 1 is at the base frame's origin
        for length, qi in zip(self.lengths, q):
            angle = angle + qi
            origins.append(position)
            angles.append(angle)
            position = position + length * np.array([math.cos(angle), math.sin(angle)])
        return origins, angles

    def world(self, body, at, frames):
        origins, angles = frames
        c, s = math.cos(angles[body]), math.sin(angles[body])
        return origins[body] + np.array([c * at[0] - s * at[1], s * at[0] + c * at[1]])


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _tangent_point(centre, radius, point, turn, arriving):
    """Where a tendon through ``point`` touches the circle, going round it with ``turn``.

    The two tangent points from ``point``; the tendon moving round the circle with
    sense ``turn`` (+1 counterclockwise) arrives at the first from ``point`` (or leaves
    the last for it) along the circle's direction of travel there.
    """
    u = point - centre
    d = math.hypot(*u)
    assert d > radius
    beta = math.acos(radius / d)
    candidates = []
    for sign in (1, -1):
        c, s = math.cos(sign * beta), math.sin(sign * beta)
        t = centre + radius / d * np.array([c * u[0] - s * u[1], s * u[0] + c * u[1]])
        travel = turn * np.array([-(t - centre)[1], (t - centre)[0]])  # along the circle
        along = t - point if arriving else point - t
        candidates.append((float(np.dot(along, travel)), t))
    best = max(candidates, key=lambda pair: pair[0])
    assert best[0] > 0
    return best[1]


def route_length(chain, points, q) -> float:
    """Origin-to-insertion length of a route's `points` at the configuration ``q``."""
    frames = chain.frames(q)
    origins = frames[0]
    total, i = 0.0, 0
    world = [None if "pulley" in p else chain.world(chain.bodies[p["body"]], p["at"], frames)
             for p in points]
    while i < len(points) - 1:
        nxt = points[i + 1]
        if "pulley" not in nxt:
            total += math.hypot(*(world[i + 1] - world[i]))
            i += 1
            continue
        p, qpt = world[i], world[i + 2]
        centre = origins[chain.bodies[nxt["pulley"]]]  # joint j: the origin of link j
        r, turn = float(nxt["radius"]), {"ccw": 1, "cw": -1}[nxt["turn"]]
        t1 = _tangent_point(centre, r, p, turn, arriving=True)
        t2 = _tangent_point(centre, r, qpt, turn, arriving=False)
        swept = math.atan2(_cross(t1 - centre, t2 - centre), np.dot(t1 - centre, t2 - centre))
        wrap = (turn * swept) % (2 * math.pi)  # the sense of travel, in [0, 2π)
        total += math.hypot(*(t1 - p)) + r * wrap + math.hypot(*(qpt - t2))
        i += 2
    return total


def gradient(f, q, h=1e-3):
    """∂f/∂q by central differences with one Richardson step (error O(h⁴))."""
    q = np.asarray(q, dtype=float)
    result = []
    for k in range(len(q)):
        step = np.zeros_like(q)

        def central(width):
            step[:] = 0
            step[k] = width
            return (f(q + step) - f(q - step)) / (2 * width)

        result.append((4 * central(h / 2) - central(h)) / 3)
    return np.array(result)


def random_poses(chain, count, seed=20261216):
    rng = np.random.default_rng(seed)
    lows, highs = zip(*chain.ranges)
    return rng.uniform(lows, highs, size=(count, len(lows)))


@pytest.fixture(scope="module")
def finger():
    document = yaml.safe_load(FINGER.read_text(encoding="utf-8"))
    network = api.load(str(FINGER))
    return document, Chain(document), network, api.solve(network)


def library_G(torques, chain, q):
    return np.array(api.evaluate(torques, **dict(zip(chain.joints, map(float, q))))["G"])


# -- the bundled finger -----------------------------------------------------------------

def test_the_finger_has_the_documented_structure(finger):
    document, chain, network, torques = finger
    assert network.configuration == ("phi1", "phi2", "phi3")
    assert network.inputs == ("F1", "F2", "F3")
    assert {r.name for r in network.routes} == {"flexor", "extensor", "central_slip", "terminal"}
    crossed = {r.name: {s.name for s in r.length.free_symbols} for r in network.routes}
    assert crossed == {"flexor": {"phi1", "phi2", "phi3"}, "extensor": {"phi1", "phi2", "phi3"},
                       "central_slip": {"phi1", "phi2"}, "terminal": {"phi1", "phi2", "phi3"}}
    assert "length" not in str(document["geometry"])  # every length comes from points
    assert torques.S == sympy.zeros(3, 1)


def test_route_lengths_match_independent_kinematics(finger):
    """The library's ℓ(θ) itself, not only its derivative: the absolute lengths agree."""
    document, chain, network, _ = finger
    routes = {r.name: r for r in network.routes}
    symbols = [network.symbols[j] for j in chain.joints]
    for q in random_poses(chain, 6):
        for name, spec in document["geometry"]["routes"].items():
            exact = routes[name].length.xreplace(
                {s: sympy.Float(v, 30) for s, v in zip(symbols, q)})
            mine = route_length(chain, spec["points"], q)
            assert float(exact) == pytest.approx(mine, rel=1e-13, abs=1e-15), (name, q)


def test_G_is_minus_the_length_gradient_at_random_poses(finger):
    """G = −(∂ℓ/∂θ)ᵀ: column 1 the flexor (via points), 2 the extensor (pulleys), 3 the
    split tendon through the floating pulley: the average of its two routes, MuJoCo's
    divisor-2 rule ℓ = ℓ₀ + (ℓ_a + ℓ_b)/2 (both routes share ℓ₀, up to the hood)."""
    document, chain, _, torques = finger
    routes = document["geometry"]["routes"]

    def length(name):
        return lambda q: route_length(chain, routes[name]["points"], q)

    poses = random_poses(chain, 8)
    poses[0] = [r[0] for r in chain.ranges]  # the corners of the range too: full flexion
    poses[1] = [r[1] for r in chain.ranges]  # and full extension
    for q in poses:
        expected = np.column_stack([
            -gradient(length("flexor"), q),
            -gradient(length("extensor"), q),
            -(gradient(length("central_slip"), q) + gradient(length("terminal"), q)) / 2,
        ])
        got = library_G(torques, chain, q)
        np.testing.assert_allclose(got, expected, rtol=RTOL, atol=ATOL, err_msg=str(q))


def test_the_finger_s_columns_have_the_anatomical_signs(finger):
    """Over the whole range: the flexor flexes (negative, φ positive in extension), the
    extensor and the split tendon's slips extend the PIP and DIP, the intrinsic flexes
    the MCP; the extensor's arms are its pulley radii and the terminal slip's DIP arm
    is halved by the pulley element."""
    _, chain, _, torques = finger
    poses = random_poses(chain, 4, seed=7)
    poses[0] = [r[0] for r in chain.ranges]  # full flexion, where via points bowstring most
    for q in poses:
        G = library_G(torques, chain, q)
        assert (G[:, 0] < 0).all()
        np.testing.assert_allclose(G[:, 1], [0.00826, 0.00518, 0.00365], rtol=1e-15)
        assert G[0, 2] < 0
        np.testing.assert_allclose(G[1:, 2], [0.00332, 0.00365 / 2], rtol=1e-15)


def test_the_flexor_moment_arms_vary_and_grow_in_flexion(finger):
    """Section 4.3's variable moment arm: at φ = 0 the via points' offsets (MyoHand's
    FDP arms 8.78, 7.31, 4.89 mm), larger at full flexion."""
    _, chain, _, torques = finger
    extended = -library_G(torques, chain, [0, 0, 0])[:, 0]
    np.testing.assert_allclose(extended, [0.00878, 0.00731, 0.00489], rtol=1e-12)
    flexed = -library_G(torques, chain, [r[0] for r in chain.ranges])[:, 0]
    assert (flexed > extended).all()
    assert flexed[0] > extended[0] + 0.005  # MCP: 14.4 mm at 90 degrees (MyoHand: 15.0)


# -- small networks: exact cases ----------------------------------------------------------

def route_t(path):
    network = api.load(str(path))
    (route,) = network.routes
    return network, route


def test_two_points_on_one_link_have_a_constant_length(tmp_path):
    path = small(tmp_path, """
        - {body: two, at: [0.005, 0.004]}
        - {body: two, at: [0.025, -0.002]}
    """)
    network, route = route_t(path)
    assert route.length.free_symbols == set()
    assert sympy.nsimplify(route.length - sympy.sqrt(sympy.Rational(2, 100) ** 2 +
                                                     sympy.Rational(6, 1000) ** 2)) == 0
    torques = api.solve(network)
    assert torques.G == sympy.zeros(2, 1)


def test_two_points_on_the_base_have_a_constant_length(tmp_path):
    path = small(tmp_path, """
        - {body: base, at: [-0.05, 0.004]}
        - {body: base, at: [-0.01, 0.001]}
    """)
    assert api.solve(api.load(str(path))).G == sympy.zeros(2, 1)


@pytest.mark.parametrize("turn, sign", [("cw", -1), ("ccw", 1)])
def test_a_joint_pulley_gives_plus_or_minus_r_exactly(tmp_path, turn, sign):
    """dℓ/dq = ±r symbolically, whatever the points beside the pulley (and the other joint)."""
    # on the links' axes for cw (over the top, more wrap in flexion); for ccw 3 mm
    # dorsal, under the bottom, a wrap of more than π that flexion reduces
    y = "0" if turn == "cw" else "0.003"
    path = small(tmp_path, f"""
        - {{body: base, at: [-0.02, {y}]}}
        - {{body: base, at: [-0.006, {y}]}}
        - {{pulley: q1, radius: 0.004, turn: {turn}}}
        - {{body: one, at: [0.008, {y}]}}
        - {{body: one, at: [0.033, {y}]}}
        - {{pulley: q2, radius: 0.0025, turn: {turn}}}
        - {{body: two, at: [0.005, {y}]}}
    """)
    network, route = route_t(path)
    q1, q2 = (network.symbols[j] for j in ("q1", "q2"))
    assert sympy.simplify(sympy.diff(route.length, q1) - sign * sympy.Rational(4, 1000)) == 0
    assert sympy.simplify(sympy.diff(route.length, q2) - sign * sympy.Rational(25, 10000)) == 0
    G = api.solve(network).G
    assert sympy.simplify(G - sympy.Matrix([[-sign * sympy.Rational(4, 1000)],
                                            [-sign * sympy.Rational(25, 10000)]])) == \
        sympy.zeros(2, 1)


def test_a_pulley_walked_towards_the_base_and_mixed_routes_match_the_kinematics(tmp_path):
    """A route out to the middle link and back over the PIP pulley to the proximal one
    (the pulley walked from link 2 to link 1), checked against the independent model."""
    points = """
        - {body: base, at: [-0.02, -0.004]}
        - {body: two, at: [0.02, -0.003]}
        - {body: two, at: [0.006, 0]}
        - {pulley: q2, radius: 0.0025, turn: ccw}
        - {body: one, at: [0.03, 0]}
    """
    path = small(tmp_path, points)
    network, route = route_t(path)
    chain = Chain(yaml.safe_load(path.read_text(encoding="utf-8")))
    spec = yaml.safe_load(path.read_text(encoding="utf-8"))["geometry"]["routes"]["t"]["points"]
    torques = api.solve(network)
    for q in random_poses(chain, 5):
        expected = -gradient(lambda x: route_length(chain, spec, x), q)
        got = library_G(torques, chain, q)[:, 0]
        np.testing.assert_allclose(got, expected, rtol=RTOL, atol=ATOL, err_msg=str(q))
        exact = route.length.xreplace({network.symbols["q1"]: sympy.Float(q[0], 30),
                                       network.symbols["q2"]: sympy.Float(q[1], 30)})
        assert float(exact) == pytest.approx(route_length(chain, spec, q), rel=1e-13)


# -- bad points: located errors through the CLI -------------------------------------------

GOOD_POINTS = """
    - {body: base, at: [-0.02, 0.003]}
    - {pulley: q1, radius: 0.004, turn: cw}
    - {body: one, at: [0.01, 0.003]}
"""


def run_check(path: Path):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO_ROOT), env.get("PYTHONPATH")]))
    env["PYTHONIOENCODING"] = "utf-8"
    return subprocess.run([sys.executable, "-m", "fingerlike_cli.cli", "check", str(path)],
                          cwd=REPO_ROOT, env=env, capture_output=True, text=True, timeout=300)


def where(path: Path, marker: str, within: str | None = None) -> tuple[int, int]:
    """(line, column), 1-based, of ``marker`` (within the first line holding ``within``)."""
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if (within or marker) in line:
            return number, line.index(marker) + 1
    raise AssertionError(f"{within or marker!r} not in {path}")


def errors_of(path: Path) -> list[str]:
    done = run_check(path)
    output = done.stdout + done.stderr
    assert done.returncode == 1, output
    assert "Traceback" not in output, output
    return [line for line in output.splitlines() if ": error: " in line]


def test_the_good_small_file_passes(tmp_path):
    done = run_check(small(tmp_path, GOOD_POINTS))
    assert done.returncode == 0, done.stdout + done.stderr


# name -> (points, marker of the located item, its line's text if not the marker, message)
BAD_POINTS = {
    "unknown_body": (
        """
        - {body: base, at: [-0.02, 0.003]}
        - {body: proxmal, at: [0.01, 0.003]}
        """, "proxmal", None,
        "route `t` has a point on unknown body `proxmal`; the bodies are `base` and the "
        "links, by name or joint"),
    "pulley_on_unknown_joint": (
        """
        - {body: base, at: [-0.02, 0.003]}
        - {pulley: q3, radius: 0.004, turn: cw}
        - {body: one, at: [0.01, 0.003]}
        """, "q3", None,
        "route `t` has a pulley on `q3`, which is not a joint of the mechanism"),
    "radius_zero": (
        """
        - {body: base, at: [-0.02, 0.003]}
        - {pulley: q1, radius: 0, turn: cw}
        - {body: one, at: [0.01, 0.003]}
        """, "{", "radius: 0",
        "route `t`: the pulley on joint `q1` has radius 0; a pulley's radius must be positive"),
    "point_inside_radius": (
        """
        - {body: base, at: [-0.02, 0.003]}
        - {pulley: q1, radius: 0.004, turn: cw}
        - {body: one, at: [0.002, 0.001]}
        """, "{", "[0.002, 0.001]",
        "route `t`: this point is 0.00223607 from the axis of the pulley on joint `q1`, "
        "inside its radius 0.004: the tendon cannot reach the pulley's rim from it"),
    "pulley_between_wrong_bodies": (
        """
        - {body: base, at: [-0.02, 0.003]}
        - {pulley: q2, radius: 0.004, turn: cw}
        - {body: two, at: [0.01, 0.003]}
        """, "{", "pulley: q2",
        "route `t`: the pulley on joint `q2` must sit between a point on link 1 and one on "
        "link 2 (the bodies the joint joins), not between points on the base and link 2"),
    "pulley_left_within_the_range": (  # both points above the rim: no wrap at q1 = 0
        """
        - {body: base, at: [-0.02, 0.006]}
        - {pulley: q1, radius: 0.004, turn: cw}
        - {body: one, at: [0.01, 0.006]}
        """, "{", "pulley: q1", None),
    "pulley_first": (
        """
        - {pulley: q1, radius: 0.004, turn: cw}
        - {body: one, at: [0.01, 0.006]}
        """, "{", "pulley: q1", None),
    "two_pulleys_in_a_row": (
        """
        - {body: base, at: [-0.02, 0.003]}
        - {pulley: q1, radius: 0.004, turn: cw}
        - {pulley: q2, radius: 0.004, turn: cw}
        - {body: two, at: [0.01, 0.003]}
        """, "{", "pulley: q2", None),
    "bad_turn": (
        """
        - {body: base, at: [-0.02, 0.003]}
        - {pulley: q1, radius: 0.004, turn: clockwise}
        - {body: one, at: [0.01, 0.003]}
        """, "clockwise", None,
        "a pulley's `turn` is `ccw` (the route goes round it counterclockwise) or `cw`, "
        "not `clockwise`"),
}


@pytest.mark.parametrize("case", BAD_POINTS, ids=str)
def test_bad_points_are_located_errors(tmp_path, case):
    points, marker, within, message = BAD_POINTS[case]
    path = small(tmp_path, points)
    line, column = where(path, marker, within)
    errors = errors_of(path)
    assert len(errors) == 1, errors
    assert errors[0].startswith(f"{path}:{line}:{column}: error: "), errors
    if message is not None:
        assert errors[0] == f"{path}:{line}:{column}: error: {message}"


def test_a_pulley_that_the_tendon_leaves_says_where_and_why(tmp_path):
    path = small(tmp_path, BAD_POINTS["pulley_left_within_the_range"][0])
    (error,) = errors_of(path)
    assert re.search(r"at a relative angle of 0 rad at joint `q1` the tendon would wrap its "
                     r"pulley by -0\.\d+ rad, outside \(0, 2π\): it leaves the pulley", error)


def test_points_without_a_mechanism(tmp_path):
    path = small(tmp_path, GOOD_POINTS, BASE.split("mechanism:")[0])
    line, column = where(path, "- {body: base")
    (error,) = errors_of(path)
    assert error == (f"{path}:{line}:{column}: error: route `t` gives `points`, which lie on "
                     "the bodies of a `mechanism:` section; the file has none (give its "
                     "`length` instead)")


def test_a_route_that_is_not_a_path(tmp_path):
    path = small(tmp_path, GOOD_POINTS, BASE.replace("path: [M, T]", "path: [T, M]"))
    line, column = where(path, "T", "path: [T, M]")
    (error,) = errors_of(path)
    assert error == (f"{path}:{line}:{column}: error: route `t` is not a path: `T` joins a "
                     "and n, but the route is at `o`")


def test_a_route_that_does_not_end_at_an_insertion(tmp_path):
    path = small(tmp_path, GOOD_POINTS, BASE.replace("path: [M, T]", "path: [M]"))
    line, column = where(path, "[M]", "path: [M]")
    (error,) = errors_of(path)
    assert error.startswith(f"{path}:{line}:{column}: error: route `t` ends at actuator node `a`")


def test_a_route_with_both_points_and_length(tmp_path):
    text = BASE.replace("      path: [M, T]\n", "      path: [M, T]\n      length: q1\n")
    path = small(tmp_path, GOOD_POINTS, text)
    (error,) = errors_of(path)
    line, column = where(path, "path: [M, T]")
    assert error == (f"{path}:{line}:{column}: error: route `t` needs its `length` or, with a "
                     "`mechanism:` section, its `points`: one of them")



def test_via_points_that_meet_within_the_range_are_an_error(tmp_path):
    """Two points that pass each other turn a flexor into an extensor mid-range."""
    meeting = "- {body: base, at: [0.0070206, -0.0038355]}\n- {body: one, at: [0.008, 0]}"
    (error,) = errors_of(small(tmp_path, meeting))  # they meet at q1 = -0.5
    assert "error: route `t`: the straight segment from the previous point to this one shrinks " \
           "to nothing near `q1` = -0.5" in error
    # narrowed to where the points stay apart, the same route is fine
    narrowed = small(tmp_path, meeting, BASE.replace("range: [-1, 0]", "range: [-0.3, 0]"), "n.yaml")
    assert run_check(narrowed).returncode == 0
