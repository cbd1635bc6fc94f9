"""Closed-loop software-in-the-loop simulation engines: the C loop and the Python loop.

Both run the same sequence (sim/c/ph15sim.h): the simulated PHANToM (``libph15sim.so``:
generated model with the plant's own parameters, friction, hard stops, sensor noise and
encoder quantisation, RK4 or DOPRI5 between the 1 kHz ticks with the torque held) closed
through the ph15 runtime configured from the scenario's ControllerSpec.

* ``engine="c"``: the whole loop in C (``ph15sim_run``; the runtime linked statically).
* ``engine="python"``: the controller stepped from Python through the runtime's binding
  (``ph15rt.Controller``, ``libph15.so``) and the plant advanced through ctypes one tick at
  a time (``ph15sim_plant_advance``). Same arithmetic in the same order, so the logs are
  bit-identical to the C loop's (sim/tests/test_engine.py checks it).

API: :func:`run` (Scenario -> :class:`sim.log.Log`), :func:`controller_config` (the
ph15_config a ControllerSpec stands for), :func:`plant_config`, :func:`set_config_field`,
:func:`throughput` (figures for ``make bench``), :class:`Plant` (the plant alone, for tests).

The library is ``build/sim/libph15sim.so`` (``cmake -S sim -B build/sim
-DCMAKE_BUILD_TYPE=Release && cmake --build build/sim``); it is never built implicitly.
"""

from __future__ import annotations

import ctypes
import difflib
import math
import os
import re
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from derive import params as dparams
from derive.layout import NAMES as P_NAMES
from sim.log import CARTESIAN_ARRAYS, JOINT_ARRAYS, Log, Stats
from sim.scenario import ControllerSpec, Force, ForceKind, PlantSpec, Scenario

__all__ = [
    "ABI_VERSION",
    "ENGINES",
    "INTEGRATORS",
    "LIB_PATH",
    "LibraryNotFoundError",
    "Plant",
    "SimLibrary",
    "SimulationError",
    "condition1_case11",
    "controller_config",
    "event_ticks",
    "host_qd",
    "load",
    "n_ticks",
    "parameter_vector",
    "plant_config",
    "robot",
    "run",
    "runtime_binding",
    "set_config_field",
    "throughput",
]

REPO = Path(__file__).resolve().parents[1]
LIB_PATH = REPO / "build" / "sim" / "libph15sim.so"
BUILD_HINT = (
    "run `make build` in the repository root (or: cmake -S sim -B build/sim "
    "-DCMAKE_BUILD_TYPE=Release && cmake --build build/sim)"
)
#: PH15SIM_ABI_VERSION this binding was written for.
ABI_VERSION = 1
ENGINES = ("c", "python")
INTEGRATORS = {"rk4": 0, "dopri5": 1}
FORCE_KINDS = {ForceKind.NONE: 0, ForceKind.SINUSOID: 1, ForceKind.HALF_SINE: 2,
               ForceKind.HAND: 3}
NP = len(P_NAMES)
NPI = 22
ERRORS = {
    -1: "NULL argument",
    -2: "invalid plant configuration or argument",
    -3: "plant state became non-finite",
    -4: "DOPRI5 step size underflow or too many steps",
    -5: "controller call failed",
    -6: "plant not initialised",
}


class LibraryNotFoundError(ImportError):
    """libph15sim.so is missing or older than its sources: run ``make build``."""


class SimulationError(RuntimeError):
    """A run stopped early (the plant or the controller failed); ``ticks_done`` rows ran."""

    def __init__(self, message: str, code: int, ticks_done: int) -> None:
        self.code = code
        self.ticks_done = ticks_done
        super().__init__(message)


# --------------------------------------------------------------------------------------
# The runtime's binding (ph15rt lives in runtime/python)
# --------------------------------------------------------------------------------------


def runtime_binding() -> Any:
    """The runtime's ctypes binding module ``ph15rt.binding`` (runtime/python)."""
    try:
        from ph15rt import binding
    except ModuleNotFoundError:
        sys.path.insert(0, str(REPO / "runtime" / "python"))
        from ph15rt import binding
    return binding


# --------------------------------------------------------------------------------------
# ctypes mirrors of ph15sim.h
# --------------------------------------------------------------------------------------

