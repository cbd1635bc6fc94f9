"""Tests of derive.params: the robot file, the validator and the parameter-vector builder."""

from __future__ import annotations

import dataclasses
import logging
import math
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from derive import layout
from derive import params as dp

REAL = dp.DEFAULT_ROBOT_FILE
REAL_TEXT = REAL.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def robot() -> dp.RobotModelFile:
    return dp.load_robot(REAL)


# --------------------------------------------------------------------------------------
# The real file
# --------------------------------------------------------------------------------------


def test_real_file_loads(robot: dp.RobotModelFile) -> None:
    assert robot.schema == "ph15-robot/1"
    assert set(robot.sets) == {"cavusoglu2002", "mahi_cad"}
    assert robot.mechanism == {"be": (2, "O"), "df": (3, "O"), "a": (3, "E"), "c": (2, "D")}
    for pset in robot.sets.values():
        assert tuple(pset.bodies) == layout.BODIES
        assert pset.payload_mass == 0.0
        for body in pset.bodies.values():
            assert (body.rotates_with, body.pivot) == robot.mechanism[body.name]
            assert set(body.sources) == {"mass_kg", "com_m", "inertia_kg_m2"}
            assert all(s.strip() for s in body.sources.values())


def test_default_file_is_in_repo() -> None:
    assert REAL == Path(__file__).resolve().parents[1] / "params" / "phantom_premium_1_5a.toml"
    assert REAL.is_file()


def test_loaded_objects_are_frozen(robot: dp.RobotModelFile) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.sets["mahi_cad"].bodies["a"].mass = 1.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.device.rotor_inertia = 0.0  # type: ignore[misc]


def test_set_values(robot: dp.RobotModelFile) -> None:
    c = robot.sets["cavusoglu2002"]
    assert (c.gravity, c.l1, c.l2, c.l3) == (9.81, 0.215, 0.170, 0.0325)
    assert c.turret_Iyy == pytest.approx(11.87e-4, rel=1e-12)
    m = robot.sets["mahi_cad"]
    assert (m.gravity, m.l1, m.l2, m.l3) == (9.80665, 0.209550, 0.169545, 0.031750)
    # C02's rods: transverse inertia m l^2 / 12 (phantom_model.md §2.2).
    a, cc = c.bodies["a"], c.bodies["c"]
    assert a.inertia_com[0][0] == pytest.approx(a.mass * c.l2**2 / 12, rel=1e-3)
    assert cc.inertia_com[0][0] == pytest.approx(cc.mass * c.l1**2 / 12, rel=1e-3)
    assert a.com == (0.0, -c.l2 / 2, 0.0)
    assert cc.com == (0.0, 0.0, c.l1 / 2)


def test_mahi_turret_reduces_to_axial_moment(robot: dp.RobotModelFile) -> None:
    assert abs(robot.sets["mahi_cad"].turret_Iyy - 1.04913e-3) < 1e-8
    # Independent recomputation from the §2.3 table.
    m, rx, rz = 0.36159, 0.013964, -0.010486
    assert robot.sets["mahi_cad"].turret_Iyy == pytest.approx(9.3887e-4 + m * (rx**2 + rz**2))


def test_c02_pivot_tensors_moved_to_com(robot: dp.RobotModelFile) -> None:
    c = robot.sets["cavusoglu2002"]
    be, df = c.bodies["be"], c.bodies["df"]
    l5, l6 = -0.0368, 0.0527
    m_be, m_df = 0.2359, 0.1906
    assert m_be * l5**2 == pytest.approx(3.19e-4, rel=2e-3)
    assert m_df * l6**2 == pytest.approx(5.29e-4, rel=2e-3)
    # be: COM on the z axis, so m l5^2 comes off xx and yy, zz unchanged.
    want_be = np.diag([11.09e-4 - m_be * l5**2, 10.06e-4 - m_be * l5**2, 0.591e-4])
    # df: COM on the y axis, so m l6^2 comes off xx and zz, yy unchanged.
    want_df = np.diag([7.11e-4 - m_df * l6**2, 0.629e-4, 6.246e-4 - m_df * l6**2])
    np.testing.assert_allclose(be.inertia_com, want_be, rtol=0, atol=1e-15)
    np.testing.assert_allclose(df.inertia_com, want_df, rtol=0, atol=1e-15)
    assert be.inertia_about == df.inertia_about == "pivot"
    np.testing.assert_allclose(be.inertia_given, np.diag([11.09e-4, 10.06e-4, 0.591e-4]))
    for name in ("a", "c"):
        assert c.bodies[name].inertia_about == "com"
        assert c.bodies[name].inertia_com == c.bodies[name].inertia_given


def test_waivers_exactly_on_c02_be_df(robot: dp.RobotModelFile) -> None:
    found = {
        (sname, bname)
        for sname, pset in robot.sets.items()
        for bname, body in pset.bodies.items()
        if body.triangle_waiver is not None
    }
    assert found == {("cavusoglu2002", "be"), ("cavusoglu2002", "df")}
    assert set(robot.sets["cavusoglu2002"].waivers) == {"be", "df"}
    assert robot.sets["mahi_cad"].waivers == {}
    for name in ("be", "df"):
        assert "triangle" in robot.sets["cavusoglu2002"].waivers[name].lower()


