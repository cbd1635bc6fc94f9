"""The CasADi SX graphs that are emitted as C (``derive.codegen``).

* ``lump(p) -> pi``: the lumped parameters of ``derive.lumped`` (polynomials in p).
* ``dynamics(q, qd, pi)``: x, J, Jdot, M, S, g sharing one sin/cos per joint.
  M and g are the lumped sums; S is formed from that M by CasADi's algorithmic
  differentiation with the Christoffel symbols of the first kind,
  S_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qd_i (design_notes.md §2);
  x(q) = O + R_y(q1) (l1 u(q2) + l2 v(q3)) (phantom_model.md §1.1), J = dx/dq and
  Jdot = sum_i dJ/dq_i qd_i by AD.
* The per-quantity functions of p (fk, jac, jacdot, mass, coriolis, gravity) compose the
  above with ``lump``; ``verify`` proves all of them equal to the energy derivations.

Output layout: every matrix is emitted dense and ROW-MAJOR (A[3*i + j] = A_ij).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import casadi as ca
import sympy as sp

from derive import layout
from derive import lumped as lm
from derive import mechanism as mech
from derive import model_sympy as ms


@dataclass(frozen=True)
class CodeGraphs:
    q: ca.SX
    qd: ca.SX
    p: ca.SX
    pi: ca.SX
    lump: ca.SX  # pi as a function of p
    outputs: dict[str, ca.SX]  # x, J, Jdot, M, S, g as functions of (q, qd, pi)


def sympy_to_sx(expr: sp.Expr, symbols: dict[sp.Symbol, ca.SX]) -> ca.SX:
    """Translate a polynomial SymPy expression (Add/Mul/Pow with integer exponents)."""
    if expr.is_Symbol:
        return symbols[expr]
    if expr.is_Integer or expr.is_Rational:
        return ca.SX(float(expr))
    if expr.is_Add:
        out = ca.SX(0)
        for arg in expr.args:
            out = out + sympy_to_sx(arg, symbols)
        return out
    if expr.is_Mul:
        out = ca.SX(1)
        for arg in expr.args:
            out = out * sympy_to_sx(arg, symbols)
        return out
    if expr.is_Pow and expr.exp.is_Integer and int(expr.exp) > 0:
        base = sympy_to_sx(expr.base, symbols)
        out = base
        for _ in range(int(expr.exp) - 1):
            out = out * base
        return out
    raise ValueError(f"not a polynomial term: {expr!r}")


def row_major(m: ca.SX) -> ca.SX:
    """Dense column vector of m in row-major order."""
    return ca.vec(ca.densify(m).T)


@cache
def code_graphs() -> CodeGraphs:
    model = lm.lumped_model()
    q = ca.SX.sym("q", 3)
    qd = ca.SX.sym("qd", 3)
    p = ca.SX.sym("p", layout.NP)
    pi = ca.SX.sym("pi", len(model.names))
    p_map = {ms.P[name]: p[i] for i, name in enumerate(layout.NAMES)}
    lump = ca.vertcat(*[sympy_to_sx(e, p_map) for e in model.exprs])

    c = [ca.cos(q[i]) for i in range(3)]
    s = [ca.sin(q[i]) for i in range(3)]
    gens = s + c

    def build(terms: tuple[lm.Term, ...]) -> ca.SX:
        out = ca.SX(0)
        for term in terms:
            mono = ca.SX(1)
            for gen, e in zip(gens, term.exponents, strict=True):
                for _ in range(e):
                    mono = mono * gen
            out = out + term.sign * pi[term.index] * mono
        return out

    M = ca.SX(3, 3)
    for (i, j), terms in model.M.items():
        M[i, j] = build(terms)
        M[j, i] = M[i, j]
    g = ca.vertcat(*[build(t) for t in model.g])
    dM = [ca.reshape(ca.jacobian(ca.vec(M), q[i]), 3, 3) for i in range(3)]
    S = ca.SX(3, 3)
    for k in range(3):
        for j in range(3):
            S[k, j] = sum(0.5 * (dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * qd[i] for i in range(3))
    lengths = {"l1": pi[model.names.index("l1")], "l2": pi[model.names.index("l2")]}
    x = ca.vertcat(*mech.to_world(c, s, lengths, mech.tip_in_turret(lengths, c, s)))
    J = ca.jacobian(x, q)
    Jdot = ca.reshape(ca.jtimes(ca.vec(J), q, qd), 3, 3)
    outputs = {
        "x": ca.densify(x),
        "J": row_major(J),
        "Jdot": row_major(Jdot),
        "M": row_major(M),
        "S": row_major(S),
        "g": ca.densify(g),
    }
    return CodeGraphs(q, qd, p, pi, lump, outputs)


def with_p(expr: ca.SX, graphs: CodeGraphs) -> ca.SX:
    """Substitute pi = lump(p): the same expression as a function of (q, qd, p)."""
    return ca.substitute(expr, graphs.pi, graphs.lump)
