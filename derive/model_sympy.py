"""The PHANToM model in SymPy, derived from energies in the world frame (for proofs).

This derivation deliberately differs in method from ``model_casadi``:

* points are differentiated in world coordinates (``O + R_y(q1) w``), not in turret axes;
* body angular velocities come from ``vee(R^T R_dot)`` of the full world rotation
  ``R = R_y(q1) R_x(-q_k)`` (phantom_model.md §2.1), not from the composition rule;
* derivatives are SymPy's symbolic ``diff``, not algorithmic differentiation.

Trigonometric expressions are compared in a normal form that always terminates: sin(q_i)
and cos(q_i) are renamed to the polynomial variables s_i and c_i and every polynomial is
reduced modulo the ideal (s_i^2 + c_i^2 - 1), for which {s_i^2 + c_i^2 - 1} is a Groebner
basis (leading terms s_i^2 are pairwise coprime), so the remainder is unique and an
expression is identically zero on the torus if and only if its normal form is 0.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache

import sympy as sp

from derive import layout
from derive import mechanism as mech

Q = sp.symbols("q1:4", real=True)
QD = sp.symbols("qd1:4", real=True)
QDD = sp.symbols("qdd1:4", real=True)
S_TRIG = sp.symbols("s1:4", real=True)
C_TRIG = sp.symbols("c1:4", real=True)


def param_symbol(name: str) -> sp.Symbol:
    """SymPy symbol of entry ``name`` of p (``be.Ixx`` -> ``be_Ixx``)."""
    return sp.Symbol(name.replace(".", "_"), real=True)


P_SYMBOLS: tuple[sp.Symbol, ...] = tuple(param_symbol(n) for n in layout.NAMES)
P: dict[str, sp.Symbol] = dict(zip(layout.NAMES, P_SYMBOLS, strict=True))


def time_derivative(expr: sp.Expr, order: int = 1) -> sp.Expr:
    """d/dt along q(t) with qdot = QD (and qddot = QDD for terms containing QD)."""
    out = sum(sp.diff(expr, Q[i]) * QD[i] for i in range(3))
    out += sum(sp.diff(expr, QD[i]) * QDD[i] for i in range(3))
    return out if order == 1 else time_derivative(out, order - 1)


def vee(m: sp.Matrix) -> sp.Matrix:
    """Vector of a skew-symmetric matrix: vee([w]x) = w."""
    return sp.Matrix([m[2, 1], m[0, 2], m[1, 0]])


@dataclass(frozen=True)
class SympyModel:
    """Derived expressions, as functions of Q, QD and the p symbols P."""

    kinetic: sp.Expr
    potential: sp.Expr
    x: sp.Matrix
    J: sp.Matrix
    Jdot: sp.Matrix
    M: sp.Matrix
    S: sp.Matrix
    g: sp.Matrix
    omega_body: dict[str, sp.Matrix]


def _mat(m: mech.Mat) -> sp.Matrix:
    return sp.Matrix([list(row) for row in m])


@cache
def derive_model(bodies: tuple[mech.BodySpec, ...] = mech.PHANTOM_BODIES) -> SympyModel:
    """Derive the model from T and U in world coordinates (see the module docstring)."""
    c = [sp.cos(qi) for qi in Q]
    s = [sp.sin(qi) for qi in Q]
    qd = sp.Matrix(QD)
    rot_turret = _mat(mech.rot_y(c[0], s[0]))

    def world(w: mech.Vec) -> sp.Matrix:
        return sp.Matrix(mech.to_world(c, s, P, w))

    def velocity(point: sp.Matrix) -> sp.Matrix:
        return point.jacobian(sp.Matrix(Q)) * qd

    kinetic = sp.Rational(1, 2) * P["turret_Iyy"] * QD[0] ** 2
    potential = sp.Integer(0)
    omega_body: dict[str, sp.Matrix] = {}
    for spec in bodies:
        com = world(mech.com_in_turret(spec, P, c, s))
        v = velocity(com)
        rot = rot_turret * _mat(mech.body_rotation_in_turret(spec, c, s))
        rot_dot = sum((sp.diff(rot, Q[i]) * QD[i] for i in range(3)), sp.zeros(3, 3))
        omega = vee((rot.T * rot_dot).applyfunc(lambda e: from_polynomial(normal_form(e))))
        omega_body[spec.name] = omega
        inertia = _mat(mech.inertia_com(spec, P))
        m = P[f"{spec.name}.m"]
        kinetic += sp.Rational(1, 2) * m * (v.T * v)[0]
        kinetic += sp.Rational(1, 2) * (omega.T * inertia * omega)[0]
        potential += m * com[1]

    tip = world(mech.tip_in_turret(P, c, s))
    v_tip = velocity(tip)
    kinetic += sp.Rational(1, 2) * P["payload_mass"] * (v_tip.T * v_tip)[0]
    potential += P["payload_mass"] * tip[1]
    for k in range(3):
        kinetic += sp.Rational(1, 2) * P[f"rotor_{k + 1}"] * QD[k] ** 2
    potential = P["gravity"] * potential

    M = sp.hessian(kinetic, QD)
    g = sp.Matrix([sp.diff(potential, qi) for qi in Q])
    S = christoffel_matrix(M)
    x = tip
    J = x.jacobian(sp.Matrix(Q))
    Jdot = sum((sp.diff(J, Q[i]) * QD[i] for i in range(3)), sp.zeros(3, 3))
    return SympyModel(kinetic, potential, x, J, Jdot, M, S, g, omega_body)


def christoffel_matrix(M: sp.Matrix) -> sp.Matrix:
    """S_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qd_i (first kind)."""
    S = sp.zeros(3, 3)
    for k in range(3):
        for j in range(3):
            S[k, j] = sum(
                sp.Rational(1, 2)
                * (sp.diff(M[k, j], Q[i]) + sp.diff(M[k, i], Q[j]) - sp.diff(M[i, j], Q[k]))
                * QD[i]
                for i in range(3)
            )
    return S


# --- normal form on the torus -------------------------------------------------------------

_TRIG_SUBS = {
    **{sp.sin(Q[i]): S_TRIG[i] for i in range(3)},
    **{sp.cos(Q[i]): C_TRIG[i] for i in range(3)},
}
_TRIG_GENS = S_TRIG + C_TRIG


def to_polynomial(expr: sp.Expr) -> sp.Expr:
    """Rename sin(q_i) -> s_i and cos(q_i) -> c_i (expr must be polynomial in them)."""
    expr = sp.sympify(expr)
    expr = sp.expand_trig(expr) if expr.has(sp.sin, sp.cos) else expr
    out = expr.xreplace(_TRIG_SUBS)
    if out.has(*Q):
        raise ValueError("expression is not a polynomial in sin(q_i), cos(q_i)")
    return out


def normal_form(expr: sp.Expr) -> sp.Expr:
    """Unique remainder of expr modulo (s_i^2 + c_i^2 - 1), expanded.

    ``expr`` may contain sin(q_i), cos(q_i) (and sums of angles, expanded first) or the
    polynomial variables directly. Terminates: each step lowers the degree in some s_i.
    """
    poly = sp.Poly(sp.expand(to_polynomial(expr)), *_TRIG_GENS)
    terms: dict[tuple[int, ...], sp.Expr] = {}
    for monom, coeff in poly.terms():
        for mono2, coeff2 in _reduce_monomial(monom):
            terms[mono2] = terms.get(mono2, 0) + coeff * coeff2
    out = sp.Integer(0)
    for monom, coeff in terms.items():
        coeff = sp.expand(coeff)
        if coeff != 0:
            out += coeff * sp.prod(g**e for g, e in zip(_TRIG_GENS, monom, strict=True))
    return out


def _reduce_monomial(monom: tuple[int, ...]) -> list[tuple[tuple[int, ...], sp.Expr]]:
    """s_i^e = s_i^(e mod 2) (1 - c_i^2)^(e div 2), as a list of (monomial, coefficient)."""
    out: list[tuple[tuple[int, ...], sp.Expr]] = [(tuple(monom), sp.Integer(1))]
    for i in range(3):
        nxt: list[tuple[tuple[int, ...], sp.Expr]] = []
        for mono, coeff in out:
            e = mono[i]
            if e < 2:
                nxt.append((mono, coeff))
                continue
            half = e // 2
            for k in range(half + 1):  # (1 - c^2)^half = sum binom (-1)^k c^(2k)
                new = list(mono)
                new[i] = e % 2
                new[3 + i] = mono[3 + i] + 2 * k
                nxt.append((tuple(new), coeff * sp.binomial(half, k) * (-1) ** k))
        out = nxt
    return out


def from_polynomial(expr: sp.Expr) -> sp.Expr:
    """Inverse of ``to_polynomial``: s_i -> sin(q_i), c_i -> cos(q_i)."""
    back = {
        **{S_TRIG[i]: sp.sin(Q[i]) for i in range(3)},
        **{C_TRIG[i]: sp.cos(Q[i]) for i in range(3)},
    }
    return sp.sympify(expr).xreplace(back)


def is_identically_zero(expr: sp.Expr) -> bool:
    """True iff expr vanishes for all q (exact; see the module docstring)."""
    return normal_form(expr) == 0


def matrix_normal_form(m: sp.Matrix) -> sp.Matrix:
    return m.applyfunc(normal_form)


def all_zero(exprs: Iterable[sp.Expr]) -> bool:
    return all(is_identically_zero(e) for e in exprs)
