"""Reference implementations of the paper's impedance laws (eqs. 3, 5, 6) and NDOB (eqs. 7, 8).

Two independent transcriptions of the same equations, written directly from the paper
(``seed/impedance_ndob_paper.md`` §II.A–II.C) as read by ``reference/design_notes.md`` §2–§3:

* **numeric** (numpy, float64): ``impedance_v1``, ``impedance_v2``, ``impedance_v3``,
  ``ndob_gain``, ``ndob_p``, ``ndob_zdot``, ``ndob_output``, ``ndob_disturbance``,
  ``ndob_eq7``, ``combined_command``. Every J^-1 product is a linear solve
  (``np.linalg.solve``), never an explicit inverse. These are the independent Python
  reference for the C runtime's laws.
* **symbolic** (SymPy): the same names with a ``_sym`` suffix. J^-1 (and M̂^-1 in the NDOB
  gain) is an explicit argument so that a proof can pass ``adj(J) * w`` with a placeholder
  ``w`` for 1/det J and stay in exact polynomial algebra; it defaults to adj(J)/det(J).

Every function takes the model terms as arguments (M, S, g, J, J̇ evaluated at the current
state, or their estimates M̂, Ŝ, ĝ), so it works with any model: the SymPy model, its
lambdified form ``verify.support.numeric_model()``, the generated C, or test matrices.

Notation (SI units): q̇ joint velocity; x, ẋ = J q̇ actual tip position and velocity;
x_d, ẋ_d, ẍ_d desired tip position, velocity and acceleration; K = K_m, D = D_m the
stiffness and damping matrices of the impedance model. The actual Cartesian velocity is
always formed as ẋ = J q̇ inside the laws (no Cartesian velocity is measured).
"""

from __future__ import annotations

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

__all__ = [
    "FloatArray",
    "combined_command",
    "combined_command_sym",
    "impedance_v1",
    "impedance_v1_sym",
    "impedance_v2",
    "impedance_v2_sym",
    "impedance_v3",
    "impedance_v3_sym",
    "ndob_disturbance",
    "ndob_disturbance_sym",
    "ndob_eq7",
    "ndob_eq7_sym",
    "ndob_gain",
    "ndob_gain_sym",
    "ndob_output",
    "ndob_output_sym",
    "ndob_p",
    "ndob_p_sym",
    "ndob_zdot",
    "ndob_zdot_sym",
]


# --------------------------------------------------------------------------------------
# Numeric (numpy)
# --------------------------------------------------------------------------------------


def _vec(a: ArrayLike) -> FloatArray:
    return np.asarray(a, dtype=np.float64).reshape(-1)


def _mat(a: ArrayLike, n: int) -> FloatArray:
    return np.asarray(a, dtype=np.float64).reshape(n, n)


def _pd_numeric(J: FloatArray, qd: FloatArray, x: FloatArray, x_d: FloatArray,
                xd_d: FloatArray, K: FloatArray, D: FloatArray) -> FloatArray:
    """Jᵀ[D(ẋ_d − ẋ) + K(x_d − x)] with ẋ = J q̇ (the PD term of eqs. 3 and 5)."""
    xd = J @ qd
    return J.T @ (D @ (xd_d - xd) + K @ (x_d - x))


def impedance_v1(M: ArrayLike, S: ArrayLike, g: ArrayLike, J: ArrayLike, Jdot: ArrayLike,
                 qd: ArrayLike, x: ArrayLike, x_d: ArrayLike, xd_d: ArrayLike,
                 xdd_d: ArrayLike, K: ArrayLike, D: ArrayLike) -> FloatArray:
    """Impedance law V1, eq. (3).

    τ_imp = M J⁻¹(ẍ_d − J̇ q̇) + S q̇ + g + Jᵀ[D(ẋ_d − ẋ) + K(x_d − x)],  ẋ = J q̇.

    Pass M̂, Ŝ, ĝ instead of M, S, g for the law the controller can actually evaluate
    (τ̂_imp of eqs. 9–11). J must be square and invertible (np.linalg.solve raises
    ``LinAlgError`` on an exactly singular J; near-singular poses are the caller's concern).
    """
    n = len(_vec(qd))
    M, S, J, Jdot = (_mat(a, n) for a in (M, S, J, Jdot))
    K, D = _mat(K, n), _mat(D, n)
    g, qd, x, x_d, xd_d, xdd_d = (_vec(a) for a in (g, qd, x, x_d, xd_d, xdd_d))
    qdd_ref = np.linalg.solve(J, xdd_d - Jdot @ qd)
    return M @ qdd_ref + S @ qd + g + _pd_numeric(J, qd, x, x_d, xd_d, K, D)