def test_waiver_is_logged(caplog: pytest.LogCaptureFixture) -> None:
    """Every waiver is logged (at INFO: it is documented and expected) when the file loads."""
    with caplog.at_level(logging.INFO, logger="derive.params"):
        dp.load_robot(REAL)
    msgs = [r.getMessage() for r in caplog.records if r.levelno == logging.INFO]
    assert any("sets.cavusoglu2002.bodies.be" in m and "triangle" in m for m in msgs)
    assert any("sets.cavusoglu2002.bodies.df" in m and "triangle" in m for m in msgs)
    assert not any("mahi_cad" in m for m in msgs)


def test_c02_tensors_really_violate_triangle(robot: dp.RobotModelFile) -> None:
    """The physical finding the waivers document: not a rigid body, about O or about the COM."""
    for name in ("be", "df"):
        body = robot.sets["cavusoglu2002"].bodies[name]
        for tensor in (body.inertia_given, body.inertia_com):
            with pytest.raises(dp.InertiaError) as exc:
                dp.check_inertia_tensor(tensor)
            assert exc.value.kind == "triangle"
            dp.check_inertia_tensor(tensor, allow_triangle_violation=True)


def test_device(robot: dp.RobotModelFile) -> None:
    d = robot.device
    assert d.gear_ratio == (13.3, 11.2, 11.2)
    assert d.rotor_inertia == 1.03e-6
    assert d.encoder_counts_per_rev == 4096
    np.testing.assert_allclose(d.joint_resolution, (1.153e-4, 1.370e-4, 1.370e-4), rtol=1e-3)
    np.testing.assert_allclose(d.reflected_rotor_inertia, (1.82e-4, 1.29e-4, 1.29e-4), rtol=2e-3)
    # Joint torque limits are eta times the motor's nominal / stall torque (phantom_model.md §5).
    np.testing.assert_allclose(d.torque_continuous, np.multiply(d.gear_ratio, 0.0286), rtol=2e-3)
    np.testing.assert_allclose(d.torque_peak, np.multiply(d.gear_ratio, 0.129), rtol=2e-3)
    assert d.joint_lower == (-1.5708, -1.07, -0.40)
    assert d.joint_upper == (1.5708, 1.97, 2.92)
    assert (d.coupling_lower, d.coupling_upper) == (-0.93, 0.95)
    assert d.friction_viscous == (5e-4,) * 3 and d.friction_coulomb == (0.01,) * 3
    assert d.friction_smoothing == 10.0
    assert (d.hard_stop_stiffness, d.hard_stop_damping) == (10.0, 0.1)
    assert "1.08e-6" in d.sources["rotor_inertia_kg_m2"]


# --------------------------------------------------------------------------------------
# Parameter vector
# --------------------------------------------------------------------------------------


def test_parameter_vector_layout(robot: dp.RobotModelFile) -> None:
    pset, dev = robot.sets["mahi_cad"], robot.device
    p = dp.parameter_vector(pset, dev)
    assert len(p) == layout.NP
    assert all(isinstance(x, float) for x in p)
    ix = layout.INDEX
    assert p[ix["gravity"]] == 9.80665
    assert (p[ix["l1"]], p[ix["l2"]], p[ix["l3"]]) == (pset.l1, pset.l2, pset.l3)
    assert p[ix["turret_Iyy"]] == pset.turret_Iyy
    assert p[ix["payload_mass"]] == 0.0
    assert (p[ix["rotor_1"]], p[ix["rotor_2"]], p[ix["rotor_3"]]) == (0.0, 0.0, 0.0)
    for name in layout.BODIES:
        b = pset.bodies[name]
        i = b.inertia_com
        assert p[ix[f"{name}.m"]] == b.mass
        assert (p[ix[f"{name}.rx"]], p[ix[f"{name}.ry"]], p[ix[f"{name}.rz"]]) == b.com
        assert (p[ix[f"{name}.Ixx"]], p[ix[f"{name}.Iyy"]], p[ix[f"{name}.Izz"]]) == (
            i[0][0],
            i[1][1],
            i[2][2],
        )
        assert (p[ix[f"{name}.Ixy"]], p[ix[f"{name}.Ixz"]], p[ix[f"{name}.Iyz"]]) == (
            i[0][1],
            i[0][2],
            i[1][2],
        )
    # Full tensor entries, sign included: MAHI be has I_xz = -2.296e-5 (§2.3 table).
    assert p[ix["be.Ixz"]] == -2.296e-5
    assert p[ix["df.Ixy"]] == 7.45e-6


