"""Published closed forms of the PHANToM model, transcribed from phantom_model.md §2-§3.

Every expression below is a literal transcription of ../shared/reference/phantom_model.md
(the section is named on each item) in the symbols of Cavusoglu, Feygin & Tendick (2002)
("C02"), with the joint symbols of ``derive.model_sympy`` (``Q``, ``QD``) so that the
transcriptions can be compared with the derived model. Nothing here is derived: printed
decimals are kept as exact rationals of the printed digits (``sp.Rational("2.16031e-3")``).

Used by verify/test_reference.py.
"""

from __future__ import annotations

import sympy as sp

from derive.model_sympy import QD, Q

q1, q2, q3 = Q
qd1, qd2, qd3 = QD
s2, c2 = sp.sin(q2), sp.cos(q2)
s3, c3 = sp.sin(q3), sp.cos(q3)


def _syms(names: str) -> tuple[sp.Symbol, ...]:
    return tuple(sp.symbols(names, real=True, seq=True))


# --- C02's named symbols (§2.2, §3.1) ------------------------------------------------------
# a, c: tensors about their COM; be, df: tensors about the shoulder O (reading A, §2.2).
Iaxx, Iayy, Iazz = _syms("Iaxx Iayy Iazz")
Icxx, Icyy, Iczz = _syms("Icxx Icyy Iczz")
Ibexx, Ibeyy, Ibezz = _syms("Ibexx Ibeyy Ibezz")
Idfxx, Idfyy, Idfzz = _syms("Idfxx Idfyy Idfzz")
(Ibaseyy,) = _syms("Ibaseyy")
l1, l2, l3, l5, l6 = _syms("l1 l2 l3 l5 l6")
ma, mc, mbe, mdf = _syms("ma mc mbe mdf")
(g,) = _syms("g")
#: §3.3 COM distances: a from E along the forearm, c from D along the coupler.
rho_a, rho_c = _syms("rho_a rho_c")

C02_SYMBOLS: tuple[sp.Symbol, ...] = (
    Iaxx, Iayy, Iazz, Icxx, Icyy, Iczz, Ibexx, Ibeyy, Ibezz, Idfxx, Idfyy, Idfzz,
    Ibaseyy, l1, l2, l3, l5, l6, ma, mc, mbe, mdf, g,
)

R = sp.Rational

#: §2.2 C02 segment table (via [MAHI-cav]) and §3.1 "g = 9.81", as exact printed decimals.
C02_VALUES: dict[sp.Symbol, sp.Rational] = {
    ma: R("0.0202"), Iaxx: R("0.4864e-4"), Iayy: R("0.001843e-4"), Iazz: R("0.4864e-4"),
    mc: R("0.0249"), Icxx: R("0.959e-4"), Icyy: R("0.959e-4"), Iczz: R("0.0051e-4"),
    mbe: R("0.2359"), Ibexx: R("11.09e-4"), Ibeyy: R("10.06e-4"), Ibezz: R("0.591e-4"),
    mdf: R("0.1906"), Idfxx: R("7.11e-4"), Idfyy: R("0.629e-4"), Idfzz: R("6.246e-4"),
    Ibaseyy: R("11.87e-4"),
    l1: R("0.215"), l2: R("0.170"), l3: R("0.0325"), l5: R("-0.0368"), l6: R("0.0527"),
    g: R("9.81"),
}

# --- §3.1 Cavusoglu M(q) and gravity, as transcribed in [MAHI-cav] --------------------------
A0 = R(1, 8) * (
    4 * Iayy + 4 * Iazz + 8 * Ibaseyy + 4 * Ibeyy + 4 * Ibezz + 4 * Icyy + 4 * Iczz
    + 4 * Idfyy + 4 * Idfzz + 4 * l1**2 * ma + l2**2 * ma + l1**2 * mc + 4 * l3**2 * mc
)
A2 = R(1, 8) * (4 * Ibeyy - 4 * Ibezz + 4 * Icyy - 4 * Iczz + l1**2 * (4 * ma + mc))
A3 = R(1, 8) * (4 * Iayy - 4 * Iazz + 4 * Idfyy - 4 * Idfzz - l2**2 * ma - 4 * l3**2 * mc)
A4 = l1 * (l2 * ma + l3 * mc)

