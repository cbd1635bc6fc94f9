"""The NDOB (eq. 8) in closed loop converges to a constant disturbance with the designed
time constant 1/L = Mhat/Y = 1/9.58 s (Table I), measured on a simulated plant.

Experiment. Plant: the generated model (derive.cmodel) at the true parameters, RK4 at the
1 ms servo period, torque held (ZOH). Controller: defaults (law V2, K = 7.5 I, D = 2√7.5 I)
with the NDOB compensation OFF, so the estimate does not feed back (the observer runs).
The robot rests at Q0, held by the impedance law at x_d = x(Q0) with exact gravity
compensation (p_model = the plant's p). At T_STEP a 22 g tip payload is attached to the
plant and, in the same tick, x_d is raised by m g / K along y, so the spring's extra force
K Δx_d = m g carries the added weight: the net force on the robot does not change and it
stays at rest, while the observer's input u = Ŝ q̇ + ĝ − Y q̇ − τ steps from 0 to
−g_payload(Q0) (the payload torque, from the SymPy model). The estimate must follow
τ(t) = −g_payload (1 − e^{−L t}).

With the torque-rate limit raised (the torque steps within one sample) the step is exact
and the ZOH observer must equal the continuous closed form to rounding, Euler must deviate
by its known discretisation error; with the default 20 N m/s limit the 2 ms torque ramp
and the robot's resulting 0.1 mrad motion perturb the input, and the deviation must be
explained by them.
"""

from __future__ import annotations

import closed_loop as sim
import numpy as np
import pytest

from ph15rt import binding
from verify import support

Q0 = np.array([0.2, 0.3, 0.5])
PAYLOAD = 0.022
DT = 1e-3
T_STEP = 1.0
T_END = 2.5
K_STEP = round(T_STEP / DT)


def _experiment(plant_model, discretization: int, dtau_max: float | None):
    nm = support.numeric_model()
    p0 = support.pvec("cavusoglu2002")
    p1 = support.pvec("cavusoglu2002", payload=PAYLOAD)
    cfg = binding.Controller.config_default()
    cfg.ndob_mode = binding.NdobMode.OFF
    cfg.ndob_discretization = discretization
    if dtau_max is not None:
        binding.assign(cfg.dtau_max, [dtau_max] * 3)
    c = binding.Controller(cfg)
    K = binding.to_array(cfg.K, (3, 3))
    plant = plant_model.plant(p0, Q0)
    c.reset(Q0)
    zero = np.zeros(3)
    x0 = nm.x(Q0, zero, p0)
    dx = np.linalg.solve(K, np.array([0.0, PAYLOAD * p0[0], 0.0]))
    pi1 = plant_model.lump(p1)

    def on_tick(k, t, ctrl):
        if k == K_STEP:
            plant.set_pi(pi1)

    def reference(t):
        return (x0 + dx if t >= T_STEP - 1e-9 else x0), zero, zero

    log = sim.simulate(c, plant, round(T_END / DT), on_tick=on_tick, reference=reference,
                       log_u=True)
    assert np.all(log.status == binding.Status.OK)
    target = -(nm.g(Q0, zero, p1) - nm.g(Q0, zero, p0))  # -g_payload(Q0)
    L = float(cfg.ndob_Y[0]) / float(cfg.ndob_Mhat[0])
    np.testing.assert_allclose(binding.to_array(c.params.ndob_L), L, rtol=1e-15)
    return log, target, L, cfg


def _t63(tau: np.ndarray, s: np.ndarray, base: float, target: float) -> float:
    """Time (linear interpolation between samples) when tau reaches 1 - 1/e of the step."""
    frac = (tau - base) / (target - base)
    level = 1.0 - np.exp(-1.0)
    i = int(np.argmax(frac >= level))
    assert i > 0
    return float(s[i - 1] + (level - frac[i - 1]) / (frac[i] - frac[i - 1]) * (s[i] - s[i - 1]))


