"""Mechanical properties of the derived PHANToM model, machine-checked.

* symbolic (exact, generic symbolic p; normal form of ``derive.model_sympy``): M = M^T,
  Mdot - 2S skew-symmetric (SymPy model and the emitted code graph, replayed in SymPy
  with ``derive.sx_to_sympy``), S qd = Coriolis/centrifugal vector of Lagrange's equations
  computed from T alone, code-graph g = dU/dq, omega_body = composition rule;
* numeric (both parameter sets, with and without tip payload and rotor inertia):
  M positive definite on the whole joint box (grid plus a Lipschitz certificate), J and
  Jdot of the generated C against finite differences with derived error bounds, and energy
  conservation of the unforced plant integrated with the generated C dynamics.
"""

from __future__ import annotations

import ctypes
import math
import subprocess
import time
from functools import cache
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from derive import cmodel, codegen, layout
from derive import mechanism as mech
from derive import model_sympy as ms
from derive.sx_to_sympy import function_to_sympy
from verify import support

EPS = float(np.finfo(np.float64).eps)
PAYLOAD = 0.045  # kg, a tool-sized tip mass (the paper's test weights are 22 g / 23 g)

#: (set, payload [kg], rotor inertia) combinations for the numeric checks.
VARIANTS: tuple[tuple[float, bool], ...] = ((0.0, False), (PAYLOAD, False), (0.0, True),
                                            (PAYLOAD, True))
CONFIGS = [(s, m, r) for s in support.SET_NAMES for m, r in VARIANTS]
CONFIGS_SHORT = [(s, m, r) for s in support.SET_NAMES for m, r in ((0.0, False), (PAYLOAD, True))]


def _cid(cfg: tuple[str, float, bool]) -> str:
    s, m, r = cfg
    return f"{s}-payload{m:g}-{'rotor' if r else 'norotor'}"


Q = list(ms.Q)
QD = list(ms.QD)
P_SYMS = list(ms.P_SYMBOLS)


@cache
def _model() -> ms.SympyModel:
    return ms.derive_model()


@cache
def _functions() -> dict[str, ca.Function]:
    return codegen.casadi_functions()


@cache
def _cm() -> cmodel.CModel:
    return cmodel.load(codegen.DOUBLE)


def _mat9(flat: list[sp.Expr]) -> sp.Matrix:
    """Row-major 9-vector -> 3x3 matrix."""
    return sp.Matrix(3, 3, list(flat))


@cache
def _code_mass() -> sp.Matrix:
    return _mat9(function_to_sympy(_functions()["mass"], [Q, P_SYMS])[0])


@cache
def _code_coriolis() -> sp.Matrix:
    return _mat9(function_to_sympy(_functions()["coriolis"], [Q, QD, P_SYMS])[0])


def _pnum(p: np.ndarray) -> dict[sp.Symbol, sp.Float]:
    return {s: sp.Float(float(v), 30) for s, v in zip(P_SYMS, p, strict=True)}


def _terms(expr: sp.Expr, pvals: dict[sp.Symbol, sp.Float]) -> list[tuple[tuple[int, ...], float]]:
    """Normal-form terms (exponents over s1..s3, c1..c3; numeric coefficient at p)."""
    nf = ms.normal_form(expr)
    if nf == 0:
        return []
    out = []
    for exps, coeff in sp.Poly(nf, *ms.S_TRIG, *ms.C_TRIG).terms():
        out.append((exps, float(sp.sympify(coeff).xreplace(pvals))))
    return out


# --------------------------------------------------------------------------------------
# 1. M symmetric positive definite on the joint box
# --------------------------------------------------------------------------------------


@cache
def _mapped_mass(n: int) -> ca.Function:
    return _functions()["mass"].map(n)


def _mass_batch(q: np.ndarray, p: np.ndarray) -> np.ndarray:
    """M of the code graph at the columns of q (3 x N) -> (N, 3, 3)."""
    out = np.array(_mapped_mass(q.shape[1])(q, p))
    return out.T.reshape(-1, 3, 3)


