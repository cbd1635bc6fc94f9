"""The derived model against the published closed forms and values of phantom_model.md.

Symbolic tests (§3.1-§3.3) substitute the closed forms' named symbols into the SymPy energy
derivation (``derive.model_sympy``) and prove every difference identically zero with the
exact torus normal form. Numeric tests compare the GENERATED C model (``derive.cmodel``)
or the SymPy model with the printed values of §3.4 and §4.

Tolerances. A printed decimal is the exact value rounded to its last digit, so the bound is
half a unit of that digit (``half_unit``), plus ``FLOAT_SLACK`` for double evaluation. It is
widened only for Set M (mahi_cad): the parameter file holds the COM offsets of the §2.3
converted table, which are the published offsets rounded to fewer digits, while §3.4 and §4
were computed from the published ones; the widening is the first-order propagation of that
input rounding (``mahi_rounding``), and a second check with the published offsets restored
holds to half a unit with no widening.
"""

from __future__ import annotations

import time
import tomllib
from dataclasses import dataclass
from decimal import Decimal
from functools import cache

import numpy as np
import sympy as sp

from derive import cmodel, codegen, layout, params
from derive import model_sympy as ms
from derive.sx_to_sympy import function_to_sympy
from verify import closed_forms as cf
from verify import support

P = ms.P
GENS = ms.S_TRIG + ms.C_TRIG

#: Relative slack for double evaluation of the model (its round-off is ~1e-15 relative).
FLOAT_SLACK = 1e-12
#: A printed "0" is an exact structural zero (sin 0, a vanishing product of inertia); the
#: generated code may return round-off of O(0.2 m) or O(1e-3 kg m^2) sums, i.e. < 1e-16.
ZERO_ATOL = 1e-15

Q0 = np.array([0.0, 0.0, 0.0])
QB = np.array([0.3, 0.5, 0.2])
QC = np.array([-0.5, 0.2, 0.9])
QD_B = np.array([0.5, -1.0, 2.0])
CONFIGS = {"q0": Q0, "qB": QB, "qC": QC}

#: Upper-triangle M entries and g entries by name -> (row, col) / index.
M_INDEX = {"M11": (0, 0), "M12": (0, 1), "M13": (0, 2), "M22": (1, 1), "M23": (1, 2),
           "M33": (2, 2)}
G_INDEX = {"g1": 0, "g2": 1, "g3": 2}

# --- §4 reference values (transcribed as printed) ------------------------------------------
#: §4 "Set C (C02 parameters ...), closed form"; "(M12 = M13 = 0 and g1 = 0 everywhere.)"
SET_C_TABLE: dict[str, dict[str, str]] = {
    "q0": {"x": "0", "y": "0", "z": "0", "M11": "3.57348e-3", "M22": "2.42640e-3",
           "M23": "0", "M33": "9.31886e-4", "g2": "-1.62980e-2", "g3": "0"},
    "qB": {"x": "0.065740", "y": "0.106465", "z": "-0.002482", "M11": "3.24309e-3",
           "M22": "2.42640e-3", "M23": "-1.34801e-4", "M33": "9.31886e-4",
           "g2": "-1.43029e-2", "g3": "-1.46529e-2"},
    "qC": {"x": "-0.164865", "y": "0.107040", "z": "0.086783", "M11": "4.66459e-3",
           "M22": "2.42640e-3", "M23": "2.93859e-4", "M33": "9.31886e-4",
           "g2": "-1.59732e-2", "g3": "-5.77744e-2"},
}
for _row in SET_C_TABLE.values():
    _row.update({"M12": "0", "M13": "0", "g1": "0"})

#: §4 "Set C′ (C02 inertias with [U1] lengths l1 = 0.208, l2 = 0.168, g = 9.81)".
SET_CPRIME_TABLE: dict[str, dict[str, str]] = {
    "q0": {"M11": "3.49524e-3", "M22": "2.34815e-3", "M23": "0", "M33": "9.28472e-4",
           "g2": "-1.85401e-2", "g3": "0"},
    "qB": {"M11": "3.17605e-3", "M22": "2.34815e-3", "M23": "-1.29171e-4",
           "M33": "9.28472e-4", "g2": "-1.62705e-2", "g3": "-1.46923e-2"},
    "qC": {"M11": "4.55809e-3", "M22": "2.34815e-3", "M23": "2.81585e-4",
           "M33": "9.28472e-4", "g2": "-1.81705e-2", "g3": "-5.79297e-2"},
}

#: §4 "Set M (MAHI CAD, §2.3, g = 9.80665), corrected full model".
SET_M_TABLE: dict[str, dict[str, str]] = {
    "q0": {"M11": "3.99487e-3", "M12": "-4.40907e-7", "M13": "-5.21760e-5",
           "M22": "2.72364e-3", "M23": "1.33129e-7", "M33": "8.88776e-4",
           "g2": "-1.16802e-2", "g3": "1.29284e-3"},
    "qB": {"M11": "3.53469e-3", "M12": "2.11225e-5", "M13": "-5.18826e-5",
           "M22": "2.72364e-3", "M23": "-1.10625e-4", "M33": "8.88776e-4",
           "g2": "-1.01712e-2", "g3": "-1.60692e-2"},
    "qC": {"M11": "4.99004e-3", "M12": "8.48120e-6", "M13": "-3.53773e-5",
           "M22": "2.72364e-3", "M23": "2.41535e-4", "M33": "8.88776e-4",
           "g2": "-1.14146e-2", "g3": "-6.75510e-2"},
}

