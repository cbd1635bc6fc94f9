"""sim.claims: the first-principles predictions (scalar loops, inertia, bounds), the verdict
logic on synthetic metrics, and byte-stable reports and figures (no engine needed)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

from sim import claims, config, figures
from sim.log import Log, Stats
from sim.scenario import Force, ForceKind, Scenario

L_TABLE_I = 9.58e-3 / 1.0e-3  # Table I: L = Y Mhat^-1


@pytest.fixture(scope="module")
def files() -> list[config.StudyFile]:
    return config.load_all()


def _tf_at(sys: signal.StateSpace, s: complex) -> np.ndarray:
    """C (sI - A)^-1 B + D."""
    n = sys.A.shape[0]
    return sys.C @ np.linalg.solve(s * np.eye(n) - sys.A, sys.B) + sys.D


masses = st.floats(0.02, 0.2)
gains = st.tuples(st.floats(1.0, 30.0), st.floats(1.0, 15.0), st.floats(2.0, 100.0))


@settings(max_examples=40, deadline=None)
@given(m=masses, mo=st.floats(0.005, 0.1), kdl=gains)
def test_scalar_loop_poles_are_the_characteristic_polynomial(m, mo, kdl):
    """The state-space scalar loop (plant + V3 + the eq. 8 observer) has the poles of
    Dn(s) = m s^3 + (L mo + D) s^2 + (D L + K) s + K L with the NDOB on, and those of
    m s^2 + D s + K plus the observer's own -L with it off."""
    K, D, L = kdl
    on = np.sort_complex(np.linalg.eigvals(claims.scalar_loop(m, mo, K, D, L).A))
    assert np.allclose(on, np.sort_complex(np.roots(claims.dn_poly(m, mo, K, D, L))),
                       rtol=1e-7, atol=1e-7)
    off = np.sort_complex(np.linalg.eigvals(claims.scalar_loop(m, mo, K, D, L, ndob=False).A))
    want = np.sort_complex(np.append(np.roots([m, D, K]), -L))
    assert np.allclose(off, want, rtol=1e-7, atol=1e-7)


@settings(max_examples=25, deadline=None)
@given(m=masses, mo=st.floats(0.005, 0.1), kdl=gains)
def test_scalar_loop_static_gains(m, mo, kdl):
    """At s = 0: without the NDOB a force F deflects by F/K; with it the deflection is 0 and
    f_hat = F (a constant disturbance is fully estimated and rejected, eq. 11); with K = 0
    the observer turns the pure damper into a spring of stiffness D L."""
    K, D, L = kdl
    f_in = 3  # input index of the external force
    off = _tf_at(claims.scalar_loop(m, mo, K, D, L, ndob=False), 0.0)
    on = _tf_at(claims.scalar_loop(m, mo, K, D, L), 0.0)
    # K = 0: x has a free integrator that the force input cannot excite (pole-zero
    # cancellation at s = 0), so take the limit s -> 0
    k0 = _tf_at(claims.scalar_loop(m, mo, 0.0, D, L), 1e-7)
    assert off[0, f_in] == pytest.approx(1.0 / K, rel=1e-9)
    assert on[0, f_in] == pytest.approx(0.0, abs=1e-12)
    assert on[1, f_in] == pytest.approx(1.0, rel=1e-9)
    assert k0[0, f_in].real == pytest.approx(1.0 / (D * L), rel=1e-5)


def test_inv_dn_l1(proof):
    """||1/Dn||_1 is 1/(K L) when Dn's poles are real (Table I's loop) and matches the
    numerically integrated |impulse response| when they are complex."""
    K, D = 7.5, 2 * math.sqrt(7.5)
    m, mo = 0.0543, 0.0234  # tip apparent mass / observer inertia near the circle (y)
    assert np.all(np.abs(np.roots(claims.dn_poly(m, mo, K, D, L_TABLE_I)).imag) < 1e-9)
    assert claims.inv_dn_l1(m, mo, K, D, L_TABLE_I) == pytest.approx(1 / (K * L_TABLE_I))
    args = (0.5, 0.01, 50.0, 4.0, 5.0)  # m, mo, K, D, L: lightly damped, complex poles
    den = claims.dn_poly(*args)
    poles = np.roots(den)
    assert np.all(poles.real < 0) and np.any(np.abs(poles.imag) > 1.0)
    t = np.linspace(0.0, 60.0, 600001)
    _, h = signal.impulse(signal.lti([1.0], den), T=t)
    ref = float(np.trapezoid(np.abs(h), t))
    got = claims.inv_dn_l1(*args)
    assert got == pytest.approx(ref, rel=1e-3)
    assert got > 1.0 / np.polyval(den, 0.0)  # oscillation makes it larger than the DC gain
    proof.record(f"complex-pole case: {got:.6g} vs scipy {ref:.6g}; Table I: 1/(K L) = "
                 f"{1 / (K * L_TABLE_I):.6g}")


