"""`fingerlike import` is never silently wrong and never a traceback.

The witnesses are independent of the code under test: MuJoCo's own tendon Jacobian
(``data.ten_J``, read here) and polynomials written out in the test, whose moment
arms are derived here by SymPy.  Bad models and tables are refused with an error at
their place (``file:line:col: error: ...``), exit code 1, nothing written; the CLI
runs in a subprocess for each kind of message.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest
import sympy

from helpers.cli_process import fingerlike
from helpers.mjcf_models import assert_located_error, needs_mujoco, position, refused, two, write_model
from fingerlike_cli import api
from fingerlike_cli.errors import FingerlikeError



def cli(*args, cwd=None):
    """``fingerlike ARGS`` in a process of its own, as the user runs it."""
    return fingerlike(*args, cwd=cwd)


# -- measured moment arms: the held-out rows ----------------------------------------

JOINTS = ["mcp", "pip"]
TENDONS = ["FDP", "EDC"]


def cubic_arms(q):
    """∂ℓ/∂θ of two cubic route lengths (with cross terms), at poses q (k, 2): (k, 2, 2)."""
    a, b = sympy.symbols("mcp pip")
    lengths = [-sympy.Rational(9, 1000) * a - sympy.Rational(7, 1000) * b
               + sympy.Rational(2, 1000) * a ** 2 + sympy.Rational(1, 1000) * a * b
               - sympy.Rational(5, 10000) * b ** 3,
               sympy.Rational(8, 1000) * a + sympy.Rational(5, 1000) * b
               + sympy.Rational(3, 10000) * a * b ** 2]
    f = sympy.lambdify((a, b), [[sympy.diff(ell, s) for s in (a, b)] for ell in lengths], "numpy")
    return np.array([np.array(f(*p), dtype=float) for p in q])


def write_arms(path, q, r, comments=()):
    header = JOINTS + [f"{t}@{j}" for t in TENDONS for j in JOINTS]
    rows = [",".join(repr(float(v)) for v in (*p, *a.ravel())) for p, a in zip(q, r)]
    path.write_text("\n".join([*comments, ",".join(header), *rows]) + "\n")
    return path


def network_G(network, q):
    f = sympy.lambdify(network.configuration_symbols, api.solve(network).G, "numpy")
    return np.array([np.array(f(*p), dtype=float) for p in q])


def test_the_fit_never_sees_the_held_out_rows_and_they_measure_it(tmp_path):
    """Every 5th row is held out: those rows are made wrong here by a known offset. A fit
    that used them would not give back the cubic exactly, and an error measured on the
    rows fitted would be 0, not the offset."""
    rng = np.random.default_rng(8)
    q = rng.random((40, 2)) * [1.5, 1.6]
    r = cubic_arms(q)
    held = np.arange(4, 40, 5)
    offset = 0.002  # m, on every moment arm of the held-out rows
    r[held] += offset
    table = write_arms(tmp_path / "arms.csv", q, r, ["# a comment line", ""])
    imported = api.import_arms(str(table), JOINTS, TENDONS)
    path = tmp_path / "arms.yaml"
    path.write_text(imported.text)
    network = api.load(str(path))
    fresh = rng.random((50, 2)) * [1.5, 1.6]
    truth = cubic_arms(fresh)
    G = network_G(network, fresh)
    assert np.abs(G + np.transpose(truth, (0, 2, 1))).max() < 1e-9 * np.abs(truth).max()
    for tendon in imported.tendons:
        assert tendon.fit_poses == 32
        assert tendon.errors.sample == "held-out rows" and tendon.errors.poses == 8
        assert tendon.errors.rms == pytest.approx(offset, rel=1e-6)
        assert tendon.errors.largest == pytest.approx(offset, rel=1e-6)
    assert "least squares on the moment arms of 32 rows" in imported.text
    # the rows the file says it held out are the ones offset here (data from line 4)
    lines = ", ".join(str(4 + i) for i in held)
    assert f"every 5th data row, 8 rows, lines {lines}" in imported.text


# -- moment-arm fits are bounded by their least-squares matrix -------------------------

def test_a_fit_past_the_design_matrix_bound_is_a_located_error(tmp_path, monkeypatch):
    import fingerlike_cli.interop.moment_fit as moment_fit

    q = np.random.default_rng(3).random((200, 2))
    table = write_arms(tmp_path / "arms.csv", q, cubic_arms(q))
    # degree 3 over 2 joints: 9 coefficients, 2 moment arms a row; 160 rows are fitted
    monkeypatch.setattr(moment_fit, "MAX_DESIGN_ENTRIES", 100 * 2 * 9)
    with pytest.raises(FingerlikeError) as caught:
        api.import_arms(str(table), JOINTS, TENDONS)
    (diagnostic,) = caught.value.diagnostics
    # 100 fitted rows are 125 rows of the file (every 5th held out): the 126th is line 127
    assert str(diagnostic.location) == f"{table}:127:1"
    assert "the 160 rows it would use (2 moment arms each) make a least-squares matrix of " \
           "2,880 entries, more than the 1,800 fingerlike fits" in diagnostic.message
    assert "give at most 125 rows, or lower --degree (degree 2 fits every row)" in diagnostic.message
    monkeypatch.setattr(moment_fit, "MAX_DESIGN_ENTRIES", 2880)  # just enough
    assert api.import_arms(str(table), JOINTS, TENDONS).tendons[0].fit_poses == 160


def test_the_design_bound_counts_rows_times_monomials():
    from fingerlike_cli.interop.moment_fit import MAX_DESIGN_ENTRIES, coefficient_count, design_entries

    # the table: 100 000 rows, 6 joints, degree 6, inside the CSV limits
    assert coefficient_count(6, 6) == 924
    assert design_entries(80_000, 6, 6, lengths=False) == 80_000 * 6 * 923 > MAX_DESIGN_ENTRIES
    assert design_entries(150, 3, 3) == 150 * 4 * 20  # lengths too: a row more, a column more


def test_the_cli_refuses_a_table_too_large_to_fit(tmp_path):
    """The issue's case, smaller: 6 joints at degree 6 (923 coefficients, 6 moment arms a
    row) fit at most 10⁷ // 5538 = 1805 rows, 2256 rows of a file holding every 5th out."""
    joints = [f"j{i}" for i in range(1, 7)]
    q = np.random.default_rng(5).random((2400, 6))
    table = tmp_path / "big.csv"
    table.write_text(",".join(joints + [f"T@{j}" for j in joints]) + "\n"
                     + "".join(",".join(f"{v:.6f}" for v in (*p, *(0.01 * p))) + "\n" for p in q))
    out = tmp_path / "big.yaml"
    result = cli("import", table, "--joints", ",".join(joints), "--tendons", "T", "--degree", "6",
                 "-o", out)
    assert_located_error(result, f"{table}:2258:1", "the 1920 rows it would use (6 moment arms "
                         "each) make a least-squares matrix of 10,632,960 entries", out)
    assert "give at most 2256 rows, or lower --degree (degree 5 fits every row)" in result.stderr