@pytest.mark.parametrize("cfg", CONFIGS, ids=_cid)
def test_mass_positive_definite_on_joint_box(cfg: tuple[str, float, bool], proof) -> None:
    """M(q) of the emitted code graph is symmetric and positive definite on the whole joint box
    (smallest eigenvalue on a 200x200 (q2, q3) grid minus a Lipschitz bound on the eigenvalue
    change between grid points stays > 0; M does not depend on q1, proved symbolically and
    confirmed on a 25^3 grid)."""
    name, payload, rotor = cfg
    p = support.pvec(name, payload=payload, rotor=rotor)
    pvals = _pnum(p)
    lo, hi = support.joint_box()
    clo, chi = support.coupling_limits()

    # q1-independence and derivative bounds, from the exact normal form of the code graph.
    Mc = _code_mass()
    bound = np.zeros((3, 3, 3))  # bound[i, j, k] >= sup |dM_ij / dq_k|
    for i in range(3):
        for j in range(3):
            for exps, coeff in _terms(Mc[i, j], pvals):
                assert exps[0] == 0 and exps[3] == 0, "M depends on q1"
                for k in range(3):
                    # |d/dq_k s_k^a c_k^b| <= a + b since |s|, |c| <= 1
                    bound[i, j, k] += abs(coeff) * (exps[k] + exps[3 + k])
    lip = np.sqrt((bound**2).sum(axis=(0, 1)))  # >= sup ||dM/dq_k||_F >= sup ||dM/dq_k||_2
    assert lip[0] == 0.0

    n = 200
    g2, g3 = np.linspace(lo[1], hi[1], n), np.linspace(lo[2], hi[2], n)
    q2, q3 = np.meshgrid(g2, g3, indexing="ij")
    qgrid = np.vstack([np.zeros(n * n), q2.ravel(), q3.ravel()])
    M = _mass_batch(qgrid, p)
    asym = float(np.abs(M - M.transpose(0, 2, 1)).max())
    assert asym == 0.0
    lam = np.linalg.eigvalsh(M)
    lam_min = lam[:, 0]
    k_min = int(np.argmin(lam_min))
    coupled = (q3.ravel() - q2.ravel() >= clo) & (q3.ravel() - q2.ravel() <= chi)
    k_min_c = int(np.flatnonzero(coupled)[np.argmin(lam_min[coupled])])
    h = np.array([0.0, g2[1] - g2[0], g3[1] - g3[0]])
    # every box point is within h_k/2 of a grid point in each coordinate; Weyl's inequality:
    # |lam_min(M(q)) - lam_min(M(q'))| <= ||M(q) - M(q')||_2 <= sum_k L_k |q_k - q'_k|
    margin = float(lip @ (h / 2))
    roundoff = 16 * EPS * float(lam[:, 2].max())
    certified = float(lam_min[k_min]) - margin - roundoff
    assert lam_min.min() > 0
    assert certified > 0

    # coarse 25^3 grid including q1: M is the same at every q1, and positive definite
    m = 25
    a1, a2, a3 = np.meshgrid(*(np.linspace(lo[i], hi[i], m) for i in range(3)), indexing="ij")
    qc = np.vstack([a1.ravel(), a2.ravel(), a3.ravel()])
    Mq = _mass_batch(qc, p)
    q0 = qc.copy()
    q0[0] = 0.0
    M0 = _mass_batch(q0, p)
    dq1 = float(np.abs(Mq - M0).max())
    lam_c = float(np.linalg.eigvalsh(Mq)[:, 0].min())
    assert dq1 <= 1e-15 * float(np.abs(M0).max())
    assert lam_c > 0

    if cfg == ("cavusoglu2002", 0.0, False):  # the figure the README prints
        support.assert_readme_states(
            f"smallest eigenvalue {support.sci(float(lam_min[k_min]))} kg·m² for "
            "`cavusoglu2002`")
    proof.record(
        f"{_cid(cfg)}: lambda_min(M) on 200x200 box grid = {lam_min[k_min]:.6e} kg m^2 at "
        f"(q2, q3) = ({qgrid[1, k_min]:+.3f}, {qgrid[2, k_min]:+.3f}); within the coupling "
        f"limits {lam_min[k_min_c]:.6e} at ({qgrid[1, k_min_c]:+.3f}, {qgrid[2, k_min_c]:+.3f}); "
        f"lambda_max = {lam[:, 2].max():.4e}"
    )
    proof.record(
        f"{_cid(cfg)}: Lipschitz bounds ||dM/dq2||, ||dM/dq3|| <= {lip[1]:.3e}, {lip[2]:.3e}; "
        f"grid steps {h[1]:.4f}, {h[2]:.4f} rad; certified lambda_min over the whole box "
        f">= {certified:.6e} > 0; max |M - M^T| on grid = {asym:.1e}"
    )
    proof.record(
        f"{_cid(cfg)}: 25^3 grid with q1: max |M(q) - M(0, q2, q3)| = {dq1:.1e}, "
        f"lambda_min = {lam_c:.6e}"
    )