def test_parameter_vector_options(robot: dp.RobotModelFile) -> None:
    pset, dev = robot.sets["cavusoglu2002"], robot.device
    ix = layout.INDEX
    p = dp.parameter_vector(pset, dev, payload_mass=0.022, rotor_inertia=True)
    assert p[ix["payload_mass"]] == 0.022
    for k in range(3):
        assert p[ix[f"rotor_{k + 1}"]] == pytest.approx(1.03e-6 * dev.gear_ratio[k] ** 2)
    assert dp.parameter_vector(pset, dev, payload_mass=0)[ix["payload_mass"]] == 0.0
    assert dp.load_parameter_vector(
        "cavusoglu2002", REAL, rotor_inertia=True
    ) == dp.parameter_vector(pset, dev, rotor_inertia=True)


@pytest.mark.parametrize("bad", [-1e-3, math.nan, math.inf, -math.inf, True, "0.02"])
def test_parameter_vector_rejects_bad_payload(robot: dp.RobotModelFile, bad: object) -> None:
    pset, dev = robot.sets["mahi_cad"], robot.device
    with pytest.raises(ValueError, match="payload_mass"):
        dp.parameter_vector(pset, dev, payload_mass=bad)  # type: ignore[arg-type]


def test_load_parameter_vector_unknown_set() -> None:
    with pytest.raises(dp.ParameterFileError) as exc:
        dp.load_parameter_vector("nope")
    e = exc.value
    assert e.key == "sets.nope"
    assert "cavusoglu2002" in str(e) and "mahi_cad" in str(e)
    assert REAL.name in str(e)


# --------------------------------------------------------------------------------------
# Independent numeric body model: checks the file's numbers against phantom_model.md §4
# --------------------------------------------------------------------------------------


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rxn(a: float) -> np.ndarray:
    """R_x(-a)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


def _points(pset: dp.ParameterSet, q: np.ndarray) -> dict[str, np.ndarray]:
    l1, l2, l3 = pset.l1, pset.l2, pset.l3
    origin = np.array([0.0, l2, -l1])
    u = np.array([0.0, math.sin(q[1]), math.cos(q[1])])
    v = np.array([0.0, -math.cos(q[2]), math.sin(q[2])])
    piv = {"O": np.zeros(3), "E": l1 * u, "D": l3 * v}
    out = {"tip": origin + _ry(q[0]) @ (l1 * u + l2 * v)}
    for name, b in pset.bodies.items():
        w = piv[b.pivot] + _rxn(q[b.rotates_with - 1]) @ np.array(b.com)
        out[name] = origin + _ry(q[0]) @ w
    return out


def _mass_matrix_and_gravity(
    pset: dp.ParameterSet, q: tuple[float, float, float]
) -> tuple[np.ndarray, np.ndarray]:
    qa = np.array(q, dtype=float)
    h = 1e-6
    jac: dict[str, np.ndarray] = {}
    for k in range(3):
        dq = np.zeros(3)
        dq[k] = h
        plus, minus = _points(pset, qa + dq), _points(pset, qa - dq)
        for name in plus:
            jac.setdefault(name, np.zeros((3, 3)))[:, k] = (plus[name] - minus[name]) / (2 * h)
    m = np.zeros((3, 3))
    m[0, 0] += pset.turret_Iyy
    grav = np.zeros(3)
    for name, b in pset.bodies.items():
        k = b.rotates_with - 1
        jw = np.zeros((3, 3))
        jw[:, 0] = (0.0, 1.0, 0.0)
        jw[:, k] = -_ry(qa[0]) @ np.array([1.0, 0.0, 0.0])
        rb = _ry(qa[0]) @ _rxn(qa[k])
        i_world = rb @ np.array(b.inertia_com) @ rb.T
        m += b.mass * jac[name].T @ jac[name] + jw.T @ i_world @ jw
        grav += pset.gravity * b.mass * jac[name][1, :]
    m += pset.payload_mass * jac["tip"].T @ jac["tip"]
    grav += pset.gravity * pset.payload_mass * jac["tip"][1, :]
    return m, grav


_QS = {"q0": (0.0, 0.0, 0.0), "qB": (0.3, 0.5, 0.2), "qC": (-0.5, 0.2, 0.9)}

# phantom_model.md §4: (M11, M12, M13, M22, M23, M33, g2, g3)
# fmt: off
_REFERENCE = {
    "cavusoglu2002": {
        "q0": (3.57348e-3, 0, 0, 2.42640e-3, 0, 9.31886e-4, -1.62980e-2, 0),
        "qB": (3.24309e-3, 0, 0, 2.42640e-3, -1.34801e-4, 9.31886e-4, -1.43029e-2, -1.46529e-2),
        "qC": (4.66459e-3, 0, 0, 2.42640e-3, 2.93859e-4, 9.31886e-4, -1.59732e-2, -5.77744e-2),
    },
    "mahi_cad": {
        "q0": (
            3.99487e-3, -4.40907e-7, -5.21760e-5, 2.72364e-3, 1.33129e-7, 8.88776e-4,
            -1.16802e-2, 1.29284e-3,
        ),
        "qB": (
            3.53469e-3, 2.11225e-5, -5.18826e-5, 2.72364e-3, -1.10625e-4, 8.88776e-4,
            -1.01712e-2, -1.60692e-2,
        ),
        "qC": (
            4.99004e-3, 8.48120e-6, -3.53773e-5, 2.72364e-3, 2.41535e-4, 8.88776e-4,
            -1.14146e-2, -6.75510e-2,
        ),
    },
}
# fmt: on


@pytest.mark.parametrize("set_name", sorted(_REFERENCE))
@pytest.mark.parametrize("qname", sorted(_QS))
def test_file_reproduces_reference_tables(
    robot: dp.RobotModelFile, set_name: str, qname: str
) -> None:
    """Transcription check: the loaded numbers give phantom_model.md §4's M(q) and g(q)."""
    m, g = _mass_matrix_and_gravity(robot.sets[set_name], _QS[qname])
    got = (m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2], g[1], g[2])
    np.testing.assert_allclose(got, _REFERENCE[set_name][qname], rtol=2e-5, atol=2e-11)
    np.testing.assert_allclose(m, m.T, atol=1e-12)
    assert abs(g[0]) < 1e-12


