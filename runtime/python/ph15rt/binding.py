"""ctypes binding of the C runtime (runtime/include/ph15/ph15.h, libph15.so / libph15f.so).

Every public struct of ph15.h is mirrored field by field (:data:`STRUCT_SPECS`, in header
order, with the header's own type names and array lengths) and built twice: with
``ph15_real = double`` for ``libph15.so`` and ``float`` for ``libph15f.so``. Loading a library
checks, before anything is called, that

* ``ph15_abi_version()`` equals :data:`ABI_VERSION` (the ABI this file was written for),
* ``ph15_sizeof_real()`` equals the mirror's real size (a float library is never driven
  through double mirrors or the reverse), and
* every ``ph15_sizeof_*()`` equals ``ctypes.sizeof`` of its mirror,

and raises :class:`AbiMismatchError` (an ``ImportError``) naming the first mismatching item
otherwise. ``runtime/python/tests/test_binding.py`` also parses ph15.h and checks that the
field lists and enum values here agree with it, so the mirror cannot drift silently.

Libraries are looked up in ``$PH15RT_LIB_DIR`` if set, else in ``build/runtime/`` of the
source tree (built by ``make build``). Nothing is built implicitly: a missing library, or
one older than the runtime/generated sources it is built from, raises
:class:`LibraryNotFoundError` telling you to run ``make build``.

The friendly interface is :class:`Controller` (owns one ``ph15_controller``); the raw
functions (``ph15_step_pure`` and friends) are methods of :class:`Library`.
"""

from __future__ import annotations

import ctypes
import enum
import os
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "ABI_VERSION",
    "CAUSE_COUNT",
    "NP",
    "NPI",
    "RECORD_LEN",
    "STRUCT_SPECS",
    "AbiMismatchError",
    "Cause",
    "ConfigError",
    "Controller",
    "FaultReaction",
    "Flag",
    "Law",
    "Library",
    "LibraryNotFoundError",
    "NdobDiscretization",
    "NdobMode",
    "Ph15Error",
    "Reference",
    "Status",
    "StepOutput",
    "Types",
    "assign",
    "library_path",
    "load",
    "open_library",
    "to_array",
]

# --------------------------------------------------------------------------------------
# Constants and enums mirrored from ph15.h / ph15_gen_params.h
# --------------------------------------------------------------------------------------

#: PH15_ABI_VERSION this binding was written for.
ABI_VERSION = 7
#: PH15_NP, PH15_NPI (ph15_gen_params.h), PH15_RECORD_LEN (ph15.h).
NP = 49
NPI = 22
RECORD_LEN = 50
#: PH15_CAUSE_COUNT (number of causes, not a cause).
CAUSE_COUNT = 14


class Status(enum.IntEnum):
    """ph15_status (C prefix ``PH15_``)."""

    OK = 0
    REJECTED = 1
    FAULTED = 2
    ERR_NULL = -1
    ERR_CONFIG = -2
    ERR_STATE = -3
    ERR_ARG = -4


class Law(enum.IntEnum):
    """ph15_law (``PH15_LAW_``)."""

    V1 = 1
    V2 = 2
    V3 = 3


class NdobMode(enum.IntEnum):
    """ph15_ndob_mode (``PH15_NDOB_``)."""

    OFF = 0
    ONLINE = 1
    OFFLINE = 2
    AUTO = 3


class NdobDiscretization(enum.IntEnum):
    """ph15_ndob_discretization (``PH15_NDOB_``)."""

    ZOH = 0
    EULER = 1


class OfflineFrame(enum.IntEnum):
    """ph15_offline_frame (``PH15_OFFLINE_``)."""

    JOINT = 0
    CARTESIAN = 1


class Reference(enum.IntEnum):
    """ph15_reference (``PH15_REF_``)."""

    INPUT = 0
    CIRCLE = 1
    SETPOINT = 2


class FaultReaction(enum.IntEnum):
    """ph15_fault_reaction (``PH15_REACT_``)."""

    RAMP = 0
    HOLD = 1


class Cause(enum.IntEnum):
    """ph15_cause (``PH15_CAUSE_``), without PH15_CAUSE_COUNT."""

    NONE = 0
    Q_NONFINITE = 1
    Q_RANGE = 2
    QD_NONFINITE = 3
    QD_RANGE = 4
    REF_NONFINITE = 5
    REF_RANGE = 6
    DT = 7
    STALE = 8
    REORDERED = 9
    ENCODER_JUMP = 10
    ENCODER_FROZEN = 11
    NUMERIC = 12
    DEVICE = 13