#: §4 "Velocity-dependent terms (Set C, q = qB, q̇ = (0.5, −1.0, 2.0) rad/s)", row-major.
SET_C_QB_J = ("0.212518", "-0.030461", "0.049237", "0", "0.188680", "0.033774",
              "-0.065740", "-0.098473", "0.159170")
SET_C_QB_JDOT = ("0.383943", "0.006522", "0.059623", "0", "0.103076", "0.333223",
                 "-0.235194", "0.195484", "-0.089149")
SET_C_QB_S = ("2.08524e-3", "-4.97951e-4", "2.72335e-4", "4.97951e-4", "0", "8.71552e-4",
              "-2.72335e-4", "4.35776e-4", "0")
SET_C_QB_SQD = ("2.08524e-3", "1.99208e-3", "-5.71940e-4")
#: §4 "The transcribed C has −4.35776e-4 in position (3,2)".
TRANSCRIBED_C32_QB = "-4.35776e-4"

#: §4 "Apparent (Cartesian) mass at q0" [g].
APPARENT_MASS_C = ("77.3", "52.5", "32.2")
APPARENT_MASS_C_ROTOR = ("81.4", "55.4", "36.9")
APPARENT_MASS_M = ("91.0", "62.0", "30.9")
#: §5 / §3.5 rotor inertia candidates [kg m^2]: datasheet 10.3 g cm^2, MAHI's code 1.08e-6.
ROTOR_DATASHEET = 1.03e-6
ROTOR_MAHI = 1.08e-6

#: §4 "Under reading B (Ibe, Idf about their own COMs), M at q0 would be diag(...)".
READING_B_M_Q0 = ("3.893e-3", "2.746e-3", "1.461e-3")

#: §2.2 lengths of [U1] used by Set C′.
U1_L1, U1_L2 = 0.208, 0.168


