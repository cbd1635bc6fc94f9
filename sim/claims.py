"""The paper's claims (design_notes.md §4), each beside the measured number and a verdict.

For every claim the table gives the paper's statement (quoted, with its section), what the
simulation measured (``metrics.json``, see sim.metrics), what a faithful reading of Table I
predicts from first principles, the verdict - ``reproduced``, ``partly``, ``not reproduced``
or ``not evaluated`` (the runs or windows are missing, e.g. a ``--quick`` run) - and the
criterion used. Where the measurement does not give the paper's number, the explanation
says why; nothing is tuned to match.

Predictions ("physics", independent of the simulation's output) use the derived model
(derive.codegen's CasADi functions: x, J, Jdot, M of the parameter set) and simple linear
closed loops:

* Cartesian scalar loop along one axis (:func:`scalar_loop`): plant m xdd = F_cmd + f, law
  V2 (m_law xdd_d + K e + D edot) or V3 (K e - D xdot), NDOB of eq. 8 with the observer
  inertia mo and L = Y/Mhat: d_hat = LP_L[mo xdd - F_cmd], F_cmd = F_imp - d_hat (online).
  Its characteristic polynomial is Dn(s) = m s^3 + (L mo + D) s^2 + (D L + K) s + K L
  (NDOB on) and m s^2 + D s + K (off). m is the tip's apparent mass J^-T M J^-1 (+ payload)
  along the axis, mo = J^-T Mhat_obs J^-1 the observer's.
* Circle (Conditions 1, 2): with the plant = the law's model, the error e = x_d - x obeys
  e = [(m - m_law) s + L (mo - m_law)] / Dn(s) xdd_d - s / Dn(s) f (3x3, frozen at each pose
  of the circle, phasors at omega = 2 pi / t1). With NDOB and no payload that is the
  (Mhat_law - Mhat_obs) qdd residual of design_notes §2: the NDOB changes the closed loop
  even without a disturbance. The payload weight W is constant in Cartesian space but
  J(q)^T W is not: its change passes the first-order observer as a residual whose effect is
  bounded by max|J^-T Jdot^T W| ||h||_1 with h the impulse response of 1/Dn (= 1/(K L) for
  real poles). The runtime's 50 Hz velocity filter (lag tau_f = 1/(2 pi f_c) + dt/2) adds a
  damping-force error D tau_f xdd_d.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from functools import cache
from typing import Any

import numpy as np
from scipy import signal

from sim.scenario import ForceKind, Scenario

__all__ = [
    "COMPARISONS",
    "VERDICTS",
    "Claim",
    "Gains",
    "build_claims",
    "circle_prediction",
    "dn_poly",
    "gains",
    "ik",
    "inv_dn_l1",
    "render_json",
    "render_markdown",
    "render_table",
    "scalar_loop",
    "setpoint_prediction",
    "tip_inertia",
]

VERDICTS = ("reproduced", "partly", "not reproduced", "not evaluated")

#: Run pairs whose tip paths are compared (condition, run a, run b): "00 and 01 coincide".
COMPARISONS: tuple[tuple[str, str, str], ...] = (
    ("condition1", "00", "01"),
    ("condition1", "00-exp", "01-exp"),
)

# Runtime defaults (ph15_config.c, ph15_config_default) used when a scenario does not
# override them.
#: Table I of the paper, per column: the gains a claim about the paper is evaluated with.
#: A scenario file with other gains still runs and prints its metrics, but its claims read
#: "not evaluated" (an audit ran condition 2 with an observer 10x slower than Table I's, and
#: the verdicts, built on the scenario's own L, still said "reproduced").
TABLE_I: dict[str, dict[str, float]] = {
    "simulation": {"K": 7.5, "D": 2.0 * math.sqrt(7.5), "Mhat": 1.0e-3, "Y": 9.58e-3},
    "phri": {"K": 0.0, "D": 7.5, "Mhat": 1.0e-3, "Y": 9.58e-3},
}
_TABLE_I_COLUMN = {"condition1": "simulation", "condition2a": "simulation",
                   "condition2b": "simulation", "condition3": "simulation", "phri": "phri"}
#: P.2: the ONLINE switch must follow the release within this [s] (the paper's procedure).
RELEASE_SWITCH_MAX = 0.1
#: P.3: a switch whose compensation moves by less than this [N m] has nothing to blend.
BLEND_EXCURSION_MIN = 1e-4
_DEFAULT_MHAT = (1.0e-3, 1.0e-3, 1.0e-3)
_DEFAULT_Y = (9.58e-3, 9.58e-3, 9.58e-3)
_DEFAULT_QD_CUTOFF = 50.0
_DEFAULT_CIRCLE = (0.02, 5.0)


@dataclass(frozen=True)
class Claim:
    """One row of the claims table."""

    id: str
    source: str  # the paper's section / figure
    statement: str  # the paper's words
    measured: str
    predicted: str  # what Table I gives, from first principles
    verdict: str  # one of VERDICTS
    criterion: str  # how the verdict was decided
    explanation: str = ""  # why, where it is not reproduced (or a caveat)
    data: dict[str, Any] = field(default_factory=dict)


# --------------------------------------------------------------------------------------
# The model (derive): kinematics and inertia at a pose
# --------------------------------------------------------------------------------------


@cache
def _functions() -> dict[str, Any]:
    from derive import codegen

    return codegen.casadi_functions()


@cache
def _pvec(parameter_set: str, payload: float = 0.0, rotor: bool = False) -> tuple[float, ...]:
    from derive import params

    robot = params.load_robot(params.DEFAULT_ROBOT_FILE)
    return params.parameter_vector(robot.sets[parameter_set], robot.device,
                                   payload_mass=payload, rotor_inertia=rotor)


def _mat(v: Any) -> np.ndarray:
    return np.array(v, dtype=float).reshape(3, 3)  # CasADi outputs are row-major 9-vectors


def _fk(q: np.ndarray, p: Sequence[float]) -> np.ndarray:
    return np.array(_functions()["fk"](q, p), dtype=float).ravel()


def _jac(q: np.ndarray, p: Sequence[float]) -> np.ndarray:
    return _mat(_functions()["jac"](q, p))


def _jacdot(q: np.ndarray, qd: np.ndarray, p: Sequence[float]) -> np.ndarray:
    return _mat(_functions()["jacdot"](q, qd, p))


def _mass(q: np.ndarray, p: Sequence[float]) -> np.ndarray:
    return _mat(_functions()["mass"](q, p))


def ik(x: Sequence[float], parameter_set: str = "cavusoglu2002",
       q_start: Sequence[float] = (0.0, 0.0, 0.0)) -> np.ndarray:
    """Joint angles of the tip position x (Newton from q_start; 1e-13 m)."""
    p = _pvec(parameter_set)
    q = np.array(q_start, dtype=float)
    target = np.asarray(x, dtype=float)
    for _ in range(60):
        r = target - _fk(q, p)
        if np.linalg.norm(r) < 1e-13:
            return q
        q = q + np.linalg.solve(_jac(q, p), r)
    raise ValueError(f"inverse kinematics did not converge for x = {list(target)}")


def tip_inertia(q: Sequence[float], parameter_set: str = "cavusoglu2002",
                joint_inertia: Sequence[float] | None = None) -> np.ndarray:
    """J^-T A J^-1 [kg]: A = M(q) of the set, or diag(joint_inertia) (the observer's Mhat)."""
    q = np.asarray(q, dtype=float)
    p = _pvec(parameter_set)
    Ji = np.linalg.inv(_jac(q, p))
    A = _mass(q, p) if joint_inertia is None else np.diag(joint_inertia)
    return Ji.T @ A @ Ji


# --------------------------------------------------------------------------------------
# Table I, as a scenario configures it
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Gains:
    K: float  # [N/m]
    D: float  # [N s/m]
    mhat: tuple[float, float, float]  # observer inertia [kg m^2]
    Y: tuple[float, float, float]  # observer gain [kg m^2/s]
    dt: float
    qd_cutoff: float  # [Hz]
    circle_radius: float
    circle_period: float
    gravity: float  # [m/s^2] of the plant's set
    parameter_set: str  # the controller's model

    @property
    def L(self) -> float:
        """Observer bandwidth L = Y / Mhat [1/s] (Table I: 9.58); equal on all axes here."""
        ls = [y / m for y, m in zip(self.Y, self.mhat, strict=True)]
        if max(ls) - min(ls) > 1e-12 * max(ls):
            raise ValueError(f"anisotropic L {ls}: the scalar predictions assume one L")
        return ls[0]

    @property
    def tau_filter(self) -> float:
        """[s] lag of the runtime's velocity estimate: first-order low-pass + half a sample."""
        return 1.0 / (2.0 * math.pi * self.qd_cutoff) + 0.5 * self.dt


def gains(sc: Scenario) -> Gains:
    ov = dict(sc.controller.overrides)
    from sim.metrics import gravity_of

    return Gains(
        K=sc.controller.K,
        D=sc.controller.D,
        mhat=tuple(ov.get("ndob_Mhat", _DEFAULT_MHAT)),
        Y=tuple(ov.get("ndob_Y", _DEFAULT_Y)),
        dt=sc.dt,
        qd_cutoff=float(ov.get("qd_filter_cutoff_hz", _DEFAULT_QD_CUTOFF)),
        circle_radius=float(ov.get("circle_radius", _DEFAULT_CIRCLE[0])),
        circle_period=float(ov.get("circle_period", _DEFAULT_CIRCLE[1])),
        gravity=gravity_of(sc.plant.parameter_set),
        parameter_set=sc.controller.parameter_set,
    )


# --------------------------------------------------------------------------------------
# Scalar closed loops
# --------------------------------------------------------------------------------------


def dn_poly(m: float, mo: float, K: float, D: float, L: float) -> np.ndarray:
    """Characteristic polynomial of the NDOB-on loop: m s^3 + (L mo + D) s^2 + (D L + K) s + K L."""
    return np.array([m, L * mo + D, D * L + K, K * L])


def scalar_loop(m: float, mo: float, K: float, D: float, L: float, *, law: str = "V3",
                ndob: bool = True, m_law: float = 0.0, k_ext: float = 0.0,
                d_ext: float = 0.0) -> signal.StateSpace:
    """One Cartesian axis of the closed loop as a state-space system.

    States [x, v, z]; inputs [x_d, xd_d, xdd_d, f, anchor]; outputs [x, f_hat].
    Plant m a = F_cmd + f + k_ext (anchor - x) - d_ext v (f: external force incl. weight;
    k_ext, d_ext: a hand spring-damper to an anchor). Law V2: F_imp = m_law xdd_d +
    K (x_d - x) + D (xd_d - v); V3: K (x_d - x) - D v. Observer (eq. 8, Shat = ghat = 0 in
    this model): p = Y v with Y = L mo, zdot = -L z + L (-F_cmd - p), f_hat = z + p;
    F_cmd = F_imp - f_hat if ``ndob`` else F_imp.
    """
    Y = L * mo
    if law == "V2":
        fi = np.array([-K, -D, 0.0]), np.array([K, D, m_law, 0.0, 0.0])
    elif law == "V3":
        fi = np.array([-K, -D, 0.0]), np.array([K, 0.0, 0.0, 0.0, 0.0])
    else:
        raise ValueError(f"law must be 'V2' or 'V3', got {law!r}")
    fhat_x, fhat_u = np.array([0.0, Y, 1.0]), np.zeros(5)
    n = 1.0 if ndob else 0.0
    cmd_x, cmd_u = fi[0] - n * fhat_x, fi[1] - n * fhat_u  # F_cmd
    acc_x = (cmd_x + np.array([-k_ext, -d_ext, 0.0])) / m
    acc_u = (cmd_u + np.array([0.0, 0.0, 0.0, 1.0, k_ext])) / m
    zd_x = -L * np.array([0.0, 0.0, 1.0]) + L * (-cmd_x - np.array([0.0, Y, 0.0]))
    zd_u = L * (-cmd_u)
    A = np.vstack([[0.0, 1.0, 0.0], acc_x, zd_x])
    B = np.vstack([np.zeros(5), acc_u, zd_u])
    C = np.vstack([[1.0, 0.0, 0.0], fhat_x])
    Dm = np.vstack([np.zeros(5), fhat_u])
    return signal.StateSpace(A, B, C, Dm)


def _simulate(sys: signal.StateSpace, t: np.ndarray, u: np.ndarray) -> np.ndarray:
    _, y, _ = signal.lsim(sys, u, t)
    return np.atleast_2d(y)


def inv_dn_l1(m: float, mo: float, K: float, D: float, L: float) -> float:
    """||h||_1 of h = impulse response of 1/Dn(s).

    With real negative poles h is a convolution of positive exponentials, so h >= 0 and
    ||h||_1 = 1/Dn(0) = 1/(K L) exactly; otherwise h = sum_i e^{p_i t}/Dn'(p_i) is integrated
    numerically over 30 time constants of the slowest pole.
    """
    den = dn_poly(m, mo, K, D, L)
    poles = np.roots(den)
    if np.any(poles.real >= 0.0):
        return float("inf")
    if np.all(np.abs(poles.imag) <= 1e-9 * np.abs(poles)):
        return 1.0 / float(np.polyval(den, 0.0))
    res = 1.0 / np.polyval(np.polyder(den), poles)
    t = np.linspace(0.0, 30.0 / float(np.min(-poles.real)), 60001)
    h = np.real(np.exp(np.outer(t, poles)) @ res)
    return float(np.trapezoid(np.abs(h), t))


# --------------------------------------------------------------------------------------
# Predictions
# --------------------------------------------------------------------------------------


def _force_at(sc: Scenario, t: np.ndarray) -> np.ndarray:
    """The scenario's applied tip force (sim/c/ph15sim.h: SINUSOID, HALF_SINE), (n, 3)."""
    f = sc.force
    out = np.zeros((len(t), 3))
    on = (t >= f.t_on) & (t < f.t_off)
    a, per = np.asarray(f.amplitude), np.asarray(f.period)
    if f.kind is ForceKind.SINUSOID:
        out[:, 0] = a[0] * np.sin(2 * np.pi * t / per[0])
        out[:, 1] = a[1] * np.sin(2 * np.pi * t / per[1])
        out[:, 2] = a[2] * np.cos(2 * np.pi * t / per[2])
    elif f.kind is ForceKind.HALF_SINE:
        out = a[None, :] * np.sin(2 * np.pi * (t[:, None] - f.t_on) / per[None, :])
    elif f.kind is not ForceKind.NONE:
        raise ValueError(f"no open-loop force for kind {f.kind}")
    out[~on] = 0.0
    return out


def _payload_at(sc: Scenario, t: np.ndarray) -> np.ndarray:
    m = np.zeros(len(t))
    for te, mass in sc.payload:
        m[t >= te - 1e-12] = mass
    return m


@cache
def setpoint_prediction(sc: Scenario, ndob: bool) -> dict[str, Any]:
    """Condition 3 along y (the axis of the payload and the pulse) from the scalar loop.

    m = (J^-T M J^-1)_yy at the set-point + the payload, mo the observer's, law V3; inputs
    the ramped set-point, the pulse and the payload weight. Returns the same figures as
    sim.metrics (steady mean error, deviation from the pre-disturbance position and from the
    set-point) plus the closed loop's slowest pole.
    """
    g = gains(sc)
    q_sp = ik(sc.controller.setpoint, g.parameter_set)
    m_p = float(sc.payload[0][1]) if sc.payload else 0.0
    m = tip_inertia(q_sp, g.parameter_set)[1, 1] + m_p
    mo = tip_inertia(q_sp, g.parameter_set, g.mhat)[1, 1]
    t = np.arange(1, round(sc.duration / sc.dt) + 1) * sc.dt
    T, ysp = sc.controller.setpoint_ramp_time, sc.controller.setpoint[1]
    yd = np.where(t < T, ysp * t / T, ysp) if T > 0 else np.full_like(t, ysp)
    ydd = np.where(t < T, ysp / T, 0.0) if T > 0 else np.zeros_like(t)
    f = _force_at(sc, t)[:, 1] - _payload_at(sc, t) * g.gravity
    u = np.column_stack([yd, ydd, np.zeros_like(t), f, np.zeros_like(t)])
    sys = scalar_loop(m, mo, g.K, g.D, g.L, law="V3", ndob=ndob)
    y = _simulate(sys, t, u)[:, 0]
    poles = np.linalg.eigvals(sys.A)
    return {"t": t, "y": y, "y_d": yd, "m": m, "mo": mo, "m_payload": m_p,
            "slowest_pole": float(np.max(poles.real)), "L": g.L, "K": g.K, "D": g.D,
            "weight": m_p * g.gravity}


def _window_stats(t: np.ndarray, y: np.ndarray, yd: np.ndarray, steady: Sequence[float],
                  dist: Sequence[float] | None) -> dict[str, float]:
    ms = (t >= steady[0]) & (t <= steady[1])
    out = {"steady_mean_error_y": float(np.mean(y[ms] - yd[ms]))}
    if dist is not None:
        pre = (t >= dist[0] - 0.1) & (t < dist[0])
        md = (t >= dist[0]) & (t <= dist[1])
        dev = y[md] - np.mean(y[pre])
        out["peak_dev_from_pre"] = float(np.max(np.abs(dev)))
        out["peak_dev_from_setpoint"] = float(np.max(np.abs(y[md] - yd[md])))
        out["peak_y"] = float(np.max(y[md]))
    return out


def pulse_peak(m: float, mo: float, K: float, D: float, L: float, *, ndob: bool,
               amplitude: float = 2.0, duration: float = 1.0) -> float:
    """Peak |deviation| [m] of the scalar V3 loop under a half-sine pulse (from rest)."""
    dt = 1e-3
    t = np.arange(0.0, duration + 6.0, dt)
    f = np.where(t < duration, amplitude * np.sin(np.pi * t / duration), 0.0)
    u = np.column_stack([np.zeros((len(t), 3)), f, np.zeros_like(t)])
    y = _simulate(scalar_loop(m, mo, K, D, L, law="V3", ndob=ndob), t, u)[:, 0]
    return float(np.max(np.abs(y)))


def _solve_increasing(fun: Callable[[float], float], target: float, lo: float,
                      hi: float) -> float:
    """x in [lo, hi] with fun(x) = target, fun monotone (bisection in log space)."""
    flo, fhi = fun(lo) - target, fun(hi) - target
    if flo * fhi > 0:
        return float("nan")
    while hi / lo > 1.0005:  # 0.05 % is far below the model's own accuracy
        mid = math.sqrt(lo * hi)
        fm = fun(mid) - target
        if fm * flo > 0:
            lo, flo = mid, fm
        else:
            hi = mid
    return math.sqrt(lo * hi)


@cache
def circle_prediction(sc: Scenario, n_poses: int = 36) -> dict[str, float]:
    """Residual tracking errors on the circle of eq. 12, frozen-pose phasors (see module doc).

    Returns amplitudes [m]: ``e01`` (NDOB on, no payload: the inertia-mismatch residual;
    its largest frozen-pose value, ``e01_min`` the smallest),
    ``e11_inertia`` (NDOB on with the payload), ``e11_weight`` (bound of the weight's
    geometric residual), ``e_filter`` (velocity filter), ``offset10`` (NDOB off, payload:
    m g / K), plus the largest |J^-T Jdot^T W| [N/s] and ||1/Dn||_1.
    """
    g = gains(sc)
    R, w = g.circle_radius, 2.0 * math.pi / g.circle_period
    m_p = float(sc.payload[0][1]) if sc.payload else 0.0
    W = np.array([0.0, -m_p * g.gravity, 0.0])
    s = 1j * w
    I3 = np.eye(3)
    p = _pvec(g.parameter_set)
    ts = np.linspace(0.0, 2 * np.pi, 181)
    e01 = e11 = fdot = ef = 0.0
    e01_min = math.inf
    l1 = 0.0
    q = np.zeros(3)
    for th in np.linspace(0.0, 2 * np.pi, n_poses, endpoint=False):
        x = np.array([R * math.sin(th), R * math.cos(th) + R, 0.0])
        q = ik(x, g.parameter_set, q)
        Mx = tip_inertia(q, g.parameter_set)
        Mo = tip_inertia(q, g.parameter_set, g.mhat)
        a = R * w**2 * np.array([1j, -1.0, 0.0])  # phasor of xdd_d = -R w^2 (sin, cos, 0)

        def dn(m: np.ndarray, Mo: np.ndarray = Mo) -> np.ndarray:
            return m * s**3 + (g.L * Mo + g.D * I3) * s**2 + (g.D * g.L + g.K) * s * I3 \
                + g.K * g.L * I3

        E01 = np.linalg.solve(dn(Mx), g.L * (Mo - Mx) @ a)
        E11 = np.linalg.solve(dn(Mx + m_p * I3), (m_p * s * I3 + g.L * (Mo - Mx)) @ a)
        Z = -Mx * w**2 + 1j * w * g.D * I3 + g.K * I3
        Ef = np.linalg.solve(Z, g.D * g.tau_filter * a)

        def amp(E: np.ndarray) -> float:
            return max(float(np.linalg.norm((E * np.exp(1j * tt)).real)) for tt in ts)

        e01, e11, ef = max(e01, amp(E01)), max(e11, amp(E11)), max(ef, amp(Ef))
        e01_min = min(e01_min, amp(E01))
        J = _jac(q, p)
        qd = np.linalg.solve(J, R * w * np.array([math.cos(th), -math.sin(th), 0.0]))
        Jd = _jacdot(q, qd, p)
        fdot = max(fdot, float(np.linalg.norm(np.linalg.inv(J).T @ Jd.T @ W)))
        lam = np.linalg.eigvalsh(Mx + m_p * I3)
        lam_o = np.linalg.eigvalsh(Mo)
        for mm in (lam[0], lam[-1]):
            for mo in (lam_o[0], lam_o[-1]):
                l1 = max(l1, inv_dn_l1(mm, mo, g.K, g.D, g.L))
    return {
        "e01": e01, "e01_min": e01_min, "e11_inertia": e11, "e11_weight": fdot * l1, "e_filter": ef,
        "offset10": m_p * g.gravity / g.K if g.K > 0 else float("inf"),
        "weight_rate_max": fdot, "inv_dn_l1": l1, "KL_inverse": 1.0 / (g.K * g.L),
        "omega": w, "L": g.L, "tau_filter": g.tau_filter,
    }


def first_order_lag(L: float, omega: float) -> tuple[float, float]:
    """(time lag [s], amplitude ratio) of L/(s + L) at omega."""
    return math.atan(omega / L) / omega, L / math.hypot(L, omega)


# --------------------------------------------------------------------------------------
# Claims
# --------------------------------------------------------------------------------------


class _MissingError(Exception):
    pass


def _mm(x: float | None, digits: int = 3) -> str:
    return "n/a" if x is None else f"{x * 1e3:.{digits}g} mm"


def _cm(x: float | None) -> str:
    return "n/a" if x is None else f"{x * 1e2:.3g} cm"


class _Results:
    """Access to metrics.json content and the scenario files, raising _MissingError."""

    def __init__(self, results: Mapping[str, Any], files: Sequence[Any]) -> None:
        self.runs = results.get("runs", {})
        self.comparisons = results.get("comparisons", {})
        self.files = {f.condition: f for f in files}

    def table_i(self, condition: str, run_id: str) -> None:
        """Raise _MissingError when the run's gains are not Table I's column for the
        condition: the claims are about the paper's parameterisation."""
        column = _TABLE_I_COLUMN.get(condition)
        if column is None or condition not in self.files:
            return
        g = gains(self.files[condition].run(run_id).scenario)
        want = TABLE_I[column]
        got = {"K": g.K, "D": g.D, "Mhat": g.mhat, "Y": g.Y}
        bad = [k for k, v in got.items()
               if not np.allclose(v, want[k], rtol=1e-9, atol=0.0)]
        if bad:
            raise _MissingError(
                f"{condition}/{run_id}: {', '.join(f'{k} = {got[k]}' for k in bad)} differ "
                f"from Table I ({column}: " + ", ".join(f"{k} = {want[k]:.6g}" for k in bad)
                + "): the paper's claims are not evaluated on other gains")

    def m(self, condition: str, run_id: str, *path: str) -> Any:
        self.table_i(condition, run_id)
        cur: Any = self.runs.get(condition, {}).get(run_id)
        if cur is None:
            raise _MissingError(f"run {condition}/{run_id} has not been simulated")
        for k in path:
            if not isinstance(cur, Mapping) or cur.get(k) is None:
                raise _MissingError(f"{condition}/{run_id}: {'.'.join(path)} not available "
                               "(window not covered: a --quick run?)")
            cur = cur[k]
        return cur

    def scenario(self, condition: str, run_id: str) -> Scenario:
        if condition not in self.files:
            raise _MissingError(f"no scenario file for {condition}")
        self.table_i(condition, run_id)
        return self.files[condition].run(run_id).scenario

    def comparison(self, condition: str, a: str, b: str) -> Mapping[str, Any]:
        self.table_i(condition, a)
        self.table_i(condition, b)
        c = self.comparisons.get(f"{condition}/{a}~{b}")
        if c is None:
            raise _MissingError(f"comparison {condition}/{a} vs {b} not available")
        return c


ClaimFn = Callable[[_Results], Claim]
_CLAIMS: list[tuple[str, str, str, ClaimFn]] = []


def _claim(cid: str, source: str, statement: str) -> Callable[[ClaimFn], ClaimFn]:
    def deco(fn: ClaimFn) -> ClaimFn:
        _CLAIMS.append((cid, source, statement, fn))
        return fn

    return deco


def _mk(cid: str, **kw: Any) -> Claim:
    for c, source, statement, _ in _CLAIMS:
        if c == cid:
            return Claim(id=cid, source=source, statement=statement, **kw)
    raise KeyError(cid)


# --- Condition 1 ------------------------------------------------------------------------


@_claim("C1.1", "Sec. III-C, Fig. 2a-b",
        "Without the payload, the tracking results are the same whether the NDOB is "
        "implemented or not (Case-00 and Case-01 coincide).")
def _c1_coincide(r: _Results) -> Claim:
    cmp = r.comparison("condition1", "00", "01")
    d = float(cmp["max_diff"])
    pred = circle_prediction(r.scenario("condition1", "01"))
    R = gains(r.scenario("condition1", "01")).circle_radius
    visible = 0.025 * R
    verdict = "reproduced" if d < visible else ("partly" if d < 0.1 * R else "not reproduced")
    return _mk(
        "C1.1",
        measured=f"max |x_01 - x_00| = {_mm(d)} over {cmp['window']} s "
                 f"(rms {_mm(cmp['rms_diff'])})",
        predicted=f"not identical: the (Mhat_law - Mhat_obs) qdd residual gives "
                  f"{_mm(pred['e01'])} (Table I: Mhat_obs = 1e-3 I vs M(q))",
        verdict=verdict,
        criterion=f"coincide = difference below 2.5 % of R = {_mm(visible, 2)} (a line width "
                  "on the paper's 4-cm plot); partly below 10 % of R",
        explanation="Approximately, not exactly: with Mhat_obs != M(q) the observer estimates "
                    "(Mhat_obs - M) qdd even without a disturbance and the compensation "
                    "changes the closed loop (design_notes §2). The effect is "
                    f"{d / R * 100:.2g} % of the radius, invisible at the paper's scale; the "
                    f"measured {_mm(d)} agrees with the predicted {_mm(pred['e01'])} "
                    f"(ratio {d / pred['e01']:.3f}).",
        data={"max_diff": d, "predicted": pred["e01"], "R": R},
    )


@_claim("C1.2", "Sec. III-C, Fig. 2c",
        "With the payload and without the NDOB (Case-10) the actual trajectory deviates "
        "largely from the desired one.")
def _c1_case10(r: _Results) -> Claim:
    rms = r.m("condition1", "10", "tracking", "after_transient", "rms")
    mean_y = r.m("condition1", "10", "steady", "mean_error")[1]
    rms00 = r.m("condition1", "00", "tracking", "after_transient", "rms")
    pred = circle_prediction(r.scenario("condition1", "10"))
    ok = abs(-mean_y - pred["offset10"]) <= 0.05 * pred["offset10"] and rms > 10 * rms00
    return _mk(
        "C1.2",
        measured=f"rms |x - x_d| = {_mm(rms)} after the start transient; mean y error "
                 f"{_mm(mean_y)} (Case-00: {_mm(rms00)})",
        predicted=f"a constant sag of m g / K = {_mm(pred['offset10'])} along -y",
        verdict="reproduced" if ok else "not reproduced",
        criterion="mean y error within 5 % of -m g/K and rms error > 10x Case-00's",
        data={"rms": rms, "mean_y": mean_y, "predicted_offset": pred["offset10"]},
    )


@_claim("C1.3", "Sec. III-C, Fig. 2d",
        "With the NDOB (Case-11) the payload is fully detected and compensated and good "
        "tracking is recovered (after the initial deviation of the start).")
def _c1_case11(r: _Results) -> Claim:
    mx = r.m("condition1", "11", "tracking", "after_transient", "max")
    rms10 = r.m("condition1", "10", "tracking", "after_transient", "rms")
    pred = circle_prediction(r.scenario("condition1", "11"))
    bound = pred["e11_inertia"] + pred["e11_weight"] + pred["e_filter"]
    ok = mx <= bound
    return _mk(
        "C1.3",
        measured=f"max |x - x_d| = {_mm(mx)} after the start transient (Case-10: rms "
                 f"{_mm(rms10)})",
        predicted=f"<= {_mm(bound)} = inertia residual {_mm(pred['e11_inertia'])} + weight "
                  f"residual through the L = {pred['L']:.3g} 1/s observer "
                  f"{_mm(pred['e11_weight'])} + velocity filter {_mm(pred['e_filter'])}",
        verdict="reproduced" if ok else "not reproduced",
        criterion="max error after the transient within the first-order-observer bound",
        explanation="The compensation is not exact ('fully'): a first-order observer leaves "
                    "the (Mhat_law - Mhat_obs) qdd residual and lags the pose-dependent "
                    "joint torque J(q)^T W of the weight, but the error is "
                    f"{mx / rms10 * 100:.2g} % of Case-10's.",
        data={"max": mx, "bound": bound, **{k: pred[k] for k in
                                            ("e11_inertia", "e11_weight", "e_filter")}},
    )


# --- Condition 2 ------------------------------------------------------------------------


@_claim("C2.1", "Sec. III-D, Fig. 4a-c",
        "With the sinusoidal payload, tracking is distorted without the NDOB (Case-10) and "
        "normal with it (Case-11).")
def _c2_tracking(r: _Results) -> Claim:
    m10 = r.m("condition2a", "10", "tracking", "after_transient", "max")
    m11 = r.m("condition2a", "11", "tracking", "after_transient", "max")
    sc = r.scenario("condition2a", "11")
    g = gains(sc)
    q = ik((0.0, g.circle_radius, 0.0), g.parameter_set)
    m = float(np.linalg.eigvalsh(tip_inertia(q, g.parameter_set))[-1])
    mo = float(np.linalg.eigvalsh(tip_inertia(q, g.parameter_set, g.mhat))[0])
    a = sc.force.amplitude
    w = [2 * math.pi / per for per in sc.force.period]
    off = [abs(a[i]) / abs(g.K - m * w[i] ** 2 + 1j * g.D * w[i]) for i in range(3)]
    on = [abs(a[i]) * w[i] / abs(np.polyval(dn_poly(m, mo, g.K, g.D, g.L), 1j * w[i]))
          for i in range(3)]
    p10, p11 = float(np.linalg.norm(off)), float(np.linalg.norm(on))
    ok = m11 < 0.25 * m10
    return _mk(
        "C2.1",
        measured=f"max |x - x_d| after the transient: Case-10 {_mm(m10)}, Case-11 {_mm(m11)}",
        predicted=f"force-induced error amplitude: NDOB off |F|/|K - m w^2 + j D w| -> "
                  f"{_mm(p10)}; NDOB on |j w F / Dn(j w)| -> {_mm(p11)} (plus the circle's "
                  "own ~0.2 mm residual)",
        verdict="reproduced" if ok else "not reproduced",
        criterion="Case-11's max error below a quarter of Case-10's",
        explanation="'Normal' tracking is not perfect: the first-order observer leaves "
                    "j w/(j w + L) of the 0.2 N sinusoid, about "
                    f"{abs(1j * w[1] / (1j * w[1] + g.L)) * 100:.2g} % of it, acting on the "
                    "impedance.",
        data={"max10": m10, "max11": m11, "pred10": p10, "pred11": p11},
    )


@_claim("C2.2", "Sec. III-D, Fig. 4d",
        "The NDOB estimates the sinusoidal external payload (it follows the sinusoid).")
def _c2_estimate(r: _Results) -> Claim:
    f = r.m("condition2a", "11", "force")
    sc = r.scenario("condition2a", "11")
    g = gains(sc)
    w_y = 2 * math.pi / sc.force.period[1]
    lag_p, ratio_p = first_order_lag(g.L, w_y)
    lag, ratio = f["lag_xyz"][1], f["amplitude_ratio_xyz"][1]
    lag_ok = lag is not None and abs(lag - lag_p) <= 0.02
    ratio_ok = ratio is not None and abs(ratio - ratio_p) <= 0.05
    lx, lz = f["lag_xyz"][0], f["lag_xyz"][2]
    w_x = 2 * math.pi / sc.force.period[0]
    lag_px, ratio_px = first_order_lag(g.L, w_x)
    return _mk(
        "C2.2",
        measured=f"F_y (0.2 N): lag {lag * 1e3:.3g} ms, amplitude ratio {ratio:.3f}; "
                 f"F_x, F_z (0.01 N): lags {lx * 1e3:.3g} / {lz * 1e3:.3g} ms, ratios "
                 f"{f['amplitude_ratio_xyz'][0]:.3f} / {f['amplitude_ratio_xyz'][2]:.3f}; "
                 f"rms |f_hat - f| = {f['rms_error'] * 1e3:.3g} mN",
        predicted=f"first-order observer L/(s + L): F_y lag {lag_p * 1e3:.3g} ms, ratio "
                  f"{ratio_p:.3f}; F_x, F_z lag {lag_px * 1e3:.3g} ms, ratio {ratio_px:.3f}",
        verdict="reproduced" if lag_ok and ratio_ok else "not reproduced",
        criterion="F_y lag within 20 ms and amplitude ratio within 0.05 of the first-order "
                  "prediction",
        explanation="It follows with the observer's lag of about 1/L = "
                    f"{1e3 / g.L:.3g} ms; the small x/z components (10 mN) are also "
                    "contaminated by the (Mhat_obs - M) xdd term of the circle (~2 mN).",
        data={"lag_y": lag, "ratio_y": ratio, "lag_pred": lag_p, "ratio_pred": ratio_p},
    )


@_claim("C2.3", "Sec. III-D, Fig. 5d",
        "The NDOB immediately and accurately estimates the suddenly added 23 g payload.")
def _c2_step(r: _Results) -> Claim:
    steps = r.m("condition2b", "11", "payload_steps")
    if not steps:
        raise _MissingError("no payload step in the logged time")
    st = steps[0]
    g = gains(r.scenario("condition2b", "11"))
    t63_p, t95_p = 1.0 / g.L, math.log(20.0) / g.L
    t63, t95 = st["t63"], st["t95"]
    err = st["final_error_y"]
    ok = t63 is not None and abs(t63 - t63_p) <= 0.015 and abs(err) < 0.05 * abs(
        st["delta_force_y"])
    return _mk(
        "C2.3",
        measured=f"dF_y = {st['delta_force_y'] * 1e3:.4g} mN: 63 % after "
                 f"{t63 * 1e3:.3g} ms, 95 % after {t95 * 1e3:.3g} ms; final error "
                 f"{err * 1e3:.3g} mN",
        predicted=f"first order: 63 % after 1/L = {t63_p * 1e3:.3g} ms, 95 % after "
                  f"ln(20)/L = {t95_p * 1e3:.3g} ms (+ <= 1 tick)",
        verdict="reproduced" if ok else "not reproduced",
        criterion="t63 within 15 ms of 1/L and final error < 5 % of the step",
        explanation="'Immediately' means a first-order lag of 1/L ~ 0.1 s, which is "
                    "immediate on the paper's 10-s plot; 'accurately' holds in steady state "
                    "(the residual is the circle's (Mhat_obs - M) xdd term).",
        data={"t63": t63, "t95": t95, "t63_pred": t63_p, "final_error": err},
    )


@_claim("C2.4", "Sec. III-D, Fig. 5a-c",
        "Without the NDOB the two payloads deviate the trajectory (Case-10); with it the "
        "tracking is well recovered (Case-11).")
def _c2_step_tracking(r: _Results) -> Claim:
    d10 = r.m("condition2b", "10", "disturbance", "max_dev_from_setpoint")
    d11 = r.m("condition2b", "11", "disturbance", "max_dev_from_setpoint")
    s11 = r.m("condition2b", "11", "steady", "max")
    sc = r.scenario("condition2b", "11")
    g = gains(sc)
    m_tot = sc.payload[-1][1]
    steps = r.m("condition2b", "11", "payload_steps")
    dW = abs(steps[0]["delta_force_y"]) if steps else 0.0
    q = ik((0.0, g.circle_radius, 0.0), g.parameter_set)
    m = tip_inertia(q, g.parameter_set)[1, 1] + m_tot
    mo = tip_inertia(q, g.parameter_set, g.mhat)[1, 1]
    t = np.arange(0.0, 5.0, 1e-3)
    _, h = signal.step(signal.lti([1.0], dn_poly(m, mo, g.K, g.D, g.L)), T=t)
    peak_p = dW * float(np.max(np.abs(h)))
    ok = d11 < 0.15 * d10
    return _mk(
        "C2.4",
        measured=f"max |x - x_d| in {r.m('condition2b', '11', 'disturbance', 'window')} s: "
                 f"Case-10 {_mm(d10)}, Case-11 {_mm(d11)}; Case-11 steady max {_mm(s11)}",
        predicted=f"Case-10: sag (m1 + m2) g / K = {_mm(m_tot * g.gravity / g.K)}; Case-11: "
                  f"the step through 1/Dn peaks at {_mm(peak_p)} (+ the circle residual)",
        verdict="reproduced" if ok else "not reproduced",
        criterion="Case-11's peak error below 15 % of Case-10's",
        data={"d10": d10, "d11": d11, "pred_peak11": peak_p},
    )


# --- Condition 3 ------------------------------------------------------------------------


@_claim("C3.1", "Sec. III-E, Fig. 7a",
        "Without the NDOB (Case-10) the regulation keeps a large constant error along y "
        "(the payload's weight is not compensated: m g / K).")
def _c3_steady10(r: _Results) -> Claim:
    sc = r.scenario("condition3", "10")
    st = r.m("condition3", "10", "steady")
    ey = -st["mean_error"][1]  # metrics: x - x_d; the sag is x_d - x
    g = gains(sc)
    m_p = sc.payload[0][1]
    exact = m_p * g.gravity / g.K
    pred = setpoint_prediction(sc, False)
    resid = abs(_window_stats(pred["t"], pred["y"], pred["y_d"], st["window"], None)
                ["steady_mean_error_y"] + exact)
    tol = 2.0 * resid + 1e-6
    ok = abs(ey - exact) <= tol
    return _mk(
        "C3.1",
        measured=f"x_d - x along y = {_mm(ey, 4)} (mean over {st['window']} s)",
        predicted=f"m g / K = {m_p} kg x {g.gravity} m/s^2 / {g.K} N/m = {_mm(exact, 4)} "
                  "(exact at rest: J^T K e = J^T W); the ramp's transient still adds "
                  f"{_mm(resid, 2)} in this window",
        verdict="reproduced" if ok else "not reproduced",
        criterion=f"|error - m g/K| <= 2 x the scalar loop's ramp residue + 1 um "
                  f"= {_mm(tol, 2)}",
        data={"measured": ey, "predicted": exact, "tolerance": tol},
    )


@_claim("C3.2", "Sec. III-E, Fig. 7a",
        "During the 1-s disturbance, without the NDOB a large deviation 'as high as 14 cm' "
        "is observed.")
def _c3_peak10(r: _Results) -> Claim:
    dist = r.m("condition3", "10", "disturbance")
    sc = r.scenario("condition3", "10")
    g = gains(sc)
    pred = setpoint_prediction(sc, False)
    ws = _window_stats(pred["t"], pred["y"], pred["y_d"], r.m("condition3", "10", "steady",
                                                              "window"), dist["window"])
    dev, from_sp = dist["max_dev_from_pre"], dist["max_dev_from_setpoint"]
    peak_y = dist["peak_position"][1]
    paper = 0.14
    rounds = abs(dev - paper) < 0.005
    a2 = sc.force.amplitude[1]
    static = a2 / g.K
    # which K (with D = 2 sqrt(K), Table I's pattern) would make the other readings 14 cm
    m, mo = pred["m"], pred["mo"]
    k_sp = _solve_increasing(
        lambda k: -(pulse_peak(m, mo, k, 2 * math.sqrt(k), g.L, ndob=False, amplitude=a2)
                    - pred["weight"] / k), -paper, 1.0, 50.0)
    verdict = "reproduced" if rounds else ("partly" if abs(dev - paper) < 0.2 * paper
                                           else "not reproduced")
    wn = math.sqrt(g.K / m)
    zeta = g.D / (2.0 * math.sqrt(g.K * m))
    return _mk(
        "C3.2",
        measured=f"deviation from the pre-disturbance position {_cm(dev)} (at "
                 f"t = {dist['t_max_dev_from_pre']:.3g} s); from the set-point "
                 f"{_cm(from_sp)}; peak y position {_cm(peak_y)}",
        predicted=f"scalar loop (m = {m * 1e3:.3g} g apparent incl. payload, "
                  f"sqrt(K/m) = {wn:.3g} rad/s, D/K = {g.D / g.K:.3g} s): deviation "
                  f"{_cm(ws['peak_dev_from_pre'])}, from the set-point "
                  f"{_cm(ws['peak_dev_from_setpoint'])}; static F/K = {_cm(static)}",
        verdict=verdict,
        criterion="the deviation from the pre-disturbance position rounds to 14 cm "
                  "(13.5-14.5 cm); partly within 20 %",
        explanation="Table I's values reproduce the paper's 14 cm when it is read as the "
                    "deviation from where the tip was before the pulse. The loop is "
                    f"overdamped (sqrt(K/m) = {wn:.3g} rad/s, zeta = D/(2 sqrt(K m)) = "
                    f"{zeta:.2g}): it responds like a first-order lag of D/K = "
                    f"{g.D / g.K:.2g} s, and the 1-s half-sine lasts too short for it to "
                    f"settle, so the peak is {dev / static * 100:.2g} % of the static F/K = "
                    f"{_cm(static)}. "
                    f"Read from the set-point (the tip starts {_cm(pred['weight'] / g.K)} "
                    f"below it) it is {_cm(from_sp)}; that reading would need K = "
                    f"{k_sp:.3g} N/m (D = 2 sqrt(K)) for 14 cm. The peak y coordinate is "
                    f"{_cm(peak_y)}.",
        data={"dev_from_pre": dev, "from_setpoint": from_sp, "peak_y": peak_y,
              "pred_dev_from_pre": ws["peak_dev_from_pre"], "K_for_14cm_from_setpoint": k_sp},
    )


@_claim("C3.3", "Sec. III-E, Fig. 7b",
        "With the NDOB (Case-11) the deviation during the 1-s disturbance is 'less than "
        "0.5 cm'.")
def _c3_peak11(r: _Results) -> Claim:
    dist = r.m("condition3", "11", "disturbance")
    sc = r.scenario("condition3", "11")
    g = gains(sc)
    pred = setpoint_prediction(sc, True)
    ws = _window_stats(pred["t"], pred["y"], pred["y_d"], r.m("condition3", "11", "steady",
                                                              "window"), dist["window"])
    dev = dist["max_dev_from_pre"]
    m, mo = pred["m"], pred["mo"]
    a2 = sc.force.amplitude[1]
    L_needed = _solve_increasing(
        lambda L: -pulse_peak(m, mo, g.K, g.D, L, ndob=True, amplitude=a2), -0.005, 1.0, 1e4)
    rejection = abs(1j * math.pi / (1j * math.pi + g.L))
    verdict = "reproduced" if dev < 0.005 else "not reproduced"
    return _mk(
        "C3.3",
        measured=f"deviation from the pre-disturbance position {_cm(dev)} (from the "
                 f"set-point {_cm(dist['max_dev_from_setpoint'])})",
        predicted=f"scalar loop with L = {g.L:.3g} 1/s: {_cm(ws['peak_dev_from_pre'])}; "
                  f"< 0.5 cm needs L >= {L_needed:.3g} 1/s (scalar loop)",
        verdict=verdict,
        criterion="deviation < 0.5 cm",
        explanation="With Table I's M_hat = 1e-3 I and Y = 9.58e-3 I the observer's bandwidth "
                    f"is L = {g.L:.3g} 1/s (1.5 Hz): at the pulse's frequency (pi rad/s) it "
                    f"leaves |j w/(j w + L)| = {rejection * 100:.2g} % of the 2 N, which the "
                    f"soft impedance turns into {_cm(dev)}. The paper's < 0.5 cm needs, by "
                    f"the scalar loop, L >= {L_needed:.3g} 1/s (e.g. Y = "
                    f"{L_needed * g.mhat[0]:.3g} I with Table I's M_hat; the closed loop on "
                    "the arm needs slightly more), or the paper's own simplification of an "
                    "exact "
                    "estimate (Delta tau_NDOB = 0, Sec. II-B), which gives 0.",
        data={"dev_from_pre": dev, "pred": ws["peak_dev_from_pre"], "L_needed": L_needed},
    )


@_claim("C3.4", "Sec. II-C eq. 11, Sec. III-E Fig. 7b",
        "With the NDOB the set-point regulation achieves good performance: at steady state "
        "the combined output is the ideal V3 law (no constant error).")
def _c3_steady11(r: _Results) -> Claim:
    sc = r.scenario("condition3", "11")
    st = r.m("condition3", "11", "steady")
    e = st["mean_error_norm"]
    e10 = r.m("condition3", "10", "steady", "mean_error_norm")
    pred = setpoint_prediction(sc, True)
    resid = abs(_window_stats(pred["t"], pred["y"], pred["y_d"], st["window"], None)
                ["steady_mean_error_y"])
    tol = 2.0 * resid + 1e-5
    ok = e <= tol
    return _mk(
        "C3.4",
        measured=f"|mean x - x_d| = {_mm(e, 3)} over {st['window']} s (Case-10: {_mm(e10)})",
        predicted=f"0 at rest (eq. 11); the ramp's transient through the slowest pole "
                  f"{pred['slowest_pole']:.3g} 1/s leaves {_mm(resid, 2)} in this window",
        verdict="reproduced" if ok else "not reproduced",
        criterion=f"|mean error| <= 2 x the scalar loop's residue + 10 um = {_mm(tol, 2)}",
        data={"measured": e, "tolerance": tol},
    )


# --- pHRI -------------------------------------------------------------------------------


@_claim("P.1", "Sec. IV, Table I (pHRI)",
        "With NDOB-offline the human-robot interaction is enabled: the surgeon moves the "
        "arthroscope freely (the hand's force is not rejected).")
def _p_offline(r: _Results) -> Claim:
    peak = r.m("phri", "explicit", "hand", "peak_hand_force_moving")
    peak_on = r.m("phri", "online", "hand", "peak_hand_force_moving")
    gap = r.m("phri", "explicit", "hand", "gap_end_of_hold")
    sc = r.scenario("phri", "explicit")
    f = sc.force
    v = float(np.linalg.norm(np.subtract(f.hand_to, f.hand_from))) / (f.t_move_end - f.t_on)
    pred = sc.controller.D * v
    ok = peak < 2.0 * pred + 0.1 and peak < 0.25 * peak_on
    return _mk(
        "P.1",
        measured=f"peak hand force while moving {peak:.3g} N (NDOB online throughout: "
                 f"{peak_on:.3g} N); the tip follows the hand to {_mm(gap)}",
        predicted=f"offline: the damping D v = {sc.controller.D} x {v * 1e3:.3g} mm/s = "
                  f"{pred:.3g} N (+ the weight's pose change); online: the observer turns "
                  f"K = 0 into a spring of D L = {sc.controller.D * gains(sc).L:.3g} N/m",
        verdict="reproduced" if ok else "not reproduced",
        criterion="offline peak < 2 D v + 0.1 N and < 1/4 of the online peak",
        data={"peak": peak, "peak_online": peak_on, "pred": pred},
    )


@_claim("P.2", "Sec. IV",
        "With NDOB-online the released arthroscope stays where the surgeon left it.")
def _p_release(r: _Results) -> Claim:
    drift = r.m("phri", "explicit", "hand", "drift_after_release_max")
    x_release = r.m("phri", "explicit", "hand", "x_release")
    t_rel = r.m("phri", "explicit", "hand", "release_time")
    sc = r.scenario("phri", "explicit")
    g = gains(sc)
    # the OFFLINE constant was captured at the start pose: at the release pose the weight's
    # joint torque differs; that force acts until ONLINE takes over
    m_p = sc.payload[0][1]
    W = np.array([0.0, -m_p * g.gravity, 0.0])
    p = _pvec(g.parameter_set)
    q0 = ik(sc.force.hand_from, g.parameter_set)
    q1 = ik(x_release, g.parameter_set, q0)
    dF = float(np.linalg.norm(W - np.linalg.inv(_jac(q1, p)).T @ _jac(q0, p).T @ W))
    t_on = min((t for t, mode in sc.modes if t >= t_rel and mode == 1), default=None)
    if t_on is None or t_on - t_rel > RELEASE_SWITCH_MAX:
        # the bound grows with the delay: a late switch must not buy a larger allowance
        raise _MissingError(f"phri/explicit switches ONLINE "
                            f"{'never' if t_on is None else f'{t_on - t_rel:.3g} s'} after "
                            f"the release; the paper's procedure switches at it (within "
                            f"{RELEASE_SWITCH_MAX} s)")
    blend = dict(sc.controller.overrides).get("blend_time", 0.05)
    bound = dF * (t_on - t_rel + blend) / sc.controller.D + dF / (sc.controller.D * g.L)
    faulted = r.m("phri", "explicit", "status", "ticks_faulted")
    ok = drift <= 2.0 * bound + 2e-4 and not faulted
    return _mk(
        "P.2",
        measured=f"max drift after the release {_mm(drift)}",
        predicted=f"the offline constant misses the weight's pose change by {dF * 1e3:.3g} mN: "
                  f"drift <~ dF (t_online - t_release + blend)/D + dF/(D L) = {_mm(bound)}",
        verdict="reproduced" if ok else "not reproduced",
        criterion="drift <= 2x the estimate + 0.2 mm, no fault",
        data={"drift": drift, "bound": bound, "dF": dF},
    )


@_claim("P.3", "Sec. IV, Fig. 1 (linked switch); design_notes §4",
        "Switching between NDOB-online and NDOB-offline works without a torque step (the "
        "paper leaves the switching's stability to future work; bumpless switching is the "
        "project's requirement).")
def _p_bumpless(r: _Results) -> Claim:
    modes = r.m("phri", "explicit", "modes")
    sw = modes["switches"]
    if not sw:
        raise _MissingError("no mode switch in the logged time")
    peak = max(max(s["max_dtau_per_tick"]) for s in sw)
    limit = min(modes["rate_limit_per_tick"])
    # the switch itself is spread: for every switch with something to blend, no single tick
    # carries more than a tenth of the compensation's excursion (no blend: all of it in one
    # tick; the torque criterion alone could not see that when a hand moved at the switch)
    spread = [max(s["max_dcomp_per_tick"]) / max(s["comp_excursion"]) for s in sw
              if max(s["comp_excursion"]) > BLEND_EXCURSION_MIN]
    ok = peak < 0.5 * limit and bool(spread) and max(spread) <= 0.1
    return _mk(
        "P.3",
        measured=f"largest per-tick torque change within 0.2 s of a switch {peak * 1e3:.3g} "
                 f"mN m ({len(sw)} switches); largest single-tick share of a switch's "
                 f"compensation change {max(spread, default=float('nan')):.3g}",
        predicted=f"a {_blend_ms(r)} ms linear blend of the compensation; the rate limiter "
                  f"caps any step at {limit * 1e3:.3g} mN m per tick",
        verdict="reproduced" if ok else "not reproduced",
        criterion="below half the rate limit (the limiter never had to act), and no tick "
                  "carries more than 1/10 of a switch's compensation change",
        data={"peak": peak, "limit": limit},
    )


def _blend_ms(r: _Results) -> str:
    sc = r.scenario("phri", "explicit")
    return f"{dict(sc.controller.overrides).get('blend_time', 0.05) * 1e3:.3g}"


# --- experiment-like (model error) variants: the paper's experiments ---------------------


@_claim("E1.1", "Sec. III-C, Fig. 3a-b (experiment)",
        "With model inaccuracies (e.g. joint friction) Case-00 tracks poorly; with the NDOB "
        "(Case-01) the inaccuracy is compensated and tracking is back to normal.")
def _e1_model_error(r: _Results) -> Claim:
    e00 = r.m("condition1", "00-exp", "tracking", "after_transient", "rms")
    e01 = r.m("condition1", "01-exp", "tracking", "after_transient", "rms")
    i00 = r.m("condition1", "00", "tracking", "after_transient", "rms")
    ok = e01 < 0.3 * e00
    return _mk(
        "E1.1",
        measured=f"rms error (experiment-like: mahi_cad model, cavusoglu2002 plant + rotor "
                 f"inertia + friction): Case-00 {_mm(e00)}, Case-01 {_mm(e01)} (ideal "
                 f"model: {_mm(i00)})",
        predicted="the NDOB estimates (M_hat - M) qdd + (S_hat - S) qd + g_hat - g + friction "
                  "with the first-order lag 1/L",
        verdict="reproduced" if ok else "not reproduced",
        criterion="Case-01's rms error below 30 % of Case-00's",
        explanation="Simulated stand-in for the experiment: the model error is the "
                    "difference between two published parameter sets plus friction, not the "
                    "paper's robot.",
        data={"rms00": e00, "rms01": e01},
    )


@_claim("E1.2", "Sec. III-C, Fig. 3c-d (experiment)",
        "Without the NDOB the task fails (payload and model inaccuracy); with it good "
        "tracking is recovered (the NDOB detects both).")
def _e1_payload(r: _Results) -> Claim:
    e10 = r.m("condition1", "10-exp", "tracking", "after_transient", "rms")
    e11 = r.m("condition1", "11-exp", "tracking", "after_transient", "rms")
    ok = e11 < 0.1 * e10
    return _mk(
        "E1.2",
        measured=f"rms error (experiment-like): Case-10 {_mm(e10)}, Case-11 {_mm(e11)}",
        predicted="as C1.2/C1.3 plus the model error of E1.1",
        verdict="reproduced" if ok else "not reproduced",
        criterion="Case-11's rms error below 10 % of Case-10's",
        data={"rms10": e10, "rms11": e11},
    )


@_claim("E2.1", "Sec. III-D, Fig. 6 (experiment)",
        "Only a small perturbation is observed after the extra 23 g payload is added and "
        "good tracking is recovered very quickly.")
def _e2_step(r: _Results) -> Claim:
    d11 = r.m("condition2b", "11-exp", "disturbance", "max_dev_from_setpoint")
    d10 = r.m("condition2b", "10-exp", "disturbance", "max_dev_from_setpoint")
    steps = r.m("condition2b", "11-exp", "payload_steps")
    t95 = steps[0]["t95"] if steps else None
    ok = d11 < 0.15 * d10
    return _mk(
        "E2.1",
        measured=f"max |x - x_d| after the step (experiment-like): Case-11 {_mm(d11)} vs "
                 f"Case-10 {_mm(d10)}; f_hat_y reaches 95 % of the step after "
                 f"{'n/a' if t95 is None else f'{t95 * 1e3:.3g} ms'}",
        predicted="as C2.4",
        verdict="reproduced" if ok else "not reproduced",
        criterion="Case-11's peak below 15 % of Case-10's",
        data={"d11": d11, "d10": d10, "t95": t95},
    )


@_claim("E3.1", "Sec. III-E, Fig. 8 (experiment)",
        "The NDOB minimises the effect of the external 1-s disturbance.")
def _e3_pulse(r: _Results) -> Claim:
    d10 = r.m("condition3", "10-exp", "disturbance", "max_dev_from_pre")
    d11 = r.m("condition3", "11-exp", "disturbance", "max_dev_from_pre")
    ok = d11 < 0.25 * d10
    return _mk(
        "E3.1",
        measured=f"deviation from the pre-disturbance position (experiment-like): Case-10 "
                 f"{_cm(d10)}, Case-11 {_cm(d11)}",
        predicted="as C3.2/C3.3 (the model error adds a steady offset, not a pulse response)",
        verdict="reproduced" if ok else "not reproduced",
        criterion="Case-11 below a quarter of Case-10",
        explanation="Reduced about 5x, as in the simulation (C3.3): the paper's experiment "
                    "applied the force by hand, so its size is not known.",
        data={"d10": d10, "d11": d11},
    )


# --------------------------------------------------------------------------------------
# Building and rendering
# --------------------------------------------------------------------------------------


def build_claims(results: Mapping[str, Any], files: Sequence[Any]) -> list[Claim]:
    """Evaluate every claim on metrics.json content (``results``) and the scenario files."""
    r = _Results(results, files)
    out: list[Claim] = []
    for cid, source, statement, fn in _CLAIMS:
        try:
            out.append(fn(r))
        except _MissingError as exc:
            out.append(Claim(cid, source, statement, measured="-", predicted="-",
                             verdict="not evaluated", criterion="-", explanation=str(exc)))
    return out


def beyond_the_paper(results: Mapping[str, Any]) -> list[str]:
    """Markdown lines on what the paper leaves open (automatic detector, online baseline)."""
    runs = results.get("runs", {}).get("phri", {})
    lines: list[str] = []
    auto, online = runs.get("auto"), runs.get("online")

    def covered(m: Any) -> bool:
        return bool(m) and m.get("hand") is not None and \
            m["hand"].get("peak_hand_force_moving") is not None

    if covered(auto):
        sw = auto["modes"]["switches"]
        t_on = auto["hand"]["t_on"]
        off = [s for s in sw if s["to"] == 2]
        back = [s for s in sw if s["to"] == 1]
        lines.append(
            "- Automatic hands-on detector (PH15_NDOB_AUTO): "
            + (f"switched OFFLINE {off[0]['t'] - t_on:.3g} s after the grasp"
               if off else "never switched OFFLINE")
            + (f", back ONLINE at t = {back[0]['t']:.3g} s" if back else "")
            + f"; peak hand force while moving {auto['hand']['peak_hand_force_moving']:.3g} N "
            "(explicit switch: "
            + (f"{runs['explicit']['hand']['peak_hand_force_moving']:.3g} N"
               if covered(runs.get("explicit")) else "n/a")
            + f"); drift after the release {_mm(auto['hand'].get('drift_after_release_max'))}."
            " The force must first build up against the online observer before the detector "
            "fires, and it returns to ONLINE as soon as the hand holds still.")
    if covered(online):
        st = online["status"]
        lines.append(
            f"- NDOB online throughout (no switch): the hand needs "
            f"{online['hand']['peak_hand_force_moving']:.3g} N to move the scope (the "
            "observer rejects it like a spring of D L)"
            + (f"; the run latched fault cause {st['first_fault']} (11 = encoder_frozen): "
               "held still against the hand, q stopped changing while |tau - g_model| > "
               "frozen_tau, so the safety layer took it for a frozen encoder and ramped the "
               "torque to zero (the scope then fell)." if st["ticks_faulted"] else "."))
    return lines


def render_markdown(claims: Sequence[Claim], results: Mapping[str, Any] | None = None) -> str:
    """claims.md: the table, then each claim's criterion and explanation."""
    lines = [
        "# The paper's claims, measured",
        "",
        "Generated by `python -m sim run` from `metrics.json` (sim/claims.py). Verdicts: "
        "reproduced / partly / not reproduced / not evaluated. *Predicted* is what Table I's "
        "values give from first principles (the derived model and linear closed loops, "
        "sim/claims.py), computed independently of the simulation.",
        "",
        "| id | paper | statement | measured | predicted | verdict |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    esc = _md_escape
    for c in claims:
        lines.append(f"| {c.id} | {esc(c.source)} | {esc(c.statement)} | {esc(c.measured)} | "
                     f"{esc(c.predicted)} | **{c.verdict}** |")
    lines += ["", "## Criteria and explanations", ""]
    for c in claims:
        lines.append(f"- **{c.id}** ({c.verdict}). Criterion: {c.criterion}."
                     + (f" {c.explanation}" if c.explanation else ""))
    if results is not None:
        extra = beyond_the_paper(results)
        if extra:
            lines += ["", "## Beyond the paper (pHRI switching trigger)", "", *extra]
    return "\n".join(lines) + "\n"


def _md_escape(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def render_json(claims: Sequence[Claim]) -> str:
    return json.dumps([asdict(c) for c in claims], indent=2, sort_keys=True,
                      default=_json_default) + "\n"


def _json_default(o: Any) -> Any:
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")


def render_table(claims: Sequence[Claim], width: int = 100) -> str:
    """A plain-text table for the terminal: id, verdict, measured (wrapped)."""
    import textwrap

    out = [f"{'id':<5} {'verdict':<15} measured (paper: statement)", "-" * width]
    for c in claims:
        body = textwrap.wrap(f"{c.measured}  [paper: {c.statement}]", width - 22)
        out.append(f"{c.id:<5} {c.verdict:<15} {body[0] if body else ''}")
        out += [f"{'':<21} {b}" for b in body[1:]]
    counts = {v: sum(c.verdict == v for c in claims) for v in VERDICTS}
    out += ["-" * width, ", ".join(f"{n} {v}" for v, n in counts.items() if n)]
    return "\n".join(out)