def _joints(target: np.ndarray) -> list[int]:
    return [j for j in range(3) if abs(target[j]) > 1e-3]


def test_observer_step_exact_zoh_and_euler(plant_model, proof):
    """With the torque stepping within one sample (robot exactly at rest), the ZOH observer's
    response to the payload step equals the continuous first-order response
    −g_payload (1 − e^{−L t}) to rounding (63 % rise time = 1/L within the sampling
    interpolation error), and forward Euler deviates from it by exactly its discretisation
    error max_n |(1 − L T)^n − e^{−n L T}|."""
    logs = {}
    for disc in binding.NdobDiscretization:
        log, target, L, _ = _experiment(plant_model, disc, dtau_max=1000.0)
        logs[disc] = log
        s = log.t[K_STEP:] - log.t[K_STEP]
        tau = log.out["tau_ndob"][K_STEP:]
        motion = np.abs(log.q - Q0).max()
        assert motion <= 1e-12
        assert np.abs(log.out["tau_ndob"][:K_STEP]).max() <= 1e-12  # nothing to estimate
        n = np.arange(len(s))
        if disc == binding.NdobDiscretization.ZOH:
            shape = 1.0 - np.exp(-L * s)
            t63_theory = 1.0 / L
        else:
            shape = 1.0 - (1.0 - L * DT) ** n
            t63_theory = -DT / np.log(1.0 - L * DT)  # (1 - L T)^n = 1/e
        closed = target[None, :] * (1.0 - np.exp(-L * s))[:, None]
        for j in _joints(target):
            rel = np.abs(tau[:, j] - closed[:, j]).max() / abs(target[j])
            own = np.abs(tau[:, j] - target[j] * shape).max() / abs(target[j])
            t63 = _t63(tau[:, j], s, 0.0, target[j])
            # own-model agreement: rounding of len(s) recursion steps, ~4 ε each
            assert own <= 4 * len(s) * np.finfo(float).eps
            # linear interpolation of the exponential between samples: |err| <= L T^2 / 8
            assert abs(t63 - t63_theory) <= L * DT**2 / 4
            assert abs(t63 - 1.0 / L) <= DT
            if disc == binding.NdobDiscretization.ZOH:
                assert rel <= 4 * len(s) * np.finfo(float).eps
            else:
                euler_theory = np.abs((1.0 - L * DT) ** n - np.exp(-L * DT * n)).max()
                assert abs(rel - euler_theory) <= 1e-9
            proof.record(
                f"{disc.name} joint {j + 1}: step {target[j]:+.5f} N m, t63 {t63 * 1e3:.4f} ms "
                f"(1/L = {1e3 / L:.4f} ms), max |τ_NDOB − continuous| / |step| = {rel:.2e}, "
                f"robot motion {motion:.1e} rad"
            )
    zoh, eul = (logs[d].out["tau_ndob"] for d in binding.NdobDiscretization)
    step = np.abs(target).max()
    proof.record(f"max |ZOH − EULER| over the step response: {np.abs(zoh - eul).max():.3e} N m "
                 f"= {np.abs(zoh - eul).max() / step:.3%} of the step (theory e⁻¹ L T / 2 = "
                 f"{np.exp(-1) * L * DT / 2:.3%})")


