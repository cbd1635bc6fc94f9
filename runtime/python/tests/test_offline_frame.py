"""PH15_NDOB_OFFLINE's two frames (ph15_config.offline_frame): the paper's constant joint torque
(JOINT) and a constant tip force through this pose's J^T (CARTESIAN, the default).

Setting (the pHRI application, Table I pHRI column: K = 0, D = 7.5 I; the hands-on detector
chooses the mode): a 0.2 kg tool at the tip that the model does not know, carried by the
observer from reset; a hand lifts the scope with 1 N along +y for 1 s (about 12 cm), then lets
go. The tool's weight is a constant force at the tip, f_w = (0, -m g, 0) in the paper frame
(gravity along -y), so the torque the model misses is g_model(q) - g_true(q) = J(q)^T f_w at
every pose: a joint torque captured at the grasp is wrong after the move, a tip force is not.
Plant as in test_modes.py (generated model, RK4 at 1 ms, ZOH torque, exact q, host qd).
"""

from __future__ import annotations

import closed_loop as sim
import numpy as np
import pytest

from ph15rt import binding
from verify import support

DT = 1e-3
Q_START = np.array([-0.35, 0.1, 0.3])
TOOL_KG = 0.2
G = float(support.pvec("cavusoglu2002")[0])  # the set's gravity (PH15_P_GRAVITY = 0)
T_ON, T_OFF, T_RUN = 1.5, 2.5, 5.0
LIFT = np.array([0.0, 1.0, 0.0])  # [N]


def _run(plant_model, frame: int):
    cfg = binding.Controller.config_default()
    binding.assign(cfg.K, np.zeros(9))
    binding.assign(cfg.D, 7.5 * np.eye(3))
    cfg.ndob_mode = binding.NdobMode.AUTO
    cfg.offline_frame = frame
    c = binding.Controller(cfg)
    plant = plant_model.plant(support.pvec("cavusoglu2002", payload=TOOL_KG), Q_START)
    captured = {}

    def on_tick(k, t, ctrl):
        if k == round((T_OFF - 0.01) / DT):  # while the hand still holds it
            captured["offline_f"] = np.array(ctrl.state.offline_f)
            captured["offline_c"] = np.array(ctrl.state.offline_c)

    def force(t):
        return LIFT if T_ON - 1e-9 <= t < T_OFF - 1e-9 else None

    c.reset(Q_START)
    log = sim.simulate(c, plant, round(T_RUN / DT), force=force, on_tick=on_tick)
    return log, cfg, c, captured


@pytest.fixture(scope="module")
def runs(plant_model):
    return {f: _run(plant_model, f) for f in binding.OfflineFrame}


def test_tool_weight_is_a_tip_force(plant_model, runs, proof):
    """The premise, from the generated model alone: for a point-mass tool the missing gravity
    torque is J(q)^T (0, -m g, 0) at every pose the hand visits (to rounding)."""
    log = runs[binding.OfflineFrame.JOINT][0]
    f_w = np.array([0.0, -TOOL_KG * G, 0.0])
    worst = 0.0
    for k in range(0, len(log.t), 250):
        q = log.q[k]
        J = plant_model.plant(support.pvec("cavusoglu2002"), q).terms(q, np.zeros(3))[1]
        m = plant_model.missing_gravity(TOOL_KG, q)
        worst = max(worst, float(np.abs(m - J.T @ f_w).max() / np.abs(m).max()))
    assert worst <= 1e-12
    proof.record(f"g_model - g_true = J^T f_w to {worst:.1e} (relative) along the whole run")


@pytest.mark.parametrize("frame", list(binding.OfflineFrame), ids=lambda f: f.name)
def test_hand_switches_once_each_way(frame, runs):
    """In both frames the detector switches OFFLINE at the lift and ONLINE after the release,
    once each, every sample used."""
    log = runs[frame][0]
    assert np.all(log.status == binding.Status.OK)
    modes = log.out["ndob_mode"]
    sw = np.nonzero(np.diff(modes))[0] + 1
    assert [int(modes[k]) for k in sw] == [binding.NdobMode.OFFLINE, binding.NdobMode.ONLINE]
    assert T_ON < log.t[sw[0]] < T_OFF < log.t[sw[1]]