# --------------------------------------------------------------------------------------
# Rejections: each writes a modified copy of the real file
# --------------------------------------------------------------------------------------


def _sub(old: str, new: str) -> Callable[[str], str]:
    def edit(text: str) -> str:
        assert text.count(old) == 1, f"mutation target not unique: {old!r}"
        return text.replace(old, new)

    return edit


def _drop_line(prefix: str) -> Callable[[str], str]:
    def edit(text: str) -> str:
        lines = text.splitlines(keepends=True)
        hits = [i for i, line in enumerate(lines) if line.startswith(prefix)]
        assert len(hits) == 1, f"line prefix not unique: {prefix!r}"
        del lines[hits[0]]
        return "".join(lines)

    return edit


def _append(extra: str) -> Callable[[str], str]:
    return lambda text: text + "\n" + extra


def _drop_section(header: str) -> Callable[[str], str]:
    """Remove a [table] and its body up to the next table header."""

    def edit(text: str) -> str:
        start = text.index(header + "\n")
        nxt = re.search(r"^\[", text[start + len(header) :], flags=re.M)
        end = len(text) if nxt is None else start + len(header) + nxt.start()
        return text[:start] + text[end:]

    return edit


_MAHI_A_SECTION = REAL_TEXT[REAL_TEXT.index("[sets.mahi_cad.bodies.a]") :].split("\n\n")[0]

