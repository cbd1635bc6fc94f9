"""The paper's Scenario identities (eqs. 9–11), its NDOB facts (eqs. 7, 8) and two errata, proven.

Setting (paper §II.C, Fig. 1; design_notes §2–§3): the applied command is
τ = τ̂_imp − τ_NDOB, where τ̂_imp is a law of ``verify.laws`` evaluated with the estimates
M̂, Ŝ, ĝ, and τ_NDOB is the NDOB's steady estimate τ_d = M̂ q̈ + Ŝ q̇ + ĝ − τ_plant of the
disturbance in M̂ q̈ + Ŝ q̇ + ĝ = τ + τ_d, with the plant obeying eq. (1) without external
force, τ_plant = M q̈ + S q̇ + g (so τ_NDOB is eq. 7). Kinematics: ẋ = J q̇, ẍ = J q̈ + J̇ q̇.

Method (exact, always terminating): J⁻¹ is written adj(J)·w with a placeholder symbol w for
1/det J. Every difference "left side − right side" is then a polynomial in w of some degree
n; multiplying by detⁿ and replacing w·det by 1 gives a polynomial (in the generic matrix
entries, or for the PHANToM in s_i = sin q_i, c_i = cos q_i and the free state symbols)
that is identically zero iff the identity holds wherever det J ≠ 0. The arithmetic is sparse
polynomial arithmetic over QQ (sympy.polys.rings); for the PHANToM the zero test is the
normal form modulo s_i² + c_i² − 1 of ``derive.model_sympy`` (same monomial reduction). No
``simplify`` is used anywhere.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np
import pytest
import sympy as sp
from sympy.polys.rings import PolyElement, PolyRing

from derive import layout
from derive import model_sympy as ms
from verify import laws, support

# --------------------------------------------------------------------------------------
# Exact zero test: clear the placeholder w = 1/det, reduce on the torus
# --------------------------------------------------------------------------------------

W = sp.Symbol("w_invdet")  # placeholder for 1/det J (or 1/det M̂ in the observer gain)
_TRIG = ms.S_TRIG + ms.C_TRIG  # (s1, s2, s3, c1, c2, c3): the order of ms._reduce_monomial


def _ring_for(exprs: Iterable[sp.Expr]) -> tuple[PolyRing, list[sp.Symbol]]:
    """QQ[s1, s2, s3, c1, c2, c3, w, <other symbols sorted>] (lex: LT(s_i²+c_i²−1) = s_i²)."""
    free: set[sp.Symbol] = set()
    for e in exprs:
        free |= sp.sympify(e).free_symbols
    others = sorted(free - set(_TRIG) - {W}, key=lambda s: s.name)
    gens = [*_TRIG, W, *others]
    R = sp.polys.rings.PolyRing(gens, sp.QQ, sp.polys.orderings.lex)
    return R, gens


def _clear(R: PolyRing, poly: PolyElement, det: PolyElement) -> PolyElement:
    """detⁿ · poly(w = 1/det), n = deg_w(poly): a polynomial without w."""
    iw = R.gens.index(R(W))
    n = max((m[iw] for m in poly.keys()), default=0)
    by_power: dict[int, dict[tuple[int, ...], object]] = {}
    for monom, coeff in poly.terms():
        k = monom[iw]
        rest = (*monom[:iw], 0, *monom[iw + 1:])
        by_power.setdefault(k, {})[rest] = coeff
    out = R.zero
    for k, terms in by_power.items():
        out += R.from_dict(terms) * det ** (n - k)
    return out


def _torus_normal_form(R: PolyRing, poly: PolyElement) -> PolyElement:
    """Remainder modulo s_i² + c_i² − 1 (the monomial reduction of ms.normal_form)."""
    out: dict[tuple[int, ...], object] = {}
    for monom, coeff in poly.terms():
        for trig, c2 in ms._reduce_monomial(monom[:6]):
            key = tuple(trig) + monom[6:]
            out[key] = out.get(key, sp.QQ(0)) + coeff * sp.QQ(int(c2))
    return R.from_dict({k: v for k, v in out.items() if v != 0})


@dataclass(frozen=True)
class Reduced:
    """Cleared (and torus-reduced) polynomials of the entries of a difference."""

    polys: list[PolyElement]
    seconds: float
    terms_before_torus: int  # terms of the cleared polynomials before the torus reduction

    @property
    def is_zero(self) -> bool:
        return all(p == 0 for p in self.polys)

    @property
    def n_terms(self) -> int:
        return sum(len(p) for p in self.polys)


def reduce_difference(entries: Sequence[sp.Expr], det: sp.Expr, *, torus: bool) -> Reduced:
    """Clear w = 1/det from each entry and reduce (exact; see the module docstring)."""
    start = time.perf_counter()
    exprs = [ms.to_polynomial(e) if torus else sp.sympify(e) for e in entries]
    det_e = ms.to_polynomial(det) if torus else sp.sympify(det)
    R, _ = _ring_for([*exprs, det_e])
    det_r = R.from_expr(det_e)
    polys, before = [], 0
    for e in exprs:
        p = _clear(R, R.from_expr(e), det_r)
        before += len(p)
        polys.append(_torus_normal_form(R, p) if torus else p)
    return Reduced(polys, time.perf_counter() - start, before)


# --------------------------------------------------------------------------------------
# Symbols
# --------------------------------------------------------------------------------------


def vec(name: str) -> sp.Matrix:
    return sp.Matrix(sp.symbols(f"{name}1:4", real=True))


def gen(name: str) -> sp.Matrix:
    return sp.Matrix(3, 3, lambda i, j: sp.Symbol(f"{name}{i + 1}{j + 1}", real=True))


def sym(name: str) -> sp.Matrix:
    return sp.Matrix(3, 3, lambda i, j: sp.Symbol(f"{name}{min(i, j) + 1}{max(i, j) + 1}",
                                                  real=True))


@dataclass(frozen=True)
class Setting:
    """Everything a Scenario identity needs (true and estimated model, state, reference)."""

    M: sp.Matrix
    S: sp.Matrix
    g: sp.Matrix
    Mh: sp.Matrix
    Sh: sp.Matrix
    gh: sp.Matrix
    J: sp.Matrix
    Jdot: sp.Matrix
    x: sp.Matrix
    qd: sp.Matrix
    qdd: sp.Matrix
    x_d: sp.Matrix
    xd_d: sp.Matrix
    xdd_d: sp.Matrix
    K: sp.Matrix
    D: sp.Matrix
    torus: bool

    @property
    def Ji(self) -> sp.Matrix:
        """J⁻¹ = adj(J)·w with w the placeholder for 1/det J."""
        return self.J.adjugate() * W

    @property
    def det(self) -> sp.Expr:
        return self.J.det(method="berkowitz")

    @property
    def tau_plant(self) -> sp.Matrix:
        """Eq. (1) with F_ext = 0: τ = M q̈ + S q̇ + g."""
        return self.M * self.qdd + self.S * self.qd + self.g

    def tau_ndob(self, Mh_obs: sp.Matrix | None = None) -> sp.Matrix:
        """The NDOB's steady estimate τ_d = M̂_obs q̈ + Ŝ q̇ + ĝ − τ_plant (design_notes §2)."""
        Mo = self.Mh if Mh_obs is None else Mh_obs
        return laws.ndob_disturbance_sym(Mo, self.Sh, self.gh, self.tau_plant, self.qd, self.qdd)

    @property
    def xdd(self) -> sp.Matrix:
        return self.J * self.qdd + self.Jdot * self.qd

    @property
    def qd_d(self) -> sp.Matrix:
        return self.Ji * self.xd_d

    @property
    def qdd_d(self) -> sp.Matrix:
        return self.Ji * (self.xdd_d - self.Jdot * self.qd_d)

    def v1(self, M: sp.Matrix, S: sp.Matrix, g: sp.Matrix) -> sp.Matrix:
        return laws.impedance_v1_sym(M, S, g, self.J, self.Jdot, self.qd, self.x, self.x_d,
                                     self.xd_d, self.xdd_d, self.K, self.D, J_inv=self.Ji)

    def v2(self, M: sp.Matrix, S: sp.Matrix, g: sp.Matrix) -> sp.Matrix:
        return laws.impedance_v2_sym(M, S, g, self.J, self.Jdot, self.qd, self.x, self.x_d,
                                     self.xd_d, self.xdd_d, self.K, self.D, J_inv=self.Ji)

    def v3(self, g: sp.Matrix) -> sp.Matrix:
        return laws.impedance_v3_sym(g, self.J, self.qd, self.x, self.x_d, self.K, self.D)

    @property
    def dM(self) -> sp.Matrix:
        return self.M - self.Mh

    @property
    def dS(self) -> sp.Matrix:
        return self.S - self.Sh

    def reduce(self, diff: sp.Matrix) -> Reduced:
        return reduce_difference(list(diff), self.det, torus=self.torus)

    def steady(self) -> Setting:
        """The same setting at rest, q̇ = q̈ = 0 (Scenario 3)."""
        zero = sp.zeros(3, 1)
        sub = dict(zip(list(self.qd) + list(self.qdd), [0] * 6, strict=True))
        fields = {k: getattr(self, k) for k in self.__dataclass_fields__}
        for k, v in fields.items():
            if isinstance(v, sp.MatrixBase):
                fields[k] = v.xreplace(sub)
        fields["qd"] = fields["qdd"] = zero
        return Setting(**fields)