# --- helpers ---------------------------------------------------------------------------------
def half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of ``printed`` (0 for an exact printed 0)."""
    d = Decimal(printed)
    if d == 0:
        return 0.0
    return 0.5 * 10.0 ** d.as_tuple().exponent


@dataclass(frozen=True)
class Row:
    label: str
    value: float
    printed: str
    tol: float

    @property
    def err(self) -> float:
        return abs(self.value - float(self.printed))

    @property
    def ratio(self) -> float:
        return self.err / self.tol


def row(label: str, value: float, printed: str, widen: float = 0.0) -> Row:
    """Compare ``value`` with ``printed`` to half a unit (+ ``widen`` of input rounding)."""
    if Decimal(printed) == 0:
        return Row(label, float(value), printed, ZERO_ATOL + widen)
    tol = half_unit(printed) + widen + FLOAT_SLACK * abs(float(printed))
    return Row(label, float(value), printed, tol)


def check_rows(rows: list[Row], proof, what: str) -> None:
    worst = max(rows, key=lambda r: r.ratio)
    bad = [r for r in rows if r.err > r.tol]
    proof.record(
        f"{what}: {len(rows) - len(bad)}/{len(rows)} printed values within tolerance; "
        f"worst {worst.label}: {worst.value:.9g} vs printed {worst.printed} "
        f"(|err| {worst.err:.3g} = {worst.ratio:.2f} x tol {worst.tol:.3g})"
    )
    assert not bad, "; ".join(
        f"{r.label}: {r.value:.9g} vs {r.printed} (|err| {r.err:.3g} > tol {r.tol:.3g})"
        for r in bad
    )


def nf_matrix(m: sp.Matrix) -> sp.Matrix:
    return m.applyfunc(ms.normal_form)


def poly_terms(expr: sp.Expr) -> dict[tuple[int, ...], sp.Expr]:
    """Monomial -> coefficient of the torus normal form of ``expr``."""
    nf = ms.normal_form(expr)
    if nf == 0:
        return {}
    return dict(sp.Poly(nf, *GENS).terms())


def c02_substitution(rho_a: sp.Expr | None = None, rho_c: sp.Expr | None = None) -> dict:
    """p symbols -> C02's symbols (§2.2 reading A; §3.3 when rho_a, rho_c are given).

    a, c: tensors about their COM at (0, -rho_a, 0) from E and (0, 0, rho_c) from D
    (C02: rho_a = l2/2, rho_c = l1/2). be, df: tensors about O with COM (0, 0, l5) and
    (0, l6, 0) from O; our p holds tensors about the COM, I_com = I_O - m (|r|^2 I - r r^T).
    Products of inertia, lateral offsets, payload and rotors are 0.
    """
    rho_a = cf.l2 / 2 if rho_a is None else rho_a
    rho_c = cf.l1 / 2 if rho_c is None else rho_c
    sub: dict[sp.Symbol, sp.Expr] = {s: sp.Integer(0) for s in ms.P_SYMBOLS}
    sub.update({
        P["gravity"]: cf.g, P["l1"]: cf.l1, P["l2"]: cf.l2, P["l3"]: cf.l3,
        P["turret_Iyy"]: cf.Ibaseyy,
        P["be.m"]: cf.mbe, P["be.rz"]: cf.l5,
        P["be.Ixx"]: cf.Ibexx - cf.mbe * cf.l5**2, P["be.Iyy"]: cf.Ibeyy - cf.mbe * cf.l5**2,
        P["be.Izz"]: cf.Ibezz,
        P["df.m"]: cf.mdf, P["df.ry"]: cf.l6,
        P["df.Ixx"]: cf.Idfxx - cf.mdf * cf.l6**2, P["df.Iyy"]: cf.Idfyy,
        P["df.Izz"]: cf.Idfzz - cf.mdf * cf.l6**2,
        P["a.m"]: cf.ma, P["a.ry"]: -rho_a,
        P["a.Ixx"]: cf.Iaxx, P["a.Iyy"]: cf.Iayy, P["a.Izz"]: cf.Iazz,
        P["c.m"]: cf.mc, P["c.rz"]: rho_c,
        P["c.Ixx"]: cf.Icxx, P["c.Iyy"]: cf.Icyy, P["c.Izz"]: cf.Iczz,
    })
    return sub


def nonzero_entries(m: sp.Matrix) -> list[tuple[int, int]]:
    return [(i + 1, j + 1) for i in range(3) for j in range(3) if m[i, j] != 0]


@cache
def model() -> ms.SympyModel:
    return ms.derive_model()


@cache
def cm() -> cmodel.CModel:
    return cmodel.load()


def c_eval(q: np.ndarray, qd: np.ndarray, p: np.ndarray) -> dict[str, np.ndarray]:
    """Generated C model (double) at (q, qd, p): x, J, Jdot, M, S, g as numpy arrays."""
    x, J, Jdot, M, S, g = cm().dynamics_p(q, qd, p)
    return {"x": x, "J": J.reshape(3, 3), "Jdot": Jdot.reshape(3, 3), "M": M.reshape(3, 3),
            "S": S.reshape(3, 3), "g": g}


def table_values(out: dict[str, np.ndarray]) -> dict[str, float]:
    vals = {k: float(out["M"][ij]) for k, ij in M_INDEX.items()}
    vals.update({k: float(out["g"][i]) for k, i in G_INDEX.items()})
    vals.update({ax: float(out["x"][i]) for i, ax in enumerate("xyz")})
    return vals


def with_entries(p: np.ndarray, **entries: float) -> np.ndarray:
    out = np.array(p, dtype=float)
    for name, v in entries.items():
        out[layout.INDEX[name.replace("__", ".")]] = v
    return out


# --- Set M input rounding (§2.3) -------------------------------------------------------------
@cache
def mahi_file() -> dict:
    """The raw [sets.mahi_cad] table of the parameter file (printed decimals)."""
    return tomllib.loads(params.DEFAULT_ROBOT_FILE.read_text(encoding="utf-8"))["sets"][
        "mahi_cad"]


def _mahi_body_table(body: str) -> dict:
    t = mahi_file()
    return t["turret"] if body == "turret" else t["bodies"][body]


def _file_half_unit(x: float) -> float:
    """Half a unit in the last digit of a parameter-file number (its shortest repr)."""
    return half_unit(repr(float(x)))


@dataclass(frozen=True)
class MahiRounding:
    """Set M: the file's p, p with the §2.3 published COMs restored, and the input rounding."""

    p_file: np.ndarray
    p_published: np.ndarray
    delta: dict[str, float]  # p entry -> bound on |p_file - p_published| (a priori)


@cache
def mahi_rounding() -> MahiRounding:
    """Rounding bounds of Set M's inputs and p with the published COM offsets.

    The converted table of §2.3 copies masses and tensor entries digit for digit from the
    published lists (test_mahi_file_is_published_set_rounded proves it), and rounds only the
    COM offsets. So delta = half a unit of the file's last digit for every non-zero COM
    entry (published zeros stay exact zeros), 0 for masses, tensors, l1..l3 (exact inch
    values) and g, and for turret_Iyy = Iyy + m (rx^2 + rz^2) the propagated
    2 m (|rx| d_rx + |rz| d_rz) + m (d_rx^2 + d_rz^2).
    """
    p_file = support.pvec("mahi_cad")
    p_pub = p_file.copy()
    delta: dict[str, float] = {}
    for body in layout.BODIES:
        com = cf.mahi_published_com_paper(body)
        file_com = _mahi_body_table(body)["com_m"]["value"]
        for k, ax in enumerate("xyz"):
            name = f"{body}.r{ax}"
            p_pub[layout.INDEX[name]] = float(com[k])
            delta[name] = _file_half_unit(file_com[k]) if file_com[k] != 0 else 0.0
    t = _mahi_body_table("turret")
    m_t = float(t["mass_kg"]["value"])
    iyy_t = sp.Rational(repr(t["inertia_kg_m2"]["value"][1][1]))
    rx, _, rz = t["com_m"]["value"]
    dx, dz = _file_half_unit(rx), _file_half_unit(rz)
    pub = cf.mahi_published_com_paper("turret")
    p_pub[layout.INDEX["turret_Iyy"]] = float(
        iyy_t + sp.Rational(repr(m_t)) * (pub[0] ** 2 + pub[2] ** 2))
    delta["turret_Iyy"] = 2 * m_t * (abs(rx) * dx + abs(rz) * dz) + m_t * (dx**2 + dz**2)
    return MahiRounding(p_file, p_pub, delta)


