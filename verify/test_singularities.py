"""Singular poses: det J symbolically, its zero set in the joint box, and no partial
function (division, sqrt, log, ...) anywhere in the generated code (design_notes.md §1).

det J is derived from the SymPy model (derive.model_sympy) and factorised; the
factorisation is proved by the exact normal form modulo s_i^2 + c_i^2 - 1. Each factor's
zero set is then located in the device joint box (params file [device], phantom_model.md
§1.4), without and with the theta3 - theta2 coupling limits, by arguments that are exact
up to floating-point rounding (monotonicity/unimodality plus a Lipschitz bound on a grid):

* cos(q2 - q3) depends only on d = q3 - q2, whose range over the (coupled) box is an
  interval computed from the limits; cos is even and decreasing on [0, pi].
* r = l1 cos q2 + l2 sin q3 (the signed distance of the tip from the turret axis): for
  fixed q2, q3 ranges over an interval I(q2) inside (-pi/2, 3 pi/2), where sin has no
  interior local minimum, so min_{q3 in I(q2)} r is attained at an end of I(q2). That
  one-dimensional function of q2 is Lipschitz with constant l1 + l2, so its minimum on a
  grid of spacing h is within (l1 + l2) h / 2 of the true minimum.

Finally every generated kernel is shown to contain only +, -, *, negation, squaring,
doubling, sin and cos (CasADi instruction lists and the C text), so no generated
expression can divide by zero or leave its domain at any pose, singular or not: J is
never inverted by the generated code; inverting it is the runtime's job, which must guard
it (design_notes.md §1: "Never divide by a vanishing determinant").
"""

from __future__ import annotations

import collections
import math
import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from derive import codegen, layout
from derive import model_sympy as ms
from verify import support

GENERATED = Path(__file__).resolve().parents[1] / "generated"

q1, q2, q3 = ms.Q
L1, L2 = ms.P["l1"], ms.P["l2"]
#: r of phantom_model.md §1.1 (transcribed): r = l1 c2 + l2 s3.
R_EXPR = L1 * sp.cos(q2) + L2 * sp.sin(q3)

#: SX operations that are total functions on the reals (no pole, no domain restriction).
TOTAL_OPS = {
    ca.OP_INPUT,
    ca.OP_OUTPUT,
    ca.OP_CONST,
    ca.OP_ASSIGN,
    ca.OP_ADD,
    ca.OP_SUB,
    ca.OP_MUL,
    ca.OP_NEG,
    ca.OP_SQ,
    ca.OP_TWICE,
    ca.OP_SIN,
    ca.OP_COS,
}
#: Partial operations named by the issue; all must be absent.
PARTIAL_OPS = {
    "div": ca.OP_DIV,
    "inv": ca.OP_INV,
    "sqrt": ca.OP_SQRT,
    "log": ca.OP_LOG,
    "acos": ca.OP_ACOS,
    "asin": ca.OP_ASIN,
    "atan2": ca.OP_ATAN2,
    "pow": ca.OP_POW,
    "constpow": ca.OP_CONSTPOW,
    "tan": ca.OP_TAN,
    "fmod": ca.OP_FMOD,
}
OP_NAMES = {getattr(ca, n): n[3:].lower() for n in dir(ca) if n.startswith("OP_")}


@cache
def _det() -> tuple[sp.Expr, sp.Expr]:
    """(det J as derived, its factorised form found by SymPy)."""
    det = ms.derive_model().J.det(method="berkowitz")
    return det, sp.factor(sp.simplify(det))


def _lengths(set_name: str) -> tuple[float, float]:
    p = support.pvec(set_name)
    return float(p[layout.INDEX["l1"]]), float(p[layout.INDEX["l2"]])


def _box_q23(coupled: bool) -> tuple[float, float, float, float, float, float]:
    lo, hi = support.joint_box()
    clo, chi = support.coupling_limits() if coupled else (-math.inf, math.inf)
    return float(lo[1]), float(hi[1]), float(lo[2]), float(hi[2]), clo, chi