def test_tip_inertia_and_payload(proof):
    """A point payload m at the tip adds exactly m I to the tip's apparent mass
    J^-T M J^-1 (the model's payload term is m J^T J), and ik inverts fk."""
    q_probe = claims.ik((0.01, 0.04, 0.0))
    x = np.array(claims._functions()["fk"](q_probe, claims._pvec("cavusoglu2002"))).ravel()
    assert x.tolist() == pytest.approx([0.01, 0.04, 0.0], abs=1e-12)
    worst = 0.0
    for q in (q_probe, np.array([0.3, 0.5, 0.2]), np.array([-0.2, 0.1, 0.6])):
        p0 = claims._pvec("cavusoglu2002")
        p1 = claims._pvec("cavusoglu2002", 0.022)
        Ji = np.linalg.inv(claims._jac(q, p0))
        dMx = Ji.T @ (claims._mass(q, p1) - claims._mass(q, p0)) @ Ji
        worst = max(worst, float(np.max(np.abs(dMx - 0.022 * np.eye(3)))))
    assert worst < 1e-14
    Mx = claims.tip_inertia(q_probe)
    assert np.all(np.linalg.eigvalsh(Mx) > 0)
    proof.record(f"|dMx - m I| <= {worst:.2e} kg; Mx eigenvalues at the set-point "
                 f"{np.round(np.linalg.eigvalsh(Mx) * 1e3, 2).tolist()} g")


def test_first_order_lag():
    """L/(s + L) at omega: lag atan(omega/L)/omega, ratio L/|j omega + L|."""
    lag, ratio = claims.first_order_lag(L_TABLE_I, 2 * math.pi / 5)
    h = L_TABLE_I / (1j * 2 * math.pi / 5 + L_TABLE_I)
    assert ratio == pytest.approx(abs(h), rel=1e-14)
    assert lag == pytest.approx(-np.angle(h) / (2 * math.pi / 5), rel=1e-14)


def test_without_results_every_claim_is_not_evaluated(files, proof):
    """With no runs the table still lists every claim, each 'not evaluated' with the reason."""
    cl = claims.build_claims({"runs": {}, "comparisons": {}}, files)
    ids = [c.id for c in cl]
    assert len(ids) == len(set(ids)) >= 15
    assert all(c.verdict == "not evaluated" for c in cl)
    assert all("not been simulated" in c.explanation or "comparison" in c.explanation
               for c in cl)
    proof.record(f"{len(cl)} claims: {', '.join(ids)}")


def _c3_results(dev10: float, dev11: float) -> dict:
    def run(dev: float, steady_y: float) -> dict:
        return {
            "steady": {"window": [5.0, 6.0], "mean_error": [0.0, steady_y, 0.0],
                       "mean_error_norm": abs(steady_y)},
            "disturbance": {"window": [6.0, 8.0], "max_dev_from_pre": dev,
                            "max_dev_from_setpoint": dev - 0.0288, "t_max_dev_from_pre": 6.8,
                            "peak_position": [0.01, 0.011 + dev, 0.0]},
        }
    return {"runs": {"condition3": {"10": run(dev10, -0.028876), "11": run(dev11, -1.2e-4)}},
            "comparisons": {}}


def test_condition3_verdicts_follow_the_criteria(files, proof):
    """The 14 cm / 0.5 cm claims are judged by their stated criteria: a 13.9 cm deviation
    rounds to 14 cm (reproduced), 2.5 cm is not below 0.5 cm (not reproduced), 0.4 cm is."""
    by = {c.id: c for c in claims.build_claims(_c3_results(0.1385, 0.0253), files)}
    assert by["C3.1"].verdict == "reproduced"
    assert by["C3.2"].verdict == "reproduced"
    assert by["C3.3"].verdict == "not reproduced"
    assert "L >=" in by["C3.3"].predicted
    assert by["C3.4"].verdict == "reproduced"
    by2 = {c.id: c for c in claims.build_claims(_c3_results(0.20, 0.004), files)}
    assert by2["C3.2"].verdict == "not reproduced"
    assert by2["C3.3"].verdict == "reproduced"
    L_needed = by["C3.3"].data["L_needed"]
    assert 9.58 < L_needed < 1000
    proof.record(f"C3.3 needs L >= {L_needed:.4g} 1/s for < 0.5 cm; C3.2 K for 14 cm from "
                 f"the set-point: {by['C3.2'].data['K_for_14cm_from_setpoint']:.4g} N/m")


def test_setpoint_prediction_matches_the_static_closed_forms(files):
    """The Condition 3 scalar prediction settles to -m g/K without the NDOB and to 0 with it
    (eq. 11) before the pulse."""
    sf = {f.condition: f for f in files}["condition3"]
    sc = sf.run("10").scenario
    p10 = claims.setpoint_prediction(sc, False)
    p11 = claims.setpoint_prediction(sc, True)
    i = np.searchsorted(p10["t"], 5.999)
    sag = p10["weight"] / sc.controller.K
    assert p10["y"][i] - p10["y_d"][i] == pytest.approx(-sag, abs=2e-4)
    assert abs(p11["y"][i] - p11["y_d"][i]) < 2e-4