def rounding_widen(exprs: sp.Matrix, p: np.ndarray, delta: dict[str, float]) -> np.ndarray:
    """First-order bound sum_i |d expr / d p_i| delta_i at p, for each entry of ``exprs``.

    The expressions are polynomials in p, at most quadratic in the rounded COM entries
    (lengths, masses and tensors are exact), so the neglected second-order remainder is a
    mass times two roundings (times g for gravity): < 10 * 0.4 * (5e-8)^2 = 1e-14 absolute,
    below 2 % of the smallest half unit printed for Set M (5e-13).
    """
    names = [n for n, d in delta.items() if d > 0]
    grads = sp.Matrix([[sp.diff(e, P[n]) for n in names] for e in exprs])
    f = sp.lambdify(list(ms.P_SYMBOLS), grads, modules="numpy")
    gvals = np.abs(np.array(f(*p), dtype=float))
    return gvals @ np.array([delta[n] for n in names])


# =============================================================================================
# 0. §1.1 kinematics symbolically
# =============================================================================================
def test_kinematics_equal_the_published_closed_forms_symbolic(proof) -> None:
    """The derived x(q), J and Jdot (SymPy model, and the emitted fk/jac/jacdot graphs) equal
    phantom_model.md §1.1's closed forms identically, with C02's l1, l2 for the model's link
    lengths (an audit noted the kinematics were compared with the document only at three
    poses)."""
    m = model()
    sub = {ms.param_symbol("l1"): cf.l1, ms.param_symbol("l2"): cf.l2}
    fns = codegen.casadi_functions()
    P = list(ms.P_SYMBOLS)
    Q, QD = list(ms.Q), list(ms.QD)
    code_x = sp.Matrix(function_to_sympy(fns["fk"], [Q, P])[0])
    code_J = sp.Matrix(3, 3, list(function_to_sympy(fns["jac"], [Q, P])[0]))
    code_Jd = sp.Matrix(3, 3, list(function_to_sympy(fns["jacdot"], [Q, QD, P])[0]))
    checked = 0
    for label, x, J, Jd in (("sympy", m.x, m.J, m.Jdot), ("code", code_x, code_J, code_Jd)):
        for got, want in ((x, cf.fk_1_1()), (J, cf.jacobian_1_1()),
                          (Jd, cf.jacobian_dot_1_1())):
            d = nf_matrix(got.xreplace(sub) - want)
            assert d == sp.zeros(*want.shape), (label, d)
            checked += len(want)
    proof.record(f"{checked} entries identical (x, J, Jdot; SymPy model and emitted graphs)")


# =============================================================================================
# 1. §3.1 symbolically
# =============================================================================================
def test_c02_closed_form_mass_and_gravity_symbolic(proof) -> None:
    """With C02's named symbols substituted (be, df tensors about O), the derived M and g equal
    §3.1's M and N identically."""
    t0 = time.perf_counter()
    m = model()
    sub = c02_substitution()
    dM = nf_matrix(m.M.xreplace(sub) - cf.c02_mass_matrix())
    dg = nf_matrix(m.g.xreplace(sub) - cf.c02_gravity())
    proof.record(f"normal_form(M - M_3.1) nonzero entries: {nonzero_entries(dM)}; "
                 f"normal_form(g - N_3.1): {[e for e in dg if e != 0]}")
    assert dM == sp.zeros(3, 3)
    assert dg == sp.zeros(3, 1)

    # §3.1's printed numbers for the C02 set, from its own formulas at the §2.2 values.
    rows = [row(name, float(expr.xreplace(cf.C02_VALUES)), printed)
            for name, (expr, printed) in cf.C02_NUMBERS_3_1.items()]
    check_rows(rows, proof, "§3.1 numbers (A0, A2, A3, A4, M22, M33, N2, N3) for the C02 set")
    proof.record(f"time {time.perf_counter() - t0:.2f} s")


