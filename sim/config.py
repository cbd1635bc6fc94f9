"""Scenario files (TOML, ``sim/scenarios/*.toml``) -> validated :class:`sim.scenario.Scenario` runs.

Schema ``ph15-sim/1``. A file describes one *condition* of the paper (or the pHRI
application): settings shared by all its runs at the top level, optional *variants* that
overlay them (e.g. the experiment-like model-error variant), and named *cases* that
override them. Every run is ``base <- variant <- case`` (tables are merged key by key,
everything else, arrays included, is replaced), so a file holds each number once::

    schema = "ph15-sim/1"
    condition = "condition1"            # output folder: out/sim/condition1/
    title = "Condition 1: constant payload"
    paper = "Sec. III-C, Fig. 2"
    duration = 15.0                     # [s]
    payload = [{ t = 0.0, mass_kg = 0.022 }]   # total tip mass from t on
    modes = []                          # [{ t = 2.0, mode = "offline" }, ...]

    [plant]                             # sim.scenario.PlantSpec fields
    parameter_set = "cavusoglu2002"
    [controller]                        # sim.scenario.ControllerSpec fields
    law = "V2"                          # or 2
    reference = "circle"                # input | circle | setpoint (or 0..2)
    ndob_mode = "online"                # off | online | offline | auto (or 0..3)
    [controller.overrides]              # any other ph15_config field, by its C name
    circle_radius = 0.02
    [force]                             # sim.scenario.Force fields
    kind = "none"                       # none | sinusoid | half_sine | hand
    [metrics]                           # evaluation windows used by sim.metrics
    transient_end = 10.0
    steady_window = [10.0, 15.0]

    [variants.exp]                      # optional overlays; the base itself is "ideal"
    description = "..."
    plant = { rotor_inertia = true, friction = true }

    [cases.00]                          # at least one case
    description = "payload OFF, NDOB OFF"
    payload = []
    controller = { ndob_mode = "off" }

Case codes ``XY`` (two binary digits, the paper's Case-XY) are checked against their
content after merging: X = 1 iff a disturbance acts (a payload > 0 or a force), Y = 1 iff
the NDOB compensates at some time (initial mode or a mode event not OFF). A run's id is the
case name for the base and ``<case>-<variant>`` otherwise; its Scenario is named
``<condition>/<run id>``.

Everything is validated before anything is returned: unknown keys, wrong types, non-finite
numbers, impossible values (negative masses, windows outside the run, unsorted events, an
initial pose outside the joint limits, an unknown parameter set, ...) raise
:class:`ConfigError`, whose message names the file, the dotted key and the reason.
"""

from __future__ import annotations

import difflib
import math
import re
import tomllib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path
from typing import Any, Final, NoReturn

from sim.scenario import ControllerSpec, Force, ForceKind, PlantSpec, Scenario

__all__ = [
    "BASE_VARIANT",
    "CONFIG_FIELDS",
    "RESERVED_CONFIG_FIELDS",
    "SCENARIO_DIR",
    "SCHEMA",
    "ConfigError",
    "MetricWindows",
    "Run",
    "StudyFile",
    "load_all",
    "load_file",
    "loads",
    "quick",
    "select",
]

#: Schema identifier the loader accepts.
SCHEMA: Final[str] = "ph15-sim/1"
#: The scenario files shipped with the repository.
SCENARIO_DIR: Final[Path] = Path(__file__).resolve().parent / "scenarios"
#: Name of the implicit variant made of the top-level settings alone.
BASE_VARIANT: Final[str] = "ideal"

# Enumerations of ph15.h, accepted by name (case-insensitive) or by value.
LAWS: Final[dict[str, int]] = {"v1": 1, "v2": 2, "v3": 3}
NDOB_MODES: Final[dict[str, int]] = {"off": 0, "online": 1, "offline": 2, "auto": 3}
REFERENCES: Final[dict[str, int]] = {"input": 0, "circle": 1, "setpoint": 2}
DISCRETIZATIONS: Final[dict[str, int]] = {"zoh": 0, "euler": 1}
OFFLINE_FRAMES: Final[dict[str, int]] = {"joint": 0, "cartesian": 1}
FAULT_REACTIONS: Final[dict[str, int]] = {"ramp": 0, "hold": 1}
INTEGRATORS: Final[tuple[str, ...]] = ("rk4", "dopri5")