class Flag(enum.IntFlag):
    """Output flags PH15_FLAG_* (bit mask)."""

    SATURATED = 0x0001
    RATE_LIMITED = 0x0002
    DLS = 0x0004
    FHAT_INVALID = 0x0008
    JOINT_WALL = 0x0010
    WORKSPACE = 0x0020
    HANDS_ON = 0x0040
    BLENDING = 0x0080
    SAMPLE_GAP = 0x0100
    QD_FILTERED = 0x0200
    SPEED_LIMIT = 0x0400
    THERMAL = 0x0800
    RAMP_FORCED = 0x1000


#: C enum type -> (Python mirror, prefix of its C constants); used by the header test.
C_ENUMS: dict[str, tuple[type[enum.IntEnum], str]] = {
    "ph15_status": (Status, "PH15_"),
    "ph15_law": (Law, "PH15_LAW_"),
    "ph15_ndob_mode": (NdobMode, "PH15_NDOB_"),
    "ph15_ndob_discretization": (NdobDiscretization, "PH15_NDOB_"),
    "ph15_offline_frame": (OfflineFrame, "PH15_OFFLINE_"),
    "ph15_reference": (Reference, "PH15_REF_"),
    "ph15_fault_reaction": (FaultReaction, "PH15_REACT_"),
    "ph15_cause": (Cause, "PH15_CAUSE_"),
}

# --------------------------------------------------------------------------------------
# Struct mirrors
# --------------------------------------------------------------------------------------

#: Array lengths by the header's token.
ARRAY_LENGTHS: dict[str, int] = {"PH15_NP": NP, "PH15_NPI": NPI, "PH15_RECORD_LEN": RECORD_LEN}

R, I32, U32, CSTR = "ph15_real", "int32_t", "uint32_t", "const char*"