# (id, mutation, expected dotted key, reason keyword)
_REJECTIONS: list[tuple[str, Callable[[str], str], str, str]] = [
    ("toml-syntax", _append("this is = = not toml"), "<toml>", "syntax"),
    ("duplicate-key", _append('[device]\ndescription = "again"'), "<toml>", "syntax"),
    ("schema", _sub('schema = "ph15-robot/1"', 'schema = "ph15-robot/2"'), "schema", "schema"),
    ("missing-top", _drop_line("robot = "), "robot", "missing"),
    (
        "missing-key",
        _drop_line("l3_m = { value = 0.0325,"),
        "sets.cavusoglu2002.l3_m",
        "missing",
    ),
    (
        "unknown-key-typo",
        _sub("mass_kg = { value = 0.02622,", "mass_kgg = { value = 0.02622,"),
        "sets.mahi_cad.bodies.a.mass_kgg",
        "unknown",
    ),
    (
        "unknown-top",
        _sub('schema = "ph15-robot/1"\n', 'schema = "ph15-robot/1"\ncolour = "red"\n'),
        "colour",
        "unknown",
    ),
    (
        "unknown-in-value",
        _sub("{ value = 9.80665, source", '{ value = 9.80665, unit = "m/s^2", source'),
        "sets.mahi_cad.gravity_m_s2.unit",
        "unknown",
    ),
    (
        "unknown-device-key",
        _sub("[device]\n", '[device]\nmax_force_n = { value = 8.5, source = "vendor" }\n'),
        "device.max_force_n",
        "unknown",
    ),
    (
        "com-not-3-vector",
        _sub("[0.0, -0.0523789, 2.423e-5]", "[0.0, -0.0523789]"),
        "sets.mahi_cad.bodies.a.com_m",
        "3-vector",
    ),
    (
        "inertia-not-3x3",
        _sub("[0.0, 5.7e-7, 0.0],", "[0.0, 5.7e-7],"),
        "sets.mahi_cad.bodies.a.inertia_kg_m2",
        "3x3",
    ),
    (
        "bool-for-number",
        _sub("mass_kg = { value = 0.02622,", "mass_kg = { value = true,"),
        "sets.mahi_cad.bodies.a.mass_kg",
        "expected a number",
    ),
    (
        "string-for-number",
        _sub("mass_kg = { value = 0.02622,", 'mass_kg = { value = "0.02622",'),
        "sets.mahi_cad.bodies.a.mass_kg",
        "expected a number",
    ),
    (
        "string-in-vector",
        _sub("[0.0, -0.0523789, 2.423e-5]", '[0.0, "-0.0523789", 2.423e-5]'),
        "sets.mahi_cad.bodies.a.com_m[1]",
        "expected a number",
    ),
    (
        "nan",
        _sub("mass_kg = { value = 0.02622,", "mass_kg = { value = nan,"),
        "sets.mahi_cad.bodies.a.mass_kg",
        "finite",
    ),
    (
        "inf-in-tensor",
        _sub("[0.0, 5.7e-7, 0.0],", "[0.0, inf, 0.0],"),
        "sets.mahi_cad.bodies.a.inertia_kg_m2[1][1]",
        "finite",
    ),
    (
        "mass-zero",
        _sub("mass_kg = { value = 0.02622,", "mass_kg = { value = 0.0,"),
        "sets.mahi_cad.bodies.a.mass_kg",
        "must be > 0",
    ),
    (
        "mass-negative",
        _sub("mass_kg = { value = 0.02622,", "mass_kg = { value = -0.02622,"),
        "sets.mahi_cad.bodies.a.mass_kg",
        "must be > 0",
    ),
    (
        "length-negative",
        _sub("l2_m = { value = 0.169545,", "l2_m = { value = -0.169545,"),
        "sets.mahi_cad.l2_m",
        "must be > 0",
    ),
    (
        "gravity-zero",
        _sub("{ value = 9.80665, source", "{ value = 0, source"),
        "sets.mahi_cad.gravity_m_s2",
        "must be > 0",
    ),
    (
        "payload-negative",
        _sub(
            'payload_mass_kg = { value = 0.0, source = "default: no tip payload; scenarios set '
            "it (e.g. the paper's 22 g / 23 g weights)\" }\n\n# Full",
            'payload_mass_kg = { value = -0.1, source = "x" }\n\n# Full',
        ),
        "sets.mahi_cad.payload_mass_kg",
        "must be >= 0",
    ),
    (
        "inertia-asymmetric",
        _sub("[4.8e-7, 9.1667e-4, -4.1e-7],", "[4.9e-7, 9.1667e-4, -4.1e-7],"),
        "sets.mahi_cad.bodies.be.inertia_kg_m2",
        "not symmetric",
    ),
    (
        "inertia-not-psd",
        _sub("[0.0, 5.7e-7, 0.0],", "[0.0, -5.7e-7, 0.0],"),
        "sets.mahi_cad.bodies.a.inertia_kg_m2",
        "positive semi-definite",
    ),
    (
        "inertia-not-psd-after-parallel-axis",
        # be keeps its tensor, but its COM moves so far out that I_pivot - m r^2 < 0
        _sub("[0.0, 0.0, -0.0368]", "[0.0, 0.0, -0.08]"),
        "sets.cavusoglu2002.bodies.be.inertia_kg_m2",
        "parallel-axis",
    ),
    (
        "triangle-no-waiver",
        _drop_line("triangle_inequality_waiver = \"C02's Ibe"),
        "sets.cavusoglu2002.bodies.be.inertia_kg_m2",
        "triangle inequality",
    ),
    (
        "triangle-mahi",
        _sub("[0.0, 0.0, 6.029e-5],", "[0.0, 0.0, 6.2e-5],"),
        "sets.mahi_cad.bodies.a.inertia_kg_m2",
        "triangle inequality",
    ),
    (
        "waiver-stale",
        _sub(
            _MAHI_A_SECTION,
            _MAHI_A_SECTION + '\ntriangle_inequality_waiver = "not needed"',
        ),
        "sets.mahi_cad.bodies.a.triangle_inequality_waiver",
        "stale",
    ),
    (
        "inertia-about-bad",
        _sub(
            _MAHI_A_SECTION,
            _MAHI_A_SECTION.replace('inertia_about = "com"', 'inertia_about = "tip"'),
        ),
        "sets.mahi_cad.bodies.a.inertia_about",
        "must be one of",
    ),
    (
        "joint-limits-inverted",
        _sub("[-1.5708, -1.07, -0.40]", "[-1.5708, 2.5, -0.40]"),
        "device.joint_lower_rad[1]",
        "inverted",
    ),
    (
        "joint-limits-exclude-home",
        _sub("[-1.5708, -1.07, -0.40]", "[-1.5708, -1.07, 0.1]"),
        "device.joint_lower_rad[2]",
        "home pose",
    ),
    (
        "coupling-inverted",
        _sub("coupling_lower_rad = { value = -0.93,", "coupling_lower_rad = { value = 1.2,"),
        "device.coupling_lower_rad",
        "inverted",
    ),
    (
        "gear-ratio-zero",
        _sub("[13.3, 11.2, 11.2]", "[13.3, 0.0, 11.2]"),
        "device.gear_ratio[1]",
        "must be > 0",
    ),
    (
        "gear-ratio-negative",
        _sub("[13.3, 11.2, 11.2]", "[-13.3, 11.2, 11.2]"),
        "device.gear_ratio[0]",
        "must be > 0",
    ),
    (
        "rotor-negative",
        _sub("rotor_inertia_kg_m2 = { value = 1.03e-6", "rotor_inertia_kg_m2 = { value = -1.03e-6"),
        "device.rotor_inertia_kg_m2",
        "must be >= 0",
    ),
    (
        "torque-zero",
        _sub("[0.380, 0.320, 0.320]", "[0.380, 0.0, 0.320]"),
        "device.torque_continuous_n_m[1]",
        "must be > 0",
    ),
    (
        "torque-continuous-above-peak",
        _sub("[0.380, 0.320, 0.320]", "[0.380, 2.0, 0.320]"),
        "device.torque_continuous_n_m[1]",
        "exceeds the peak",
    ),
    (
        "encoder-not-integer",
        _sub("{ value = 4096,", "{ value = 4096.0,"),
        "device.encoder_counts_per_motor_rev",
        "integer",
    ),
    (
        "set-body-missing",
        _drop_section("[sets.mahi_cad.bodies.c]"),
        "sets.mahi_cad.bodies.c",
        "missing body",
    ),
    (
        "set-body-not-in-mechanism",
        _append(_MAHI_A_SECTION.replace("[sets.mahi_cad.bodies.a]", "[sets.mahi_cad.bodies.z]")),
        "sets.mahi_cad.bodies.z",
        "not in the mechanism",
    ),
    (
        "mechanism-body-missing",
        _drop_section("[mechanism.bodies.c]"),
        "mechanism.bodies.c",
        "missing body",
    ),
    (
        "mechanism-body-unknown",
        _append(
            '[mechanism.bodies.g]\ndescription = "x"\nrotates_with = 2\npivot = "O"\nsource = "x"'
        ),
        "mechanism.bodies.g",
        "unknown body",
    ),
    (
        "rotates-with-bad",
        _sub('tip"\nrotates_with = 3\n', 'tip"\nrotates_with = 4\n'),
        "mechanism.bodies.a.rotates_with",
        "must be one of",
    ),
    (
        "rotates-with-float",
        _sub('tip"\nrotates_with = 3\n', 'tip"\nrotates_with = 3.0\n'),
        "mechanism.bodies.a.rotates_with",
        "must be one of",
    ),
    (
        "pivot-bad",
        _sub('rotates_with = 3\npivot = "E"', 'rotates_with = 3\npivot = "X"'),
        "mechanism.bodies.a.pivot",
        "must be one of",
    ),
    (
        "mechanism-disagrees-with-code",
        _sub('rotates_with = 3\npivot = "E"', 'rotates_with = 3\npivot = "D"'),
        "mechanism.bodies.a",
        "disagrees",
    ),
    (
        "source-missing",
        _sub(
            '{ value = 9.80665, source = "phantom_model.md §2.3, [MAHI] g = 9.80665" }',
            "{ value = 9.80665 }",
        ),
        "sets.mahi_cad.gravity_m_s2.source",
        "source",
    ),
    (
        "source-empty",
        _sub(
            '{ value = 9.80665, source = "phantom_model.md §2.3, [MAHI] g = 9.80665" }',
            '{ value = 9.80665, source = "  " }',
        ),
        "sets.mahi_cad.gravity_m_s2.source",
        "source",
    ),
    (
        "bare-number-no-source",
        _sub(
            'gravity_m_s2 = { value = 9.80665, source = "phantom_model.md §2.3, [MAHI] g = '
            '9.80665" }',
            "gravity_m_s2 = 9.80665",
        ),
        "sets.mahi_cad.gravity_m_s2",
        "source",
    ),
    (
        "turret-both",
        _sub(
            "[sets.mahi_cad.turret]",
            'turret_axial_inertia_kg_m2 = { value = 1e-3, source = "x" }\n[sets.mahi_cad.turret]',
        ),
        "sets.mahi_cad.turret",
        "not both",
    ),
    (
        "turret-neither",
        _drop_line("turret_axial_inertia_kg_m2 = "),
        "sets.cavusoglu2002.turret_axial_inertia_kg_m2",
        "missing",
    ),
    (
        "turret-mass-zero",
        _sub("{ value = 0.36159,", "{ value = 0,"),
        "sets.mahi_cad.turret.mass_kg",
        "must be > 0",
    ),
]