#: ph15_config fields (ph15.h, in header order): C name -> (kind, length); length 0 = scalar.
#: sim/tests/test_config.py checks this table against the header.
CONFIG_FIELDS: Final[dict[str, tuple[str, int]]] = {
    "p_model": ("real", 49),
    "law": ("int", 0),
    "K": ("real", 9),
    "D": ("real", 9),
    "gravity_off": ("int", 0),
    "reference": ("int", 0),
    "circle_radius": ("real", 0),
    "circle_period": ("real", 0),
    "setpoint": ("real", 3),
    "setpoint_ramp_time": ("real", 0),
    "ref_smoothing_tau": ("real", 0),
    "ref_pos_limit": ("real", 0),
    "ref_vel_limit": ("real", 0),
    "ref_acc_limit": ("real", 0),
    "ndob_Mhat": ("real", 3),
    "ndob_Y": ("real", 3),
    "ndob_discretization": ("int", 0),
    "ndob_mode": ("int", 0),
    "blend_time": ("real", 0),
    "offline_frame": ("int", 0),
    "handson_on_N": ("real", 0),
    "handson_off_N": ("real", 0),
    "handson_dwell_on": ("real", 0),
    "handson_dwell_off": ("real", 0),
    "handson_baseline_tau": ("real", 0),
    "dls_det_threshold": ("real", 0),
    "dls_lambda_max": ("real", 0),
    "use_host_qd": ("int", 0),
    "qd_filter_cutoff_hz": ("real", 0),
    "v_max": ("real", 3),
    "jump_margin": ("real", 3),
    "dt_nominal": ("real", 0),
    "dt_min": ("real", 0),
    "dt_max": ("real", 0),
    "dt_stall_max": ("real", 0),
    "tau_max": ("real", 3),
    "dtau_max": ("real", 3),
    "q_min": ("real", 3),
    "q_max": ("real", 3),
    "coupling_min": ("real", 0),
    "coupling_max": ("real", 0),
    "q_plausible_margin": ("real", 0),
    "joint_wall_k": ("real", 0),
    "joint_wall_d": ("real", 0),
    "joint_wall_tau_max": ("real", 0),
    "joint_brake_acc": ("real", 0),
    "joint_brake_d": ("real", 0),
    "ws_min": ("real", 3),
    "ws_max": ("real", 3),
    "ws_wall_k": ("real", 0),
    "ws_wall_d": ("real", 0),
    "ws_wall_f_max": ("real", 0),
    "max_invalid_cycles": ("int", 0),
    "max_stale_cycles": ("int", 0),
    "max_dt_cycles": ("int", 0),
    "frozen_tau": ("real", 0),
    "frozen_time": ("real", 0),
    "fault_reaction": ("int", 0),
    "ref_fault_reaction": ("int", 0),
    "hold_damping": ("real", 3),
    "motor_kt": ("real", 0),
    "motor_r": ("real", 0),
    "gear_ratio": ("real", 3),
    "thermal_r_wh": ("real", 0),
    "thermal_r_ha": ("real", 0),
    "thermal_tau_w": ("real", 0),
    "thermal_tau_h": ("real", 0),
    "thermal_ambient_c": ("real", 0),
    "thermal_warn_c": ("real", 0),
    "thermal_max_c": ("real", 0),
    "tau_cont": ("real", 3),
}

#: ph15_config fields set through ControllerSpec's own fields (not through overrides).
RESERVED_CONFIG_FIELDS: Final[dict[str, str]] = {
    "p_model": "controller.parameter_set / model_payload / model_rotor_inertia",
    "law": "controller.law",
    "K": "controller.K",
    "D": "controller.D",
    "reference": "controller.reference",
    "setpoint": "controller.setpoint",
    "setpoint_ramp_time": "controller.setpoint_ramp_time",
    "ref_smoothing_tau": "controller.ref_smoothing_tau",
    "ndob_mode": "controller.ndob_mode (initial) and modes (events)",
}

_NAME_RE: Final = re.compile(r"^[A-Za-z0-9_]+$")
_CASE_CODE_RE: Final = re.compile(r"^[01]{2}$")


# --------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------


class ConfigError(ValueError):
    """A scenario file is invalid: ``<file>: <dotted key>: <reason>``."""

    def __init__(self, path: str | Path, key: str, reason: str) -> None:
        self.path = str(path)
        self.key = key
        self.reason = reason
        super().__init__(f"{self.path}: {key}: {reason}")


