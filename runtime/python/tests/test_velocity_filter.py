"""The built-in velocity estimate (qd_valid = 0): a first-order low-pass (cutoff
qd_filter_cutoff_hz = 50 Hz, α = T/(τ + T), τ = 1/(2π f_c)) of the backward difference of
encoder-quantised angles, measured on a 1 Hz sinusoid against its discrete-time theory, and
against the figures claimed in ph15_config_default's comment (quantisation noise ~0.056 rad/s
rms unfiltered, ~0.010 rad/s filtered, 3.2 ms lag).

Theory (T = 1 ms). Chain: v_k = (1 − z⁻¹)/T q_k, y_k = (1 − α) y_{k−1} + α v_k, so for
q = A sin ωt the estimate is |G| A ω cos(ωt − ω t_lag) with
G(ω) = α/(1 − (1 − α)e^{−jωT}) · (1 − e^{−jωT})/(jωT), t_lag = −arg G / ω
(≈ τ from the filter + T/2 from the backward difference). Quantisation error e_k uniform in
±Δ/2 and independent from sample to sample (the 1 Hz, 0.3 rad sinusoid moves up to 14
counts per sample) has variance Δ²/12; its backward difference has rms Δ/T · √(2/12), and
after the filter (impulse response α(1 − z⁻¹)/(1 − (1 − α)z⁻¹), Σh² = 2α²/(2 − α))
Δ/T · √(1/12) · √(2α²/(2 − α)).

Tolerances: the noise rms is estimated from ~2800 samples whose effective number is
reduced by the filter's correlation (~N(1 − β)/(1 + β) ≈ 380, β = 1 − α), so its relative
standard error is ~1/√(2·380) = 3.6 %: 10 % is ~3σ. The phase is estimated by least
squares at 1 Hz, where the differenced noise has almost no power (|1 − e^{−jωT}|² = (ωT)²):
its error is about Δ/(A √N) ≈ 1e-5 rad = 1.5 µs, so 10 µs on the lag is ~7σ.
"""

from __future__ import annotations

import re
from pathlib import Path

import closed_loop as sim
import numpy as np

from ph15rt import binding
from verify import support

REPO = Path(__file__).resolve().parents[3]

DT = 1e-3
FREQ = 1.0
AMP = np.array([0.3, 0.3, 0.3])
Q0 = np.array([0.0, 0.3, 0.5])
N = 3000
SKIP = 200  # start transient of the filter (filt starts at 0): 200 ms = 60 τ


def _theory(alpha: float, w: float) -> complex:
    z = np.exp(1j * w * DT)
    return alpha / (1.0 - (1.0 - alpha) / z) * (1.0 - 1.0 / z) / (1j * w * DT)


def test_velocity_filter_against_theory(proof):
    """With encoder-quantised q only (qd_valid = 0) the velocity estimate of a 1 Hz sinusoid
    has the gain and lag of the discrete filter theory (lag ≈ τ + T/2 = 3.68 ms) and
    quantisation noise equal to the white-quantisation theory: 0.056 rad/s rms before the
    filter, 0.010 rad/s after it for joints 2 and 3, which is what the config comment in
    ph15_config.c says (checked at its rounding: it once said 0.022)."""
    res = np.array(support.robot().device.joint_resolution)
    cfg = binding.Controller.config_default()
    cfg.law = binding.Law.V3  # the torque is irrelevant here: K = D = 0 keeps it = ĝ
    binding.assign(cfg.K, np.zeros(9))
    binding.assign(cfg.D, np.zeros(9))
    c = binding.Controller(cfg)
    w = 2 * np.pi * FREQ
    t = np.arange(N) * DT
    q = Q0 + AMP * np.sin(w * t)[:, None]
    qm = sim.quantise(q, res)
    c.reset(qm[0])
    est = np.zeros((N, 3))
    for k in range(1, N):
        st, out = c.step(qm[k], DT, sample_id=k)
        assert st == binding.Status.OK
        assert out.flags & binding.Flag.QD_FILTERED
        est[k] = out.qd
    tau_f = float(c.params.qd_filter_tau)
    np.testing.assert_allclose(tau_f, 1 / (2 * np.pi * float(cfg.qd_filter_cutoff_hz)))
    alpha = DT / (tau_f + DT)
    G = _theory(alpha, w)
    lag_theory = -np.angle(G) / w
    tt = t[SKIP:]
    X = np.column_stack([np.sin(w * tt), np.cos(w * tt)])
    qd_true = AMP * w * np.cos(w * t)[:, None]
    for j in range(3):
        coef, *_ = np.linalg.lstsq(X, est[SKIP:, j], rcond=None)
        amp = float(np.hypot(*coef))
        lag = (np.pi / 2 - np.arctan2(coef[1], coef[0])) / w  # a sin + b cos vs A w cos
        noise = float((est[SKIP:, j] - X @ coef).std())
        raw = np.diff(qm[:, j]) / DT - np.diff(q[:, j]) / DT  # quantisation part only
        raw_rms = float(raw[SKIP:].std())
        total = float(np.sqrt(np.mean((est[SKIP:, j] - qd_true[SKIP:, j]) ** 2)))
        d = res[j] / DT
        noise_theory = d * np.sqrt(1 / 12) * np.sqrt(2 * alpha**2 / (2 - alpha))
        raw_theory = d * np.sqrt(2 / 12)
        assert abs(amp / (AMP[j] * w) - abs(G)) <= 1e-4
        assert abs(lag - lag_theory) <= 10e-6
        assert abs(noise / noise_theory - 1) <= 0.10
        assert abs(raw_rms / raw_theory - 1) <= 0.10
        proof.record(
            f"joint {j + 1} (Δ = {res[j]:.3e} rad): lag {lag * 1e3:.3f} ms (theory "
            f"{lag_theory * 1e3:.3f} = filter {tau_f * 1e3:.3f} + T/2 0.5), gain "
            f"{amp / (AMP[j] * w):.5f} ({abs(G):.5f}); noise rms unfiltered "
            f"{raw_rms:.4f} rad/s (theory {raw_theory:.4f}, max {np.abs(raw).max():.3f}), "
            f"filtered {noise:.4f} (theory {noise_theory:.4f}); total rms error incl. lag "
            f"{total:.4f} rad/s at {AMP[j] * w:.2f} rad/s amplitude"
        )
    # joint 3 (joints 2 and 3 share the resolution): the comment quotes the theory, which
    # the measurement above matches within 10 %
    raw_rms_last, noise_last = raw_theory, noise_theory
    comment = (REPO / "runtime" / "src" / "ph15_config.c").read_text()
    claimed = {k: float(v) for k, v in (
        ("raw", re.search(r"~(0\.\d+) rad/s\s*\*?\s*rms: the difference", comment).group(1)),
        ("filtered", re.search(r"cuts it to ~(0\.\d+) rad/s", comment).group(1)))}
    # the comment's figures are this measurement's at their rounding (joint 2 and 3 share the
    # resolution; the comment quotes those joints' figures)
    assert f"{raw_rms_last:.3f}" == f"{claimed['raw']:.3f}", (raw_rms_last, claimed)
    assert f"{noise_last:.3f}" == f"{claimed['filtered']:.3f}", (noise_last, claimed)
    proof.record(f"ph15_config_default comment: {claimed['raw']} rad/s unfiltered (theory "
                 f"{raw_rms_last:.4f}), {claimed['filtered']} rad/s filtered (theory "
                 f"{noise_last:.4f}), 3.2 ms lag (the filter's τ; the backward difference "
                 "adds T/2 = 0.5 ms)")