# =============================================================================================
# 2. §3.3 generalized form and the compact Christoffel C
# =============================================================================================
def test_generalized_closed_form_symbolic(proof) -> None:
    """With free COM distances rho_a, rho_c the derived M, g and S equal §3.3's M, g and C
    identically, and under C02's mapping S equals §3.2's compact C."""
    t0 = time.perf_counter()
    m = model()
    sub = c02_substitution(cf.rho_a, cf.rho_c)
    dM = nf_matrix(m.M.xreplace(sub) - cf.general_mass_matrix())
    dg = nf_matrix(m.g.xreplace(sub) - cf.general_gravity())
    dS = nf_matrix(m.S.xreplace(sub) - cf.general_coriolis())
    proof.record(f"§3.3: nonzero entries of normal_form(derived - closed): M {nonzero_entries(dM)},"
                 f" g {[e for e in dg if e != 0]}, S {nonzero_entries(dS)}")
    assert dM == sp.zeros(3, 3)
    assert dg == sp.zeros(3, 1)
    assert dS == sp.zeros(3, 3)

    # §3.3 is C02's §3.1 at rho_a = l2/2, rho_c = l1/2 (consistency of the two closed forms).
    special = {cf.rho_a: cf.l2 / 2, cf.rho_c: cf.l1 / 2}
    d31 = nf_matrix(cf.general_mass_matrix().xreplace(special) - cf.c02_mass_matrix())
    assert d31 == sp.zeros(3, 3)

    dC = nf_matrix(m.S.xreplace(c02_substitution()) - cf.c02_coriolis_compact())
    proof.record(f"§3.2 compact C vs derived S (C02 mapping): nonzero entries "
                 f"{nonzero_entries(dC)}; §3.3 at rho = l2/2, l1/2 reduces to §3.1: "
                 f"{d31 == sp.zeros(3, 3)}")
    assert dC == sp.zeros(3, 3)
    proof.record(f"time {time.perf_counter() - t0:.2f} s")


# =============================================================================================
# 3. §3.2 C32 erratum
# =============================================================================================
def test_c32_erratum(proof) -> None:
    """The §3.2 C as transcribed equals the derived S except C32, where it has the opposite sign;
    only the derived S makes Mdot - 2S skew, and at qB S32 = +4.35776e-4 (§4) while the
    transcribed C32 = -4.35776e-4."""
    m = model()
    S = m.S.xreplace(c02_substitution())
    C_tr = cf.c02_coriolis_transcribed()

    diff = nf_matrix(S - C_tr)
    proof.record(f"(a) entries where derived S != transcribed C: {nonzero_entries(diff)}")
    assert nonzero_entries(diff) == [(3, 2)]
    assert ms.normal_form(S[2, 1] + C_tr[2, 1]) == 0  # derived = -transcribed
    assert ms.normal_form(S[2, 1]) != 0

    Mdot = cf.c02_mass_matrix().applyfunc(ms.time_derivative)
    n_tr = Mdot - 2 * C_tr
    n_der = Mdot - 2 * S
    sym_tr = nf_matrix(n_tr + n_tr.T)
    sym_der = nf_matrix(n_der + n_der.T)
    bad = {f"({i},{j})": sp.factor(ms.from_polynomial(sym_tr[i - 1, j - 1]))
           for i, j in nonzero_entries(sym_tr)}
    proof.record(f"(b) N + N^T with transcribed C: nonzero {bad}; with derived S: "
                 f"nonzero entries {nonzero_entries(sym_der)}")
    assert nonzero_entries(sym_tr) == [(2, 3), (3, 2)]
    assert sym_der == sp.zeros(3, 3)

    s_num = support.numeric_model().S(QB, QD_B, support.pvec("cavusoglu2002"))
    subs = {**dict(zip(ms.Q, QB, strict=True)), **dict(zip(ms.QD, QD_B, strict=True))}
    c32_tr = float(C_tr[2, 1].xreplace(cf.C02_VALUES).xreplace(subs))
    rows = [row("derived S32 (SymPy model)", s_num[2, 1], SET_C_QB_S[7]),
            row("transcribed C32", c32_tr, TRANSCRIBED_C32_QB)]
    check_rows(rows, proof, "(c) C32 at qB, qd = (0.5, -1, 2), C02 set")


# =============================================================================================
# 4. §3.4 corrected closed form for mahi_cad
# =============================================================================================
def _derived_entry(name: str) -> sp.Expr:
    m = model()
    if name.startswith("M"):
        return m.M[M_INDEX[name]]
    return m.g[G_INDEX[name[:2]]] / P["gravity"]


def test_mahi_file_is_published_set_rounded(proof) -> None:
    """The parameter file's mahi_cad bodies are §2.3's published CAD values in paper axes: masses
    and tensors digit for digit, COM offsets rounded to the printed digits."""
    worst = 0.0
    for body in (*layout.BODIES, "turret"):
        t = _mahi_body_table(body)
        assert sp.Rational(repr(t["mass_kg"]["value"])) == sp.Rational(
            cf.MAHI_PUBLISHED_MASS[body])
        tensor = sp.Matrix([[sp.Rational(repr(x)) for x in r] for r in t["inertia_kg_m2"]["value"]])
        assert tensor == cf.mahi_published_inertia_paper(body), body
        for k, (fv, pv) in enumerate(zip(t["com_m"]["value"], cf.mahi_published_com_paper(body),
                                         strict=True)):
            err = abs(sp.Rational(repr(fv)) - pv)
            bound = sp.Rational(repr(_file_half_unit(fv))) if fv != 0 else 0
            assert err <= bound, f"{body}.com[{k}]: file {fv} vs published {pv}"
            if bound:
                worst = max(worst, float(err / bound))
    r = mahi_rounding()
    proof.record("masses and inertia tensors (5 bodies) identical to §2.3 published digits; "
                 f"COM offsets within {worst:.2f} of half a unit of the file's last digit")
    proof.record(f"turret_Iyy: file {r.p_file[layout.INDEX['turret_Iyy']]:.9g}, published COM "
                 f"{r.p_published[layout.INDEX['turret_Iyy']]:.9g} (§2.3 prints 1.04913e-3)")
    assert abs(r.p_published[layout.INDEX["turret_Iyy"]] - 1.04913e-3) <= half_unit("1.04913e-3")