def test_observer_step_with_rate_limit(plant_model, proof):
    """With the default 20 N m/s torque-rate limit (2 ms torque ramp, the robot moves
    ~0.1 mrad), the ZOH estimate still rises to 63 % of the payload torque within one sample
    of 1/L, settles on it, and its deviation from the continuous response is bounded by the
    observer input's own deviation from a clean step: (1 − e^{−LT}) Σ|Δu| + |Y q̇|."""
    log, target, L, cfg = _experiment(plant_model, binding.NdobDiscretization.ZOH, None)
    a = np.exp(-L * DT)
    Y = float(cfg.ndob_Y[0])
    s = log.t[K_STEP:] - log.t[K_STEP]
    tau = log.out["tau_ndob"][K_STEP:]
    closed = target[None, :] * (1.0 - np.exp(-L * s))[:, None]
    u = log.u_prev  # observer input of the interval after each tick
    u_ideal = np.where(np.arange(len(u))[:, None] >= K_STEP, target[None, :], 0.0)
    # deviation bound per tick k >= K_STEP: inputs of intervals j < k
    du = np.abs(u - u_ideal)
    cum = np.cumsum(du, axis=0)
    bound = (1.0 - a) * np.vstack([np.zeros((1, 3)), cum[:-1]])[K_STEP:] + np.abs(
        Y * log.qd[K_STEP:]) + 1e-15
    motion = np.abs(log.q - Q0).max()
    for j in _joints(target):
        dev = np.abs(tau[:, j] - closed[:, j])
        assert np.all(dev <= bound[:, j]), (j, (dev - bound[:, j]).max())
        t63 = _t63(tau[:, j], s, float(log.out["tau_ndob"][K_STEP - 1, j]), target[j])
        assert abs(t63 - 1.0 / L) <= DT
        final = abs(tau[-1, j] - target[j]) / abs(target[j])
        # what is left at the end: the continuous response's e^{-L s} (6e-7 after 1.5 s)
        # plus the input deviations as the observer remembers them, each decayed by a per
        # tick since (z+ = a z + (1 - a) u), plus |Y qd| of the last tick
        remembered = 0.0
        for k in range(K_STEP, len(u) - 1):
            remembered = a * remembered + (1.0 - a) * du[k, j]
        left = (abs(target[j]) * np.exp(-L * s[-1]) + remembered
                + abs(Y * log.qd[-1, j]) + 1e-15)
        assert final * abs(target[j]) <= left
        assert left <= 1e-3 * abs(target[j])  # the bound itself is tight, not a formality
        proof.record(
            f"joint {j + 1}: t63 {t63 * 1e3:.3f} ms (1/L {1e3 / L:.3f} ms), max |τ_NDOB − "
            f"continuous| {dev.max() / abs(target[j]):.2%} of the step (bound "
            f"{bound[:, j].max() / abs(target[j]):.2%}), final error {final:.1e} (bound "
            f"{left / abs(target[j]):.1e})"
        )
    proof.record(f"robot motion max |q − Q0| = {motion:.2e} rad")


@pytest.mark.parametrize("disc", list(binding.NdobDiscretization), ids=lambda d: d.name)
def test_observer_uses_applied_torque(disc, plant_model, proof):
    """The observer input is built from the torque actually applied (after the rate limit):
    u = Ŝ q̇ + ĝ − Y q̇ − τ_applied, recomputed here from the logged state with the SymPy
    model (no wind-up on a limited torque)."""
    log, _, _, cfg = _experiment(plant_model, disc, None)
    nm = support.numeric_model()
    p0 = support.pvec("cavusoglu2002")
    Y = binding.to_array(cfg.ndob_Y)
    ks = list(range(K_STEP - 2, K_STEP + 8)) + list(range(K_STEP + 500, K_STEP + 505))
    worst = 0.0
    for k in ks:
        q, qd = log.q_meas[k], log.out["qd"][k]
        u = nm.S(q, qd, p0) @ qd + nm.g(q, qd, p0) - Y * qd - log.out["tau"][k]
        worst = max(worst, float(np.abs(u - log.u_prev[k]).max()))
    rate_limited = int(np.count_nonzero(log.out["flags"][K_STEP:K_STEP + 10]
                                        & binding.Flag.RATE_LIMITED))
    assert rate_limited >= 1  # the experiment really exercises the limiter
    assert worst <= 1e-15
    proof.record(f"{disc.name}: {len(ks)} ticks, {rate_limited} rate-limited after the step, "
                 f"max |u_C − u_ref| = {worst:.1e} N m")