def test_cartesian_offline_carries_the_tool_across_poses(plant_model, runs, proof):
    """CARTESIAN: while OFFLINE (after the blend) the compensation is J(q)^T f_c at every
    pose, with f_c the detector's baseline at the grasp; f_c is the tool's weight f_w up to
    what the baseline can have followed of the hand's force before the detector fired:
    at most handson_on_N (1 - e^(-t_cross / handson_baseline_tau)), t_cross = the switch
    time minus the lift onset minus handson_dwell_on. JOINT keeps the torque captured at the
    grasp: after the lift it misses part of the tool's weight, and the released scope drifts
    further (both measured and compared). Both misses at the release are explained from the
    model: CARTESIAN's is J^T (f_c - f_w), JOINT's the change of J^T f_w between the grasp
    and the release, within the baseline's error J^T (f_c - f_w)."""
    log, cfg, _, cap = runs[binding.OfflineFrame.CARTESIAN]
    modes = log.out["ndob_mode"]
    sw = np.nonzero(np.diff(modes))[0] + 1
    k_from = sw[0] + round(float(cfg.blend_time) / DT) + 1
    f_c = cap["offline_f"]
    ident = 0.0
    for k in range(k_from, sw[1]):
        q = log.q_meas[k]
        J = plant_model.plant(support.pvec("cavusoglu2002"), q).terms(q, np.zeros(3))[1]
        comp = log.out["tau_comp"][k]
        ident = max(ident, float(np.abs(comp - J.T @ f_c).max() / np.abs(comp).max()))
    assert ident <= 1e-12
    f_w = np.array([0.0, -TOOL_KG * G, 0.0])
    t_cross = log.t[sw[0]] - T_ON - float(cfg.handson_dwell_on)
    bound = float(cfg.handson_on_N) * (1.0 - np.exp(-t_cross / float(cfg.handson_baseline_tau)))
    f_err = float(np.linalg.norm(f_c - f_w))
    assert f_err <= bound

    def offline_error(frame):
        lg = runs[frame][0]
        s = np.nonzero(np.diff(lg.out["ndob_mode"]))[0] + 1
        k_end = s[1] - 1  # the last OFFLINE cycle
        m = plant_model.missing_gravity(TOOL_KG, lg.q[k_end])
        return float(np.abs(lg.out["tau_comp"][k_end] - m).max() / np.abs(m).max())

    def drift(frame):
        x = runs[frame][0].out["x"]
        return float(np.linalg.norm(x[-1] - x[round(T_OFF / DT)]))

    lifted = float(np.linalg.norm(log.out["x"][round(T_OFF / DT)] - log.out["x"][round(T_ON / DT)]))
    e_cart, e_joint = offline_error(binding.OfflineFrame.CARTESIAN), offline_error(
        binding.OfflineFrame.JOINT)
    d_cart, d_joint = drift(binding.OfflineFrame.CARTESIAN), drift(binding.OfflineFrame.JOINT)
    assert e_cart < e_joint and d_cart < d_joint
    # the two misses explained: CARTESIAN misses J^T (f_c - f_w), JOINT the change of the
    # tool's joint torque J^T f_w between the grasp (the baseline before the hand: q at
    # T_ON) and the release, both up to the baseline's own error J^T (f_c - f_w)
    lg_j = runs[binding.OfflineFrame.JOINT][0]
    s_j = np.nonzero(np.diff(lg_j.out["ndob_mode"]))[0] + 1
    q_rel, q_grasp = lg_j.q[s_j[1] - 1], lg_j.q[round(T_ON / DT)]
    m_rel = plant_model.missing_gravity(TOOL_KG, q_rel)
    J_gr = plant_model.plant(support.pvec("cavusoglu2002"), q_grasp).terms(q_grasp,
                                                                           np.zeros(3))[1]
    base_err = float(np.abs(J_gr.T).sum(axis=1).max()) * bound  # |J^T e|_inf, |e| <= bound
    pred_joint = float(np.abs(J_gr.T @ f_w - m_rel).max() / np.abs(m_rel).max())
    assert abs(e_joint - pred_joint) <= base_err / float(np.abs(m_rel).max())
    lg_c = runs[binding.OfflineFrame.CARTESIAN][0]
    s_c = np.nonzero(np.diff(lg_c.out["ndob_mode"]))[0] + 1
    q_rc = lg_c.q[s_c[1] - 1]
    J_rc = plant_model.plant(support.pvec("cavusoglu2002"), q_rc).terms(q_rc, np.zeros(3))[1]
    m_rc = plant_model.missing_gravity(TOOL_KG, q_rc)
    pred_cart = float(np.abs(J_rc.T @ (f_c - f_w)).max() / np.abs(m_rc).max())
    assert abs(e_cart - pred_cart) <= 1e-9
    proof.record(
        f"lift {lifted * 1e3:.0f} mm: CARTESIAN compensation = J^T f_c to {ident:.1e}; |f_c - "
        f"f_w| = {f_err:.3f} N <= {bound:.3f} N (baseline bound); missed tool torque at the "
        f"release CARTESIAN {e_cart:.1%} (J^T (f_c - f_w): {pred_cart:.1%}), JOINT "
        f"{e_joint:.1%} (the pose change of J^T f_w: {pred_joint:.1%} +- "
        f"{base_err / float(np.abs(m_rel).max()):.1%}); drift of the released scope "
        f"CARTESIAN {d_cart * 1e3:.1f} mm, JOINT {d_joint * 1e3:.1f} mm"
    )


def test_explicit_offline_captures_both_frames(plant_model, proof):
    """An explicit switch to OFFLINE captures, in the cycle of the switch, the estimate as a
    joint torque (offline_c = tau_NDOB) and as a tip force (offline_f = f_hat), bit for bit."""
    cfg = binding.Controller.config_default()
    cfg.offline_frame = binding.OfflineFrame.CARTESIAN
    c = binding.Controller(cfg)
    plant = plant_model.plant(support.pvec("cavusoglu2002", payload=TOOL_KG), Q_START)
    c.reset(Q_START)
    k_switch = 800
    seen = {}

    def on_tick(k, t, ctrl):
        if k == k_switch:
            ctrl.set_mode(binding.NdobMode.OFFLINE)
        if k == k_switch + 1:
            seen["offline_c"] = np.array(ctrl.state.offline_c)
            seen["offline_f"] = np.array(ctrl.state.offline_f)

    log = sim.simulate(c, plant, k_switch + 2, on_tick=on_tick)
    assert np.all(log.status == binding.Status.OK)
    assert np.array_equal(seen["offline_c"], log.out["tau_ndob"][k_switch])
    assert np.array_equal(seen["offline_f"], log.out["f_hat"][k_switch])
    proof.record(f"switch at {k_switch} ms: offline_f = f_hat = "
                 f"{np.array2string(seen['offline_f'], precision=3)} N, offline_c = tau_NDOB")
