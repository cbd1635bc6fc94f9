"""Run the float build's replay image under QEMU and compare it with the host double build.

``replay_m4f.elf`` (firmware/qemu/replay_main.c + the Cortex-M4F libph15.a) replays the
sequence recorded by record_inputs.py on ``qemu-system-arm -M mps2-an386 -cpu cortex-m4``
with semihosting and prints each cycle's status, flags and outputs as exact IEEE bits.
The same inputs are replayed open-loop through the host DOUBLE library (the reference;
it must reproduce the recorded closed-loop outputs bit for bit) and the host FLOAT library
(x86-64; informative: same arithmetic type, other compiler, FMA contraction and libm).

Error bound (per cycle k, on |tau_qemu - tau_double|_inf; ε = 2^-23, every input and
configuration value is float32-exact, so only the float arithmetic is measured):

* law: e_law = 16 ε κ(J)² T, T = max(|tau_imp|, |g| + |S qd|) — the float law bound of
  runtime/python/tests/test_laws.py (16 ε κ(J)² of max|τ| per state, V2 applying J⁻¹
  twice), which covers the model kernel and the lumped parameters too;
* velocity filter (cycles without host qd): the float recursion f+ = f + α(raw - f) with
  raw = (q - q_prev)/dt (the difference of two nearby floats is exact) and α = dt/(τ_f+dt)
  (relative error <= 2.5 ε) has an error δf+ <= (1-α)δf + ε/2 α|raw| + 2.5 ε α|raw - f|
  + ε/2 (1+α)|raw - f| + ε/2 |f+|; it reaches the torque with the gain
  G = |J|₂²|D|₂ + Y + |S|₂ + Σ_i |S(q, e_i)|₂ |qd_d| (D-term, observer, Coriolis);
* observer accumulation: with ONLINE compensation the observer and the compensation
  form, in an open-loop replay, a pure integrator: z+ = z + (1-a)(S qd + g - tau_imp
  - walls) (the plant that closes the loop is absent), so every cycle's error is summed
  with weight (1 - a) = 1 - e^{-L dt}, plus the rounding of z+ = a z + (1-a) u itself,
  ε(|z| + (1-a)|u|), plus the rounding of a (<= 0.52 ε) times |z - u|:
  Dz_{k+1} = Dz_k + (1-a)(e_law + (|S|₂ + Y) δf) + ε(|z| + (1-a)|u|) + 0.52 ε |z - u|
  (an upper bound in OFFLINE/blended modes too, where the recursion contracts);
* OFFLINE chosen by the hands-on detector compensates with the detector's baseline of
  tau_NDOB, a first-order filter with α_b = dt/(τ_b + dt) whose rounding accumulates to
  <= 2 ε max|tau_ndob| / α_b;
* blending and the final sums: 64 ε max|tau_ndob| while blending (w = t/T in float
  over <= 64 cycles) and 4 ε |tau| for tau = tau_imp - tau_comp + walls and the limits.

bound_k = e_law + (G + Y) δf + Dz + the mode terms + 4 ε |tau|; a rejected or rate-limited
cycle keeps (at least) the previous bound (the held torque). The test fails if any
cycle's error exceeds its bound, if a status or flag differs, or if QEMU does not finish.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import record_inputs as ri

from derive import cmodel, codegen
from ph15rt import binding

EPS = float(np.finfo(np.float32).eps)
LINE = re.compile(rf"^C (\d+) (\d+) (\d+)((?: [0-9a-f]{{8}}){{{3 * len(ri.OUT_FIELDS)}}})$")
QEMU_ARGS = ("-M", "mps2-an386", "-cpu", "cortex-m4", "-nographic", "-monitor", "none",
             "-serial", "none", "-semihosting-config", "enable=on,target=native")


@dataclass
class QemuRun:
    outputs: dict[str, np.ndarray]
    stack: int
    seconds: float
    version: str


def run_qemu(qemu: str, elf: Path, timeout: float) -> QemuRun:
    """Run the replay image; parse its semihosting output (QEMU writes it to stderr)."""
    t0 = time.monotonic()
    p = subprocess.run([qemu, *QEMU_ARGS, "-kernel", str(elf)], capture_output=True,
                       text=True, timeout=timeout, check=False)
    seconds = time.monotonic() - t0
    text = p.stdout + p.stderr
    if p.returncode != 0 or "END " not in text:
        tail = "\n".join(text.splitlines()[-5:])
        raise RuntimeError(f"QEMU replay failed (exit {p.returncode}):\n{tail}")
    rows, stack, version = [], -1, ""
    for ln in text.splitlines():
        if m := LINE.match(ln):
            words = np.array([int(w, 16) for w in m.group(4).split()], dtype=np.uint32)
            rows.append((int(m.group(1)), int(m.group(2)), int(m.group(3)),
                         words.view(np.float32).astype(np.float64)))
        elif ln.startswith("STACK "):
            stack = int(ln.split()[1])
        elif ln.startswith("BEGIN "):
            version = ln[6:]
    n = len(rows)
    assert [r[0] for r in rows] == list(range(n)), "QEMU output lines out of order"
    vals = np.array([r[3] for r in rows])
    outs = {name: vals[:, 3 * i:3 * i + 3] for i, name in enumerate(ri.OUT_FIELDS)}
    outs["status"] = np.array([r[1] for r in rows], dtype=np.int32)
    outs["flags"] = np.array([r[2] for r in rows], dtype=np.uint32)
    return QemuRun(outs, stack, seconds, version)


def _norm2(A: np.ndarray) -> float:
    return float(np.linalg.norm(A, 2))


def error_bound(rec: dict[str, np.ndarray], ref: dict[str, np.ndarray], cfg) -> np.ndarray:
    """Per-cycle bound on |tau_float - tau_double|_inf (see the module docstring)."""
    dyn = cmodel.load(codegen.DOUBLE).dynamics_p
    p = np.ctypeslib.as_array(cfg.p_model).astype(np.float64)
    D = binding.to_array(cfg.D, (3, 3)).astype(np.float64)
    Y = np.ctypeslib.as_array(cfg.ndob_Y).astype(np.float64)
    Mhat = np.ctypeslib.as_array(cfg.ndob_Mhat).astype(np.float64)
    tau_f = 1.0 / (2.0 * np.pi * float(cfg.qd_filter_cutoff_hz))
    tau_b = float(cfg.handson_baseline_tau)
    n = len(rec["sample_id"])
    bound = np.zeros(n)
    Dz, df, prev = 0.0, 0.0, 0.0
    max_ndob = 0.0
    for k in range(n):
        dt = float(rec["dt"][k])
        one_minus_a = float(np.max(-np.expm1(-(Y / Mhat) * dt)))
        if ref["status"][k] != binding.Status.OK:
            bound[k] = prev
            continue
        q, qd = rec["q"][k], ref["qd"][k]
        _, J, _, _, S, g = (a.reshape(3, 3) if a.size == 9 else a for a in dyn(q, qd, p))
        tau, tau_imp, tau_ndob = ref["tau"][k], ref["tau_imp"][k], ref["tau_ndob"][k]
        max_ndob = max(max_ndob, float(np.abs(tau_ndob).max()))
        kappa = float(np.linalg.cond(J))
        T = max(float(np.abs(tau_imp).max()), float(np.abs(g).max() + np.abs(S @ qd).max()))
        e_law = 16.0 * EPS * kappa**2 * T
        flags = int(ref["flags"][k])
        if not rec["qd_valid"][k]:  # built-in filter
            raw = (rec["q"][k] - rec["q"][k - 1]) / dt
            f_new = qd
            f_old = ref["qd"][k - 1]
            alpha = dt / (tau_f + dt)
            d = float(np.abs(raw - f_old).max())
            df = ((1.0 - alpha) * df + 0.5 * EPS * alpha * float(np.abs(raw).max())
                  + 2.5 * EPS * alpha * d + 0.5 * EPS * (1.0 + alpha) * d
                  + 0.5 * EPS * float(np.abs(f_new).max()))
        else:
            df = 0.0
        qd_d = np.linalg.solve(J, rec["xd_d"][k])
        S_i = sum(_norm2(dyn(q, e, p)[4].reshape(3, 3)) for e in np.eye(3)) if df else 0.0
        G = _norm2(J) ** 2 * _norm2(D) + float(Y.max()) + _norm2(S) + S_i * float(
            np.abs(qd_d).max())
        z = tau_ndob - Y * qd
        u = S @ qd + g - Y * qd - tau
        b = e_law + (G + float(Y.max())) * df + Dz + 4.0 * EPS * float(np.abs(tau).max())
        if flags & binding.Flag.BLENDING:
            b += 64.0 * EPS * max_ndob
        if flags & binding.Flag.HANDS_ON:
            b += 2.0 * EPS * max_ndob * (tau_b + dt) / dt
        if flags & binding.Flag.RATE_LIMITED:
            b = max(b, prev + 4.0 * EPS * float(np.abs(tau).max()))
        bound[k] = b
        prev = b
        Dz += (one_minus_a * (e_law + (_norm2(S) + float(Y.max())) * df)
               + EPS * (float(np.abs(z).max()) + one_minus_a * float(np.abs(u).max()))
               + 0.52 * EPS * float(np.abs(z - u).max()))
    return bound


#: flags whose onset may shift by one cycle between the builds (timers that accumulate dt
#: and compare it with a multiple of dt: blend_time, handson_dwell_*)
TIMER_FLAGS = int(binding.Flag.BLENDING | binding.Flag.HANDS_ON)


def shift_allowance(got: dict[str, np.ndarray], ref: dict[str, np.ndarray]
                    ) -> tuple[np.ndarray, list[int], list[int]]:
    """Allowance for a timer decision taken one cycle apart (see TIMER_FLAGS).

    Where the flags differ only in TIMER_FLAGS, the two builds run the same blend shifted
    by one cycle: the later one starts from the compensation of one cycle later and lags by
    one blend step, so until both have left the blend their torques may differ by one
    cycle's change of the compensation plus one cycle's change of tau_NDOB (the blend's
    start value): max over the window of |Δtau_comp| + |Δtau_ndob|.
    Both the allowance and the right to it come from the double REFERENCE only, never from
    the build under test (a target bug that raised a timer flag and shifted its torque would
    otherwise have earned its own error as tolerance): a timer-flag difference is a shift
    only where the reference itself turns that flag on or off within one cycle; elsewhere
    it counts as a foreign mismatch. Returns (allowance per cycle, cycles where the flags
    differ, cycles where they differ otherwise (never allowed)).
    """
    n = len(ref["flags"])
    diff = got["flags"] ^ ref["flags"]
    shifts = [int(k) for k in np.nonzero(diff)[0]]
    timer_ref = ref["flags"] & TIMER_FLAGS
    edges = np.nonzero(np.diff(timer_ref))[0] + 1  # cycles where the reference's timer
    near_edge = np.zeros(n, dtype=bool)  # flags change, and the cycle before and after
    for e in edges:
        near_edge[max(int(e) - 1, 0):int(e) + 2] = True
    foreign = [k for k in shifts if int(diff[k]) & ~TIMER_FLAGS or not near_edge[k]]
    allowance = np.zeros(n)
    step = np.zeros(n)
    d = sum(np.abs(np.diff(ref[f], axis=0)).max(axis=1) for f in ("tau_comp", "tau_ndob"))
    step[1:] = d
    blending = ((ref["flags"] | got["flags"]) & TIMER_FLAGS) != 0
    for k in shifts:
        if k in foreign:
            continue
        end = k
        while end + 1 < n and (blending[end + 1] or end < k + 1):
            end += 1
        lo = max(k - 1, 0)
        allowance[k:end + 1] = np.maximum(allowance[k:end + 1], step[lo:end + 2].max())
    return allowance, shifts, foreign


@dataclass
class Comparison:
    n: int
    max_abs_err: float
    max_rel_err: float  # max_k |dtau_k| / max_k |tau_k|
    max_ratio: float  # max_k |dtau_k| / bound_k
    worst_cycle: int
    bound_at_end: float
    host_float_max_abs: float  # x86 float vs double (informative)
    qemu_vs_host_float: float  # QEMU float vs x86 float
    status_mismatch: list[int]
    flag_mismatch: list[int]  # cycles whose flags differ (timer flags only: allowed)
    flag_foreign: list[int]  # cycles whose flags differ in other bits (never allowed)
    shift_allowance_max: float
    max_ratio_strict: float  # without the one-cycle timer allowance
    max_abs_err_outside: float  # cycles outside the timer-shift windows
    max_ratio_outside: float
    determinism_ok: bool
    stack: int
    seconds: float
    version: str


def compare(elf: Path, npz: Path, qemu: str, timeout: float) -> Comparison:
    rec = dict(np.load(npz))
    lib_d, lib_f = binding.load("double"), binding.load("float")
    cfg_d = ri.double_config(lib_d, lib_f)
    ref = ri.replay(lib_d, cfg_d, rec)
    det = all(np.array_equal(ref[k], rec[f"out_{k}"]) for k in ri.OUT_FIELDS) and \
        np.array_equal(ref["status"], rec["status"]) and np.array_equal(ref["flags"],
                                                                          rec["flags"])
    host_f = ri.replay(lib_f, ri.float_config(lib_f), rec)
    run = run_qemu(qemu, elf, timeout)
    got = run.outputs
    n = len(rec["sample_id"])
    if len(got["status"]) != n:
        raise RuntimeError(f"QEMU printed {len(got['status'])} cycles, expected {n}")
    err = np.abs(got["tau"] - ref["tau"]).max(axis=1)
    bound = error_bound(rec, ref, cfg_d)
    allowance, shifts, foreign = shift_allowance(got, ref)
    ratio = err / (bound + allowance)
    k = int(np.argmax(ratio))
    return Comparison(
        n=n,
        max_abs_err=float(err.max()),
        max_rel_err=float(err.max() / np.abs(ref["tau"]).max()),
        max_ratio=float(ratio.max()),
        worst_cycle=k,
        bound_at_end=float(bound[-1]),
        host_float_max_abs=float(np.abs(host_f["tau"] - ref["tau"]).max()),
        qemu_vs_host_float=float(np.abs(got["tau"] - host_f["tau"]).max()),
        status_mismatch=[int(i) for i in np.nonzero(got["status"] != ref["status"])[0]],
        flag_mismatch=shifts,
        flag_foreign=foreign,
        shift_allowance_max=float(allowance.max()),
        max_ratio_strict=float((err / bound).max()),
        max_abs_err_outside=float(err[allowance == 0].max()),
        max_ratio_outside=float((err / bound)[allowance == 0].max()),
        determinism_ok=bool(det),
        stack=run.stack,
        seconds=run.seconds,
        version=run.version,
    )


def summary(c: Comparison) -> str:
    return (f"QEMU {c.version}: {c.n} cycles in {c.seconds:.2f} s; outside the timer-shift "
            f"windows max |dtau| {c.max_abs_err_outside:.2e} N m, max err/bound "
            f"{c.max_ratio_outside:.3f}; overall max |dtau| {c.max_abs_err:.2e}"
            f" N m (relative to max|tau| {c.max_rel_err:.2e}); max err/bound {c.max_ratio:.3f}"
            f" (cycle {c.worst_cycle}; bound at the end {c.bound_at_end:.2e} N m); host x86 "
            f"float vs double {c.host_float_max_abs:.2e}, QEMU vs x86 float "
            f"{c.qemu_vs_host_float:.2e}; status mismatches {len(c.status_mismatch)}; timer "
            f"decisions one cycle apart at cycles {c.flag_mismatch} (allowance up to "
            f"{c.shift_allowance_max:.2e} N m; without it max err/bound "
            f"{c.max_ratio_strict:.1f}); other flag mismatches {len(c.flag_foreign)}; host "
            f"double replay reproduces the recording: "
            f"{c.determinism_ok}; measured stack of ph15_step {c.stack} B")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elf", type=Path, required=True)
    ap.add_argument("--npz", type=Path, required=True)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--budgets", type=Path, default=None)
    args = ap.parse_args()
    limit = 1.0
    stack_budget = None
    if args.budgets is not None:
        budgets = tomllib.loads(args.budgets.read_text())
        limit = float(budgets.get("qemu", {}).get("max_error_over_bound", 1.0))
        stack_budget = budgets.get("m4f", {}).get("stack_step")
    c = compare(args.elf, args.npz, args.qemu, args.timeout)
    sys.stdout.write(summary(c) + "\n")
    problems = []
    if c.max_ratio > limit:
        problems.append(f"error exceeds the bound at cycle {c.worst_cycle} "
                        f"(err/bound {c.max_ratio:.3f})")
    if c.status_mismatch:
        problems.append(f"status differs at cycles {c.status_mismatch[:10]}")
    if c.flag_foreign:
        problems.append(f"flags differ at cycles {c.flag_foreign[:10]}")
    if not c.determinism_ok:
        problems.append("the host double replay does not reproduce the recording")
    if stack_budget is not None and not 0 < c.stack <= int(stack_budget):
        # budgets.toml: stack_step is "also checked against the depth measured under QEMU"
        problems.append(f"measured stack of ph15_step {c.stack} B is not within the "
                        f"stack_step budget of {stack_budget} B")
    for p in problems:
        sys.stdout.write("QEMU COMPARISON FAILED: " + p + "\n")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