#: §3.1 "Numbers for the C02 set (g = 9.81)": name -> (expression, printed value). The
#: gravity items are the printed coefficients of cos q2 (N2) and sin q3 (N3).
C02_NUMBERS_3_1: dict[str, tuple[sp.Expr, str]] = {
    "A0": (A0, "2.832788e-3"),
    "A2": (A2, "1.131893e-3"),
    "A3": (A3, "-3.912007e-4"),
    "A4": (A4, "9.122987e-4"),
    "M22": (R(1, 4) * (4 * (Ibexx + Icxx + l1**2 * ma) + l1**2 * mc), "2.426396e-3"),
    "M33": (R(1, 4) * (4 * Iaxx + 4 * Idfxx + l2**2 * ma + 4 * l3**2 * mc), "9.318856e-4"),
    "N2/cos q2": (R(1, 2) * g * (2 * l1 * ma + 2 * l5 * mbe + l1 * mc), "-0.0162980"),
    "N3/sin q3": (R(1, 2) * g * (l2 * ma + 2 * l3 * mc - 2 * l6 * mdf), "-0.0737552"),
}


# --- §1.1 forward kinematics, Jacobian and its derivative (the paper's frame) ------------------
def fk_1_1() -> sp.Matrix:
    """§1.1: x = s1 (l1 c2 + l2 s3), y = l2 - l2 c3 + l1 s2, z = -l1 + c1 (l1 c2 + l2 s3)."""
    s1, c1 = sp.sin(q1), sp.cos(q1)
    r = l1 * c2 + l2 * s3
    return sp.Matrix([s1 * r, l2 - l2 * c3 + l1 * s2, -l1 + c1 * r])


def jacobian_1_1() -> sp.Matrix:
    """§1.1's J, with r = l1 c2 + l2 s3 (as printed, not differentiated here)."""
    s1, c1 = sp.sin(q1), sp.cos(q1)
    r = l1 * c2 + l2 * s3
    return sp.Matrix([[c1 * r, -l1 * s1 * s2, l2 * s1 * c3],
                      [0, l1 * c2, l2 * s3],
                      [-s1 * r, -l1 * c1 * s2, l2 * c1 * c3]])


def jacobian_dot_1_1() -> sp.Matrix:
    """§1.1's Jdot, row by row as printed, with rdot = -l1 s2 qd2 + l2 c3 qd3."""
    s1, c1 = sp.sin(q1), sp.cos(q1)
    r = l1 * c2 + l2 * s3
    rd = -l1 * s2 * qd2 + l2 * c3 * qd3
    return sp.Matrix([
        [-s1 * r * qd1 + c1 * rd, -l1 * (c1 * s2 * qd1 + s1 * c2 * qd2),
         l2 * (c1 * c3 * qd1 - s1 * s3 * qd3)],
        [0, -l1 * s2 * qd2, l2 * c3 * qd3],
        [-c1 * r * qd1 - s1 * rd, l1 * (s1 * s2 * qd1 - c1 * c2 * qd2),
         -l2 * (s1 * c3 * qd1 + c1 * s3 * qd3)],
    ])


def c02_mass_matrix() -> sp.Matrix:
    """§3.1 inertia matrix M(q) (M12 = M13 = 0)."""
    m11 = A0 + A2 * sp.cos(2 * q2) + A3 * sp.cos(2 * q3) + A4 * c2 * s3
    m22 = R(1, 4) * (4 * (Ibexx + Icxx + l1**2 * ma) + l1**2 * mc)
    m33 = R(1, 4) * (4 * Iaxx + 4 * Idfxx + l2**2 * ma + 4 * l3**2 * mc)
    m23 = -R(1, 2) * l1 * (l2 * ma + l3 * mc) * sp.sin(q2 - q3)
    return sp.Matrix([[m11, 0, 0], [0, m22, m23], [0, m23, m33]])


def c02_gravity() -> sp.Matrix:
    """§3.1 gravity vector N(q), for tau = M qdd + C qd + N."""
    n2 = R(1, 2) * g * (2 * l1 * ma + 2 * l5 * mbe + l1 * mc) * c2
    n3 = R(1, 2) * g * (l2 * ma + 2 * l3 * mc - 2 * l6 * mdf) * s3
    return sp.Matrix([0, n2, n3])