#: Every public struct of ph15.h: (field, C type, array length token or None), header order.
STRUCT_SPECS: dict[str, tuple[tuple[str, str, str | None], ...]] = {
    "ph15_config": (
        ("p_model", R, "PH15_NP"),
        ("law", I32, None),
        ("K", R, "9"),
        ("D", R, "9"),
        ("gravity_off", I32, None),
        ("reference", I32, None),
        ("circle_radius", R, None),
        ("circle_period", R, None),
        ("setpoint", R, "3"),
        ("setpoint_ramp_time", R, None),
        ("ref_smoothing_tau", R, None),
        ("ref_pos_limit", R, None),
        ("ref_vel_limit", R, None),
        ("ref_acc_limit", R, None),
        ("ndob_Mhat", R, "3"),
        ("ndob_Y", R, "3"),
        ("ndob_discretization", I32, None),
        ("ndob_mode", I32, None),
        ("blend_time", R, None),
        ("offline_frame", I32, None),
        ("handson_on_N", R, None),
        ("handson_off_N", R, None),
        ("handson_dwell_on", R, None),
        ("handson_dwell_off", R, None),
        ("handson_baseline_tau", R, None),
        ("dls_det_threshold", R, None),
        ("dls_lambda_max", R, None),
        ("use_host_qd", I32, None),
        ("qd_filter_cutoff_hz", R, None),
        ("v_max", R, "3"),
        ("jump_margin", R, "3"),
        ("dt_nominal", R, None),
        ("dt_min", R, None),
        ("dt_max", R, None),
        ("dt_stall_max", R, None),
        ("tau_max", R, "3"),
        ("dtau_max", R, "3"),
        ("q_min", R, "3"),
        ("q_max", R, "3"),
        ("coupling_min", R, None),
        ("coupling_max", R, None),
        ("q_plausible_margin", R, None),
        ("joint_wall_k", R, None),
        ("joint_wall_d", R, None),
        ("joint_wall_tau_max", R, None),
        ("joint_brake_acc", R, None),
        ("joint_brake_d", R, None),
        ("ws_min", R, "3"),
        ("ws_max", R, "3"),
        ("ws_wall_k", R, None),
        ("ws_wall_d", R, None),
        ("ws_wall_f_max", R, None),
        ("max_invalid_cycles", I32, None),
        ("max_stale_cycles", I32, None),
        ("max_dt_cycles", I32, None),
        ("frozen_tau", R, None),
        ("frozen_time", R, None),
        ("fault_reaction", I32, None),
        ("ref_fault_reaction", I32, None),
        ("hold_damping", R, "3"),
        ("motor_kt", R, None),
        ("motor_r", R, None),
        ("gear_ratio", R, "3"),
        ("thermal_r_wh", R, None),
        ("thermal_r_ha", R, None),
        ("thermal_tau_w", R, None),
        ("thermal_tau_h", R, None),
        ("thermal_ambient_c", R, None),
        ("thermal_warn_c", R, None),
        ("thermal_max_c", R, None),
        ("tau_cont", R, "3"),
    ),
    "ph15_config_error": (
        ("field", CSTR, None),
        ("reason", CSTR, None),
    ),
    "ph15_input": (
        ("sample_id", U32, None),
        ("qd_valid", I32, None),
        ("device_ok", I32, None),
        ("reserved", I32, None),
        ("dt", R, None),
        ("q", R, "3"),
        ("qd", R, "3"),
        ("x_d", R, "3"),
        ("xd_d", R, "3"),
        ("xdd_d", R, "3"),
    ),
    "ph15_output": (
        ("tau", R, "3"),
        ("tau_imp", R, "3"),
        ("tau_ndob", R, "3"),
        ("tau_comp", R, "3"),
        ("f_hat", R, "3"),
        ("x", R, "3"),
        ("xd", R, "3"),
        ("x_d", R, "3"),
        ("xd_d", R, "3"),
        ("xdd_d", R, "3"),
        ("qd", R, "3"),
        ("det_J", R, None),
        ("time", R, None),
        ("T_winding", R, "3"),
        ("tau_limit", R, "3"),
        ("flags", U32, None),
        ("ndob_mode", I32, None),
        ("reject_cause", I32, None),
        ("fault", I32, None),
        ("cycles", U32, None),
        ("rejected", U32, None),
        ("dt_rejected", U32, None),
        ("skipped_ids", U32, None),
    ),
    "ph15_record": (
        ("sample_id", U32, None),
        ("status", I32, None),
        ("cause", I32, None),
        ("flags", U32, None),
        ("dt", R, None),
        ("q", R, "3"),
        ("tau", R, "3"),
        ("tau_ndob", R, "3"),
    ),
    "ph15_model_terms": (
        ("x", R, "3"),
        ("J", R, "9"),
        ("Jdot", R, "9"),
        ("M", R, "9"),
        ("S", R, "9"),
        ("g", R, "3"),
    ),
    "ph15_params": (
        ("cfg", "ph15_config", None),
        ("pi_model", R, "PH15_NPI"),
        ("ndob_L", R, "3"),
        ("qd_filter_tau", R, None),
        ("dt_rate_cap", R, None),
        ("handson_settle", R, None),
        ("thermal_p_coef", R, "3"),
        ("thermal_cw_inv", R, None),
        ("thermal_ch_inv", R, None),
        ("magic", U32, None),
    ),
    "ph15_state": (
        ("magic", U32, None),
        ("last_id", U32, None),
        ("mode_request", I32, None),
        ("mode_active", I32, None),
        ("fault", I32, None),
        ("invalid_run", I32, None),
        ("stale_run", I32, None),
        ("dt_run", I32, None),
        ("hands_on", I32, None),
        ("record_head", I32, None),
        ("record_count", I32, None),
        ("record_frozen", I32, None),
        ("ramp_forced", I32, None),
        ("offline_capture", I32, None),
        ("cycles", U32, None),
        ("rejected", U32, None),
        ("dt_rejected", U32, None),
        ("skipped_ids", U32, None),
        ("time", R, None),
        ("dt_pending", R, None),
        ("q_prev", R, "3"),
        ("qd_filt", R, "3"),
        ("z", R, "3"),
        ("u_prev", R, "3"),
        ("tau_prev", R, "3"),
        ("comp_prev", R, "3"),
        ("comp_from", R, "3"),
        ("blend_t", R, None),
        ("offline_c", R, "3"),
        ("offline_f", R, "3"),
        ("offline_f_valid", I32, None),
        ("baseline", R, "3"),
        ("baseline_tau", R, "3"),
        ("dwell", R, None),
        ("ndob_age", R, None),
        ("frozen_t", R, None),
        ("x_start", R, "3"),
        ("x_filt", R, "3"),
        ("xd_filt", R, "3"),
        ("g_hold", R, "3"),
        ("dt_cached", R, None),
        ("ndob_a", R, "3"),
        ("time_comp", R, None),
        ("tau_ndob_last", R, "3"),
        ("thermal_magic", U32, None),
        ("T_ambient_ref", R, None),
        ("T_w", R, "3"),
        ("T_h", R, "3"),
        ("tau_lim", R, "3"),
        ("record", "ph15_record", "PH15_RECORD_LEN"),
        ("model", "ph15_model_terms", None),
        ("Jinv", R, "9"),
    ),
    "ph15_controller": (
        ("params", "ph15_params", None),
        ("state", "ph15_state", None),
    ),
}

