"""The record of one closed-loop run: per-tick numpy arrays, the scenario and run statistics.

Row ``r`` of every array is controller tick ``k = r + 1`` at ``t = k * dt`` (tick 0 is the
reset sample; see sim/c/ph15sim.h for the exact sequence). Joint-space arrays (``q_true``,
``qd_true``, ``q_meas``, ``tau``, ``tau_imp``, ``tau_ndob``, ``tau_comp``) and Cartesian ones
(``x_true``, ``xd_true``, ``x_d``, ``xd_d``, ``f_hat``, ``f_ext``) have shape ``(n, 3)``; the
others ``(n,)``. Units are SI (rad, rad/s, m, m/s, N m, N, kg, s).

Files: :meth:`Log.save_npz` / :meth:`Log.load_npz` round-trip everything exactly (arrays,
scenario as JSON, statistics); :meth:`Log.save_csv` writes one row per tick with a header
(``t, q_true_1, q_true_2, q_true_3, ..., x_true_x, x_true_y, x_true_z, ...``), floats with
17 significant digits, so the values read back are the logged doubles.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from sim.scenario import ControllerSpec, Force, ForceKind, PlantSpec, Scenario

__all__ = ["ARRAYS", "Log", "Stats", "scenario_from_dict", "scenario_to_dict"]

#: Joint-space 3-vectors (CSV suffixes _1, _2, _3).
JOINT_ARRAYS: tuple[str, ...] = (
    "q_true", "qd_true", "q_meas", "tau", "tau_imp", "tau_ndob", "tau_comp",
)
#: Cartesian 3-vectors (CSV suffixes _x, _y, _z).
CARTESIAN_ARRAYS: tuple[str, ...] = ("x_true", "xd_true", "x_d", "xd_d", "f_hat", "f_ext")
#: Scalars per tick: name -> dtype.
SCALAR_ARRAYS: dict[str, type] = {
    "t": np.float64,
    "payload": np.float64,
    "status": np.int32,
    "flags": np.uint32,
    "ndob_mode": np.int32,
    "fault": np.int32,
}
#: Every array of a Log, in CSV column order.
ARRAYS: tuple[str, ...] = (
    "t",
    "q_true", "qd_true", "x_true", "xd_true", "q_meas",
    "x_d", "xd_d",
    "tau", "tau_imp", "tau_ndob", "tau_comp",
    "f_hat", "f_ext",
    "payload", "status", "flags", "ndob_mode", "fault",
)


def _dtype(name: str) -> type:
    return SCALAR_ARRAYS.get(name, np.float64)


# --------------------------------------------------------------------------------------
# Scenario <-> plain data (JSON)
# --------------------------------------------------------------------------------------


def _tuplify(v: Any) -> Any:
    if isinstance(v, list | tuple):
        return tuple(_tuplify(x) for x in v)
    return v


def scenario_to_dict(sc: Scenario) -> dict[str, Any]:
    """Plain data (dicts, lists, numbers, strings) of a Scenario; inverse of
    :func:`scenario_from_dict`."""
    d = asdict(sc)
    d["force"]["kind"] = ForceKind(sc.force.kind).value
    return d


def scenario_from_dict(d: dict[str, Any]) -> Scenario:
    """Rebuild a Scenario (lists become tuples, the force kind a ForceKind)."""
    d = dict(d)
    plant = PlantSpec(**{k: _tuplify(v) for k, v in d.pop("plant").items()})
    controller = ControllerSpec(**{k: _tuplify(v) for k, v in d.pop("controller").items()})
    fd = {k: _tuplify(v) for k, v in d.pop("force").items()}
    fd["kind"] = ForceKind(fd["kind"])
    force = Force(**fd)
    rest = {k: _tuplify(v) for k, v in d.items()}
    return Scenario(plant=plant, controller=controller, force=force, **rest)


# --------------------------------------------------------------------------------------
# Log
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Stats:
    """How the run was computed and what it cost."""

    engine: str  # "c" or "python"
    integrator: str  # "rk4" or "dopri5"
    n_ticks: int  # controller ticks logged
    n_evals: int  # plant derivative evaluations
    n_steps: int  # accepted integrator steps
    n_rejected: int  # rejected (DOPRI5) steps
    wall_time: float  # [s] wall-clock time of the loop (setup excluded)

    @property
    def evals_per_tick(self) -> float:
        return self.n_evals / self.n_ticks if self.n_ticks else float("nan")


@dataclass(frozen=True, eq=False)
class Log:
    """Per-tick arrays of one run (read-only numpy arrays), its scenario and statistics."""

    scenario: Scenario
    stats: Stats
    t: np.ndarray
    q_true: np.ndarray
    qd_true: np.ndarray
    x_true: np.ndarray
    xd_true: np.ndarray
    q_meas: np.ndarray
    x_d: np.ndarray
    xd_d: np.ndarray
    tau: np.ndarray
    tau_imp: np.ndarray
    tau_ndob: np.ndarray
    tau_comp: np.ndarray
    f_hat: np.ndarray
    f_ext: np.ndarray
    payload: np.ndarray
    status: np.ndarray
    flags: np.ndarray
    ndob_mode: np.ndarray
    fault: np.ndarray

    ARRAYS: ClassVar[tuple[str, ...]] = ARRAYS

    def __post_init__(self) -> None:
        n = None
        for name in ARRAYS:
            a = np.ascontiguousarray(getattr(self, name), dtype=_dtype(name))
            want = (a.shape[0],) if name in SCALAR_ARRAYS else (a.shape[0], 3)
            if a.shape != want:
                raise ValueError(f"Log.{name}: shape {a.shape}, expected {want}")
            if n is None:
                n = a.shape[0]
            elif a.shape[0] != n:
                raise ValueError(f"Log.{name}: {a.shape[0]} rows, expected {n}")
            a.flags.writeable = False
            object.__setattr__(self, name, a)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def dt(self) -> float:
        return self.scenario.dt

    @property
    def simulated_time(self) -> float:
        """[s] time covered by the logged ticks (n dt)."""
        return len(self) * self.scenario.dt

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second of the loop."""
        wall = self.stats.wall_time
        return self.simulated_time / wall if wall > 0 else float("inf")

    @property
    def error(self) -> np.ndarray:
        """Tracking error x_true - x_d [m], (n, 3)."""
        return self.x_true - self.x_d

    def arrays(self) -> dict[str, np.ndarray]:
        return {name: getattr(self, name) for name in ARRAYS}

    def identical(self, other: Log) -> bool:
        """Bit-identical arrays (NaN payloads included): the engines' equivalence check."""
        return all(
            a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
            for a, b in ((getattr(self, n), getattr(other, n)) for n in ARRAYS)
        )

    # --- files ---------------------------------------------------------------------

    def save_npz(self, path: str | Path) -> Path:
        """Write every array, the scenario (JSON) and the statistics (JSON) to ``path``."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = {
            "scenario": scenario_to_dict(self.scenario),
            "stats": asdict(self.stats),
            "format": "ph15-sim-log/1",
        }
        with path.open("wb") as fh:
            np.savez(fh, _meta=np.array(json.dumps(meta)), **self.arrays())
        return path

    @classmethod
    def load_npz(cls, path: str | Path) -> Log:
        """Read a file written by :meth:`save_npz`."""
        with np.load(Path(path), allow_pickle=False) as z:
            meta = json.loads(str(z["_meta"]))
            if meta.get("format") != "ph15-sim-log/1":
                raise ValueError(f"{path}: not a ph15 sim log (format {meta.get('format')!r})")
            arrays = {name: z[name] for name in ARRAYS}
        return cls(
            scenario=scenario_from_dict(meta["scenario"]),
            stats=Stats(**meta["stats"]),
            **arrays,
        )

    @staticmethod
    def csv_columns() -> list[str]:
        cols: list[str] = []
        for name in ARRAYS:
            if name in JOINT_ARRAYS:
                cols += [f"{name}_{i}" for i in (1, 2, 3)]
            elif name in CARTESIAN_ARRAYS:
                cols += [f"{name}_{a}" for a in "xyz"]
            else:
                cols.append(name)
        return cols

    def save_csv(self, path: str | Path) -> Path:
        """One row per tick, header = :meth:`csv_columns`; floats as %.17g (exact)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        n = len(self)
        cols: list[np.ndarray] = []
        fmts: list[str] = []
        for name in ARRAYS:
            a = getattr(self, name)
            is_float = a.dtype.kind == "f"
            block = a.reshape(n, -1)
            for j in range(block.shape[1]):
                cols.append(block[:, j])
                fmts.append("%.17g" if is_float else "%d")
        table = np.empty((n, len(cols)), dtype=object)
        for j, c in enumerate(cols):
            table[:, j] = c.tolist()
        with path.open("w", encoding="ascii") as fh:
            fh.write(",".join(self.csv_columns()) + "\n")
            line = ",".join(fmts) + "\n"
            for row in table:
                fh.write(line % tuple(row))
        return path

    @staticmethod
    def read_csv(path: str | Path) -> dict[str, np.ndarray]:
        """The CSV columns back as float arrays (for checks; plotting reads the same file)."""
        with Path(path).open(encoding="ascii") as fh:
            header = fh.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        return {name: data[:, j] for j, name in enumerate(header)}


def _field_names() -> tuple[str, ...]:  # pragma: no cover - guards drift
    return tuple(f.name for f in fields(Log))


if _field_names()[2:] != ARRAYS:  # pragma: no cover
    raise RuntimeError("sim.log.ARRAYS is out of date with the Log fields")
