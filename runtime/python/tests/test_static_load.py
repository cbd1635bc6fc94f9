"""A static load carried by the NDOB is not a fault and not a hand: regressions of two
problems found with the closed-loop simulator (the frozen-encoder test once counted the
compensated load torque as "net torque" and faulted a robot at rest; switching to AUTO under
a load above handson_on_N once latched a phantom hand because the f_hat baseline was not
restarted).

Plant as in test_modes.py: the generated model with a tip payload p_model does not know,
RK4 at 1 ms, ZOH torque. Sensing: encoder quantised to whole counts with the built-in
velocity filter (qd_valid = 0), as on the real device, or exact q with host velocity.
The friction-free simulated plant dithers by +-1 count under quantised feedback, which a
real device's friction stops; the rest state a real encoder reports (a constant reading) is
reproduced here by exact q settling to a bit-identical equilibrium.
"""

from __future__ import annotations

import closed_loop as sim
import numpy as np
import pytest

from ph15rt import binding
from verify import support

DT = 1e-3
Q_START = np.array([-0.35, 0.1, 0.3])


def _run(plant_model, payload: float, seconds: float, mode: int, switch_auto_at=None,
         quantised: bool = True):
    cfg = binding.Controller.config_default()
    binding.assign(cfg.K, np.zeros(9))  # Table I pHRI column
    binding.assign(cfg.D, 7.5 * np.eye(3))
    cfg.ndob_mode = mode
    c = binding.Controller(cfg)
    plant = plant_model.plant(support.pvec("cavusoglu2002", payload=payload), Q_START)
    res = np.array(support.robot().device.joint_resolution)

    def sensor(k, q):
        return sim.quantise(q, res) if quantised else q

    def on_tick(k, t, ctrl):
        if switch_auto_at is not None and k == round(switch_auto_at / DT):
            ctrl.set_mode(binding.NdobMode.AUTO)

    c.reset(sensor(0, Q_START))
    log = sim.simulate(c, plant, round(seconds / DT), sensor=sensor, host_qd=not quantised,
                       on_tick=on_tick)
    return log, c, cfg


def _longest_constant_run(q: np.ndarray) -> int:
    same = np.all(q[1:] == q[:-1], axis=1)
    best = cur = 0
    for s in same:
        cur = cur + 1 if s else 0
        best = max(best, cur)
    return best


def test_static_load_held_by_ndob_does_not_fault(plant_model, proof):
    """A robot held at rest by the NDOB (ONLINE, pHRI gains) under a static 60 g tip load
    (load torque ~0.13 N m, above frozen_tau) keeps running: no ENCODER_FROZEN fault once it
    has settled and the angle reading stays bit-identical for far longer than frozen_time."""
    log, c, cfg = _run(plant_model, 0.06, 3.5, binding.NdobMode.ONLINE, quantised=False)
    run = _longest_constant_run(log.q_meas) * DT
    load = float(np.abs(log.out["tau_ndob"][-1]).max())
    assert load > float(cfg.frozen_tau)  # the load really exceeds the threshold
    assert run > 2 * float(cfg.frozen_time)  # and the reading really is frozen
    faulted = np.nonzero(log.status == binding.Status.FAULTED)[0]
    assert len(faulted) == 0, (log.t[faulted[0]], binding.Cause(c.state.fault).name)
    proof.record(f"compensated load torque {load:.3f} N m (frozen_tau {float(cfg.frozen_tau)}"
                 f" N m); q bit-identical for {run:.2f} s (frozen_time "
                 f"{float(cfg.frozen_time)} s); no fault in {log.t[-1]:.1f} s")


def test_switch_to_auto_under_static_load_stays_online(plant_model, proof):
    """Switching to PH15_NDOB_AUTO while the NDOB carries a static 60 g load (f_hat ~0.59 N,
    above handson_on_N = 0.5 N) with no hand present leaves the compensation ONLINE."""
    log, _, cfg = _run(plant_model, 0.06, 2.5, binding.NdobMode.ONLINE, switch_auto_at=0.8)
    modes = log.out["ndob_mode"]
    fhat = float(np.linalg.norm(log.out["f_hat"][-1]))
    assert fhat > float(cfg.handson_on_N)  # the static load is above the on-threshold
    assert np.all(modes == binding.NdobMode.ONLINE)
    assert not np.any(log.out["flags"] & binding.Flag.HANDS_ON)
    assert np.all(log.status == binding.Status.OK)
    proof.record(f"|f_hat| = {fhat:.3f} N of static load (handson_on_N "
                 f"{float(cfg.handson_on_N)} N); AUTO from t = 0.8 s; ONLINE throughout "
                 f"{log.t[-1]:.1f} s, no HANDS_ON flag")


