"""NDOB compensation modes in closed loop (Fig. 1, Sec. IV): bumpless explicit switches
mid-motion, and the hands-on detector of PH15_NDOB_AUTO (beyond the paper) against a
simulated hand.

Plant: the generated model (derive.cmodel) with a 22 g tip payload the controller's
p_model does not know, RK4 at the 1 ms servo period, torque held (ZOH), external forces
through Jᵀ F.
"""

from __future__ import annotations

import closed_loop as sim
import numpy as np
import pytest

from ph15rt import binding
from verify import support

DT = 1e-3
PAYLOAD = 0.022
M = binding.NdobMode


# --------------------------------------------------------------------------------------
# (d) explicit switches
# --------------------------------------------------------------------------------------

#: ONLINE -> OFFLINE -> ONLINE -> OFF -> ONLINE at arbitrary instants; the last switch
#: arrives 25 ms into the 50 ms blend of the previous one.
SWITCHES = ((1.2345, M.OFFLINE), (2.0712, M.ONLINE), (2.9003, M.OFF), (2.9251, M.ONLINE))
T_END = 4.0


@pytest.mark.parametrize("frame", list(binding.OfflineFrame), ids=lambda f: f.name)
def test_mode_switches_bumpless_mid_motion(frame, plant_model, proof):
    """During the eq.-12 circle (law V2, NDOB ONLINE, unmodelled 22 g payload), switching
    ONLINE→OFFLINE→ONLINE→OFF→ONLINE (one switch mid-blend) never steps the torque: every
    per-cycle change stays within dtau_max·dt without the rate limiter acting, and the
    compensation moves at most (dt/blend_time)|target − from| + |Δtarget| per cycle, starting
    from exactly the value applied before the switch. In both OFFLINE frames: the target is
    the estimate captured at the switch (JOINT) or J(q)ᵀ times the f̂ captured then, with J
    from the generated model at each cycle's q (CARTESIAN)."""
    cfg = binding.Controller.config_default()
    cfg.offline_frame = frame
    cfg.reference = binding.Reference.CIRCLE
    c = binding.Controller(cfg)
    plant = plant_model.plant(support.pvec("cavusoglu2002", payload=PAYLOAD), np.zeros(3))
    c.reset(plant.q)
    ticks: list[int] = []

    def on_tick(k, t, ctrl):
        for ts, mode in SWITCHES:
            if t - DT / 2 <= ts < t + DT / 2:
                ctrl.set_mode(mode)
                ticks.append(k)

    model = plant_model.plant(support.pvec("cavusoglu2002"), np.zeros(3))  # J(q) only
    log = sim.simulate(c, plant, round(T_END / DT), on_tick=on_tick)
    assert np.all(log.status == binding.Status.OK) and len(ticks) == len(SWITCHES)
    tau, comp, nd = (log.out[n] for n in ("tau", "tau_comp", "tau_ndob"))
    flags, modes = log.out["flags"], log.out["ndob_mode"]
    step_max = binding.to_array(cfg.dtau_max) * DT
    dtau = np.abs(np.diff(tau, axis=0))
    assert np.all(dtau <= step_max * (1 + 1e-12))
    nb = round(float(cfg.blend_time) / DT)
    rate = DT / float(cfg.blend_time)
    dcomp = np.abs(np.diff(comp, axis=0))  # dcomp[k-1] = |comp[k] - comp[k-1]|
    for i, ((_, mode), ks) in enumerate(zip(SWITCHES, ticks, strict=True)):
        end = min(ks + nb + 2, ticks[i + 1] if i + 1 < len(ticks) else len(comp))
        assert modes[ks] == mode and modes[ks - 1] != mode
        frm = comp[ks - 1]
        assert np.array_equal(comp[ks], frm)  # the switch cycle applies the old value
        if mode == M.ONLINE:
            target = nd[ks - 1:end]
        elif mode == M.OFFLINE and frame == binding.OfflineFrame.JOINT:
            target = np.repeat(nd[ks][None, :], end - ks + 1, axis=0)  # c captured now
        elif mode == M.OFFLINE:
            f_c = log.out["f_hat"][ks]  # the tip force captured now
            target = np.array([model.terms(log.q_meas[j], np.zeros(3))[1].T @ f_c
                               for j in range(ks - 1, end)])
        else:
            target = np.zeros((end - ks + 1, 3))
        k = np.arange(ks, end)
        bound = rate * np.abs(target[1:] - frm) + np.abs(np.diff(target, axis=0)) + 1e-15
        assert np.all(dcomp[k - 1] <= bound), (mode.name, (dcomp[k - 1] - bound).max())
        assert not np.any(flags[ks:end] & binding.Flag.RATE_LIMITED)
        assert np.all(flags[ks:min(end, ks + nb)] & binding.Flag.BLENDING)
        if end == ks + nb + 2:  # blend completed: compensation on its target
            np.testing.assert_allclose(comp[end - 1], target[-1], rtol=0, atol=1e-15)
        normal = dcomp[ks - 200:ks - 1].max()
        proof.record(
            f"t = {log.t[ks]:.3f} s → {mode.name}: max |Δτ| {dtau[ks - 1:end].max():.2e} N m "
            f"per cycle (limit {step_max.max():.2e}), max |Δτ_comp| {dcomp[k - 1].max():.2e} "
            f"(bound {bound.max():.2e}; 200 ms before: {normal:.2e}), |target − from| "
            f"{np.abs(target[1:] - frm).max():.3e}"
        )
    steady = dtau[1000:].max()
    proof.record(f"largest per-cycle torque change after the start transient: {steady:.2e} N m;"
                 f" over the whole run {dtau.max():.2e} (start, rate-limited)")


