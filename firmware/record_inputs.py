"""Record the input sequence that the QEMU test replays on the Cortex-M4F float build.

A closed loop on the host: the DOUBLE runtime (libph15.so through ph15rt) drives the
generated double model as the plant (eq. 1, classical RK4 over each 1 ms tick with the
torque and the tip force held, true parameters = cavusoglu2002 + a 50 g tip payload, so
the observer has a load to estimate). What the controller received each tick is
recorded; the replay then feeds the same inputs open-loop to the float build under QEMU
and to the host builds, and compare_qemu.py compares the outputs.

Everything the float build sees is float32-representable, and the double controller is
given exactly the same values, so the comparison measures the float arithmetic (and
newlib's sinf/cosf/expm1f) only, not the rounding of inputs or configuration:

* the configuration is the FLOAT library's ph15_config_default() (every real rounded to
  float32 there) copied into the double config, plus the overrides in OVERRIDES, which
  the generated header applies in C to the float default the same way;
* q is the encoder reading (whole counts of the joint resolution, phantom_model.md §5)
  rounded to float32, qd the true velocity rounded to float32, dt = float32(1e-3),
  x_d/xd_d/xdd_d (eq. 12 circle, PH15_REF_INPUT) rounded to float32.

The sequence (N cycles, default 2000) exercises: host velocity (cycles < N/2) and the
built-in velocity filter (>= N/2); a hand force on the tip (F_HAND over two windows);
one stale sample (rejected, torque held); one skipped sample id (SAMPLE_GAP); explicit
mode switches ONLINE -> OFFLINE -> AUTO (blending, the hands-on detector's sqrt).

Outputs: a C header (arrays of float hex literals: exact) for firmware/qemu/replay_main.c
and an .npz with the inputs and the double controller's outputs. Both are regenerated at
build time into build/firmware/qemu/ (deterministic: same bytes on every run) and are
not committed. Run from the repository root with the venv:
``PYTHONPATH=.:runtime/python .venv/bin/python firmware/record_inputs.py --header H --npz Z``.
"""

from __future__ import annotations

import argparse
import ctypes
from pathlib import Path

import numpy as np

from derive import cmodel, codegen, params
from ph15rt import binding

N_CYCLES = 2000
DT = float(np.float32(1e-3))
Q0 = (0.05, 0.10, 0.15)  # [rad] reset pose (inside the limits and the coupling range)
PAYLOAD = 0.05  # [kg] true tip payload the controller's p_model does not know
#: config overrides (C field = value) applied on top of the float default, host and QEMU
OVERRIDES: dict[str, int | float] = {
    "law": int(binding.Law.V2),
    "reference": int(binding.Reference.INPUT),
    "use_host_qd": 1,
    "handson_on_N": 0.25,  # exact in float32 (the C literal and the double agree)
    "handson_off_N": 0.125,
}
STALE_AT = 400  # this cycle repeats the previous sample id (rejected as stale)
GAP_AT = 800  # this cycle skips one sample id
#: (cycle, mode) requests via ph15_set_mode before the step of that cycle
MODE_SWITCHES = ((1200, int(binding.NdobMode.OFFLINE)), (1500, int(binding.NdobMode.AUTO)))
F_HAND = np.array([0.8, -0.5, 0.3])  # [N] tip force of the "hand"
HAND_WINDOWS = ((600, 900), (1650, 1950))
CIRCLE_R, CIRCLE_T = 0.02, 5.0  # eq. 12


def f32(a) -> np.ndarray:
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def double_config(lib_d: binding.Library, lib_f: binding.Library):
    """The double ph15_config holding exactly the float default (+ OVERRIDES)."""
    cfg_f = lib_f.config_default()
    cfg_d = lib_d.config_default()
    for name, _ in cfg_d._fields_:
        v = getattr(cfg_f, name)
        if isinstance(v, ctypes.Array):
            binding.assign(getattr(cfg_d, name), np.ctypeslib.as_array(v).astype(np.float64))
        else:
            setattr(cfg_d, name, v)
    for name, v in OVERRIDES.items():
        setattr(cfg_d, name, v)
    return cfg_d