#: C struct name -> attribute of :class:`Types` (and its ph15_sizeof_* function, if any).
STRUCT_ATTRS: dict[str, tuple[str, str | None]] = {
    "ph15_config": ("Config", "ph15_sizeof_config"),
    "ph15_config_error": ("ConfigErrorC", None),
    "ph15_input": ("Input", "ph15_sizeof_input"),
    "ph15_output": ("Output", "ph15_sizeof_output"),
    "ph15_record": ("Record", None),  # no sizeof function: checked inside ph15_state
    "ph15_model_terms": ("ModelTerms", None),  # likewise
    "ph15_params": ("Params", "ph15_sizeof_params"),
    "ph15_state": ("State", "ph15_sizeof_state"),
    "ph15_controller": ("ControllerC", "ph15_sizeof_controller"),
}


class Types:
    """The ctypes mirrors for one real type (attributes named in :data:`STRUCT_ATTRS`).

    A plain mutable namespace on purpose: tests replace a mirror to prove the loader
    refuses a wrong size.
    """

    Config: type[ctypes.Structure]
    ConfigErrorC: type[ctypes.Structure]
    Input: type[ctypes.Structure]
    Output: type[ctypes.Structure]
    Record: type[ctypes.Structure]
    ModelTerms: type[ctypes.Structure]
    Params: type[ctypes.Structure]
    State: type[ctypes.Structure]
    ControllerC: type[ctypes.Structure]

    def __init__(self, real: type[ctypes._SimpleCData], precision: str) -> None:
        self.real = real
        self.precision = precision
        self.dtype = np.dtype(np.float64 if real is ctypes.c_double else np.float32)
        scalars: dict[str, Any] = {
            R: real,
            I32: ctypes.c_int32,
            U32: ctypes.c_uint32,
            CSTR: ctypes.c_char_p,
        }
        for cname, fields in STRUCT_SPECS.items():
            cfields = []
            for name, ctype, count in fields:
                base = scalars.get(ctype)
                if base is None:  # nested struct, already built (header order)
                    base = getattr(self, STRUCT_ATTRS[ctype][0])
                n = None if count is None else ARRAY_LENGTHS.get(count) or int(count)
                cfields.append((name, base if n is None else base * n))
            attr = STRUCT_ATTRS[cname][0]
            cls = type(f"{attr}_{precision}", (ctypes.Structure,), {"_fields_": cfields})
            cls.__doc__ = f"Mirror of {cname} ({precision} build)."
            setattr(self, attr, cls)

    def struct(self, cname: str) -> type[ctypes.Structure]:
        return getattr(self, STRUCT_ATTRS[cname][0])


DOUBLE_TYPES = Types(ctypes.c_double, "double")
FLOAT_TYPES = Types(ctypes.c_float, "float")
_TYPES = {"double": DOUBLE_TYPES, "float": FLOAT_TYPES}
_LIB_NAMES = {"double": "libph15.so", "float": "libph15f.so"}

# --------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------


class AbiMismatchError(ImportError):
    """The library's ABI, real type or a struct size differs from this binding's mirror."""


class LibraryNotFoundError(ImportError):
    """The shared library is missing or older than its sources: run ``make build``."""


class Ph15Error(RuntimeError):
    """A runtime call returned a negative ph15_status."""

    def __init__(self, status: int, what: str) -> None:
        self.status = status
        try:
            name = Status(status).name
        except ValueError:
            name = str(status)
        super().__init__(f"{what}: PH15_{name}")


class ConfigError(ValueError):
    """ph15_init / ph15_config_validate refused the configuration (PH15_ERR_CONFIG)."""

    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"invalid ph15_config.{field}: {reason}")


# --------------------------------------------------------------------------------------
# Locating and opening the library
# --------------------------------------------------------------------------------------

#: The source tree root (runtime/python/ph15rt/binding.py -> repo).
REPO = Path(__file__).resolve().parents[3]
BUILD_DIR = REPO / "build" / "runtime"
BUILD_HINT = (
    "run `make build` in the repository root (or: cmake -S runtime -B build/runtime "
    "-DCMAKE_BUILD_TYPE=Release && cmake --build build/runtime -j2), or point "
    "PH15RT_LIB_DIR at a directory holding libph15.so / libph15f.so"
)