# --------------------------------------------------------------------------------------
# (e) hands-on detector
# --------------------------------------------------------------------------------------

Q_START = np.array([-0.35, 0.1, 0.3])
PUSH = np.array([1.0, 0.0, 0.0])  # [N] along x
T_ON, T_OFF, T_RUN = 1.5, 2.5, 4.0


def _handson_run(plant_model, noisy: bool):
    cfg = binding.Controller.config_default()
    binding.assign(cfg.K, np.zeros(9))  # Table I pHRI column: K = 0, D = 7.5 I
    binding.assign(cfg.D, 7.5 * np.eye(3))
    cfg.ndob_mode = M.AUTO
    c = binding.Controller(cfg)
    plant = plant_model.plant(support.pvec("cavusoglu2002", payload=PAYLOAD), Q_START)
    res = np.array(support.robot().device.joint_resolution)
    rng = np.random.default_rng(11)
    sensor = None
    if noisy:  # encoder: whole counts, +-1 count of noise; velocity from the filter
        def sensor(k, q):
            return sim.quantise(q, res, rng.integers(-1, 2, 3))
    c.reset(Q_START if sensor is None else sensor(0, Q_START))

    def force(t):
        return PUSH if T_ON - 1e-9 <= t < T_OFF - 1e-9 else None

    log = sim.simulate(c, plant, round(T_RUN / DT), sensor=sensor, force=force,
                       host_qd=not noisy)
    return log, cfg


