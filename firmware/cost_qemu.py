"""Instructions executed per ph15_step on the Cortex-M targets, counted under QEMU -icount.

``cost_m4f.elf`` (Cortex-M4F float build, ``-M mps2-an386 -cpu cortex-m4``) and
``cost_m7.elf`` (Cortex-M7 double build, ``-M mps2-an500 -cpu cortex-m7``) are
firmware/qemu/cost_main.c + cost_cal.S + startup_mps2.c linked with the target's
libph15.a; they replay the inputs recorded by record_inputs.py, as replay_main.c does.

Method (see cost_main.c): QEMU is not cycle-accurate, but with ``-icount shift=S,sleep=off``
its virtual clock advances exactly 2^S ns per executed guest instruction, so SysTick (the
processor clock source, 25 MHz on MPS2) counts a fixed number of ticks per instruction.
Each figure is the difference of two SYST_CVR reads around one call, taken by a timed
harness that also runs with an empty callee (cost_null_*: ``movs r0, #0; bx lr``):

    instructions(callee) = (ticks(callee) - ticks(empty)) / c + instructions(empty),

i.e. every instruction executed from the callee's entry to its return, the call
instruction excluded. c (ticks per instruction) is calibrated in the same run: the slope
of cost_loop2 over two iteration counts divided by its instructions per iteration as read
from the image's disassembly. cost_loop5 is the check: its slope / c must reproduce its
disassembly count. Counts are integers; the residual |x - round(x)| over every figure is
reported (the timer's resolution is 1/c instruction per read).

These are INSTRUCTION counts. Times derived from them at a clock frequency are estimates,
labelled as such: on the in-order, single-issue Cortex-M4 every instruction takes at least
one cycle (loads, divisions, square roots, taken branches take more), so instructions / f
is a lower bound; the Cortex-M7 can issue two instructions per cycle, so there the lower
bound is instructions / (2 f).

The run also checks that it computed the right thing: every status equals the recording's,
and the torque of every cycle equals the host library of the same scalar type replayed on
the same inputs and configuration (float: bit for bit, as qemu-test; double: reported as
the maximum relative difference, newlib's and glibc's sin/cos may differ in the last bit).
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import record_inputs as ri

from ph15rt import binding

#: MPS2 FPGA system clock: SysTick's processor clock source under QEMU
SYSCLK_HZ = 25_000_000
CAL_LOOP, CHECK_LOOP = "loop2", "loop5"


@dataclass(frozen=True)
class TargetSpec:
    name: str
    core: str
    scalar: str
    machine: str
    cpu: str
    trig: str  # what the trig floor calls
    dynamics: str  # the fused dynamics call
    clock_hz: float  # a typical part's clock, for the labelled estimate only
    clock_part: str
    issue_width: int  # instructions per cycle at best (lower bound of the estimate)


TARGETS: dict[str, TargetSpec] = {
    "m4f": TargetSpec("m4f", "Cortex-M4F", "float", "mps2-an386", "cortex-m4",
                      "ph15_genf_sincos_eval x 3 (the float model's own sin/cos)",
                      "ph15_genf_dynamics_eval", 168e6, "168 MHz (STM32F4 class)", 1),
    "m7": TargetSpec("m7", "Cortex-M7", "double", "mps2-an500", "cortex-m7",
                     "libm sin + cos x 3 (newlib, double)", "ph15_gen_dynamics_eval",
                     216e6, "216 MHz (STM32F7 class)", 2),
}


def qemu_args(spec: TargetSpec, shift: int) -> list[str]:
    return ["-M", spec.machine, "-cpu", spec.cpu, "-nographic", "-monitor", "none",
            "-serial", "none", "-semihosting-config", "enable=on,target=native",
            "-icount", f"shift={shift},sleep=off"]


@dataclass
class RawRun:
    version: str
    scalar: str
    cal: dict[str, list[tuple[int, int]]]  # loop -> [(iterations, ticks)]
    null: dict[str, list[int]]  # harness -> ticks with the empty callee
    status: np.ndarray
    ticks: dict[str, np.ndarray]  # "step" / "trig" / "dyn" -> ticks per cycle
    tau: np.ndarray  # (n, 3) float64
    seconds: float


K_LINE = re.compile(r"^K (\d+) (-?\d+) (\d+) (\d+) (\d+) ([0-9a-f]+) ([0-9a-f]+) ([0-9a-f]+)$")


def _real(word: str) -> float:
    if len(word) == 8:
        return float(np.array([int(word, 16)], dtype=np.uint32).view(np.float32)[0])
    return float(np.array([int(word, 16)], dtype=np.uint64).view(np.float64)[0])


def run_image(qemu: str, elf: Path, spec: TargetSpec, shift: int, timeout: float) -> RawRun:
    """Run one cost image under QEMU -icount and parse its semihosting output."""
    t0 = time.monotonic()
    p = subprocess.run([qemu, *qemu_args(spec, shift), "-kernel", str(elf)],
                       capture_output=True, text=True, timeout=timeout, check=False)
    seconds = time.monotonic() - t0
    text = p.stdout + p.stderr
    if p.returncode != 0 or "\nEND " not in text:
        tail = "\n".join(text.splitlines()[-5:])
        raise RuntimeError(f"QEMU cost run of {elf.name} failed (exit {p.returncode}):\n{tail}")
    cal: dict[str, list[tuple[int, int]]] = {}
    null: dict[str, list[int]] = {}
    rows: list[tuple[int, ...]] = []
    taus: list[list[float]] = []
    version = scalar = ""
    for ln in text.splitlines():
        if m := K_LINE.match(ln):
            rows.append(tuple(int(m.group(i)) for i in range(1, 6)))
            taus.append([_real(m.group(i)) for i in range(6, 9)])
        elif ln.startswith("CAL "):
            _, name, n, t = ln.split()
            cal.setdefault(name, []).append((int(n), int(t)))
        elif ln.startswith("NULL "):
            _, name, t = ln.split()
            null.setdefault(name, []).append(int(t))
        elif ln.startswith("BEGIN "):
            version, scalar = ln[6:].rsplit(" ", 1)
    arr = np.array(rows, dtype=np.int64).reshape(-1, 5)
    if not np.array_equal(arr[:, 0], np.arange(len(arr))):
        raise RuntimeError("cost output lines out of order")
    return RawRun(version, scalar, cal, null, arr[:, 1].astype(np.int32),
                  {"step": arr[:, 2], "trig": arr[:, 3], "dyn": arr[:, 4]},
                  np.array(taus).reshape(-1, 3), seconds)


FUNC = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
INSN = re.compile(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$")


Insn = tuple[int, str, str]  # address, mnemonic, operands


def disassemble(objdump: str, elf: Path, symbols: tuple[str, ...]) -> dict[str, list[Insn]]:
    """The instructions (address, mnemonic, operands) of each named function."""
    text = subprocess.run([objdump, "-d", "--no-show-raw-insn", str(elf)], check=True,
                          capture_output=True, text=True).stdout
    funcs: dict[str, list[Insn]] = {}
    cur: list[Insn] | None = None
    for ln in text.splitlines():
        if m := FUNC.match(ln):
            cur = funcs.setdefault(m.group(2), []) if m.group(2) in symbols else None
        elif cur is not None and (m := INSN.match(ln)):
            cur.append((int(m.group(1), 16), m.group(2), m.group(3)))
    missing = [s for s in symbols if not funcs.get(s)]
    if missing:
        raise RuntimeError(f"not in the disassembly of {elf.name}: {missing}")
    return funcs


def loop_body(insns: list[Insn]) -> int:
    """Instructions per iteration of a function's single backward-branch loop."""
    for addr, mnem, ops in insns:
        if mnem.startswith("b") and not mnem.startswith(("bx", "bl")):
            target = int(ops.split()[0], 16)
            if target <= addr:
                return sum(1 for a, _, _ in insns if target <= a <= addr)
    raise RuntimeError("no backward branch")