def generic_setting() -> Setting:
    """Generic symbols: M, M̂, K, D symmetric; S, Ŝ, J, J̇ full; all vectors free."""
    return Setting(M=sym("m"), S=gen("s"), g=vec("g"), Mh=sym("mh"), Sh=gen("sh"),
                   gh=vec("gh"), J=gen("j"), Jdot=gen("jd"), x=vec("x"), qd=vec("qd"),
                   qdd=vec("qdd"), x_d=vec("xdes"), xd_d=vec("vdes"), xdd_d=vec("ades"),
                   K=sym("k"), D=sym("d"), torus=False)


# --- the PHANToM with exact rational true and estimated parameters ---------------------

#: Exact relative errors of the estimate p̂ (cycled over the inertial entries of p):
#: −30 % … +30 %. Gravity and link lengths stay exact (the kinematics is known).
_FACTORS = tuple(sp.Rational(k, 10) for k in (13, 7, 12, 8, 11, 9))
_KINEMATIC = {"gravity", "l1", "l2", "l3"}


def _rational_p(values: np.ndarray) -> list[sp.Rational]:
    return [sp.Rational(repr(float(v))) for v in values]


@cache
def phantom_parameters() -> tuple[tuple[sp.Rational, ...], tuple[sp.Rational, ...]]:
    """True p: cavusoglu2002 + 22 g payload + rotor inertia; p̂: no payload, ±30 % perturbed."""
    p = _rational_p(support.pvec("cavusoglu2002", payload=0.022, rotor=True))
    ph = _rational_p(support.pvec("cavusoglu2002", payload=0.0, rotor=True))
    k = 0
    for i, name in enumerate(layout.NAMES):
        if name not in _KINEMATIC and ph[i] != 0:
            ph[i] = ph[i] * _FACTORS[k % len(_FACTORS)]
            k += 1
    return tuple(p), tuple(ph)