# --------------------------------------------------------------------------------------
# 2. symbolic symmetry
# --------------------------------------------------------------------------------------


def test_mass_symmetric_symbolically(proof) -> None:
    """M - M^T is identically zero for generic symbolic p, in the SymPy model and in the
    emitted mass graph (and neither depends on q1)."""
    checked = 0
    for label, M in (("sympy", _model().M), ("code", _code_mass())):
        for i in range(3):
            for j in range(i + 1, 3):
                assert ms.normal_form(M[i, j] - M[j, i]) == 0
                checked += 1
        for e in M:
            nf = ms.normal_form(e)
            assert not nf.has(ms.S_TRIG[0], ms.C_TRIG[0]), f"{label} M depends on q1"
    proof.record(f"{checked} off-diagonal pairs proved equal (SymPy model and code graph); "
                 "normal forms of all 18 entries free of sin(q1), cos(q1)")


def test_point_masses_and_rotors_by_outside_formulas_symbolically(proof) -> None:
    """The tip payload, the rotors and the turret enter M, S and g as physics says, checked
    against formulas written here, not the derivation's energy (an audit's mutants that
    dropped the payload's weight, flipped its sign or doubled its kinetic energy in both
    derivations passed every other proof). A point mass m at the tip x(q): dM/dm = J^T J,
    d(S qd)/dm = J^T Jdot qd, dg/dm = g0 (dx_y/dq)^T (gravity along -y: U = m g0 x_y), with
    J = dx/dq and Jdot = dJ/dt formed here from x; a rotor driving joint i through its
    capstan: dM/d rotor_i = e_i e_i^T; the turret about the vertical joint-1 axis:
    dM/d turret_Iyy = e_1 e_1^T; none of them in S's other terms or in g otherwise. Exact
    normal forms, generic symbolic p, for the SymPy model and for the emitted mass,
    coriolis and gravity graphs."""
    model = _model()
    by_name = {n: sym for n, sym in zip(layout.NAMES, P_SYMS, strict=True)}
    m_sym, g0 = by_name["payload_mass"], by_name["gravity"]
    J = model.x.jacobian(sp.Matrix(Q))  # formed here from x
    Jd = J.applyfunc(ms.time_derivative)
    qd = sp.Matrix(QD)
    want_M = J.T * J
    want_Sqd = J.T * Jd * qd
    want_g = g0 * J[1, :].T
    code_g = sp.Matrix(function_to_sympy(_functions()["gravity"], [Q, P_SYMS])[0])
    checked = 0
    for label, M, S, g in (("sympy", model.M, model.S, model.g),
                           ("code", _code_mass(), _code_coriolis(), code_g)):
        dM = M.diff(m_sym)
        dSqd = (S * qd).diff(m_sym)
        dg = g.diff(m_sym)
        for got, want in ((dM, want_M), (dSqd, want_Sqd), (dg, want_g)):
            for a, b in zip(got, want, strict=True):
                assert ms.normal_form(a - b) == 0, label
                checked += 1
        for k in range(3):
            e = sp.zeros(3, 3)
            e[k, k] = 1
            for a, b in zip(M.diff(by_name[f"rotor_{k + 1}"]), e, strict=True):
                assert ms.normal_form(a - b) == 0, label
                checked += 1
        e = sp.zeros(3, 3)
        e[0, 0] = 1
        for a, b in zip(M.diff(by_name["turret_Iyy"]), e, strict=True):
            assert ms.normal_form(a - b) == 0, label
            checked += 1
        for name in ("rotor_1", "rotor_2", "rotor_3", "turret_Iyy"):
            # constant inertias about fixed axes: no Coriolis terms, no weight
            for v in (*(S * qd).diff(by_name[name]), *g.diff(by_name[name])):
                assert ms.normal_form(v) == 0, (label, name)
                checked += 1
    # non-vacuous: the payload terms are not zero
    assert any(ms.normal_form(e) != 0 for e in want_g) and ms.normal_form(want_M[0, 0]) != 0
    proof.record(f"{checked} entries proved: payload (J^T J, J^T Jdot qd, g0 J_y^T), rotors, "
                 "turret; SymPy model and emitted graphs")