def stats(x: np.ndarray) -> dict[str, float]:
    if len(x) == 0:
        return {"n": 0}
    med = float(np.median(x))
    return {"n": len(x), "median": med, "min": float(x.min()), "max": float(x.max()),
            "p1": float(np.percentile(x, 1)), "p99": float(np.percentile(x, 99)),
            "spread": float((x.max() - x.min()) / med) if med else 0.0}


def host_replay(spec: TargetSpec, rec: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The host library of the target's scalar type on the same inputs and configuration
    (the target's own ph15_config_default + record_inputs.OVERRIDES)."""
    lib = binding.load(spec.scalar)
    cfg = lib.config_default()
    for name, v in ri.OVERRIDES.items():
        setattr(cfg, name, v)
    return ri.replay(lib, cfg, rec)


def analyse(spec: TargetSpec, raw: RawRun, elf: Path, objdump: str, shift: int,
            rec: dict[str, np.ndarray]) -> dict[str, Any]:
    dis = disassemble(objdump, elf, ("cost_loop2", "cost_loop5", "cost_null_step",
                                     "cost_null_trig", "cost_null_dyn"))
    body = {"loop2": loop_body(dis["cost_loop2"]), "loop5": loop_body(dis["cost_loop5"])}
    slope = {}
    for name, pts in raw.cal.items():
        by_n: dict[int, list[int]] = {}
        for n, t in pts:
            by_n.setdefault(n, []).append(t)
        (n1, t1), (n2, t2) = sorted((n, float(np.mean(t))) for n, t in by_n.items())
        slope[name] = (t2 - t1) / (n2 - n1)  # ticks per iteration
    c = slope[CAL_LOOP] / body[CAL_LOOP]  # ticks per instruction
    nominal = (2**shift) * 1e-9 * SYSCLK_HZ
    check = slope[CHECK_LOOP] / c
    empty = {k: len(dis[f"cost_null_{k}"]) for k in ("step", "trig", "dyn")}
    null_t = {k: float(np.mean(v)) for k, v in raw.null.items()}
    exact = {k: (raw.ticks[k] - null_t[k]) / c + empty[k] for k in raw.ticks}
    residual = max(float(np.abs(v - np.round(v)).max()) for v in exact.values())
    ins = {k: np.round(v).astype(np.int64) for k, v in exact.items()}

    n = len(raw.status)
    rec_status = rec["status"][:n]
    host = host_replay(spec, {k: v[:n] if v.ndim and len(v) == len(rec["status"]) else v
                              for k, v in rec.items()})
    tau_ref = host["tau"]
    tau_diff = float(np.abs(raw.tau - tau_ref).max())
    tau_rel = tau_diff / float(np.abs(tau_ref).max())

    step = ins["step"]
    by_status = {binding.Status(s).name: stats(step[raw.status == s])
                 for s in sorted(set(int(s) for s in raw.status))}
    ok = raw.status == int(binding.Status.OK)
    host_qd = rec["qd_valid"][:n].astype(bool)
    normal = ok.copy()
    normal[0] = False  # the first step after ph15_reset (its own line)
    med_step = float(np.median(step[normal]))
    med_trig = float(np.median(ins["trig"]))
    med_dyn = float(np.median(ins["dyn"]))
    est = {
        "clock_hz": spec.clock_hz,
        "part": spec.clock_part,
        "issue_width": spec.issue_width,
        "us_at_1_ipc": med_step / spec.clock_hz * 1e6,
        "us_lower_bound": med_step / (spec.issue_width * spec.clock_hz) * 1e6,
        "max_us_at_1_ipc": float(step.max()) / spec.clock_hz * 1e6,
    }
    return {
        "target": spec.name, "core": spec.core, "scalar": raw.scalar, "version": raw.version,
        "qemu_machine": spec.machine, "qemu_cpu": spec.cpu, "icount_shift": shift,
        "cycles": n, "qemu_seconds": raw.seconds,
        "calibration": {
            "ticks_per_instruction": c, "nominal_ticks_per_instruction": nominal,
            "measured_over_nominal": c / nominal,
            "loop_body_disassembly": body, "ticks_per_iteration": slope,
            "check_loop_measured_instructions_per_iteration": check,
            "empty_callee_instructions": empty, "empty_harness_ticks": null_t,
            "max_residual_instructions": residual,
        },
        "status_matches_recording": bool(np.array_equal(raw.status, rec_status)),
        "status_counts": {binding.Status(s).name: int((raw.status == s).sum())
                          for s in sorted(set(int(s) for s in raw.status))},
        "tau_vs_host_same_scalar": {"max_abs": tau_diff, "max_rel": tau_rel},
        "step_by_status": by_status,
        "step_first_after_reset": int(step[0]),
        "step_normal": stats(step[normal]),
        "step_normal_host_qd": stats(step[normal & host_qd]),
        "step_normal_filter_qd": stats(step[normal & ~host_qd]),
        "trig": stats(ins["trig"]), "trig_calls": spec.trig,
        "dynamics": stats(ins["dyn"]), "dynamics_call": spec.dynamics,
        "ratios": {"step_over_trig": med_step / med_trig, "step_over_dynamics": med_step / med_dyn,
                   "dynamics_over_trig": med_dyn / med_trig},
        "estimate": est,
        "q_range": [rec["q"][:n].min(axis=0).tolist(), rec["q"][:n].max(axis=0).tolist()],
        "per_cycle": {"status": raw.status.tolist(), "step": step.tolist(),
                      "trig": ins["trig"].tolist(), "dynamics": ins["dyn"].tolist()},
    }


def _row(label: str, s: dict[str, float]) -> str:
    if not s.get("n"):
        return f"| {label} | 0 | | | | |"
    return (f"| {label} | {s['n']} | {s['median']:.0f} | {s['min']:.0f} | {s['max']:.0f} | "
            f"{100 * s['spread']:.1f} % |")


def render_md(results: list[dict[str, Any]]) -> str:
    lines = ["# Per-step cost on the Cortex-M targets (QEMU instruction counts)", "",
             "Generated by `make -C firmware cost` (firmware/cost_qemu.py). Instructions "
             "executed per call, counted with `qemu-system-arm -icount` and a SysTick "
             "calibrated in the same run; QEMU is not cycle-accurate, so these are "
             "instruction counts, not cycles.", ""]
    for r in results:
        cal = r["calibration"]
        lines += [f"## {r['target']}: {r['core']}, {r['scalar']} build "
                  f"(`-M {r['qemu_machine']} -cpu {r['qemu_cpu']}`)", "",
                  f"{r['cycles']} recorded cycles, ph15 {r['version']}; statuses as recorded: "
                  f"{r['status_matches_recording']}; torque vs the host {r['scalar']} library "
                  f"(same inputs and configuration): max |Δτ| "
                  f"{r['tau_vs_host_same_scalar']['max_abs']:.3g} N m (relative "
                  f"{r['tau_vs_host_same_scalar']['max_rel']:.3g}).", "",
                  f"Calibration (`-icount shift={r['icount_shift']}`): "
                  f"{cal['ticks_per_instruction']:.5f} SysTick ticks per instruction "
                  f"(nominal {cal['nominal_ticks_per_instruction']:.5f}), from cost_loop2 "
                  f"({cal['loop_body_disassembly']['loop2']} instructions per iteration in the "
                  f"disassembly); cost_loop5 measures "
                  f"{cal['check_loop_measured_instructions_per_iteration']:.4f} instructions per "
                  f"iteration (disassembly: {cal['loop_body_disassembly']['loop5']}); largest "
                  f"distance of a count from an integer {cal['max_residual_instructions']:.3f}.",
                  "", "| instructions per call | calls | median | min | max | (max-min)/median |",
                  "|---|---|---|---|---|---|"]
        for st, s in r["step_by_status"].items():
            lines.append(_row(f"`ph15_step`, {st}", s))
        lines += [_row("`ph15_step`, OK after the first (normal path)", r["step_normal"]),
                  _row("  host velocity", r["step_normal_host_qd"]),
                  _row("  built-in filter", r["step_normal_filter_qd"]),
                  f"| `ph15_step`, first call after `ph15_reset` | 1 | "
                  f"{r['step_first_after_reset']} | | | |",
                  _row(f"trig floor: {r['trig_calls']}", r["trig"]),
                  _row(f"`{r['dynamics_call']}`", r["dynamics"]), "",
                  "Joint angles of the recording: "
                  + ", ".join(f"q{i + 1} in [{lo:.3f}, {hi:.3f}] rad" for i, (lo, hi)
                              in enumerate(zip(*r["q_range"], strict=True)))
                  + ": |q| < π/4, so sin/cos never reduce the argument (in the float "
                  "build an angle below 2^-12 skips the polynomial: the min of the trig "
                  "floor and the dynamics).", ""]
        ra, e = r["ratios"], r["estimate"]
        lines += [f"Ratios of the medians: step / trig floor {ra['step_over_trig']:.2f}, "
                  f"step / dynamics {ra['step_over_dynamics']:.2f}, dynamics / trig floor "
                  f"{ra['dynamics_over_trig']:.2f}.", "",
                  f"**Estimate, not a measurement**: at {e['part']}, the median normal step "
                  f"is {e['us_at_1_ipc']:.1f} µs at one instruction per cycle"
                  + (" (a lower bound on this single-issue core: multi-cycle loads, "
                     "divisions, square roots and branches only add)"
                     if e["issue_width"] == 1 else
                     f"; the core can dual-issue, so the lower bound is "
                     f"{e['us_lower_bound']:.1f} µs (double-precision divisions and square "
                     "roots take many cycles, so the real figure is above that)")
                  + f"; the largest step is {e['max_us_at_1_ipc']:.1f} µs at one instruction per "
                  "cycle. Wait states, caches and interrupts are not modelled.", ""]
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dir", type=Path, required=True, help="directory of cost_<target>.elf")
    ap.add_argument("--npz", type=Path, required=True)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--shift", type=int, default=10)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--out", type=Path, required=True, help="writes cost.md and cost.json here")
    ap.add_argument("targets", nargs="*", default=list(TARGETS))
    args = ap.parse_args()
    rec = dict(np.load(args.npz))
    results = []
    for name in args.targets:
        spec = TARGETS[name]
        elf = args.dir / f"cost_{name}.elf"
        raw = run_image(args.qemu, elf, spec, args.shift, args.timeout)
        results.append(analyse(spec, raw, elf, args.objdump, args.shift, rec))
    args.out.mkdir(parents=True, exist_ok=True)
    md = render_md(results)
    (args.out / "cost.md").write_text(md + "\n")
    (args.out / "cost.json").write_text(json.dumps(results, indent=1) + "\n")
    sys.stdout.write(md + "\n")
    problems = [f"{r['target']}: statuses differ from the recording" for r in results
                if not r["status_matches_recording"]]
    problems += [f"{r['target']}: counts are not integers (residual "
                 f"{r['calibration']['max_residual_instructions']:.3f})" for r in results
                 if r["calibration"]["max_residual_instructions"] > 0.25]
    for p in problems:
        sys.stdout.write("COST RUN FAILED: " + p + "\n")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

