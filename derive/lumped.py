"""Lumped-parameter form of M(q) and g(q), computed from the SymPy energy derivation.

In the normal form of ``model_sympy`` every entry of M and g is a sum of trigonometric
monomials in (s2, c2, s3, c3) whose coefficients are polynomials in p. Those coefficient
polynomials are the model's lumped (base) parameters ``pi``: the generated hot path
evaluates them once (``ph15_gen_lump``) and then needs only a few multiply-adds per entry,
where the energy form re-derives every body's contribution at each call (3.5x the
operations: 824 against 237, both with CSE; README, verify/test_readme.py). Nothing here
is typed in: the coefficients are read off the derivation, and ``verify`` proves that the
code graph built from them equals both energy derivations.

Coefficients equal up to sign share one pi entry (e.g. M23's c2c3 and s2s3 terms).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from derive import model_sympy as ms

_GEN_NAMES = ("s1", "s2", "s3", "c1", "c2", "c3")


@dataclass(frozen=True)
class Term:
    """sign * pi[index] * prod(trig_gens ** exponents)."""

    sign: int
    index: int
    exponents: tuple[int, ...]  # over (s1, s2, s3, c1, c2, c3)


@dataclass(frozen=True)
class LumpedModel:
    """pi definitions and the entries of M (upper triangle) and g as sums of terms."""

    names: tuple[str, ...]  # e.g. "M11_c2c2", plus "l1", "l2" for the kinematics
    exprs: tuple[sp.Expr, ...]  # pi_k as a polynomial in the p symbols
    M: dict[tuple[int, int], tuple[Term, ...]]  # (i, j) with i <= j, zero-based
    g: tuple[tuple[Term, ...], ...]


def monomial_name(exponents: tuple[int, ...]) -> str:
    parts = []
    for name, e in zip(_GEN_NAMES, exponents, strict=True):
        parts.extend([name] * e)
    return "".join(parts) if parts else "1"


@cache
def lumped_model() -> LumpedModel:
    """Read pi and the term structure off the normal forms of the derived M and g."""
    model = ms.derive_model()
    names: list[str] = ["l1", "l2"]
    exprs: list[sp.Expr] = [ms.P["l1"], ms.P["l2"]]
    index: dict[sp.Expr, int] = {}

    def terms_of(expr: sp.Expr, label: str) -> tuple[Term, ...]:
        nf = ms.normal_form(expr)
        if nf == 0:
            return ()
        out = []
        for exps, coeff in sp.Poly(nf, *ms.S_TRIG, *ms.C_TRIG).terms():
            coeff = sp.expand(coeff)
            if coeff == 0:
                continue
            if coeff in index:
                out.append(Term(1, index[coeff], exps))
            elif -coeff in index:
                out.append(Term(-1, index[-coeff], exps))
            else:
                index[coeff] = len(exprs)
                names.append(f"{label}_{monomial_name(exps)}")
                exprs.append(coeff)
                out.append(Term(1, index[coeff], exps))
        return tuple(out)

    M = {(i, j): terms_of(model.M[i, j], f"M{i + 1}{j + 1}") for i in range(3) for j in range(i, 3)}
    g = tuple(terms_of(model.g[i], f"g{i + 1}") for i in range(3))
    return LumpedModel(tuple(names), tuple(exprs), M, g)