@cache
def phantom_setting() -> Setting:
    m = ms.derive_model()
    p, ph = phantom_parameters()
    true = dict(zip(ms.P_SYMBOLS, p, strict=True))
    hat = dict(zip(ms.P_SYMBOLS, ph, strict=True))

    def nf(mat: sp.Matrix, sub: dict) -> sp.Matrix:
        return mat.xreplace(sub).applyfunc(ms.normal_form)

    return Setting(M=nf(m.M, true), S=nf(m.S, true), g=nf(m.g, true), Mh=nf(m.M, hat),
                   Sh=nf(m.S, hat), gh=nf(m.g, hat), J=nf(m.J, true), Jdot=nf(m.Jdot, true),
                   x=nf(m.x, true), qd=sp.Matrix(ms.QD), qdd=sp.Matrix(ms.QDD),
                   x_d=vec("xdes"), xd_d=vec("vdes"), xdd_d=vec("ades"), K=sym("k"),
                   D=sym("d"), torus=True)


# --------------------------------------------------------------------------------------
# Statements (shared by the generic and the PHANToM tests)
# --------------------------------------------------------------------------------------


def eq7_difference(s: Setting) -> sp.Matrix:
    """τ_d (from the observer's model and the plant) − eq. (7)."""
    return s.tau_ndob() - laws.ndob_eq7_sym(s.M, s.S, s.g, s.Mh, s.Sh, s.gh, s.qd, s.qdd)


def eq9_difference(s: Setting) -> sp.Matrix:
    """(τ̂_imp − τ_NDOB) − [τ_imp(M, S, g) + ΔM J⁻¹(ẍ − ẍ_d)] for V1."""
    lhs = laws.combined_command_sym(s.v1(s.Mh, s.Sh, s.gh), s.tau_ndob())
    rhs = s.v1(s.M, s.S, s.g) + s.dM * s.Ji * (s.xdd - s.xdd_d)
    return lhs - rhs


def eq10_difference(s: Setting) -> sp.Matrix:
    """(τ̂_imp − τ_NDOB) − [τ_imp(M, S, g) + ΔM(q̈ − q̈_d) + ΔS(q̇ − q̇_d)] for V2."""
    lhs = laws.combined_command_sym(s.v2(s.Mh, s.Sh, s.gh), s.tau_ndob())
    rhs = s.v2(s.M, s.S, s.g) + s.dM * (s.qdd - s.qdd_d) + s.dS * (s.qd - s.qd_d)
    return lhs - rhs


def eq11_difference(s: Setting) -> sp.Matrix:
    """At q̇ = q̈ = 0: (τ̂_imp − τ_NDOB) − [Jᵀ(K(x_d − x) − D ẋ) + g] (true g) for V3."""
    return laws.combined_command_sym(s.v3(s.gh), s.tau_ndob()) - s.v3(s.g)


def _record(proof, what: str, red: Reduced) -> None:
    torus = f", {red.terms_before_torus} before the torus reduction" if red.terms_before_torus \
        else ""
    proof.record(f"{what}: cleared polynomial ≡ 0 ({red.n_terms} terms left{torus}); "
                 f"{red.seconds:.2f} s")


# --------------------------------------------------------------------------------------
# 1. Generic matrices
# --------------------------------------------------------------------------------------


def test_eq7_is_the_ndob_disturbance_generic(proof) -> None:
    """With the plant obeying eq. (1) without external force, the NDOB's target
    τ_d = M̂ q̈ + Ŝ q̇ + ĝ − τ equals eq. (7), −ΔM q̈ − ΔS q̇ − Δg, for generic matrices."""
    red = generic_setting().reduce(eq7_difference(generic_setting()))
    assert red.is_zero
    _record(proof, "τ_d − eq.7", red)


def test_eq9_scenario1_v1_generic(proof) -> None:
    """Eq. (9): with V1, τ̂_imp − τ_NDOB = τ_imp(M, S, g) + ΔM J⁻¹(ẍ − ẍ_d), ẍ = J q̈ + J̇ q̇,
    for generic symmetric M, M̂, K, D, generic S, Ŝ, g, ĝ, J (invertible), J̇."""
    s = generic_setting()
    red = s.reduce(eq9_difference(s))
    assert red.is_zero
    _record(proof, "eq. 9 · det J", red)