def test_many_joints_are_refused_at_once_not_enumerated(tmp_path):
    """40 joints at degree 6: C(46, 6) - 1 = 9 366 818 coefficients, counted, never listed."""
    joints = [f"j{i}" for i in range(40)]
    table = tmp_path / "wide.csv"
    table.write_text(",".join(joints + [f"T@{j}" for j in joints]) + "\n"
                     + ",".join(["0.1"] * 80) + "\n")
    result = cli("import", table, "--joints", ",".join(joints), "--tendons", "T", "--degree", "6")
    assert_located_error(result, f"{table}:1:1", "has 9366818 coefficients")


# -- MJCF models -----------------------------------------------------------------------
# (the model TWO, two(), refused() and position(): helpers.mjcf_models, test_hostile's too)

def element_of(text: str, name: str) -> int:
    """Where the element with ``name="NAME"`` starts in ``text``."""
    return text.rindex("<", 0, text.index(f'name="{name}"'))


def exact_G_matches_mujoco(model, out, joints, tendons, held=None, ranges=None):
    """The written network's G is minus MuJoCo's moment arms at fresh poses, to 1e-9."""
    from helpers.mujoco_witness import moment_arms, network_G

    network = api.load(str(out))
    low, high = np.array(ranges or [(-1.0, 1.0)] * len(joints)).T
    poses = low + (high - low) * np.random.default_rng(17).random((30, len(joints)))
    arms = moment_arms(model, joints, tendons, poses, held)
    G = network_G(network, poses)
    assert np.abs(G + np.transpose(arms, (0, 2, 1))).max() <= 1e-9 * max(np.abs(arms).max(), 1e-12)
    return network


# -- 1. equality couplings ---------------------------------------------------------------

def myoleg_model(folder: Path) -> tuple:
    """MyoLeg's tendons, muscles, assets and chain in a model of our own (as MyoSuite's
    scenes wrap them), and the assets file that holds its equality constraints."""
    spec = importlib.util.find_spec("myo_sim")
    if spec is None:
        pytest.skip("MyoLeg's model files are not installed: pip install --no-deps myo-sim "
                    "(as .ci/run does)")
    models = Path(spec.submodule_search_locations[0]) / "models"
    leg = models / "leg" / "assets"
    wrapper = folder / "myoleg.xml"
    wrapper.write_text(f"""<mujoco model="myoleg">
  <include file="{leg / 'myolegs_tendon.xml'}"/>
  <include file="{leg / 'myolegs_muscle.xml'}"/>
  <include file="{leg / 'myolegs_assets.xml'}"/>
  <compiler meshdir="{models}" texturedir="{models}"/>
  <worldbody><include file="{leg / 'myolegs_chain.xml'}"/></worldbody>
</mujoco>
""")
    return wrapper, leg / "myolegs_assets.xml"


