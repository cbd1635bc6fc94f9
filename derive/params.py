"""Typed loader and validator of the robot parameter file, and builder of the vector ``p``.

The robot is described as data in ``params/phantom_premium_1_5a.toml`` (schema
``ph15-robot/1``): the body structure (``[mechanism]``), the physical device
(``[device]``: transmission, motor, encoder, torque limits, friction placeholders, joint
limits, hard stops) and one or more inertial/kinematic parameter sets (``[sets.<name>]``).
Every number in the file is an inline table ``{ value = ..., source = "..." }``.

:func:`load_robot` parses and validates the whole file before returning anything; on the
first problem it raises :class:`ParameterFileError` naming the file, the dotted key and the
reason. :func:`parameter_vector` turns a loaded set into ``p`` in the order of
:data:`derive.layout.NAMES`.

Validation tolerances (all relative, so they do not depend on the size of the body):

* symmetry: ``max |I_ij - I_ji| <= SYMMETRY_RTOL * max |I_ij|`` with ``SYMMETRY_RTOL = 1e-12``
  (the file should hold exactly symmetric tensors; this only forgives float round-off);
* positive semi-definiteness: ``lambda_min >= -PSD_RTOL * max |I_ij|`` with
  ``PSD_RTOL = 1e-12``; ``numpy.linalg.eigvalsh`` is accurate to about 1e-16 ``||I||``, so
  this accepts exact rank-deficient tensors (a thin rod's zero axial moment) and rejects any
  physically meaningful negative moment;
* triangle inequality on the principal moments (eigenvalues):
  ``lambda_i - (lambda_j + lambda_k) <= TRIANGLE_RTOL * (lambda_1 + lambda_2 + lambda_3)``
  with ``TRIANGLE_RTOL = 1e-9``; this admits the equality case (thin rods, flat plates) up
  to float round-off, but not a real violation hidden by rounded data (that needs a waiver).

Both the tensor as written and, for ``inertia_about = "pivot"``, the tensor moved to the
centre of mass are checked (a tensor about another point is the COM tensor plus a point-mass
term, so the COM tensor is the stricter test). A body whose tensor violates the triangle
inequality is rejected unless it carries ``triangle_inequality_waiver = "<reason>"``; the
waiver is logged as a warning and kept on :attr:`Body.triangle_waiver` for reports. A waiver
on a body that does not need one is rejected as stale. A waiver never excuses a tensor that
is not positive semi-definite.
"""

from __future__ import annotations

import difflib
import logging
import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final, NoReturn

import numpy as np

from derive import layout
from derive import mechanism as mech

__all__ = [
    "DEFAULT_ROBOT_FILE",
    "PSD_RTOL",
    "SCHEMA",
    "SYMMETRY_RTOL",
    "TRIANGLE_RTOL",
    "Body",
    "Device",
    "InertiaError",
    "ParameterFileError",
    "ParameterSet",
    "RobotModelFile",
    "check_inertia_tensor",
    "load_parameter_vector",
    "load_robot",
    "parallel_axis_to_com",
    "parameter_vector",
]

_log = logging.getLogger(__name__)

def _default_robot_file() -> Path:
    """params/ of the source tree; in an installed wheel the same file is package data
    (``derive/robot_data/``, mapped from params/ by pyproject.toml)."""
    here = Path(__file__).resolve()
    repo = here.parents[1] / "params" / "phantom_premium_1_5a.toml"
    return repo if repo.is_file() else here.parent / "robot_data" / "phantom_premium_1_5a.toml"


#: The robot file shipped with the repository (or with the installed package).
DEFAULT_ROBOT_FILE: Final[Path] = _default_robot_file()

#: Schema identifier the loader accepts.
SCHEMA: Final[str] = "ph15-robot/1"

SYMMETRY_RTOL: Final[float] = 1e-12
PSD_RTOL: Final[float] = 1e-12
TRIANGLE_RTOL: Final[float] = 1e-9

_PIVOTS: Final[tuple[str, ...]] = ("O", "E", "D")
_ROTATES_WITH: Final[tuple[int, ...]] = (2, 3)
_INERTIA_ABOUT: Final[tuple[str, ...]] = ("com", "pivot")

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]


# --------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------


class ParameterFileError(ValueError):
    """A parameter file is unreadable, malformed or physically inconsistent.

    ``path`` is the file, ``key`` the dotted key path of the offending entry (``"<toml>"``
    when the file cannot be read or parsed) and ``reason`` what is wrong with it.
    """

    def __init__(self, path: str | Path, key: str, reason: str) -> None:
        self.path = Path(path)
        self.key = key
        self.reason = reason
        super().__init__(f"{self.path}: {key}: {reason}")

    def __str__(self) -> str:
        return f"{self.path}: {self.key}: {self.reason}"


class InertiaError(ValueError):
    """An inertia tensor is not the inertia of a rigid body.

    ``kind`` is ``"shape"``, ``"finite"``, ``"symmetry"``, ``"psd"`` or ``"triangle"``.
    """

    def __init__(self, kind: str, reason: str) -> None:
        self.kind = kind
        self.reason = reason
        super().__init__(reason)