# --------------------------------------------------------------------------------------
# 3. Mdot - 2S skew-symmetric
# --------------------------------------------------------------------------------------


def _skew_residuals(M: sp.Matrix, S: sp.Matrix) -> list[sp.Expr]:
    N = M.applyfunc(ms.time_derivative) - 2 * S
    return [ms.normal_form(N[i, j] + N[j, i]) for i in range(3) for j in range(i, 3)]


def test_mdot_minus_2s_skew_symmetric_symbolically(proof) -> None:
    """N = Mdot - 2S satisfies N + N^T = 0 identically (generic symbolic p), both for the
    SymPy model and for the emitted mass/coriolis graphs replayed exactly in SymPy."""
    model = _model()
    Md = model.M.applyfunc(ms.time_derivative)
    assert not any(e.has(*ms.QDD) for e in Md)  # Mdot depends on qd only, not on qdd
    res_sym = _skew_residuals(model.M, model.S)
    res_code = _skew_residuals(_code_mass(), _code_coriolis())
    assert all(r == 0 for r in res_sym)
    assert all(r == 0 for r in res_code)
    # non-vacuous: N itself is not zero (S is not Mdot / 2)
    N = Md - 2 * model.S
    n_nonzero = sum(ms.normal_form(N[i, j]) != 0 for i in range(3) for j in range(3))
    assert n_nonzero > 0
    proof.record(f"SymPy model: {len(res_sym)} entries of N + N^T have normal form 0; "
                 f"code graph: {len(res_code)} entries 0; N itself has {n_nonzero} nonzero "
                 "entries")


# --------------------------------------------------------------------------------------
# 4. S qd equals the Coriolis/centrifugal vector of Lagrange's equations
# --------------------------------------------------------------------------------------


@cache
def _lagrange_c() -> sp.Matrix:
    """c(q, qd) = sum_j d/dq_j (dT/dqd) qd_j - dT/dq, from T alone."""
    T = _model().kinetic
    dT_dqd = sp.Matrix([sp.diff(T, v) for v in QD])
    c = sp.zeros(3, 1)
    for j in range(3):
        c += sp.diff(dT_dqd, Q[j]) * QD[j]
    return c - sp.Matrix([sp.diff(T, v) for v in Q])


def test_coriolis_vector_from_lagrange_symbolically(proof) -> None:
    """S qd equals c = sum_j d/dq_j(dT/dqd) qd_j - dT/dq computed from T alone, and
    d/dt(dL/dqd) - dL/dq = M qdd + S qd + g identically (generic symbolic p)."""
    model = _model()
    c = _lagrange_c()
    qd = sp.Matrix(QD)
    qdd = sp.Matrix(ms.QDD)
    res_c = [ms.normal_form(e) for e in model.S * qd - c]
    assert all(r == 0 for r in res_c)
    res_code = [ms.normal_form(e) for e in _code_coriolis() * qd - c]
    assert all(r == 0 for r in res_code)
    assert all(ms.normal_form(e) != 0 for e in c[1:])  # non-vacuous (c1 vanishes at qd1=0 only)
    L = model.kinetic - model.potential
    lhs = sp.Matrix([ms.time_derivative(sp.diff(L, v)) - sp.diff(L, u)
                     for u, v in zip(Q, QD, strict=True)])
    res_l = [ms.normal_form(e) for e in lhs - (model.M * qdd + c + model.g)]
    assert all(r == 0 for r in res_l)
    proof.record("S qd - c: 3/3 entries normal form 0 (SymPy S) and 3/3 (code-graph S); "
                 "Euler-Lagrange residual d/dt dL/dqd - dL/dq - (M qdd + c + g): 3/3 zero")


@cache
def _lagrange_c_numeric():  # type: ignore[no-untyped-def]
    return sp.lambdify((Q, QD, P_SYMS), _lagrange_c(), modules="numpy", cse=True)