def knee_moment_arm(model, follow: bool, knee: float = 0.5) -> float:
    """MuJoCo's dL/dθ of the rectus femoris at the knee (m), by central differences, the
    knee's coupled joints held at 0 or following their constraints' polynomials."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(model))
    d = mujoco.MjData(m)
    tendon = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, "recfem_r_tendon")
    j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "knee_angle_r")

    def length(q):
        d.qpos[:] = m.qpos0
        d.qpos[m.jnt_qposadr[j]] = q
        for e in range(m.neq):
            if follow and m.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT and m.eq_obj2id[e] == j:
                x = q - m.qpos0[m.jnt_qposadr[j]]
                one = m.jnt_qposadr[m.eq_obj1id[e]]
                d.qpos[one] = m.qpos0[one] + sum(c * x ** k for k, c in enumerate(m.eq_data[e][:5]))
        mujoco.mj_forward(m, d)
        return float(d.ten_length[tendon])

    return (length(knee + 1e-6) - length(knee - 1e-6)) / 2e-6


@needs_mujoco
def test_myoleg_rectus_femoris_tied_to_the_knee_is_refused_at_its_constraints(tmp_path):
    model, assets = myoleg_model(tmp_path)
    # why: with the patella held still the rectus femoris is a knee flexor, following its
    # constraints an extensor (MuJoCo's own lengths; its ten_J ignores the constraints too)
    assert knee_moment_arm(model, follow=False) < -0.002
    assert knee_moment_arm(model, follow=True) > 0.03
    out = tmp_path / "knee.yaml"
    result = cli("import", model, "--joints", "knee_angle_r", "--tendons", "recfem_r_tendon",
                 "-o", out)
    text = assets.read_text()
    for constraint, follower in [("knee_angle_translation2_constraint_r", "knee_angle_translation2_r"),
                                 ("knee_angle_beta_rotation1_constraint_r", "knee_angle_beta_rotation1_r")]:
        assert_located_error(result, position(text, element_of(text, constraint), assets),
                             f"the equality constraint `{constraint}` (joint `{follower}` follows "
                             f"`knee_angle_r`) ties the chosen joint `knee_angle_r` to `{follower}`",
                             out)
    assert result.stderr.count(": error: ") == 7  # the knee's seven constraints, each at its place
    assert "fingerlike does not honour MuJoCo's equality constraints yet" in result.stderr


@needs_mujoco
def test_myoleg_hip_import_holds_the_patella_where_its_constraints_hold(tmp_path):
    """At the hip the knee is held at 0, and the patella must be held where its constraints
    put it there: the error says where, and that pose imports a G that is MuJoCo's."""
    from helpers.mujoco_witness import moment_arms, network_G

    model, assets = myoleg_model(tmp_path)
    out = tmp_path / "hip.yaml"
    args = ["import", model, "--joints", "hip_flexion_r", "--tendons", "recfem_r_tendon", "-o", out]
    result = cli(*args)
    text = assets.read_text()
    start = element_of(text, "knee_angle_beta_translation1_constraint_r")
    assert_located_error(result, position(text, start, assets),
                         "does not hold where the joints are held (it is off by 0.0524)", out)
    poses = re.findall(r"--pose (\w+=[-\d.e]+)", result.stderr)
    assert len(poses) == 3 and "knee_angle_beta_translation1_r=0.0524192" in poses
    result = cli(*args, "--pose", ",".join(poses))
    assert result.returncode == 0, result.stderr
    held = dict((k, float(v)) for k, v in (p.split("=") for p in poses))
    written = out.read_text()
    low, high = map(float, re.search(r"hip_flexion_r: \[(\S+), (\S+)\]", written).groups())
    q = np.linspace(low, high, 40)[:, None]
    arms = moment_arms(model, ["hip_flexion_r"], ["recfem_r_tendon"], q, held)
    G = network_G(api.load(str(out)), q)
    reported = float(re.search(r"largest ([\d.]+) mm", written).group(1)) * 1e-3
    assert np.abs(G + np.transpose(arms, (0, 2, 1))).max() < 1.5 * reported
    assert reported < 0.1 * np.abs(arms).max()  # a fit within 10 % of MuJoCo's moment arm


COUPLINGS = [  # (equality, chosen joints, tendons, what the message says)
    ('<joint joint1="q2" joint2="q1" polycoef="0 1 0 0 0"/>', "q1", "fx",
     "#0 (joint `q2` follows `q1`) ties the chosen joint `q1` to `q2`"),
    ('<joint name="c" joint1="q2" joint2="q1" polycoef="0 1 0 0 0"/>', "q1,q2", "flex",
     "`c` (joint `q2` follows `q1`) ties the chosen joints `q1`, `q2`"),
    ('<joint name="fixed" joint1="q2" polycoef="0.3 0 0 0 0"/>', "q1", "flex",
     "`fixed` (joint `q2` held constant) does not hold where the joints are held (it is off by "
     "0.3), and it moves `q2`"),
    ('<tendon name="t" tendon1="fx" polycoef="0 0 0 0 0"/>', "q2", "flex",
     "`t` (tendon `fx` held constant) ties the chosen joint `q2` to `q1`"),
    ('<weld name="w" body1="b2"/>', "q1", "flex", "`w` (a weld of `b2` to `world`) ties the "
     "chosen joint `q1` to `q2`"),
]


@needs_mujoco
@pytest.mark.parametrize("equality, joints, tendons, message", COUPLINGS)
def test_an_equality_constraint_the_import_would_ignore_is_an_error_at_it(tmp_path, equality,
                                                                          joints, tendons, message):
    text = two(f"<equality>\n    {equality}\n  </equality>")
    refused(tmp_path, text, joints, tendons, equality, message)


@needs_mujoco
def test_a_held_joint_posed_where_its_constraint_holds_imports_exactly(tmp_path):
    model = write_model(tmp_path, two('<equality><joint joint1="q2" polycoef="0.3 0 0 0 0"/>'
                                      "</equality>"))
    out = tmp_path / "out.yaml"
    result = cli("import", model, "--joints", "q1", "--tendons", "flex", "--pose", "q2=0.3",
                 "-o", out)
    assert result.returncode == 0, result.stderr
    exact_G_matches_mujoco(model, out, ["q1"], ["flex"], held={"q2": 0.3})


@needs_mujoco
@pytest.mark.parametrize("equality", [
    '<joint joint1="q2" joint2="q1" polycoef="0 1 0 0 0" active="false"/>',  # not enforced
    '<connect body1="b2" body2="b1" anchor="0 0 0"/>',  # holds, and ties only q2, held still
])
def test_an_equality_constraint_that_does_not_tie_the_import_is_no_error(tmp_path, equality):
    model = write_model(tmp_path, two(f"<equality>{equality}</equality>"))
    out = tmp_path / "out.yaml"
    result = cli("import", model, "--joints", "q1", "--tendons", "fx,flex", "-o", out)
    assert result.returncode == 0, result.stderr
    exact_G_matches_mujoco(model, out, ["q1"], ["fx", "flex"])


# -- 5. FIFOs and devices ------------------------------------------------------------------

@needs_mujoco
def test_includes_are_read_as_mujoco_splices_them_and_bounded(tmp_path):
    """An include is found in the model's folder, then in the including file's; its
    elements are located in it; one that includes itself stops at the depth bound."""
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "outer.xml").write_text('<mujocoinclude><include file="inner.xml"/>'
                                                  "</mujocoinclude>")
    inner = '<mujocoinclude>\n  <site name="bad" pos="0 1e9 0"/>\n</mujocoinclude>\n'
    (tmp_path / "parts" / "inner.xml").write_text(inner)  # only beside the file including it
    text = two().replace('<site name="o"', '<include file="parts/outer.xml"/><site name="o"')
    model = write_model(tmp_path, text)
    result = cli("import", model, "--joints", "q1", "--tendons", "fx")
    assert_located_error(result, position(inner, "0 1e9 0", tmp_path / "parts" / "inner.xml"),
                         "the `pos` of the <site> `bad` is `0 1e9 0`: `1e9` is larger than 1e+06")
    (tmp_path / "parts" / "inner.xml").write_text('<mujocoinclude><include file="parts/inner.xml"/>'
                                                  "</mujocoinclude>")
    result = cli("import", model, "--joints", "q1", "--tendons", "fx")
    assert result.returncode == 1 and "includes nest more than 32 deep" in result.stderr


