"""The paper's claims on the real closed loop (sim.engine, C loop), each against a tolerance
derived from the physics of Table I's loop, and a smoke run of every scenario through the CLI.

Notation: K, D the Cartesian stiffness and damping (Table I: 7.5 N/m, 2 sqrt(7.5) N s/m), L =
Y/Mhat = 9.58 1/s the observer bandwidth, m the tip's apparent mass J^-T M J^-1 (+ payload),
mo = J^-T Mhat_obs J^-1 the observer's, W = (0, -m_p g, 0) the payload weight. With the NDOB
on, one Cartesian axis of the loop has the characteristic polynomial
Dn(s) = m s^3 + (L mo + D) s^2 + (D L + K) s + K L (sim.claims.scalar_loop, proven in
test_claims.py); without it m s^2 + D s + K.
"""

from __future__ import annotations

import json
import math
from functools import cache

import numpy as np
import pytest

from sim import claims, config, engine
from sim.__main__ import main
from sim.log import Log

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@cache
def _files() -> dict[str, config.StudyFile]:
    return {f.condition: f for f in config.load_all()}


@cache
def _run(condition: str, run_id: str) -> Log:
    return engine.run(_files()[condition].run(run_id).scenario)


def _window(log: Log, a: float, b: float) -> np.ndarray:
    return (log.t >= a) & (log.t <= b)


def _ramp_lag(sc) -> tuple[float, float]:
    """(|lag| [m] of the V3 loop behind the set-point ramp, ramp end [s]).

    V3 has no velocity feed-forward: following a ramp of speed v, m xdd + D xd + K x = K x_d
    settles to the lag e = D v / K.
    """
    T = sc.controller.setpoint_ramp_time
    v = np.asarray(sc.controller.setpoint) / T  # from the origin (plant q0 = 0: tip at 0)
    return sc.controller.D * float(np.linalg.norm(v)) / sc.controller.K, T


def test_condition3_case10_steady_error_is_weight_over_K(proof):
    """Condition 3 Case-10 (V3, 22 g, NDOB off): at rest J^T K e = J^T W, so the error along y
    is -m g / K exactly; in the window [5, 6] s the ramp's lag D v/K is still decaying, at
    least as fast as e^{-(K/D) t} (the slowest root of m s^2 + D s + K is faster than -K/D),
    which bounds the residue."""
    sc = _files()["condition3"].run("10").scenario
    log = _run("condition3", "10")
    m_p, g = sc.payload[0][1], 9.81  # 22 g; cavusoglu2002 gravity
    K, D = sc.controller.K, sc.controller.D
    lag, T = _ramp_lag(sc)
    a, b = 5.0, 6.0
    tol = lag * math.exp(-(K / D) * (a - T)) + 1e-6
    e_y = float(np.mean((log.x_true - log.x_d)[_window(log, a, b), 1]))
    expected = -m_p * g / K
    assert abs(e_y - expected) <= tol
    proof.record(f"e_y = {e_y * 1e3:.4f} mm, -m g/K = {expected * 1e3:.4f} mm, |diff| "
                 f"{abs(e_y - expected) * 1e3:.4f} mm <= {tol * 1e3:.4f} mm")


def test_condition3_case11_steady_error_vanishes(proof):
    """Condition 3 Case-11 (NDOB on): eq. 11 makes the combined law the ideal V3 at rest, so
    the steady error is 0 up to (a) the observer's residual W e^{-L t} and (b) the ramp lag
    D v/K decaying through the slowest pole of Dn (computed over the extreme tip and
    observer inertias at the set-point)."""
    sc = _files()["condition3"].run("11").scenario
    log = _run("condition3", "11")
    g = claims.gains(sc)
    m_p = sc.payload[0][1]
    q = claims.ik(sc.controller.setpoint)
    lam = np.linalg.eigvalsh(claims.tip_inertia(q) + m_p * np.eye(3))
    lam_o = np.linalg.eigvalsh(claims.tip_inertia(q, joint_inertia=g.mhat))
    p_slow = min(float(np.min(-np.roots(claims.dn_poly(m, mo, g.K, g.D, g.L)).real))
                 for m in lam for mo in lam_o)
    lag, T = _ramp_lag(sc)
    a, b = 5.0, 6.0
    tol = lag * math.exp(-p_slow * (a - T)) + m_p * 9.81 / g.K * math.exp(-g.L * a) + 1e-6
    e = float(np.linalg.norm(np.mean((log.x_true - log.x_d)[_window(log, a, b)], axis=0)))
    assert e <= tol
    proof.record(f"|mean e| = {e * 1e3:.4f} mm <= {tol * 1e3:.4f} mm (slowest pole "
                 f"-{p_slow:.4g} 1/s)")