# --- §3.2 Coriolis matrix, as transcribed (with the C32 sign erratum) ----------------------
def c02_coriolis_transcribed() -> sp.Matrix:
    """§3.2 C(q, qd) exactly as transcribed in [MAHI-cav], including C32 = +(...) qd2."""
    ka = 4 * Ibeyy - 4 * Ibezz + 4 * Icyy - 4 * Iczz + 4 * l1**2 * ma + l1**2 * mc
    kb = -4 * Iayy + 4 * Iazz - 4 * Idfyy + 4 * Idfzz + l2**2 * ma + 4 * l3**2 * mc
    h2 = l1 * (l2 * ma + l3 * mc)
    c11 = R(1, 8) * (
        -2 * s2 * (ka * c2 + 2 * h2 * s3) * qd2
        + 2 * c3 * (2 * h2 * c2 + kb * s3) * qd3
    )
    c12 = -R(1, 8) * (
        (4 * Ibeyy - 4 * Ibezz + 4 * Icyy - 4 * Iczz + l1**2 * (4 * ma + mc)) * sp.sin(2 * q2)
        + 4 * h2 * s2 * s3
    ) * qd1
    c13 = -R(1, 8) * (-4 * h2 * c2 * c3 - kb * sp.sin(2 * q3)) * qd1
    c23 = R(1, 2) * h2 * sp.cos(q2 - q3) * qd3
    c32 = +R(1, 2) * h2 * sp.cos(q2 - q3) * qd2  # the sign §3.2 flags as an erratum
    return sp.Matrix([[c11, c12, c13], [-c12, 0, c23], [-c13, c32, 0]])


def c02_coriolis_compact() -> sp.Matrix:
    """§3.2 "Equivalent compact form (Christoffel-consistent)" in A2, A3, A4."""
    k2 = A2 * sp.sin(2 * q2) + R(1, 2) * A4 * s2 * s3
    k3 = R(1, 2) * A4 * c2 * c3 - A3 * sp.sin(2 * q3)
    c11 = -k2 * qd2 + k3 * qd3
    c12 = -k2 * qd1
    c13 = k3 * qd1
    c23 = R(1, 2) * A4 * sp.cos(q2 - q3) * qd3
    c32 = -R(1, 2) * A4 * sp.cos(q2 - q3) * qd2
    return sp.Matrix([[c11, c12, c13], [-c12, 0, c23], [-c13, c32, 0]])


# --- §3.3 generalized closed form (COM distances rho_a, rho_c free) ------------------------
h_general = ma * l1 * rho_a + mc * l3 * rho_c


def general_m11() -> sp.Expr:
    """§3.3 M11."""
    return (
        Ibaseyy + (Ibeyy + Icyy) * c2**2 + (Ibezz + Iczz) * s2**2
        + (Iayy + Idfyy) * c3**2 + (Iazz + Idfzz) * s3**2
        + ma * (l1 * c2 + rho_a * s3) ** 2 + mc * (rho_c * c2 + l3 * s3) ** 2
    )


def general_mass_matrix() -> sp.Matrix:
    """§3.3 inertia matrix (M12 = M13 = 0)."""
    m22 = Ibexx + Icxx + ma * l1**2 + mc * rho_c**2
    m33 = Iaxx + Idfxx + ma * rho_a**2 + mc * l3**2
    m23 = -h_general * sp.sin(q2 - q3)
    return sp.Matrix([[general_m11(), 0, 0], [0, m22, m23], [0, m23, m33]])


def general_gravity() -> sp.Matrix:
    """§3.3 gravity vector."""
    return sp.Matrix([
        0,
        g * (ma * l1 + mc * rho_c + mbe * l5) * c2,
        g * (ma * rho_a + mc * l3 - mdf * l6) * s3,
    ])


def general_coriolis() -> sp.Matrix:
    """§3.3 Coriolis matrix (C12 = 1/2 dM11/dq2 qd1, ..., C32 = -h cos(q2 - q3) qd2)."""
    d2 = sp.diff(general_m11(), q2) / 2
    d3 = sp.diff(general_m11(), q3) / 2
    c11 = d2 * qd2 + d3 * qd3
    c12 = d2 * qd1
    c13 = d3 * qd1
    c23 = h_general * sp.cos(q2 - q3) * qd3
    c32 = -h_general * sp.cos(q2 - q3) * qd2
    return sp.Matrix([[c11, c12, c13], [-c12, 0, c23], [-c13, c32, 0]])


# --- §3.4 corrected M and g for MAHI's CAD parameters ---------------------------------------
#: §3.4 "Corrected M for MAHI's parameters" and "Gravity" (g2, g3 given as g * (...),
#: g = 9.80665): entry -> list of (basis function, printed coefficient). The basis functions
#: are exactly the ones printed in §3.4 (cos^2, sin 2q, cos(q2 - q3), ...).
MAHI_CORRECTED: dict[str, list[tuple[sp.Expr, str]]] = {
    "M11": [
        (sp.Integer(1), "2.16031e-3"),
        (c2**2, "2.70429e-3"),
        (c3**2, "-8.69996e-4"),
        (c2 * s3, "7.49540e-4"),
        (c2 * c3, "2.66259e-7"),
        (sp.sin(2 * q2), "-1.00189e-6"),
        (sp.sin(2 * q3), "-7.04803e-6"),
    ],
    "M12": [(s2, "4.48651e-5"), (c2, "-4.40907e-7")],
    "M13": [(s3, "-3.75856e-6"), (c3, "-5.21760e-5")],
    "M22": [(sp.Integer(1), "2.72364e-3")],
    "M23": [(sp.sin(q2 - q3), "-3.74770e-4"), (sp.cos(q2 - q3), "1.33129e-7")],
    "M33": [(sp.Integer(1), "8.88776e-4")],
    "g2/g": [(s2, "1.68204e-5"), (c2, "-1.19104e-3")],
    "g3/g": [(s3, "-8.89825e-3"), (c3, "1.31833e-4")],
}
MAHI_GRAVITY = R("9.80665")  # §3.4 "N·m, g = 9.80665"