# -- 6. errors about an imported model point into it -------------------------------------

@needs_mujoco
@pytest.mark.parametrize("old, new, attribute, message", [
    ('name="s2" pos="0.015 -0.006 0"', 'name="s2" pos="nan -0.006 0"', "nan -0.006 0",
     "the `pos` of the <site> `s2` is `nan -0.006 0`: `nan` is not a finite number"),
    ('name="s2" pos="0.015 -0.006 0"', 'name="s2" pos="0.015 inf 0"', "0.015 inf 0",
     "`inf` is not a finite number"),
    ('name="s2" pos="0.015 -0.006 0"', 'name="s2" pos="1e200 -0.006 0"', "1e200 -0.006 0",
     "`1e200` is larger than 1e+06 in magnitude: lengths are in m"),
    ('<body name="b2" pos="0.04 0 0">', '<body name="b2" pos="1e300 0 0">', "1e300 0 0",
     "the `pos` of the <body> `b2` is `1e300 0 0`"),
    ('coef="-0.004"', 'coef="-1e300"', "-1e300", "the `coef` of the <joint> is `-1e300`"),
    ('size="0.004" mass="0.01"', 'size="0.004" mass="nan"', "nan", "the `mass` of the <geom>"),
    ('<compiler angle="radian"/>', '<compiler angle="radian"/><default><site pos="0 0 1e200"/>'
     '</default>', "0 0 1e200", "the `pos` of the <site> is `0 0 1e200`"),
])
def test_a_number_out_of_bounds_is_an_error_at_its_attribute(tmp_path, old, new, attribute, message):
    text = two(**{old: new})
    result = refused(tmp_path, text, "q1,q2", "fx,flex", text.index(f'"{attribute}"') + 1, message)
    assert "NaN" not in result.stderr  # refused before MuJoCo reads it (it warns about NaN)


@needs_mujoco
def test_counts_are_bounded_where_they_pass_the_bound(tmp_path, monkeypatch):
    """MuJoCo's time for what <replicate> makes grows as its square (5000 sites: 15 s), so
    at most 1000 are made; at most 50 000 elements in all, refused before MuJoCo reads them;
    and 50 000 objects of a kind once compiled (tested with the bound lowered)."""
    import fingerlike_cli.interop.mujoco_model as mujoco_model

    text = two('<worldbody><replicate count="1000" offset="0.001 0 0"><replicate count="1000" '
               'offset="0 0.001 0"><site name="r"/></replicate></replicate></worldbody>')
    model = write_model(tmp_path, text)
    result = cli("import", model, "--joints", "q1", "--tendons", "fx")
    assert_located_error(result, position(text, '<replicate count="1000" offset="0 0.001', model),
                         "<replicate> and composites make more than 1,000 elements by here")
    sites = "".join(f'<site name="r{i}"/>' for i in range(50_000))
    text = two().replace('<site name="o"', sites + '<site name="o"')
    model = write_model(tmp_path, text, "many.xml")
    result = cli("import", model, "--joints", "q1", "--tendons", "fx")
    assert_located_error(result, position(text, '<site name="r49997"', model),  # after 3, the 50 001st
                         "the model has more than 50,000 elements")
    monkeypatch.setattr(mujoco_model, "MAX_OBJECTS", 2)
    with pytest.raises(FingerlikeError) as caught:
        api.import_mujoco(str(write_model(tmp_path, two(), "small.xml")), "q1", "fx")
    (diagnostic,) = caught.value.diagnostics
    assert str(diagnostic.location) == f"{tmp_path / 'small.xml'}:1:1"
    assert diagnostic.message == "the model has 3 bodies, more than the 2 fingerlike imports from"


@needs_mujoco
def test_a_tendon_through_more_sites_than_a_route_holds_is_fitted_not_refused(tmp_path):
    """A spatial tendon over 103 sites would be a route of 103 points (at most 64 are
    read): it is fitted, within the error it reports."""
    sites = "".join(f'<site name="v{i}" pos="{0.0003 * i:.4f} -0.008 0"/>' for i in range(100))
    text = two().replace('<site name="s2"', sites + '<site name="s2"').replace(
        '<site site="s2"/>', "".join(f'<site site="v{i}"/>' for i in range(100)) + '<site site="s2"/>')
    model = write_model(tmp_path, text)
    out = tmp_path / "out.yaml"
    result = cli("import", model, "--joints", "q1,q2", "--tendons", "flex", "-o", out)
    assert result.returncode == 0, result.stderr
    written = out.read_text()
    assert "its path has 103 sites, more than the 64 of a route" in written
    from helpers.mujoco_witness import moment_arms, network_G

    poses = np.random.default_rng(4).random((40, 2)) * 2 - 1
    error = network_G(api.load(str(out)), poses) + np.transpose(
        moment_arms(model, ["q1", "q2"], ["flex"], poses), (0, 2, 1))
    assert np.abs(error).max() < 2e-3 * float(re.search(r"largest ([\d.]+) mm", written).group(1))


RESERVED = ["E", "pi", "sqrt", "x", "f", "lambda", "if", "None", "atan2"]


@needs_mujoco
@pytest.mark.parametrize("name, role", [(n, "joint") for n in RESERVED + ["base"]]
                         + [(n, "tendon") for n in RESERVED])