def _sources() -> list[Path]:
    """The files a runtime library is built from (only present in the source tree)."""
    out: list[Path] = []
    for d, pattern in (
        (REPO / "runtime" / "src", "*.[ch]"),
        (REPO / "runtime" / "include" / "ph15", "*.h"),
        (REPO / "generated", "ph15_gen*.[ch]"),
    ):
        if d.is_dir():
            out += sorted(d.glob(pattern))
    return out


def library_path(precision: str = "double") -> Path:
    """Path of libph15.so (double) or libph15f.so (float); checks it exists and is fresh."""
    if precision not in _LIB_NAMES:
        raise ValueError(f"precision must be 'double' or 'float', not {precision!r}")
    env = os.environ.get("PH15RT_LIB_DIR")
    path = Path(env) / _LIB_NAMES[precision] if env else BUILD_DIR / _LIB_NAMES[precision]
    if not path.is_file():
        raise LibraryNotFoundError(f"{path} not found: {BUILD_HINT}")
    if not env:
        mtime = path.stat().st_mtime
        stale = [s for s in _sources() if s.stat().st_mtime > mtime]
        if stale:
            raise LibraryNotFoundError(
                f"{path} is older than {stale[0].relative_to(REPO)} (and {len(stale) - 1} "
                f"more sources): {BUILD_HINT}"
            )
    return path


def _declare(cdll: ctypes.CDLL, t: Types) -> None:
    P = ctypes.POINTER
    real_p = P(t.real)
    c_int, i32, u32, size_t = ctypes.c_int, ctypes.c_int32, ctypes.c_uint32, ctypes.c_size_t
    sig: dict[str, tuple[Any, list[Any]]] = {
        "ph15_abi_version": (u32, []),
        "ph15_version_string": (ctypes.c_char_p, []),
        "ph15_sizeof_real": (size_t, []),
        "ph15_config_default": (None, [P(t.Config)]),
        "ph15_init": (c_int, [P(t.ControllerC), P(t.Config), P(t.ConfigErrorC)]),
        "ph15_config_validate": (c_int, [P(t.Config), P(t.ConfigErrorC)]),
        "ph15_reset": (c_int, [P(t.ControllerC), real_p, u32]),
        "ph15_step": (c_int, [P(t.ControllerC), P(t.Input), P(t.Output)]),
        "ph15_set_mode": (c_int, [P(t.ControllerC), i32]),
        "ph15_step_pure": (
            c_int,
            [P(t.Params), P(t.State), P(t.Input), P(t.State), P(t.Output)],
        ),
        "ph15_reset_pure": (c_int, [P(t.Params), real_p, u32, P(t.State)]),
        "ph15_set_mode_pure": (c_int, [P(t.Params), P(t.State), i32]),
        "ph15_thermal_set": (c_int, [P(t.ControllerC), real_p, real_p]),
        "ph15_thermal_set_pure": (c_int, [P(t.Params), P(t.State), real_p, real_p]),
        "ph15_record_copy": (i32, [P(t.State), P(t.Record), i32]),
        "ph15_fault_reaction_of": (i32, [P(t.Config), i32]),
        "ph15_cause_name": (ctypes.c_char_p, [i32]),
        "ph15_status_name": (ctypes.c_char_p, [i32]),
    }
    for _, fn in STRUCT_ATTRS.values():
        if fn is not None:
            sig[fn] = (size_t, [])
    for name, (restype, argtypes) in sig.items():
        f = getattr(cdll, name)
        f.restype = restype
        f.argtypes = argtypes


def check_abi(cdll: ctypes.CDLL, t: Types) -> None:
    """Raise :class:`AbiMismatchError` unless the library matches the mirrors ``t``."""
    where = getattr(cdll, "_name", "library")
    abi = int(cdll.ph15_abi_version())
    if abi != ABI_VERSION:
        raise AbiMismatchError(
            f"{where}: ph15_abi_version() = {abi}, this binding was written for ABI "
            f"{ABI_VERSION} (update runtime/python/ph15rt/binding.py together with ph15.h)"
        )
    real = int(cdll.ph15_sizeof_real())
    if real != ctypes.sizeof(t.real):
        raise AbiMismatchError(
            f"{where}: sizeof(ph15_real) = {real} in the library but {ctypes.sizeof(t.real)} "
            f"in the {t.precision} mirror (double library: libph15.so, float: libph15f.so)"
        )
    for cname, (attr, fn) in STRUCT_ATTRS.items():
        if fn is None:
            continue
        lib_size = int(getattr(cdll, fn)())
        mirror = ctypes.sizeof(getattr(t, attr))
        if lib_size != mirror:
            raise AbiMismatchError(
                f"{where}: sizeof({cname}) = {lib_size} in the library but {mirror} in the "
                f"{t.precision} mirror: runtime/python/ph15rt/binding.py STRUCT_SPECS"
                f"[{cname!r}] no longer matches ph15.h"
            )