def test_mahi_corrected_closed_form(proof) -> None:
    """For mahi_cad the derived M and g have exactly §3.4's trig terms, with every printed
    coefficient reproduced within the rounding of the inputs (and to half a unit with §2.3's
    published COMs)."""
    t0 = time.perf_counter()
    r = mahi_rounding()
    exact = {s: sp.Rational(repr(float(v))) for s, v in zip(ms.P_SYMBOLS, r.p_file, strict=True)}
    exact_pub = {s: sp.Rational(repr(float(v)))
                 for s, v in zip(ms.P_SYMBOLS, r.p_published, strict=True)}
    rows_file: list[Row] = []
    rows_pub: list[Row] = []
    extra_terms: list[str] = []
    for name, basis in cf.MAHI_CORRECTED.items():
        derived = _derived_entry(name)
        terms = poly_terms(derived)
        # Each §3.4 basis function has a distinct leading normal-form monomial; its derived
        # coefficient is the derived coefficient of that monomial over the basis function's.
        ks: list[sp.Expr] = []
        leading = []
        for b, _ in basis:
            mono, unit = sorted(poly_terms(b).items())[0]
            leading.append(mono)
            ks.append(sp.expand(terms.get(mono, 0) / unit))
        assert len(set(leading)) == len(leading), name
        fit = sum((k * b for k, (b, _) in zip(ks, basis, strict=True)), sp.Integer(0))
        resid = poly_terms(derived - fit)  # terms of the derived model §3.4 lacks
        coef_exprs = sp.Matrix(ks)
        widen = rounding_widen(coef_exprs, r.p_file, r.delta)
        for (b, printed), k, w in zip(basis, ks, widen, strict=True):
            label = f"{name} [{b}]"
            rows_file.append(row(label, float(k.xreplace(exact)), printed, float(w)))
            rows_pub.append(row(label, float(k.xreplace(exact_pub)), printed))
        if resid:
            rw = rounding_widen(sp.Matrix(list(resid.values())), r.p_file, r.delta)
            for (mono, c), w in zip(resid.items(), rw, strict=True):
                val = float(c.xreplace(exact))
                mono_s = sp.prod(gg**e for gg, e in zip(GENS, mono, strict=True))
                extra_terms.append(f"{name}: {mono_s} * ({c}) = {val:.3g} (bound {w:.3g})")
                assert abs(val) <= w, extra_terms[-1]
    check_rows(rows_file, proof, "§3.4 coefficients, file p (tol = half unit + input rounding)")
    check_rows(rows_pub, proof, "§3.4 coefficients, published COMs (tol = half unit)")
    proof.record("derived basis terms absent from §3.4 (symbolic coefficient, value at p): "
                 + ("; ".join(extra_terms) if extra_terms else "none"))
    proof.record(f"time {time.perf_counter() - t0:.2f} s")


# =============================================================================================
# 5. §4 tabulated values through the generated C model
# =============================================================================================
def test_set_c_table_values(proof) -> None:
    """The generated C model with the C02 set reproduces §4's Set C tip, M and g at q0, qB, qC to
    half a unit of the last printed digit."""
    p = support.pvec("cavusoglu2002")
    rows = []
    for qn, q in CONFIGS.items():
        vals = table_values(c_eval(q, np.zeros(3), p))
        rows += [row(f"{qn} {k}", vals[k], v) for k, v in SET_C_TABLE[qn].items()]
    check_rows(rows, proof, "Set C (tip, M, g)")


def _cprime(p: np.ndarray, tied_coms: bool) -> np.ndarray:
    """Set C′: C02 set with [U1] lengths; ``tied_coms`` also moves the rod COMs to l/2."""
    out = with_entries(p, l1=U1_L1, l2=U1_L2)
    if tied_coms:
        out = with_entries(out, a__ry=-U1_L2 / 2, c__rz=U1_L1 / 2)
    return out