def test_reports_are_deterministic(files):
    """claims.md and claims.json are the same bytes for the same input, and the JSON parses."""
    res = _c3_results(0.1385, 0.0253)
    a = claims.build_claims(res, files)
    b = claims.build_claims(res, files)
    assert claims.render_markdown(a, res) == claims.render_markdown(b, res)
    assert claims.render_json(a) == claims.render_json(b)
    parsed = json.loads(claims.render_json(a))
    assert [c["id"] for c in parsed] == [c.id for c in a]
    md = claims.render_markdown(a, res)
    assert all(f"\n| {c.id} | " in md for c in a)
    assert "|x_01" not in md  # pipes inside cells are escaped


def _fake_log(sc: Scenario, y_amp: float) -> Log:
    n = round(sc.duration / sc.dt)
    t = np.arange(1, n + 1) * sc.dt
    z3 = np.zeros((n, 3))
    x_d = z3.copy()
    x_d[:, 1] = 0.04 * np.minimum(t / 2.0, 1.0)
    x = x_d.copy()
    x[:, 1] += y_amp * np.sin(t)
    arrays = {name: z3.copy() for name in ("q_true", "qd_true", "xd_true", "q_meas", "xd_d",
                                          "tau", "tau_imp", "tau_ndob", "tau_comp", "f_hat",
                                          "f_ext")}
    stats = Stats(engine="c", integrator="rk4", n_ticks=n, n_evals=0, n_steps=0,
                  n_rejected=0, wall_time=0.0)
    return Log(scenario=sc, stats=stats, t=t, x_true=x, x_d=x_d, payload=np.zeros(n),
               status=np.zeros(n, np.int32), flags=np.zeros(n, np.uint32),
               ndob_mode=np.ones(n, np.int32), fault=np.zeros(n, np.int32), **arrays)


def test_figures_are_byte_stable(tmp_path, proof):
    """A figure rendered twice from the same saved logs is byte-identical and carries no
    software/version metadata."""
    f = Force(kind=ForceKind.HALF_SINE, amplitude=(0.0, 2.0, 0.0), period=(2.0, 2.0, 2.0),
              t_on=1.0, t_off=2.0)
    for case, amp in (("10", 0.01), ("11", 0.001)):
        sc = Scenario(name=f"condition3/{case}", duration=3.0, force=f)
        _fake_log(sc, amp).save_npz(tmp_path / "condition3" / f"{case}.npz")
    (p1,) = figures.make_all(tmp_path, names=["fig7_condition3.png"])
    b1 = p1.read_bytes()
    (p2,) = figures.make_all(tmp_path, names=["fig7_condition3.png"])
    b2 = p2.read_bytes()
    assert b1 == b2 and b1[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"Software" not in b1 and b"matplotlib" not in b1.lower()
    assert figures.make_all(tmp_path, names=["fig2_condition1.png"]) == []  # no logs: skipped
    proof.record(f"{p1.name}: {len(b1)} bytes, identical twice")


def test_runtime_defaults_the_predictions_assume(proof):
    """sim.claims, sim.metrics and sim.config fill in the runtime's defaults where a scenario
    does not override them (observer Mhat and Y, velocity-filter cutoff, circle of eq. 12,
    torque-rate limit, the accepted dt interval); they are copies of ph15_config_default,
    so they must equal what the runtime's own ph15_config_default returns (through the
    binding), or the predictions and checks go stale."""
    from ph15rt import binding
    from sim import metrics

    cfg = binding.Controller.config_default()
    assert tuple(float(v) for v in cfg.ndob_Mhat) == claims._DEFAULT_MHAT
    assert tuple(float(v) for v in cfg.ndob_Y) == claims._DEFAULT_Y
    assert float(cfg.qd_filter_cutoff_hz) == claims._DEFAULT_QD_CUTOFF
    assert (float(cfg.circle_radius), float(cfg.circle_period)) == claims._DEFAULT_CIRCLE
    no_override = Scenario(name="defaults", duration=1.0)
    assert np.array_equal(metrics.dtau_limits(no_override), np.array(cfg.dtau_max, dtype=float))
    assert config.RUNTIME_DT_BOUNDS == (float(cfg.dt_min), float(cfg.dt_max))
    proof.record(f"Mhat {claims._DEFAULT_MHAT}, Y {claims._DEFAULT_Y}, cutoff "
                 f"{claims._DEFAULT_QD_CUTOFF} Hz, circle {claims._DEFAULT_CIRCLE}, dtau_max "
                 f"{metrics.dtau_limits(no_override)} N m/s = ph15_config_default")
