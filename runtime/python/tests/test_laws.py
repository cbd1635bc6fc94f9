"""The C impedance laws V1, V2, V3 (out.tau_imp of ph15_step) against the independent
Python reference verify/laws.py fed with the SymPy model (verify.support.numeric_model),
at the controller's p_model (cavusoglu2002) and at a perturbed p_model; and the damped
least-squares branch near singular poses against Jinv = (JᵀJ + λ²I)⁻¹Jᵀ in numpy.

Per state: reset at q (sample 0), one step with sample 1 and dt = 1 ms (q_prev = q: no
jump), host velocity qd (qd_valid = 1), x_d, xd_d, xdd_d random inside the reference limits.

Error bound. The runtime inverts J as (JᵀJ)⁻¹Jᵀ through the adjugate (one code path shared
with the damped branch), which amplifies relative rounding by κ(JᵀJ) = κ(J)²; V1 applies
that inverse once, V2 twice, on top of the model kernel's own rounding (a few ε deep). So
per state the error relative to max|τ_ref| is bounded by C ε κ(J)², ε the build's machine
epsilon, with C = 16 (two inverse applications x ~8 rounding accumulations of the 3x3
products); measured ratios are recorded. Over the sampled set (|det J| above the DLS
threshold) κ(J) stays below ~25, so the double build is also checked against the flat
1e-12 bound (16 ε 25² = 2.2e-12 is the worst case the formula allows; measured ~1e-15).
The float reference is fed the float-rounded inputs and parameters, so the comparison
measures the float arithmetic only.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import pytest

from ph15rt import binding
from verify import laws, support

N_STATES = 1000
C_BOUND = 16.0
PRECISIONS = ("double", "float")
PSETS = ("nominal", "perturbed")


def _p(pset: str) -> np.ndarray:
    p = support.pvec("cavusoglu2002")
    if pset == "perturbed":
        p = support.perturbed(p, np.random.default_rng(20240602), rel=0.3)
    return p


@dataclass(frozen=True)
class Case:
    q: np.ndarray
    qd: np.ndarray
    x_d: np.ndarray
    xd_d: np.ndarray
    xdd_d: np.ndarray
    x: np.ndarray
    J: np.ndarray
    Jdot: np.ndarray
    M: np.ndarray
    S: np.ndarray
    g: np.ndarray


def _case(q, qd, x_d, xd_d, xdd_d, p) -> Case:
    nm = support.numeric_model()
    return Case(q, qd, x_d, xd_d, xdd_d, nm.x(q, qd, p), nm.J(q, qd, p), nm.Jdot(q, qd, p),
                nm.M(q, qd, p), nm.S(q, qd, p), nm.g(q, qd, p))


def _round(a: np.ndarray, dtype: np.dtype) -> np.ndarray:
    return np.asarray(a, dtype=dtype).astype(np.float64)


@cache
def cases(pset: str, precision: str, singular: bool) -> tuple[Case, ...]:
    """N_STATES states with |det J| above (singular=False) or below the DLS threshold."""
    dtype = binding.load(precision).dtype
    cfg = binding.load(precision).config_default()
    thr = float(cfg.dls_det_threshold)
    lim = (float(cfg.ref_pos_limit), float(cfg.ref_vel_limit), float(cfg.ref_acc_limit))
    p = _round(_p(pset), dtype)
    nm = support.numeric_model()
    rng = np.random.default_rng(7 + 100 * singular + 10 * PSETS.index(pset))
    out: list[Case] = []
    n = N_STATES if not singular else N_STATES // 2
    zero = np.zeros(3)
    while len(out) < n:
        if singular:
            # near r = l1 cos q2 + l2 sin q3 = 0 (tip on the turret axis; reachable in the
            # joint box without the coupling limits, test_singularities.py), some exactly on
            q = support.sample_q(rng, 1, coupled=False)[0]
            r = rng.uniform(-0.02, 0.02) if len(out) % 5 else 0.0
            c2 = (r - p[2] * np.sin(q[2])) / p[1]
            if abs(c2) > 1.0:
                continue
            q[1] = np.arccos(c2)
            lo, hi = support.joint_box()
            if not np.all((lo <= q) & (q <= hi)):
                continue
        else:
            q = support.sample_q(rng, 1)[0]
        q = _round(q, dtype)
        det = np.linalg.det(nm.J(q, zero, p))
        if singular != (abs(det) < thr) or abs(abs(det) - thr) < 1e-3 * thr:
            continue  # keep clear of the threshold itself (the branch is decided in C)
        qd, x_d, xd_d, xdd_d = (_round(rng.uniform(-b, b, 3), dtype)
                                for b in (3.0, *lim))
        out.append(_case(q, qd, x_d, xd_d, xdd_d, p))
    return tuple(out)


def _controller(precision: str, law: int, pset: str) -> tuple[binding.Controller, object]:
    lib = binding.load(precision)
    cfg = lib.config_default()
    cfg.law = law
    binding.assign(cfg.p_model, _p(pset))
    return binding.Controller(cfg, library=lib), cfg


def _c_tau_imp(c: binding.Controller, case: Case) -> tuple[np.ndarray, int, float]:
    c.reset(case.q, 0)
    st, out = c.step(case.q, 1e-3, sample_id=1, qd=case.qd, x_d=case.x_d, xd_d=case.xd_d,
                     xdd_d=case.xdd_d)
    assert st == binding.Status.OK, binding.Cause(out.reject_cause).name
    return np.asarray(out.tau_imp, dtype=np.float64), int(out.flags), float(out.det_J)


def _reference(law: int, cs: Case, K: np.ndarray, D: np.ndarray) -> np.ndarray:
    if law == binding.Law.V1:
        return laws.impedance_v1(cs.M, cs.S, cs.g, cs.J, cs.Jdot, cs.qd, cs.x, cs.x_d,
                                 cs.xd_d, cs.xdd_d, K, D)
    if law == binding.Law.V2:
        return laws.impedance_v2(cs.M, cs.S, cs.g, cs.J, cs.Jdot, cs.qd, cs.x, cs.x_d,
                                 cs.xd_d, cs.xdd_d, K, D)
    return laws.impedance_v3(cs.g, cs.J, cs.qd, cs.x, cs.x_d, K, D)


def _gains(cfg) -> tuple[np.ndarray, np.ndarray]:
    return binding.to_array(cfg.K, (3, 3)).astype(float), binding.to_array(cfg.D, (3, 3)).astype(
        float)


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("law", list(binding.Law), ids=lambda v: v.name)
def test_law_matches_reference(law, precision, proof):
    """out.tau_imp equals the verify/laws.py reference on the SymPy model at >= 1000 random
    non-singular states, for p_model = cavusoglu2002 and a 30 %-perturbed p_model, within
    16 ε κ(J)² of max|τ| per state (and 1e-12 overall in double)."""
    eps = float(np.finfo(binding.load(precision).dtype).eps)
    for pset in PSETS:
        c, cfg = _controller(precision, law, pset)
        K, D = _gains(cfg)
        errs, kappas = [], []
        for cs in cases(pset, precision, False):
            tau, flags, _ = _c_tau_imp(c, cs)
            assert not flags & (binding.Flag.DLS | binding.Flag.FHAT_INVALID)
            ref = _reference(law, cs, K, D)
            errs.append(np.abs(tau - ref).max() / np.abs(ref).max())
            kappas.append(np.linalg.cond(cs.J))
        e, k = np.array(errs), np.array(kappas)
        ratio = e / (eps * k**2)
        assert ratio.max() <= C_BOUND, (pset, ratio.max())
        if precision == "double":
            assert e.max() <= 1e-12
        proof.record(f"{law.name} {precision}, {pset} p ({len(e)} states): max rel err "
                     f"{e.max():.2e}, max κ(J) {k.max():.1f}, max err/(ε κ²) {ratio.max():.2f}, "
                     f"max err/(ε κ) {(e / (eps * k)).max():.2f}")


def _law_with_jinv(law: int, cs: Case, Jinv: np.ndarray, K: np.ndarray,
                   D: np.ndarray) -> np.ndarray:
    """Eqs. 3 / 5 with J⁻¹ replaced by a given matrix (numpy transcription, not C)."""
    pd = cs.J.T @ (D @ (cs.xd_d - cs.J @ cs.qd) + K @ (cs.x_d - cs.x))
    if law == binding.Law.V1:
        return cs.M @ (Jinv @ (cs.xdd_d - cs.Jdot @ cs.qd)) + cs.S @ cs.qd + cs.g + pd
    qd_d = Jinv @ cs.xd_d
    qdd_d = Jinv @ (cs.xdd_d - cs.Jdot @ qd_d)
    return cs.M @ qdd_d + cs.S @ qd_d + cs.g + pd


@pytest.mark.parametrize("precision", PRECISIONS)
def test_damped_branch_matches_dls_formula(precision, proof):
    """Below |det J| = dls_det_threshold the runtime flags DLS and FHAT_INVALID and its V1
    and V2 torques equal the laws with Jinv = (JᵀJ + λ²I)⁻¹Jᵀ, λ² = λ_max²(1 − (det J/thr)²),
    computed in numpy, including exactly singular poses (det J ≈ 0), within 16 ε κ(JᵀJ + λ²I)
    of max|τ|."""
    eps = float(np.finfo(binding.load(precision).dtype).eps)
    for law in (binding.Law.V1, binding.Law.V2):
        for pset in PSETS:
            c, cfg = _controller(precision, law, pset)
            K, D = _gains(cfg)
            thr, lam_max = float(cfg.dls_det_threshold), float(cfg.dls_lambda_max)
            errs, kappas, dets = [], [], []
            for cs in cases(pset, precision, True):
                tau, flags, det_c = _c_tau_imp(c, cs)
                assert flags & binding.Flag.DLS and flags & binding.Flag.FHAT_INVALID
                det = np.linalg.det(cs.J)
                lam2 = lam_max**2 * (1.0 - (det / thr) ** 2)
                A = cs.J.T @ cs.J + lam2 * np.eye(3)
                Jinv = np.linalg.solve(A, cs.J.T)
                ref = _law_with_jinv(law, cs, Jinv, K, D)
                errs.append(np.abs(tau - ref).max() / np.abs(ref).max())
                kappas.append(np.linalg.cond(A))
                dets.append(abs(det_c))
            e, k = np.array(errs), np.array(kappas)
            ratio = e / (eps * k)
            assert ratio.max() <= C_BOUND, (law, pset, ratio.max())
            proof.record(f"{law.name} {precision}, {pset} p ({len(e)} states, min |det J| "
                         f"{min(dets):.1e} m³): max rel err {e.max():.2e}, max κ(A) "
                         f"{k.max():.0f}, max err/(ε κ(A)) {ratio.max():.2f}")