def test_set_c_prime_table_values(proof) -> None:
    """§4's Set C′ is reproduced when l1, l2 AND the rod COMs tied to them (a.ry = -l2/2, c.rz =
    l1/2) take [U1]'s lengths, and not when only l1, l2 change."""
    p = support.pvec("cavusoglu2002")
    results = {}
    for tied in (True, False):
        pc = _cprime(p, tied)
        rows = []
        for qn, q in CONFIGS.items():
            vals = table_values(c_eval(q, np.zeros(3), pc))
            rows += [row(f"{qn} {k}", vals[k], v) for k, v in SET_CPRIME_TABLE[qn].items()]
        results[tied] = rows
    tied_rows, untied_rows = results[True], results[False]
    check_rows(tied_rows, proof, "Set C′ with COMs at l2/2, l1/2 of the [U1] lengths")
    n_bad = sum(r.err > r.tol for r in untied_rows)
    worst = max(untied_rows, key=lambda r: r.ratio)
    proof.record(f"lengths only (COMs kept at 0.085, 0.1075 m): {n_bad}/{len(untied_rows)} "
                 f"values off; worst {worst.label} {worst.value:.6g} vs {worst.printed} "
                 f"({worst.ratio:.0f} x tol)")
    assert n_bad > 0


def test_set_m_table_values(proof) -> None:
    """The generated C model with mahi_cad reproduces §4's Set M M and g at q0, qB, qC within the
    input rounding (and to half a unit with §2.3's published COMs)."""
    r = mahi_rounding()
    m = model()
    exprs = sp.Matrix([m.M[ij] for ij in M_INDEX.values()] + [m.g[1], m.g[2]])
    keys = [*M_INDEX, "g2", "g3"]
    rows_file, rows_pub = [], []
    for qn, q in CONFIGS.items():
        at_q = exprs.xreplace(dict(zip(ms.Q, q, strict=True)))
        widen = dict(zip(keys, rounding_widen(at_q, r.p_file, r.delta), strict=True))
        vf = table_values(c_eval(q, np.zeros(3), r.p_file))
        vp = table_values(c_eval(q, np.zeros(3), r.p_published))
        for k, printed in SET_M_TABLE[qn].items():
            rows_file.append(row(f"{qn} {k}", vf[k], printed, float(widen[k])))
            rows_pub.append(row(f"{qn} {k}", vp[k], printed))
    check_rows(rows_file, proof, "Set M, file p (tol = half unit + input rounding)")
    check_rows(rows_pub, proof, "Set M, published COMs (tol = half unit)")


def test_set_c_velocity_terms(proof) -> None:
    """At qB with qd = (0.5, -1, 2) the generated C model reproduces §4's J, Jdot, S and the
    first two entries of S qd for the C02 set to half a unit of the last printed digit."""
    out = c_eval(QB, QD_B, support.pvec("cavusoglu2002"))
    rows = []
    for name, printed in (("J", SET_C_QB_J), ("Jdot", SET_C_QB_JDOT), ("S", SET_C_QB_S)):
        flat = out[name].ravel()
        rows += [row(f"{name}[{i // 3 + 1},{i % 3 + 1}]", flat[i], v)
                 for i, v in enumerate(printed)]
    sqd = out["S"] @ QD_B
    # (S qd)_3 is a misprint in §4: see test_printed_sqd3_is_a_misprint.
    rows += [row(f"S qd[{i + 1}]", sqd[i], v) for i, v in enumerate(SET_C_QB_SQD[:2])]
    check_rows(rows, proof, "Set C at qB: J, Jdot, S, (S qd)_1,2")


def test_printed_sqd3_is_a_misprint(proof) -> None:
    """§4's printed (S qd)_3 = -5.71940e-4 contradicts §4's own S row 3 times qd and the exact
    Lagrangian Coriolis vector Mdot qd - dT/dq of §3.1 (-5.719436e-4), which the generated C
    model reproduces."""
    out = c_eval(QB, QD_B, support.pvec("cavusoglu2002"))
    c_gen = float((out["S"] @ QD_B)[2])

    # Exact Coriolis vector from the §3.1 closed-form M (T = qd^T M qd / 2), C02 numbers.
    qd = sp.Matrix(cf.QD)
    m31 = cf.c02_mass_matrix()
    kinetic = (qd.T * m31 * qd)[0] / 2
    c_vec = m31.applyfunc(ms.time_derivative) * qd - sp.Matrix(
        [sp.diff(kinetic, q) for q in cf.Q])
    exact = {**cf.C02_VALUES,
             **dict(zip(cf.Q, (sp.Rational(3, 10), sp.Rational(1, 2), sp.Rational(1, 5)),
                        strict=True)),
             **dict(zip(cf.QD, (sp.Rational(1, 2), -1, 2), strict=True))}
    c_exact = float(sp.N(c_vec[2].xreplace(exact), 20))

    # §4's own S row 3 times qd, with the propagated half-unit rounding of its entries.
    s_row = [Decimal(v) for v in SET_C_QB_S[6:9]]
    from_s = float(sum(a * Decimal(repr(float(b))) for a, b in zip(s_row, QD_B, strict=True)))
    from_s_tol = sum(half_unit(v) * abs(b) for v, b in zip(SET_C_QB_S[6:9], QD_B, strict=True))
    printed = SET_C_QB_SQD[2]
    proof.record(f"(S qd)_3: generated C {c_gen:.9e}, exact Lagrangian {c_exact:.9e}, §4 S row "
                 f"3 * qd {from_s:.7e} +- {from_s_tol:.2g}, §4 printed {printed}")
    assert abs(c_gen - c_exact) <= FLOAT_SLACK * abs(c_exact)
    assert abs(c_gen - from_s) <= from_s_tol + FLOAT_SLACK * abs(from_s)
    # The printed value is outside both the rounding interval of its own S and of the exact
    # value: a misprint in phantom_model.md §4 (the correctly rounded value is -5.71944e-4).
    gap = abs(from_s - float(printed)) - from_s_tol - half_unit(printed)
    proof.record(f"printed value is {abs(c_exact - float(printed)):.3g} from the exact value "
                 f"(half unit {half_unit(printed):.1g}); gap beyond all rounding {gap:.3g}")
    assert gap > 0
    assert abs(c_exact - float(printed)) > half_unit(printed)
    assert abs(c_exact - float("-5.71944e-4")) <= half_unit("-5.71944e-4")