def test_eq10_scenario2_v2_generic_and_erratum1(proof) -> None:
    """Eq. (10): with V2, τ̂_imp − τ_NDOB = τ_imp(M, S, g) + ΔM(q̈ − q̈_d) + ΔS(q̇ − q̇_d),
    q̇_d = J⁻¹ẋ_d, q̈_d = J⁻¹(ẍ_d − J̇ q̇_d), generically; the printed "ẍ_d − J J⁻¹ ẋ_d"
    (erratum 1) does not give the identity."""
    s = generic_setting()
    red = s.reduce(eq10_difference(s))
    assert red.is_zero
    _record(proof, "eq. 10 (J̇, as eq. 5) · det² J", red)

    # Erratum 1. The printed ideal law: M J⁻¹(ẍ_d − J J⁻¹ ẋ_d) + S J⁻¹ ẋ_d + g + PD.
    lhs = laws.combined_command_sym(s.v2(s.Mh, s.Sh, s.gh), s.tau_ndob())
    pd = s.J.T * (s.D * (s.xd_d - s.J * s.qd) + s.K * (s.x_d - s.x))
    printed = s.M * s.Ji * (s.xdd_d - s.J * s.Ji * s.xd_d) + s.S * s.Ji * s.xd_d + s.g + pd
    mismatch_a = s.M * s.Ji * (s.J - s.Jdot) * s.Ji * s.xd_d
    # (a) residual with the correct q̈_d: the identity is off by exactly M J⁻¹(J − J̇)J⁻¹ ẋ_d.
    rhs_a = printed + s.dM * (s.qdd - s.qdd_d) + s.dS * (s.qd - s.qd_d)
    assert s.reduce(lhs - rhs_a - mismatch_a).is_zero
    # (b) q̈_d read with the same typo, q̈_d' = J⁻¹(ẍ_d − J J⁻¹ ẋ_d): off by M̂ J⁻¹(J − J̇)J⁻¹ ẋ_d.
    qdd_d_b = s.Ji * (s.xdd_d - s.J * s.Ji * s.xd_d)
    rhs_b = printed + s.dM * (s.qdd - qdd_d_b) + s.dS * (s.qd - s.qd_d)
    mismatch_b = s.Mh * s.Ji * (s.J - s.Jdot) * s.Ji * s.xd_d
    assert s.reduce(lhs - rhs_b - mismatch_b).is_zero
    # Neither mismatch is identically zero: cleared polynomials are nonzero, and a witness.
    assert not s.reduce(mismatch_a).is_zero and not s.reduce(mismatch_b).is_zero
    free = mismatch_a.free_symbols | mismatch_b.free_symbols
    witness = {**dict.fromkeys(free, 0), W: 1}
    witness.update({s.J[i, i]: 1 for i in range(3)})
    witness.update({s.M[i, i]: 1 for i in range(3)})
    witness.update({s.Mh[i, i]: 1 for i in range(3)})
    witness[s.xd_d[0]] = 1
    assert list(mismatch_a.xreplace(witness)) == [1, 0, 0]  # J = M = I, J̇ = 0, ẋ_d = e1
    assert list(mismatch_b.xreplace(witness)) == [1, 0, 0]
    proof.record("ERRATUM 1 (eq. 10): the printed τ_imp 'M J⁻¹{ẍ_d − J J⁻¹ ẋ_d}' must read "
                 "'M J⁻¹{ẍ_d − J̇ J⁻¹ ẋ_d}' (as eq. 5). Printed form: LHS − RHS = "
                 "M J⁻¹(J − J̇)J⁻¹ ẋ_d exactly (with q̈_d = J⁻¹(ẍ_d − J̇ q̇_d)), or "
                 "M̂ J⁻¹(J − J̇)J⁻¹ ẋ_d if q̈_d carries the same typo; both ≢ 0 "
                 "(witness J = M = M̂ = I, J̇ = 0, ẋ_d = e1 gives e1)")


def test_eq11_scenario3_v3_generic_and_erratum2(proof) -> None:
    """Eq. (11): with V3 at steady state (q̇ = q̈ = 0), τ̂_imp − τ_NDOB = Jᵀ[K(x_d − x) − D ẋ] + g
    with the TRUE g, generically; the printed final form "τ_imp + ĝ" (erratum 2) is off by
    ĝ − g."""
    full = generic_setting()
    s = full.steady()
    red = s.reduce(eq11_difference(s))
    assert red.is_zero
    _record(proof, "eq. 11 at q̇ = q̈ = 0", red)
    lhs = laws.combined_command_sym(s.v3(s.gh), s.tau_ndob())
    pd_only = s.J.T * (s.K * (s.x_d - s.x) - s.D * (s.J * s.qd))  # the underbraced τ_imp
    # The printed first line, PD + ĝ − (−g + ĝ), is right:
    assert s.reduce(lhs - (pd_only + s.gh - (-s.g + s.gh))).is_zero
    # The printed final line, PD + ĝ, differs from the combined output by exactly ĝ − g:
    assert s.reduce((pd_only + s.gh) - lhs - (s.gh - s.g)).is_zero
    assert not s.reduce(s.gh - s.g).is_zero
    # Reading τ_imp as the whole of eq. (6) (PD + g), "τ_imp + ĝ" would be off by ĝ:
    assert s.reduce((s.v3(s.g) + s.gh) - lhs - s.gh).is_zero
    # Beyond steady state: V3 + NDOB = ideal V3 + ΔM q̈ + ΔS q̇ (exact, any q̇, q̈).
    moving = laws.combined_command_sym(full.v3(full.gh), full.tau_ndob())
    assert full.reduce(moving - full.v3(full.g) - full.dM * full.qdd - full.dS * full.qd).is_zero
    proof.record("ERRATUM 2 (eq. 11): the printed '= τ_imp + ĝ' must read '= τ_imp + g' "
                 "(τ_imp the underbraced PD part): the first line PD + ĝ − (−g + ĝ) is "
                 "right, and the printed final line exceeds the combined output by "
                 "ĝ − g = −Δg (by ĝ if τ_imp is read as all of eq. 6)")
    proof.record("off steady state (proven too): V3 + NDOB = Jᵀ[K(x_d − x) − D ẋ] + g "
                 "+ ΔM q̈ + ΔS q̇")