@pytest.mark.parametrize("payload", [0.1, 0.2, 0.3])
def test_start_in_auto_with_unknown_tool_stays_online(payload, plant_model, proof):
    """PH15_NDOB_AUTO from ph15_reset with a tool the model does not know (0.1-0.3 kg at the
    tip: f_hat 1-3 N, above handson_on_N): while the observer's estimate rises from 0 to the
    tool's weight the detector settles (handson_settle = 5/L) instead of taking the rise for
    a hand, so the compensation stays ONLINE and the observer carries the tool. Regression:
    with the baselines taken from the first estimate the detector latched a phantom hand
    after about 0.1 s and stayed OFFLINE with the compensation 0 for good (the tool's weight
    uncompensated: 13-23 cm of sag with Table I's K = 7.5 N/m; with K = 0 the arm sinks at
    W/D until it meets the walls). Checked at the end (3 s, 29 observer time constants):
    the tip is at rest and tau_NDOB equals the gravity torque the model misses,
    g_model(q) - g_true(q), computed from the generated model with and without the tool."""
    log, c, cfg = _run(plant_model, payload, 3.0, binding.NdobMode.AUTO, quantised=False)
    settle = 5.0 / float(np.min(np.asarray(c.params.ndob_L)))
    assert abs(float(c.params.handson_settle) - settle) <= 1e-12 * settle
    assert np.all(log.status == binding.Status.OK)
    assert np.all(log.out["ndob_mode"] == binding.NdobMode.ONLINE)
    assert not np.any(log.out["flags"] & binding.Flag.HANDS_ON)
    fhat = float(np.linalg.norm(log.out["f_hat"][-1]))
    assert fhat > float(cfg.handson_on_N)  # the tool alone exceeds the on-threshold
    q_end, qd_end = log.q[-1], log.qd[-1]
    missing = plant_model.missing_gravity(payload, q_end)
    err = float(np.abs(log.out["tau_ndob"][-1] - missing).max())
    # a first-order observer leaves e^{-L t} of the step after t (e^{-29} = 2.5e-13 here);
    # the rest is roundoff of the z recursion (measured <= 1.0e-14 relative; README)
    decay = float(np.exp(-float(np.min(np.asarray(c.params.ndob_L))) * log.t[-1]))
    assert err <= (decay + 1e-13) * float(np.abs(missing).max())
    assert float(np.abs(qd_end).max()) < 1e-3
    proof.record(f"{payload} kg tool unknown to the model, AUTO from reset: |f_hat| = "
                 f"{fhat:.2f} N > handson_on_N {float(cfg.handson_on_N)} N; ONLINE and no "
                 f"HANDS_ON for {log.t[-1]:.1f} s; tau_NDOB = g_model - g_true to "
                 f"{err:.1e} N m ({err / float(np.abs(missing).max()):.1e} relative)")


def test_auto_after_a_tool_change_under_the_hand_needs_rearming(plant_model, proof):
    """Known limit of the hands-on detector, and its recovery: the tool's mass changes
    (0.05 -> 0.10 kg, unknown to the model) while a hand pushes (1 N along x, 1.0-2.5 s).
    After the release the estimate settles at the new weight, 0.49 N away from the baseline
    learnt before the hand (above handson_off_N), so AUTO stays OFFLINE with the old
    compensation: the detector cannot tell a heavier tool from a hand that keeps pulling.
    The host re-arms it with ph15_set_mode(AUTO) (at 4.0 s): the baselines settle on the
    new load (handson_settle), the compensation returns ONLINE at once (blended) and stays
    there, and the observer carries the new tool (tau_NDOB = g_model(q) - g_true(q) at the
    end, from the generated model with and without the tool)."""
    t_push, t_change, t_release, t_rearm, t_end = 1.0, 1.5, 2.5, 4.0, 7.0
    cfg = binding.Controller.config_default()  # Table I simulation gains (K = 7.5 N/m)
    cfg.ndob_mode = binding.NdobMode.AUTO
    c = binding.Controller(cfg)
    plant = plant_model.plant(support.pvec("cavusoglu2002", payload=0.05), Q_START)
    heavier = plant_model.lump(support.pvec("cavusoglu2002", payload=0.10))
    baseline_before_rearm = np.zeros(3)

    def on_tick(k, t, ctrl):
        if k == round(t_change / DT):
            plant.set_pi(heavier)
        if k == round(t_rearm / DT):
            baseline_before_rearm[:] = np.asarray(ctrl.state.baseline)
            ctrl.set_mode(binding.NdobMode.AUTO)

    def force(t):
        return np.array([1.0, 0.0, 0.0]) if t_push - 1e-9 <= t < t_release - 1e-9 else None

    c.reset(Q_START)
    log = sim.simulate(c, plant, round(t_end / DT), force=force, on_tick=on_tick)
    assert np.all(log.status == binding.Status.OK)
    modes = log.out["ndob_mode"]
    hands = (log.out["flags"] & binding.Flag.HANDS_ON) != 0
    k_push, k_rel, k_rearm = (round(t / DT) for t in (t_push, t_release, t_rearm))
    assert not np.any(hands[:k_push])  # the first tool, learnt while settling
    assert np.any(hands[k_push:k_rel])  # the hand is detected
    assert np.all(hands[k_rel:k_rearm]) and np.all(modes[k_rel:k_rearm] == binding.NdobMode.OFFLINE)
    dev = float(np.linalg.norm(log.out["f_hat"][k_rearm - 1] - baseline_before_rearm))
    assert dev > float(cfg.handson_off_N)  # why it stays on (baseline unchanged since)
    assert not np.any(hands[k_rearm:])
    assert np.all(modes[k_rearm:] == binding.NdobMode.ONLINE)
    q_end = log.q[-1]
    missing = plant_model.missing_gravity(0.10, q_end)
    err = float(np.abs(log.out["tau_ndob"][-1] - missing).max())
    assert err <= 1e-3 * float(np.abs(missing).max())
    proof.record(f"tool 0.05 -> 0.10 kg under the hand: OFFLINE from the push until the "
                 f"re-arm ({t_rearm - t_release:.1f} s after the release; |f_hat - baseline| "
                 f"{dev:.2f} N > handson_off_N {float(cfg.handson_off_N)} N); after "
                 f"set_mode(AUTO) ONLINE for {t_end - t_rearm:.1f} s, no HANDS_ON; tau_NDOB = "
                 f"g_model - g_true to {err:.1e} N m")
