"""Translate a CasADi SX Function into exact SymPy expressions, instruction by instruction.

This is what lets ``verify`` *prove* (not sample) that the graph CasADi emits as C equals
the SymPy derivation: every instruction of the SX algorithm is replayed in SymPy, with
floating-point constants turned into the exact rationals they represent (CasADi stores
the constants of our graphs as binary doubles such as 0.5 and 2; ``nsimplify`` is not
used, so no constant is guessed).
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import sympy as sp

_BINARY = {
    ca.OP_ADD: lambda a, b: a + b,
    ca.OP_SUB: lambda a, b: a - b,
    ca.OP_MUL: lambda a, b: a * b,
    ca.OP_DIV: lambda a, b: a / b,
}
_UNARY = {
    ca.OP_NEG: lambda a: -a,
    ca.OP_SIN: sp.sin,
    ca.OP_COS: sp.cos,
    ca.OP_SQ: lambda a: a * a,
    ca.OP_TWICE: lambda a: 2 * a,
    ca.OP_INV: lambda a: 1 / a,
    ca.OP_ASSIGN: lambda a: a,
}


def function_to_sympy(f: ca.Function, inputs: Sequence[Sequence[sp.Expr]]) -> list[list[sp.Expr]]:
    """Evaluate the SX Function ``f`` on SymPy inputs (one flat list per input).

    Returns one flat list (the nonzeros, in CasADi order) per output.
    """
    if not f.is_a("SXFunction"):
        raise TypeError("only SX functions can be translated")
    work: dict[int, sp.Expr] = {}
    outputs = [[sp.Integer(0)] * f.nnz_out(i) for i in range(f.n_out())]
    for k in range(f.n_instructions()):
        op = f.instruction_id(k)
        ins = f.instruction_input(k)
        outs = f.instruction_output(k)
        if op == ca.OP_INPUT:
            work[outs[0]] = sp.sympify(inputs[ins[0]][ins[1]])
        elif op == ca.OP_OUTPUT:
            outputs[outs[0]][outs[1]] = work[ins[0]]
        elif op == ca.OP_CONST:
            work[outs[0]] = sp.Rational(f.instruction_constant(k))
        elif op in _BINARY:
            work[outs[0]] = _BINARY[op](work[ins[0]], work[ins[1]])
        elif op in _UNARY:
            work[outs[0]] = _UNARY[op](work[ins[0]])
        elif op in (ca.OP_POW, ca.OP_CONSTPOW):
            work[outs[0]] = work[ins[0]] ** work[ins[1]]
        else:
            raise ValueError(f"unsupported SX operation {op} at instruction {k}")
    return outputs