# --------------------------------------------------------------------------------------
# 2. The PHANToM's own M, S, g, J, J̇ with true and estimated parameters
# --------------------------------------------------------------------------------------


def _phantom_record(proof) -> None:
    p, ph = phantom_parameters()
    i = layout.INDEX
    proof.record(f"true p: cavusoglu2002 + payload {p[i['payload_mass']]} kg + rotors; "
                 f"p̂: payload 0, inertial entries × (13, 7, 12, 8, 11, 9)/10 cycled "
                 f"(e.g. m_be {p[i['be.m']]} → {ph[i['be.m']]})")


@pytest.mark.parametrize("eq", ["7", "9", "10", "11"])
def test_scenarios_phantom(eq: str, proof) -> None:
    """Eqs. (7), (9), (10), (11) hold identically in (q, q̇, q̈, x_d, ẋ_d, ẍ_d, K, D) for the
    PHANToM's derived M, S, g, J, J̇ with exact true parameters and exact ±30 % wrong
    estimates (normal form of det J^n · difference modulo s_i² + c_i² − 1 is 0)."""
    s = phantom_setting()
    # Each identity, and a deliberately wrong variant that the same test must reject.
    if eq == "7":
        red = s.reduce(eq7_difference(s))
        wrong = s.tau_ndob() + laws.ndob_eq7_sym(s.M, s.S, s.g, s.Mh, s.Sh, s.gh, s.qd, s.qdd)
        what_wrong = "τ_d + eq. 7 (sign flipped)"
    elif eq == "9":
        red = s.reduce(eq9_difference(s))
        wrong = eq9_difference(s) + s.dM * s.Ji * s.Jdot * s.qd
        what_wrong = "residual with ẍ = J q̈ (J̇ q̇ dropped)"
    elif eq == "10":
        red = s.reduce(eq10_difference(s))
        wrong = eq10_difference(s) + s.M * s.Ji * (s.Jdot - s.J) * s.Ji * s.xd_d
        what_wrong = "erratum-1 form (J for J̇ in τ_imp)"
    else:
        s = s.steady()
        red = s.reduce(eq11_difference(s))
        wrong = eq11_difference(s) + s.g - s.gh
        what_wrong = "erratum-2 form (ĝ for g)"
    assert red.is_zero
    bad = s.reduce(wrong)
    assert not bad.is_zero
    proof.record(f"control: {what_wrong} is rejected ({bad.n_terms} terms remain)")
    # The estimate really is wrong (the identities are not vacuous): ΔM, Δg ≢ 0.
    assert not reduce_difference(list(s.dM), 1, torus=True).is_zero
    assert not reduce_difference(list(s.g - s.gh), 1, torus=True).is_zero
    _record(proof, f"PHANToM eq. {eq}", red)
    if eq == "7":
        _phantom_record(proof)


def test_torus_reducer_matches_normal_form(proof) -> None:
    """The ring reduction used above is derive.model_sympy.normal_form: both give the same
    remainder of det J · M̂₁₁ · J̇₁₂ for the PHANToM (a nonzero test polynomial)."""
    s = phantom_setting()
    expr = sp.expand(s.det * s.Mh[0, 0] * s.Jdot[0, 1])
    red = reduce_difference([expr], 1, torus=True)
    R, _ = _ring_for([expr])
    mine = red.polys[0].as_expr()
    theirs = ms.normal_form(expr)
    assert sp.expand(mine - theirs) == 0 and theirs != 0
    assert len(R.from_expr(theirs)) == red.n_terms
    proof.record(f"{red.n_terms} terms, identical remainders")


# --------------------------------------------------------------------------------------
# 3. The observer's own constant M̂_obs (Table I) and the observer ODE
# --------------------------------------------------------------------------------------