def _write(tmp_path: Path, text: str, name: str = "robot_bad.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("mutate", "key", "keyword"),
    [pytest.param(m, k, w, id=i) for i, m, k, w in _REJECTIONS],
)
def test_rejections(tmp_path: Path, mutate: Callable[[str], str], key: str, keyword: str) -> None:
    path = _write(tmp_path, mutate(REAL_TEXT))
    with pytest.raises(dp.ParameterFileError) as exc:
        dp.load_robot(path)
    err = exc.value
    msg = str(err)
    assert path.name in msg
    assert err.path == path
    assert err.key.startswith(key), (err.key, key)
    assert key in msg
    assert keyword.lower() in err.reason.lower()
    assert msg == f"{path}: {err.key}: {err.reason}"
    assert isinstance(err, ValueError)


def test_empty_waiver_rejected(tmp_path: Path) -> None:
    text = re.sub(
        r"^triangle_inequality_waiver = \"C02's Idf.*$",
        'triangle_inequality_waiver = "  "',
        REAL_TEXT,
        count=1,
        flags=re.M,
    )
    assert text != REAL_TEXT
    path = _write(tmp_path, text)
    with pytest.raises(dp.ParameterFileError) as exc:
        dp.load_robot(path)
    assert exc.value.key == "sets.cavusoglu2002.bodies.df.triangle_inequality_waiver"
    assert "non-empty" in exc.value.reason


