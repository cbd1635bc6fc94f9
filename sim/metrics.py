"""Per-run figures of merit of a closed-loop log (sim.log.Log or anything with its arrays).

All windows are stated in the scenario file's ``[metrics]`` table (sim.config.MetricWindows)
and written next to every number in ``metrics.json``. A window is clipped to the logged time
(``--quick`` runs); a statistic whose window holds no sample is ``None``.

Definitions (x = ``x_true``, the plant's tip; x_d = ``x_d``, the reference the controller used;
SI units):

* tracking error e(t) = |x - x_d| (Euclidean); RMS and max over the whole run and over
  ``[transient_end, T]``; per-axis RMS/max of x - x_d as well.
* steady-state error: the mean of x - x_d over ``steady_window`` (a vector, signed), its
  norm, and the RMS of |x - x_d| there.
* disturbance deviation over ``disturbance_window`` = [a, b]: x_pre = mean x over
  [a - 0.1 s, a); max |x - x_pre| (and the signed peak of the axis that moves most), and
  max |x - x_d| (from the set-point), with the time of each peak.
* force estimate: the true external tip force is f_true = f_ext (the applied force of the
  scenario, logged by the engine) + the payload weight (0, -m(t) g, 0) (m(t) = the logged tip
  mass, g = the plant parameter set's gravity). The payload's inertial force -m xdd is left
  out (22 g x 0.032 m/s^2 on the circle = 0.7 mN). Over ``force_window``: RMS/max of
  |f_hat - f_true|, per-axis mean error, and per axis whose true force varies (std > 1 mN)
  the lag of f_hat behind f_true by cross-correlation (argmax of the normalised correlation
  over lags in [-1, 1] s, refined by a parabola through the peak; :func:`xcorr`) and the
  amplitude ratio (regression gain of f_hat on the delayed f_true).
* payload steps (events after t = 0): the change of the true force dF = -dm g along y and
  the times f_hat_y needs to cover 63 % and 95 % of it (a first-order observer: 1/L and 3/L).
* peak |tau| per joint and its ratio to the limit tau_max; time with the SATURATED flag
  (flags & 1) and with RATE_LIMITED (flags & 2).
* NDOB mode switches (logged ndob_mode changes): the largest per-tick torque change within
  0.2 s after each switch, beside the rate limit dtau_max dt (bumpless = no step).
* hand (force kind HAND): the anchor's path (from the scenario), the peak |f_ext| (what the
  hand must push), the tip-to-anchor distance at the end of the hold, and the drift after
  release = max |x(t) - x(t_release)| for t >= t_release.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from functools import cache
from typing import Any, Protocol

import numpy as np

from sim.scenario import ForceKind, Scenario

__all__ = [
    "FORCE_VARIATION_MIN",
    "PRE_WINDOW",
    "LogLike",
    "case_metrics",
    "compare_runs",
    "hand_anchor",
    "payload_steps",
    "true_tip_force",
    "window_mask",
    "xcorr",
    "xcorr_lag",
]

_log = logging.getLogger(__name__)

#: [s] length of the window before a disturbance whose mean position is "pre-disturbance".
PRE_WINDOW = 0.1
#: [N] a true-force axis with a smaller standard deviation has no lag (nothing to correlate).
FORCE_VARIATION_MIN = 1e-3
#: [s] lags searched by the cross-correlation.
MAX_LAG = 1.0
#: [s] after a mode switch, the span searched for a torque step.
SWITCH_SPAN = 0.2

SATURATED = 0x0001
RATE_LIMITED = 0x0002


class LogLike(Protocol):
    scenario: Scenario
    t: np.ndarray
    x_true: np.ndarray
    x_d: np.ndarray
    f_hat: np.ndarray
    f_ext: np.ndarray
    payload: np.ndarray
    tau: np.ndarray
    tau_comp: np.ndarray
    flags: np.ndarray
    status: np.ndarray
    ndob_mode: np.ndarray
    fault: np.ndarray


# --------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------


@cache
def _robot() -> Any:
    from derive import params

    return params.load_robot(params.DEFAULT_ROBOT_FILE)


def gravity_of(parameter_set: str) -> float:
    """[m/s^2] gravity of a parameter set of the robot file."""
    return float(_robot().sets[parameter_set].gravity)


def tau_limits(scenario: Scenario) -> np.ndarray:
    """tau_max [N m] of the run: the override, else the runtime default (= device peak)."""
    for name, value in scenario.controller.overrides:
        if name == "tau_max":
            return np.asarray(value, dtype=float)
    return np.asarray(_robot().device.torque_peak, dtype=float)


def dtau_limits(scenario: Scenario) -> np.ndarray:
    """dtau_max [N m/s]: the override, else the runtime default 20 N m/s (ph15_config.c)."""
    for name, value in scenario.controller.overrides:
        if name == "dtau_max":
            return np.asarray(value, dtype=float)
    return np.full(3, 20.0)


def _f(x: Any) -> Any:
    """numpy -> JSON-able (floats, lists); NaN -> None."""
    if x is None:
        return None
    if isinstance(x, np.ndarray):
        return [_f(v) for v in x.tolist()]
    if isinstance(x, list | tuple):
        return [_f(v) for v in x]
    if isinstance(x, bool | np.bool_):
        return bool(x)
    if isinstance(x, int | np.integer):
        return int(x)
    v = float(x)
    return None if math.isnan(v) else v


def window_mask(
    t: np.ndarray, window: Sequence[float] | None
) -> tuple[np.ndarray, list[float]] | None:
    """Boolean mask of a ``[a, b]`` window clipped to the logged time; None if empty."""
    if window is None or len(t) == 0:
        return None
    a, b = float(window[0]), float(window[1])
    a_c, b_c = max(a, float(t[0])), min(b, float(t[-1]))
    m = (t >= a_c - 1e-12) & (t <= b_c + 1e-12)
    if b_c < a_c or not m.any():
        return None
    return m, [a_c, b_c]


def _stats(e: np.ndarray) -> dict[str, float]:
    """RMS and max of a norm series."""
    return {"rms": float(np.sqrt(np.mean(e**2))), "max": float(np.max(e))}


def true_tip_force(log: LogLike) -> np.ndarray:
    """f_true = f_ext + (0, -(m(t) - m_model) g, 0) [N]: the applied force plus the part of
    the payload weight the controller's model does not know (controller.model_payload),
    which is what the observer estimates; the model's own inertial error is not in it."""
    g = gravity_of(log.scenario.plant.parameter_set)
    f = np.array(log.f_ext, dtype=float, copy=True)
    known = float(log.scenario.controller.model_payload)
    f[:, 1] -= (np.asarray(log.payload, dtype=float) - known) * g
    return f