def test_observer_inertia_mismatch_residual(proof) -> None:
    """With the NDOB using its own M̂_obs (estimate τ_d' = M̂_obs q̈ + Ŝ q̇ + ĝ − τ) and the law
    using M̂_law, τ̂_imp − τ_d' = [right side of eq. 9 / eq. 10] + (M̂_law − M̂_obs) q̈ exactly,
    which reduces to eqs. 9 / 10 when M̂_obs = M̂_law (generic matrices)."""
    s = generic_setting()  # s.Mh plays M̂_law
    Mo = sym("mo")
    residual = (s.Mh - Mo) * s.qdd
    lhs1 = laws.combined_command_sym(s.v1(s.Mh, s.Sh, s.gh), s.tau_ndob(Mo))
    rhs1 = s.v1(s.M, s.S, s.g) + s.dM * s.Ji * (s.xdd - s.xdd_d)
    red1 = s.reduce(lhs1 - rhs1 - residual)
    lhs2 = laws.combined_command_sym(s.v2(s.Mh, s.Sh, s.gh), s.tau_ndob(Mo))
    rhs2 = s.v2(s.M, s.S, s.g) + s.dM * (s.qdd - s.qdd_d) + s.dS * (s.qd - s.qd_d)
    red2 = s.reduce(lhs2 - rhs2 - residual)
    lhs3 = laws.combined_command_sym(s.v3(s.gh), s.tau_ndob(Mo))
    red3 = s.reduce(lhs3 - s.v3(s.g) - s.dM * s.qdd - s.dS * s.qd - residual)
    assert red1.is_zero and red2.is_zero and red3.is_zero
    # The residual is really there (≢ 0) and vanishes exactly when M̂_obs = M̂_law.
    assert not s.reduce(residual).is_zero
    same = dict(zip(list(Mo), list(s.Mh), strict=True))
    assert s.reduce(residual.xreplace(same)).is_zero
    assert s.reduce((lhs1 - rhs1).xreplace(same)).is_zero
    assert s.reduce((lhs2 - rhs2).xreplace(same)).is_zero
    # The observer's estimate in this configuration: τ_d' = −(M − M̂_obs) q̈ − ΔS q̇ − Δg.
    tdp = -(s.M - Mo) * s.qdd - s.dS * s.qd - (s.g - s.gh)
    assert s.reduce(s.tau_ndob(Mo) - tdp).is_zero
    # Consequence with an exact law model (M̂_law = M, Ŝ = S, ĝ = g: the paper's simulations):
    # the closed loop M q̈ + S q̇ + g = τ̂_imp − τ_d' is M̂_obs q̈ + S q̇ + g = τ_imp (V2).
    exact = dict(zip(list(s.Mh) + list(s.Sh) + list(s.gh),
                     list(s.M) + list(s.S) + list(s.g), strict=True))
    loop = (s.tau_plant - lhs2).xreplace(exact) - (Mo * s.qdd + s.S * s.qd + s.g
                                                   - s.v2(s.M, s.S, s.g))
    assert s.reduce(loop).is_zero
    proof.record("with an exact law model, the perfect-observer closed loop of V2 is "
                 "M̂_obs q̈ + S q̇ + g = τ_imp: the arm responds as if its inertia were M̂_obs")
    proof.record("τ_d' = −(M − M̂_obs) q̈ − ΔS q̇ − Δg; V1: τ̂_imp − τ_d' = τ_imp + ΔM J⁻¹(ẍ − ẍ_d) "
                 "+ (M̂_law − M̂_obs) q̈; V2: τ_imp + ΔM(q̈ − q̈_d) + ΔS(q̇ − q̇_d) "
                 "+ (M̂_law − M̂_obs) q̈; V3: τ_imp + ΔM q̈ + ΔS q̇ + (M̂_law − M̂_obs) q̈ "
                 "= τ_imp + (M − M̂_obs) q̈ + ΔS q̇ (ΔM = M − M̂_law; τ_imp the ideal law)")
    proof.record(f"proof times {red1.seconds:.2f} / {red2.seconds:.2f} / {red3.seconds:.2f} s")


def test_observer_tracks_its_target_generic(proof) -> None:
    """For constant Y and L = Y M̂⁻¹ (eq. 8), the output τ_NDOB = z + p obeys
    d/dt τ_NDOB = ż + Y q̈ = L(τ_d' − τ_NDOB) with τ_d' = M̂ q̈ + Ŝ q̇ + ĝ − τ, identically
    in z, q̇, q̈, τ (generic Y, symmetric M̂)."""
    Y, Mo, Sh, gh = gen("y"), sym("mo"), gen("sh"), vec("gh")
    z, tau, qd, qdd = vec("z"), vec("tau"), vec("qd"), vec("qdd")
    L = laws.ndob_gain_sym(Y, Mo, Mhat_inv=Mo.adjugate() * W)
    p = laws.ndob_p_sym(Y, qd)
    zdot = laws.ndob_zdot_sym(L, z, Sh, gh, tau, qd, p)
    out = laws.ndob_output_sym(z, p)
    target = laws.ndob_disturbance_sym(Mo, Sh, gh, tau, qd, qdd)
    red = reduce_difference(list(zdot + Y * qdd - L * (target - out)),
                            Mo.det(method="berkowitz"), torus=False)
    assert red.is_zero
    _record(proof, "ż + Y q̈ − L(τ_d' − τ_NDOB) · det M̂", red)


