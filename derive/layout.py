"""Layout of the model parameter vector ``p`` shared by every generated function.

The generated C functions (``generated/ph15_gen*.h``) take ``p`` as an input so that one
compiled model serves both the true plant and the controller's estimate. This module is
the single definition of that layout; ``derive.codegen`` writes it into
``generated/ph15_gen_params.h`` as named indices, and ``derive.params`` fills it from a
parameter file.

Conventions (phantom_model.md §1.1, §2.1):

* Paper frame: x lateral (user's right), y vertical up, z toward the user; gravity acts
  along -y; the tip is at the origin when q = 0.
* Every body turns with the turret (joint 1) and with one of joints 2 or 3. Its centre of
  mass is ``pivot + R_b(q) r`` with ``r`` the offset at the home pose, and its inertia
  tensor is taken **about its centre of mass** in home-pose paper axes (the loader converts
  tensors given about the pivot with the parallel-axis theorem).
* The turret contributes only its moment of inertia about the vertical joint-1 axis: its
  angular velocity is always q1_dot * y_hat and its centre of mass moves on a horizontal
  circle, so no other inertial parameter of it enters T or U (phantom_model.md §2.3).
* ``rotor_k`` is the rotor inertia reflected to joint k, J_m * eta_k**2 (phantom_model.md
  §5); it adds 0.5 * rotor_k * qk_dot**2 to T. Zero reproduces the published closed forms.
* ``payload_mass`` is a point mass at the tip (the tool or the paper's 22 g / 23 g weights).
"""

from __future__ import annotations

from typing import Final

#: Moving rigid bodies of the PHANToM body model, in p order (phantom_model.md §2.1).
BODIES: Final[tuple[str, ...]] = ("be", "df", "a", "c")

#: Per-body parameters, in p order: mass [kg], COM offset at home [m], inertia about COM
#: [kg m^2] (full symmetric tensor entries, not products of inertia).
BODY_FIELDS: Final[tuple[str, ...]] = (
    "m",
    "rx",
    "ry",
    "rz",
    "Ixx",
    "Iyy",
    "Izz",
    "Ixy",
    "Ixz",
    "Iyz",
)

#: Scalar parameters ahead of the bodies, in p order, with units.
SCALARS: Final[tuple[tuple[str, str, str], ...]] = (
    ("gravity", "m/s^2", "gravitational acceleration, acting along -y"),
    ("l1", "m", "upper-arm length, shoulder O to elbow E"),
    ("l2", "m", "forearm length, elbow E to tip"),
    ("l3", "m", "parallelogram crank length, shoulder O to D"),
    ("turret_Iyy", "kg m^2", "turret moment of inertia about the vertical joint-1 axis"),
    ("payload_mass", "kg", "point mass at the tip"),
    ("rotor_1", "kg m^2", "rotor inertia reflected to joint 1 (J_m eta_1^2)"),
    ("rotor_2", "kg m^2", "rotor inertia reflected to joint 2 (J_m eta_2^2)"),
    ("rotor_3", "kg m^2", "rotor inertia reflected to joint 3 (J_m eta_3^2)"),
)

BODY_UNITS: Final[dict[str, str]] = {
    "m": "kg",
    "rx": "m",
    "ry": "m",
    "rz": "m",
    "Ixx": "kg m^2",
    "Iyy": "kg m^2",
    "Izz": "kg m^2",
    "Ixy": "kg m^2",
    "Ixz": "kg m^2",
    "Iyz": "kg m^2",
}


def names() -> tuple[str, ...]:
    """All entries of p in order, e.g. ``("gravity", ..., "be.m", "be.rx", ...)``."""
    out = [name for name, _, _ in SCALARS]
    for body in BODIES:
        out.extend(f"{body}.{field}" for field in BODY_FIELDS)
    return tuple(out)


NAMES: Final[tuple[str, ...]] = names()
NP: Final[int] = len(NAMES)
INDEX: Final[dict[str, int]] = {name: i for i, name in enumerate(NAMES)}


def unit(name: str) -> str:
    """Unit of entry ``name`` of p."""
    for scalar, scalar_unit, _ in SCALARS:
        if scalar == name:
            return scalar_unit
    _, field = name.split(".")
    return BODY_UNITS[field]


def c_macro(name: str) -> str:
    """C macro name of the index of entry ``name``: ``be.Ixx`` -> ``PH15_P_BE_IXX``."""
    return "PH15_P_" + name.replace(".", "_").upper()