@pytest.mark.parametrize("cfg", CONFIGS_SHORT, ids=_cid)
def test_coriolis_vector_generated_c(cfg: tuple[str, float, bool], proof) -> None:
    """The generated C's S(q, qd) qd equals the Lagrange vector c(q, qd) (lambdified from T)
    to 1e-12 relative at 300 random states (|qd| up to 5 rad/s), nominal and perturbed p."""
    name, payload, rotor = cfg
    rng = np.random.default_rng(4)
    cfun = _lagrange_c_numeric()
    p0 = support.pvec(name, payload=payload, rotor=rotor)
    worst = 0.0
    qs = support.sample_q(rng, 300, coupled=False)
    for k, q in enumerate(qs):
        p = p0 if k % 2 == 0 else support.perturbed(p0, rng)
        qd = rng.uniform(-5.0, 5.0, 3)
        S = _cm().coriolis(q, qd, p)[0].reshape(3, 3)
        c = np.array(cfun(q, qd, p), dtype=float).ravel()
        err = float(np.linalg.norm(S @ qd - c) / np.linalg.norm(c))
        worst = max(worst, err)
    assert worst < 1e-12
    proof.record(f"{_cid(cfg)}: max ||S qd - c|| / ||c|| over 300 states = {worst:.2e}")


# --------------------------------------------------------------------------------------
# 5. g = dU/dq of the code graph
# --------------------------------------------------------------------------------------


def test_code_gravity_is_gradient_of_potential(proof) -> None:
    """The emitted gravity graph (replayed exactly in SymPy) equals dU/dq of the SymPy
    potential U, identically in q and generic symbolic p."""
    g_code = function_to_sympy(_functions()["gravity"], [Q, P_SYMS])[0]
    U = _model().potential
    res = [ms.normal_form(g_code[i] - sp.diff(U, Q[i])) for i in range(3)]
    assert all(r == 0 for r in res)
    nonzero = [ms.normal_form(sp.diff(U, Q[i])) != 0 for i in range(3)]
    assert nonzero == [False, True, True]  # joint 1 is vertical: U does not depend on q1
    proof.record("g_code - dU/dq: 3/3 entries normal form 0; dU/dq1 = 0 identically, "
                 "dU/dq2 and dU/dq3 nonzero")


# --------------------------------------------------------------------------------------
# 6. J equals central differences of x(q)
# --------------------------------------------------------------------------------------


@cache
def _third_derivative_rule() -> bool:
    """x is, in each q_j, A + B cos q_j + C sin q_j: d^3x/dq_j^3 = -dx/dq_j exactly."""
    x = _model().x
    return all(ms.normal_form(sp.diff(x[i], Q[j], 3) + sp.diff(x[i], Q[j])) == 0
               for i in range(3) for j in range(3))


def _sup_abs(expr: sp.Expr, pvals: dict[sp.Symbol, sp.Float], y: float = 0.0) -> float:
    """Upper bound of |expr| for |Im q_k| <= y: sum |coeff| cosh(y)^degree (|sin|, |cos|
    <= cosh(y) on that strip)."""
    return sum(abs(c) * math.cosh(y) ** sum(e) for e, c in _terms(expr, pvals))


@pytest.mark.parametrize("name", support.SET_NAMES)
def test_jacobian_matches_central_differences(name: str, proof) -> None:
    """The generated C jac(q) equals central differences (h = 1e-6) of the generated C fk(q)
    at 200 random q in the joint box, within the bound h^2/6 sup|x'''| + 8 eps R / h."""
    p = support.pvec(name)
    pvals = _pnum(p)
    cm = _cm()
    rng = np.random.default_rng(6)
    h = 1e-6
    assert _third_derivative_rule()
    # sup |x'''| = sup |J_ij| (x''' = -x' per coordinate) <= sum of |coefficients| of J_ij
    J_sym = _model().J
    d3 = max(_sup_abs(J_sym[i, j], pvals) for i in range(3) for j in range(3))
    l1, l2 = p[1], p[2]
    R = 2 * (l1 + l2)  # magnitude of every intermediate in x = O + R_y(q1) w (|O|, |w| <= l1+l2)
    bound = h**2 / 6 * d3 + 8 * EPS * R / h  # each fk entry accurate to 8 eps R (a few flops)
    worst = 0.0
    for q in support.sample_q(rng, 200, coupled=False):
        J = cm.jac(q, p)[0].reshape(3, 3)
        Jfd = np.zeros((3, 3))
        for j in range(3):
            qp, qm = q.copy(), q.copy()
            qp[j] += h
            qm[j] -= h
            Jfd[:, j] = (cm.fk(qp, p)[0] - cm.fk(qm, p)[0]) / (qp[j] - qm[j])
        worst = max(worst, float(np.abs(J - Jfd).max()))
    assert worst < bound
    proof.record(f"{name}: max |J - J_fd| over 200 q = {worst:.2e} m/rad; bound "
                 f"h^2/6 * {d3:.3f} + 8 eps * {R:.3f} / h = {bound:.2e} (x''' = -x' proved)")