def test_condition3_pulse_response_is_table_i_physics(proof):
    """The 1-s half-sine's peak deviation equals the scalar-loop prediction from Table I
    (within 3 %: the loop is linear to that level over 14 cm). So the paper's '14 cm'
    (Case-10) is reproduced as the deviation from the pre-disturbance position, while its
    '< 0.5 cm' (Case-11) is not: L = 9.58 1/s cannot reject a 1-s pulse."""
    devs: dict[str, float] = {}
    out = []
    for case, ndob in (("10", False), ("11", True)):
        sc = _files()["condition3"].run(case).scenario
        log = _run("condition3", case)
        pre = float(np.mean(log.x_true[(log.t >= 5.9) & (log.t < 6.0), 1]))
        dev = float(np.max(np.abs(log.x_true[_window(log, 6.0, 8.0), 1] - pre)))
        pred = claims.setpoint_prediction(sc, ndob)
        pm = (pred["t"] >= 5.9) & (pred["t"] < 6.0)
        w = (pred["t"] >= 6.0) & (pred["t"] <= 8.0)
        dev_p = float(np.max(np.abs(pred["y"][w] - np.mean(pred["y"][pm]))))
        assert dev == pytest.approx(dev_p, rel=0.03)
        devs[case] = dev
        out.append(f"Case-{case}: {dev * 100:.3f} cm (scalar loop {dev_p * 100:.3f} cm)")
    assert 0.135 <= devs["10"] < 0.145  # rounds to the paper's 14 cm
    assert devs["11"] > 0.005  # the paper's < 0.5 cm does not hold
    proof.record("; ".join(out) + "; paper: 14 cm and < 0.5 cm")


def test_condition1_cases_00_and_01_differ_by_the_inertia_mismatch(proof):
    """Condition 1 without payload: Case-00 and Case-01 coincide only approximately. With
    Table I's Mhat_obs = 1e-3 I != M(q) the observer estimates (Mhat_obs - M) qdd and the
    loop error becomes e = L (mo - m) / Dn(s) xdd_d, |xdd_d| = R (2 pi/5)^2; the measured
    path difference over the last period lies within the range of that frozen-pose phasor's
    amplitude over the poses of the circle (M(q) varies along it: 0.168-0.172 mm), up to 1 %
    for the quasi-static reading (the pose moves at 1.26 rad/s, 7.6 times slower than the
    observer's L = 9.58 1/s), and is far below the radius. (The velocity filter's
    damping-force error acts on both cases alike.)"""
    sc = _files()["condition1"].run("01").scenario
    a, b = _run("condition1", "00"), _run("condition1", "01")
    m = _window(a, 10.0, 15.0)  # start transient (4 cm, e^{-(K/D) t}) < 1e-7 m by 10 s
    d = float(np.max(np.linalg.norm(a.x_true[m] - b.x_true[m], axis=1)))
    pred = claims.circle_prediction(sc)
    g = claims.gains(sc)
    assert 0.99 * pred["e01_min"] <= d <= 1.01 * pred["e01"]
    R = g.circle_radius
    a_d = R * (2 * math.pi / g.circle_period) ** 2
    proof.record(f"max |x_01 - x_00| = {d * 1e3:.4f} mm, predicted "
                 f"{pred['e01_min'] * 1e3:.4f}-{pred['e01'] * 1e3:.4f} mm from |xdd_d| = "
                 f"{a_d:.4f} m/s^2; {d / R * 100:.2f} % of R: 'coincide' holds approximately")