def _q3_interval(q2: np.ndarray, coupled: bool) -> tuple[np.ndarray, np.ndarray]:
    """Ends of I(q2) = {q3 : (q2, q3) in the (coupled) box}; empty where a > b."""
    _, _, lo3, hi3, clo, chi = _box_q23(coupled)
    return np.maximum(lo3, q2 + clo), np.minimum(hi3, q2 + chi)


def _in_box(q2v: float, q3v: float, coupled: bool) -> bool:
    lo2, hi2, lo3, hi3, clo, chi = _box_q23(coupled)
    return lo2 <= q2v <= hi2 and lo3 <= q3v <= hi3 and clo <= q3v - q2v <= chi


@dataclass(frozen=True)
class RAnalysis:
    r_min: float  # certified: true min >= r_min - slack
    r_max: float
    slack: float  # (l1 + l2) h / 2
    argmin: tuple[float, float]  # (q2, q3)
    zero_q2: tuple[float, float] | None  # grid estimate of the q2 range of {r = 0}


def _analyse_r(l1: float, l2: float, coupled: bool, n: int = 200_001) -> RAnalysis:
    lo2, hi2, lo3, hi3, _, _ = _box_q23(coupled)
    # the unimodality argument needs I(q2) inside (-pi/2, 3 pi/2)
    assert -math.pi / 2 < lo3 and hi3 < 3 * math.pi / 2
    q2 = np.linspace(lo2, hi2, n)
    a, b = _q3_interval(q2, coupled)
    ok = a <= b
    q2, a, b = q2[ok], a[ok], b[ok]
    sa, sb = np.sin(a), np.sin(b)
    smin = np.minimum(sa, sb)
    smax = np.where((a <= math.pi / 2) & (math.pi / 2 <= b), 1.0, np.maximum(sa, sb))
    rmin = l1 * np.cos(q2) + l2 * smin
    rmax = l1 * np.cos(q2) + l2 * smax
    k = int(np.argmin(rmin))
    argmin = (float(q2[k]), float(a[k] if sa[k] <= sb[k] else b[k]))
    has_zero = (rmin <= 0.0) & (rmax >= 0.0)
    zero_q2 = (float(q2[has_zero].min()), float(q2[has_zero].max())) if has_zero.any() else None
    h = (hi2 - lo2) / (n - 1)
    return RAnalysis(float(rmin.min()), float(rmax.max()), (l1 + l2) * h / 2, argmin, zero_q2)


def _r(l1: float, l2: float, q2v: float, q3v: float) -> float:
    return l1 * math.cos(q2v) + l2 * math.sin(q3v)


def _rank_deficiency(set_name: str, q2v: float, q3v: float) -> float:
    """sigma_min / sigma_max of J (SymPy model, numeric) at (q1 = 0.3, q2, q3)."""
    J = support.numeric_model().J([0.3, q2v, q3v], np.zeros(3), support.pvec(set_name))
    sv = np.linalg.svd(J, compute_uv=False)
    return float(sv[-1] / sv[0])