# --------------------------------------------------------------------------------------
# 7. Jdot equals d/dt J along trajectories
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", support.SET_NAMES)
def test_jacdot_matches_time_derivative_of_jacobian(name: str, proof) -> None:
    """Along 20 random trajectories q(t) = q0 + a sin(w t + phi) inside the box, the generated C
    jacdot(q, qd) equals the 5-point derivative (h = 1e-5 s) of the generated C jac(q(t)),
    within the stencil bound h^4/30 sup|f^(5)| + 1.5 delta / h (f^(5) by Cauchy's estimate)."""
    p = support.pvec(name)
    pvals = _pnum(p)
    cm = _cm()
    rng = np.random.default_rng(7)
    lo, hi = support.joint_box()
    a_max, w_max = 0.3, 3.0
    h = 1e-5
    # |f^(5)(t)| <= 5! B / r^5 on the disc |Im t| <= r = 1/w_max, where |Im q_k| <=
    # a_max sinh(w_max r) and B bounds |J_ij| there (sum |coeff| cosh(y)^degree).
    r = 1.0 / w_max
    y = a_max * math.sinh(w_max * r)
    J_sym = _model().J
    B = max(_sup_abs(J_sym[i, j], pvals, y) for i in range(3) for j in range(3))
    f5 = math.factorial(5) * B / r**5
    l1, l2 = p[1], p[2]
    t_max = 5.0
    # J entry error per evaluation: a few flops and libm sin/cos (<= 8 eps (l1 + l2)), plus the
    # rounding of q(t) (|q| + a (1 + w t_max + 2 pi)) eps, times sup ||dJ/dq|| <= l1 + l2.
    q_round = (max(np.abs(lo).max(), np.abs(hi).max()) + a_max * (1 + w_max * t_max + 7)) * EPS
    delta = 8 * EPS * (l1 + l2) + q_round * (l1 + l2)
    bound = h**4 / 30 * f5 + 1.5 * delta / h + 8 * EPS * (l1 + l2) * 3 * a_max * w_max
    worst = 0.0
    n_pts = 0
    for _ in range(20):
        a = rng.uniform(0.05, a_max, 3)
        w = rng.uniform(0.5, w_max, 3)
        phi = rng.uniform(0, 2 * np.pi, 3)
        q0 = rng.uniform(lo + a, hi - a)
        for t in rng.uniform(0.0, t_max, 25):

            def qt(tt: float, a=a, w=w, phi=phi, q0=q0) -> np.ndarray:
                return q0 + a * np.sin(w * tt + phi)

            qd = a * w * np.cos(w * t + phi)
            Js = [cm.jac(qt(t + k * h), p)[0] for k in (-2, -1, 1, 2)]
            d = (Js[0] - 8 * Js[1] + 8 * Js[2] - Js[3]) / (12 * h)
            Jd = cm.jacdot(qt(t), qd, p)[0]
            worst = max(worst, float(np.abs(d - Jd).max()))
            n_pts += 1
    assert worst < bound
    proof.record(f"{name}: max |Jdot - dJ/dt| over {n_pts} points = {worst:.2e} m/(rad s); "
                 f"bound {bound:.2e} (truncation {h**4 / 30 * f5:.1e} with sup|f^(5)| <= "
                 f"{f5:.1f}, roundoff {1.5 * delta / h:.1e})")


# --------------------------------------------------------------------------------------
# 8. energy conservation of the unforced plant
# --------------------------------------------------------------------------------------