def test_a_model_name_the_expressions_reserve_is_renamed_and_says_so(tmp_path, name, role):
    text = two().replace('"q2"', f'"{name}"') if role == "joint" else \
        two().replace('"fx"', f'"{name}"')
    model = write_model(tmp_path, text)
    joints, tendons = (["q1", name], ["fx", "flex"]) if role == "joint" else \
        (["q1", "q2"], [name, "flex"])
    imported = api.import_mujoco(str(model), joints, tendons)
    out = tmp_path / "out.yaml"
    out.write_text(imported.text)
    network = exact_G_matches_mujoco(model, out, joints, tendons)
    assert list(network.configuration) == (["q1", f"{name}_"] if role == "joint" else ["q1", "q2"])
    assert list(network.inputs) == (["fx", "flex"] if role == "joint" else [f"{name}_", "flex"])
    line = f"the {role} `{name}` is `{name}_` in the network"
    assert f"# Names: {line}" in imported.text and imported.report[0].startswith(line)


@needs_mujoco
def test_a_file_that_does_not_read_back_is_reported_in_the_model_as_a_bug(tmp_path, monkeypatch):
    import fingerlike_cli.interop.mujoco_import as mujoco_import

    real = mujoco_import.network_text
    monkeypatch.setattr(mujoco_import, "network_text",
                        lambda *a: real(*a).replace("configuration: [q1]", "configuration: [E]"))
    model = write_model(tmp_path, two())
    with pytest.raises(FingerlikeError) as caught:
        api.import_mujoco(str(model), "q1", "fx")
    (diagnostic,) = caught.value.diagnostics
    assert str(diagnostic.location) == f"{model}:1:1" and "(imported)" not in diagnostic.message
    assert diagnostic.message.startswith("the network file made from this does not read back "
                                         "(line ")
    assert "`E` is reserved" in diagnostic.message and "a bug in fingerlike import" in diagnostic.message