def test_det_J_factorisation(proof) -> None:
    """det J depends on q2, q3, l1, l2 only and factorises as l1 l2 (l1 cos q2 + l2 sin q3)
    cos(q2 - q3), proved exactly; r = l1 cos q2 + l2 sin q3 is the tip's distance from the
    turret axis."""
    det, factored = _det()
    assert ms.normal_form(det - factored) == 0
    # no q1 (nor any other parameter) survives the exact normal form
    assert ms.normal_form(det).free_symbols == {*ms.S_TRIG[1:], *ms.C_TRIG[1:], L1, L2}
    assert factored.free_symbols == {q2, q3, L1, L2}
    q_factors = [f for f in sp.Mul.make_args(factored) if f.has(*ms.Q)]
    const = sp.Mul(*[f for f in sp.Mul.make_args(factored) if not f.has(*ms.Q)])
    assert len(q_factors) == 2, factored
    # identify the two factors with r (phantom_model.md §1.1) and cos(q2 - q3), up to sign
    signs = {}
    for name, target in (("r", R_EXPR), ("cos", sp.cos(q2 - q3))):
        match = [(f, s) for f in q_factors for s in (1, -1) if ms.normal_form(f - s * target) == 0]
        assert len(match) == 1, (name, q_factors)
        signs[name] = match[0][1]
    overall = sp.simplify(const * signs["r"] * signs["cos"])
    assert ms.normal_form(det - overall * R_EXPR * sp.cos(q2 - q3)) == 0
    assert overall in (L1 * L2, -L1 * L2)
    # geometric meaning of r: x^2 + (z + l1)^2 = r^2 (turret axis: x = 0, z = -l1)
    x = ms.derive_model().x
    assert ms.normal_form(x[0] ** 2 + (x[2] + L1) ** 2 - R_EXPR**2) == 0
    proof.record(f"det J = {factored} (SymPy factor; normal_form(det J - factored) = 0)")
    proof.record(f"= {overall} * r * cos(q2 - q3), r = l1 cos q2 + l2 sin q3; x^2+(z+l1)^2 = r^2")


@pytest.mark.parametrize("set_name", support.SET_NAMES)
def test_cos_factor_zero_set(set_name: str, proof) -> None:
    """cos(q2 - q3) = 0 (|q3 - q2| = pi/2, arm stretched/folded) meets the joint box without
    the coupling limits, and cannot occur with them (|q3 - q2| <= 0.95 < pi/2)."""
    lo2, hi2, lo3, hi3, _, _ = _box_q23(coupled=False)
    dmin, dmax = lo3 - hi2, hi3 - lo2  # exact range of d = q3 - q2 over the rectangle
    roots = [
        math.pi / 2 + k * math.pi for k in range(-4, 4) if dmin <= math.pi / 2 + k * math.pi <= dmax
    ]
    segments = []
    for d in roots:
        # the line q3 = q2 + d inside the rectangle: q2 in [max(lo2, lo3 - d), min(hi2, hi3 - d)]
        a, b = max(lo2, lo3 - d), min(hi2, hi3 - d)
        assert a <= b
        mid = 0.5 * (a + b)
        assert _in_box(mid, mid + d, coupled=False)
        deficiency = _rank_deficiency(set_name, mid, mid + d)
        assert deficiency < 1e-12, deficiency  # J really is singular there
        segments.append(f"q3 = q2 {d:+.4f} for q2 in [{a:.3f}, {b:.3f}]")
    assert roots, "cos(q2 - q3) has no zero in the uncoupled box"
    clo, chi = support.coupling_limits()
    dabs = max(abs(clo), abs(chi))
    assert dabs < math.pi / 2  # hence cos(d) >= cos(dabs) > 0 on the coupled box
    cos_lower = math.cos(dabs)
    assert cos_lower > 0.5
    proof.record(
        f"{set_name}: without coupling d = q3 - q2 in [{dmin:.3f}, {dmax:.3f}]: zero set "
        + "; ".join(segments)
        + " (any q1; J rank-deficient there)"
    )
    proof.record(f"with coupling |q3 - q2| <= {dabs} < pi/2: cos(q2 - q3) >= {cos_lower:.4f}")