def test_velocity_filter_across_a_host_stall(proof):
    """A host stall (the sample arrives 5, 30, 100 or 250 ms = dt_stall_max after the last
    one, on the moving 1 Hz sinusoid, encoder-quantised q only) is rejected as ``dt`` and
    counted, and its dt is credited as the time it took (``dt_pending``); the next sample is
    used (no encoder jump) and its estimate is the filter's response over the true interval
    T = stall + 1 ms to the measured average velocity (q1 - q0)/T: y = y0 + α_T (v - y0),
    α_T = T/(τ + T), to rounding (1e-9 rad/s). A 300 ms gap (beyond dt_stall_max) is unknown
    time: credited 1 ms, so the next sample is an encoder jump whenever the motion exceeds
    v_max (1 ms + 1 ms) + jump_margin (checked from the sinusoid)."""
    res = np.array(support.robot().device.joint_resolution)
    cfg = binding.Controller.config_default()
    cfg.law = binding.Law.V3
    binding.assign(cfg.K, np.zeros(9))
    binding.assign(cfg.D, np.zeros(9))
    w = 2 * np.pi * FREQ
    stall_max = float(cfg.dt_stall_max)
    v_max = np.array(cfg.v_max, dtype=float)
    margin = np.array(cfg.jump_margin, dtype=float)

    def q_at(t: float) -> np.ndarray:
        return sim.quantise((Q0 + AMP * np.sin(w * t))[None, :], res)[0]

    for stall in (5e-3, 30e-3, 100e-3, stall_max, 0.3):
        c = binding.Controller(cfg)
        c.reset(q_at(0.0))
        tau_f = float(c.params.qd_filter_tau)
        t = 0.0
        for _ in range(400):  # 0.4 s: filter settled, the joints moving
            t += DT
            st, out = c.step(q_at(t), DT)
            assert st == binding.Status.OK
        q0, y0, t0 = q_at(t), out.qd.copy(), t
        t += stall
        st, out = c.step(q_at(t), stall)
        assert st == binding.Status.REJECTED
        assert out.reject_cause == binding.Cause.DT and out.dt_rejected == 1
        credited = stall if stall <= stall_max else float(cfg.dt_nominal)
        assert float(c.state.dt_pending) == credited
        t += DT
        q1 = q_at(t)
        st, out = c.step(q1, DT)
        T = t - t0
        if stall <= stall_max:
            assert st == binding.Status.OK, binding.Cause(out.reject_cause)
            v = (q1 - q0) / T
            alpha = T / (tau_f + T)
            expect = y0 + alpha * (v - y0)
            np.testing.assert_allclose(out.qd, expect, rtol=0, atol=1e-9)
            v_true = (AMP * (np.sin(w * t) - np.sin(w * t0))) / T  # unquantised average
            proof.record(
                f"{stall * 1e3:.0f} ms stall: rejected dt, credited {credited * 1e3:.0f} ms; "
                f"next qd {np.array2string(out.qd, precision=4)} rad/s, true average "
                f"{np.array2string(v_true, precision=4)} (over the 2 ms a 1 ms credit gave: "
                f"{np.array2string((q1 - q0) / 2e-3, precision=3)})")
        else:
            jump = bool(np.any(np.abs(q1 - q0) > v_max * (credited + DT) + margin))
            assert jump  # the sinusoid moves far in 0.3 s
            assert st == binding.Status.REJECTED
            assert out.reject_cause == binding.Cause.ENCODER_JUMP
            proof.record(f"{stall * 1e3:.0f} ms gap (> dt_stall_max {stall_max * 1e3:.0f} ms): "
                         f"credited {credited * 1e3:.0f} ms, next sample encoder_jump")