def circle(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    w = 2.0 * np.pi / CIRCLE_T
    s, c = np.sin(w * t), np.cos(w * t)
    R = CIRCLE_R
    return (np.array([R * s, R * c + R, 0.0]), np.array([R * w * c, -R * w * s, 0.0]),
            np.array([-R * w * w * s, -R * w * w * c, 0.0]))


class Plant:
    """M(q) q'' + S(q, q') q' + g(q) = tau + J^T F with the generated double model."""

    def __init__(self, pi: np.ndarray, q0: np.ndarray) -> None:
        self._dyn = cmodel.load(codegen.DOUBLE).dynamics
        self._pi = pi
        self.q = np.array(q0, dtype=np.float64)
        self.qd = np.zeros(3)
        self.t = 0.0

    def _acc(self, q, qd, tau, f):
        _, J, _, M, S, g = self._dyn(q, qd, self._pi)
        rhs = tau - S.reshape(3, 3) @ qd - g
        if f is not None:
            rhs = rhs + J.reshape(3, 3).T @ f
        return np.linalg.solve(M.reshape(3, 3), rhs)

    def advance(self, tau: np.ndarray, h: float, f: np.ndarray | None) -> None:
        q, v = self.q, self.qd
        a1 = self._acc(q, v, tau, f)
        a2 = self._acc(q + 0.5 * h * v, v + 0.5 * h * a1, tau, f)
        a3 = self._acc(q + 0.5 * h * (v + 0.5 * h * a1), v + 0.5 * h * a2, tau, f)
        a4 = self._acc(q + h * (v + 0.5 * h * a2), v + h * a3, tau, f)
        self.q = q + h * v + (h * h / 6.0) * (a1 + a2 + a3)
        self.qd = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        self.t += h


#: per-cycle output fields kept in the npz (and printed by the QEMU replay)
OUT_FIELDS = ("tau", "tau_imp", "tau_ndob", "tau_comp", "f_hat", "qd")


def record(n: int = N_CYCLES) -> dict[str, np.ndarray]:
    lib_d, lib_f = binding.load("double"), binding.load("float")
    cfg = double_config(lib_d, lib_f)
    ctrl = binding.Controller(cfg, library=lib_d)
    cm = cmodel.load(codegen.DOUBLE)
    robot = params.load_robot(params.DEFAULT_ROBOT_FILE)
    p_true = np.array(params.parameter_vector(robot.sets["cavusoglu2002"], robot.device,
                                              payload_mass=PAYLOAD))
    res = np.array(robot.device.joint_resolution)
    q0 = f32(Q0)
    plant = Plant(cm.lump(p_true)[0], q0)
    ctrl.reset(q0, 0)
    rec = {k: np.zeros((n, 3)) for k in ("q", "qd", "x_d", "xd_d", "xdd_d")}
    rec.update(sample_id=np.zeros(n, dtype=np.uint32), qd_valid=np.zeros(n, dtype=np.int32),
               mode=np.full(n, -1, dtype=np.int32), dt=np.full(n, DT),
               status=np.zeros(n, dtype=np.int32), flags=np.zeros(n, dtype=np.uint32))
    outs = {k: np.zeros((n, 3)) for k in OUT_FIELDS}
    switches = dict(MODE_SWITCHES)
    sid = 0
    for k in range(n):
        if k in switches:
            ctrl.set_mode(switches[k])
            rec["mode"][k] = switches[k]
        sid = sid if k == STALE_AT else sid + (2 if k == GAP_AT else 1)
        q = f32(np.round(plant.q / res) * res)  # encoder: whole counts
        qd = f32(plant.qd)
        host_qd = k < n // 2
        ref = tuple(f32(v) for v in circle(plant.t))
        st, out = ctrl.step(q, DT, sample_id=sid, qd=qd if host_qd else None, x_d=ref[0],
                            xd_d=ref[1], xdd_d=ref[2])
        for name, v in zip(("q", "qd", "x_d", "xd_d", "xdd_d"), (q, qd, *ref), strict=True):
            rec[name][k] = v
        rec["sample_id"][k] = sid
        rec["qd_valid"][k] = int(host_qd)
        rec["status"][k] = int(st)
        rec["flags"][k] = int(out.flags)
        for name in OUT_FIELDS:
            outs[name][k] = out[name]
        hand = any(a <= k < b for a, b in HAND_WINDOWS)
        plant.advance(np.asarray(out.tau, dtype=np.float64), 1e-3, F_HAND if hand else None)
    rec.update({f"out_{k}": v for k, v in outs.items()})
    rec["q0"] = q0
    return rec


def float_config(lib_f: binding.Library):
    """The float build's configuration: its default + OVERRIDES (as REC_APPLY_CONFIG)."""
    cfg = lib_f.config_default()
    for name, v in OVERRIDES.items():
        setattr(cfg, name, v)
    return cfg


def replay(lib: binding.Library, cfg, rec: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Feed the recorded inputs open-loop to a host library; per-cycle outputs (float64)."""
    ctrl = binding.Controller(cfg, library=lib)
    ctrl.reset(rec["q0"], 0)
    n = len(rec["sample_id"])
    res = {k: np.zeros((n, 3)) for k in OUT_FIELDS}
    res["status"] = np.zeros(n, dtype=np.int32)
    res["flags"] = np.zeros(n, dtype=np.uint32)
    for k in range(n):
        if rec["mode"][k] >= 0:
            ctrl.set_mode(int(rec["mode"][k]))
        st, out = ctrl.step(rec["q"][k], float(rec["dt"][k]), sample_id=int(rec["sample_id"][k]),
                            qd=rec["qd"][k] if rec["qd_valid"][k] else None, x_d=rec["x_d"][k],
                            xd_d=rec["xd_d"][k], xdd_d=rec["xdd_d"][k])
        res["status"][k] = int(st)
        res["flags"][k] = int(out.flags)
        for name in OUT_FIELDS:
            res[name][k] = np.asarray(out[name], dtype=np.float64)
    return res


def _hex(v: float) -> str:
    x = float(np.float32(v))
    assert float(np.float32(x)) == x
    return "0.0f" if x == 0.0 else f"{x.hex()}f"


def _c_literal(v: int | float) -> str:
    if isinstance(v, int):
        return str(v)
    assert float(np.float32(v)) == v, f"override {v} is not float32-representable"
    return f"(ph15_real){v.hex()}"


def write_header(rec: dict[str, np.ndarray], path: Path) -> None:
    n = len(rec["sample_id"])
    lines = [
        "/* recorded_inputs.h - GENERATED by firmware/record_inputs.py (build time; not",
        " * committed). One row per cycle: the inputs the host double controller received",
        " * in closed loop; every real is a float32 value written as an exact hex literal. */",
        "#ifndef PH15_RECORDED_INPUTS_H",
        "#define PH15_RECORDED_INPUTS_H",
        "#include <stdint.h>",
        f"#define REC_N {n}",
        "#define REC_APPLY_CONFIG(cfg) do { \\",
        *[f"    (cfg)->{k} = {_c_literal(v)}; \\" for k, v in OVERRIDES.items()],
        "} while (0)",
        "static const float rec_q0[3] = {" + ", ".join(_hex(v) for v in rec["q0"]) + "};",
        "typedef struct rec_row {",
        "    uint32_t sample_id;",
        "    int32_t qd_valid; /* 1: qd is the host velocity */",
        "    int32_t mode;     /* >= 0: ph15_set_mode(mode) before this step */",
        "    float dt, q[3], qd[3], x_d[3], xd_d[3], xdd_d[3];",
        "} rec_row;",
        "static const rec_row rec_rows[REC_N] = {",
    ]
    for k in range(n):
        vals = [_hex(rec["dt"][k])]
        for name in ("q", "qd", "x_d", "xd_d", "xdd_d"):
            vals.append("{" + ", ".join(_hex(v) for v in rec[name][k]) + "}")
        lines.append(f"    {{{int(rec['sample_id'][k])}u, {int(rec['qd_valid'][k])}, "
                     f"{int(rec['mode'][k])}, " + ", ".join(vals) + "},")
    lines += ["};", "#endif", ""]
    path.write_text("\n".join(lines))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--header", type=Path, required=True)
    ap.add_argument("--npz", type=Path, required=True)
    ap.add_argument("--cycles", type=int, default=N_CYCLES)
    args = ap.parse_args()
    rec = record(args.cycles)
    args.header.parent.mkdir(parents=True, exist_ok=True)
    write_header(rec, args.header)
    np.savez(args.npz, **rec)


if __name__ == "__main__":
    main()