_d3 = ctypes.c_double * 3
_i32, _u32, _u64, _dbl, _vp = (ctypes.c_int32, ctypes.c_uint32, ctypes.c_uint64,
                               ctypes.c_double, ctypes.c_void_p)


class ForceC(ctypes.Structure):
    _fields_ = (
        ("kind", _i32), ("reserved", _i32),
        ("amplitude", _d3), ("period", _d3),
        ("t_on", _dbl), ("t_off", _dbl),
        ("hand_from", _d3), ("hand_to", _d3),
        ("t_move_end", _dbl), ("hand_k", _dbl), ("hand_d", _dbl),
    )


class PlantConfigC(ctypes.Structure):
    _fields_ = (
        ("p", _dbl * NP), ("q0", _d3),
        ("friction", _i32), ("hard_stops", _i32), ("quantize", _i32), ("integrator", _i32),
        ("substeps", _i32), ("max_steps", _i32),
        ("seed", _u64),
        ("friction_viscous", _d3), ("friction_coulomb", _d3), ("friction_tanh_gain", _dbl),
        ("joint_lower", _d3), ("joint_upper", _d3),
        ("coupling_lower", _dbl), ("coupling_upper", _dbl),
        ("stop_k", _dbl), ("stop_d", _dbl),
        ("noise_std", _d3), ("resolution", _d3),
        ("rtol", _dbl), ("atol", _dbl),
        ("force", ForceC),
    )


class PlantC(ctypes.Structure):
    _fields_ = (
        ("cfg", PlantConfigC),
        ("p", _dbl * NP), ("pi", _dbl * NPI),
        ("q", _d3), ("qd", _d3),
        ("h_next", _dbl), ("err_old", _dbl),
        ("rng", _u64 * 4), ("spare", _dbl),
        ("have_spare", _i32), ("magic", _u32),
        ("n_evals", _u64), ("n_steps", _u64), ("n_rejected", _u64),
    )


class EventsC(ctypes.Structure):
    _fields_ = (
        ("n_payload", _i32), ("n_modes", _i32),
        ("payload_tick", _vp), ("payload_mass", _vp),
        ("mode_tick", _vp), ("mode", _vp),
    )


_LOG_FIELDS = ("t", "q_true", "qd_true", "x_true", "xd_true", "q_meas", "x_d", "xd_d", "tau",
               "tau_imp", "tau_ndob", "tau_comp", "f_hat", "f_ext", "payload", "status",
               "flags", "ndob_mode", "fault")


class LogC(ctypes.Structure):
    _fields_ = tuple((name, _vp) for name in _LOG_FIELDS)


class RunInfoC(ctypes.Structure):
    _fields_ = (
        ("ticks_done", _i32), ("controller_status", _i32),
        ("n_evals", _u64), ("n_steps", _u64), ("n_rejected", _u64),
        ("error_field", ctypes.c_char_p), ("error_reason", ctypes.c_char_p),
    )


def _sources() -> list[Path]:
    out: list[Path] = []
    for d, pattern in (
        (REPO / "sim" / "c", "*.[ch]"),
        (REPO / "sim", "CMakeLists.txt"),
        (REPO / "runtime" / "src", "*.[ch]"),
        (REPO / "runtime" / "include" / "ph15", "*.h"),
        (REPO / "generated", "ph15_gen*.[ch]"),
    ):
        if d.is_dir():
            out += sorted(d.glob(pattern))
    return out