_DRIVER_C = r"""
#include <math.h>
#include "ph15_gen.h"

/* dy = (qd, qdd) with qdd = M^-1 (-S qd - g) (Cholesky); 1 if M is not positive definite. */
static int rhs(const double pi[], const double y[6], double dy[6]) {
  double M[9], S[9], g[3], b[3], L[9] = {0};
  int i, j, k;
  ph15_gen_dynamics_eval(y, y + 3, pi, 0, 0, 0, M, S, g);
  for (i = 0; i < 3; ++i) {
    b[i] = -g[i];
    for (j = 0; j < 3; ++j) b[i] -= S[3 * i + j] * y[3 + j];
  }
  for (i = 0; i < 3; ++i) {
    for (j = 0; j <= i; ++j) {
      double s = M[3 * i + j];
      for (k = 0; k < j; ++k) s -= L[3 * i + k] * L[3 * j + k];
      if (i == j) {
        if (!(s > 0.0)) return 1;
        L[3 * i + i] = sqrt(s);
      } else {
        L[3 * i + j] = s / L[3 * j + j];
      }
    }
  }
  for (i = 0; i < 3; ++i) {
    for (k = 0; k < i; ++k) b[i] -= L[3 * i + k] * b[k];
    b[i] /= L[3 * i + i];
  }
  for (i = 2; i >= 0; --i) {
    for (k = i + 1; k < 3; ++k) b[i] -= L[3 * k + i] * b[k];
    b[i] /= L[3 * i + i];
  }
  for (i = 0; i < 3; ++i) {
    dy[i] = y[3 + i];
    dy[3 + i] = b[i];
  }
  return 0;
}

/* Classical RK4 with fixed step dt from y (overwritten); stores y every `every` steps. */
int ph15_test_rk4(const double pi[], double y[6], double dt, long n_steps, long every,
                  double out[]) {
  double k1[6], k2[6], k3[6], k4[6], t[6];
  long n, m = 0;
  int i;
  for (i = 0; i < 6; ++i) out[i] = y[i];
  for (n = 1; n <= n_steps; ++n) {
    if (rhs(pi, y, k1)) return 1;
    for (i = 0; i < 6; ++i) t[i] = y[i] + 0.5 * dt * k1[i];
    if (rhs(pi, t, k2)) return 1;
    for (i = 0; i < 6; ++i) t[i] = y[i] + 0.5 * dt * k2[i];
    if (rhs(pi, t, k3)) return 1;
    for (i = 0; i < 6; ++i) t[i] = y[i] + dt * k3[i];
    if (rhs(pi, t, k4)) return 1;
    for (i = 0; i < 6; ++i) y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if (n % every == 0) {
      ++m;
      for (i = 0; i < 6; ++i) out[6 * m + i] = y[i];
    }
  }
  return 0;
}
"""


@pytest.fixture(scope="module")
def rk4(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    """RK4 driver in C around the generated ph15_gen_dynamics_eval (compiled with the
    project's strict flags), so that 1e5 steps take milliseconds instead of ctypes-bound
    seconds."""
    d: Path = tmp_path_factory.mktemp("rk4")
    src = d / "rk4_driver.c"
    src.write_text(_DRIVER_C)
    lib_path = d / "librk4.so"
    generated = codegen.REPO / "generated"
    subprocess.run(
        ["cc", *cmodel.CFLAGS, "-shared", f"-I{generated}", "-o", str(lib_path), str(src),
         str(generated / "ph15_gen.c"), "-lm"],
        check=True, capture_output=True, text=True,
    )
    lib = ctypes.CDLL(str(lib_path))
    fn = lib.ph15_test_rk4
    fn.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_double, ctypes.c_long,
                   ctypes.c_long, ctypes.c_void_p]
    fn.restype = ctypes.c_int

    def run(pi: np.ndarray, y0: np.ndarray, dt: float, t_end: float, n_out: int) -> np.ndarray:
        n = round(t_end / dt)
        every = n // n_out
        assert every * n_out == n
        y = np.array(y0, dtype=np.float64)
        out = np.zeros((n_out + 1, 6))
        pi = np.ascontiguousarray(pi, dtype=np.float64)
        status = fn(pi.ctypes.data_as(ctypes.c_void_p), y.ctypes.data_as(ctypes.c_void_p),
                    dt, n, every, out.ctypes.data_as(ctypes.c_void_p))
        assert status == 0, "M not positive definite along the trajectory"
        return out

    return run