@needs_mujoco
def test_mujocos_warnings_are_reported_at_the_model_not_logged_into_the_folder(tmp_path):
    text = two(**{'size="0.004" mass="0.01"': 'size="0.004" mass="0.01" rgba="nan 0 0 1"'})
    model = write_model(tmp_path, text)
    result = cli("import", model, "--joints", "q1", "--tendons", "fx", "-o", "out.yaml",
                 cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert f"{model}:1:1: warning: MuJoCo warned: XML contains a 'NaN'" in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.xml", "out.yaml"]


# -- 7. messages that say what is wrong ------------------------------------------------------

@needs_mujoco
@pytest.mark.parametrize("written, message", [
    ("0 0", "the range `0 0` of the joint `q2` is empty (its two ends are equal), so MuJoCo takes "
            "the joint as unlimited; give the range it moves over in the model, or with --range "
            "q2=LOW:HIGH"),
    ("1 -1", "the range `1 -1` of the joint `q2` has its low end above its high end, so MuJoCo "
             "takes the joint as unlimited"),
    ("nan 0", "the `range` of the <joint> `q2` is `nan 0`: `nan` is not a finite number"),
    ("-4 4", "the range of the hinge `q2` [-4, 4] is 8 rad wide, more than the full turn (2π) a "
             "link of the planar chain written may turn: give a narrower one with --range "
             "q2=LOW:HIGH"),
])
def test_a_bad_range_says_what_is_wrong_with_it(tmp_path, written, message):
    text = two().replace('<joint name="q2" axis="0 0 1" range="-1 1"/>',
                         f'<joint name="q2" axis="0 0 1" range="{written}"/>')
    refused(tmp_path, text, "q1,q2", "fx", text.index(f'"{written}"/>') + 1, message)
    model, out = tmp_path / "model.xml", tmp_path / "out.yaml"
    if written != "nan 0":  # --range stands in for the model's
        result = cli("import", model, "--joints", "q1,q2", "--tendons", "fx", "--range",
                     "q2=-0.5:0.5", "-o", out)
        assert result.returncode == 0, result.stderr


@needs_mujoco
def test_tendons_that_become_one_name_say_so(tmp_path):
    text = two().replace('name="fx"', 'name="a-b"').replace('name="flex"', 'name="a.b"')
    first = position(text, '<fixed name="a-b"', tmp_path / "model.xml")
    refused(tmp_path, text, "q1", "a-b,a.b", '<spatial name="a.b"', f"the tendon `a-b` (at {first}) "
            "and the tendon `a.b` both become `a_b` in the network")


@needs_mujoco
@pytest.mark.parametrize("option, given, at, message", [
    ("--tendons", "flx", '<spatial name="flex"', "the model has no tendon `flx` (nor an actuator of "
     "that name on a tendon) (did you mean `flex`?)"),
    ("--joints", "q11", '<joint name="q1"', "the model has no joint `q11` (did you mean `q1`?)"),
    ("--tendons", "zzz", "<mujoco", "the model has no tendon `zzz` (nor an actuator of that name "
     "on a tendon); its tendons and the actuators on them are `fx`, `flex`"),
])
def test_a_name_the_model_lacks_is_an_error_at_the_likeliest_one(tmp_path, option, given, at,
                                                                 message):
    text = two()
    model = write_model(tmp_path, text)
    names = {"--joints": "q1", "--tendons": "fx", option: given}
    result = cli("import", model, "--joints", names["--joints"], "--tendons", names["--tendons"])
    assert_located_error(result, position(text, at, model), message)


@needs_mujoco
def test_a_missing_joints_option_lists_the_models_hinge_and_slide_joints(tmp_path):
    text = two().replace('<site name="o"', '<body name="ball" pos="0 0.1 0"><joint name="socket" '
                         'type="ball"/><geom size="0.01"/></body><body name="free" pos="0 0.2 0">'
                         '<freejoint name="loose"/><geom size="0.01"/></body><body name="rail" '
                         'pos="0 0.3 0"><joint name="slider" type="slide" range="0 0.1"/><geom '
                         'size="0.01"/></body><site name="o"')
    model = write_model(tmp_path, text)
    result = cli("import", model, "--tendons", "fx")
    assert_located_error(result, position(text, "<mujoco", model),
                         "give --joints J1,J2,..., the joints to be the configuration: the "
                         "model's hinge and slide joints are `slider`, `q1`, `q2`")
    result = cli("import", model, "--joints", "q1")
    assert_located_error(result, position(text, "<mujoco", model), "give --tendons T1,T2,..., "
                         "the tendons to be the inputs: the model's tendons and the actuators on "
                         "them are `fx`, `flex`")


# -- 2. no model text into the written YAML -------------------------------------------------

HOSTILE = {  # the name in the model (XML character references), and as MuJoCo has it
    "fx": ("t&#10;parameters: {zz: 1}&#10;#", "t\nparameters: {zz: 1}\n#"),
    "flex": ("s&#13;x&#133;y&#8232;z&#8233;&quot;q&quot;: 'w' # &#x202e;v\\",
             "s\rx\x85y\u2028z\u2029\"q\": 'w' # \u202ev\\"),
    "q2": ("k&#10;e: 1", "k\ne: 1"),
}


def unescape(text: str) -> str:
    """Python's own reading of backslash escapes (the import writes them as Python does)."""
    return text.encode("latin-1", "backslashreplace").decode("unicode_escape")


@needs_mujoco
def test_model_strings_reach_the_written_file_escaped_and_read_back_exactly(tmp_path):
    import yaml

    text = two()
    for old, (xml, _) in HOSTILE.items():
        text = text.replace(f'"{old}"', f'"{xml}"')
    model = write_model(tmp_path, text, "m\nodel\u2028.xml")
    out = tmp_path / "out.yaml"
    tendons = [HOSTILE["fx"][1], HOSTILE["flex"][1]]
    result = cli("import", model, "--joints", "q1," + HOSTILE["q2"][1], "--tendons",
                 ",".join(tendons), "-o", out)
    assert result.returncode == 0, result.stderr
    written = out.read_text()
    # no line break but \n: nothing the model holds ends a comment or a scalar
    assert len(written.splitlines()) == written.count("\n")
    assert all(c.isprintable() for c in written.replace("\n", ""))
    data = yaml.safe_load(written)
    assert set(data) == {"fingerlike", "name", "title", "description", "configuration", "inputs",
                         "nodes", "branches", "geometry", "mechanism"}
    network = api.load(str(out))
    assert list(network.configuration) == ["q1", "k_e__1"]
    assert list(network.inputs) == ["t_parameters___zz__1___", "s_x_y_z__q____w_____v_"]
    labels = [b.label for b in network.branches if b.name.startswith("M_")]
    assert labels == ["t\\nparameters: {zz: 1}\\n# (MuJoCo tendon t\\nparameters: {zz: 1}\\n#)",
                      "s\\rx\\x85y\\u2028z\\u2029\"q\": 'w' # \\u202ev\\\\ (MuJoCo tendon "
                      "s\\rx\\x85y\\u2028z\\u2029\"q\": 'w' # \\u202ev\\\\)"]
    assert [unescape(label.split(" (MuJoCo tendon ")[0]) for label in labels] == tendons
    assert network.title == "2 tendons over 2 joints of the MuJoCo model m\\nodel\\u2028"
    assert f"Imported from the MuJoCo model {str(model).replace(chr(10), '~')}".replace(
        "~", "\\n").replace("\u2028", "\\u2028") in network.description
    comments = [line for line in written.split("\n") if line.startswith("#")]
    assert "#   model: " + str(model).replace("\n", "\\n").replace("\u2028", "\\u2028") in comments
    assert "#   k\\ne: 1: [-1, 1]" in comments
    exact_G_matches_mujoco(model, out, ["q1", HOSTILE["q2"][1]], tendons)


# -- 3. hostile models, generated -----------------------------------------------------------

def hostile_models():
    """(MJCF text, joint names, tendon names) of a two-hinge chain with a fixed and a
    spatial tendon, its names and numbers drawn from what breaks files and parsers."""
    from hypothesis import strategies as st

    piece = st.one_of(
        st.sampled_from(["E", "pi", "sqrt", "x", "f", "lambda", "if", "None", "base", "o", "M_",
                         "_a", "\n", "\r", "\x85", "\u2028", "\u2029", '"', "'", "<", ">", "&",
                         "&amp;", "#", ": ", "- ", "{", "}", "[", "]", "\\", " ", "\t", "\u202e",
                         "\ufeff", "é", "中", "\U0001f600", "%", ","]),
        st.text(st.characters(exclude_categories=("Cs",), exclude_characters="\x00"), min_size=1,
                max_size=3))
    name = st.lists(piece, min_size=1, max_size=4).map("".join)
    number = st.integers(-50, 50).map(lambda mm: mm / 1000)  # m, to the mm: the solver stays quick
    bad = st.sampled_from(["nan", "inf", "-inf", "1e200", "-1e300", "1e6", "-2e6", "1e400"])
    ranges = ["-1 1", "-0.5 0.8"]
    bad_ranges = ["0 0", "1 -1", "nan 0", "-1e7 1e7", "-1 inf"]

    @st.composite
    def models(draw):
        joints = draw(st.lists(name, min_size=2, max_size=2, unique=True))
        tendons = draw(st.lists(name, min_size=2, max_size=2, unique=True))
        title = draw(name)
        values = [repr(draw(number)) for _ in range(6)] + ["0.04", draw(st.sampled_from(ranges)),
                                                           draw(st.sampled_from(ranges)), "0.0"]
        spoiled = draw(st.one_of(st.none(), st.integers(0, len(values) - 1)))  # at most one
        if spoiled is not None:
            values[spoiled] = draw(st.sampled_from(bad_ranges) if spoiled in (7, 8) else bad)
        x, length, ranges_, z = values[:6], values[6], values[7:9], values[9]
        coef = x[5]
        text = two().replace('<mujoco model="two">', f"<mujoco model={xml(title)}>")
        for old, new in [('pos="-0.05 -0.01 0"', f'pos="-0.05 {x[0]} 0"'),
                         ('pos="0.02 -0.008 0"', f'pos="{x[1]} {x[2]} 0"'),
                         ('<body name="b2" pos="0.04 0 0">', f'<body name="b2" pos="{length} 0 0">'),
                         ('pos="0.015 -0.006 0"', f'pos="{x[3]} {x[4]} {z}"'),
                         ('coef="0.01"', f'coef="{coef}"'), ('range="-1 1"', f'range="{ranges_[0]}"'),
                         ('range="-1 1"', f'range="{ranges_[1]}"')]:
            text = text.replace(old, new, 1)
        names = dict(zip(["q1", "q2", "fx", "flex"], joints + tendons))  # in one pass
        text = re.sub(r'"(q1|q2|fx|flex)"', lambda found: xml(names[found.group(1)]), text)
        return text, joints, tendons

    return models()


def xml(value: str) -> str:
    """An XML attribute value holding ``value`` exactly: markup characters and anything not
    printable ASCII as character references."""
    return '"' + "".join(c if " " <= c <= "~" and c not in '&<>"' else f"&#{ord(c)};"
                         for c in value) + '"'


def hostile_case(folder, text, joints, tendons):
    """Import: a located error in the model, or a file that reads back to exactly what
    was meant and whose G is MuJoCo's."""
    from helpers.mujoco_witness import moment_arms, network_G

    import yaml

    model = write_model(folder, text)
    try:
        imported = api.import_mujoco(str(model), joints, tendons, name="hostile")
    except FingerlikeError as exc:
        assert not isinstance(exc, api.UsageError if hasattr(api, "UsageError") else ()), exc
        for d in exc.diagnostics:
            assert d.severity == "error" and d.code != "internal", d.format()
            assert d.location is not None and d.location.path == str(model), d.format()
            assert d.location.line >= 1 and d.location.col >= 1, d.format()
        return "refused"
    out = folder / "hostile.yaml"
    out.write_text(imported.text)
    written = imported.text
    assert len(written.splitlines()) == written.count("\n")
    assert set(yaml.safe_load(written)) == {"fingerlike", "name", "title", "description",
                                            "configuration", "inputs", "nodes", "branches",
                                            "geometry", "mechanism"}
    network = api.load(str(out))
    assert network.name == "hostile" and len(network.configuration) == 2
    labels = [b.label for b in network.branches if b.name.startswith("M_")]
    assert [unescape(label.split(" (MuJoCo tendon ")[0]) for label in labels] == tendons
    low, high = [], []
    for line in written.splitlines()[:20]:  # the ranges the file says it was fitted over
        found = re.match(r"#   (.*): \[(\S+), (\S+)\]$", line)
        if found and unescape(found.group(1)) in joints:
            low.append(float(found.group(2)))
            high.append(float(found.group(3)))
    poses = np.array(low) + (np.array(high) - np.array(low)) * np.random.default_rng(2).random((20, 2))
    arms = moment_arms(model, joints, tendons, poses)
    G = network_G(network, poses)
    for c, tendon in enumerate(imported.tendons):
        error = np.abs(G[:, :, c] + arms[:, c, :]).max()
        if tendon.kind == "fitted":
            assert error <= 2 * tendon.errors.largest + 1e-12
        else:
            assert error <= 1e-9 * max(np.abs(arms[:, c, :]).max(), 1e-9)
    return "written"


@needs_mujoco
def test_hostile_models_are_refused_at_their_place_or_written_exactly(tmp_path_factory):
    from hypothesis import given, settings

    outcomes = []

    @settings(max_examples=max(1, round(0.08 * settings.default.max_examples)))
    @given(hostile_models())
    def run(case):
        outcomes.append(hostile_case(tmp_path_factory.mktemp("hostile"), *case))

    run()
    assert "written" in outcomes and "refused" in outcomes  # both kinds were tried


# -- 8. MuJoCo's fitted tendons are bounded too ---------------------------------------------

WRAP = two().replace('mass="0.02"/>', 'mass="0.02"/><geom name="g1" type="cylinder" '
                     'size="0.008 0.005" contype="0" conaffinity="0"/><site name="side1" '
                     'pos="0 -0.02 0"/>').replace(
    "</tendon>", '<spatial name="wrapped"><site site="o"/><geom geom="g1" sidesite="side1"/>'
    '<site site="s1"/><site site="s2"/></spatial></tendon>')


@needs_mujoco
def test_a_fitted_tendon_samples_within_the_design_bound_or_says_how_to_fit_it(tmp_path,
                                                                             monkeypatch):
    import fingerlike_cli.interop.moment_fit as moment_fit

    model = write_model(tmp_path, WRAP)
    # degree 3 over 2 joints: 10 coefficients; 150 poses of a length and 2 moment arms each
    # are 4500 entries; within 3000, 100 poses (300 rows, 30 a coefficient) still fit
    monkeypatch.setattr(moment_fit, "MAX_DESIGN_ENTRIES", 3000)
    imported = api.import_mujoco(str(model), "q1,q2", "wrapped")
    assert imported.tendons[0].kind == "fitted" and imported.tendons[0].fit_poses == 100
    assert "least squares on 100 poses' lengths and moment arms" in imported.text
    monkeypatch.setattr(moment_fit, "MAX_DESIGN_ENTRIES", 299)  # 9 poses: too few to fit
    with pytest.raises(FingerlikeError) as caught:
        api.import_mujoco(str(model), "q1,q2", "wrapped")
    (diagnostic,) = caught.value.diagnostics
    assert str(diagnostic.location) == position(WRAP, '<spatial name="wrapped"', model)
    assert diagnostic.message == ("the tendon `wrapped` is too large to fit: a degree-3 polynomial "
                                  "over 2 joints has 10 coefficients, and fitting them needs a "
                                  "least-squares matrix of more than the 299 entries fingerlike "
                                  "fits: lower --degree, or choose fewer joints")


def test_a_fitted_length_too_long_for_a_route_is_an_error_at_the_table(tmp_path, monkeypatch):
    import fingerlike_cli.core.expr as expr

    q = np.random.default_rng(6).random((40, 2))
    table = write_arms(tmp_path / "arms.csv", q, cubic_arms(q), ["# two tendons"])
    monkeypatch.setattr(expr, "MAX_EXPRESSION_CHARS", 60)
    with pytest.raises(FingerlikeError) as caught:
        api.import_arms(str(table), JOINTS, TENDONS)
    (diagnostic,) = caught.value.diagnostics
    assert str(diagnostic.location) == f"{table}:2:1"
    assert re.fullmatch(r"the degree-3 polynomial fitted to `FDP` is \d+ characters long, more "
                        r"than the 60 a route length may have: lower --degree, or choose fewer "
                        r"joints", diagnostic.message)


# -- more of each message, through the CLI ----------------------------------------------------

@needs_mujoco
def test_a_tendon_constraint_on_a_chosen_tendon_is_an_error_even_where_no_joint_moves_it(tmp_path):
    text = two('<equality><tendon name="tt" tendon1="fx" polycoef="0 0 0 0 0"/></equality>',
               **{'<joint joint="q2" coef="-0.004"/>': ""})  # fx over q1 alone, q2 chosen
    refused(tmp_path, text, "q2", "fx,flex", '<tendon name="tt"', "the equality constraint `tt` "
            "(tendon `fx` held constant) ties a chosen tendon")


@needs_mujoco
@pytest.mark.parametrize("joint, found", [
    ('<joint name="q2" axis="0 0 1"/>', "warning: the joint `q2` is unlimited in the model: its "
     "range is taken as [-pi, pi] (--range to change it)"),
    ('<joint name="q2" axis="0 0 1" range="-1 1" limited="false"/>', "warning: the joint `q2` is "
     "not limited in the model, so MuJoCo does not keep it in its range `-1 1`; the import uses "
     "that range all the same"),
    ('<joint name="q2" type="slide" axis="1 0 0"/>', "error: the slide joint `q2` has no range in "
     "the model: give the range it moves over in the model, or with --range q2=LOW:HIGH"),
])
def test_a_joint_without_a_usable_range_is_said_at_the_joint(tmp_path, joint, found):
    text = two().replace('<joint name="q2" axis="0 0 1" range="-1 1"/>', joint)
    model = write_model(tmp_path, text)
    out = tmp_path / "out.yaml"
    result = cli("import", model, "--joints", "q1,q2", "--tendons", "fx", "-o", out)
    where = position(text, joint, model)
    if "range=" in joint:
        where = position(text, text.index(joint) + joint.index('range="') + len('range="'), model)
    assert f"{where}: {found}" in result.stderr, result.stderr
    assert result.returncode == (1 if "error" in found else 0) and "Traceback" not in result.stderr
    assert out.exists() == (result.returncode == 0)


SPLIT = two().replace('<site name="s1" pos="0.02 -0.008 0"/>', '<site name="s1" pos="0.02 -0.008 0"/>'
                      '<site name="e1" pos="0.03 0.005 0"/>').replace(
    '<site name="s2" pos="0.015 -0.006 0"/>', '<site name="s2" pos="0.015 -0.006 0"/>'
    '<site name="c1" pos="0.005 0.004 0"/>').replace(
    "</tendon>", '<spatial name="b"><site site="o"/><site site="e1"/><pulley divisor="2"/>'
    '<site site="e1"/><site site="s2"/><pulley divisor="2"/><site site="e1"/><site site="c1"/>'
    '</spatial></tendon>').replace('name="flex"', 'name="b_a"')


@needs_mujoco
def test_names_a_split_tendon_makes_may_not_be_another_tendons(tmp_path):
    refused(tmp_path, SPLIT, "q1,q2", "b_a,b", '<spatial name="b">', "the tendons `b_a` and `b` "
            "would both make `b_a` in the network (a tendon split by a pulley makes its name "
            "with _a, _b, _1, _2)")
    model, out = tmp_path / "model.xml", tmp_path / "out.yaml"
    result = cli("import", model, "--joints", "q1,q2", "--tendons", "b", "-o", out)
    assert result.returncode == 0, result.stderr  # alone, it is the pulley element
    exact_G_matches_mujoco(model, out, ["q1", "q2"], ["b"])


@needs_mujoco
def test_a_name_too_long_for_the_network_is_an_error_at_its_element(tmp_path):
    long = "j" * 101
    text = two().replace('"q2"', f'"{long}"')
    model = write_model(tmp_path, text)
    result = cli("import", model, "--joints", f"q1,{long}", "--tendons", "fx")
    assert_located_error(result, position(text, f'<joint name="{long}"', model),
                         "has a name of 101 characters, more than the 100 of a network name")


@needs_mujoco
def test_what_mujoco_refuses_is_an_error_at_the_element_it_names(tmp_path):
    text = two().replace('<joint name="q2" axis="0 0 1" range="-1 1"/>',
                         '<joint name="q2" type="bogus"/>')
    model = write_model(tmp_path, text)
    result = cli("import", model, "--joints", "q1", "--tendons", "fx")
    assert_located_error(result, position(text, '<joint name="q2"', model),
                         "MuJoCo cannot load this model: XML Error: invalid keyword: 'bogus'")


def test_a_table_without_joints_lists_its_columns(tmp_path):
    table = write_arms(tmp_path / "arms.csv", np.zeros((3, 2)), np.zeros((3, 2, 2)), ["# note"])
    result = cli("import", table, "--tendons", "FDP")
    assert_located_error(result, f"{table}:2:1", "give --joints (the angle columns) and --tendons "
                         "(the tendons whose moment arms it has): the header's columns are `mcp`, "
                         "`pip`, `FDP@mcp`, `FDP@pip`, `EDC@mcp`, `EDC@pip`")