def test_observer_fixed_point_and_table1_gain(proof) -> None:
    """At constant q̇ (q̈ = 0) and constant τ, ż = 0 has the unique solution z* for which
    τ_NDOB = z* + p = τ_d exactly (= eq. 7 + Jᵀ F_ext for the plant of eq. 1), and Table I's
    M̂ = 1e-3·I, Y = 9.58e-3·I give L = Y M̂⁻¹ = 9.58 s⁻¹·I."""
    start = time.perf_counter()
    L, Y = gen("l"), gen("y")
    z, tau, qd, Sh, gh = vec("z"), vec("tau"), vec("qd"), gen("sh"), vec("gh")
    p = laws.ndob_p_sym(Y, qd)
    zdot = laws.ndob_zdot_sym(L, z, Sh, gh, tau, qd, p)
    sol = sp.solve(list(zdot), list(z), dict=True)
    assert len(sol) == 1  # unique for generic (invertible) L
    z_star = sp.Matrix([sp.cancel(sol[0][zi]) for zi in z])
    tau_ndob = laws.ndob_output_sym(z_star, p)
    tau_d = laws.ndob_disturbance_sym(sp.zeros(3, 3), Sh, gh, tau, qd, sp.zeros(3, 1))
    assert (tau_ndob - tau_d).applyfunc(sp.expand) == sp.zeros(3, 1)
    # With the plant of eq. (1) at q̈ = 0 under an external force F: τ = S q̇ + g − Jᵀ F.
    M, S, g, Mh, J, F = sym("m"), gen("s"), vec("g"), sym("mh"), gen("j"), vec("f")
    tau_plant = S * qd + g - J.T * F
    eq7 = laws.ndob_eq7_sym(M, S, g, Mh, Sh, gh, qd, sp.zeros(3, 1))
    diff = tau_ndob.xreplace(dict(zip(tau, tau_plant, strict=True))) - (eq7 + J.T * F)
    assert diff.applyfunc(sp.expand) == sp.zeros(3, 1)
    # Table I (paper §III.B): M̂ = 1.0e-3 I, Y = 9.58e-3 I.
    Mh_t1 = sp.Rational("1.0e-3") * sp.eye(3)
    Y_t1 = sp.Rational("9.58e-3") * sp.eye(3)
    L_t1 = laws.ndob_gain_sym(Y_t1, Mh_t1)
    assert L_t1 == sp.Rational("9.58") * sp.eye(3)
    L_num = laws.ndob_gain(np.array(Y_t1, dtype=float), np.array(Mh_t1, dtype=float))
    assert np.allclose(L_num, 9.58 * np.eye(3), rtol=1e-15, atol=0)
    # Stability of the fixed point for Table I: ż = −L z + ..., eigenvalues of −L.
    eig = sorted((-L_t1).eigenvals())
    assert eig == [sp.Rational("-9.58")]
    proof.record("z* = Ŝ q̇ + ĝ − τ − Y q̇, τ_NDOB* = Ŝ q̇ + ĝ − τ = τ_d = −ΔS q̇ − Δg + Jᵀ F_ext")
    proof.record(f"Table I: L = {L_t1[0, 0]} = 9.58 s⁻¹·I (time constant "
                 f"{1 / 9.58 * 1e3:.1f} ms), ‖L_numeric − 9.58 I‖ = "
                 f"{np.abs(L_num - 9.58 * np.eye(3)).max():.1e}; "
                 f"{time.perf_counter() - start:.2f} s")


# --------------------------------------------------------------------------------------
# 4. Numeric laws (numpy) against the symbolic laws (SymPy model, lambdified)
# --------------------------------------------------------------------------------------

_N_STATES = 200
_REL_TOL = 1e-12


@cache
def _symbolic_law_functions() -> dict[str, object]:
    """The symbolic laws on the symbolic PHANToM model, lambdified in (q, q̇, q̈, p, p̂, …)."""
    m = ms.derive_model()
    ph_syms = [sp.Symbol(f"hat_{s.name}", real=True) for s in ms.P_SYMBOLS]
    hat = dict(zip(ms.P_SYMBOLS, ph_syms, strict=True))
    qd, qdd = sp.Matrix(ms.QD), sp.Matrix(ms.QDD)
    x_d, xd_d, xdd_d, K, D = vec("xdes"), vec("vdes"), vec("ades"), sym("k"), sym("d")
    Mh, Sh, gh = m.M.xreplace(hat), m.S.xreplace(hat), m.g.xreplace(hat)
    Ji = m.J.adjugate() / m.J.det(method="berkowitz")
    exprs = {
        "v1": laws.impedance_v1_sym(Mh, Sh, gh, m.J, m.Jdot, qd, m.x, x_d, xd_d, xdd_d, K, D,
                                    J_inv=Ji),
        "v2": laws.impedance_v2_sym(Mh, Sh, gh, m.J, m.Jdot, qd, m.x, x_d, xd_d, xdd_d, K, D,
                                    J_inv=Ji),
        "v3": laws.impedance_v3_sym(gh, m.J, qd, m.x, x_d, K, D),
        "eq7": laws.ndob_eq7_sym(m.M, m.S, m.g, Mh, Sh, gh, qd, qdd),
    }
    k_syms = sorted(K.free_symbols, key=lambda s: s.name)
    d_syms = sorted(D.free_symbols, key=lambda s: s.name)
    args = [list(ms.Q), list(ms.QD), list(ms.QDD), list(ms.P_SYMBOLS), ph_syms, list(x_d),
            list(xd_d), list(xdd_d), k_syms, d_syms]
    return {k: sp.lambdify(args, e, modules="numpy", cse=True) for k, e in exprs.items()}