# --------------------------------------------------------------------------------------
# Data classes
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Body:
    """A moving body of one parameter set, with its inertia about its own centre of mass.

    ``com`` is the COM offset from the pivot at the home pose in paper axes [m];
    ``inertia_com`` the full tensor about the COM in home-pose paper axes [kg m^2];
    ``inertia_about`` and ``inertia_given`` record the tensor as written in the file.
    ``sources`` maps the file keys (``mass_kg``, ``com_m``, ``inertia_kg_m2``) to their
    source texts.
    """

    name: str
    description: str
    rotates_with: int
    pivot: str
    mass: float
    com: Vec3
    inertia_com: Mat3
    inertia_about: str
    inertia_given: Mat3
    triangle_waiver: str | None
    sources: dict[str, str]


@dataclass(frozen=True)
class ParameterSet:
    """An inertial/kinematic parameter set (``[sets.<name>]``).

    ``turret_Iyy`` is the turret's moment of inertia about the vertical joint-1 axis [kg m^2]
    (the only turret quantity that enters the dynamics). ``sources`` maps set-level file keys
    (``gravity_m_s2``, ``l1_m``, ..., ``turret.mass_kg`` ...) to their source texts.
    """

    name: str
    description: str
    source: str
    gravity: float
    l1: float
    l2: float
    l3: float
    turret_Iyy: float  # noqa: N815 - the name used by derive.layout
    payload_mass: float
    bodies: dict[str, Body]
    sources: dict[str, str]

    @property
    def waivers(self) -> dict[str, str]:
        """Triangle-inequality waivers of this set: body name -> reason."""
        return {
            name: body.triangle_waiver
            for name, body in self.bodies.items()
            if body.triangle_waiver is not None
        }


@dataclass(frozen=True)
class Device:
    """Data of the physical device (``[device]``); per-joint values are 3-tuples.

    Units: rad, s, N m, kg m^2, A, ohm, K/W, degC. ``joint_resolution`` is derived as
    2 pi / (encoder_counts_per_rev * gear_ratio). ``coupling_lower/upper`` bound
    theta3 - theta2. ``sources`` maps the file keys to their source texts.
    """

    description: str
    gear_ratio: Vec3
    rotor_inertia: float
    torque_constant: float
    motor_resistance: float
    torque_continuous: Vec3
    torque_peak: Vec3
    thermal_resistance_winding_housing: float
    thermal_resistance_housing_ambient: float
    thermal_time_constant_winding: float
    thermal_time_constant_motor: float
    max_winding_temperature: float
    encoder_counts_per_rev: int
    joint_resolution: Vec3
    friction_viscous: Vec3
    friction_coulomb: Vec3
    friction_smoothing: float
    joint_lower: Vec3
    joint_upper: Vec3
    coupling_lower: float
    coupling_upper: float
    hard_stop_stiffness: float
    hard_stop_damping: float
    sources: dict[str, str]

    @property
    def reflected_rotor_inertia(self) -> Vec3:
        """Rotor inertia reflected to each joint, J_m eta_k^2 [kg m^2]."""
        j = self.rotor_inertia
        eta = self.gear_ratio
        return (j * eta[0] * eta[0], j * eta[1] * eta[1], j * eta[2] * eta[2])


@dataclass(frozen=True)
class RobotModelFile:
    """A fully validated robot parameter file."""

    path: Path
    schema: str
    robot: str
    frame: str
    mechanism: dict[str, tuple[int, str]]
    device: Device
    sets: dict[str, ParameterSet]


# --------------------------------------------------------------------------------------
# Inertia helpers (public: also used by tests and reports)
# --------------------------------------------------------------------------------------


def parallel_axis_to_com(inertia_pivot: Any, mass: float, com: Sequence[float]) -> np.ndarray:
    """Move a tensor about the pivot to the COM: I_com = I_pivot - m (|r|^2 I3 - r r^T)."""
    r = np.asarray(com, dtype=float).reshape(3)
    point = float(r @ r) * np.eye(3) - np.outer(r, r)
    return np.asarray(inertia_pivot, dtype=float) - mass * point