class SimLibrary:
    """libph15sim.so opened, declared and checked against these mirrors."""

    def __init__(self, path: Path) -> None:
        self.path = path
        lib = ctypes.CDLL(str(path))
        P = ctypes.POINTER
        sz = ctypes.c_size_t
        sig: dict[str, tuple[Any, list[Any]]] = {
            "ph15sim_abi_version": (_u32, []),
            "ph15sim_sizeof_plant": (sz, []),
            "ph15sim_sizeof_plant_config": (sz, []),
            "ph15sim_sizeof_log": (sz, []),
            "ph15sim_sizeof_events": (sz, []),
            "ph15sim_sizeof_run_info": (sz, []),
            "ph15sim_sizeof_ph15_config": (sz, []),
            "ph15sim_plant_init": (ctypes.c_int, [P(PlantC), P(PlantConfigC)]),
            "ph15sim_plant_set_payload": (ctypes.c_int, [P(PlantC), _dbl]),
            "ph15sim_plant_set_state": (ctypes.c_int, [P(PlantC), _vp, _vp]),
            "ph15sim_plant_get_state": (ctypes.c_int, [P(PlantC), _vp, _vp]),
            "ph15sim_plant_measure": (ctypes.c_int, [P(PlantC), _vp]),
            "ph15sim_plant_tip": (ctypes.c_int, [P(PlantC), _vp, _vp]),
            "ph15sim_plant_force": (ctypes.c_int, [P(PlantC), _dbl, _vp]),
            "ph15sim_plant_kinetic": (ctypes.c_int, [P(PlantC), P(_dbl)]),
            "ph15sim_plant_deriv": (ctypes.c_int, [P(PlantC), _dbl, _vp, _vp, _vp]),
            "ph15sim_plant_advance": (ctypes.c_int, [P(PlantC), _dbl, _dbl, _vp]),
            "ph15sim_plant_counts": (ctypes.c_int, [P(PlantC), P(_u64)]),
            "ph15sim_run": (
                ctypes.c_int,
                [P(PlantConfigC), _vp, P(EventsC), _i32, _dbl, _i32, P(LogC), P(RunInfoC)],
            ),
        }
        for name, (res, args) in sig.items():
            f = getattr(lib, name)
            f.restype = res
            f.argtypes = args
        self.cdll = lib
        abi = int(lib.ph15sim_abi_version())
        if abi != ABI_VERSION:
            raise ImportError(f"{path}: ABI {abi}, sim/engine.py was written for {ABI_VERSION}")
        for fn, mirror in (
            ("ph15sim_sizeof_plant", PlantC),
            ("ph15sim_sizeof_plant_config", PlantConfigC),
            ("ph15sim_sizeof_log", LogC),
            ("ph15sim_sizeof_events", EventsC),
            ("ph15sim_sizeof_run_info", RunInfoC),
            ("ph15sim_sizeof_ph15_config", runtime_binding().DOUBLE_TYPES.Config),
        ):
            got = int(getattr(lib, fn)())
            if got != ctypes.sizeof(mirror):
                raise ImportError(
                    f"{path}: {fn}() = {got} but the mirror {mirror.__name__} has "
                    f"{ctypes.sizeof(mirror)} bytes (sim/engine.py out of date with ph15sim.h "
                    f"or ph15.h)"
                )


@cache
def load() -> SimLibrary:
    """The checked libph15sim.so (``$PH15SIM_LIB`` overrides the path; no staleness check
    then). Raises :class:`LibraryNotFoundError` if it is missing or older than a source."""
    env = os.environ.get("PH15SIM_LIB")
    path = Path(env) if env else LIB_PATH
    if not path.is_file():
        raise LibraryNotFoundError(f"{path} not found: {BUILD_HINT}")
    if not env:
        mtime = path.stat().st_mtime
        stale = [s for s in _sources() if s.stat().st_mtime > mtime]
        if stale:
            raise LibraryNotFoundError(
                f"{path} is older than {stale[0].relative_to(REPO)}: {BUILD_HINT}"
            )
    return SimLibrary(path)


# --------------------------------------------------------------------------------------
# Scenario -> C structures
# --------------------------------------------------------------------------------------


@cache
def robot() -> dparams.RobotModelFile:
    """The validated robot parameter file (params/phantom_premium_1_5a.toml)."""
    return dparams.load_robot(dparams.DEFAULT_ROBOT_FILE)


def parameter_vector(set_name: str, payload: float | None = None,
                     rotor: bool = False) -> tuple[float, ...]:
    """p of a parameter set with a tip payload [kg] (None: the set's) and rotor inertia."""
    rb = robot()
    if set_name not in rb.sets:
        raise ValueError(f"unknown parameter set {set_name!r}; available: {', '.join(rb.sets)}")
    return dparams.parameter_vector(rb.sets[set_name], rb.device, payload_mass=payload,
                                    rotor_inertia=rotor)