def _sym_from_upper(u: np.ndarray) -> np.ndarray:
    """Symmetric matrix from (a11, a12, a13, a22, a23, a33) in the order of sym()'s names."""
    a = np.empty((3, 3))
    idx = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]
    for v, (i, j) in zip(u, idx, strict=True):
        a[i, j] = a[j, i] = v
    return a


def test_numeric_laws_match_symbolic(proof) -> None:
    """The numpy laws of verify.laws (V1, V2, V3, eq. 7 and the NDOB's eq. 8 pieces), fed the
    lambdified SymPy model, equal the symbolic laws on the symbolic model to 1e-12 relative
    at 200 random states (random p, p̂, references and SPD gains)."""
    start = time.perf_counter()
    fns = _symbolic_law_functions()
    nm = support.numeric_model()
    rng = np.random.default_rng(20240611)
    p0 = support.pvec("cavusoglu2002", payload=0.022, rotor=True)
    qs = support.sample_q(rng, _N_STATES)
    worst = dict.fromkeys(["v1", "v2", "v3", "eq7", "ndob"], 0.0)
    conds = []
    for q in qs:
        p, ph = support.perturbed(p0, rng), support.perturbed(p0, rng)
        qd, qdd = rng.uniform(-2, 2, 3), rng.uniform(-20, 20, 3)
        x = nm.x(q, qd, p)
        x_d, xd_d, xdd_d = x + rng.uniform(-0.05, 0.05, 3), rng.uniform(-0.3, 0.3, 3), \
            rng.uniform(-2, 2, 3)
        A, B = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
        K, D = 10 * A @ A.T + np.eye(3), B @ B.T + 0.1 * np.eye(3)
        k_u = K[np.triu_indices(3)]
        d_u = D[np.triu_indices(3)]
        sym_args = (q, qd, qdd, p, ph, x_d, xd_d, xdd_d, k_u, d_u)
        J, Jdot = nm.J(q, qd, p), nm.Jdot(q, qd, p)
        Mh, Sh, gh = nm.M(q, qd, ph), nm.S(q, qd, ph), nm.g(q, qd, ph)
        conds.append(np.linalg.cond(J))
        num = {
            "v1": laws.impedance_v1(Mh, Sh, gh, J, Jdot, qd, x, x_d, xd_d, xdd_d, K, D),
            "v2": laws.impedance_v2(Mh, Sh, gh, J, Jdot, qd, x, x_d, xd_d, xdd_d, K, D),
            "v3": laws.impedance_v3(gh, J, qd, x, x_d, K, D),
            "eq7": laws.ndob_eq7(nm.M(q, qd, p), nm.S(q, qd, p), nm.g(q, qd, p), Mh, Sh, gh,
                                 qd, qdd),
        }
        for key, val in num.items():
            ref = np.asarray(fns[key](*sym_args), dtype=float).ravel()
            worst[key] = max(worst[key], np.abs(val - ref).max() / np.abs(ref).max())
        # NDOB (eq. 8) pieces against their symbolic forms on random matrices.
        Mo = _sym_from_upper(rng.uniform(-1e-4, 1e-4, 6)) + 1e-3 * np.eye(3)
        Y = rng.normal(size=(3, 3)) * 1e-2
        z, tau = rng.normal(size=3), rng.normal(size=3)
        L = laws.ndob_gain(Y, Mo)
        pv = laws.ndob_p(Y, qd)
        zdot = laws.ndob_zdot(L, z, Sh, gh, tau, qd, pv)
        tau_d = laws.ndob_disturbance(Mo, Sh, gh, tau, qd, qdd)
        S_, M_ = sp.Matrix, sp.Matrix
        L_ref = laws.ndob_gain_sym(M_(Y), M_(Mo))
        zdot_ref = laws.ndob_zdot_sym(L_ref, S_(z), M_(Sh), S_(gh), S_(tau), S_(qd),
                                      laws.ndob_p_sym(M_(Y), S_(qd)))
        td_ref = laws.ndob_disturbance_sym(M_(Mo), M_(Sh), S_(gh), S_(tau), S_(qd), S_(qdd))
        out_ref = laws.ndob_output_sym(S_(z), S_(pv))
        for val, ref in ((L, L_ref), (zdot, zdot_ref), (tau_d, td_ref),
                         (laws.ndob_output(z, pv), out_ref)):
            r = np.array(ref, dtype=float).reshape(np.shape(val))
            worst["ndob"] = max(worst["ndob"], np.abs(val - r).max() / np.abs(r).max())
    assert all(v < _REL_TOL for v in worst.values()), worst
    proof.record(", ".join(f"{k} {v:.1e}" for k, v in worst.items())
                 + f" (max relative error over {_N_STATES} states)")
    proof.record(f"cond(J) in [{min(conds):.1f}, {max(conds):.1f}]; "
                 f"{time.perf_counter() - start:.2f} s")