def impedance_v2(M: ArrayLike, S: ArrayLike, g: ArrayLike, J: ArrayLike, Jdot: ArrayLike,
                 qd: ArrayLike, x: ArrayLike, x_d: ArrayLike, xd_d: ArrayLike,
                 xdd_d: ArrayLike, K: ArrayLike, D: ArrayLike) -> FloatArray:
    """Impedance law V2, eq. (5).

    τ_imp = M J⁻¹(ẍ_d − J̇ J⁻¹ ẋ_d) + S J⁻¹ ẋ_d + g + Jᵀ[D(ẋ_d − ẋ) + K(x_d − x)],  ẋ = J q̇;
    equivalently M q̈_d + S q̇_d + g + PD with q̇_d = J⁻¹ ẋ_d, q̈_d = J⁻¹(ẍ_d − J̇ q̇_d)
    (design_notes §3). S = S(q, q̇) is evaluated at the *actual* q̇, as in eq. (5).
    """
    n = len(_vec(qd))
    M, S, J, Jdot = (_mat(a, n) for a in (M, S, J, Jdot))
    K, D = _mat(K, n), _mat(D, n)
    g, qd, x, x_d, xd_d, xdd_d = (_vec(a) for a in (g, qd, x, x_d, xd_d, xdd_d))
    qd_d = np.linalg.solve(J, xd_d)
    qdd_d = np.linalg.solve(J, xdd_d - Jdot @ qd_d)
    return M @ qdd_d + S @ qd_d + g + _pd_numeric(J, qd, x, x_d, xd_d, K, D)


def impedance_v3(g: ArrayLike, J: ArrayLike, qd: ArrayLike, x: ArrayLike, x_d: ArrayLike,
                 K: ArrayLike, D: ArrayLike) -> FloatArray:
    """Impedance law V3, eq. (6): task-space PD with gravity compensation (set-point).

    τ_imp = Jᵀ[K(x_d − x) − D ẋ] + g,  ẋ = J q̇.  (Eq. 5 with ẋ_d = ẍ_d = 0.)
    """
    n = len(_vec(qd))
    J, K, D = _mat(J, n), _mat(K, n), _mat(D, n)
    g, qd, x, x_d = (_vec(a) for a in (g, qd, x, x_d))
    return J.T @ (K @ (x_d - x) - D @ (J @ qd)) + g


def ndob_gain(Y: ArrayLike, Mhat: ArrayLike) -> FloatArray:
    """Observer gain of eq. (8), first line: L = Y M̂⁻¹ (computed as a solve, Lᵀ = M̂⁻ᵀ Yᵀ).

    M̂ here is the observer's own constant nominal inertia (Table I: 1e-3·I; design_notes §2),
    which need not equal the M̂(q) the impedance law uses.
    """
    Y = np.asarray(Y, dtype=np.float64)
    Mhat = np.asarray(Mhat, dtype=np.float64)
    return np.linalg.solve(Mhat.T, Y.T).T


def ndob_p(Y: ArrayLike, qd: ArrayLike) -> FloatArray:
    """Auxiliary vector of eq. (8), second line: p = Y q̇."""
    return np.asarray(Y, dtype=np.float64) @ _vec(qd)


def ndob_zdot(L: ArrayLike, z: ArrayLike, Shat: ArrayLike, ghat: ArrayLike, tau: ArrayLike,
              qd: ArrayLike, p: ArrayLike) -> FloatArray:
    """Observer state derivative, eq. (8), third line: ż = −L z + L(Ŝ q̇ + ĝ − τ − p).

    τ is the torque actually applied to the robot (after saturation; design_notes §2).
    """
    L = np.asarray(L, dtype=np.float64)
    Shat = np.asarray(Shat, dtype=np.float64)
    z, ghat, tau, qd, p = (_vec(a) for a in (z, ghat, tau, qd, p))
    return -L @ z + L @ (Shat @ qd + ghat - tau - p)


