"""The three derivations agree exactly: CasADi energy model, SymPy energy model, code graph.

Each CasADi SX graph is replayed instruction by instruction in SymPy
(derive.sx_to_sympy) and the difference to the SymPy world-frame derivation is reduced to
its normal form modulo s_i^2 + c_i^2 - 1, which is 0 exactly when the two agree for every
q, qd and p (derive.model_sympy). No sampling is involved.
"""

from __future__ import annotations

import time

import casadi as ca
import pytest
import sympy as sp

from derive import codegen, model_casadi
from derive import model_sympy as ms
from derive.sx_to_sympy import function_to_sympy

QUANTITIES = ("x", "J", "Jdot", "M", "S", "g")


def _reference(name: str) -> list[sp.Expr]:
    m = ms.derive_model()
    return list(getattr(m, name))  # SymPy matrices flatten row-major


def _prove_equal(outputs: list[sp.Expr], reference: list[sp.Expr]) -> int:
    assert len(outputs) == len(reference)
    nonzero = [
        k
        for k, (a, b) in enumerate(zip(outputs, reference, strict=True))
        if not ms.is_identically_zero(a - b)
    ]
    assert not nonzero, f"entries differ: {nonzero}"
    return len(outputs)


def test_casadi_energy_model_equals_sympy_model(proof) -> None:
    """The CasADi derivation (turret-frame velocities, AD) equals the SymPy derivation
    (world frame, vee(R^T Rdot), symbolic diff) for x, J, Jdot, M, S, g, symbolically."""
    m = model_casadi.derive_model()
    exprs = [ca.vec(getattr(m, n).T) for n in QUANTITIES]  # row-major like SymPy
    f = ca.Function("energy", [m.q, m.qd, m.p], exprs)
    start = time.perf_counter()
    outs = function_to_sympy(f, [list(ms.Q), list(ms.QD), list(ms.P_SYMBOLS)])
    n = sum(_prove_equal(o, _reference(name)) for o, name in zip(outs, QUANTITIES, strict=True))
    proof.record(f"{n} entries identical; {time.perf_counter() - start:.2f} s")


@pytest.mark.parametrize("name", [s.name for s in codegen.FUNCTIONS if s.name != "lump"])
def test_code_graph_equals_sympy_model(name: str, proof) -> None:
    """Every emitted function's SX graph (lumped form, composed with lump(p) where it
    takes p) equals the SymPy energy derivation, symbolically."""
    f = codegen.casadi_functions()[name]
    spec = next(s for s in codegen.FUNCTIONS if s.name == name)
    symbols = {"q": list(ms.Q), "qd": list(ms.QD), "p": list(ms.P_SYMBOLS)}
    if "pi" in spec.inputs:
        lump = function_to_sympy(codegen.casadi_functions()["lump"], [list(ms.P_SYMBOLS)])[0]
        symbols["pi"] = lump
    start = time.perf_counter()
    outs = function_to_sympy(f, [symbols[i] for i in spec.inputs])
    n = sum(_prove_equal(o, _reference(q)) for o, q in zip(outs, spec.outputs, strict=True))
    proof.record(
        f"{name}{spec.inputs} -> {spec.outputs}: {n} entries identical; "
        f"{f.n_instructions()} SX instructions; {time.perf_counter() - start:.2f} s"
    )


def test_lumped_parameters_are_polynomials_of_p(proof) -> None:
    """The lumped parameters pi(p) emitted as lump() are exactly the coefficient
    polynomials read off the derivation."""
    from derive import lumped

    model = lumped.lumped_model()
    got = function_to_sympy(codegen.casadi_functions()["lump"], [list(ms.P_SYMBOLS)])[0]
    assert len(got) == len(model.exprs)
    for a, b in zip(got, model.exprs, strict=True):
        assert sp.expand(a - b) == 0
    n_terms = sum(len(t) for t in model.M.values()) + sum(len(t) for t in model.g)
    proof.record(f"{len(model.names)} lumped parameters; M and g use {n_terms} terms")
