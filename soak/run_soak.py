"""Driver of the closed-loop soak (soak/soak.c; reliability.md (b) row 20).

Builds ``build/soak/soak`` (soak/CMakeLists.txt: the runtime's static double library + the
simulated plant + the heap-call counter), runs the soak, derives the bounds, checks every
property and prints a summary; writes ``build/soak/summary.json``.

    python soak/run_soak.py --steps 10000000 --seed 1          # the 1e7 run (RESULTS.md)
    python soak/run_soak.py --steps 100000 --seed 1 --rate 3e-3  # the CI version

Properties (each is a row of the summary, with the measured value and its bound):

* **bounded torque**: |tau_i| <= tau_max_i on every cycle (all statuses);
  |tau_i(k) - tau_i(k-1)| <= dtau_max_i dt_eff (soak.c counts violations).
* **bounded observer**: with V_i = v_max_i + jump_margin_i / dt_min (no accepted sample
  moves faster: the jump check bounds every backward difference, and the velocity filter is
  a convex combination of them; a host qd is checked against v_max_i), the observer input
  u_i = (Shat qd)_i + ghat_i - Y_i qd_i - tau_i is bounded by
  B_u,i = max|ghat_i| + max sum_jk |Gamma_ijk| V_j V_k + Y_i V_i + tau_max_i
  (max over the plausible box; (Shat qd)_i = qd^T Gamma_i(q) qd), z is a convex combination
  of z0 = -Y qd0 and past u (ZOH factor a in (0, 1)), so
  |tau_NDOB,i| = |z_i + Y_i qd_i| <= B_u,i + Y_i V_i, and |tau_comp,i| (a convex blend of
  tau_NDOB values) obeys the same bound. The model maxima come from ``soak --bounds`` (grid
  h = 0.005 rad over (q2, q3), M/S/g being independent of q1, checked) inflated by 2 % (the
  terms are trigonometric polynomials of degree <= 2: the grid error is below 0.7 %).
* **velocity used** |qd_i| <= V_i; **q used** inside the plausible box
  [q_min - margin, q_max + margin]; the plant's q inside that box whenever the controller
  is running (no fault, no injection).
* **no NaN** in any ph15_output; **zero heap calls** in the loop (``--wrap`` counter; the
  init count >= 1 proves the counter is linked in); **every injection's outcome** as
  expected cycle by cycle; **no rejection or fault without an injection**; **every fault
  record** complete and unchanged until recovery (row 22); **RAMP** never grows |tau|.
* **replay**: the FNV-1a hash of the whole output stream is identical for two runs with
  the same seed and differs for another seed.
* **concurrent parameter update** (reliability.md (b) row 21, ``--param-writer``): a
  non-RT writer thread publishes configurations (gains, blend time, fault reaction; every
  50th attempt invalid and refused) through a ph15_update mailbox while the RT loop applies
  them at every cycle boundary. Every soak check above must hold in that run too; every
  taken set is bit-identical to the published one (no torn set) and versions strictly
  increase. The writer is asynchronous, so that run's hash is a function of the seed *and*
  of its apply schedule (cycle, version): the run logs the schedule, a single-threaded run
  replays it (``--param-replay``) and must give the same output hash bit for bit; the plain
  replay property (same seed, no writer) is kept as it was. ``--tsan`` adds the same
  writer run built with gcc ``-fsanitize=thread`` (build/soak-tsan): no report, and its
  schedule replayed by the -O2 build gives its hash.
* **cost**: callgrind on a slice of the normal path (no injection): instructions per
  ph15_step <= STEP_BUDGET_X_TRIG x the trig floor (sin + cos of q1..q3 in the same binary,
  bench/c/entry_trig.c). The budget is 10 x: a regression guard above the bench's spread
  (max 8.34 x: 3251 / 390 instructions, build/bench/runtime.json); issue #3's 3 x target
  is not met by the current step (about 8.5 x here) and stays an open performance item.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
BUILD = REPO / "build" / "soak"
EXE = BUILD / "soak"
SUMMARY = BUILD / "summary.json"
STEP_BUDGET_X_TRIG = 10.0
BOUND_MARGIN = 1.02  # grid-maximum inflation (see the module docstring)


def build(build_dir: Path = BUILD, extra: tuple[str, ...] = ()) -> Path:
    """Configure and build the soak (Release unless ``extra`` says otherwise)."""
    cfg = ["cmake", "-S", str(REPO / "soak"), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
           *extra]
    subprocess.run(cfg, check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(build_dir), "-j2"], check=True,
                   stdout=subprocess.DEVNULL)
    return build_dir / "soak"


def soak_args(steps: int, seed: int, rate: float, extra: tuple[str, ...] = ()) -> list[str]:
    return ["--steps", str(int(steps)), "--seed", str(int(seed)), "--rate", repr(float(rate)),
            "--quiet", *extra]


def run(steps: int, seed: int = 1, rate: float = 1e-3, extra: tuple[str, ...] = (),
        exe: Path = EXE, wrapper: tuple[str, ...] = ()) -> dict[str, Any]:
    """One soak run; returns its JSON summary (plus wall time and stderr)."""
    with tempfile.TemporaryDirectory() as td:
        out = Path(td) / "soak.json"
        cmd = [*wrapper, str(exe), *soak_args(steps, seed, rate, extra), "--json", str(out)]
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr[-4000:]}")
        d = json.loads(out.read_text())
    d["wall_s"] = wall
    d["stderr"] = p.stderr
    d["command"] = " ".join([str(exe.relative_to(REPO)) if exe.is_relative_to(REPO) else str(exe),
                             *soak_args(steps, seed, rate, extra)])
    return d


def bounds(exe: Path = EXE) -> dict[str, Any]:
    """The derived bounds (module docstring) from the model maxima of ``soak --bounds``."""
    p = subprocess.run([str(exe), "--bounds"], capture_output=True, text=True, check=True)
    m = json.loads(p.stdout)
    return m


def derive_bounds(model: dict[str, Any], s: dict[str, Any]) -> dict[str, list[float]]:
    V = [s["v_max"][i] + s["jump_margin"][i] / s["dt_min"] for i in range(3)]
    Y, tmax = s["ndob_Y"], s["tau_max"]
    g = [BOUND_MARGIN * x for x in model["g_max"]]
    sq = [BOUND_MARGIN * x for x in model["Sqd_max"]]
    b_u = [g[i] + sq[i] + Y[i] * V[i] + tmax[i] for i in range(3)]
    b_ndob = [b_u[i] + Y[i] * V[i] for i in range(3)]
    margin = s["q_plausible_margin"]
    return {
        "V": V,
        "tau_ndob": b_ndob,
        "observer_input": b_u,
        "q_box_min": [s["q_min"][i] - margin for i in range(3)],
        "q_box_max": [s["q_max"][i] + margin for i in range(3)],
    }


def callgrind_per_step(steps: int = 3000, seed: int = 1, exe: Path = EXE) -> dict[str, float]:
    """Instructions per ph15_step and per trig floor on the normal path (rate 0)."""
    out: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as td:
        for fn in ("ph15_step", "soak_trig_floor"):
            cg = Path(td) / f"callgrind.{fn}.out"
            js = Path(td) / f"{fn}.json"
            cmd = ["valgrind", "--tool=callgrind", f"--toggle-collect={fn}",
                   f"--callgrind-out-file={cg}", str(exe),
                   *soak_args(steps, seed, 0.0, ("--trig-floor",)), "--json", str(js)]
            subprocess.run(cmd, check=True, capture_output=True)
            m = re.search(r"^totals:\s+(\d+)", cg.read_text(), re.M)
            if m is None:
                raise RuntimeError(f"no totals line in {cg}")
            st = json.loads(js.read_text())["status"]
            if st["ok"] != steps:
                raise RuntimeError(f"callgrind slice not all on the normal path: {st}")
            out[fn] = int(m.group(1)) / steps
    out["ratio"] = out["ph15_step"] / out["soak_trig_floor"]
    out["budget"] = STEP_BUDGET_X_TRIG * out["soak_trig_floor"]
    out["steps"] = steps
    return out


SAN = "-fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow"


def sanitized(steps: int = 100_000, seed: int = 1, rate: float = 3e-3) -> dict[str, Any]:
    """The soak built with ASan + UBSan (float-divide-by-zero, float-cast-overflow named, no
    recovery) and LSan at exit (build/soak-san): any report fails the run."""
    flags = f"{SAN} -fno-sanitize-recover=all -fno-omit-frame-pointer"
    exe = build(REPO / "build" / "soak-san",
                (f"-DCMAKE_C_FLAGS={flags}", f"-DCMAKE_EXE_LINKER_FLAGS={flags}",
                 "-DCMAKE_BUILD_TYPE=Debug"))
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=1",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    with tempfile.TemporaryDirectory() as td:
        js = Path(td) / "s.json"
        p = subprocess.run([str(exe), *soak_args(steps, seed, rate), "--json", str(js)],
                           capture_output=True, text=True, env=env)
        ok = p.returncode == 0 and js.exists() and "runtime error" not in p.stderr
        d = json.loads(js.read_text()) if js.exists() else {}
    return {"steps": steps, "returncode": p.returncode, "ok": ok, "hash": d.get("hash"),
            "report": p.stderr[-2000:] if not ok else ""}


def param_update(steps: int, seed: int = 1, rate: float = 1e-3, period_us: float = 0.0,
                 exe: Path = EXE, writer_exe: Path | None = None,
                 env: dict[str, str] | None = None) -> dict[str, Any]:
    """Row 21: the soak with the parameter writer thread (``writer_exe``, default ``exe``),
    its apply schedule logged, then replayed single-threaded by ``exe``."""
    with tempfile.TemporaryDirectory() as td:
        log = Path(td) / "schedule.txt"
        wexe = writer_exe or exe
        cmd = [str(wexe), *soak_args(steps, seed, rate,
                                     ("--param-writer", repr(float(period_us)),
                                      "--param-log", str(log))), "--json", str(Path(td) / "w.json")]
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if p.returncode != 0 and "FATAL: ThreadSanitizer" in p.stderr and shutil.which("setarch"):
            # TSan cannot map its shadow memory under some kernels' high-entropy ASLR
            # ("unexpected memory mapping"): once more without ASLR, as
            # runtime/tests/run_tsan_stress.sh does
            t0 = time.perf_counter()
            p = subprocess.run(["setarch", platform.machine(), "-R", *cmd], capture_output=True,
                               text=True, env=env)
        wall = time.perf_counter() - t0
        ok_run = p.returncode == 0 and (Path(td) / "w.json").exists() and \
            "WARNING: ThreadSanitizer" not in p.stderr
        if not ok_run:
            return {"ok_run": False, "returncode": p.returncode, "report": p.stderr[-4000:]}
        w = json.loads((Path(td) / "w.json").read_text())
        w["wall_s"] = wall
        r = run(steps, seed, rate, extra=("--param-replay", str(log)), exe=exe)
    return {"ok_run": True, "returncode": p.returncode, "writer": w, "replay": r,
            "identical": w["hash"] == r["hash"] and w["plant_hash"] == r["plant_hash"],
            "report": ""}


def tsan_param_update(steps: int = 30_000, seed: int = 1, rate: float = 3e-3) -> dict[str, Any]:
    """The writer run under ThreadSanitizer (gcc -fsanitize=thread, build/soak-tsan; every
    object of the soak instrumented, the runtime included): no report; its schedule replayed
    by the -O2 build reproduces its hash."""
    flags = "-fsanitize=thread -fno-omit-frame-pointer"
    exe = build(REPO / "build" / "soak-tsan",
                (f"-DCMAKE_C_FLAGS={flags}", f"-DCMAKE_EXE_LINKER_FLAGS={flags}",
                 "-DCMAKE_BUILD_TYPE=Debug"))
    env = dict(os.environ, TSAN_OPTIONS="halt_on_error=1 exitcode=66")
    res = param_update(steps, seed, rate, 0.0, exe=EXE if EXE.exists() else exe,
                       writer_exe=exe, env=env)
    res["steps"] = steps
    return res


def param_rows(pu: dict[str, Any], model: dict[str, Any]) -> list[dict[str, Any]]:
    """The summary rows of one param_update() result."""
    rows: list[dict[str, Any]] = []
    if not pu["ok_run"]:
        return [{"property": "param writer: soak with the writer thread runs", "measured":
                 f"rc {pu['returncode']}", "bound": "rc 0", "ok": False}]
    w, r = pu["writer"], pu["replay"]
    u = w["param_update"]
    rows.append({"property": "param writer: published / applied / refused; torn, version and "
                             "ack regressions, errors, schedule dropped",
                 "measured": [u["published"], u["applied"], u["refused"], u["torn"],
                              u["version_regressions"], u["ack_regressions"],
                              u["writer_errors"] + u["apply_errors"], u["schedule_dropped"]],
                 "bound": "> 0, > 0, > 0; 0, 0, 0, 0, 0",
                 "ok": u["published"] > 0 and u["applied"] > 0 and u["refused"] > 0
                 and u["torn"] == 0 and u["version_regressions"] == 0
                 and u["ack_regressions"] == 0 and u["writer_errors"] == 0
                 and u["apply_errors"] == 0 and u["schedule_dropped"] == 0
                 and u["acknowledged"] == u["last_version"]})
    failed = [c["property"] for c in checks(w, derive_bounds(model, w)) if not c["ok"]]
    rows.append({"property": "param writer: every soak check holds with the writer",
                 "measured": failed, "bound": [], "ok": not failed})
    ru = r["param_update"]
    rows.append({"property": "param writer: threaded run = single-threaded replay of its "
                             "apply schedule (hash)",
                 "measured": [w["hash"], r["hash"], ru["schedule_used"]],
                 "bound": f"equal, {u['schedule_len']} entries used",
                 "ok": pu["identical"] and ru["schedule_used"] == u["schedule_len"]
                 and ru["replay_errors"] == 0 and ru["torn"] == 0})
    return rows


_HEAP = re.compile(r"total heap usage: ([\d,]+) allocs, ([\d,]+) frees")
_ERRS = re.compile(r"ERROR SUMMARY: (\d+) errors")


def memcheck(steps: tuple[int, ...] = (2000, 10000), seed: int = 1, rate: float = 3e-3,
             exe: Path = EXE) -> dict[str, Any]:
    """Valgrind memcheck of short runs with injections: heap allocations (libc's included)
    must not grow with the number of steps, and there must be no memcheck error."""
    runs = []
    for n in steps:
        cmd = ["valgrind", "--leak-check=full", "--error-exitcode=9", str(exe),
               *soak_args(n, seed, rate), "--json", os.devnull]
        p = subprocess.run(cmd, capture_output=True, text=True)
        h, e = _HEAP.search(p.stderr), _ERRS.search(p.stderr)
        if h is None or e is None:
            raise RuntimeError(f"memcheck output not understood:\n{p.stderr[-2000:]}")
        runs.append({"steps": n, "allocs": int(h.group(1).replace(",", "")),
                     "frees": int(h.group(2).replace(",", "")), "errors": int(e.group(1)),
                     "returncode": p.returncode})
    return {"runs": runs, "flat": len({r["allocs"] for r in runs}) == 1,
            "errors": sum(r["errors"] for r in runs)}


def checks(s: dict[str, Any], b: dict[str, list[float]]) -> list[dict[str, Any]]:
    """(property, measured, bound, ok) of one summary against the derived bounds."""
    rows: list[dict[str, Any]] = []

    def row(name: str, measured: Any, bound: Any, ok: bool) -> None:
        rows.append({"property": name, "measured": measured, "bound": bound, "ok": bool(ok)})

    c = s["checks"]
    row("|tau_i| <= tau_max_i (max |tau|)", s["max_abs_tau"], s["tau_max"],
        c["tau_limit_violations"] == 0
        and all(s["max_abs_tau"][i] <= s["tau_max"][i] for i in range(3)))
    # the thermal foldback's invariant (ph15_safety.c), with one 1 ms interval of stall
    # heating as slack (0.02 K with the defaults): the modelled winding stays at its limit
    row("modelled winding <= thermal_max_c (+0.05 K), cycles with THERMAL",
        [round(s["max_T_winding"], 3), s["flags_ok_cycles"]["thermal"]],
        s["thermal_max_c"] + 0.05, s["max_T_winding"] <= s["thermal_max_c"] + 0.05)
    row("tau_limit = foldback of T_winding, |tau| within it or walking down (violations)",
        c["foldback_violations"], 0, c["foldback_violations"] == 0)
    row("|dtau| <= dtau_max dt_eff (violations)", c["rate_violations"], 0,
        c["rate_violations"] == 0)
    row("rejected sample holds tau bit for bit (violations)", c["reject_hold_violations"], 0,
        c["reject_hold_violations"] == 0)
    row("RAMP: |tau_i| never grows (violations)", c["ramp_violations"], 0,
        c["ramp_violations"] == 0)
    row("|tau_NDOB,i| <= B_ndob,i", s["max_abs_tau_ndob"], b["tau_ndob"],
        all(s["max_abs_tau_ndob"][i] <= b["tau_ndob"][i] for i in range(3)))
    row("|tau_comp,i| <= B_ndob,i", s["max_abs_tau_comp"], b["tau_ndob"],
        all(s["max_abs_tau_comp"][i] <= b["tau_ndob"][i] for i in range(3)))
    row("|qd_used,i| <= V_i", s["max_abs_qd_used"], b["V"],
        all(s["max_abs_qd_used"][i] <= b["V"][i] for i in range(3)))
    row("q used inside the plausible box", [s["used_q_min"], s["used_q_max"]],
        [b["q_box_min"], b["q_box_max"]],
        all(b["q_box_min"][i] <= s["used_q_min"][i] and s["used_q_max"][i] <= b["q_box_max"][i]
            for i in range(3)))
    row("plant q inside the plausible box while controlled",
        [s["controlled_q_true_min"], s["controlled_q_true_max"]],
        [b["q_box_min"], b["q_box_max"]],
        all(b["q_box_min"][i] <= s["controlled_q_true_min"][i]
            and s["controlled_q_true_max"][i] <= b["q_box_max"][i] for i in range(3)))
    row("non-finite outputs", c["nonfinite_outputs"], 0, c["nonfinite_outputs"] == 0)
    row("heap calls after init (init calls >= 1)", [s["allocs_loop"], s["allocs_init"]],
        [0, ">= 1"], s["allocs_loop"] == 0 and s["frees_loop"] == 0 and s["allocs_init"] >= 1)
    wrong = {k: v["wrong"] for k, v in s["injections"].items() if v["wrong"]}
    row("injection outcomes as expected (wrong cycles by type)", wrong, {}, not wrong)
    row("rejections / faults without an injection",
        [c["spurious_rejects"], c["spurious_faults"]], [0, 0],
        c["spurious_rejects"] == 0 and c["spurious_faults"] == 0)
    row("latched fault sticky until reset (violations)", c["fault_not_sticky"], 0,
        c["fault_not_sticky"] == 0)
    r = s["records"]
    n_faults = sum(s["faults_by_cause"].values())
    row("fault records complete (checked, mismatched, changed, dropped)",
        [r["checked"], r["mismatched"], r["changed_before_recovery"], r["dropped"]],
        [n_faults, 0, 0, 0],
        r["checked"] == n_faults and r["mismatched"] == 0 and r["changed_before_recovery"] == 0
        and r["dropped"] == 0)
    missing = [k for k, v in s["injections"].items() if v["count"] == 0]
    row("every injection type exercised", missing, [], not missing)
    return rows


def summarize(steps: int, seed: int, rate: float, *, replay: bool = True,
              cost: bool = True, memory: bool = True, exe: Path = EXE,
              param_writer: float | None = None) -> dict[str, Any]:
    """Run the soak (twice for the replay, in parallel; plus a run with another seed) and
    everything else; return the summary dict."""
    seeds = [seed, seed] if replay else [seed]
    if replay:
        seeds.append(seed + 1)
    with ThreadPoolExecutor(max_workers=2) as ex:
        res = list(ex.map(lambda sd: run(steps, sd, rate, exe=exe), seeds))
    main = res[0]
    model = bounds(exe)
    b = derive_bounds(model, main)
    rows = checks(main, b)
    out: dict[str, Any] = {"summary": {k: v for k, v in main.items() if k != "stderr"},
                           "model_maxima": model, "bounds": b}
    if replay:
        same = res[0]["hash"] == res[1]["hash"] and res[0]["plant_hash"] == res[1]["plant_hash"]
        differs = res[2]["hash"] != res[0]["hash"]
        out["replay"] = {"hash_a": res[0]["hash"], "hash_b": res[1]["hash"],
                         "hash_other_seed": res[2]["hash"], "identical": same,
                         "other_seed_differs": differs}
        rows.append({"property": "bit-identical replay (same seed; other seed differs)",
                     "measured": [res[0]["hash"], res[1]["hash"], res[2]["hash"]],
                     "bound": "a == b != other", "ok": same and differs})
    if param_writer is not None:
        pu = param_update(steps, seed, rate, param_writer, exe=exe)
        out["param_update"] = {k: v for k, v in pu.items() if k not in ("writer", "replay")}
        if pu["ok_run"]:
            out["param_update"]["writer_summary"] = pu["writer"]["param_update"]
            out["param_update"]["hashes"] = [pu["writer"]["hash"], pu["replay"]["hash"]]
            out["param_update"]["wall_s"] = pu["writer"]["wall_s"]
        rows += param_rows(pu, model)
    if cost:
        cg = callgrind_per_step()
        out["callgrind"] = cg
        rows.append({"property": f"instructions per step <= {STEP_BUDGET_X_TRIG:g} x trig floor",
                     "measured": round(cg["ph15_step"], 1), "bound": round(cg["budget"], 1),
                     "ok": cg["ph15_step"] <= cg["budget"]})
    if memory:
        mc = memcheck()
        out["memcheck"] = mc
        rows.append({"property": "valgrind memcheck: heap flat in steps, 0 errors",
                     "measured": [[r["steps"], r["allocs"]] for r in mc["runs"]] + [mc["errors"]],
                     "bound": "equal allocs, 0 errors", "ok": mc["flat"] and mc["errors"] == 0})
    out["checks"] = rows
    out["ok"] = all(r["ok"] for r in rows)
    return out


def report(res: dict[str, Any]) -> str:
    s = res["summary"]
    lines = [
        f"command: {s['command']}",
        f"steps {s['steps']}, simulated {s['simulated_time_s']:.1f} s "
        f"({s['simulated_time_s'] / 3600:.2f} h), wall {s['wall_s']:.1f} s",
        f"status: {s['status']}; recoveries {s['recoveries']} "
        f"(RAMP {s['ramp_recoveries']}, HOLD {s['hold_recoveries']})",
        "faults by cause: " + ", ".join(f"{k} {v}" for k, v in s["faults_by_cause"].items() if v),
        "rejects by cause: " + ", ".join(f"{k} {v}" for k, v in s["rejects_by_cause"].items() if v),
        "injections (count / latched / detect cycles / latch index):",
    ]
    for k, v in s["injections"].items():
        extra = f" outcomes {v['outcomes']}" if "outcomes" in v else ""
        lines.append(f"  row {v['row']:>2} {k:<26} {v['count']:>6} {v['latched']:>6} "
                     f"{v['detect_cycles']} {v['latch_index']}{extra}")
    lines.append("checks:")
    for r in res["checks"]:
        lines.append(f"  [{'ok' if r['ok'] else 'FAIL'}] {r['property']}: {r['measured']} "
                     f"(bound {r['bound']})")
    if "param_update" in res and "writer_summary" in res["param_update"]:
        u = res["param_update"]["writer_summary"]
        lines.append(f"param writer: {u['published']} sets published, {u['applied']} applied "
                     f"({u['applied_in_fault']} during a fault), {u['refused']} refused, "
                     f"max version gap {u['max_version_gap']}, torn {u['torn']}")
    if "callgrind" in res:
        cg = res["callgrind"]
        lines.append(f"callgrind: {cg['ph15_step']:.1f} instr/step, trig floor "
                     f"{cg['soak_trig_floor']:.1f}, ratio {cg['ratio']:.2f} "
                     f"(budget {STEP_BUDGET_X_TRIG:g} x)")
    lines.append("PASS" if res["ok"] else "FAIL")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=float, default=1e5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rate", type=float, default=1e-3)
    ap.add_argument("--no-build", action="store_true")
    ap.add_argument("--no-cost", action="store_true", help="skip the callgrind slice")
    ap.add_argument("--no-memcheck", action="store_true", help="skip valgrind memcheck")
    ap.add_argument("--sanitize", type=float, default=0, metavar="STEPS",
                    help="also run STEPS cycles of an ASan+UBSan+LSan build (build/soak-san)")
    ap.add_argument("--param-writer", type=float, default=None, metavar="US",
                    help="also run the soak with a parameter writer thread publishing every US "
                         "microseconds (0: as fast as it can) and replay its apply schedule")
    ap.add_argument("--tsan", type=float, default=0, metavar="STEPS",
                    help="also run STEPS cycles with the writer under ThreadSanitizer "
                         "(build/soak-tsan)")
    ap.add_argument("--out", type=Path, default=SUMMARY)
    a = ap.parse_args(argv)
    if not a.no_build:
        build()
    res = summarize(int(a.steps), a.seed, a.rate, cost=not a.no_cost, memory=not a.no_memcheck,
                    param_writer=a.param_writer)
    if a.tsan:
        ts = tsan_param_update(int(a.tsan), a.seed, a.rate)
        res["tsan_param_update"] = {k: v for k, v in ts.items() if k not in ("writer", "replay")}
        ok = ts["ok_run"] and ts["identical"]
        res["checks"].append({"property": "ThreadSanitizer soak with the param writer: no report, "
                                          "replay identical",
                              "measured": f"rc {ts['returncode']}, identical "
                                          f"{ts.get('identical')}",
                              "bound": "rc 0, identical", "ok": ok})
        res["ok"] = res["ok"] and ok
    if a.sanitize:
        san = sanitized(int(a.sanitize), a.seed, a.rate)
        res["sanitized"] = san
        res["checks"].append({"property": "ASan + UBSan + LSan soak: no report",
                              "measured": f"rc {san['returncode']}, hash {san['hash']}",
                              "bound": "rc 0", "ok": san["ok"]})
        res["ok"] = res["ok"] and san["ok"]
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(res, indent=1) + "\n")
    sys.stdout.write(report(res) + "\n")
    return 0 if res["ok"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