def ndob_output(z: ArrayLike, p: ArrayLike) -> FloatArray:
    """Observer output, eq. (8), fourth line: τ_NDOB = z + p."""
    return _vec(z) + _vec(p)


def ndob_disturbance(Mhat: ArrayLike, Shat: ArrayLike, ghat: ArrayLike, tau: ArrayLike,
                     qd: ArrayLike, qdd: ArrayLike) -> FloatArray:
    """The quantity the NDOB estimates (design_notes §2): τ_d = M̂ q̈ + Ŝ q̇ + ĝ − τ.

    It is the τ_d in M̂ q̈ + Ŝ q̇ + ĝ = τ + τ_d, with M̂ the observer's inertia. The
    observer output τ_NDOB = z + p of eq. (8) tracks it through a first-order lag
    d/dt τ_NDOB = L(τ_d − τ_NDOB) (for constant Y and M̂); with the assumption of the paper
    (Δτ_NDOB = 0, §II.B) τ_NDOB = τ_d.
    """
    Mhat = np.asarray(Mhat, dtype=np.float64)
    Shat = np.asarray(Shat, dtype=np.float64)
    ghat, tau, qd, qdd = (_vec(a) for a in (ghat, tau, qd, qdd))
    return Mhat @ qdd + Shat @ qd + ghat - tau