def test_condition1_case11_tracks_within_the_observer_bound(proof):
    """Condition 1 Case-11 after the start transient: the payload weight W is constant in
    Cartesian space (its estimate error decays as e^{-L t}), but the joint torque J(q)^T W
    changes along the circle; a first-order observer leaves HP_L[J^T W], whose effect on the
    tip is -(1/Dn) d/dt(J^-T J^T W) and so at most max|J^-T Jdot^T W| ||1/Dn||_1 =
    max|J^-T Jdot^T W| / (K L) (real poles). Added to the inertia residual
    [m_p s + L (mo - m)] / Dn xdd_d and the velocity filter's D tau_f xdd_d / |Z|, it bounds
    the tracking error."""
    sc = _files()["condition1"].run("11").scenario
    log = _run("condition1", "11")
    m = _window(log, 10.0, 15.0)
    e = float(np.max(np.linalg.norm((log.x_true - log.x_d)[m], axis=1)))
    pred = claims.circle_prediction(sc)
    bound = pred["e11_inertia"] + pred["e11_weight"] + pred["e_filter"]
    assert pred["inv_dn_l1"] == pytest.approx(pred["KL_inverse"], rel=1e-12)  # real poles
    assert e <= bound
    e10 = float(np.max(np.linalg.norm((_run("condition1", "10").x_true
                                       - _run("condition1", "10").x_d)[m], axis=1)))
    proof.record(f"max error {e * 1e3:.4f} mm <= {bound * 1e3:.4f} mm (inertia "
                 f"{pred['e11_inertia'] * 1e3:.4f} + weight {pred['e11_weight'] * 1e3:.4f} "
                 f"+ filter {pred['e_filter'] * 1e3:.4f}); Case-10: {e10 * 1e3:.2f} mm")


def test_smoke_every_scenario_through_the_cli(tmp_path, proof, capsys):
    """`python -m sim run --quick` runs every case of every scenario file for 0.5 s and writes
    the logs (NPZ, CSV), metrics.json, the claims (md, json) and the figures; the Python
    engine gives the same log as the C loop."""
    out = tmp_path / "sim"
    rc = main(["run", "--quick", "--out", str(out), "--no-progress"])
    text = capsys.readouterr().out
    assert rc == 0, text
    files = list(_files().values())
    n = 0
    for f in files:
        for r in f.runs:
            npz = out / f.condition / f"{r.run_id}.npz"
            csv = out / f.condition / f"{r.run_id}.csv"
            assert npz.exists() and csv.exists()
            n += 1
    metrics = json.loads((out / "metrics.json").read_text())
    assert sum(len(v) for v in metrics["runs"].values()) == n
    assert all(m["quick"] for v in metrics["runs"].values() for m in v.values())
    assert (out / "claims.md").exists() and json.loads((out / "claims.json").read_text())
    pngs = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert len(pngs) == 10
    assert "not evaluated" in text
    log = Log.load_npz(out / "condition3" / "11.npz")
    assert len(log) == 500 and log.stats.engine == "c"
    cols = Log.read_csv(out / "condition3" / "11.csv")
    assert np.array_equal(cols["x_true_y"], log.x_true[:, 1])
    rc = main(["run", "--quick", "--out", str(tmp_path / "py"), "--engine", "python",
               "--condition", "3", "--case", "11", "--no-csv", "--no-figures",
               "--no-progress"])
    assert rc == 0
    assert Log.load_npz(tmp_path / "py" / "condition3" / "11.npz").identical(log)
    assert main(["run", "--condition", "7", "--out", str(tmp_path / "x")]) == 2
    proof.record(f"{n} runs, {len(pngs)} figures; python engine identical to C on "
                 "condition3/11")