def _vec3(v: Sequence[float], what: str) -> tuple[float, float, float]:
    t = tuple(float(x) for x in v)
    if len(t) != 3:
        raise ValueError(f"{what}: expected 3 values, got {len(t)}")
    return t  # type: ignore[return-value]


def plant_config(sc: Scenario) -> PlantConfigC:
    """The plant's ph15sim_plant_config: parameter set (+ rotor inertia), device friction,
    hard stops and encoder resolution from the params file, sensor model, integrator, force."""
    ps: PlantSpec = sc.plant
    dev = robot().device
    if ps.integrator not in INTEGRATORS:
        raise ValueError(f"plant.integrator must be one of {sorted(INTEGRATORS)}, "
                         f"not {ps.integrator!r}")
    c = PlantConfigC()
    c.p[:] = parameter_vector(ps.parameter_set, None, ps.rotor_inertia)
    c.q0[:] = _vec3(ps.q0, "plant.q0")
    c.friction = int(bool(ps.friction))
    c.hard_stops = int(bool(ps.hard_stops))
    c.quantize = int(bool(ps.encoder_quantization))
    c.integrator = INTEGRATORS[ps.integrator]
    c.substeps = int(ps.substeps)
    c.max_steps = 0
    c.seed = int(ps.seed) & 0xFFFFFFFFFFFFFFFF
    c.friction_viscous[:] = dev.friction_viscous
    c.friction_coulomb[:] = dev.friction_coulomb
    c.friction_tanh_gain = dev.friction_smoothing
    c.joint_lower[:] = dev.joint_lower
    c.joint_upper[:] = dev.joint_upper
    c.coupling_lower = dev.coupling_lower
    c.coupling_upper = dev.coupling_upper
    c.stop_k = dev.hard_stop_stiffness
    c.stop_d = dev.hard_stop_damping
    c.noise_std[:] = _vec3(ps.noise_std, "plant.noise_std")
    c.resolution[:] = dev.joint_resolution
    c.rtol = float(ps.rtol)
    c.atol = float(ps.atol)
    f: Force = sc.force
    c.force.kind = FORCE_KINDS[ForceKind(f.kind)]
    c.force.amplitude[:] = _vec3(f.amplitude, "force.amplitude")
    c.force.period[:] = _vec3(f.period, "force.period")
    c.force.t_on = float(f.t_on)
    c.force.t_off = float(f.t_off)
    c.force.hand_from[:] = _vec3(f.hand_from, "force.hand_from")
    c.force.hand_to[:] = _vec3(f.hand_to, "force.hand_to")
    c.force.t_move_end = float(f.t_move_end)
    c.force.hand_k = float(f.hand_k)
    c.force.hand_d = float(f.hand_d)
    return c


_INDEXED = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\[(\d+)\]$")


def set_config_field(cfg: Any, name: str, value: Any) -> None:
    """Set a ph15_config field by its C name: scalars (``"blend_time"``), whole arrays
    (``"v_max"`` with 3 values, ``"K"`` with 9 or 3x3, ``"p_model"`` with PH15_NP) or one
    element (``"tau_max[1]"``). Integer fields take integers (or booleans); lengths must match
    exactly (no broadcasting). Unknown names raise ValueError with the closest match."""
    m = _INDEXED.match(name)
    base, index = (m.group(1), int(m.group(2))) if m else (name, None)
    names = [f[0] for f in cfg._fields_]
    if base not in names:
        hint = difflib.get_close_matches(base, names, n=1)
        extra = f"; did you mean {hint[0]!r}?" if hint else ""
        raise ValueError(f"ph15_config has no field {base!r}{extra}")
    ftype = dict(cfg._fields_)[base]
    cur = getattr(cfg, base)
    if isinstance(cur, ctypes.Array):
        if index is not None:
            if not 0 <= index < len(cur):
                raise ValueError(f"{name}: index out of range (length {len(cur)})")
            if isinstance(value, list | tuple | np.ndarray):
                raise ValueError(f"{name}: one element takes a scalar, got {value!r}")
            cur[index] = _scalar(ftype._type_, value, name)
            return
        flat = np.asarray(value, dtype=float).ravel()
        if np.ndim(value) == 0 or flat.size != len(cur):
            raise ValueError(f"{name}: expected {len(cur)} values, got {value!r}")
        cur[:] = [_scalar(ftype._type_, v, name) for v in np.asarray(value).ravel().tolist()]
        return
    if index is not None:
        raise ValueError(f"{name}: {base!r} is a scalar field, not an array")
    if isinstance(value, list | tuple | np.ndarray):
        raise ValueError(f"{name}: scalar field, got {value!r}")
    setattr(cfg, base, _scalar(ftype, value, name))


