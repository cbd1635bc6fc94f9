"""Closed-loop simulation engines (sim/engine.py, sim/c/ph15sim.c): integration accuracy,
energy, the plant against the independent SymPy model, C loop == Python loop, throughput,
and the Condition-3 steady error the physics predicts.

Transcribed constants: Table I (simulation column) K = 7.5 N/m, D = 2 sqrt(7.5) N s/m;
design_notes.md §4: payload 22 g, Condition 3 set-point [0.01, 0.04, 0] m after a 2 s
ramp, 2 N half-sine along +y during 6-7 s; params file: g = 9.81 m/s^2.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from derive.layout import INDEX
from sim import claims, config, engine
from sim.log import Log
from sim.scenario import ControllerSpec, Force, ForceKind, PlantSpec, Scenario
from verify.support import numeric_model

K = 7.5  # Table I
D = 2.0 * math.sqrt(7.5)  # Table I
PAYLOAD = 0.022  # design_notes.md §4 (22 g)
GRAVITY = 9.81  # params file, cavusoglu2002 set


def with_plant(sc: Scenario, **kw: object) -> Scenario:
    return replace(sc, plant=replace(sc.plant, **kw))


def metrics(log: Log) -> dict[str, np.ndarray]:
    """RMS and max tracking error |x - x_d| [m], final position [m], peak |tau| [N m]."""
    e = np.linalg.norm(log.error, axis=1)
    return {
        "rms": np.sqrt(np.mean(e**2)),
        "max": e.max(),
        "final": log.x_true[-1],
        "peak_tau": np.abs(log.tau).max(),
    }


def rel_change(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> dict[str, float]:
    return {k: float(np.linalg.norm(a[k] - b[k]) / np.linalg.norm(b[k])) for k in a}


def condition3(ndob: int, duration: float = 10.0, push: bool = True) -> Scenario:
    """Condition 3 (design_notes.md §4): V3 set-point regulation, 22 g on the plant only."""
    return Scenario(
        name=f"condition3_case1{ndob}",
        duration=duration,
        controller=ControllerSpec(law=3, reference=2, setpoint=(0.01, 0.04, 0.0),
                                  setpoint_ramp_time=2.0, ndob_mode=ndob, model_payload=0.0),
        payload=((0.0, PAYLOAD),),
        force=Force(kind=ForceKind.HALF_SINE, amplitude=(0.0, 2.0, 0.0), period=(1.0, 2.0, 1.0),
                    t_on=6.0, t_off=7.0) if push else Force(),
    )


# --------------------------------------------------------------------------------------
# Integration accuracy
# --------------------------------------------------------------------------------------


def test_rk4_step_halving_converged(proof):
    """Halving the RK4 step (10 -> 20 substeps per 1 ms tick) changes RMS error, max error,
    final position and peak torque of 5 s of Condition 1 case 11 by less than 1e-15 relative:
    at 10 kHz the RK4 error is already below roundoff (the README's claim)."""
    sc = engine.condition1_case11(5.0)
    a = engine.run(with_plant(sc, integrator="rk4", substeps=10))
    b = engine.run(with_plant(sc, integrator="rk4", substeps=20))
    ma, mb = metrics(a), metrics(b)
    rel = rel_change(ma, mb)
    proof.record(f"RK4-20: rms {mb['rms']:.6e} m, max {mb['max']:.6e} m, final "
                 f"{np.array2string(mb['final'], precision=6)} m, peak |tau| "
                 f"{mb['peak_tau']:.6e} N m")
    proof.record("relative change 10 -> 20 substeps: "
                 + ", ".join(f"{k} {v:.1e}" for k, v in rel.items())
                 + f"; max |dq| {np.abs(a.q_true - b.q_true).max():.1e} rad")
    assert np.all(a.status == 0) and np.all(a.fault == 0)
    for k, v in rel.items():
        assert v < 1e-15, k


def test_dopri5_agrees_with_rk4(proof):
    """DOPRI5 (rtol 1e-10/atol 1e-12, and loose 1e-6/1e-8) reproduces the RK4-20 metrics of
    5 s of Condition 1 case 11 to better than 1e-6 relative, at a fraction of the evaluations."""
    sc = engine.condition1_case11(5.0)
    ref = engine.run(with_plant(sc, integrator="rk4", substeps=20))
    mref = metrics(ref)
    for rtol, atol in ((1e-10, 1e-12), (1e-6, 1e-8)):
        log = engine.run(with_plant(sc, integrator="dopri5", rtol=rtol, atol=atol))
        rel = rel_change(metrics(log), mref)
        st = log.stats
        proof.record(
            f"DOPRI5 rtol {rtol:g} atol {atol:g}: {st.n_steps / st.n_ticks:.2f} steps/tick, "
            f"{st.evals_per_tick:.1f} evals/tick (RK4-20: {ref.stats.evals_per_tick:.0f}), "
            f"{st.n_rejected} rejected; rel. change vs RK4-20: "
            + ", ".join(f"{k} {v:.1e}" for k, v in rel.items()))
        for k, v in rel.items():
            assert v < 1e-6, (rtol, k)


def test_plant_energy_conserved(proof):
    """Plant alone (tau = 0, no friction, no stops, 22 g payload): T + U drifts over 2 s by
    less than 1e-12 of the energy exchanged with RK4-10, and the drift falls as h^4."""
    nm = numeric_model()
    q0 = (0.3, 0.5, 0.2)  # released at rest: swings under gravity
    drift: dict[str, float] = {}
    scale = 0.0
    for label, opts in (("rk4-1", {"substeps": 1}), ("rk4-2", {"substeps": 2}),
                        ("rk4-4", {"substeps": 4}), ("rk4-10", {"substeps": 10}),
                        ("dopri5", {"integrator": "dopri5"})):
        sc = Scenario(name="energy", duration=2.0,
                      plant=PlantSpec(friction=False, hard_stops=False, q0=q0, **opts))
        pl = engine.Plant(sc)
        pl.set_payload(PAYLOAD)
        p = pl.p
        U0 = nm.potential(pl.q, pl.qd, p)
        worst = 0.0
        for k in range(2000):
            pl.advance(k * 1e-3, 1e-3, (0.0, 0.0, 0.0))
            if k % 10 == 9:
                U = nm.potential(pl.q, pl.qd, p)
                worst = max(worst, abs(pl.kinetic() + U - U0))
                scale = max(scale, abs(U - U0))
        drift[label] = worst
        if label == "rk4-10":
            # the C kinetic energy against the SymPy derivation (independent M)
            T_sym = nm.kinetic(pl.q, pl.qd, p)
            assert abs(pl.kinetic() - T_sym) <= 1e-12 * T_sym
    proof.record(f"energy exchanged (max |U - U0|): {scale:.4f} J; max |T + U - E0| over 2 s: "
                 + ", ".join(f"{k} {v:.2e} J" for k, v in drift.items()))
    r1, r2 = drift["rk4-1"] / drift["rk4-2"], drift["rk4-2"] / drift["rk4-4"]
    proof.record(f"step-halving ratios {r1:.1f}, {r2:.1f} (RK4 order 4: 16)")
    assert scale > 0.05  # the arm really moved
    assert 10.0 < r1 < 24.0 and 10.0 < r2 < 24.0
    assert drift["rk4-10"] < 1e-12 * scale
    assert drift["dopri5"] < 1e-9 * scale


def test_plant_derivative_matches_sympy_model(proof):
    """M qdd = tau + J^T F - S qd - g - (b qd + fc tanh(k qd)) + stops, evaluated by the C
    plant, agrees with the same equation built from the SymPy model (1e-12 relative)."""
    nm = numeric_model()
    rng = np.random.default_rng(7)
    dev = engine.robot().device
    hand = Force(kind=ForceKind.HAND, hand_from=(0.01, -0.02, 0.03), hand_to=(0.05, 0.0, 0.0),
                 t_on=0.0, t_move_end=1.0, hand_k=200.0, hand_d=3.0)
    sc = Scenario(name="deriv", duration=1.0, force=hand,
                  plant=PlantSpec(friction=True, hard_stops=True))
    pl = engine.Plant(sc)
    pl.set_payload(0.045)
    p = pl.p
    lo, hi = np.array(dev.joint_lower), np.array(dev.joint_upper)
    worst = 0.0
    n_stop = 0
    for _ in range(40):
        q = rng.uniform(lo - 0.2, hi + 0.2)  # also beyond the limits: stops act
        qd = rng.uniform(-3.0, 3.0, 3)
        tau = rng.uniform(-0.5, 0.5, 3)
        t = rng.uniform(0.0, 1.5)
        ydot = pl.deriv(t, tau, np.r_[q, qd])
        x, J = nm.x(q, qd, p), nm.J(q, qd, p)
        frac = min(t, 1.0)
        anchor = np.array(hand.hand_from) + frac * (np.array(hand.hand_to) - hand.hand_from)
        F = hand.hand_k * (anchor - x) - hand.hand_d * (J @ qd)
        fric = np.array(dev.friction_viscous) * qd + np.array(dev.friction_coulomb) * np.tanh(
            dev.friction_smoothing * qd)
        stops = np.zeros(3)
        for i in range(3):
            if q[i] < lo[i]:
                stops[i] += dev.hard_stop_stiffness * (lo[i] - q[i]) - dev.hard_stop_damping * qd[i]
            elif q[i] > hi[i]:
                stops[i] += dev.hard_stop_stiffness * (hi[i] - q[i]) - dev.hard_stop_damping * qd[i]
        c, cd = q[2] - q[1], qd[2] - qd[1]
        fc = 0.0
        if c < dev.coupling_lower:
            fc = dev.hard_stop_stiffness * (dev.coupling_lower - c) - dev.hard_stop_damping * cd
        elif c > dev.coupling_upper:
            fc = dev.hard_stop_stiffness * (dev.coupling_upper - c) - dev.hard_stop_damping * cd
        stops += np.array([0.0, -fc, fc])
        n_stop += bool(np.any(stops != 0.0))
        rhs = tau + J.T @ F - nm.S(q, qd, p) @ qd - nm.g(q, qd, p) - fric + stops
        qdd = np.linalg.solve(nm.M(q, qd, p), rhs)
        assert np.array_equal(ydot[:3], qd)
        worst = max(worst, float(np.max(np.abs(ydot[3:] - qdd)) / np.max(np.abs(qdd))))
    proof.record(f"40 random states (|q| up to 0.2 rad beyond the limits, {n_stop} with a stop "
                 f"active, HAND force, friction, 45 g): max rel. error of qdd {worst:.1e}")
    assert n_stop > 10
    assert worst < 1e-12


# --------------------------------------------------------------------------------------
# The two engines
# --------------------------------------------------------------------------------------


def test_c_and_python_loops_bit_identical(proof):
    """The Python loop (ph15rt Controller + ph15sim_plant_advance per tick) produces logs
    bit-identical to the C loop: 1 s of case 11 with encoder noise and quantisation, and 2 s
    with DOPRI5, friction, a payload step, NDOB mode switches, a hand and use_host_qd."""
    res = engine.robot().device.joint_resolution
    first = with_plant(engine.condition1_case11(1.0), noise_std=tuple(0.7 * r for r in res),
                       encoder_quantization=True, seed=11)
    hand = Force(kind=ForceKind.HAND, hand_from=(0.0, 0.0, 0.0), hand_to=(0.02, 0.01, 0.0),
                 t_on=0.5, t_off=1.5, t_move_end=1.2, hand_k=50.0, hand_d=1.0)
    second = Scenario(
        name="events", duration=2.0,
        plant=PlantSpec(integrator="dopri5", friction=True, noise_std=(1e-5, 1e-5, 1e-5),
                        encoder_quantization=True, seed=3),
        controller=ControllerSpec(law=1, overrides=(("use_host_qd", 1), ("blend_time", 0.1))),
        payload=((0.0, PAYLOAD), (0.8, 0.045)),
        modes=((0.6, 2), (1.6, 1)),  # OFFLINE after handson_settle (0.52 s): at its tick
        force=hand,
    )
    for sc in (first, second):
        c = engine.run(sc, "c")
        py = engine.run(sc, "python")
        same = c.identical(py)
        nbytes = sum(getattr(c, n).nbytes for n in Log.ARRAYS)
        proof.record(f"{sc.name}: {len(c)} ticks, {nbytes} bytes compared, identical = {same}; "
                     f"evaluations {c.stats.n_evals} vs {py.stats.n_evals}; statuses "
                     f"{sorted(set(c.status.tolist()))}, max |q_meas - q| "
                     f"{np.abs(c.q_meas - c.q_true).max():.2e} rad")
        assert same
        assert (c.stats.n_evals, c.stats.n_steps) == (py.stats.n_evals, py.stats.n_steps)
        assert np.all(c.status == 0)
    # the events really happened, at their ticks
    assert np.all(c.payload[c.t < 0.8] == PAYLOAD) and np.all(c.payload[c.t >= 0.8] == 0.045)
    assert np.all(c.ndob_mode[(c.t >= 0.6) & (c.t < 1.6)] == 2)
    assert np.all(c.ndob_mode[c.t >= 1.6] == 1) and np.all(c.ndob_mode[c.t < 0.6] == 1)
    assert np.any(c.f_ext[:, 0] != 0.0) and np.all(c.f_ext[c.t >= 1.5] == 0.0)


def test_throughput(proof):
    """Throughput of one 10 s closed-loop run (Condition 1 case 11), simulated seconds per wall
    second, through the Python loop and the C loop with RK4-10 and DOPRI5 (recorded only)."""
    rows = engine.throughput(repeats=3)
    for r in rows:
        proof.record(f"{r['engine']:6s} {r['integrator']:6s}: {r['realtime']:7.0f}x real time "
                     f"({r['wall_s'] * 1e3:.1f} ms for {r['sim_s']:.0f} s, "
                     f"{r['evals_per_tick']:.0f} evaluations/tick)")
    assert {(r["engine"], r["integrator"]) for r in rows} == {
        (e, i) for e in ("c", "python") for i in ("rk4", "dopri5")}
    assert all(r["realtime"] > 0 for r in rows)


# --------------------------------------------------------------------------------------
# Physics
# --------------------------------------------------------------------------------------


def test_condition3_case10_steady_error(proof):
    """Condition 3 case 10 (V3, 22 g unknown to the model, NDOB off): the steady error along
    y is -m g / K = -2.88 cm; over 4-6 s the measured error minus its exponential transient
    equals it within 1e-4 relative, and the transient decays at the y impedance's slow pole."""
    e_ss = -PAYLOAD * GRAVITY / K
    log = engine.run(condition3(0))
    e = log.error
    w = (log.t >= 4.0) & (log.t <= 6.0)
    ey, vy = e[w, 1], log.xd_true[w, 1]
    dev = ey - e_ss
    # transient = slow first-order mode: dev(t) = A exp(-lam t); fit lam, remove it: dev = -v/lam
    lam = -np.polyfit(log.t[w], np.log(np.abs(dev)), 1)[0]
    e_inf = ey + vy / lam
    # predicted slow pole of m s^2 + D s + K with m the Cartesian y inertia at the 6 s pose
    nm = numeric_model()
    q6 = log.q_true[np.argmin(np.abs(log.t - 6.0))]
    p = engine.Plant(condition3(0)).p
    p[INDEX["payload_mass"]] = PAYLOAD
    J, M = nm.J(q6, np.zeros(3), p), nm.M(q6, np.zeros(3), p)
    m_y = np.linalg.inv(J @ np.linalg.solve(M, J.T))[1, 1]
    lam_pred = (D - math.sqrt(D * D - 4.0 * m_y * K)) / (2.0 * m_y)
    proof.record(f"-m g/K = {e_ss * 100:.4f} cm; e_y over 4-6 s: mean {ey.mean() * 100:.4f}, "
                 f"from {ey[0] * 100:.4f} to {ey[-1] * 100:.4f} cm (transient still decaying); "
                 f"|e_x| <= {np.abs(e[w, 0]).max() * 1e3:.3f} mm")
    proof.record(f"transient rate: fitted {lam:.4f} 1/s, predicted slow pole {lam_pred:.4f} 1/s "
                 f"(m_y = {m_y * 1e3:.1f} g, K/D = {K / D:.4f}); e_y + v_y/lam: max rel. "
                 f"deviation from -m g/K {np.abs(e_inf / e_ss - 1).max():.1e}")
    assert abs(lam / lam_pred - 1.0) < 0.02
    assert np.abs(e_inf / e_ss - 1.0).max() < 1e-4
    # the 2 N push (6-7 s): the deviation the paper reports as "as high as 14 cm" (recorded)
    i6 = np.argmin(np.abs(log.t - 6.0))
    push = (log.t >= 6.0) & (log.t < 8.0)
    peak = np.linalg.norm(log.x_true[push] - log.x_true[i6], axis=1).max()
    proof.record(f"peak displacement during the 6-7 s push: {peak * 100:.2f} cm (paper: as high "
                 f"as 14 cm); peak |f_ext_y| {np.abs(log.f_ext[:, 1]).max():.3f} N")
    assert abs(np.abs(log.f_ext[:, 1]).max() - 2.0) < 1e-3


def test_condition3_at_rest_error_is_exact(proof):
    """Without the push, 20 s of Condition 3 case 10 come to rest with e_y = -m g / K to within
    the residual motion (|e_y + m g/K| <= 2 (D/K) |v_y| + 1e-12 m) and e_x = e_z = 0."""
    e_ss = -PAYLOAD * GRAVITY / K
    log = engine.run(condition3(0, duration=20.0, push=False))
    e, v = log.error[-1], log.xd_true[-1]
    bound = 2.0 * (D / K) * abs(v[1]) + 1e-12
    proof.record(f"at 20 s: e = ({e[0]:.2e}, {e[1] * 100:.9f} cm, {e[2]:.2e}) m, "
                 f"|v| = {np.abs(v).max():.1e} m/s; e_y + m g/K = {e[1] - e_ss:.2e} m "
                 f"(relative {abs(e[1] / e_ss - 1):.1e}, bound {bound:.1e} m)")
    assert abs(e[1] - e_ss) <= bound
    assert abs(e[0]) < 1e-9 and abs(e[2]) < 1e-9


def test_reference_is_eq12_and_the_ramp(proof):
    """The desired motion the metrics measure against (log.x_d, the runtime's reference
    output) is the paper's: the circle of eq. 12, x_d = (R sin wt, R cos wt + R, 0) with
    w = 2 pi / t1 (Condition 1), and Condition 3's set-point ramp from the tip at reset,
    x_d = x0 + min(t / T, 1) (x_set - x0), both written out here from the scenario."""
    files = {f.condition: f for f in config.load_all()}
    sc1 = config.quick(files["condition1"].run("00"), 1.0).scenario
    log1 = engine.run(sc1)
    g1 = claims.gains(sc1)
    w = 2.0 * math.pi / g1.circle_period
    t = log1.t
    eq12 = np.stack([g1.circle_radius * np.sin(w * t),
                     g1.circle_radius * np.cos(w * t) + g1.circle_radius, 0.0 * t], axis=1)
    err1 = float(np.abs(log1.x_d - eq12).max())
    sc3 = config.quick(files["condition3"].run("10"), 3.0).scenario
    log3 = engine.run(sc3)
    x0 = claims._fk(np.array(sc3.plant.q0, dtype=float),
                    claims._pvec(claims.gains(sc3).parameter_set))
    T = sc3.controller.setpoint_ramp_time
    ramp = x0 + np.minimum(log3.t / T, 1.0)[:, None] * (np.array(sc3.controller.setpoint) - x0)
    err3 = float(np.abs(log3.x_d - ramp).max())
    proof.record(f"eq. 12 (R = {g1.circle_radius} m, t1 = {g1.circle_period} s): max "
                 f"|x_d - eq12| = {err1:.1e} m over {len(t)} ticks; ramp (T = {T} s): "
                 f"{err3:.1e} m")
    assert err1 <= 1e-15 and err3 <= 1e-15


def test_condition3_case11_at_rest_error_vanishes(proof):
    """Without the push, 30 s of Condition 3 case 11 (NDOB online) come to rest with e = 0:
    eq. 11 makes the combined law the ideal V3 at rest, so no m g / K offset is left, only
    the residual motion (|e| <= 2 (D/K) |v| + 1e-12 m per axis). Distinguishes "the error
    vanishes" from a small constant offset, which the 5-6 s window of test_paper_claims.py
    (ramp transient still present) cannot."""
    log = engine.run(condition3(1, duration=30.0, push=False))
    e, v = log.error[-1], log.xd_true[-1]
    bound = 2.0 * (D / K) * np.abs(v) + 1e-12
    proof.record(f"at 30 s: |e| = {np.abs(e).max():.1e} m, |v| = {np.abs(v).max():.1e} m/s "
                 f"(case 10 settles at m g / K = {PAYLOAD * GRAVITY / K * 1e3:.2f} mm)")
    assert np.all(np.abs(e) <= bound)


# --------------------------------------------------------------------------------------
# Sensors, forces, events, configuration, files
# --------------------------------------------------------------------------------------


def test_sensor_noise_and_quantisation(proof):
    """q_meas = q + N(0, sigma) is unbiased with the set sigma, reproducible by seed, and
    quantisation returns integer multiples of the joint resolution within half a count."""
    res = np.array(engine.robot().device.joint_resolution)
    sigma = (2e-4, 1e-4, 5e-5)
    n = 20000

    def samples(seed: int, quant: bool) -> np.ndarray:
        sc = Scenario(name="s", duration=1.0, plant=PlantSpec(
            q0=(0.1, 0.2, 0.3), noise_std=sigma if not quant else (0.0, 0.0, 0.0),
            encoder_quantization=quant, seed=seed))
        pl = engine.Plant(sc)
        return np.array([pl.measure() for _ in range(n)]) - np.array(sc.plant.q0)

    a, b, c = samples(5, False), samples(5, False), samples(6, False)
    std = a.std(axis=0)
    z_mean = np.abs(a.mean(axis=0)) / (np.array(sigma) / math.sqrt(n))
    proof.record(f"{n} samples: std/sigma = {np.array2string(std / sigma, precision=4)}, "
                 f"|mean| = {np.array2string(z_mean, precision=2)} standard errors")
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert np.all(np.abs(std / sigma - 1.0) < 5.0 / math.sqrt(2 * n))  # 5 sigma of the std
    assert np.all(z_mean < 5.0)
    qz = samples(1, True)[0] + np.array((0.1, 0.2, 0.3))
    counts = qz / res
    assert np.allclose(counts, np.round(counts), rtol=0, atol=1e-9)
    assert np.all(np.abs(qz - np.array((0.1, 0.2, 0.3))) <= res / 2 * (1 + 1e-12))


def test_external_forces(proof):
    """The tip forces: eq. 13 sinusoid, the Condition-3 half-sine (0 -> 2 N -> 0 over 6-7 s,
    zero outside) and the hand spring-damper to a linearly moving anchor."""
    sin_f = Force(kind=ForceKind.SINUSOID, amplitude=(0.01, 0.2, 0.01), period=(2.0, 5.0, 2.0))
    pl = engine.Plant(Scenario(name="f", duration=1.0, force=sin_f))
    t = 1.3
    want = np.array([0.01 * math.sin(2 * math.pi * t / 2), 0.2 * math.sin(2 * math.pi * t / 5),
                     0.01 * math.cos(2 * math.pi * t / 2)])
    assert np.allclose(pl.force(t), want, rtol=0, atol=1e-17)
    half = condition3(0).force
    pl = engine.Plant(Scenario(name="f", duration=1.0, force=half))
    ys = {t: pl.force(t)[1] for t in (5.999, 6.0, 6.25, 6.5, 6.75, 6.999, 7.0, 8.0)}
    proof.record("half-sine F_y: " + ", ".join(f"t={t:g}: {v:.4f} N" for t, v in ys.items()))
    assert ys[5.999] == 0.0 and ys[7.0] == 0.0 and ys[8.0] == 0.0 and ys[6.0] == 0.0
    assert abs(ys[6.5] - 2.0) < 1e-15 and abs(ys[6.25] - 2.0 * math.sin(math.pi / 4)) < 1e-15
    hand = Force(kind=ForceKind.HAND, hand_from=(0.0, 0.0, 0.0), hand_to=(0.02, 0.0, 0.0),
                 t_on=1.0, t_off=3.0, t_move_end=2.0, hand_k=100.0, hand_d=2.0)
    pl = engine.Plant(Scenario(name="h", duration=1.0, force=hand))
    pl.set_state((0.05, 0.0, 0.0), (0.1, 0.0, 0.0))
    x, xd = pl.tip()
    for t, anchor_x in ((1.5, 0.01), (2.5, 0.02)):
        want = 100.0 * (np.array([anchor_x, 0.0, 0.0]) - x) - 2.0 * xd
        assert np.allclose(pl.force(t), want, rtol=1e-14, atol=1e-15)
    assert np.all(pl.force(0.5) == 0.0) and np.all(pl.force(3.0) == 0.0)


def test_force_switched_inside_an_interval_is_integrated_piecewise(proof):
    """A force switched on or off inside one sampling interval: the advance integrates the
    piece before and after the edge separately, each with its side of the edge, so it is
    bit-identical to the host splitting the interval at the edge itself. Times are binary
    fractions so both splits are exact. Before, every stage read the window at its own time:
    a stage at t >= t_off saw the force gone early."""
    h = 2.0**-10  # one interval [s]
    t0 = 1.0
    hand = Force(kind=ForceKind.HAND, hand_from=(0.02, -0.01, 0.0), hand_to=(0.02, -0.01, 0.0),
                 t_on=t0 + h / 4, t_off=t0 + 3 * h / 4, t_move_end=t0, hand_k=100.0,
                 hand_d=2.0)
    tau = (0.01, -0.02, 0.015)
    state = ((0.05, 0.3, -0.2), (0.1, -0.2, 0.3))
    for integrator in ("rk4", "dopri5"):
        sc = Scenario(name="edge", duration=1.0, force=hand,
                      plant=PlantSpec(integrator=integrator))

        def fresh(sc: Scenario = sc) -> engine.Plant:
            pl = engine.Plant(sc)
            pl.set_state(*state)
            return pl

        one = fresh()
        one.advance(t0, h, tau)  # both edges inside
        split = fresh()
        for a, b in ((t0, t0 + h / 4), (t0 + h / 4, t0 + 3 * h / 4), (t0 + 3 * h / 4, t0 + h)):
            split.advance(a, b - a, tau)  # no edge strictly inside any piece
        assert np.array_equal(one.q, split.q) and np.array_equal(one.qd, split.qd), integrator
        # an edge at the interval's end: every stage of [t_off - h, t_off] sees the force on,
        # exactly as with a force that never switches off
        late = replace(hand, t_on=0.0, t_off=t0 + h)
        never = replace(hand, t_on=0.0, t_off=float("inf"))
        ends = []
        for f in (late, never):
            pl = engine.Plant(replace(sc, force=f))
            pl.set_state(*state)
            f_end = pl.force(t0 + h - 2.0**-30)
            pl.advance(t0, h, tau)
            ends.append((pl.q, pl.qd))
        assert np.array_equal(ends[0][0], ends[1][0]) and np.array_equal(ends[0][1], ends[1][1])
        assert np.linalg.norm(f_end) > 0.1  # the case is not vacuous: the force acts there
    proof.record(f"edges inside one interval: RK4 and DOPRI5 bit-identical to the host's own "
                 f"split; an edge at the end: identical to a force that stays on "
                 f"(|F| = {np.linalg.norm(f_end):.3f} N just before it)")


def test_event_ticks_and_payload_step(proof):
    """Events act at the first tick at or after their time: the 23 g added at 5.5 s of
    Condition 2 (b) is on the plant from the tick at 5.5 s exactly."""
    assert engine.event_ticks([0.0, 5.5, 0.0004, 1e-3, 0.0010000001], 1e-3).tolist() == [
        0, 5500, 1, 1, 2]
    sc = replace(engine.condition1_case11(6.0), payload=((0.0, PAYLOAD), (5.5, PAYLOAD + 0.023)))
    log = engine.run(sc)
    k = int(np.argmax(log.payload > PAYLOAD))
    proof.record(f"payload switches between t = {log.t[k - 1]:.3f} s and {log.t[k]:.3f} s; "
                 f"f_hat_y {log.f_hat[k - 1, 1]:.4f} N before, {log.f_hat[-1, 1]:.4f} N at 6 s "
                 f"(-(m1+m2) g = {-(PAYLOAD + 0.023) * GRAVITY:.4f} N)")
    assert log.t[k] == 5.5
    assert np.all(log.payload[:k] == PAYLOAD) and np.all(log.payload[k:] == PAYLOAD + 0.023)


def test_controller_config_from_spec(proof):
    """ControllerSpec -> ph15_config: the named fields, p_model from the controller's set and
    payload, overrides by field name (scalar, 3-vector, 3x3, element); bad names/shapes fail."""
    spec = ControllerSpec(law=3, model_payload=0.01, K=5.0, D=2.0, ndob_mode=2, reference=2,
                          setpoint=(0.0, 0.01, 0.02), setpoint_ramp_time=1.0,
                          ref_smoothing_tau=0.05,
                          overrides=(("blend_time", 0.2), ("v_max", (8.0, 9.0, 7.0)),
                                     ("tau_max[1]", 1.0), ("max_stale_cycles", 3),
                                     ("D", ((2.0, 0.0, 0.0), (0.0, 3.0, 0.0), (0.0, 0.0, 2.0)))))
    cfg = engine.controller_config(spec)
    want_p = engine.parameter_vector("cavusoglu2002", 0.01, False)
    assert list(cfg.p_model) == list(want_p)
    assert cfg.law == 3 and cfg.ndob_mode == 2 and cfg.reference == 2
    assert list(cfg.K) == [5.0, 0, 0, 0, 5.0, 0, 0, 0, 5.0]
    assert list(cfg.D) == [2.0, 0, 0, 0, 3.0, 0, 0, 0, 2.0]
    assert list(cfg.setpoint) == [0.0, 0.01, 0.02] and cfg.setpoint_ramp_time == 1.0
    assert cfg.ref_smoothing_tau == 0.05 and cfg.blend_time == 0.2
    assert list(cfg.v_max) == [8.0, 9.0, 7.0] and cfg.tau_max[1] == 1.0
    assert cfg.max_stale_cycles == 3
    assert not engine.host_qd(spec)
    assert engine.host_qd(ControllerSpec(overrides=(("use_host_qd", 1),)))
    bad = (("blend_tme", 0.1), ("v_max", (1.0, 2.0)), ("v_max", 1.0), ("max_stale_cycles", 1.5),
           ("blend_time", (1.0,)), ("tau_max[3]", 1.0), ("law[0]", 1))
    msgs = []
    for name, value in bad:
        with pytest.raises(ValueError) as info:
            engine.set_config_field(engine.runtime_binding().load().config_default(), name, value)
        msgs.append(str(info.value))
    proof.record(f"{len(bad)} bad overrides refused, e.g. {msgs[0]!r}")
    with pytest.raises(ValueError, match="dt_min"):  # ph15rt.ConfigError from ph15_init
        engine.controller_config(ControllerSpec(overrides=(("dt_min", -1.0),)))


def test_log_files_round_trip(tmp_path, proof):
    """Log.save_npz / load_npz and save_csv return exactly the logged data and scenario."""
    sc = replace(engine.condition1_case11(0.2), modes=((0.1, 0),), description="round trip",
                 controller=ControllerSpec(overrides=(("v_max", (9.0, 9.0, 9.0)),)))
    log = engine.run(sc)
    back = Log.load_npz(log.save_npz(tmp_path / "run.npz"))
    assert back.identical(log) and back.scenario == sc and back.stats == log.stats
    cols = Log.read_csv(log.save_csv(tmp_path / "run.csv"))
    assert list(cols) == Log.csv_columns()
    table = np.column_stack(list(cols.values()))
    j = 0
    for name in Log.ARRAYS:
        a = getattr(log, name).reshape(len(log), -1)
        assert np.array_equal(table[:, j:j + a.shape[1]], a.astype(float)), name
        j += a.shape[1]
    assert j == table.shape[1]
    with pytest.raises(ValueError):
        log.t[0] = 1.0  # read-only
    proof.record(f"{len(log)} rows x {len(cols)} columns; npz and csv exact")


def test_missing_library_is_a_clear_error(monkeypatch, proof):
    """Without build/sim/libph15sim.so the engine raises LibraryNotFoundError naming
    `make build`."""
    monkeypatch.setenv("PH15SIM_LIB", "/nonexistent/libph15sim.so")
    engine.load.cache_clear()
    try:
        with pytest.raises(engine.LibraryNotFoundError, match="make build") as info:
            engine.load()
    finally:
        monkeypatch.delenv("PH15SIM_LIB")
        engine.load.cache_clear()
    proof.record(str(info.value))