class Library:
    """One opened and checked runtime library with its mirrors (``.types``)."""

    def __init__(self, path: Path, precision: str) -> None:
        self.path = Path(path)
        self.precision = precision
        self.types = _TYPES[precision]
        self.cdll = ctypes.CDLL(str(self.path))
        _declare(self.cdll, self.types)
        check_abi(self.cdll, self.types)
        self.real = self.types.real
        self.dtype = self.types.dtype
        self.version = self.cdll.ph15_version_string().decode()
        if not self.version.endswith(f"({precision})"):
            raise AbiMismatchError(f"{self.path}: version {self.version!r} is not {precision}")

    def __repr__(self) -> str:
        return f"Library({str(self.path)!r}, {self.precision!r}, version={self.version!r})"

    # --- configuration ---------------------------------------------------------------

    def config_default(self) -> Any:
        """ph15_config_default(): a fresh ``Config`` (Table I simulation column)."""
        cfg = self.types.Config()
        self.cdll.ph15_config_default(ctypes.byref(cfg))
        return cfg

    def validate(self, cfg: Any) -> None:
        """ph15_config_validate(); raise :class:`ConfigError` naming the field."""
        err = self.types.ConfigErrorC()
        st = self.cdll.ph15_config_validate(ctypes.byref(cfg), ctypes.byref(err))
        _raise_config(st, err, "ph15_config_validate")

    # --- raw (pure) API --------------------------------------------------------------

    def reset_pure(self, params: Any, q: ArrayLike, sample_id: int, s_out: Any) -> Status:
        qa = (self.real * 3)(*np.asarray(q, dtype=float).ravel()[:3])
        return Status(self.cdll.ph15_reset_pure(ctypes.byref(params), qa, sample_id, s_out))

    def step_pure(self, params: Any, s_in: Any, inp: Any, s_out: Any, out: Any) -> Status:
        """ph15_step_pure(params, s_in, in, s_out, out); s_in may be s_out."""
        return Status(
            self.cdll.ph15_step_pure(
                ctypes.byref(params),
                ctypes.byref(s_in),
                ctypes.byref(inp),
                ctypes.byref(s_out),
                ctypes.byref(out),
            )
        )

    def set_mode_pure(self, params: Any, s: Any, mode: int) -> Status:
        return Status(self.cdll.ph15_set_mode_pure(ctypes.byref(params), ctypes.byref(s), mode))

    def record_copy(self, state: Any) -> np.ndarray:
        """The fault record of a state, oldest first, as a numpy structured array."""
        buf = (self.types.Record * RECORD_LEN)()
        n = int(self.cdll.ph15_record_copy(ctypes.byref(state), buf, RECORD_LEN))
        return np.frombuffer(buf, dtype=np.dtype(self.types.Record))[:n].copy()

    def cause_name(self, cause: int) -> str:
        return self.cdll.ph15_cause_name(cause).decode()

    def status_name(self, status: int) -> str:
        return self.cdll.ph15_status_name(status).decode()

    def make_input(self, **fields: Any) -> Any:
        """An ``Input`` with device_ok = 1 and the given fields (arrays as sequences)."""
        inp = self.types.Input()
        inp.device_ok = 1
        for name, value in fields.items():
            cur = getattr(inp, name)
            if isinstance(cur, ctypes.Array):
                assign(cur, value)
            else:
                setattr(inp, name, value)
        return inp


def _raise_config(status: int, err: Any, what: str) -> None:
    if status == Status.ERR_CONFIG:
        field = (err.field or b"").decode()
        reason = (err.reason or b"").decode()
        raise ConfigError(field, reason)
    if status != Status.OK:
        raise Ph15Error(status, what)


def open_library(precision: str = "double", path: Path | str | None = None) -> Library:
    """Open and check a library (uncached; :func:`load` caches)."""
    return Library(Path(path) if path is not None else library_path(precision), precision)


