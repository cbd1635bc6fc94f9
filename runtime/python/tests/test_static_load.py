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