@pytest.mark.parametrize("set_name", support.SET_NAMES)
@pytest.mark.parametrize("coupled", [False, True], ids=["uncoupled", "coupled"])
def test_r_factor_zero_set(set_name: str, coupled: bool, proof) -> None:
    """r = l1 cos q2 + l2 sin q3 = 0 (tip on the turret axis) is located in the joint box
    rigorously (end-point minimum plus Lipschitz grid bound); where it vanishes, a witness
    segment from the home pose crosses it and J is rank-deficient at the crossing."""
    l1, l2 = _lengths(set_name)
    an = _analyse_r(l1, l2, coupled)
    label = "coupled box" if coupled else "joint box"
    home_r = _r(l1, l2, 0.0, 0.0)
    assert _in_box(0.0, 0.0, coupled) and home_r == l1 > 0
    if an.r_min + an.slack < 0.0:
        # sign change certified: r(home) = l1 > 0 and r(argmin) < 0 far beyond rounding; the
        # (coupled) box is convex, so the segment between them lies inside and, by the
        # intermediate value theorem, crosses r = 0. Bisection locates the crossing.
        qm = an.argmin
        assert _in_box(*qm, coupled) and _r(l1, l2, *qm) < -1e-6
        lo_t, hi_t = 0.0, 1.0
        for _ in range(60):
            t = 0.5 * (lo_t + hi_t)
            if _r(l1, l2, t * qm[0], t * qm[1]) > 0:
                lo_t = t
            else:
                hi_t = t
        root = (lo_t * qm[0], lo_t * qm[1])
        assert _in_box(*root, coupled)
        assert abs(_r(l1, l2, *root)) < 1e-12
        deficiency = _rank_deficiency(set_name, *root)
        assert deficiency < 1e-10, deficiency
        assert an.zero_q2 is not None
        proof.record(
            f"{set_name}, {label}: det J VANISHES inside: r in [{an.r_min:.4f}, {an.r_max:.4f}] m "
            f"(min at q2 = {qm[0]:.4f}, q3 = {qm[1]:.4f}); r = 0 crossed at q2 = {root[0]:.4f}, "
            f"q3 = {root[1]:.4f} (sigma_min/sigma_max = {deficiency:.1e}); zero set for q2 in "
            f"[{an.zero_q2[0]:.4f}, {an.zero_q2[1]:.4f}] (grid estimate), any q1"
        )
        proof.record("min |det J| / (l1 l2 (l1 + l2)) over the box = 0 there")
    else:
        assert an.r_min - an.slack > 0.0, "undecided: refine the grid"
        proof.record(
            f"{set_name}, {label}: r >= {an.r_min - an.slack:.4f} m > 0 (certified), det J != 0"
        )


@pytest.mark.parametrize("set_name", support.SET_NAMES)
def test_det_J_conditioning_over_coupled_box(set_name: str, proof) -> None:
    """Over the coupled box, det J = 0 exactly where r = 0; the part beyond it (r < 0, tip
    behind the turret axis) and the near-singular band are measured on a dense grid."""
    l1, l2 = _lengths(set_name)
    _, factored = _det()  # proved equal to det J in test_det_J_factorisation
    f = sp.lambdify((q2, q3, L1, L2), factored, modules="numpy")
    lo2, hi2, lo3, hi3, clo, chi = _box_q23(coupled=True)
    g2, g3 = np.meshgrid(np.linspace(lo2, hi2, 1201), np.linspace(lo3, hi3, 1201))
    inside = (g3 - g2 >= clo) & (g3 - g2 <= chi)
    g2, g3 = g2[inside], g3[inside]
    nd = np.abs(f(g2, g3, l1, l2)) / (l1 * l2 * (l1 + l2))
    r = l1 * np.cos(g2) + l2 * np.sin(g3)
    # det J / (l1 l2 r) = cos(q2 - q3) >= cos(0.95) on the coupled box: zero only with r
    ratio = np.abs(f(g2, g3, l1, l2)) / (l1 * l2 * np.maximum(np.abs(r), 1e-300))
    assert np.all(ratio[np.abs(r) > 1e-9] >= math.cos(max(abs(clo), abs(chi))) - 1e-12)
    k = int(np.argmin(nd))
    behind = float(np.mean(r < 0))
    band = float(np.mean(nd < 1e-2))
    working = g2 <= math.pi / 2  # upper arm not raised past the vertical
    nd_work = float(nd[working].min())
    kw = int(np.argmin(np.where(working, nd, np.inf)))
    assert nd_work > 0.0
    proof.record(
        f"{set_name}: grid 1201^2 of the coupled (q2, q3) box: min |det J|/(l1 l2 (l1+l2)) = "
        f"{nd[k]:.1e} at q2 = {g2[k]:.3f}, q3 = {g3[k]:.3f}; r < 0 on {100 * behind:.1f} % of "
        f"the area, normalised |det J| < 1e-2 on {100 * band:.1f} %"
    )
    proof.record(
        f"for q2 <= pi/2: min normalised |det J| = {nd_work:.3f} at q2 = {g2[kw]:.3f}, "
        f"q3 = {g3[kw]:.3f}"
    )