@cache
def load(precision: str = "double") -> Library:
    """The checked library of this precision ('double': libph15.so, 'float': libph15f.so)."""
    return open_library(precision)


# --------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------


def assign(arr: ctypes.Array, values: ArrayLike) -> None:
    """Write values (any array-like, flattened row-major) into a ctypes array field."""
    flat = np.asarray(values, dtype=float).ravel()
    if flat.size != len(arr):
        raise ValueError(f"expected {len(arr)} values, got {flat.size}")
    arr[:] = flat.tolist()


def to_array(arr: ctypes.Array, shape: Sequence[int] | None = None) -> np.ndarray:
    """Copy a ctypes array field into numpy (optionally reshaped, e.g. (3, 3))."""
    a = np.ctypeslib.as_array(arr).copy()
    return a.reshape(shape) if shape is not None else a


# --------------------------------------------------------------------------------------
# Friendly controller
# --------------------------------------------------------------------------------------


class StepOutput:
    """A copy of one cycle's ph15_output: ``out.tau``, ``out.flags``, ``out["det_J"]``, ...

    Fields are those of ph15_output by their C names; arrays come back as numpy arrays
    (views into this copy), scalars as numpy scalars. ``.fields`` lists the names.
    """

    __slots__ = ("_v",)

    def __init__(self, v: np.void) -> None:
        self._v = v

    def __getattr__(self, name: str) -> Any:
        try:
            return self._v[name]
        except (KeyError, ValueError, IndexError):
            raise AttributeError(name) from None

    def __getitem__(self, name: str) -> Any:
        return self._v[name]

    @property
    def fields(self) -> tuple[str, ...]:
        return tuple(self._v.dtype.names or ())

    @property
    def raw(self) -> np.void:
        """The underlying numpy structured scalar."""
        return self._v

    def as_dict(self) -> dict[str, Any]:
        return {n: self._v[n] for n in self.fields}

    def __repr__(self) -> str:
        return f"StepOutput(tau={self._v['tau']}, flags=0x{int(self._v['flags']):04x})"


@dataclass(frozen=True)
class _Views:
    q: np.ndarray
    qd: np.ndarray
    x_d: np.ndarray
    xd_d: np.ndarray
    xdd_d: np.ndarray