def test_removing_be_waiver_fails_with_triangle_message(tmp_path: Path) -> None:
    path = _write(tmp_path, _drop_line("triangle_inequality_waiver = \"C02's Ibe")(REAL_TEXT))
    with pytest.raises(dp.ParameterFileError) as exc:
        dp.load_robot(path)
    msg = str(exc.value)
    assert "sets.cavusoglu2002.bodies.be.inertia_kg_m2" in msg
    assert "triangle inequality" in msg
    assert "triangle_inequality_waiver" in msg  # tells the user how to waive it


def test_unreadable_file(tmp_path: Path) -> None:
    path = tmp_path / "does_not_exist.toml"
    with pytest.raises(dp.ParameterFileError) as exc:
        dp.load_robot(path)
    assert exc.value.key == "<toml>"
    assert "does_not_exist.toml" in str(exc.value)
    assert "cannot read" in exc.value.reason


def test_small_file_missing_sections(tmp_path: Path) -> None:
    path = _write(tmp_path, 'schema = "ph15-robot/1"\nrobot = "x"\nframe = "y"\n', "tiny.toml")
    with pytest.raises(dp.ParameterFileError) as exc:
        dp.load_robot(path)
    assert exc.value.key in {"mechanism", "device", "sets"}
    assert "missing" in exc.value.reason
    assert "tiny.toml" in str(exc.value)


def test_wrong_table_type(tmp_path: Path) -> None:
    text = 'schema = "ph15-robot/1"\nrobot = "x"\nframe = "y"\nmechanism = 3\n'
    text += "device = {}\nsets = {}\n"
    path = _write(tmp_path, text, "types.toml")
    with pytest.raises(dp.ParameterFileError) as exc:
        dp.load_robot(path)
    assert exc.value.key == "mechanism"
    assert "expected a table" in exc.value.reason


def test_nothing_half_loaded(tmp_path: Path) -> None:
    """An error in the very last value still fails the whole load (no partial result)."""
    dp.load_robot(_write(tmp_path, REAL_TEXT, "copy.toml"))  # an unchanged copy loads
    bad = _write(tmp_path, _sub("[0.0, 0.0, 8.9e-7],", "[0.0, 0.0, nan],")(REAL_TEXT))
    with pytest.raises(dp.ParameterFileError) as exc:
        dp.load_robot(bad)
    assert exc.value.key == "sets.mahi_cad.bodies.c.inertia_kg_m2[2][2]"


# --------------------------------------------------------------------------------------
# Property tests of the inertia check
# --------------------------------------------------------------------------------------

_coord = st.floats(min_value=-0.5, max_value=0.5, allow_nan=False, allow_subnormal=False)
_mass = st.floats(min_value=1e-4, max_value=1.0, allow_nan=False, allow_subnormal=False)
_points_st = st.lists(st.tuples(_mass, _coord, _coord, _coord), min_size=1, max_size=8)


def _point_tensor(points: list[tuple[float, float, float, float]], about: np.ndarray) -> np.ndarray:
    out = np.zeros((3, 3))
    for m, x, y, z in points:
        r = np.array([x, y, z]) - about
        out += m * (float(r @ r) * np.eye(3) - np.outer(r, r))
    return out


@settings(max_examples=300, deadline=None)
@given(_points_st)
def test_point_mass_tensors_pass(points: list[tuple[float, float, float, float]]) -> None:
    masses = np.array([p[0] for p in points])
    xyz = np.array([p[1:] for p in points])
    com = masses @ xyz / masses.sum()
    i_origin = _point_tensor(points, np.zeros(3))
    i_com = _point_tensor(points, com)
    for tensor in (i_origin, i_com):
        lam = dp.check_inertia_tensor(tensor)
        assert lam[0] <= lam[1] <= lam[2]
    # The parallel-axis helper recovers the COM tensor from the tensor about the origin.
    np.testing.assert_allclose(
        dp.parallel_axis_to_com(i_origin, float(masses.sum()), com),
        i_com,
        atol=1e-12 * max(1.0, float(np.abs(i_origin).max())),
    )


def _rotation(quat: tuple[float, float, float, float]) -> np.ndarray:
    w, x, y, z = np.array(quat) / np.linalg.norm(quat)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


_unit = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False, allow_subnormal=False)


@settings(max_examples=300, deadline=None)
@given(
    a=st.floats(min_value=1e-7, max_value=1e-2),
    b=st.floats(min_value=1e-7, max_value=1e-2),
    excess=st.floats(min_value=1e-6, max_value=10.0),
    quat=st.tuples(_unit, _unit, _unit, _unit),
    slot=st.integers(min_value=0, max_value=2),
)
def test_triangle_violation_fails(
    a: float,
    b: float,
    excess: float,
    quat: tuple[float, float, float, float],
    slot: int,
) -> None:
    assume(np.linalg.norm(quat) > 1e-3)
    moments = [a, b]
    moments.insert(slot, (a + b) * (1.0 + excess))
    rot = _rotation(quat)
    tensor = rot @ np.diag(moments) @ rot.T
    tensor = 0.5 * (tensor + tensor.T)
    with pytest.raises(dp.InertiaError) as exc:
        dp.check_inertia_tensor(tensor)
    assert exc.value.kind == "triangle"
    # A waiver-style call accepts it (it is still positive definite).
    dp.check_inertia_tensor(tensor, allow_triangle_violation=True)