def _scalar(ctype: Any, value: Any, name: str) -> Any:
    if ctype in (ctypes.c_int32, ctypes.c_uint32):
        if isinstance(value, bool):
            return int(value)
        if isinstance(value, int | np.integer):
            return int(value)
        if isinstance(value, float) and value.is_integer():
            return int(value)
        raise ValueError(f"{name}: integer field, got {value!r}")
    if isinstance(value, bool) or not isinstance(value, int | float | np.number):
        raise ValueError(f"{name}: numeric field, got {value!r}")
    return float(value)


def controller_config(spec: ControllerSpec) -> Any:
    """The ph15_config (ph15rt double mirror) of a ControllerSpec: ph15_config_default(),
    then law, p_model (parameter set + model payload + rotor inertia), K I, D I, ndob_mode,
    reference, setpoint, ramp, smoothing, then ``overrides`` by field name. Validated
    (ph15rt.ConfigError names the field)."""
    rt = runtime_binding()
    lib = rt.load("double")
    cfg = lib.config_default()
    cfg.law = int(spec.law)
    cfg.p_model[:] = parameter_vector(spec.parameter_set, float(spec.model_payload),
                           spec.model_rotor_inertia)
    cfg.K[:] = (np.eye(3) * float(spec.K)).ravel().tolist()
    cfg.D[:] = (np.eye(3) * float(spec.D)).ravel().tolist()
    cfg.ndob_mode = int(spec.ndob_mode)
    cfg.reference = int(spec.reference)
    cfg.setpoint[:] = _vec3(spec.setpoint, "controller.setpoint")
    cfg.setpoint_ramp_time = float(spec.setpoint_ramp_time)
    cfg.ref_smoothing_tau = float(spec.ref_smoothing_tau)
    for name, value in spec.overrides:
        set_config_field(cfg, name, value)
    lib.validate(cfg)
    return cfg


def host_qd(spec: ControllerSpec) -> bool:
    """Whether the host passes the true qd (qd_valid = 1): only when the scenario overrides
    use_host_qd to nonzero (the default ph15_config has use_host_qd = 1 but the paper's
    hardware measures q only, so by default qd_valid = 0 and the runtime differentiates)."""
    on = False
    for name, value in spec.overrides:
        if name == "use_host_qd":
            on = bool(value)
    return on


def n_ticks(sc: Scenario) -> int:
    """Controller ticks of a run: round(duration / dt)."""
    if not (math.isfinite(sc.dt) and sc.dt > 0):
        raise ValueError(f"dt must be finite and > 0, got {sc.dt}")
    if not (math.isfinite(sc.duration) and sc.duration > 0):
        raise ValueError(f"duration must be finite and > 0, got {sc.duration}")
    return round(sc.duration / sc.dt)


def event_ticks(times: Sequence[float], dt: float) -> np.ndarray:
    """Tick of each event time: the first k >= 0 with k dt >= t (1e-9 tick tolerance)."""
    return np.array([max(0, math.ceil(float(t) / dt - 1e-9)) for t in times], dtype=np.int32)


@dataclass(frozen=True)
class _Events:
    payload_tick: np.ndarray
    payload_mass: np.ndarray
    mode_tick: np.ndarray
    mode: np.ndarray

    def c(self) -> EventsC:
        e = EventsC()
        e.n_payload = len(self.payload_tick)
        e.n_modes = len(self.mode_tick)
        e.payload_tick = self.payload_tick.ctypes.data
        e.payload_mass = self.payload_mass.ctypes.data
        e.mode_tick = self.mode_tick.ctypes.data
        e.mode = self.mode.ctypes.data
        return e