# --- §2.3 MAHI CAD values "as published" (DH frames) and their paper-frame axes ------------
#: §2.3 "As published" masses [kg] (printed to 1e-6 kg).
MAHI_PUBLISHED_MASS: dict[str, str] = {
    "a": "0.026220", "c": "0.026146", "be": "0.267840", "df": "0.215420", "turret": "0.361590",
}
#: §2.3 "As published" COM [m] in MAHI's DH frames (more digits than the converted table).
MAHI_PUBLISHED_COM: dict[str, tuple[str, str, str]] = {
    "a": ("2.423e-5", "-0.05237892", "0"),
    "c": ("0", "0.10477739", "0"),
    "be": ("-0.03518875", "-6.28e-5", "0.00232416"),
    "df": ("-0.05153541", "6.0903e-4", "0.00402873"),
    "turret": ("-0.01048563", "0.01396387", "-0.05380827"),
}
#: §2.3 "As published" inertia about the COM {xx, xy, xz, yy, yz, zz}; xy, xz, yz are
#: SolidWorks products of inertia, so the tensor carries -xy etc. off the diagonal (§2.3).
MAHI_PUBLISHED_INERTIA: dict[str, tuple[str, str, str, str, str, str]] = {
    "a": ("6.029e-5", "0", "0", "5.7e-7", "0", "6.004e-5"),
    "c": ("1.3177e-4", "0", "0", "8.9e-7", "0", "1.3138e-4"),
    "be": ("1.133e-4", "4.1e-7", "-2.296e-5", "9.1667e-4", "4.8e-7", "8.2222e-4"),
    "df": ("1.214e-4", "-3.2e-7", "-7.45e-6", "2.6133e-4", "3.23e-6", "1.5823e-4"),
    "turret": ("1.5202e-3", "5.838e-5", "1.8147e-4", "1.2112e-3", "2.3832e-4", "9.3887e-4"),
}
#: Paper axis k = sign * published DH axis idx, as (sign, idx) per paper axis. Read off the
#: §2.3 "Converted to the paper frame" table; every map is a proper rotation (det +1) and the
#: two bodies of a DH chain share it (chain 1: be, a; chain 2: df, c). a's x sign only
#: multiplies zeros, so it is fixed by the chain. verify/test_reference.py checks that the
#: converted table (and the parameter file) is exactly this map, up to rounding of the COM.
MAHI_AXES: dict[str, tuple[tuple[int, int], tuple[int, int], tuple[int, int]]] = {
    "a": ((-1, 2), (1, 1), (1, 0)),
    "be": ((-1, 2), (1, 1), (1, 0)),
    "c": ((-1, 2), (-1, 0), (1, 1)),
    "df": ((-1, 2), (-1, 0), (1, 1)),
    "turret": ((1, 1), (1, 2), (1, 0)),
}


def mahi_published_com_paper(body: str) -> tuple[sp.Rational, sp.Rational, sp.Rational]:
    """§2.3 published COM of ``body`` in paper axes (exact printed digits)."""
    pub = [R(v) for v in MAHI_PUBLISHED_COM[body]]
    return tuple(sign * pub[idx] for sign, idx in MAHI_AXES[body])  # type: ignore[return-value]


def mahi_published_inertia_paper(body: str) -> sp.Matrix:
    """§2.3 published COM tensor of ``body`` in paper axes (exact printed digits)."""
    xx, xy, xz, yy, yz, zz = (R(v) for v in MAHI_PUBLISHED_INERTIA[body])
    dh = sp.Matrix([[xx, -xy, -xz], [-xy, yy, -yz], [-xz, -yz, zz]])
    rot = sp.zeros(3, 3)
    for k, (sign, idx) in enumerate(MAHI_AXES[body]):
        rot[k, idx] = sign
    return rot * dh * rot.T