@pytest.mark.parametrize("cfg", CONFIGS_SHORT, ids=_cid)
def test_energy_conserved_unforced(cfg: tuple[str, float, bool], rk4, proof) -> None:
    """With tau = 0 and no friction, E = T + U of the plant integrated with the generated C
    dynamics (RK4, 10 s, |qd(0)| = 1 rad/s) drifts by < 1e-10 max(T) at dt = 1e-4 s and
    5e-5 s, and the drift follows RK4's dt^4 law: the order log2(drift(1e-3) / drift(5e-4))
    is 4 +- 0.5."""
    name, payload, rotor = cfg
    p = support.pvec(name, payload=payload, rotor=rotor)
    pi = _cm().lump(p)[0]
    nm = support.numeric_model()
    rng = np.random.default_rng(8)
    t_end, n_out = 10.0, 500
    t0 = time.perf_counter()
    for q0 in support.sample_q(rng, 2):
        direction = rng.normal(size=3)
        y0 = np.concatenate([q0, direction / np.linalg.norm(direction)])  # |qd| = 1 rad/s
        drift: dict[float, float] = {}
        for dt in (1e-3, 5e-4, 1e-4, 5e-5):
            out = rk4(pi, y0, dt, t_end, n_out)
            T = np.array([nm.kinetic(s[:3], s[3:], p) for s in out])
            U = np.array([nm.potential(s[:3], s[3:], p) for s in out])
            E = T + U
            drift[dt] = float(np.abs(E - E[0]).max() / T.max())
        ratio = drift[1e-3] / drift[5e-4]
        ratio_fine = drift[1e-4] / drift[5e-5]
        travel = np.ptp(out[:, :3], axis=0)
        # 1e-10: the dt^4 law extrapolates the truncation drift from dt = 1e-3 to
        # drift(1e-3) * 1e-4 (~1e-13 here), and rounding accumulates at most ~eps per step
        # of the state (2e5 steps at 5e-5 s: ~4e-11 relative); both are below 1e-10.
        assert drift[1e-4] < 1e-10
        assert drift[5e-5] < 1e-10
        order = math.log2(ratio)
        assert abs(order - 4.0) < 0.5
        proof.record(
            f"{_cid(cfg)}, q0 = {np.array2string(q0, precision=2)}: |E - E0| / max T = "
            f"{drift[1e-3]:.2e} (dt 1e-3), {drift[5e-4]:.2e} (5e-4), {drift[1e-4]:.2e} (1e-4), "
            f"{drift[5e-5]:.2e} (5e-5); dt-halving ratio {ratio:.1f} at 1e-3 (order "
            f"{order:.2f}; dt^4 -> 16), "
            f"{ratio_fine:.1f} at 1e-4 (roundoff floor); max T (dt 5e-5) = {T.max():.3e} J; joints "
            f"travelled {np.array2string(travel, precision=1)} rad"
        )
    proof.record(f"{_cid(cfg)}: 8 runs (6.6e5 RK4 steps) + energies in "
                 f"{time.perf_counter() - t0:.2f} s")


# --------------------------------------------------------------------------------------
# 9. body angular velocity: vee(R^T Rdot) = composition rule
# --------------------------------------------------------------------------------------


def test_body_angular_velocity_composition_rule(proof) -> None:
    """For every body, the SymPy model's omega_body = vee(R^T Rdot) with R = R_y(q1) R_x(-q_k)
    equals the composition rule R_x(-q_k)^T (qd1 y_hat) - qd_k x_hat used by model_casadi,
    identically; mechanism's rotations equal SymPy's active rotations R_y(q1), R_x(-q_k)."""
    c = [sp.cos(v) for v in Q]
    s = [sp.sin(v) for v in Q]
    ry = sp.Matrix([list(row) for row in mech.rot_y(c[0], s[0])])
    assert (ry - sp.rot_ccw_axis2(Q[0])).applyfunc(sp.simplify) == sp.zeros(3, 3)
    omega = _model().omega_body
    checked = []
    for spec in mech.PHANTOM_BODIES:
        k = spec.rotates_with - 1
        rk = sp.Matrix([list(row) for row in mech.body_rotation_in_turret(spec, c, s)])
        assert (rk - sp.rot_ccw_axis1(-Q[k])).applyfunc(sp.simplify) == sp.zeros(3, 3)
        composed = rk.T * sp.Matrix([0, QD[0], 0]) - sp.Matrix([QD[k], 0, 0])
        res = [ms.normal_form(e) for e in omega[spec.name] - composed]
        assert all(r == 0 for r in res)
        checked.append(spec.name)
    assert sorted(checked) == sorted(omega)
    proof.record(f"bodies {', '.join(checked)}: omega_body - composition rule = 0 "
                 "(3 components each, normal form)")