def _events(sc: Scenario) -> _Events:
    pay = sorted(sc.payload, key=lambda e: float(e[0]))  # stable: ties keep their order
    modes = sorted(sc.modes, key=lambda e: float(e[0]))
    for t, m in pay:
        if not (math.isfinite(float(t)) and math.isfinite(float(m)) and float(m) >= 0):
            raise ValueError(f"payload event ({t}, {m}): time and mass must be finite, mass >= 0")
    return _Events(
        payload_tick=event_ticks([e[0] for e in pay], sc.dt),
        payload_mass=np.array([float(e[1]) for e in pay], dtype=np.float64),
        mode_tick=event_ticks([e[0] for e in modes], sc.dt),
        mode=np.array([int(e[1]) for e in modes], dtype=np.int32),
    )


def _alloc(n: int) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for name in _LOG_FIELDS:
        if name in JOINT_ARRAYS or name in CARTESIAN_ARRAYS:
            out[name] = np.zeros((n, 3), dtype=np.float64)
        elif name == "flags":
            out[name] = np.zeros(n, dtype=np.uint32)
        elif name in ("status", "ndob_mode", "fault"):
            out[name] = np.zeros(n, dtype=np.int32)
        else:
            out[name] = np.zeros(n, dtype=np.float64)
    return out


# --------------------------------------------------------------------------------------
# Engines
# --------------------------------------------------------------------------------------


