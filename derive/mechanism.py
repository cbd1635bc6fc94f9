"""Geometry of the PHANToM Premium 1.5A mechanism, written once for every symbolic backend.

Everything here is plain arithmetic on scalars (``+ - *`` only) and on the cosines and
sines of the joint angles, so the same code builds CasADi SX graphs (``model_casadi``) and
SymPy expressions (``model_sympy``). Vectors are 3-tuples, matrices tuples of rows.

Source: phantom_model.md §1.1 and §2.1 (paper frame: x right, y up, z toward the user;
shoulder O = (0, l2, -l1); upper-arm direction u(q2) = (0, s2, c2); forearm direction
v(q3) = (0, -c3, s3); elbow E = O + l1 R_y(q1) u; crank point D = O + l3 R_y(q1) v;
tip = E + l2 R_y(q1) v, which is the origin at q = 0).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

Scalar = Any
Vec = tuple[Scalar, Scalar, Scalar]
Mat = tuple[Vec, Vec, Vec]

#: Pivots a body may hang from (phantom_model.md §2.1).
PIVOTS: tuple[str, ...] = ("O", "E", "D")


@dataclass(frozen=True)
class BodySpec:
    """Where a moving body hangs and which joint besides the turret turns it."""

    name: str
    rotates_with: int  # 2 or 3: the body's orientation is R_y(q1) R_x(-q_k)
    pivot: str  # "O", "E" or "D"


#: The PHANToM's structure (phantom_model.md §2.1 table); the parameter file restates it
#: under [mechanism] and ``derive.params`` checks that both agree.
PHANTOM_BODIES: tuple[BodySpec, ...] = (
    BodySpec("be", 2, "O"),
    BodySpec("df", 3, "O"),
    BodySpec("a", 3, "E"),
    BodySpec("c", 2, "D"),
)


def add(a: Sequence[Scalar], b: Sequence[Scalar]) -> Vec:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: Sequence[Scalar], b: Sequence[Scalar]) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(k: Scalar, a: Sequence[Scalar]) -> Vec:
    return (k * a[0], k * a[1], k * a[2])


def dot(a: Sequence[Scalar], b: Sequence[Scalar]) -> Scalar:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: Sequence[Scalar], b: Sequence[Scalar]) -> Vec:
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


def matvec(m: Mat, v: Sequence[Scalar]) -> Vec:
    return (dot(m[0], v), dot(m[1], v), dot(m[2], v))


def transpose(m: Mat) -> Mat:
    return (
        (m[0][0], m[1][0], m[2][0]),
        (m[0][1], m[1][1], m[2][1]),
        (m[0][2], m[1][2], m[2][2]),
    )


def matmul(a: Mat, b: Mat) -> Mat:
    bt = transpose(b)
    return tuple(tuple(dot(row, col) for col in bt) for row in a)  # type: ignore[return-value]


def quad(v: Sequence[Scalar], m: Mat) -> Scalar:
    """v^T m v."""
    return dot(v, matvec(m, v))


def rot_y(c: Scalar, s: Scalar) -> Mat:
    """R_y(a) with c = cos a, s = sin a; R_y(a) (0, 0, r) = (r s, 0, r c) (§1.1)."""
    return ((c, 0, s), (0, 1, 0), (-s, 0, c))


def rot_x_neg(c: Scalar, s: Scalar) -> Mat:
    """R_x(-a) with c = cos a, s = sin a; R_x(-a) z_hat = (0, s, c) = u(a) (§2.1)."""
    return ((1, 0, 0), (0, c, s), (0, -s, c))


def body_rotation_in_turret(spec: BodySpec, c: Sequence[Scalar], s: Sequence[Scalar]) -> Mat:
    """Body orientation relative to the turret frame: R_x(-q_k), k = spec.rotates_with."""
    k = spec.rotates_with - 1
    return rot_x_neg(c[k], s[k])


def shoulder(p: Mapping[str, Scalar]) -> Vec:
    """Shoulder O = (0, l2, -l1) in the world frame; every joint axis passes through it."""
    return (0, p["l2"], -p["l1"])


def pivots_in_turret(
    p: Mapping[str, Scalar], c: Sequence[Scalar], s: Sequence[Scalar]
) -> dict[str, Vec]:
    """Pivot positions relative to O, in turret axes (world axes rotated by R_y(q1)^T)."""
    u = (0, s[1], c[1])  # upper-arm direction, R_x(-q2) z_hat
    v = (0, -c[2], s[2])  # forearm direction, R_x(-q3) (-y_hat)
    return {"O": (0, 0, 0), "E": scale(p["l1"], u), "D": scale(p["l3"], v)}


def tip_in_turret(p: Mapping[str, Scalar], c: Sequence[Scalar], s: Sequence[Scalar]) -> Vec:
    """Tip position relative to O in turret axes: l1 u(q2) + l2 v(q3)."""
    return (0, p["l1"] * s[1] - p["l2"] * c[2], p["l1"] * c[1] + p["l2"] * s[2])


def com_in_turret(
    spec: BodySpec,
    p: Mapping[str, Scalar],
    c: Sequence[Scalar],
    s: Sequence[Scalar],
) -> Vec:
    """Centre of mass of a body relative to O in turret axes: pivot + R_x(-q_k) r."""
    r = (p[f"{spec.name}.rx"], p[f"{spec.name}.ry"], p[f"{spec.name}.rz"])
    pivot = pivots_in_turret(p, c, s)[spec.pivot]
    return add(pivot, matvec(body_rotation_in_turret(spec, c, s), r))


def inertia_com(spec: BodySpec, p: Mapping[str, Scalar]) -> Mat:
    """Inertia tensor about the COM in home-pose axes (full tensor entries)."""
    n = spec.name
    xy, xz, yz = p[f"{n}.Ixy"], p[f"{n}.Ixz"], p[f"{n}.Iyz"]
    return (
        (p[f"{n}.Ixx"], xy, xz),
        (xy, p[f"{n}.Iyy"], yz),
        (xz, yz, p[f"{n}.Izz"]),
    )


def to_world(
    c: Sequence[Scalar], s: Sequence[Scalar], p: Mapping[str, Scalar], w: Sequence[Scalar]
) -> Vec:
    """World position of a point given relative to O in turret axes: O + R_y(q1) w."""
    return add(shoulder(p), matvec(rot_y(c[0], s[0]), w))