def _kernels(text: str) -> dict[str, str]:
    """Bodies of the ``static int casadi_f<N>`` kernels, keyed by the function they implement."""
    pattern = re.compile(
        r"^/\* (\w+):\(.*?\) \*/\nstatic int casadi_f\d+\(.*?\) \{\n(.*?)^\}\n", re.M | re.S
    )
    return {m.group(1): m.group(2) for m in pattern.finditer(text)}


def _strip_comments(text: str) -> str:
    return re.sub(r"/\*.*?\*/", " ", text, flags=re.S)


C_KEYWORDS = {"if", "return", "sizeof", "for", "while", "switch"}


@pytest.mark.parametrize("variant", codegen.VARIANTS, ids=lambda v: v.prefix)
def test_generated_c_has_no_partial_functions(variant: codegen.Variant, proof) -> None:
    """The generated C kernels contain no division and call no function but sin, cos (the
    float model: its own ph15_genf_sincos, total on every float) and casadi_sq (x*x):
    nothing in them can divide by zero or leave a domain at any pose."""
    text = (GENERATED / f"{variant.prefix}.c").read_text()
    kernels = _kernels(text)
    assert sorted(kernels) == sorted(f"{variant.prefix}_{s.name}" for s in codegen.FUNCTIONS)
    allowed = {"casadi_sq"} | ({"ph15_genf_sincos"} if variant.real == "float" else {"sin", "cos"})
    counts = []
    for name, body in kernels.items():
        code = _strip_comments(body)
        assert "/" not in code, f"{name}: division"
        calls = collections.Counter(
            c for c in re.findall(r"\b([A-Za-z_]\w*)\s*\(", code) if c not in C_KEYWORDS
        )
        assert set(calls) <= allowed, f"{name} calls {set(calls) - allowed}"
        counts.append(f"{name.removeprefix(variant.prefix + '_')}: {dict(sorted(calls.items()))}")
    # the rest of the file (wrappers, metadata) has no division and no libm call either
    whole = _strip_comments(text)
    assert "/" not in whole
    assert not re.search(r"\b(sqrtf?|logf?|powf?|expf?|tanf?|a(sin|cos|tan)f?|atan2f?)\(", whole)
    proof.record(f"{variant.prefix}.c: 0 divisions; calls per kernel: " + "; ".join(counts))


def test_casadi_instructions_are_total(proof) -> None:
    """Every CasADi function emitted as C uses only total operations (+, -, *, neg, sq,
    twice, sin, cos): zero div, inv, sqrt, log, acos, asin, atan2, pow (and tan, fmod)."""
    rows = []
    for name, f in codegen.casadi_functions().items():
        ops = collections.Counter(f.instruction_id(k) for k in range(f.n_instructions()))
        partial = {label: ops.get(op, 0) for label, op in PARTIAL_OPS.items()}
        assert not any(partial.values()), (name, partial)
        unknown = {OP_NAMES.get(op, op) for op in ops} - {OP_NAMES[op] for op in TOTAL_OPS}
        assert not unknown, (name, unknown)
        used = ", ".join(
            f"{OP_NAMES[op]} {n}"
            for op, n in sorted(ops.items())
            if op not in (ca.OP_INPUT, ca.OP_OUTPUT)
        )
        rows.append(f"{name} ({f.n_instructions()} instr., 0 partial): {used}")
    for row in rows:
        proof.record(row)
    proof.record("J is never inverted in generated code: the runtime must guard J^-1 (r = 0)")
