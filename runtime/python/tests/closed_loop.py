"""A small closed-loop simulator: rigid-body plant + sensor model + a ph15rt Controller.

Plant (design_notes.md §2, eq. 1): M(q) q̈ + S(q, q̇) q̇ + g(q) = τ + Jᵀ F_ext, with the model
terms from a generated C ``*_dynamics_eval`` kernel evaluated at the plant's TRUE lumped
parameters (which may differ from the controller's p_model, e.g. by a tip payload).
Integration: classical RK4 with the torque held over each servo interval (zero-order
hold, as the amplifiers do) and F_ext held in Cartesian space (J is re-evaluated in every
stage); ``substeps`` RK4 steps per controller tick.

The kernel is passed in (a ctypes function with the generated signature
``int f(const double q[3], const double qd[3], const double pi[NPI], double x[3],
double J[9], double Jdot[9], double M[9], double S[9], double g[3])``, e.g.
``derive.cmodel.load().functions["dynamics"].fn``), so this module depends on nothing
but numpy and ctypes.
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ph15rt.binding import Controller, Status

__all__ = ["Log", "Plant", "quantise", "simulate"]


class Plant:
    """The rigid-body PHANToM as a plant, integrated with RK4 (see the module docstring)."""

    def __init__(self, dynamics_eval: Any, pi: ArrayLike, q0: ArrayLike,
                 qd0: ArrayLike | None = None, substeps: int = 1) -> None:
        self._fn = dynamics_eval
        self._pi = np.ascontiguousarray(pi, dtype=np.float64).ravel()
        self._bq = np.zeros(3)
        self._bqd = np.zeros(3)
        self._x = np.zeros(3)
        self._J = np.zeros(9)
        self._Jd = np.zeros(9)
        self._M = np.zeros(9)
        self._S = np.zeros(9)
        self._g = np.zeros(3)
        self._ptrs = [
            a.ctypes.data_as(ctypes.c_void_p)
            for a in (self._bq, self._bqd, self._pi, self._x, self._J, self._Jd, self._M,
                      self._S, self._g)
        ]
        self.q = np.array(q0, dtype=np.float64).ravel()
        self.qd = np.zeros(3) if qd0 is None else np.array(qd0, dtype=np.float64).ravel()
        self.substeps = int(substeps)
        self.t = 0.0
        self.evaluations = 0

    def set_pi(self, pi: ArrayLike) -> None:
        """Change the plant's lumped parameters (e.g. a payload attached) from now on."""
        self._pi[:] = np.asarray(pi, dtype=np.float64).ravel()

    def terms(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, ...]:
        """(x, J, Jdot, M, S, g) at (q, qd) with the plant's parameters (copies)."""
        self._eval(q, qd)
        return (self._x.copy(), self._J.reshape(3, 3).copy(), self._Jd.reshape(3, 3).copy(),
                self._M.reshape(3, 3).copy(), self._S.reshape(3, 3).copy(), self._g.copy())

    def _eval(self, q: np.ndarray, qd: np.ndarray) -> None:
        self._bq[:] = q
        self._bqd[:] = qd
        st = self._fn(*self._ptrs)
        self.evaluations += 1
        if st != 0:
            raise RuntimeError(f"dynamics kernel returned {st}")

    def accel(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
              f_ext: np.ndarray | None) -> np.ndarray:
        """q̈ = M⁻¹ (τ + Jᵀ F_ext − S q̇ − g)."""
        self._eval(q, qd)
        rhs = tau - self._S.reshape(3, 3) @ qd - self._g
        if f_ext is not None:
            rhs = rhs + self._J.reshape(3, 3).T @ f_ext
        return np.linalg.solve(self._M.reshape(3, 3), rhs)

    def advance(self, tau: ArrayLike, dt: float, f_ext: ArrayLike | None = None) -> None:
        """Integrate over dt with τ (and F_ext) held constant."""
        tau = np.asarray(tau, dtype=np.float64)
        f = None if f_ext is None else np.asarray(f_ext, dtype=np.float64)
        h = dt / self.substeps
        q, qd = self.q, self.qd
        for _ in range(self.substeps):
            k1v = self.accel(q, qd, tau, f)
            k1q = qd
            k2q = qd + 0.5 * h * k1v
            k2v = self.accel(q + 0.5 * h * k1q, k2q, tau, f)
            k3q = qd + 0.5 * h * k2v
            k3v = self.accel(q + 0.5 * h * k2q, k3q, tau, f)
            k4q = qd + h * k3v
            k4v = self.accel(q + h * k3q, k4q, tau, f)
            q = q + (h / 6.0) * (k1q + 2.0 * k2q + 2.0 * k3q + k4q)
            qd = qd + (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
        self.q, self.qd = q, qd
        self.t += dt

    def tip(self) -> np.ndarray:
        """x(q) of the plant now."""
        self._eval(self.q, self.qd)
        return self._x.copy()


def quantise(q: ArrayLike, resolution: ArrayLike, counts: ArrayLike | None = None) -> np.ndarray:
    """Encoder reading: q rounded to whole counts of ``resolution`` (+ integer ``counts``)."""
    res = np.asarray(resolution, dtype=np.float64)
    n = np.round(np.asarray(q, dtype=np.float64) / res)
    if counts is not None:
        n = n + np.asarray(counts)
    return n * res


#: Output fields logged by :func:`simulate` (arrays of shape (n, 3) or (n,)).
LOG_FIELDS = ("tau", "tau_imp", "tau_ndob", "tau_comp", "f_hat", "x", "xd", "x_d", "qd",
              "det_J", "flags", "ndob_mode", "time")


@dataclass
class Log:
    """What :func:`simulate` recorded, one row per controller tick."""

    t: np.ndarray  # plant time at the sample [s]
    q: np.ndarray  # true joint angles at the sample
    qd: np.ndarray  # true joint velocities at the sample
    q_meas: np.ndarray  # what the controller received
    status: np.ndarray
    out: dict[str, np.ndarray] = field(default_factory=dict)
    u_prev: np.ndarray | None = None  # observer input after the step (state.u_prev)


def simulate(ctrl: Controller, plant: Plant, steps: int, dt: float = 1e-3, *,
             host_qd: bool = True,
             sensor: Callable[[int, np.ndarray], np.ndarray] | None = None,
             force: Callable[[float], ArrayLike | None] | None = None,
             reference: Callable[[float], tuple[ArrayLike, ArrayLike, ArrayLike]] | None = None,
             on_tick: Callable[[int, float, Controller], None] | None = None,
             log_u: bool = False, first_id: int | None = None) -> Log:
    """Run ``steps`` servo ticks: sample, ph15 step, apply the torque (ZOH) for dt.

    The controller must have been reset (the first step uses sample id last + 1). At tick k
    (time t = plant.t): ``on_tick(k, t, ctrl)`` runs first (mode switches), the sensor turns
    the true q into the reading (default: exact), ``reference(t)`` gives (x_d, xd_d, xdd_d)
    for PH15_REF_INPUT, ``force(t)`` the tip force held over the interval. host_qd: pass the
    true q̇ as the host velocity (qd_valid = 1); else the controller filters q.
    """
    n = int(steps)
    log = Log(t=np.zeros(n), q=np.zeros((n, 3)), qd=np.zeros((n, 3)), q_meas=np.zeros((n, 3)),
              status=np.zeros(n, dtype=np.int32))
    outs = {name: [] for name in LOG_FIELDS}
    u_log = np.zeros((n, 3)) if log_u else None
    sid = ctrl.last_sample_id if first_id is None else first_id - 1
    if sid is None:
        raise RuntimeError("reset the controller before simulate()")
    tau = np.zeros(3)
    for k in range(n):
        t = plant.t
        if on_tick is not None:
            on_tick(k, t, ctrl)
        qm = plant.q if sensor is None else sensor(k, plant.q)
        ref = (None, None, None) if reference is None else reference(t)
        sid += 1
        st, out = ctrl.step(qm, dt, sample_id=sid, qd=plant.qd if host_qd else None,
                            x_d=ref[0], xd_d=ref[1], xdd_d=ref[2])
        log.t[k] = t
        log.q[k] = plant.q
        log.qd[k] = plant.qd
        log.q_meas[k] = qm
        log.status[k] = st
        for name in LOG_FIELDS:
            outs[name].append(out[name])
        if u_log is not None:
            u_log[k] = np.ctypeslib.as_array(ctrl.state.u_prev)
        if st != Status.OK and st != Status.REJECTED and st != Status.FAULTED:
            raise RuntimeError(f"unexpected status {st}")
        tau = np.asarray(out["tau"], dtype=np.float64)
        f = None if force is None else force(t)
        plant.advance(tau, dt, f)
    log.out = {name: np.array(v) for name, v in outs.items()}
    log.u_prev = u_log
    return log