def ndob_eq7(M: ArrayLike, S: ArrayLike, g: ArrayLike, Mhat: ArrayLike, Shat: ArrayLike,
             ghat: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> FloatArray:
    """Steady NDOB estimate without external force, eq. (7): τ_NDOB = −ΔM q̈ − ΔS q̇ − Δg.

    ΔM = M − M̂, ΔS = S − Ŝ, Δg = g − ĝ. This equals ``ndob_disturbance`` when the plant
    obeys eq. (1) with F_ext = 0, i.e. τ = M q̈ + S q̇ + g.
    """
    M, S, Mhat, Shat = (np.asarray(a, dtype=np.float64) for a in (M, S, Mhat, Shat))
    g, ghat, qd, qdd = (_vec(a) for a in (g, ghat, qd, qdd))
    return -((M - Mhat) @ qdd + (S - Shat) @ qd + (g - ghat))


def combined_command(tau_imp_hat: ArrayLike, tau_ndob: ArrayLike) -> FloatArray:
    """Applied command of Fig. 1 (before saturation): τ = τ̂_imp − τ_NDOB."""
    return _vec(tau_imp_hat) - _vec(tau_ndob)


# --------------------------------------------------------------------------------------
# Symbolic (SymPy)
# --------------------------------------------------------------------------------------


def _inverse(A: sp.Matrix, A_inv: sp.Matrix | None) -> sp.Matrix:
    """The given inverse, or adj(A)/det(A) (never ``simplify``)."""
    return A.adjugate() / A.det() if A_inv is None else A_inv


def _pd_sym(J: sp.Matrix, qd: sp.Matrix, x: sp.Matrix, x_d: sp.Matrix, xd_d: sp.Matrix,
            K: sp.Matrix, D: sp.Matrix) -> sp.Matrix:
    """Jᵀ[D(ẋ_d − ẋ) + K(x_d − x)] with ẋ = J q̇."""
    return J.T * (D * (xd_d - J * qd) + K * (x_d - x))


def impedance_v1_sym(M: sp.Matrix, S: sp.Matrix, g: sp.Matrix, J: sp.Matrix, Jdot: sp.Matrix,
                     qd: sp.Matrix, x: sp.Matrix, x_d: sp.Matrix, xd_d: sp.Matrix,
                     xdd_d: sp.Matrix, K: sp.Matrix, D: sp.Matrix,
                     J_inv: sp.Matrix | None = None) -> sp.Matrix:
    """Impedance law V1, eq. (3): M J⁻¹(ẍ_d − J̇ q̇) + S q̇ + g + Jᵀ[D(ẋ_d − J q̇) + K(x_d − x)]."""
    Ji = _inverse(J, J_inv)
    return M * Ji * (xdd_d - Jdot * qd) + S * qd + g + _pd_sym(J, qd, x, x_d, xd_d, K, D)


def impedance_v2_sym(M: sp.Matrix, S: sp.Matrix, g: sp.Matrix, J: sp.Matrix, Jdot: sp.Matrix,
                     qd: sp.Matrix, x: sp.Matrix, x_d: sp.Matrix, xd_d: sp.Matrix,
                     xdd_d: sp.Matrix, K: sp.Matrix, D: sp.Matrix,
                     J_inv: sp.Matrix | None = None) -> sp.Matrix:
    """Impedance law V2, eq. (5):
    M J⁻¹(ẍ_d − J̇ J⁻¹ ẋ_d) + S J⁻¹ ẋ_d + g + Jᵀ[D(ẋ_d − J q̇) + K(x_d − x)]."""
    Ji = _inverse(J, J_inv)
    return (M * Ji * (xdd_d - Jdot * Ji * xd_d) + S * Ji * xd_d + g
            + _pd_sym(J, qd, x, x_d, xd_d, K, D))


def impedance_v3_sym(g: sp.Matrix, J: sp.Matrix, qd: sp.Matrix, x: sp.Matrix, x_d: sp.Matrix,
                     K: sp.Matrix, D: sp.Matrix) -> sp.Matrix:
    """Impedance law V3, eq. (6): Jᵀ[K(x_d − x) − D J q̇] + g."""
    return J.T * (K * (x_d - x) - D * (J * qd)) + g


def ndob_gain_sym(Y: sp.Matrix, Mhat: sp.Matrix, Mhat_inv: sp.Matrix | None = None) -> sp.Matrix:
    """Observer gain, eq. (8): L = Y M̂⁻¹."""
    return Y * _inverse(Mhat, Mhat_inv)


def ndob_p_sym(Y: sp.Matrix, qd: sp.Matrix) -> sp.Matrix:
    """Auxiliary vector, eq. (8): p = Y q̇."""
    return Y * qd


def ndob_zdot_sym(L: sp.Matrix, z: sp.Matrix, Shat: sp.Matrix, ghat: sp.Matrix, tau: sp.Matrix,
                  qd: sp.Matrix, p: sp.Matrix) -> sp.Matrix:
    """Observer state derivative, eq. (8): ż = −L z + L(Ŝ q̇ + ĝ − τ − p)."""
    return -L * z + L * (Shat * qd + ghat - tau - p)


def ndob_output_sym(z: sp.Matrix, p: sp.Matrix) -> sp.Matrix:
    """Observer output, eq. (8): τ_NDOB = z + p."""
    return z + p


def ndob_disturbance_sym(Mhat: sp.Matrix, Shat: sp.Matrix, ghat: sp.Matrix, tau: sp.Matrix,
                         qd: sp.Matrix, qdd: sp.Matrix) -> sp.Matrix:
    """Estimated disturbance (design_notes §2): τ_d = M̂ q̈ + Ŝ q̇ + ĝ − τ."""
    return Mhat * qdd + Shat * qd + ghat - tau


def ndob_eq7_sym(M: sp.Matrix, S: sp.Matrix, g: sp.Matrix, Mhat: sp.Matrix, Shat: sp.Matrix,
                 ghat: sp.Matrix, qd: sp.Matrix, qdd: sp.Matrix) -> sp.Matrix:
    """Steady NDOB estimate, eq. (7): −(M − M̂) q̈ − (S − Ŝ) q̇ − (g − ĝ)."""
    return -((M - Mhat) * qdd + (S - Shat) * qd + (g - ghat))


def combined_command_sym(tau_imp_hat: sp.Matrix, tau_ndob: sp.Matrix) -> sp.Matrix:
    """Applied command of Fig. 1: τ = τ̂_imp − τ_NDOB."""
    return tau_imp_hat - tau_ndob