class Controller:
    """Owns one ``ph15_controller`` of a library (double by default).

    Typical use::

        cfg = Controller.config_default()
        cfg.law = Law.V1
        c = Controller(cfg)            # ph15_init; ConfigError(field, reason) if refused
        c.reset(q0)                    # sample id 0
        status, out = c.step(q, 1e-3, qd=qd, x_d=x_d, xd_d=v, xdd_d=a)
        out.tau                        # numpy array (a copy of this cycle's ph15_output)

    :meth:`step` returns ``(Status, out)`` where ``out`` is a :class:`StepOutput`, a copy of
    the ph15_output with every field by its C name, arrays as numpy arrays (``out.tau``,
    ``out.f_hat``, ``out.flags``, ...). Negative statuses raise :class:`Ph15Error` (the call
    did nothing). Cost: about 11 us per step on the reference machine.
    """

    def __init__(self, cfg: Any = None, *, precision: str = "double",
                 library: Library | None = None) -> None:
        self.lib = library if library is not None else load(precision)
        t = self.lib.types
        self._t = t
        self._c = t.ControllerC()
        self._in = t.Input()
        self._in.device_ok = 1
        self._out = t.Output()
        self._ref_c = ctypes.byref(self._c)
        self._ref_in = ctypes.byref(self._in)
        self._ref_out = ctypes.byref(self._out)
        self._step = self.lib.cdll.ph15_step
        self._views = _Views(
            *(np.ctypeslib.as_array(getattr(self._in, n)) for n in ("q", "qd", "x_d", "xd_d",
                                                                     "xdd_d"))
        )
        self._out_np = np.frombuffer(self._out, dtype=np.dtype(t.Output))
        self._q_reset = (t.real * 3)()
        self._last_id: int | None = None
        if cfg is not None:
            self.init(cfg)

    # --- configuration ---------------------------------------------------------------

    @classmethod
    def config_default(cls, precision: str = "double") -> Any:
        """ph15_config_default() for the library of this precision."""
        return load(precision).config_default()

    def init(self, cfg: Any) -> None:
        """ph15_init(); raises :class:`ConfigError` (field, reason) on PH15_ERR_CONFIG."""
        if not isinstance(cfg, self._t.Config):
            raise TypeError(f"cfg must be a {self._t.Config.__name__} of this library")
        err = self._t.ConfigErrorC()
        st = self.lib.cdll.ph15_init(self._ref_c, ctypes.byref(cfg), ctypes.byref(err))
        self._last_id = None
        _raise_config(st, err, "ph15_init")

    def reset(self, q: ArrayLike, sample_id: int = 0) -> None:
        """ph15_reset(q, sample_id): required before stepping and after a fault."""
        self._q_reset[:] = np.asarray(q, dtype=float).ravel().tolist()
        st = self.lib.cdll.ph15_reset(self._ref_c, self._q_reset, sample_id & 0xFFFFFFFF)
        if st != Status.OK:
            raise Ph15Error(st, "ph15_reset")
        self._last_id = sample_id & 0xFFFFFFFF

    def set_mode(self, mode: int) -> None:
        """ph15_set_mode(): request an NDOB mode (blended over cfg.blend_time)."""
        st = self.lib.cdll.ph15_set_mode(self._ref_c, int(mode))
        if st != Status.OK:
            raise Ph15Error(st, "ph15_set_mode")

    def thermal_set(self, T_winding_c: ArrayLike, T_housing_c: ArrayLike) -> None:
        """ph15_thermal_set(): seed the motor thermal model [degC] (Ph15Error ERR_ARG for a
        non-finite or out-of-range value)."""
        real = self.lib.types.real
        w = (real * 3)(*[float(v) for v in np.asarray(T_winding_c, dtype=float).ravel()])
        h = (real * 3)(*[float(v) for v in np.asarray(T_housing_c, dtype=float).ravel()])
        st = self.lib.cdll.ph15_thermal_set(self._ref_c, w, h)
        if st != Status.OK:
            raise Ph15Error(st, "ph15_thermal_set")

    # --- the cycle -------------------------------------------------------------------

    def step(self, q: ArrayLike, dt: float, sample_id: int | None = None,
             qd: ArrayLike | None = None, x_d: ArrayLike | None = None,
             xd_d: ArrayLike | None = None, xdd_d: ArrayLike | None = None,
             device_ok: bool = True) -> tuple[Status, StepOutput]:
        """One ph15_step. sample_id defaults to the previous one + 1; qd given -> qd_valid = 1
        (else the built-in velocity filter); x_d, xd_d, xdd_d default to zero."""
        v = self._views
        inp = self._in
        if sample_id is None:
            if self._last_id is None:
                raise Ph15Error(Status.ERR_STATE, "step before reset")
            sample_id = self._last_id + 1
        sample_id &= 0xFFFFFFFF
        self._last_id = sample_id
        inp.sample_id = sample_id
        inp.dt = dt
        inp.device_ok = 1 if device_ok else 0
        v.q[:] = q
        if qd is None:
            inp.qd_valid = 0
        else:
            inp.qd_valid = 1
            v.qd[:] = qd
        v.x_d[:] = 0.0 if x_d is None else x_d
        v.xd_d[:] = 0.0 if xd_d is None else xd_d
        v.xdd_d[:] = 0.0 if xdd_d is None else xdd_d
        st = self._step(self._ref_c, self._ref_in, self._ref_out)
        if st < 0:
            raise Ph15Error(st, "ph15_step")
        return Status(st), StepOutput(self._out_np.copy()[0])

    def step_input(self, inp: Any, out: Any = None) -> tuple[Status, Any]:
        """Raw ph15_step with a caller-filled ``Input``; returns (status, ``Output``)."""
        if out is None:
            out = self._t.Output()
        st = self._step(self._ref_c, ctypes.byref(inp), ctypes.byref(out))
        self._last_id = int(inp.sample_id)
        return Status(st), out

    # --- inspection ------------------------------------------------------------------

    def record(self) -> np.ndarray:
        """The fault record (last PH15_RECORD_LEN cycles, oldest first), structured array."""
        return self.lib.record_copy(self._c.state)

    @property
    def raw(self) -> Any:
        """The owned ``ph15_controller`` (live)."""
        return self._c

    @property
    def state(self) -> Any:
        """The live ``ph15_state`` (mutating it changes the controller)."""
        return self._c.state

    @property
    def params(self) -> Any:
        """The live ``ph15_params`` (validated config in ``params.cfg``)."""
        return self._c.params

    def copy_state(self) -> Any:
        return self._t.State.from_buffer_copy(self._c.state)

    @property
    def last_sample_id(self) -> int | None:
        return self._last_id