class _Ctx:
    """Where we are: the file and the dotted key prefix."""

    def __init__(self, path: str | Path, prefix: str = "") -> None:
        self.path = path
        self.prefix = prefix

    def key(self, name: str) -> str:
        return f"{self.prefix}.{name}" if self.prefix else name

    def sub(self, name: str) -> _Ctx:
        return _Ctx(self.path, self.key(name))

    def fail(self, name: str, reason: str) -> NoReturn:
        raise ConfigError(self.path, self.key(name) if name else self.prefix or "<file>", reason)


def _suggest(name: str, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(name, list(known), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _reject_unknown(ctx: _Ctx, table: Mapping[str, Any], allowed: Iterable[str]) -> None:
    allowed = list(allowed)
    for k in table:
        if k not in allowed:
            ctx.fail(k, f"unknown key{_suggest(k, allowed)}; allowed: {', '.join(allowed)}")


# --------------------------------------------------------------------------------------
# Value parsers: (ctx, key, raw value) -> canonical Python value
# --------------------------------------------------------------------------------------

Parser = Callable[[_Ctx, str, Any], Any]


def _type_name(v: Any) -> str:
    return type(v).__name__


def _number(ctx: _Ctx, key: str, v: Any, *, allow_inf: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        ctx.fail(key, f"expected a number, got {_type_name(v)} {v!r}")
    x = float(v)
    if math.isnan(x) or (math.isinf(x) and not allow_inf):
        ctx.fail(key, f"must be finite, got {v!r}")
    return x


def _real(lo: float | None = None, *, lo_strict: bool = False, hi: float | None = None,
          allow_inf: bool = False) -> Parser:
    def parse(ctx: _Ctx, key: str, v: Any) -> float:
        x = _number(ctx, key, v, allow_inf=allow_inf)
        if lo is not None and (x <= lo if lo_strict else x < lo):
            ctx.fail(key, f"must be {'>' if lo_strict else '>='} {lo:g}, got {x:g}")
        if hi is not None and x > hi:
            ctx.fail(key, f"must be <= {hi:g}, got {x:g}")
        return x

    return parse


def _integer(lo: int | None = None, hi: int | None = None) -> Parser:
    def parse(ctx: _Ctx, key: str, v: Any) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            ctx.fail(key, f"expected an integer, got {_type_name(v)} {v!r}")
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            ctx.fail(key, f"must be in [{lo}, {hi}], got {v}")
        return int(v)

    return parse


def _boolean(ctx: _Ctx, key: str, v: Any) -> bool:
    if not isinstance(v, bool):
        ctx.fail(key, f"expected true or false, got {_type_name(v)} {v!r}")
    return v


def _string(ctx: _Ctx, key: str, v: Any) -> str:
    if not isinstance(v, str):
        ctx.fail(key, f"expected a string, got {_type_name(v)} {v!r}")
    return v


def _choice(names: Sequence[str]) -> Parser:
    def parse(ctx: _Ctx, key: str, v: Any) -> str:
        s = _string(ctx, key, v)
        if s not in names:
            ctx.fail(key, f"unknown value {s!r}{_suggest(s, names)}; expected one of {list(names)}")
        return s

    return parse


def _enum(table: Mapping[str, int], what: str) -> Parser:
    """A ph15.h enumeration, by name (case-insensitive) or by value."""
    values = sorted(set(table.values()))

    def parse(ctx: _Ctx, key: str, v: Any) -> int:
        if isinstance(v, str):
            k = v.lower()
            if k not in table:
                ctx.fail(key, f"unknown {what} {v!r}{_suggest(k, table)}; expected one of "
                         f"{list(table)} or an integer in {values}")
            return table[k]
        if isinstance(v, bool) or not isinstance(v, int):
            ctx.fail(key, f"expected a {what} name or integer, got {_type_name(v)} {v!r}")
        if v not in values:
            ctx.fail(key, f"unknown {what} {v}; expected one of {list(table)} or {values}")
        return int(v)

    return parse


def _vector(n: int, elem: Parser | None = None) -> Parser:
    elem = elem or _real()

    def parse(ctx: _Ctx, key: str, v: Any) -> tuple[float, ...]:
        if not isinstance(v, list):
            ctx.fail(key, f"expected an array of {n} numbers, got {_type_name(v)} {v!r}")
        if len(v) != n:
            ctx.fail(key, f"expected {n} elements, got {len(v)}")
        return tuple(elem(ctx, f"{key}[{i}]", x) for i, x in enumerate(v))

    return parse


def _window(ctx: _Ctx, key: str, v: Any) -> tuple[float, float]:
    a, b = _vector(2, _real(0.0))(ctx, key, v)
    if not b > a:
        ctx.fail(key, f"window end must be after its start, got [{a:g}, {b:g}]")
    return (a, b)


def _parameter_set(ctx: _Ctx, key: str, v: Any) -> str:
    s = _string(ctx, key, v)
    known = _known_parameter_sets()
    if s not in known:
        ctx.fail(key, f"unknown parameter set {s!r}{_suggest(s, known)}; "
                 f"the robot file has {list(known)}")
    return s


@cache
def _known_parameter_sets() -> tuple[str, ...]:
    from derive import params

    return tuple(params.load_robot(params.DEFAULT_ROBOT_FILE).sets)


@cache
def _device_limits() -> tuple[tuple[float, ...], tuple[float, ...], float, float]:
    from derive import params

    d = params.load_robot(params.DEFAULT_ROBOT_FILE).device
    return tuple(d.joint_lower), tuple(d.joint_upper), d.coupling_lower, d.coupling_upper


def _event_list(value_key: str, value_parser: Parser) -> Parser:
    """Arrays of inline tables { t = ..., <value_key> = ... }, t non-decreasing."""

    def parse(ctx: _Ctx, key: str, v: Any) -> tuple[tuple[float, Any], ...]:
        if not isinstance(v, list):
            ctx.fail(key, f"expected an array of tables {{ t = ..., {value_key} = ... }}, "
                     f"got {_type_name(v)}")
        out: list[tuple[float, Any]] = []
        for i, item in enumerate(v):
            k = f"{key}[{i}]"
            if not isinstance(item, dict):
                ctx.fail(k, f"expected a table {{ t = ..., {value_key} = ... }}, "
                         f"got {_type_name(item)} {item!r}")
            sub = ctx.sub(k)
            _reject_unknown(sub, item, ("t", value_key))
            for req in ("t", value_key):
                if req not in item:
                    sub.fail(req, "missing")
            t = _real(0.0)(sub, "t", item["t"])
            if out and t < out[-1][0]:
                sub.fail("t", f"events must be in time order: {t:g} after {out[-1][0]:g}")
            out.append((t, value_parser(sub, value_key, item[value_key])))
        return tuple(out)

    return parse


# --------------------------------------------------------------------------------------
# Section schemas
# --------------------------------------------------------------------------------------

_PLANT: Final[dict[str, Parser]] = {
    "parameter_set": _parameter_set,
    "rotor_inertia": _boolean,
    "friction": _boolean,
    "hard_stops": _boolean,
    "encoder_quantization": _boolean,
    "noise_std": _vector(3, _real(0.0)),
    "seed": _integer(0, 2**63 - 1),
    "q0": _vector(3),
    "integrator": _choice(INTEGRATORS),
    "substeps": _integer(1, 1000),
    "rtol": _real(0.0, lo_strict=True, hi=1.0),
    "atol": _real(0.0, lo_strict=True, hi=1.0),
}

_CONTROLLER: Final[dict[str, Parser]] = {
    "law": _enum(LAWS, "law"),
    "parameter_set": _parameter_set,
    "model_payload": _real(0.0, hi=1.0),
    "model_rotor_inertia": _boolean,
    "K": _real(0.0),
    "D": _real(0.0),
    "ndob_mode": _enum(NDOB_MODES, "NDOB mode"),
    "reference": _enum(REFERENCES, "reference"),
    "setpoint": _vector(3),
    "setpoint_ramp_time": _real(0.0),
    "ref_smoothing_tau": _real(0.0),
    # "overrides" is handled by _parse_overrides
}

_FORCE: Final[dict[str, Parser]] = {
    "kind": lambda ctx, key, v: ForceKind(_choice([k.value for k in ForceKind])(ctx, key, v)),
    "amplitude": _vector(3),
    "period": _vector(3, _real(0.0, lo_strict=True)),
    "t_on": _real(0.0),
    "t_off": _real(0.0, allow_inf=True),
    "hand_from": _vector(3),
    "hand_to": _vector(3),
    "t_move_end": _real(0.0),
    "hand_k": _real(0.0),
    "hand_d": _real(0.0),
}

_METRICS: Final[dict[str, Parser]] = {
    "transient_end": _real(0.0),
    "steady_window": _window,
    "disturbance_window": _window,
    "force_window": _window,
    "release_time": _real(0.0),
}

#: Keys a layer (top level, variant or case) may set, with their parsers / sub-schemas.
_LAYER_SCALARS: Final[dict[str, Parser]] = {
    "description": _string,
    "duration": _real(0.0, lo_strict=True, hi=3600.0),
    "dt": _real(1e-5, hi=0.1),
    "payload": _event_list("mass_kg", _real(0.0, hi=1.0)),
    "modes": _event_list("mode", _enum(NDOB_MODES, "NDOB mode")),
}
_LAYER_TABLES: Final[dict[str, dict[str, Parser]]] = {
    "plant": _PLANT,
    "controller": _CONTROLLER,
    "force": _FORCE,
    "metrics": _METRICS,
}
_TOP_ONLY: Final[tuple[str, ...]] = ("schema", "condition", "title", "paper", "variants", "cases")


def _parse_overrides(ctx: _Ctx, table: Any) -> dict[str, Any]:
    if not isinstance(table, dict):
        ctx.fail("", f"expected a table of ph15_config fields, got {_type_name(table)}")
    out: dict[str, Any] = {}
    for name, v in table.items():
        if name in RESERVED_CONFIG_FIELDS:
            ctx.fail(name, f"set through {RESERVED_CONFIG_FIELDS[name]}, not as an override")
        if name not in CONFIG_FIELDS:
            ctx.fail(name, f"not a ph15_config field{_suggest(name, CONFIG_FIELDS)}")
        kind, n = CONFIG_FIELDS[name]
        if name == "ndob_discretization":
            out[name] = _enum(DISCRETIZATIONS, "discretization")(ctx, name, v)
        elif name == "offline_frame":
            out[name] = _enum(OFFLINE_FRAMES, "OFFLINE frame")(ctx, name, v)
        elif name in ("fault_reaction", "ref_fault_reaction"):
            out[name] = _enum(FAULT_REACTIONS, "fault reaction")(ctx, name, v)
        elif kind == "int":
            out[name] = _integer(-(2**31), 2**31 - 1)(ctx, name, v)
        elif n == 0:
            out[name] = _real()(ctx, name, v)
        else:
            out[name] = _vector(n)(ctx, name, v)
    return out


def _parse_table(ctx: _Ctx, raw: Any, schema: Mapping[str, Parser],
                 extra: Iterable[str] = ()) -> dict[str, Any]:
    if not isinstance(raw, dict):
        ctx.fail("", f"expected a table, got {_type_name(raw)} {raw!r}")
    _reject_unknown(ctx, raw, [*schema, *extra])
    return {k: schema[k](ctx, k, v) for k, v in raw.items() if k in schema}


def _parse_layer(ctx: _Ctx, raw: Mapping[str, Any], *, top: bool) -> dict[str, Any]:
    """One layer (top level, a variant or a case) -> canonical nested dict."""
    allowed = [*_LAYER_SCALARS, *_LAYER_TABLES, *(_TOP_ONLY if top else ())]
    _reject_unknown(ctx, raw, allowed)
    out: dict[str, Any] = {}
    for k, v in raw.items():
        if k in _LAYER_SCALARS:
            out[k] = _LAYER_SCALARS[k](ctx, k, v)
        elif k in _LAYER_TABLES:
            sub = ctx.sub(k)
            extra = ("overrides",) if k == "controller" else ()
            table = _parse_table(sub, v, _LAYER_TABLES[k], extra)
            if k == "controller" and "overrides" in v:
                table["overrides"] = _parse_overrides(sub.sub("overrides"), v["overrides"])
            out[k] = table
    return out


def _merge(a: Mapping[str, Any], b: Mapping[str, Any]) -> dict[str, Any]:
    """b over a: dicts merge recursively, everything else is replaced."""
    out = dict(a)
    for k, v in b.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


# --------------------------------------------------------------------------------------
# Result types
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MetricWindows:
    """Evaluation windows of a run [s] (sim.metrics); stated in the file's [metrics]."""

    transient_end: float  # tracking statistics "after the start transient" from here on
    steady_window: tuple[float, float]  # steady-state error
    disturbance_window: tuple[float, float] | None = None  # max deviation during a disturbance
    force_window: tuple[float, float] | None = None  # force-estimate error and lag
    release_time: float | None = None  # pHRI: the hand lets go


@dataclass(frozen=True)
class Run:
    """One simulation: a case of one variant of a condition."""

    condition: str
    case: str
    variant: str  # BASE_VARIANT or a [variants.<name>] name
    run_id: str  # case, or "<case>-<variant>"
    scenario: Scenario
    windows: MetricWindows
    case_description: str = ""
    variant_description: str = ""


@dataclass(frozen=True)
class StudyFile:
    """A parsed scenario file."""

    path: Path
    condition: str
    title: str
    paper: str
    description: str
    variants: tuple[str, ...]  # BASE_VARIANT first
    cases: tuple[str, ...]
    runs: tuple[Run, ...] = field(repr=False)

    def run(self, run_id: str) -> Run:
        for r in self.runs:
            if r.run_id == run_id:
                return r
        have = [r.run_id for r in self.runs]
        raise KeyError(f"{self.condition}: no run {run_id!r} (have {have})")


# --------------------------------------------------------------------------------------
# Building the dataclasses and the cross-field checks
# --------------------------------------------------------------------------------------


def _build(ctx: _Ctx, merged: Mapping[str, Any], name: str) -> tuple[Scenario, MetricWindows]:
    duration = merged.get("duration")
    if duration is None:
        ctx.fail("duration", "missing (set it at the top level, in the variant or the case)")
    plant_kw = dict(merged.get("plant", {}))
    plant = PlantSpec(**plant_kw)
    ctrl_kw = dict(merged.get("controller", {}))
    overrides = ctrl_kw.pop("overrides", {})
    ctrl_kw["overrides"] = tuple(sorted(overrides.items()))
    controller = ControllerSpec(**ctrl_kw)
    if "force" in merged and "kind" not in merged["force"]:
        # a [force] table without kind used to load as "no force", amplitude and all
        ctx.fail("force.kind", "missing: a [force] table needs its kind "
                 f"({', '.join(k.value for k in ForceKind)})")
    force = Force(**merged.get("force", {}))
    scenario = Scenario(
        name=name,
        duration=duration,
        plant=plant,
        controller=controller,
        payload=merged.get("payload", ()),
        force=force,
        modes=merged.get("modes", ()),
        dt=merged.get("dt", Scenario.__dataclass_fields__["dt"].default),
        description=merged.get("description", ""),
    )
    m = merged.get("metrics", {})
    windows = MetricWindows(
        transient_end=m.get("transient_end", min(5.0, duration / 2.0)),
        steady_window=m.get("steady_window", (max(0.0, duration - 1.0), duration)),
        disturbance_window=m.get("disturbance_window"),
        force_window=m.get("force_window"),
        release_time=m.get("release_time"),
    )
    _check(ctx, scenario, windows)
    return scenario, windows


#: ph15_config_default's dt_min, dt_max [s]: a copy, so that loading scenario files needs no
#: runtime library (an installed wheel loads them without one); sim/tests/test_claims.py
#: compares it with the runtime's own defaults through the binding
RUNTIME_DT_BOUNDS: Final[tuple[float, float]] = (0.5e-3, 1.5e-3)


def _runtime_dt_bounds(s: Scenario) -> tuple[float, float]:
    """(dt_min, dt_max) [s] the runtime accepts: the scenario's overrides, else the
    runtime's defaults (RUNTIME_DT_BOUNDS)."""
    ov = dict(s.controller.overrides)
    return (float(ov.get("dt_min", RUNTIME_DT_BOUNDS[0])),
            float(ov.get("dt_max", RUNTIME_DT_BOUNDS[1])))


def _check(ctx: _Ctx, s: Scenario, w: MetricWindows) -> None:
    T = s.duration
    if s.dt >= T:
        ctx.fail("dt", f"controller period {s.dt:g} s is not shorter than the run ({T:g} s)")
    dt_min, dt_max = _runtime_dt_bounds(s)
    if not dt_min <= s.dt <= dt_max:
        # every sample would be rejected as a dt fault: a run of faulted ticks, not a result
        ctx.fail("dt", f"{s.dt:g} s is outside the runtime's accepted sample interval "
                 f"[{dt_min:g}, {dt_max:g}] s (override controller.overrides dt_min/dt_max)")
    for i, (t, _) in enumerate(s.payload):
        if t > T:
            ctx.fail(f"payload[{i}].t", f"{t:g} s is after the end of the run ({T:g} s)")
    for i, (t, _) in enumerate(s.modes):
        if t > T:
            ctx.fail(f"modes[{i}].t", f"{t:g} s is after the end of the run ({T:g} s)")
    lo, hi, clo, chi = _device_limits()
    q0 = s.plant.q0
    for i in range(3):
        if not lo[i] <= q0[i] <= hi[i]:
            ctx.fail(f"plant.q0[{i}]", f"{q0[i]:g} rad is outside the joint limits "
                     f"[{lo[i]:g}, {hi[i]:g}] (params file [device])")
    if not clo <= q0[2] - q0[1] <= chi:
        ctx.fail("plant.q0", f"q3 - q2 = {q0[2] - q0[1]:g} rad is outside the coupling limits "
                 f"[{clo:g}, {chi:g}]")
    f = s.force
    if f.kind is not ForceKind.NONE:
        if not f.t_off > f.t_on:
            ctx.fail("force.t_off", f"must be after force.t_on ({f.t_on:g} s), got {f.t_off:g}")
        if f.t_on > T:
            ctx.fail("force.t_on", f"{f.t_on:g} s is after the end of the run ({T:g} s)")
    if f.kind is ForceKind.HALF_SINE and math.isinf(f.t_off):
        ctx.fail("force.t_off", "a half_sine force needs a finite t_off")
    if f.kind is ForceKind.HAND:
        if not f.hand_k > 0.0:
            ctx.fail("force.hand_k", "a hand force needs a stiffness > 0")
        if not f.t_on <= f.t_move_end:
            ctx.fail("force.t_move_end", f"must be >= force.t_on ({f.t_on:g} s), "
                     f"got {f.t_move_end:g}")
    c = s.controller
    if c.reference == REFERENCES["input"]:
        ctx.fail("controller.reference", "'input' needs a host reference, which scenario files "
                 "cannot give; use 'circle' or 'setpoint'")
    if c.law == LAWS["v3"] and c.reference != REFERENCES["setpoint"]:
        ctx.fail("controller.reference", "law V3 is set-point regulation: use 'setpoint'")
    if not w.transient_end < T:
        ctx.fail("metrics.transient_end", f"{w.transient_end:g} s is not before the end "
                 f"of the run ({T:g} s)")
    for key in ("steady_window", "disturbance_window", "force_window"):
        win = getattr(w, key)
        if win is not None and win[1] > T + 1e-9:
            ctx.fail(f"metrics.{key}", f"window [{win[0]:g}, {win[1]:g}] ends after the run "
                     f"({T:g} s)")
    if w.release_time is not None and w.release_time > T:
        ctx.fail("metrics.release_time", f"{w.release_time:g} s is after the end of the run")


def _check_case_code(ctx: _Ctx, case: str, s: Scenario) -> None:
    """Case-XY: X = disturbance on, Y = NDOB on (paper Sec. III-C)."""
    if not _CASE_CODE_RE.match(case):
        return
    disturbed = any(m > 0.0 for _, m in s.payload) or s.force.kind is not ForceKind.NONE
    ndob = s.controller.ndob_mode != NDOB_MODES["off"] or any(
        m != NDOB_MODES["off"] for _, m in s.modes
    )
    if disturbed != (case[0] == "1"):
        ctx.fail("", f"case code {case!r} says disturbance {'ON' if case[0] == '1' else 'OFF'}"
                 f" but the merged case has {'a' if disturbed else 'no'} payload or force")
    if ndob != (case[1] == "1"):
        ctx.fail("", f"case code {case!r} says NDOB {'ON' if case[1] == '1' else 'OFF'} but "
                 f"the merged case has ndob_mode {s.controller.ndob_mode} and mode events "
                 f"{list(s.modes)}")


# --------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------


def loads(text: str, path: str | Path = "<string>") -> StudyFile:
    """Parse a scenario file's text (``path`` is used in messages and kept)."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(path, "<toml>", f"TOML syntax error: {exc}") from None
    return _load_doc(doc, Path(path))


def load_file(path: str | Path) -> StudyFile:
    """Parse and validate one scenario file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(path, "<file>", f"cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(path, "<file>", f"not UTF-8: {exc}") from None
    return loads(text, path)


def load_all(directory: str | Path = SCENARIO_DIR) -> list[StudyFile]:
    """Every ``*.toml`` of a folder, sorted by file name; condition names must be unique."""
    files = sorted(Path(directory).glob("*.toml"))
    if not files:
        raise ConfigError(directory, "<dir>", "no *.toml scenario files")
    out = [load_file(p) for p in files]
    seen: dict[str, Path] = {}
    for sf in out:
        if sf.condition in seen:
            raise ConfigError(sf.path, "condition", f"{sf.condition!r} is also the condition of "
                              f"{seen[sf.condition].name}")
        seen[sf.condition] = sf.path
    return out


def _load_doc(doc: Mapping[str, Any], path: Path) -> StudyFile:
    ctx = _Ctx(path)
    for req in ("schema", "condition", "cases"):
        if req not in doc:
            ctx.fail(req, "missing")
    schema = _string(ctx, "schema", doc["schema"])
    if schema != SCHEMA:
        ctx.fail("schema", f"unsupported schema {schema!r}; this loader reads {SCHEMA!r}")
    condition = _string(ctx, "condition", doc["condition"])
    if not _NAME_RE.match(condition):
        ctx.fail("condition", f"{condition!r} must be letters, digits and _ (a folder name)")
    title = _string(ctx, "title", doc.get("title", condition))
    paper = _string(ctx, "paper", doc.get("paper", ""))
    base = _parse_layer(ctx, doc, top=True)

    raw_variants = doc.get("variants", {})
    if not isinstance(raw_variants, dict):
        ctx.fail("variants", f"expected a table of variants, got {_type_name(raw_variants)}")
    variants: dict[str, dict[str, Any]] = {BASE_VARIANT: {}}
    for vname, raw in raw_variants.items():
        vctx = ctx.sub(f"variants.{vname}")
        if not _NAME_RE.match(vname) or vname == BASE_VARIANT:
            vctx.fail("", f"variant name must be letters, digits and _ and not {BASE_VARIANT!r}")
        if not isinstance(raw, dict):
            vctx.fail("", f"expected a table, got {_type_name(raw)}")
        variants[vname] = _parse_layer(vctx, raw, top=False)

    raw_cases = doc["cases"]
    if not isinstance(raw_cases, dict) or not raw_cases:
        ctx.fail("cases", "expected at least one [cases.<name>] table")
    cases: dict[str, dict[str, Any]] = {}
    for cname, raw in raw_cases.items():
        cctx = ctx.sub(f"cases.{cname}")
        if not _NAME_RE.match(cname):
            cctx.fail("", "case name must be letters, digits and _")
        if not isinstance(raw, dict):
            cctx.fail("", f"expected a table, got {_type_name(raw)}")
        cases[cname] = _parse_layer(cctx, raw, top=False)

    base_layer = {k: v for k, v in base.items() if k not in _TOP_ONLY}
    base_desc = base_layer.pop("description", "")
    runs: list[Run] = []
    for vname, vlayer in variants.items():
        vlayer = dict(vlayer)
        vdesc = vlayer.pop("description", "")
        for cname, clayer in cases.items():
            clayer = dict(clayer)
            cdesc = clayer.pop("description", "")
            merged = _merge(_merge(base_layer, vlayer), clayer)
            run_id = cname if vname == BASE_VARIANT else f"{cname}-{vname}"
            where = f"cases.{cname}" + ("" if vname == BASE_VARIANT else f" (variant {vname})")
            rctx = _Ctx(path, where)
            merged["description"] = " | ".join(d for d in (title, base_desc, vdesc, cdesc) if d)
            scenario, windows = _build(rctx, merged, f"{condition}/{run_id}")
            _check_case_code(rctx, cname, scenario)
            runs.append(Run(condition, cname, vname, run_id, scenario, windows, cdesc, vdesc))
    return StudyFile(path, condition, title, paper, base_desc, tuple(variants), tuple(cases),
                     tuple(runs))


# --------------------------------------------------------------------------------------
# Selection helpers for the CLI
# --------------------------------------------------------------------------------------


def _matches_condition(condition: str, sel: str) -> bool:
    """'1' -> condition1; '2' -> condition2a, condition2b; '2b' -> condition2b; 'phri'."""
    sel = sel.lower()
    return condition == sel or condition == f"condition{sel}" or (
        sel.isdigit() and re.fullmatch(rf"condition{sel}[a-z]?", condition) is not None
    )


def select(files: Sequence[StudyFile], *, condition: str | None = None,
           case: str | None = None, variant: str | None = None) -> list[Run]:
    """The runs matching the CLI filters (None = all). Raises KeyError if nothing matches."""
    out: list[Run] = []
    for sf in files:
        if condition is not None and not _matches_condition(sf.condition, condition):
            continue
        for r in sf.runs:
            if case is not None and r.case != case and r.run_id != case:
                continue
            if variant is not None and r.variant != variant:
                continue
            out.append(r)
    if not out:
        avail = ", ".join(f"{sf.condition}: {[r.run_id for r in sf.runs]}" for sf in files)
        raise KeyError(f"no run matches condition={condition!r} case={case!r} "
                       f"variant={variant!r}; available: {avail}")
    return out


def quick(run: Run, duration: float = 0.5) -> Run:
    """The same run cut to ``duration`` seconds (smoke tests, ``--quick``)."""
    d = min(duration, run.scenario.duration)
    return replace(run, scenario=replace(run.scenario, duration=d))
