"""sim.metrics on synthetic logs whose figures are known in closed form (no engine needed)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim import metrics as mt
from sim.config import MetricWindows
from sim.scenario import ControllerSpec, Force, ForceKind, Scenario

G = 9.81  # cavusoglu2002 gravity (params file [sets.cavusoglu2002] gravity_m_s2)
DT = 1e-3


@dataclass
class FakeLog:
    """The arrays of sim.log.Log that sim.metrics reads."""

    scenario: Scenario
    t: np.ndarray
    x_true: np.ndarray
    x_d: np.ndarray
    f_hat: np.ndarray = field(default=None)  # type: ignore[assignment]
    f_ext: np.ndarray = field(default=None)  # type: ignore[assignment]
    payload: np.ndarray = field(default=None)  # type: ignore[assignment]
    tau: np.ndarray = field(default=None)  # type: ignore[assignment]
    tau_comp: np.ndarray = field(default=None)  # type: ignore[assignment]
    flags: np.ndarray = field(default=None)  # type: ignore[assignment]
    status: np.ndarray = field(default=None)  # type: ignore[assignment]
    ndob_mode: np.ndarray = field(default=None)  # type: ignore[assignment]
    fault: np.ndarray = field(default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        n = len(self.t)
        for name, shape, dtype in (("f_hat", (n, 3), float), ("f_ext", (n, 3), float),
                                   ("payload", (n,), float), ("tau", (n, 3), float),
                                   ("tau_comp", (n, 3), float),
                                   ("flags", (n,), np.uint32), ("status", (n,), np.int32),
                                   ("ndob_mode", (n,), np.int32), ("fault", (n,), np.int32)):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros(shape, dtype=dtype))


def _log(duration: float = 4.0, **kw) -> FakeLog:
    sc = kw.pop("scenario", None) or Scenario(name="fake/run", duration=duration)
    t = np.arange(1, round(duration / DT) + 1) * DT
    x_d = kw.pop("x_d", np.zeros((len(t), 3)))
    x_true = kw.pop("x_true", x_d.copy())
    return FakeLog(scenario=sc, t=t, x_true=x_true, x_d=x_d, **kw)


def _windows(**kw) -> MetricWindows:
    base = {"transient_end": 1.0, "steady_window": (3.0, 4.0)}
    base.update(kw)
    return MetricWindows(**base)


def first_order(u: np.ndarray, L: float, dt: float = DT) -> np.ndarray:
    """Exact ZOH first-order lag L/(s + L) of a sampled input (the NDOB's discretisation)."""
    a = math.exp(-L * dt)
    y = np.zeros_like(u)
    for k in range(1, len(u)):
        y[k] = a * y[k - 1] + (1 - a) * u[k - 1]
    return y


def test_tracking_and_steady_error(proof):
    """RMS/max tracking error and the steady-state mean error equal their closed forms for an
    offset plus a decaying transient."""
    log = _log()
    t = log.t
    off = np.array([0.0, -0.02, 0.001])
    err = off + np.outer(np.exp(-5.0 * t), [0.03, 0.0, 0.0])
    log.x_true = log.x_d + err
    m = mt.case_metrics(log, _windows())
    mask = t >= 1.0
    e = np.linalg.norm(err[mask], axis=1)
    at = m["tracking"]["after_transient"]
    assert at["rms"] == pytest.approx(np.sqrt(np.mean(e**2)), rel=1e-12)
    assert at["max"] == pytest.approx(np.linalg.norm(err[np.argmax(mask)]), rel=1e-12)
    st_ = m["steady"]
    sm = (t >= 3.0) & (t <= 4.0)
    assert st_["mean_error"] == pytest.approx(list(np.mean(err[sm], axis=0)), rel=1e-12)
    assert st_["mean_error"][1] == pytest.approx(-0.02, abs=1e-12)
    proof.record(f"rms {at['rms']:.6g} m, steady y {st_['mean_error'][1]:.6g} m")


def test_disturbance_deviation(proof):
    """The deviation during a disturbance window is measured from the pre-disturbance
    position and from the set-point, with the signed peak along the axis that moves."""
    log = _log(duration=5.0)
    t = log.t
    sag = -0.0288
    bump = np.where((t >= 2.0) & (t < 3.0), 0.12 * np.sin(np.pi * (t - 2.0)), 0.0)
    log.x_d[:, 1] = 0.04
    log.x_true[:, 1] = 0.04 + sag + bump
    m = mt.case_metrics(log, _windows(steady_window=(1.0, 2.0), disturbance_window=(2.0, 3.5)))
    d = m["disturbance"]
    assert d["axis"] == "y"
    assert d["max_dev_from_pre"] == pytest.approx(0.12, rel=1e-6)
    assert d["peak_dev_axis"] == pytest.approx(0.12, rel=1e-6)
    assert d["t_peak_dev_axis"] == pytest.approx(2.5, abs=DT)
    assert d["max_dev_from_setpoint"] == pytest.approx(0.12 + sag, rel=1e-6)
    assert d["pre_error_from_setpoint"] == pytest.approx(-sag, rel=1e-12)
    proof.record(f"peak {d['max_dev_from_pre']:.6g} m, from set-point "
                 f"{d['max_dev_from_setpoint']:.6g} m")


def test_true_force_includes_the_payload_weight():
    """f_true = f_ext + (0, -m g, 0) with the logged tip mass."""
    log = _log()
    log.payload[:] = 0.022
    log.f_ext[:, 0] = 0.5
    f = mt.true_tip_force(log)
    assert f[0].tolist() == pytest.approx([0.5, -0.022 * G, 0.0], rel=1e-15)


def test_true_force_excludes_the_payload_the_model_knows():
    """With controller.model_payload = 0.015 kg of a 0.022 kg payload, the observer can only
    see the 7 g the model does not know: f_true_y = -(0.022 - 0.015) g (before, the whole
    weight was counted and a correct estimate scored an error of the known part)."""
    sc = Scenario(name="fake/known", duration=1.0,
                  controller=ControllerSpec(model_payload=0.015))
    log = _log(scenario=sc)
    log.payload[:] = 0.022
    f = mt.true_tip_force(log)
    assert f[0].tolist() == pytest.approx([0.0, -(0.022 - 0.015) * G, 0.0], rel=1e-12)


def test_force_lag_and_ratio_of_a_first_order_observer(proof):
    """For f_hat = L/(s + L) f_true (sinusoid) the measured lag and amplitude ratio are the
    first-order values atan(w/L)/w and L/sqrt(L^2 + w^2)."""
    L, w = 9.58, 2 * math.pi / 5.0
    sc = Scenario(name="fake/sine", duration=10.0,
                  force=Force(kind=ForceKind.SINUSOID, amplitude=(0.0, 0.2, 0.0),
                              period=(1.0, 5.0, 1.0)))
    log = _log(duration=10.0, scenario=sc)
    log.f_ext[:, 1] = 0.2 * np.sin(w * log.t)
    log.f_hat = np.zeros_like(log.f_ext)
    log.f_hat[:, 1] = first_order(log.f_ext[:, 1], L)
    m = mt.case_metrics(log, _windows(force_window=(2.0, 10.0), steady_window=(9.0, 10.0)))
    f = m["force"]
    lag_p = math.atan(w / L) / w + DT / 2  # ZOH of the previous sample: half a tick more
    assert f["lag_xyz"][0] is None and f["lag_xyz"][2] is None
    assert f["lag_xyz"][1] == pytest.approx(lag_p, abs=2e-4)
    assert f["amplitude_ratio_xyz"][1] == pytest.approx(L / math.hypot(L, w), abs=2e-3)
    proof.record(f"lag {f['lag_xyz'][1] * 1e3:.4g} ms (first order {lag_p * 1e3:.4g} ms), "
                 f"ratio {f['amplitude_ratio_xyz'][1]:.4f}")


def test_payload_step_rise_times(proof):
    """For a 23 g step estimated by a first-order observer, t63 = 1/L and t95 = ln 20 / L
    (to the tick, plus the one-tick ZOH delay)."""
    L = 9.58
    sc = Scenario(name="fake/step", duration=4.0, payload=((0.0, 0.022), (2.0, 0.045)))
    log = _log(scenario=sc)
    log.payload[:] = np.where(log.t >= 2.0, 0.045, 0.022)
    f_true_y = -log.payload * G
    log.f_hat[:, 1] = f_true_y[0] + first_order(f_true_y - f_true_y[0], L)  # converged start
    m = mt.case_metrics(log, _windows())
    (st_,) = m["payload_steps"]
    assert st_["delta_force_y"] == pytest.approx(-0.023 * G, rel=1e-12)
    assert st_["t63"] == pytest.approx(1 / L, abs=2.5 * DT)
    assert st_["t95"] == pytest.approx(math.log(20) / L, abs=2.5 * DT)
    assert abs(st_["final_error_y"]) < 1e-3 * 0.023 * G
    proof.record(f"t63 {st_['t63'] * 1e3:.4g} ms (1/L {1e3 / L:.4g}), t95 "
                 f"{st_['t95'] * 1e3:.4g} ms")


def test_torque_saturation_and_switches(proof):
    """Peak torque per joint, time with the SATURATED flag (flags & 1) and the largest
    per-tick torque change after each logged mode switch."""
    sc = Scenario(name="fake/tau", duration=2.0,
                  controller=ControllerSpec(overrides=(("tau_max", (1.0, 1.0, 1.0)),)))
    log = _log(duration=2.0, scenario=sc)
    log.tau[:, 1] = np.linspace(0.0, 1.2, len(log.t))
    log.flags[log.tau[:, 1] > 1.0] |= 1
    log.flags[:10] |= 2
    log.ndob_mode[log.t >= 1.0] = 2
    m = mt.case_metrics(log, _windows(steady_window=(1.0, 2.0)))
    tq = m["torque"]
    assert tq["peak_abs"] == pytest.approx([0.0, 1.2, 0.0])
    assert tq["peak_ratio"][1] == pytest.approx(1.2)
    assert tq["time_saturated"] == pytest.approx(np.count_nonzero(log.tau[:, 1] > 1.0) * DT)
    assert tq["time_rate_limited"] == pytest.approx(10 * DT)
    (sw,) = m["modes"]["switches"]
    assert (sw["t"], sw["from"], sw["to"]) == (pytest.approx(1.0), 0, 2)
    assert sw["max_dtau_per_tick"][1] == pytest.approx(1.2 / (len(log.t) - 1), rel=1e-9)
    proof.record(f"saturated {tq['time_saturated']:.4g} s")


def test_hand_metrics():
    """The hand anchor follows its linear path; drift after release is measured from the
    release position."""
    f = Force(kind=ForceKind.HAND, t_on=1.0, t_move_end=2.0, t_off=3.0,
              hand_from=(0.0, 0.0, 0.0), hand_to=(0.03, 0.04, 0.0), hand_k=100.0)
    sc = Scenario(name="fake/hand", duration=4.0, force=f)
    log = _log(scenario=sc)
    a = mt.hand_anchor(sc, log.t)
    assert np.isnan(a[log.t < 1.0]).all() and np.isnan(a[log.t >= 3.0]).all()
    assert a[np.argmin(np.abs(log.t - 1.5))].tolist() == pytest.approx([0.015, 0.02, 0.0])
    log.x_true = np.nan_to_num(a, nan=0.0)
    log.x_true[log.t >= 3.0] = [0.03, 0.04, 0.0]
    log.x_true[log.t >= 3.5] = [0.03, 0.041, 0.0]
    log.f_ext[(log.t >= 1.0) & (log.t < 3.0), 0] = 0.2
    m = mt.case_metrics(log, _windows(release_time=3.0))
    h = m["hand"]
    assert h["anchor_travel"] == pytest.approx(0.05)
    assert h["peak_hand_force"] == pytest.approx(0.2)
    assert h["gap_end_of_hold"] == pytest.approx(0.0, abs=1e-12)
    assert h["drift_after_release_max"] == pytest.approx(0.001, rel=1e-9)


def test_windows_are_clipped_to_the_logged_time():
    """A --quick run: windows beyond the data give None, partial windows are clipped."""
    log = _log(duration=0.5)
    m = mt.case_metrics(log, _windows(disturbance_window=(2.0, 3.0), force_window=(0.2, 3.0)))
    assert m["steady"] is None and m["disturbance"] is None
    assert m["tracking"]["after_transient"] is None
    assert m["force"]["window"] == pytest.approx([0.2, 0.5])


@settings(max_examples=40, deadline=None)
@given(period=st.floats(0.5, 6.0), frac=st.floats(-0.2, 0.2), gain=st.floats(0.1, 3.0),
       start=st.floats(0.0, 3.0), span=st.floats(4.0, 9.0))
def test_xcorr_recovers_a_pure_delay_and_gain(period, frac, gain, start, span):
    """The normalised cross-correlation finds the delay (to 1e-4 s) and the gain (to 1e-3) of
    a delayed, scaled sinusoid whatever the window (no bias from the shrinking overlap or a
    non-integer number of periods); lags searched within 0.4 periods."""
    w = 2 * math.pi / period
    delay = frac * period
    t = np.arange(start, start + span, DT)
    lag, g = mt.xcorr(np.sin(w * t), gain * np.sin(w * (t - delay)) + 0.3, DT,
                      max_lag=0.4 * period)
    assert lag == pytest.approx(delay, abs=1e-4)
    assert g == pytest.approx(gain, rel=1e-3)


def test_compare_runs():
    """compare_runs gives the max and RMS of |x_a - x_b| over the window."""
    a, b = _log(), _log()
    b.x_true = a.x_true.copy()
    b.x_true[:, 2] = 1e-4 * np.sin(a.t)
    c = mt.compare_runs(a, b, (3.0, 4.0))
    m = (a.t >= 3.0) & (a.t <= 4.0)
    assert c["max_diff"] == pytest.approx(np.max(np.abs(b.x_true[m, 2])), rel=1e-12)
    assert c["rms_diff"] == pytest.approx(np.sqrt(np.mean(b.x_true[m, 2] ** 2)), rel=1e-12)