def xcorr(ref: np.ndarray, sig: np.ndarray, dt: float,
          max_lag: float = MAX_LAG) -> tuple[float, float]:
    """(delay [s] of ``sig`` behind ``ref``, gain of ``sig`` on the delayed ``ref``).

    For every lag k (|k| dt <= max_lag) the Pearson correlation of the overlapping parts,
    ref[i] with sig[i + k], is computed (sums by FFT and cumulative sums); its maximum is
    refined by the vertex of the parabola through the peak and its two neighbours. Using
    the normalised correlation of the overlap (not the raw sum, whose shrinking overlap
    biases the peak toward k = 0 by about 1/(T_window omega^2) for a sinusoid) makes a pure
    delay come out exactly, whatever the window. The gain is the regression slope
    cov(ref, sig)/var(ref) over the overlap at the best integer lag (the amplitude ratio of a
    delayed, scaled copy, exact for any window). Lags are unique only within half the
    signal's period: keep ``max_lag`` below it. (NaN, NaN) if ``ref`` does not vary.
    """
    r = np.asarray(ref, float)
    s = np.asarray(sig, float)
    n = len(r)
    if n < 8 or not np.ptp(r) > 0.0:
        return float("nan"), float("nan")
    r = r - np.mean(r)
    s = s - np.mean(s)
    K = int(min(round(max_lag / dt), n // 2))
    size = 1 << int(np.ceil(np.log2(2 * n)))
    cf = np.fft.irfft(np.conj(np.fft.rfft(r, size)) * np.fft.rfft(s, size), size)
    lags = np.arange(-K, K + 1)
    sxy = np.concatenate([cf[size - K:], cf[: K + 1]])  # sum_i r[i] s[i + k]
    cr, cr2 = np.concatenate([[0.0], np.cumsum(r)]), np.concatenate([[0.0], np.cumsum(r * r)])
    cs, cs2 = np.concatenate([[0.0], np.cumsum(s)]), np.concatenate([[0.0], np.cumsum(s * s)])
    # overlap: r[a:b] with s[a + k:b + k]
    a = np.maximum(0, -lags)
    b = np.minimum(n, n - lags)
    m = (b - a).astype(float)
    sr, sr2 = cr[b] - cr[a], cr2[b] - cr2[a]
    ss, ss2 = cs[b + lags] - cs[a + lags], cs2[b + lags] - cs2[a + lags]
    cov = sxy - sr * ss / m
    var_r = np.maximum(sr2 - sr * sr / m, 0.0)
    var = var_r * np.maximum(ss2 - ss * ss / m, 0.0)
    c = np.where(var > 0.0, cov / np.sqrt(np.where(var > 0.0, var, 1.0)), -np.inf)
    i = int(np.argmax(c))
    gain = float(cov[i] / var_r[i]) if var_r[i] > 0.0 else float("nan")
    shift = 0.0
    if 0 < i < len(c) - 1:
        y0, y1, y2 = c[i - 1], c[i], c[i + 1]
        den = y0 - 2.0 * y1 + y2
        if den < 0.0:
            shift = 0.5 * (y0 - y2) / den
    return (i - K + shift) * dt, gain


def xcorr_lag(ref: np.ndarray, sig: np.ndarray, dt: float, max_lag: float = MAX_LAG) -> float:
    """Delay [s] of ``sig`` behind ``ref`` (positive: sig lags): :func:`xcorr`'s first value."""
    return xcorr(ref, sig, dt, max_lag)[0]


def payload_steps(scenario: Scenario) -> list[tuple[float, float]]:
    """(t, dm) of the payload changes after t = 0 (dm = new - previous mass)."""
    out: list[tuple[float, float]] = []
    prev = 0.0
    for t, m in scenario.payload:
        if t > 0.0 and m != prev:
            out.append((t, m - prev))
        prev = m
    return out


def hand_anchor(scenario: Scenario, t: np.ndarray) -> np.ndarray:
    """The HAND force's anchor position [m] at times t (NaN outside [t_on, t_off))."""
    f = scenario.force
    a = np.full((len(t), 3), np.nan)
    if f.kind is not ForceKind.HAND:
        return a
    p0, p1 = np.asarray(f.hand_from), np.asarray(f.hand_to)
    span = f.t_move_end - f.t_on
    frac = np.clip((t - f.t_on) / span, 0.0, 1.0) if span > 0 else (t >= f.t_on).astype(float)
    on = (t >= f.t_on) & (t < f.t_off)
    a[on] = p0 + frac[on, None] * (p1 - p0)
    return a


# --------------------------------------------------------------------------------------
# The metrics of one run
# --------------------------------------------------------------------------------------


def _tracking(t: np.ndarray, err: np.ndarray, transient_end: float) -> dict[str, Any]:
    e = np.linalg.norm(err, axis=1)
    out: dict[str, Any] = {"all": _stats(e) if len(e) else None}
    w = window_mask(t, (transient_end, float(t[-1]) if len(t) else transient_end))
    if w is None:
        out["after_transient"] = None
    else:
        m, win = w
        out["after_transient"] = {
            "window": win,
            **_stats(e[m]),
            "rms_xyz": _f(np.sqrt(np.mean(err[m] ** 2, axis=0))),
            "max_xyz": _f(np.max(np.abs(err[m]), axis=0)),
        }
    return out


def _steady(t: np.ndarray, err: np.ndarray, window: Sequence[float]) -> dict[str, Any] | None:
    w = window_mask(t, window)
    if w is None:
        return None
    m, win = w
    mean = np.mean(err[m], axis=0)
    e = np.linalg.norm(err[m], axis=1)
    return {
        "window": win,
        "mean_error": _f(mean),  # mean of x - x_d (signed)
        "mean_error_norm": float(np.linalg.norm(mean)),
        "rms": float(np.sqrt(np.mean(e**2))),
        "max": float(np.max(e)),
        "drift": _f(err[m][-1] - err[m][0]),  # how much it still moves within the window
    }


def _disturbance(t: np.ndarray, x: np.ndarray, x_d: np.ndarray,
                 window: Sequence[float] | None) -> dict[str, Any] | None:
    w = window_mask(t, window)
    if w is None or window is None:
        return None
    m, win = w
    a = float(window[0])
    pre = (t >= a - PRE_WINDOW) & (t < a)
    if not pre.any():
        return None
    x_pre = np.mean(x[pre], axis=0)
    dev = x[m] - x_pre
    dn = np.linalg.norm(dev, axis=1)
    i = int(np.argmax(dn))
    axis = int(np.argmax(np.max(np.abs(dev), axis=0)))
    j = int(np.argmax(np.abs(dev[:, axis])))
    from_sp = np.linalg.norm(x[m] - x_d[m], axis=1)
    k = int(np.argmax(from_sp))
    tm = t[m]
    return {
        "window": win,
        "x_pre": _f(x_pre),
        "max_dev_from_pre": float(dn[i]),
        "t_max_dev_from_pre": float(tm[i]),
        "axis": "xyz"[axis],
        "peak_dev_axis": float(dev[j, axis]),  # signed, along the axis that moves most
        "t_peak_dev_axis": float(tm[j]),
        "peak_position": _f(x[m][j]),
        "max_dev_from_setpoint": float(from_sp[k]),
        "t_max_dev_from_setpoint": float(tm[k]),
        "pre_error_from_setpoint": float(np.linalg.norm(np.mean(x[pre] - x_d[pre], axis=0))),
    }


def _force(t: np.ndarray, f_hat: np.ndarray, f_true: np.ndarray, dt: float,
           window: Sequence[float] | None) -> dict[str, Any] | None:
    w = window_mask(t, window)
    if w is None:
        return None
    m, win = w
    err = f_hat[m] - f_true[m]
    en = np.linalg.norm(err, axis=1)
    lags: list[float | None] = []
    ratios: list[float | None] = []
    for ax in range(3):
        ref = f_true[m, ax]
        if np.std(ref) < FORCE_VARIATION_MIN:
            lags.append(None)
            ratios.append(None)
            continue
        lag, gain = xcorr(ref, f_hat[m, ax], dt)
        lags.append(lag)
        ratios.append(gain)
    return {
        "window": win,
        "rms_error": float(np.sqrt(np.mean(en**2))),
        "max_error": float(np.max(en)),
        "mean_error_xyz": _f(np.mean(err, axis=0)),
        "rms_error_xyz": _f(np.sqrt(np.mean(err**2, axis=0))),
        "true_mean_xyz": _f(np.mean(f_true[m], axis=0)),
        "true_std_xyz": _f(np.std(f_true[m], axis=0)),
        "lag_xyz": _f(lags),
        "amplitude_ratio_xyz": _f(ratios),
    }


def _steps(log: LogLike, t: np.ndarray, f_hat: np.ndarray, f_true: np.ndarray) -> list[dict]:
    g = gravity_of(log.scenario.plant.parameter_set)
    out: list[dict[str, Any]] = []
    for te, dm in payload_steps(log.scenario):
        pre = (t >= te - 0.2) & (t < te)
        post = t >= te
        if not pre.any() or not post.any():
            continue
        df = -dm * g
        base = float(np.mean(f_hat[pre, 1]))
        frac = (f_hat[post, 1] - base) / df
        tp = t[post]

        def first(level: float, frac: np.ndarray = frac, tp: np.ndarray = tp,
                  te: float = te) -> float | None:
            idx = np.nonzero(frac >= level)[0]
            return float(tp[idx[0]] - te) if len(idx) else None

        tail = t >= max(te, float(t[-1]) - 0.5)
        out.append({
            "t": te,
            "delta_mass": dm,
            "delta_force_y": df,
            "t63": first(1.0 - math.exp(-1.0)),
            "t95": first(0.95),
            "final_error_y": float(np.mean(f_hat[tail, 1] - f_true[tail, 1])),
        })
    return out


def _switches(log: LogLike, t: np.ndarray, tau: np.ndarray) -> dict[str, Any]:
    mode = np.asarray(log.ndob_mode)
    idx = np.nonzero(np.diff(mode) != 0)[0] + 1
    dtau = np.abs(np.diff(tau, axis=0))
    limit = dtau_limits(log.scenario) * log.scenario.dt
    comp = np.asarray(log.tau_comp)
    dcomp = np.abs(np.diff(comp, axis=0))
    events = []
    for i in idx:
        span = (t[1:] >= t[i]) & (t[1:] <= t[i] + SWITCH_SPAN)
        peak = np.max(dtau[span], axis=0) if span.any() else np.zeros(3)
        # the compensation's own change at the switch: its largest excursion from the value
        # before the switch within the span, and its largest single-tick change (a blend
        # spreads the excursion over blend_time / dt ticks; no blend is one tick)
        within = (t >= t[i]) & (t <= t[i] + SWITCH_SPAN)
        excursion = np.max(np.abs(comp[within] - comp[i - 1]), axis=0) if within.any() \
            else np.zeros(3)
        step = np.max(dcomp[span], axis=0) if span.any() else np.zeros(3)
        events.append({"t": float(t[i]), "from": int(mode[i - 1]), "to": int(mode[i]),
                       "max_dtau_per_tick": _f(peak), "comp_excursion": _f(excursion),
                       "max_dcomp_per_tick": _f(step)})
    return {
        "switches": events,
        "rate_limit_per_tick": _f(limit),
        "max_dtau_per_tick_run": _f(np.max(dtau, axis=0)) if len(dtau) else None,
    }


_HAND_KEYS = (
    "peak_hand_force", "mean_hand_force", "peak_hand_force_moving", "gap_end_of_hold",
    "max_gap", "displacement_by_hand", "anchor_travel", "release_time", "x_release",
    "drift_after_release_max", "drift_after_release_final",
)


def _hand(
    log: LogLike, t: np.ndarray, x: np.ndarray, release: float | None
) -> dict[str, Any] | None:
    f = log.scenario.force
    if f.kind is not ForceKind.HAND:
        return None
    anchor = hand_anchor(log.scenario, t)
    on = ~np.isnan(anchor[:, 0])
    out: dict[str, Any] = {"t_on": f.t_on, "t_move_end": f.t_move_end, "t_off": f.t_off}
    out.update(dict.fromkeys(_HAND_KEYS))
    if on.any():
        fe = np.linalg.norm(np.asarray(log.f_ext)[on], axis=1)
        gap = np.linalg.norm(x[on] - anchor[on], axis=1)
        moving = on & (t <= f.t_move_end)
        out.update({
            "peak_hand_force": float(np.max(fe)),
            "mean_hand_force": float(np.mean(fe)),
            "peak_hand_force_moving": float(np.max(np.linalg.norm(
                np.asarray(log.f_ext)[moving], axis=1))) if moving.any() else None,
            "gap_end_of_hold": float(gap[-1]),
            "max_gap": float(np.max(gap)),
            "displacement_by_hand": float(np.linalg.norm(x[on][-1] - x[on][0])),
            "anchor_travel": float(np.linalg.norm(np.asarray(f.hand_to) - np.asarray(f.hand_from))),
        })
    if release is not None and t[-1] >= release:
        after = t >= release
        x_rel = x[after][0]
        drift = np.linalg.norm(x[after] - x_rel, axis=1)
        out.update({
            "release_time": release,
            "x_release": _f(x_rel),
            "drift_after_release_max": float(np.max(drift)),
            "drift_after_release_final": float(drift[-1]),
        })
    return out


def case_metrics(log: LogLike, windows: Any, *, run_id: str = "", condition: str = "",
                 case: str = "", variant: str = "") -> dict[str, Any]:
    """All figures of one run as a JSON-able dict (``windows``: sim.config.MetricWindows)."""
    t = np.asarray(log.t, dtype=float)
    x = np.asarray(log.x_true, dtype=float)
    x_d = np.asarray(log.x_d, dtype=float)
    tau = np.asarray(log.tau, dtype=float)
    f_hat = np.asarray(log.f_hat, dtype=float)
    dt = float(log.scenario.dt)
    err = x - x_d
    f_true = true_tip_force(log)
    flags = np.asarray(log.flags).astype(np.int64)
    status = np.asarray(log.status)
    fault = np.asarray(log.fault)
    lim = tau_limits(log.scenario)
    peak = np.max(np.abs(tau), axis=0) if len(tau) else np.zeros(3)
    faults = fault[fault != 0]
    out: dict[str, Any] = {
        "run_id": run_id,
        "condition": condition,
        "case": case,
        "variant": variant,
        "scenario": log.scenario.name,
        "t_end": float(t[-1]) if len(t) else 0.0,
        "n_ticks": len(t),
        "windows": {
            "transient_end": windows.transient_end,
            "steady_window": _f(windows.steady_window),
            "disturbance_window": _f(windows.disturbance_window),
            "force_window": _f(windows.force_window),
            "release_time": windows.release_time,
        },
        "tracking": _tracking(t, err, windows.transient_end),
        "steady": _steady(t, err, windows.steady_window),
        "disturbance": _disturbance(t, x, x_d, windows.disturbance_window),
        "force": _force(t, f_hat, f_true, dt, windows.force_window),
        "payload_steps": _steps(log, t, f_hat, f_true),
        "torque": {
            "peak_abs": _f(peak),
            "limit": _f(lim),
            "peak_ratio": _f(peak / lim),
            "time_saturated": float(np.count_nonzero(flags & SATURATED) * dt),
            "time_rate_limited": float(np.count_nonzero(flags & RATE_LIMITED) * dt),
        },
        "status": {
            "ticks_ok": int(np.count_nonzero(status == 0)),
            "ticks_rejected": int(np.count_nonzero(status == 1)),
            "ticks_faulted": int(np.count_nonzero(status == 2)),
            "first_fault": int(faults[0]) if len(faults) else 0,
        },
        "modes": _switches(log, t, tau),
        "hand": _hand(log, t, x, windows.release_time),
    }
    if out["status"]["ticks_faulted"]:
        _log.warning("%s: the controller faulted (cause %d)", log.scenario.name,
                     out["status"]["first_fault"])
    return out


def compare_runs(a: LogLike, b: LogLike, window: Sequence[float]) -> dict[str, Any] | None:
    """How far apart two runs' tips are over a window: max and RMS of |x_a - x_b| [m]."""
    n = min(len(a.t), len(b.t))
    t = np.asarray(a.t[:n], dtype=float)
    if not np.allclose(t, np.asarray(b.t[:n], dtype=float), rtol=0.0, atol=1e-12):
        raise ValueError(f"{a.scenario.name} and {b.scenario.name} have different time grids")
    w = window_mask(t, window)
    if w is None:
        return None
    m, win = w
    d = np.linalg.norm(np.asarray(a.x_true[:n])[m] - np.asarray(b.x_true[:n])[m], axis=1)
    return {"a": a.scenario.name, "b": b.scenario.name, "window": win, **{
        "max_diff": float(np.max(d)), "rms_diff": float(np.sqrt(np.mean(d**2)))}}