def run(scenario: Scenario, engine: str = "c") -> Log:
    """Simulate one scenario with the C loop (``"c"``) or the Python loop (``"python"``)."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, not {engine!r}")
    lib = load()
    pc = plant_config(scenario)
    cfg = controller_config(scenario.controller)
    ev = _events(scenario)
    n = n_ticks(scenario)
    arrays = _alloc(n)
    qd_host = host_qd(scenario.controller)
    if engine == "c":
        counts, wall = _run_c(lib, pc, cfg, ev, n, scenario.dt, qd_host, arrays)
    else:
        counts, wall = _run_python(lib, pc, cfg, ev, n, scenario.dt, qd_host, arrays)
    stats = Stats(engine=engine, integrator=scenario.plant.integrator, n_ticks=n,
                  n_evals=counts[0], n_steps=counts[1], n_rejected=counts[2], wall_time=wall)
    return Log(scenario=scenario, stats=stats, **arrays)


def _run_c(lib: SimLibrary, pc: PlantConfigC, cfg: Any, ev: _Events, n: int, dt: float,
           qd_host: bool, arrays: dict[str, np.ndarray]) -> tuple[tuple[int, int, int], float]:
    logc = LogC(**{name: arrays[name].ctypes.data for name in _LOG_FIELDS})
    info = RunInfoC()
    evc = ev.c()
    t0 = time.perf_counter()
    rc = lib.cdll.ph15sim_run(ctypes.byref(pc), ctypes.addressof(cfg), ctypes.byref(evc), n,
                              dt, int(qd_host), ctypes.byref(logc), ctypes.byref(info))
    wall = time.perf_counter() - t0
    if rc != 0:
        detail = ""
        if info.controller_status:
            detail = f" (ph15 status {info.controller_status}"
            if info.error_field:
                detail += f", field {info.error_field.decode()}: {info.error_reason.decode()}"
            detail += ")"
        raise SimulationError(
            f"ph15sim_run: {ERRORS.get(rc, rc)}{detail} after {info.ticks_done} of {n} ticks",
            rc, info.ticks_done)
    return (int(info.n_evals), int(info.n_steps), int(info.n_rejected)), wall


def _check(rc: int, what: str, k: int) -> None:
    if rc != 0:
        raise SimulationError(f"{what}: {ERRORS.get(rc, rc)} at tick {k}", rc, max(k - 1, 0))


def _run_python(lib: SimLibrary, pc: PlantConfigC, cfg: Any, ev: _Events, n: int, dt: float,
                qd_host: bool, arrays: dict[str, np.ndarray]
                ) -> tuple[tuple[int, int, int], float]:
    rt = runtime_binding()
    L = lib.cdll
    plant = PlantC()
    pref = ctypes.byref(plant)
    _check(L.ph15sim_plant_init(pref, ctypes.byref(pc)), "ph15sim_plant_init", 0)
    ctl = rt.Controller(cfg)  # ph15_init through the binding
    types = ctl.lib.types
    inp = types.Input()
    out = types.Output()
    out_np = np.frombuffer(out, dtype=np.dtype(types.Output))
    rows = np.zeros(n, dtype=np.dtype(types.Output))
    q_in = np.ctypeslib.as_array(inp.q)
    zero = _d3(0.0, 0.0, 0.0)
    qd_scratch = _d3()
    set_payload, measure = L.ph15sim_plant_set_payload, L.ph15sim_plant_measure
    get_state, tip = L.ph15sim_plant_get_state, L.ph15sim_plant_tip
    force, advance = L.ph15sim_plant_force, L.ph15sim_plant_advance
    addr = {name: arrays[name].ctypes.data for name in ("q_true", "qd_true", "x_true",
                                                         "xd_true", "f_ext")}
    t_log, q_meas, payload, status = (arrays["t"], arrays["q_meas"], arrays["payload"],
                                      arrays["status"])
    pt, pm, mt, mm = (ev.payload_tick.tolist(), ev.payload_mass.tolist(), ev.mode_tick.tolist(),
                      ev.mode.tolist())
    ip = im = 0
    t0 = time.perf_counter()
    # tick 0: payload events, the reset sample, mode events, first period at zero torque
    while ip < len(pt) and pt[ip] <= 0:
        _check(set_payload(pref, pm[ip]), "ph15sim_plant_set_payload", 0)
        ip += 1
    qm0 = _d3()
    measure(pref, qm0)
    ctl.reset(list(qm0), 0)
    while im < len(mt) and mt[im] <= 0:
        ctl.set_mode(mm[im])
        im += 1
    if n > 0:
        _check(advance(pref, 0.0, dt, zero), "ph15sim_plant_advance", 0)
    inp.device_ok = 1
    inp.qd_valid = 1 if qd_host else 0
    inp.dt = dt
    for k in range(1, n + 1):
        t = k * dt  # the same double as (double)k * dt in C
        while ip < len(pt) and pt[ip] <= k:
            _check(set_payload(pref, pm[ip]), "ph15sim_plant_set_payload", k)
            ip += 1
        measure(pref, inp.q)
        while im < len(mt) and mt[im] <= k:
            ctl.set_mode(mm[im])
            im += 1
        inp.sample_id = k
        if qd_host:
            get_state(pref, qd_scratch, inp.qd)  # q into scratch, qd into the input
        st, _ = ctl.step_input(inp, out)
        if st < 0:
            raise SimulationError(f"ph15_step returned {st} at tick {k}", -5, k - 1)
        r = k - 1
        o3 = 24 * r
        get_state(pref, addr["q_true"] + o3, addr["qd_true"] + o3)
        tip(pref, addr["x_true"] + o3, addr["xd_true"] + o3)
        force(pref, t, addr["f_ext"] + o3)
        rows[r] = out_np[0]
        q_meas[r] = q_in
        t_log[r] = t
        payload[r] = plant.p[5]
        status[r] = int(st)
        if k < n:
            _check(advance(pref, t, dt, out.tau), "ph15sim_plant_advance", k)
    wall = time.perf_counter() - t0
    for name in ("x_d", "xd_d", "tau", "tau_imp", "tau_ndob", "tau_comp", "f_hat", "flags",
                 "ndob_mode", "fault"):
        arrays[name][...] = rows[name]
    counts = (_u64 * 3)()
    L.ph15sim_plant_counts(pref, counts)
    return (int(counts[0]), int(counts[1]), int(counts[2])), wall


# --------------------------------------------------------------------------------------
# The plant alone (tests)
# --------------------------------------------------------------------------------------


class Plant:
    """One ph15sim_plant driven from Python (for plant-only checks)."""

    def __init__(self, scenario: Scenario) -> None:
        self.lib = load()
        self.cfg = plant_config(scenario)
        self._s = PlantC()
        self._ref = ctypes.byref(self._s)
        _check(self.lib.cdll.ph15sim_plant_init(self._ref, ctypes.byref(self.cfg)),
               "ph15sim_plant_init", 0)

    @property
    def q(self) -> np.ndarray:
        return np.array(self._s.q[:])

    @property
    def qd(self) -> np.ndarray:
        return np.array(self._s.qd[:])

    @property
    def p(self) -> np.ndarray:
        return np.array(self._s.p[:])

    def set_state(self, q: Sequence[float], qd: Sequence[float]) -> None:
        _check(self.lib.cdll.ph15sim_plant_set_state(self._ref, _d3(*q), _d3(*qd)),
               "ph15sim_plant_set_state", 0)

    def set_payload(self, mass: float) -> None:
        _check(self.lib.cdll.ph15sim_plant_set_payload(self._ref, float(mass)),
               "ph15sim_plant_set_payload", 0)

    def advance(self, t0: float, dt: float, tau: Sequence[float]) -> None:
        _check(self.lib.cdll.ph15sim_plant_advance(self._ref, t0, dt, _d3(*tau)),
               "ph15sim_plant_advance", 0)

    def measure(self) -> np.ndarray:
        q = _d3()
        self.lib.cdll.ph15sim_plant_measure(self._ref, q)
        return np.array(q[:])

    def tip(self) -> tuple[np.ndarray, np.ndarray]:
        x, xd = _d3(), _d3()
        self.lib.cdll.ph15sim_plant_tip(self._ref, x, xd)
        return np.array(x[:]), np.array(xd[:])

    def force(self, t: float) -> np.ndarray:
        f = _d3()
        self.lib.cdll.ph15sim_plant_force(self._ref, t, f)
        return np.array(f[:])

    def kinetic(self) -> float:
        T = _dbl()
        self.lib.cdll.ph15sim_plant_kinetic(self._ref, ctypes.byref(T))
        return T.value

    def deriv(self, t: float, tau: Sequence[float], y: Sequence[float]) -> np.ndarray:
        yd = (_dbl * 6)()
        _check(self.lib.cdll.ph15sim_plant_deriv(self._ref, t, _d3(*tau), (_dbl * 6)(*y), yd),
               "ph15sim_plant_deriv", 0)
        return np.array(yd[:])

    def counts(self) -> tuple[int, int, int]:
        c = (_u64 * 3)()
        self.lib.cdll.ph15sim_plant_counts(self._ref, c)
        return int(c[0]), int(c[1]), int(c[2])


# --------------------------------------------------------------------------------------
# Reference scenario and throughput (make bench)
# --------------------------------------------------------------------------------------


def condition1_case11(duration: float = 10.0, **plant: Any) -> Scenario:
    """Condition 1, case 11 (design_notes.md §4): circle of eq. 12 with law V2, a 22 g tip
    payload on the plant (unknown to the controller's model), NDOB online."""
    return Scenario(
        name="condition1_case11",
        duration=duration,
        plant=PlantSpec(**plant),
        controller=ControllerSpec(law=2, reference=1, ndob_mode=1, model_payload=0.0),
        payload=((0.0, 0.022),),
        description="Condition 1 case 11: circle, V2, 22 g payload, NDOB online",
    )


def throughput(scenario: Scenario | None = None, *,
               engines: Sequence[str] = ENGINES,
               integrators: Sequence[tuple[str, dict[str, Any]]] = (
                   ("rk4", {"substeps": 10}),
                   ("dopri5", {}),
               ),
               repeats: int = 3) -> list[dict[str, Any]]:
    """Simulated seconds per wall second of one closed-loop run (default: 10 s of Condition 1
    case 11) for each engine and integrator; best of ``repeats`` (1 for the Python loop).
    Each entry: engine, integrator, options, realtime (sim s / wall s), wall_s, evals_per_tick,
    sim_s."""
    base = scenario if scenario is not None else condition1_case11(10.0)
    out: list[dict[str, Any]] = []
    for integ, opts in integrators:
        sc = replace(base, plant=replace(base.plant, integrator=integ, **opts))
        for engine in engines:
            best: Log | None = None
            for _ in range(max(1, repeats if engine == "c" else 1)):
                log = run(sc, engine)
                if best is None or log.stats.wall_time < best.stats.wall_time:
                    best = log
            assert best is not None
            out.append({
                "engine": engine,
                "integrator": integ,
                "options": dict(opts),
                "sim_s": best.simulated_time,
                "wall_s": best.stats.wall_time,
                "realtime": best.realtime_factor,
                "evals_per_tick": best.stats.evals_per_tick,
            })
    return out