def test_waiver_never_excuses_non_psd() -> None:
    with pytest.raises(dp.InertiaError) as exc:
        dp.check_inertia_tensor(np.diag([1e-4, 1e-4, -1e-6]), allow_triangle_violation=True)
    assert exc.value.kind == "psd"


def test_check_inertia_tensor_edge_cases() -> None:
    dp.check_inertia_tensor(np.zeros((3, 3)))  # a point mass about its COM
    dp.check_inertia_tensor(np.diag([1.0, 1.0, 0.0]))  # thin rod: equality case
    dp.check_inertia_tensor(np.diag([1.0, 1.0, 2.0]))  # flat plate: equality case
    with pytest.raises(dp.InertiaError) as exc:
        dp.check_inertia_tensor(np.ones((2, 3)))
    assert exc.value.kind == "shape"
    with pytest.raises(dp.InertiaError) as exc:
        dp.check_inertia_tensor(np.diag([1.0, 1.0, math.nan]))
    assert exc.value.kind == "finite"
    asym = np.diag([1.0, 1.0, 1.0])
    asym[0, 1] = 1e-9
    with pytest.raises(dp.InertiaError) as exc:
        dp.check_inertia_tensor(asym)
    assert exc.value.kind == "symmetry"


def test_huge_finite_tensor_in_a_file_gives_finite_p_or_an_error(tmp_path: Path) -> None:
    """A body's inertia with finite entries near the float maximum passes the tensor check
    (scaled) but once overflowed in the loader's own 0.5 (I + I^T): the set loaded with an
    infinite inertia and parameter_vector returned non-finite p. It is now symmetrised
    without the sum (the absurd but finite tensor gives a finite p), and a tensor that is
    not finite after that or after the parallel-axis move is a ParameterFileError naming
    the key."""
    old = """inertia_kg_m2 = { value = [
    [0.959e-4, 0.0, 0.0],
    [0.0, 0.959e-4, 0.0],
    [0.0, 0.0, 0.0051e-4],
]"""
    assert old in REAL_TEXT
    huge = old.replace("0.959e-4", "1e308").replace("0.0051e-4", "1e308")
    path = _write(tmp_path, REAL_TEXT.replace(old, huge))
    try:
        robot = dp.load_robot(path)
    except dp.ParameterFileError as err:
        assert err.key.startswith("sets.cavusoglu2002.bodies.c.inertia_kg_m2"), err.key
        return
    p = dp.parameter_vector(robot.sets["cavusoglu2002"], robot.device)
    assert np.all(np.isfinite(p)), "accepted, but the parameter vector is not finite"


def test_triangle_check_of_a_huge_tensor_is_no_crash() -> None:
    """Fuzz finding P6: the staleness check of a triangle waiver (_triangle_ok) formed
    0.5 (I + I^T) unscaled; with entries near the float maximum that overflowed and numpy's
    eigvalsh raised LinAlgError out of load_robot. It now works on the scaled tensor and
    gives the same answer as before for ordinary tensors (the inequality is scale-free)."""
    big = 1.7e308
    assert dp._triangle_ok(np.diag([big, big, big]))  # equal moments: satisfied
    assert not dp._triangle_ok(np.diag([big, 1.0, 1.0]))  # one moment >> the others
    assert dp._triangle_ok(np.zeros((3, 3)))
    normal = np.diag([1.109e-3, 1.2e-3, 5.91e-5])
    lam = np.linalg.eigvalsh(normal)
    assert dp._triangle_ok(normal) == bool(lam[2] - lam[0] - lam[1] <= dp.TRIANGLE_RTOL * lam.sum())


def test_huge_finite_tensor_is_an_error_not_a_crash() -> None:
    """Fuzz finding P5: a finite principal moment near the float maximum (1.7e308) made
    0.5 (I + I^T) overflow to Inf, and numpy's eigvalsh raised LinAlgError ('Eigenvalues did
    not converge'). The check now works on the scaled tensor: such a diagonal tensor is a
    valid (if absurd) triangle violation, and moments that overflow when scaled back are an
    InertiaError of kind 'finite'."""
    big = 1.7e308
    with pytest.raises(dp.InertiaError) as exc:
        dp.check_inertia_tensor(np.diag([1.109e-3, big, 5.91e-5]))
    assert exc.value.kind == "triangle"
    lam = dp.check_inertia_tensor(np.diag([1.109e-3, big, 5.91e-5]),
                                  allow_triangle_violation=True)
    assert lam[2] == big and np.all(np.isfinite(lam))
    with pytest.raises(dp.InertiaError) as exc:  # moments (3 big, 0, 0): 3 big overflows
        dp.check_inertia_tensor(np.full((3, 3), big))
    assert exc.value.kind == "finite"