@pytest.mark.parametrize("noisy", [False, True], ids=["exact", "encoder_noise"])
def test_handson_detector_latency_no_chatter(noisy, plant_model, proof):
    """With pHRI gains (K = 0, D = 7.5 I), 22 g payload and PH15_NDOB_AUTO, a 1 N push along
    x for 1 s switches the compensation to OFFLINE once and back ONLINE once (no chatter,
    also with ±1 encoder count of noise and filtered velocity); each latency is at least the
    dwell time and within a quarter observer time constant (0.25/L) of the first-order
    prediction dwell + ln(...)/L; HANDS_ON is flagged exactly while OFFLINE."""
    log, cfg = _handson_run(plant_model, noisy)
    assert np.all(log.status == binding.Status.OK)
    modes, flags = log.out["ndob_mode"], log.out["flags"]
    sw = np.nonzero(np.diff(modes))[0] + 1
    assert len(sw) == 2, [(log.t[k], modes[k]) for k in sw]
    assert modes[sw[0]] == M.OFFLINE and modes[sw[1]] == M.ONLINE
    L = float(cfg.ndob_Y[0] / cfg.ndob_Mhat[0])
    f, on_n, off_n = float(np.linalg.norm(PUSH)), float(cfg.handson_on_N), float(
        cfg.handson_off_N)
    dwell_on, dwell_off = float(cfg.handson_dwell_on), float(cfg.handson_dwell_off)
    # first-order estimate of a step force: |f_hat - baseline| = f (1 - e^{-L t}) crosses
    # on_N at ln(f / (f - on_N)) / L; after release it decays as f e^{-L t} to off_N
    pred_on = dwell_on + np.log(f / (f - on_n)) / L
    pred_off = dwell_off + np.log(f / off_n) / L
    lat_on = log.t[sw[0]] - T_ON
    lat_off = log.t[sw[1]] - T_OFF
    # tolerance: the hand-driven motion adds transients L·M_x·Δv ~ 0.1 N to the estimate
    # (M_x ~ 0.1 kg apparent mass, Δv ~ f/D = 0.13 m/s), i.e. ~ln(1.1)/L = 10 ms; 0.25/L = 26 ms
    tol = 0.25 / L
    assert dwell_on <= lat_on and abs(lat_on - pred_on) <= tol, lat_on
    assert dwell_off <= lat_off and abs(lat_off - pred_off) <= tol, lat_off
    walls = binding.Flag.WORKSPACE | binding.Flag.JOINT_WALL | binding.Flag.SATURATED
    assert not np.any(flags & walls)  # nothing but the hand and the payload acts
    hands = (flags & binding.Flag.HANDS_ON) != 0
    assert np.array_equal(hands, modes == M.OFFLINE)
    x = log.out["x"]
    moved = np.linalg.norm(x[sw[1]] - x[round(T_ON / DT)])
    k_rest = sw[1] + 200
    drift = np.linalg.norm(x[-1] - x[k_rest])
    fhat = log.out["f_hat"][round(T_OFF / DT) - 1]
    label = "±1 count noise, filtered qd" if noisy else "exact q, host qd"
    proof.record(
        f"{label}: OFFLINE after {lat_on * 1e3:.0f} ms (dwell {dwell_on * 1e3:.0f}, predicted "
        f"{pred_on * 1e3:.1f} ± {tol * 1e3:.0f}), ONLINE {lat_off * 1e3:.0f} ms after release "
        f"(dwell {dwell_off * 1e3:.0f}, predicted {pred_off * 1e3:.1f} ± {tol * 1e3:.0f}); "
        f"2 switches; f_hat at release {np.array2string(fhat, precision=3)} N"
    )
    proof.record(f"{label}: the hand moved the tip {moved * 1e3:.1f} mm; drift in the "
                 f"{log.t[-1] - log.t[k_rest]:.1f} s after re-engaging ONLINE "
                 f"{drift * 1e3:.2f} mm")


@pytest.mark.parametrize("stall", [False, True], ids=["no_stall", "after_100ms_stall"])
def test_handson_dwell_counts_samples_not_a_stall(stall, proof):
    """ph15.h (hands-on detector): the dwell times count each accepted cycle as at most
    dt_max, so one deviating sample never switches OFFLINE, also when a stall before it
    credits 100 ms (more than handson_dwell_on = 50 ms) to that cycle. The arm rests 1 s in
    AUTO (settled, detecting); then one sample with a host velocity (0, 8, -8) rad/s (inside
    v_max) puts |f_hat - baseline| far above handson_on_N. Before the fix the stalled case
    switched OFFLINE on that one sample (the dwell reached 0.101 s)."""
    cfg = binding.Controller.config_default()
    cfg.ndob_mode = M.AUTO
    c = binding.Controller(cfg)
    q0 = np.array([0.0, 0.3, 0.4])
    c.reset(q0)
    dt = float(cfg.dt_nominal)
    st, out = c.step(q0, dt, qd=np.zeros(3))
    x0 = np.array(out.x)  # hold the tip where it is (the law pushes nothing)
    for _ in range(1000):
        st, out = c.step(q0, dt, qd=np.zeros(3), x_d=x0)
        assert st == binding.Status.OK
    assert int(c.state.hands_on) == 0  # settled: detecting
    if stall:
        st, _ = c.step(q0, 0.1, qd=np.zeros(3), x_d=x0)  # dt > dt_max: rejected, credited
        assert st == binding.Status.REJECTED
        assert float(c.state.dt_pending) == pytest.approx(0.1)
    st, out = c.step(q0, dt, qd=np.array([0.0, 8.0, -8.0]), x_d=x0)
    assert st == binding.Status.OK
    dev = float(np.linalg.norm(np.asarray(out.f_hat) - np.asarray(c.state.baseline)))
    assert dev > float(cfg.handson_on_N)  # the sample does deviate
    assert float(c.state.dwell) <= float(cfg.dt_max)  # one cycle counts at most dt_max
    assert int(out.ndob_mode) == M.ONLINE and not (int(out.flags) & binding.Flag.HANDS_ON)
    proof.record(f"{'after a 100 ms stall' if stall else 'no stall'}: one sample with "
                 f"|f_hat - baseline| = {dev:.2f} N > {float(cfg.handson_on_N)} N: dwell "
                 f"{float(c.state.dwell) * 1e3:.1f} ms < {float(cfg.handson_dwell_on) * 1e3:.0f}"
                 " ms, still ONLINE")