def check_inertia_tensor(tensor: Any, *, allow_triangle_violation: bool = False) -> Vec3:
    """Check that ``tensor`` can be the inertia of a rigid body; return its principal moments.

    Raises :class:`InertiaError` if it is not a finite 3x3 matrix, not symmetric within
    :data:`SYMMETRY_RTOL`, not positive semi-definite within :data:`PSD_RTOL` or (unless
    ``allow_triangle_violation``) if a principal moment exceeds the sum of the other two by
    more than :data:`TRIANGLE_RTOL` times the trace. The moments are returned ascending.
    """
    try:
        m = np.asarray(tensor, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InertiaError("shape", f"not a numeric 3x3 matrix ({exc})") from None
    if m.shape != (3, 3):
        raise InertiaError("shape", f"expected a 3x3 matrix, got shape {m.shape}")
    if not np.all(np.isfinite(m)):
        raise InertiaError("finite", "entries must be finite (no nan/inf)")
    norm = float(np.max(np.abs(m)))  # largest entry; underflow-safe, unlike a 2-norm
    asym = float(np.max(np.abs(m - m.T)))
    if asym > SYMMETRY_RTOL * norm:
        raise InertiaError(
            "symmetry",
            f"inertia tensor is not symmetric: max |I_ij - I_ji| = {asym:.6g} "
            f"> {SYMMETRY_RTOL:g} * max|I_ij| = {SYMMETRY_RTOL * norm:.6g}",
        )
    # Principal moments of the scaled tensor (entries in [-1, 1]): 0.5 (m + m^T) overflows for
    # finite entries near the float maximum and LAPACK then fails to converge on the Inf
    # (fuzz/RESULTS.md finding P5). Scaling by the largest entry changes no sign or ratio.
    if norm == 0.0:
        lam = np.zeros(3)
    else:
        s = m / norm
        with np.errstate(over="ignore"):  # an overflow is reported just below
            lam = np.linalg.eigvalsh(0.5 * (s + s.T)) * norm
        if not np.all(np.isfinite(lam)):
            raise InertiaError("finite", "principal moments overflow (entries too large)")
    if lam[0] < -PSD_RTOL * norm:
        raise InertiaError(
            "psd",
            f"inertia tensor is not positive semi-definite: principal moments "
            f"{_fmt_vec(lam)} (smallest < -{PSD_RTOL:g} * max|I_ij|)",
        )
    trace = float(np.sum(lam))
    excess = float(lam[2] - lam[0] - lam[1])  # the largest moment is the only one that can fail
    if excess > TRIANGLE_RTOL * trace and not allow_triangle_violation:
        raise InertiaError(
            "triangle",
            f"principal moments {_fmt_vec(lam)} violate the triangle inequality "
            f"(largest exceeds the sum of the other two by {excess:.6g}, relative "
            f"{excess / trace:.3g} > {TRIANGLE_RTOL:g}); not a rigid-body inertia",
        )
    return (float(lam[0]), float(lam[1]), float(lam[2]))


def _waiver_hint(kind: str) -> str:
    if kind != "triangle":
        return ""
    return (
        '; add triangle_inequality_waiver = "<reason>" if this is a deliberate '
        "effective (lumped) value"
    )


def _triangle_ok(tensor: np.ndarray) -> bool:
    # on the tensor scaled by its largest entry, as check_inertia_tensor: the inequality is
    # scale-free, and 0.5 (I + I^T) of entries near the float maximum overflowed and made
    # eigvalsh raise LinAlgError (fuzz finding P6, via a triangle waiver's staleness check)
    norm = float(np.max(np.abs(tensor)))
    if not math.isfinite(norm) or norm == 0.0:
        return norm == 0.0
    s = tensor / norm
    lam = np.linalg.eigvalsh(0.5 * (s + s.T))
    return float(lam[2] - lam[0] - lam[1]) <= TRIANGLE_RTOL * float(np.sum(lam))


def _fmt_vec(v: Any) -> str:
    return "(" + ", ".join(f"{float(x):.6g}" for x in v) + ")"


# --------------------------------------------------------------------------------------
# Low-level readers; every failure names the dotted key
# --------------------------------------------------------------------------------------


def _join(prefix: str, name: str) -> str:
    return f"{prefix}.{name}" if prefix else name


def _typename(x: Any) -> str:
    if isinstance(x, bool):
        return "a boolean"
    if isinstance(x, int | float):
        return "a number"
    if isinstance(x, str):
        return "a string"
    if isinstance(x, list):
        return "an array"
    if isinstance(x, dict):
        return "a table"
    return type(x).__name__


class _Reader:
    """Strict accessors over the parsed TOML of one file."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def fail(self, key: str, reason: str) -> NoReturn:
        raise ParameterFileError(self.path, key, reason)

    def table(
        self,
        obj: Any,
        key: str,
        required: Sequence[str],
        optional: Sequence[str] = (),
    ) -> dict[str, Any]:
        """``obj`` as a table with exactly the ``required`` keys plus any ``optional`` ones."""
        if not isinstance(obj, dict):
            self.fail(key or "<root>", f"expected a table, got {_typename(obj)}")
        allowed = [*required, *optional]
        for name in obj:
            if name not in allowed:
                hint = difflib.get_close_matches(name, allowed, n=1)
                extra = f"; did you mean '{hint[0]}'?" if hint else ""
                self.fail(
                    _join(key, name),
                    f"unknown key (allowed here: {', '.join(allowed)}){extra}",
                )
        for name in required:
            if name not in obj:
                self.fail(_join(key, name), "missing required key")
        return obj

    def names_table(self, obj: Any, key: str) -> dict[str, Any]:
        """A table whose keys are free names (sets, bodies), each a sub-table."""
        if not isinstance(obj, dict):
            self.fail(key, f"expected a table, got {_typename(obj)}")
        return obj

    def text(self, tbl: Mapping[str, Any], name: str, prefix: str) -> str:
        key = _join(prefix, name)
        x = tbl[name]
        if not isinstance(x, str):
            self.fail(key, f"expected a string, got {_typename(x)}")
        if not x.strip():
            self.fail(key, "must be a non-empty string")
        return x.strip()

    def choice(self, tbl: Mapping[str, Any], name: str, prefix: str, allowed: Sequence[Any]) -> Any:
        key = _join(prefix, name)
        x = tbl[name]
        if isinstance(x, bool) or x not in allowed or type(x) is not type(allowed[0]):
            self.fail(key, f"invalid value {x!r}: must be one of {', '.join(map(repr, allowed))}")
        return x

    def number(self, x: Any, key: str) -> float:
        if isinstance(x, bool) or not isinstance(x, int | float):
            self.fail(key, f"expected a number, got {_typename(x)}")
        try:
            v = float(x)
        except OverflowError:  # a TOML integer beyond the float range (tomllib: any size)
            self.fail(key, "number out of range (beyond +-1.8e308)")
        if not math.isfinite(v):
            self.fail(key, f"value must be finite, got {v}")
        return v

    def valued(self, tbl: Mapping[str, Any], name: str, prefix: str) -> tuple[Any, str]:
        """Unpack ``name = { value = ..., source = "..." }``; return (raw value, source)."""
        key = _join(prefix, name)
        obj = tbl[name]
        if not isinstance(obj, dict):
            self.fail(
                key,
                f'expected an inline table {{ value = ..., source = "..." }}, got '
                f"{_typename(obj)} (every value needs a source text)",
            )
        for sub in obj:
            if sub not in ("value", "source"):
                self.fail(_join(key, sub), "unknown key (allowed here: value, source)")
        if "value" not in obj:
            self.fail(_join(key, "value"), "missing required key")
        if "source" not in obj:
            self.fail(
                _join(key, "source"), "missing source text (every value must cite its source)"
            )
        src = obj["source"]
        if not isinstance(src, str) or not src.strip():
            self.fail(_join(key, "source"), "source text must be a non-empty string")
        return obj["value"], src.strip()

    def scalar(
        self,
        tbl: Mapping[str, Any],
        name: str,
        prefix: str,
        sources: dict[str, str],
        *,
        lower: float | None = None,
        strict: bool = False,
    ) -> float:
        """A finite number; with ``lower`` it must be > lower (``strict``) or >= lower."""
        raw, src = self.valued(tbl, name, prefix)
        key = _join(prefix, name)
        v = self.number(raw, key)
        self._bound(v, key, lower, strict)
        sources[name] = src
        return v

    def integer(
        self, tbl: Mapping[str, Any], name: str, prefix: str, sources: dict[str, str]
    ) -> int:
        """A positive integer."""
        raw, src = self.valued(tbl, name, prefix)
        key = _join(prefix, name)
        if isinstance(raw, bool) or not isinstance(raw, int):
            self.fail(key, f"expected an integer, got {_typename(raw)}")
        if raw <= 0:
            self.fail(key, f"must be > 0, got {raw}")
        sources[name] = src
        return raw

    def vector3(
        self,
        tbl: Mapping[str, Any],
        name: str,
        prefix: str,
        sources: dict[str, str],
        *,
        lower: float | None = None,
        strict: bool = False,
    ) -> Vec3:
        raw, src = self.valued(tbl, name, prefix)
        key = _join(prefix, name)
        if not isinstance(raw, list) or len(raw) != 3:
            shape = f"an array of length {len(raw)}" if isinstance(raw, list) else _typename(raw)
            self.fail(key, f"expected a 3-vector (array of 3 numbers), got {shape}")
        out = tuple(self.number(x, f"{key}[{i}]") for i, x in enumerate(raw))
        for i, v in enumerate(out):
            self._bound(v, f"{key}[{i}]", lower, strict)
        sources[name] = src
        return out  # type: ignore[return-value]

    def matrix3(
        self, tbl: Mapping[str, Any], name: str, prefix: str, sources: dict[str, str]
    ) -> Mat3:
        raw, src = self.valued(tbl, name, prefix)
        key = _join(prefix, name)
        if (
            not isinstance(raw, list)
            or len(raw) != 3
            or not all(isinstance(row, list) and len(row) == 3 for row in raw)
        ):
            self.fail(key, "expected a 3x3 matrix (array of 3 arrays of 3 numbers)")
        rows = tuple(
            tuple(self.number(x, f"{key}[{i}][{j}]") for j, x in enumerate(row))
            for i, row in enumerate(raw)
        )
        sources[name] = src
        return rows  # type: ignore[return-value]

    def _bound(self, v: float, key: str, lower: float | None, strict: bool) -> None:
        if lower is None:
            return
        if strict and not v > lower:
            self.fail(key, f"must be > {lower:g}, got {v:g}")
        if not strict and not v >= lower:
            self.fail(key, f"must be >= {lower:g}, got {v:g}")


# --------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------


def _read_mechanism(rd: _Reader, obj: Any) -> tuple[dict[str, tuple[int, str]], dict[str, str]]:
    """Return body -> (rotates_with, pivot) and body -> description; check against the code."""
    tbl = rd.table(obj, "mechanism", ("turret", "bodies"))
    turret = rd.table(
        tbl["turret"], "mechanism.turret", ("description", "rotates_with", "pivot", "source")
    )
    rd.text(turret, "description", "mechanism.turret")
    rd.text(turret, "source", "mechanism.turret")
    rd.choice(turret, "rotates_with", "mechanism.turret", (1,))
    rd.choice(turret, "pivot", "mechanism.turret", ("O",))

    bodies = rd.names_table(tbl["bodies"], "mechanism.bodies")
    expected = {spec.name: spec for spec in mech.PHANTOM_BODIES}
    if set(expected) != set(layout.BODIES):  # pragma: no cover - guards the code, not the file
        raise RuntimeError("derive.mechanism.PHANTOM_BODIES and derive.layout.BODIES disagree")
    for name in bodies:
        if name not in expected:
            rd.fail(
                f"mechanism.bodies.{name}",
                f"unknown body (the model has {', '.join(layout.BODIES)})",
            )
    out: dict[str, tuple[int, str]] = {}
    descriptions: dict[str, str] = {}
    for name in layout.BODIES:
        key = f"mechanism.bodies.{name}"
        if name not in bodies:
            rd.fail(key, "missing body (every body of the model must be described)")
        b = rd.table(bodies[name], key, ("description", "rotates_with", "pivot", "source"))
        descriptions[name] = rd.text(b, "description", key)
        rd.text(b, "source", key)
        rot = rd.choice(b, "rotates_with", key, _ROTATES_WITH)
        pivot = rd.choice(b, "pivot", key, _PIVOTS)
        spec = expected[name]
        if (rot, pivot) != (spec.rotates_with, spec.pivot):
            rd.fail(
                key,
                f"rotates_with = {rot}, pivot = {pivot!r} disagrees with the structure the "
                f"generated code implements (derive.mechanism: rotates_with = "
                f"{spec.rotates_with}, pivot = {spec.pivot!r})",
            )
        out[name] = (rot, pivot)
    return out, descriptions


_DEVICE_KEYS: Final[tuple[str, ...]] = (
    "description",
    "gear_ratio",
    "rotor_inertia_kg_m2",
    "torque_constant_n_m_per_a",
    "motor_terminal_resistance_ohm",
    "torque_continuous_n_m",
    "torque_peak_n_m",
    "motor_thermal_resistance_winding_housing_k_per_w",
    "motor_thermal_resistance_housing_ambient_k_per_w",
    "motor_thermal_time_constant_winding_s",
    "motor_thermal_time_constant_motor_s",
    "motor_max_winding_temperature_c",
    "encoder_counts_per_motor_rev",
    "friction_viscous_n_m_s_per_rad",
    "friction_coulomb_n_m",
    "friction_tanh_gain_s_per_rad",
    "joint_lower_rad",
    "joint_upper_rad",
    "coupling_lower_rad",
    "coupling_upper_rad",
    "hard_stop_stiffness_n_m_per_rad",
    "hard_stop_damping_n_m_s_per_rad",
)


def _read_device(rd: _Reader, obj: Any) -> Device:
    p = "device"
    t = rd.table(obj, p, _DEVICE_KEYS)
    src: dict[str, str] = {}
    description = rd.text(t, "description", p)
    eta = rd.vector3(t, "gear_ratio", p, src, lower=0.0, strict=True)
    counts = rd.integer(t, "encoder_counts_per_motor_rev", p, src)
    tc = rd.vector3(t, "torque_continuous_n_m", p, src, lower=0.0, strict=True)
    tp = rd.vector3(t, "torque_peak_n_m", p, src, lower=0.0, strict=True)
    for k in range(3):
        if tc[k] > tp[k]:
            rd.fail(
                f"{p}.torque_continuous_n_m[{k}]",
                f"continuous torque {tc[k]:g} N m exceeds the peak torque {tp[k]:g} N m",
            )
    lo = rd.vector3(t, "joint_lower_rad", p, src)
    hi = rd.vector3(t, "joint_upper_rad", p, src)
    for k in range(3):
        if not lo[k] < hi[k]:
            rd.fail(
                f"{p}.joint_lower_rad[{k}]",
                f"joint limits inverted: lower {lo[k]:g} >= upper {hi[k]:g} rad",
            )
        if not lo[k] < 0.0 < hi[k]:
            rd.fail(
                f"{p}.joint_lower_rad[{k}]",
                f"joint limits [{lo[k]:g}, {hi[k]:g}] rad exclude the home pose q = 0",
            )
    clo = rd.scalar(t, "coupling_lower_rad", p, src)
    chi = rd.scalar(t, "coupling_upper_rad", p, src)
    if not clo < chi:
        rd.fail(
            f"{p}.coupling_lower_rad",
            f"coupling limits on theta3 - theta2 inverted: lower {clo:g} >= upper {chi:g} rad",
        )
    if not clo < 0.0 < chi:
        rd.fail(
            f"{p}.coupling_lower_rad",
            f"coupling limits [{clo:g}, {chi:g}] rad exclude the home pose q = 0",
        )
    try:
        resolution = tuple(2.0 * math.pi / (counts * e) for e in eta)
    except OverflowError:
        resolution = (0.0, 0.0, 0.0)
    if not all(math.isfinite(r) and r > 0.0 for r in resolution):
        rd.fail(
            f"{p}.encoder_counts_per_motor_rev",
            "joint resolution 2 pi / (counts * gear_ratio) is not a positive finite number",
        )
    jm = rd.scalar(t, "rotor_inertia_kg_m2", p, src, lower=0.0)
    if not all(math.isfinite(jm * e * e) for e in eta):
        rd.fail(f"{p}.rotor_inertia_kg_m2", "reflected rotor inertia J_m eta^2 overflows")
    return Device(
        description=description,
        gear_ratio=eta,
        rotor_inertia=jm,
        torque_constant=rd.scalar(t, "torque_constant_n_m_per_a", p, src, lower=0.0, strict=True),
        motor_resistance=rd.scalar(
            t, "motor_terminal_resistance_ohm", p, src, lower=0.0, strict=True
        ),
        torque_continuous=tc,
        torque_peak=tp,
        thermal_resistance_winding_housing=rd.scalar(
            t, "motor_thermal_resistance_winding_housing_k_per_w", p, src, lower=0.0, strict=True
        ),
        thermal_resistance_housing_ambient=rd.scalar(
            t, "motor_thermal_resistance_housing_ambient_k_per_w", p, src, lower=0.0, strict=True
        ),
        thermal_time_constant_winding=rd.scalar(
            t, "motor_thermal_time_constant_winding_s", p, src, lower=0.0, strict=True
        ),
        thermal_time_constant_motor=rd.scalar(
            t, "motor_thermal_time_constant_motor_s", p, src, lower=0.0, strict=True
        ),
        max_winding_temperature=rd.scalar(t, "motor_max_winding_temperature_c", p, src),
        encoder_counts_per_rev=counts,
        joint_resolution=resolution,  # type: ignore[arg-type]
        friction_viscous=rd.vector3(t, "friction_viscous_n_m_s_per_rad", p, src, lower=0.0),
        friction_coulomb=rd.vector3(t, "friction_coulomb_n_m", p, src, lower=0.0),
        friction_smoothing=rd.scalar(
            t, "friction_tanh_gain_s_per_rad", p, src, lower=0.0, strict=True
        ),
        joint_lower=lo,
        joint_upper=hi,
        coupling_lower=clo,
        coupling_upper=chi,
        hard_stop_stiffness=rd.scalar(t, "hard_stop_stiffness_n_m_per_rad", p, src, lower=0.0),
        hard_stop_damping=rd.scalar(t, "hard_stop_damping_n_m_s_per_rad", p, src, lower=0.0),
        sources=src,
    )


_BODY_REQUIRED: Final[tuple[str, ...]] = ("mass_kg", "com_m", "inertia_kg_m2", "inertia_about")
_BODY_OPTIONAL: Final[tuple[str, ...]] = ("triangle_inequality_waiver",)


def _read_rigid_body(
    rd: _Reader, obj: Any, key: str
) -> tuple[float, Vec3, Mat3, str, Mat3, str | None, dict[str, str]]:
    """Read and check one body table; return (m, r, I_com, about, I_given, waiver, sources)."""
    t = rd.table(obj, key, _BODY_REQUIRED, _BODY_OPTIONAL)
    src: dict[str, str] = {}
    mass = rd.scalar(t, "mass_kg", key, src, lower=0.0, strict=True)
    com = rd.vector3(t, "com_m", key, src)
    given = rd.matrix3(t, "inertia_kg_m2", key, src)
    about = rd.choice(t, "inertia_about", key, _INERTIA_ABOUT)
    waiver = None
    if "triangle_inequality_waiver" in t:
        waiver = rd.text(t, "triangle_inequality_waiver", key)

    ikey = f"{key}.inertia_kg_m2"
    where = "as given (about the pivot)" if about == "pivot" else "about the COM"
    try:
        check_inertia_tensor(given, allow_triangle_violation=waiver is not None)
    except InertiaError as exc:
        hint = _waiver_hint(exc.kind)
        rd.fail(ikey, f"{exc.reason} [{where}]{hint}")
    given_np = np.asarray(given, dtype=float)
    # symmetrise without forming I + I^T: that sum overflows to Inf for finite entries near
    # the float maximum, which check_inertia_tensor (on the scaled tensor) accepts
    given_np = given_np + 0.5 * (given_np.T - given_np)
    with np.errstate(over="ignore", invalid="ignore"):
        i_com = parallel_axis_to_com(given_np, mass, com) if about == "pivot" else given_np
    if not (np.all(np.isfinite(given_np)) and np.all(np.isfinite(i_com))):
        rd.fail(ikey, f"not finite after symmetrising or the parallel-axis move [{where}]")
    if about == "pivot":
        try:
            check_inertia_tensor(i_com, allow_triangle_violation=waiver is not None)
        except InertiaError as exc:
            hint = _waiver_hint(exc.kind)
            rd.fail(
                ikey,
                f"{exc.reason} [after the parallel-axis move to the COM, "
                f"I_com = I_pivot - m(|r|^2 I - r r^T)]{hint}",
            )
    if waiver is not None:
        if _triangle_ok(given_np) and _triangle_ok(i_com):
            rd.fail(
                f"{key}.triangle_inequality_waiver",
                "stale waiver: the tensor satisfies the triangle inequality; remove the waiver",
            )
        _log.info(
            "%s: %s: inertia violates the triangle inequality (waived: %s)", rd.path, key, waiver
        )
    i_com_t = tuple(tuple(float(x) for x in row) for row in i_com)
    given_t = tuple(tuple(float(x) for x in row) for row in given_np)
    return mass, com, i_com_t, about, given_t, waiver, src  # type: ignore[return-value]


_SET_REQUIRED: Final[tuple[str, ...]] = (
    "description",
    "source",
    "gravity_m_s2",
    "l1_m",
    "l2_m",
    "l3_m",
    "payload_mass_kg",
    "bodies",
)
_SET_OPTIONAL: Final[tuple[str, ...]] = ("turret_axial_inertia_kg_m2", "turret")


def _read_set(
    rd: _Reader,
    name: str,
    obj: Any,
    mechanism: Mapping[str, tuple[int, str]],
    descriptions: Mapping[str, str],
) -> ParameterSet:
    p = f"sets.{name}"
    t = rd.table(obj, p, _SET_REQUIRED, _SET_OPTIONAL)
    src: dict[str, str] = {}
    description = rd.text(t, "description", p)
    source = rd.text(t, "source", p)
    gravity = rd.scalar(t, "gravity_m_s2", p, src, lower=0.0, strict=True)
    l1 = rd.scalar(t, "l1_m", p, src, lower=0.0, strict=True)
    l2 = rd.scalar(t, "l2_m", p, src, lower=0.0, strict=True)
    l3 = rd.scalar(t, "l3_m", p, src, lower=0.0, strict=True)
    payload = rd.scalar(t, "payload_mass_kg", p, src, lower=0.0)

    has_axial = "turret_axial_inertia_kg_m2" in t
    has_body = "turret" in t
    if has_axial and has_body:
        rd.fail(
            f"{p}.turret",
            "give either turret_axial_inertia_kg_m2 or a [turret] body table, not both",
        )
    if not (has_axial or has_body):
        rd.fail(
            f"{p}.turret_axial_inertia_kg_m2",
            "missing required key (or a [turret] body table)",
        )
    if has_axial:
        turret_iyy = rd.scalar(t, "turret_axial_inertia_kg_m2", p, src, lower=0.0)
    else:
        tkey = f"{p}.turret"
        mass, com, i_com, _about, _given, _waiver, tsrc = _read_rigid_body(rd, t["turret"], tkey)
        # Moment about the vertical joint-1 axis through O: Iyy(COM) + m (rx^2 + rz^2).
        # (x * x, not x ** 2: float ** raises OverflowError where * gives inf)
        turret_iyy = i_com[1][1] + mass * (com[0] * com[0] + com[2] * com[2])
        if not math.isfinite(turret_iyy):
            rd.fail(tkey, "turret moment about axis 1, Iyy + m (rx^2 + rz^2), overflows")
        src.update({f"turret.{k}": v for k, v in tsrc.items()})

    bodies_obj = rd.names_table(t["bodies"], f"{p}.bodies")
    for bname in bodies_obj:
        if bname not in mechanism:
            rd.fail(
                f"{p}.bodies.{bname}",
                f"body not in the mechanism (mechanism bodies: {', '.join(mechanism)})",
            )
    bodies: dict[str, Body] = {}
    for bname, (rot, pivot) in mechanism.items():
        bkey = f"{p}.bodies.{bname}"
        if bname not in bodies_obj:
            rd.fail(bkey, "missing body: every mechanism body needs parameters in every set")
        mass, com, i_com, about, given, waiver, bsrc = _read_rigid_body(rd, bodies_obj[bname], bkey)
        bodies[bname] = Body(
            name=bname,
            description=descriptions[bname],
            rotates_with=rot,
            pivot=pivot,
            mass=mass,
            com=com,
            inertia_com=i_com,
            inertia_about=about,
            inertia_given=given,
            triangle_waiver=waiver,
            sources=bsrc,
        )
    return ParameterSet(
        name=name,
        description=description,
        source=source,
        gravity=gravity,
        l1=l1,
        l2=l2,
        l3=l3,
        turret_Iyy=turret_iyy,
        payload_mass=payload,
        bodies=bodies,
        sources=src,
    )


# --------------------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------------------


def load_robot(path: str | Path = DEFAULT_ROBOT_FILE) -> RobotModelFile:
    """Parse and fully validate a robot parameter file.

    Raises :class:`ParameterFileError` (file, dotted key, reason) on the first problem;
    nothing is returned unless the whole file is valid.
    """
    path = Path(path)
    rd = _Reader(path)
    try:
        with path.open("rb") as fh:
            doc = tomllib.load(fh)
    except OSError as exc:
        rd.fail("<toml>", f"cannot read file: {exc.strerror or exc}")
    except tomllib.TOMLDecodeError as exc:
        rd.fail("<toml>", f"TOML syntax error: {exc}")
    except UnicodeDecodeError as exc:
        rd.fail("<toml>", f"not UTF-8 text: {exc}")
    except RecursionError:
        rd.fail("<toml>", "TOML nesting too deep")

    top = rd.table(doc, "", ("schema", "robot", "frame", "mechanism", "device", "sets"))
    schema = rd.text(top, "schema", "")
    if schema != SCHEMA:
        rd.fail("schema", f"unsupported schema {schema!r} (this loader reads {SCHEMA!r})")
    robot = rd.text(top, "robot", "")
    frame = rd.text(top, "frame", "")
    mechanism, descriptions = _read_mechanism(rd, top["mechanism"])
    device = _read_device(rd, top["device"])
    sets_obj = rd.names_table(top["sets"], "sets")
    if not sets_obj:
        rd.fail("sets", "no parameter sets defined")
    sets = {
        name: _read_set(rd, name, obj, mechanism, descriptions) for name, obj in sets_obj.items()
    }
    return RobotModelFile(
        path=path,
        schema=schema,
        robot=robot,
        frame=frame,
        mechanism=mechanism,
        device=device,
        sets=sets,
    )


def parameter_vector(
    pset: ParameterSet,
    device: Device,
    *,
    payload_mass: float | None = None,
    rotor_inertia: bool = False,
) -> tuple[float, ...]:
    """The model parameter vector ``p`` in the order of :data:`derive.layout.NAMES`.

    ``payload_mass`` overrides the set's tip payload [kg] (finite, >= 0). With
    ``rotor_inertia`` the reflected rotor inertias J_m eta_k^2 fill ``rotor_k``; otherwise
    they are 0, which reproduces the published closed forms.
    """
    if payload_mass is None:
        payload = pset.payload_mass
    else:
        if isinstance(payload_mass, bool) or not isinstance(payload_mass, int | float):
            raise ValueError(f"payload_mass must be a number, got {payload_mass!r}")
        payload = float(payload_mass)
        if not math.isfinite(payload) or payload < 0.0:
            raise ValueError(f"payload_mass must be finite and >= 0, got {payload_mass!r}")
    rotors = device.reflected_rotor_inertia if rotor_inertia else (0.0, 0.0, 0.0)
    values: dict[str, float] = {
        "gravity": pset.gravity,
        "l1": pset.l1,
        "l2": pset.l2,
        "l3": pset.l3,
        "turret_Iyy": pset.turret_Iyy,
        "payload_mass": payload,
        "rotor_1": rotors[0],
        "rotor_2": rotors[1],
        "rotor_3": rotors[2],
    }
    for name in layout.BODIES:
        b = pset.bodies[name]
        i = b.inertia_com
        fields = {
            "m": b.mass,
            "rx": b.com[0],
            "ry": b.com[1],
            "rz": b.com[2],
            "Ixx": i[0][0],
            "Iyy": i[1][1],
            "Izz": i[2][2],
            "Ixy": i[0][1],
            "Ixz": i[0][2],
            "Iyz": i[1][2],
        }
        values.update({f"{name}.{f}": float(v) for f, v in fields.items()})
    if set(values) != set(layout.NAMES):  # pragma: no cover - guards layout drift
        raise RuntimeError("parameter_vector is out of date with derive.layout.NAMES")
    return tuple(float(values[n]) for n in layout.NAMES)


def load_parameter_vector(
    set_name: str,
    path: str | Path = DEFAULT_ROBOT_FILE,
    **kw: Any,
) -> tuple[float, ...]:
    """Load ``path`` and return :func:`parameter_vector` of set ``set_name``.

    Keyword arguments are passed to :func:`parameter_vector`. An unknown set name raises
    :class:`ParameterFileError` listing the available sets.
    """
    robot = load_robot(path)
    if set_name not in robot.sets:
        raise ParameterFileError(
            robot.path,
            f"sets.{set_name}",
            f"unknown parameter set; available sets: {', '.join(robot.sets)}",
        )
    return parameter_vector(robot.sets[set_name], robot.device, **kw)