def _apparent_mass_g(p: np.ndarray) -> np.ndarray:
    out = c_eval(Q0, np.zeros(3), p)
    jinv = np.linalg.inv(out["J"])
    lam = jinv.T @ out["M"] @ jinv
    return 1e3 * np.diag(lam)


def _with_rotor(p: np.ndarray, j_m: float) -> np.ndarray:
    eta = support.robot().device.gear_ratio
    return with_entries(p, rotor_1=j_m * eta[0] ** 2, rotor_2=j_m * eta[1] ** 2,
                        rotor_3=j_m * eta[2] ** 2)


def test_apparent_mass_at_home(proof) -> None:
    """The apparent Cartesian mass diag(J^-T M J^-1) at q0 matches §4 (Set C 77.3/52.5/32.2 g, Set
    M 91.0/62.0/30.9 g), and §4's with-rotor figures need MAHI's 1.08e-6 kg m^2 rotor, not the
    datasheet 1.03e-6."""
    p_c = support.pvec("cavusoglu2002")
    lam_c = _apparent_mass_g(p_c)
    rows = [row(f"Set C axis {i + 1} [g]", lam_c[i], v) for i, v in enumerate(APPARENT_MASS_C)]
    r = mahi_rounding()  # Set M: file p and p with §2.3's published COMs
    for label, p_m in (("file", r.p_file), ("published COMs", r.p_published)):
        lam_m = _apparent_mass_g(p_m)
        rows += [row(f"Set M ({label}) axis {i + 1} [g]", lam_m[i], v)
                 for i, v in enumerate(APPARENT_MASS_M)]
    check_rows(rows, proof, "apparent mass at q0, no rotor")

    by_rotor = {}
    for j_m in (ROTOR_MAHI, ROTOR_DATASHEET):
        lam = _apparent_mass_g(_with_rotor(p_c, j_m))
        by_rotor[j_m] = [row(f"J_m={j_m:g} axis {i + 1} [g]", lam[i], v)
                         for i, v in enumerate(APPARENT_MASS_C_ROTOR)]
        proof.record(f"Set C with rotor J_m = {j_m:g} kg m^2: "
                     f"({', '.join(f'{x:.2f}' for x in lam)}) g vs §4 "
                     f"({', '.join(APPARENT_MASS_C_ROTOR)}) g")
    check_rows(by_rotor[ROTOR_MAHI], proof, "with MAHI's rotor 1.08e-6")
    assert any(r.err > r.tol for r in by_rotor[ROTOR_DATASHEET])
    device_rotor = support.robot().device.rotor_inertia
    proof.record(f"the parameter file's device rotor inertia is {device_rotor:g} kg m^2 "
                 f"(datasheet): pvec(rotor=True) does not reproduce §4's with-rotor figures")


# =============================================================================================
# 6. Reading A vs reading B
# =============================================================================================
def test_reading_b_is_not_the_parameter_file(proof) -> None:
    """§4's reading-B M(q0) = diag(3.893e-3, 2.746e-3, 1.461e-3) is reproduced only when the be/df
    tensors are taken about their own COMs; the parameter file's p (reading A, tensors about O)
    does not give it."""
    r = support.robot().sets["cavusoglu2002"]
    p_a = support.pvec("cavusoglu2002")
    given = {f"{b}__I{ax}{ax}": r.bodies[b].inertia_given[k][k]
             for b in ("be", "df") for k, ax in enumerate("xyz")}
    p_b = with_entries(p_a, **given)
    results = {}
    for label, p in (("reading B", p_b), ("reading A (file)", p_a)):
        M = c_eval(Q0, np.zeros(3), p)["M"]
        results[label] = [row(f"{label} M{i + 1}{i + 1}", M[i, i], v)
                          for i, v in enumerate(READING_B_M_Q0)]
        proof.record(f"{label}: M(q0) diagonal ({', '.join(f'{M[i, i]:.4e}' for i in range(3))});"
                     f" off-diagonal max |.| {np.max(np.abs(M - np.diag(np.diag(M)))):.1e}")
    check_rows(results["reading B"], proof, "reading B vs §4")
    assert all(r.err > r.tol for r in results["reading A (file)"])
    for b in ("be", "df"):
        assert r.bodies[b].inertia_about == "pivot"
