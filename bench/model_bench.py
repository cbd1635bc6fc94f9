"""Model benchmark: pipeline times and the cost of the generated C model (issue #2).

Figures (all as ratios against baselines measured in the same run):

1. ``make derive`` and ``make verify`` wall clock (subprocesses, unpinned, as ``make`` runs
   them) against their budgets (derive <= 20 s, verify <= 120 s).
2. The generated C model, built with the firmware flags (``gcc -O2``, strict IEEE: no
   ``-ffast-math`` anywhere) from bench/c/*.c + generated/ph15_gen{,f}.c into build/bench/,
   timed with the harness method of perf_anchors.md §4 (one ``double f(int k, double dep)``
   per translation unit, no LTO, 1024 precomputed input sets cycled through, throughput
   mode summing the results; warm-up, then ``calls`` timed calls; rounds interleaved
   round-robin over several processes pinned with ``taskset``; medians), and counted with
   callgrind (instructions per call = (Ir(N=3000) - Ir(N=1000)) / 2000 of each entry's
   inclusive cost, which cancels one-time costs). Entries: the fused ``dynamics(q, qd, pi)``,
   ``dynamics_p(q, qd, p)``, the six per-term functions (timed alone and back to back), the
   trigonometric floor (sin and cos of q1, q2, q3 through libm), their float variants and
   the harness overhead.
3. CasADi's Python evaluation of the same ``dynamics`` Function (numpy arguments), and its
   ``Function.buffer()`` fast path (perf_anchors.md §5.6).

Target (issue #2): fused dynamics <= 2.5 x the trigonometric floor. The run also records the
diagnostics needed to explain a miss: the libm calls the compiler left in the fused function
(static call sites from objdump, calls per evaluation from callgrind) and the CasADi op mix.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
C_DIR = Path(__file__).resolve().parent / "c"
GENERATED = REPO / "generated"
DEFAULT_OUT = REPO / "build" / "bench"

DERIVE_BUDGET_S = 20.0
VERIFY_BUDGET_S = 120.0
TRIG_TARGET = 2.5  # fused dynamics / trig floor (issue #2)

#: Firmware flags (the same strictness as derive/cmodel.py, without -fPIC). No -ffast-math.
CFLAGS: tuple[str, ...] = (
    "-std=c99",
    "-O2",
    "-Wall",
    "-Wextra",
    "-Wpedantic",
    "-Wdouble-promotion",
    "-Werror",
)
GENERATED_SOURCES = ("ph15_gen.c", "ph15_genf.c")
PARAM_SET = "cavusoglu2002"  # values do not change the cost: the code has no data branches
N_SETS = 1024  # must equal BENCH_NSETS in bench/c/bench.h
INPUT_SEED = 20240202
QD_RANGE = 2.0  # rad/s

SEPARATE_TERMS = ("fk", "jac", "jacdot", "mass", "coriolis", "gravity")
LATENCY_ENTRIES = ("noop", "trig", "dynamics", "trigf", "dynamicsf")

#: Reference figures transcribed from perf_anchors.md §5.3 (their machine: AMD EPYC, Zen 4).
ANCHORS = {
    "noop": {"ns": 3.3, "ir": 8},
    "trig": {"ns": 30.5, "ir": 372},
    "trigf": {"ns": 12.2, "ir": 138},
}

ENTRY_LABELS = {
    "noop": "harness overhead (no-op entry)",
    "trig": "trig floor: sin+cos of q1,q2,q3 (libm)",
    "lump": "lump(p) -> pi",
    "dynamics": "dynamics(q,qd,pi) fused",
    "dynamics_p": "dynamics_p(q,qd,p)",
    "fk": "fk(q,p)",
    "jac": "jac(q,p)",
    "jacdot": "jacdot(q,qd,p)",
    "mass": "mass(q,p)",
    "coriolis": "coriolis(q,qd,p)",
    "gravity": "gravity(q,p)",
    "separate": "six per-term calls back to back",
    "trigf": "trig floor float: sinf+cosf",
    "dynamicsf": "float dynamics(q,qd,pi) fused",
    "dynamics_pf": "float dynamics_p(q,qd,p)",
}
DOUBLE_ROWS = (
    "noop",
    "trig",
    "dynamics",
    "dynamics_p",
    "lump",
    *SEPARATE_TERMS,
    "separate",
)
FLOAT_ROWS = ("trigf", "dynamicsf", "dynamics_pf")
FLOAT_ENTRIES = frozenset(FLOAT_ROWS)

_LIBM_TRIG = re.compile(r"^(?:__)?(sin|cos|sincos)(f)?(?:_\w+)?$")


# --------------------------------------------------------------------------------------
# small helpers


@dataclass(frozen=True)
class Config:
    rounds: int
    procs: int
    calls: int
    slices: int
    warmup: int
    derive_runs: int
    py_rounds: int
    py_calls: int
    py_buffer_calls: int
    callgrind: bool
    skip_what_if: bool
    skip_derive: bool
    skip_verify: bool
    cpu: int | None
    out: Path
    cc: str


def log(msg: str) -> None:
    print(f"[bench] {msg}", file=sys.stderr, flush=True)


def median(xs: Iterable[float]) -> float:
    return float(statistics.median(list(xs)))


@dataclass
class Stat:
    """Median and range of a list of per-round values."""

    values: list[float] = field(default_factory=list)

    @property
    def median(self) -> float:
        return median(self.values)

    def as_dict(self) -> dict[str, Any]:
        return {
            "median": self.median,
            "min": min(self.values),
            "max": max(self.values),
            "n": len(self.values),
        }


def repo_relative(path: Path) -> str:
    """``path`` relative to the repository when it is inside it (``--out`` may be outside)."""
    try:
        return str(path.relative_to(REPO))
    except ValueError:
        return str(path)


def python_env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO) + (os.pathsep + env["PYTHONPATH"] if "PYTHONPATH" in env else "")
    return env


def pin_prefix(cpu: int | None) -> list[str]:
    if cpu is None or shutil.which("taskset") is None:
        return []
    return ["taskset", "-c", str(cpu)]


def choose_cpu(requested: int | None, no_pin: bool) -> int | None:
    if no_pin or shutil.which("taskset") is None:
        return None
    allowed = os.sched_getaffinity(0)
    if requested is not None:
        return requested if requested in allowed else None
    return 1 if 1 in allowed else None


def tool_version(cmd: Sequence[str]) -> str:
    try:
        out = subprocess.run(list(cmd), capture_output=True, text=True, check=False)
    except OSError:
        return "unavailable"
    text = (out.stdout or out.stderr).strip().splitlines()
    return text[0] if text else "unknown"


def machine_info(cfg: Config) -> dict[str, Any]:
    model = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import casadi  # local: heavy import

    return {
        "cpu": model,
        "nproc": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "casadi": casadi.__version__,
        "numpy": np.__version__,
        "cc": tool_version([cfg.cc, "--version"]),
        "valgrind": tool_version(["valgrind", "--version"]),
        "loadavg_start": list(os.getloadavg()),
    }


# --------------------------------------------------------------------------------------
# 1. pipeline: make derive / make verify


def time_derive(runs: int) -> dict[str, Any]:
    times: list[float] = []
    n_files = None
    for _ in range(runs):
        with tempfile.TemporaryDirectory(prefix="ph15-bench-derive-") as tmp:
            cmd = [sys.executable, "-m", "derive", "generate", "--out", str(Path(tmp) / "out")]
            t0 = time.perf_counter()
            proc = subprocess.run(
                cmd, cwd=REPO, env=python_env(), capture_output=True, text=True, check=False
            )
            dt = time.perf_counter() - t0
            if proc.returncode != 0:
                return {"ok": False, "error": (proc.stderr or proc.stdout)[-2000:]}
            n_files = len(list((Path(tmp) / "out").iterdir()))
        times.append(dt)
    s = median(times)
    return {
        "ok": True,
        "command": "python -m derive generate --out <tmp>",
        "runs_s": times,
        "median_s": s,
        "files": n_files,
        "budget_s": DERIVE_BUDGET_S,
        "fraction_of_budget": s / DERIVE_BUDGET_S,
        "met": s <= DERIVE_BUDGET_S,
    }


_PYTEST_COUNT = re.compile(
    r"(\d+) (passed|failed|skipped|errors?|xfailed|xpassed|deselected|warnings?)"
)


def time_verify() -> dict[str, Any]:
    cmd = [sys.executable, "-m", "pytest", "verify", "-q", "-p", "no:cacheprovider"]
    t0 = time.perf_counter()
    proc = subprocess.run(
        cmd, cwd=REPO, env=python_env(), capture_output=True, text=True, check=False
    )
    dt = time.perf_counter() - t0
    summary = ""
    for line in reversed(proc.stdout.splitlines()):
        if re.search(r"\bin [\d.]+s\b", line) and _PYTEST_COUNT.search(line):
            summary = line.strip("= ").strip()
            break
    counts: dict[str, int] = {}
    for n, kind in _PYTEST_COUNT.findall(summary):
        kind = {"error": "errors", "warning": "warnings"}.get(kind, kind)
        counts[kind] = counts.get(kind, 0) + int(n)
    tests = sum(v for k, v in counts.items() if k not in ("warnings", "deselected"))
    return {
        "ok": proc.returncode == 0,
        "returncode": proc.returncode,
        "command": " ".join(["python", *cmd[1:]]),
        "wall_s": dt,
        "tests": tests,
        "counts": counts,
        "summary": summary,
        "budget_s": VERIFY_BUDGET_S,
        "fraction_of_budget": dt / VERIFY_BUDGET_S,
        "met": dt <= VERIFY_BUDGET_S,
    }


# --------------------------------------------------------------------------------------
# 2. the C harness


def build_harness(cfg: Config) -> tuple[Path, list[str]]:
    """Compile every TU separately (no LTO) with the firmware flags; link build/bench/."""
    assert not any("fast-math" in f for f in CFLAGS)
    obj_dir = cfg.out / "obj"
    obj_dir.mkdir(parents=True, exist_ok=True)
    sources = sorted(C_DIR.glob("*.c")) + [GENERATED / s for s in GENERATED_SOURCES]
    includes = ["-I", str(C_DIR), "-I", str(GENERATED)]

    def compile_one(src: Path) -> tuple[Path, list[str]]:
        obj = obj_dir / (src.stem + ".o")
        cmd = [cfg.cc, *CFLAGS, *includes, "-c", str(src), "-o", str(obj)]
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            raise RuntimeError(f"compile failed: {' '.join(cmd)}\n{proc.stderr}")
        return obj, cmd

    with ThreadPoolExecutor(max_workers=max(1, min(2, os.cpu_count() or 1))) as pool:
        results = list(pool.map(compile_one, sources))
    exe = cfg.out / "ph15_bench"
    link = [cfg.cc, "-O2", "-o", str(exe), *[str(o) for o, _ in results], "-lm"]
    proc = subprocess.run(link, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise RuntimeError(f"link failed: {' '.join(link)}\n{proc.stderr}")
    shown = [" ".join(cmd).replace(str(REPO) + "/", "") for _, cmd in results]
    return exe, [*shown, " ".join(link).replace(str(REPO) + "/", "")]


def write_inputs(path: Path) -> dict[str, Any]:
    """1024 states q in the device's joint box and coupling limits, qd in [-2, 2]; then p."""
    from derive import params  # local: heavy import

    robot = params.load_robot(params.DEFAULT_ROBOT_FILE)
    dev = robot.device
    lo, hi = np.array(dev.joint_lower), np.array(dev.joint_upper)
    rng = np.random.default_rng(INPUT_SEED)
    qs: list[np.ndarray] = []
    while len(qs) < N_SETS:
        q = rng.uniform(lo, hi)
        if dev.coupling_lower <= q[2] - q[1] <= dev.coupling_upper:
            qs.append(q)
    q_arr = np.array(qs)
    qd_arr = rng.uniform(-QD_RANGE, QD_RANGE, size=(N_SETS, 3))
    p = np.array(params.parameter_vector(robot.sets[PARAM_SET], dev), dtype=float)
    blob = np.concatenate([np.hstack([q_arr, qd_arr]).ravel(), p]).astype("<f8")
    path.parent.mkdir(parents=True, exist_ok=True)
    blob.tofile(path)
    return {"q": q_arr, "qd": qd_arr, "p": p, "param_set": PARAM_SET, "seed": INPUT_SEED}


def run_timing(
    exe: Path,
    inputs: Path,
    cfg: Config,
    *,
    mode: str,
    entries: Sequence[str] | None,
    procs: int,
    mean: dict[tuple[int, int], dict[str, float]] | None = None,
) -> dict[tuple[int, int], dict[str, float]]:
    """{(process, round): {entry: ns per call (median over the round's slices)}}.

    ``mean``, when given, receives the plain mean over all calls of each round as well.
    """
    rounds: dict[tuple[int, int], dict[str, float]] = {}
    for proc_i in range(procs):
        cmd = [
            *pin_prefix(cfg.cpu),
            str(exe),
            "-i",
            str(inputs),
            "-n",
            str(cfg.calls),
            "-w",
            str(cfg.warmup),
            "-r",
            str(cfg.rounds),
            "-s",
            str(cfg.slices),
            "-m",
            mode,
        ]
        if entries:
            cmd += ["-e", ",".join(entries)]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            parts = line.split()
            if parts and parts[0] == "ns":
                key = (proc_i, int(parts[1]))
                rounds.setdefault(key, {})[parts[2]] = float(parts[3])
                if mean is not None:
                    mean.setdefault(key, {})[parts[2]] = float(parts[4])
    return rounds


def per_round(
    rounds: dict[tuple[int, int], dict[str, float]], fn: Callable[[dict[str, float]], float]
) -> Stat:
    return Stat([fn(r) for r in rounds.values()])


# ---- callgrind


@dataclass(frozen=True)
class CallgrindProfile:
    inclusive: dict[str, int]  # function name -> inclusive Ir
    calls: dict[str, dict[str, int]]  # caller -> {callee: calls}


_CG_LINE = re.compile(r"^\s*([\d,]+)\s+\([^)]*\)\s+([*>]?)\s*(.*?)\s*$")


def _cg_name(text: str) -> str:
    """'./x/s_sin.c:__sin_fma (6,000x) [/lib/libm.so.6]' -> '__sin_fma'."""
    text = re.sub(r"\s*\[[^\]]*\]\s*$", "", text)
    text = re.sub(r"\s*\([\d,]+x\)\s*$", "", text)
    return text.rsplit(":", 1)[-1].strip()


def parse_callgrind(path: Path) -> CallgrindProfile:
    out = subprocess.run(
        ["callgrind_annotate", "--inclusive=yes", "--tree=calling", "--threshold=100", str(path)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    inclusive: dict[str, int] = {}
    calls: dict[str, dict[str, int]] = {}
    caller = None
    for line in out.splitlines():
        m = _CG_LINE.match(line)
        if not m:
            continue
        ir, mark, rest = int(m.group(1).replace(",", "")), m.group(2), m.group(3)
        if mark == "*":
            caller = _cg_name(rest)
            inclusive[caller] = max(inclusive.get(caller, 0), ir)
        elif mark == ">" and caller is not None:
            cnt = re.search(r"\(([\d,]+)x\)", rest)
            callee = _cg_name(rest)
            if cnt:
                d = calls.setdefault(caller, {})
                d[callee] = d.get(callee, 0) + int(cnt.group(1).replace(",", ""))
    return CallgrindProfile(inclusive, calls)


def run_callgrind(
    exe: Path, inputs: Path, out_file: Path, n: int, entries: Sequence[str] | None = None
) -> CallgrindProfile:
    cmd = [
        "valgrind",
        "--tool=callgrind",
        f"--callgrind-out-file={out_file}",
        str(exe),
        "-i",
        str(inputs),
        "-r",
        "1",
        "-w",
        "0",
        "-s",
        "1",
        "-n",
        str(n),
    ]
    if entries:
        cmd += ["-e", ",".join(entries)]
    subprocess.run(cmd, capture_output=True, text=True, check=True)
    return parse_callgrind(out_file)


def libm_calls(profile: CallgrindProfile) -> dict[str, int]:
    """Calls of libm sin/cos/sincos(f) in a run, by base name (ld.so callers skipped)."""
    counts: dict[str, int] = {}
    for caller, callees in profile.calls.items():
        if caller.startswith("_dl_") or _LIBM_TRIG.match(caller):
            continue
        for callee, n in callees.items():
            m = _LIBM_TRIG.match(callee)
            if m:
                name = m.group(1) + (m.group(2) or "")
                counts[name] = counts.get(name, 0) + n
    return counts


def instruction_counts(exe: Path, inputs: Path, cfg: Config, entries: Sequence[str]) -> dict:
    lo, hi = 1000, 3000
    prof = {n: run_callgrind(exe, inputs, cfg.out / f"callgrind.N{n}.out", n) for n in (lo, hi)}
    per_call = {}
    for e in entries:
        fn = f"bench_{e}"
        a, b = prof[lo].inclusive.get(fn), prof[hi].inclusive.get(fn)
        if a is not None and b is not None:
            per_call[e] = (b - a) / (hi - lo)
    # libm calls per evaluation of the fused functions (one entry per run: exclusive)
    libm: dict[str, dict[str, float]] = {}
    for e in ("trig", "dynamics", "trigf", "dynamicsf"):
        p = run_callgrind(exe, inputs, cfg.out / f"callgrind.{e}.out", lo, [e])
        libm[e] = {k: v / lo for k, v in sorted(libm_calls(p).items())}
    return {"ir_per_call": per_call, "libm_calls_per_call": libm, "n": [lo, hi]}


# ---- static analysis of the binary


def static_libm_sites(exe: Path, roots: Sequence[str]) -> dict[str, dict[str, int]]:
    """libm trig call sites reachable from each root function (objdump call graph)."""
    graph = _objdump_calls(exe, relocations=False)
    result: dict[str, dict[str, int]] = {}
    for root in roots:
        seen: set[str] = set()
        stack = [root]
        callees: list[str] = []
        while stack:
            f = stack.pop()
            if f in seen or f not in graph:
                continue
            seen.add(f)
            for callee in graph[f]:
                callees.append(callee)
                if callee in graph and "@" not in callee:
                    stack.append(callee)
        result[root] = _trig_sites(callees)
    return result


def _objdump_calls(path: Path, relocations: bool) -> dict[str, list[str]]:
    """{function: [called symbols]} from ``objdump -d`` (``-r``: relocations, for .o files)."""
    cmd = ["objdump", "-d", "--no-show-raw-insn", *(["-r"] if relocations else []), str(path)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    graph: dict[str, list[str]] = {}
    fn = None
    for line in out.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
        if m:
            fn = m.group(1)
            graph[fn] = []
            continue
        if fn is None:
            continue
        m = (
            re.search(r"R_X86_64_PLT32\s+([\w.@]+?)(?:-0x[0-9a-f]+)?$", line)
            if relocations
            else re.search(r"\b(?:call|jmp)\s+[0-9a-f]+ <([^>+]+)>", line)
        )
        if m:
            graph[fn].append(m.group(1))
    return graph


def _trig_sites(callees: Iterable[str]) -> dict[str, int]:
    sites: dict[str, int] = {}
    for callee in callees:
        base = callee.split("@", 1)[0]
        if _LIBM_TRIG.match(base):
            sites[base] = sites.get(base, 0) + 1
    return dict(sorted(sites.items()))


def dynamics_source(prefix: str, source: Path | None = None) -> dict[str, Any]:
    """The CasADi kernel behind <prefix>_dynamics in the generated C, and its guards."""
    text = (source or GENERATED / f"{prefix}.c").read_text()
    m = re.search(
        rf"/\* {prefix}_dynamics:\(.*?\*/\nstatic int casadi_f(\d+)\(.*?\n}}\n", text, re.S
    )
    if not m:
        return {}
    body = m.group(0)
    return {
        "kernel": f"{prefix}_f{m.group(1)}",
        "guarded_output_stores": len(re.findall(r"if \(res\[\d+\]!=0\)", body)),
        "guarded_input_reads": len(re.findall(r"arg\[\d+\]\? arg", body)),
        "sin_in_source": len(re.findall(r"\bsinf?\(", body)),
        "cos_in_source": len(re.findall(r"\bcosf?\(", body)),
    }


def object_dynamics_sites(obj: Path, prefix: str, kernel: str) -> dict[str, int]:
    """libm trig call sites in the fused dynamics code of one compiled generated object."""
    graph = _objdump_calls(obj, relocations=True)
    roots = {f"{prefix}_dynamics", f"{prefix}_dynamics_eval"}
    callees = [
        c
        for fn, cs in graph.items()
        if fn in roots or fn == kernel or fn.startswith(kernel + ".")
        for c in cs
    ]
    return _trig_sites(callees)


_GUARDED_READ = re.compile(r"arg\[(\d+)\]\? (arg\[\1\]\[\d+\]) : 0")

#: Control experiments on the sin/cos merging (not the firmware build; for the diagnosis).
WHAT_IF: dict[str, tuple[tuple[str, ...], bool]] = {
    "-O2 -fno-thread-jumps": (("-fno-thread-jumps",), False),
    "inputs read without per-element NULL test": ((), True),
}


def what_if(cfg: Config, inputs: Path) -> dict[str, Any]:
    """Rebuild the generated model two ways that let GCC merge sin/cos into sincos; time it."""
    base_objs = [cfg.out / "obj" / (s.stem + ".o") for s in sorted(C_DIR.glob("*.c"))]
    results: dict[str, Any] = {}
    for i, (label, (extra, strip_guards)) in enumerate(WHAT_IF.items()):
        wdir = cfg.out / f"whatif{i}"
        wdir.mkdir(parents=True, exist_ok=True)
        objs: list[Path] = []
        sites: dict[str, dict[str, int]] = {}
        for name in GENERATED_SOURCES:
            src = GENERATED / name
            if strip_guards:
                copy = wdir / name
                copy.write_text(_GUARDED_READ.sub(r"\2", src.read_text()))
                src = copy
            obj = wdir / (Path(name).stem + ".o")
            cmd = [cfg.cc, *CFLAGS, *extra, "-I", str(GENERATED), "-c", str(src), "-o", str(obj)]
            subprocess.run(cmd, capture_output=True, text=True, check=True)
            objs.append(obj)
            prefix = Path(name).stem
            info = dynamics_source(prefix, src)
            if info:
                sites[prefix] = object_dynamics_sites(obj, prefix, info["kernel"])
        exe = wdir / "ph15_bench"
        link = [cfg.cc, "-O2", "-o", str(exe), *map(str, base_objs), *map(str, objs), "-lm"]
        subprocess.run(link, capture_output=True, text=True, check=True)
        rounds = run_timing(
            exe,
            inputs,
            cfg,
            mode="thr",
            entries=("trig", "dynamics", "trigf", "dynamicsf"),
            procs=1,
        )
        results[label] = {
            "libm_sites": sites,
            "ns_dynamics": per_round(rounds, lambda r: r["dynamics"]).as_dict(),
            "fused_over_trig": per_round(rounds, lambda r: r["dynamics"] / r["trig"]).as_dict(),
            "float_fused_over_float_trig": per_round(
                rounds, lambda r: r["dynamicsf"] / r["trigf"]
            ).as_dict(),
        }
    return results


def casadi_op_mix(funcs: dict[str, Any], names: Sequence[str]) -> dict[str, dict[str, Any]]:
    import casadi as ca

    op_names: dict[int, str] = {}
    for attr in sorted(dir(ca)):
        if attr.startswith("OP_"):
            op_names.setdefault(int(getattr(ca, attr)), attr[3:].lower())
    skip = {"input", "output", "const", "parameter"}
    mix: dict[str, dict[str, Any]] = {}
    for name in names:
        f = funcs[name]
        counts: dict[str, int] = {}
        for k in range(f.n_instructions()):
            op = op_names.get(int(f.instruction_id(k)), f"op{f.instruction_id(k)}")
            if op not in skip:
                counts[op] = counts.get(op, 0) + 1
        mix[name] = {
            "n_instructions": f.n_instructions(),
            "ops": sum(counts.values()),
            "by_op": dict(sorted(counts.items(), key=lambda kv: -kv[1])),
        }
    return mix


# --------------------------------------------------------------------------------------
# 3. CasADi from Python


def time_python(funcs: dict[str, Any], inputs: dict[str, Any], cfg: Config) -> dict[str, Any]:
    f = funcs["dynamics"]
    pi = np.array(funcs["lump"](inputs["p"])).ravel()
    qs = [np.ascontiguousarray(q) for q in inputs["q"]]
    qds = [np.ascontiguousarray(qd) for qd in inputs["qd"]]
    mask = N_SETS - 1

    def loop_call(n: int) -> None:
        for i in range(n):
            f(qs[i & mask], qds[i & mask], pi)

    def loop_empty(n: int) -> None:
        for i in range(n):
            _ = qs[i & mask]

    timers: dict[str, tuple[Callable[[int], None], int]] = {
        "python_loop": (loop_empty, cfg.py_buffer_calls),
        "call": (loop_call, cfg.py_calls),
    }
    result: dict[str, Any] = {"buffer_available": hasattr(f, "buffer")}
    if hasattr(f, "buffer"):
        buf, ev = f.buffer()
        q_b, qd_b, pi_b = np.array(qs[0]), np.array(qds[0]), np.array(pi)
        outs = [np.zeros(f.nnz_out(i)) for i in range(f.n_out())]
        for i, a in enumerate((q_b, qd_b, pi_b)):
            buf.set_arg(i, memoryview(a))
        for i, a in enumerate(outs):
            buf.set_res(i, memoryview(a))
        ev()
        ref = [np.array(r).ravel(order="F") for r in f(q_b, qd_b, pi_b)]
        result["buffer_max_abs_diff_vs_call"] = float(
            max(np.max(np.abs(a - b)) for a, b in zip(outs, ref, strict=True))
        )

        def loop_buffer(n: int) -> None:
            for _ in range(n):
                ev()

        def loop_buffer_copy(n: int) -> None:
            for i in range(n):
                q_b[:] = qs[i & mask]
                qd_b[:] = qds[i & mask]
                ev()

        timers["buffer"] = (loop_buffer, cfg.py_buffer_calls)
        timers["buffer_copy"] = (loop_buffer_copy, cfg.py_buffer_calls)

    samples: dict[str, list[float]] = {k: [] for k in timers}
    old = os.sched_getaffinity(0)
    if cfg.cpu is not None:
        os.sched_setaffinity(0, {cfg.cpu})
    try:
        for loop, n in timers.values():
            loop(max(1, n // 10))  # warm-up
        for _ in range(cfg.py_rounds):
            for name, (loop, n) in timers.items():
                t0 = time.perf_counter_ns()
                loop(n)
                samples[name].append((time.perf_counter_ns() - t0) / n)
    finally:
        os.sched_setaffinity(0, old)
    result["ns"] = {k: Stat(v).as_dict() for k, v in samples.items()}
    result["calls"] = {k: n for k, (_, n) in timers.items()}
    return result


# --------------------------------------------------------------------------------------
# analysis and report


def c_figures(
    thr: dict[tuple[int, int], dict[str, float]],
    lat: dict[tuple[int, int], dict[str, float]] | None,
    ir: dict[str, float],
    thr_mean: dict[tuple[int, int], dict[str, float]],
) -> dict[str, Any]:
    names = sorted({e for r in thr.values() for e in r})
    entries: dict[str, Any] = {}
    for e in names:
        st = per_round(thr, lambda r, e=e: r[e])
        d: dict[str, Any] = {
            "ns": st.as_dict(),
            "ns_mean_of_calls": per_round(thr_mean, lambda r, e=e: r[e]).as_dict(),
        }
        d["x_trig_ns"] = per_round(
            thr, lambda r, e=e: r[e] / r["trigf" if e in FLOAT_ENTRIES else "trig"]
        ).as_dict()
        if lat and all(e in r for r in lat.values()):
            d["ns_latency"] = per_round(lat, lambda r, e=e: r[e]).as_dict()
        if e in ir:
            d["ir_per_call"] = ir[e]
        entries[e] = d

    def sep_sum(r: dict[str, float]) -> float:
        return sum(r[t] for t in SEPARATE_TERMS)

    ratios = {
        "fused_over_trig": per_round(thr, lambda r: r["dynamics"] / r["trig"]),
        "separate_sum_over_fused": per_round(thr, lambda r: sep_sum(r) / r["dynamics"]),
        "separate_wrapper_over_fused": per_round(thr, lambda r: r["separate"] / r["dynamics"]),
        "dynamics_p_over_fused": per_round(thr, lambda r: r["dynamics_p"] / r["dynamics"]),
        "float_fused_over_float_trig": per_round(thr, lambda r: r["dynamicsf"] / r["trigf"]),
        "float_fused_over_double_fused": per_round(thr, lambda r: r["dynamicsf"] / r["dynamics"]),
        "fused_minus_trig_ns": per_round(thr, lambda r: r["dynamics"] - r["trig"]),
        "float_fused_minus_float_trig_ns": per_round(thr, lambda r: r["dynamicsf"] - r["trigf"]),
    }
    if lat:
        ratios["fused_over_trig_latency"] = per_round(lat, lambda r: r["dynamics"] / r["trig"])
        ratios["float_fused_over_float_trig_latency"] = per_round(
            lat, lambda r: r["dynamicsf"] / r["trigf"]
        )
    ir_ratios = {}
    if {"dynamics", "trig"} <= ir.keys():
        ir_ratios["fused_over_trig"] = ir["dynamics"] / ir["trig"]
    if {"dynamicsf", "trigf"} <= ir.keys():
        ir_ratios["float_fused_over_float_trig"] = ir["dynamicsf"] / ir["trigf"]
    if set(SEPARATE_TERMS) | {"dynamics"} <= ir.keys():
        ir_ratios["separate_sum_over_fused"] = sum(ir[t] for t in SEPARATE_TERMS) / ir["dynamics"]
    if {"dynamics_p", "dynamics"} <= ir.keys():
        ir_ratios["dynamics_p_over_fused"] = ir["dynamics_p"] / ir["dynamics"]
    return {
        "entries": entries,
        "ratios": {k: v.as_dict() for k, v in ratios.items()},
        "ir_ratios": ir_ratios,
        "_stats": ratios,
    }


def _sites_text(sites: dict[str, int]) -> str:
    return " + ".join(f"{n} {k}" for k, n in sites.items()) or "none"


def diagnose(results: dict[str, Any]) -> list[str]:
    """Plain-language notes on the fused/trig target, from the figures of this run."""
    notes: list[str] = []
    c = results["c"]
    fr = c["ratios"]["fused_over_trig"]
    met = fr["median"] <= TRIG_TARGET
    notes.append(
        f"double: fused dynamics = {fr['median']:.2f} x the trig floor (rounds "
        f"{fr['min']:.2f}-{fr['max']:.2f}): target <= {TRIG_TARGET} "
        + ("met." if met else "NOT met.")
    )
    ff = c["ratios"]["float_fused_over_float_trig"]
    rest_d = c["ratios"]["fused_minus_trig_ns"]["median"]
    rest_f = c["ratios"]["float_fused_minus_float_trig_ns"]["median"]
    floor_gain = c["entries"]["trig"]["ns"]["median"] / c["entries"]["trigf"]["ns"]["median"]
    note = (
        f"float: fused dynamics = {ff['median']:.2f} x the sinf/cosf floor: "
        + ("within" if ff["median"] <= TRIG_TARGET else "above")
        + f" {TRIG_TARGET}. The float floor is {floor_gain:.1f}x cheaper than the double one; "
        f"the part beyond the floor costs {rest_f:.1f} ns in float vs {rest_d:.1f} ns in double"
    )
    if abs(rest_f - rest_d) <= 0.25 * rest_d:
        note += " (scalar float arithmetic is no cheaper, so the float ratio is higher)."
    else:
        note += "."
    notes.append(note)
    src = results.get("dynamics_source", {}).get("ph15_gen", {})
    sites = results.get("static_libm_sites", {})
    dyn = sites.get("ph15_gen_dynamics_eval", {})
    merged = dyn == {"sincos": 3}
    cg = results.get("callgrind", {}).get("libm_calls_per_call", {})
    notes.append(
        f"libm in the fused function: {_sites_text(dyn)} static call sites"
        + (f", {_sites_text(cg['dynamics'])} calls per evaluation" if cg.get("dynamics") else "")
        + f" (source: {src.get('sin_in_source')} sin + {src.get('cos_in_source')} cos); "
        f"the trig floor entry: {_sites_text(sites.get('bench_trig', {}))}"
        + (f" ({_sites_text(cg['trig'])} per call)" if cg.get("trig") else "")
        + ". "
        + (
            "GCC merged every pair into sincos."
            if merged
            else "GCC did not merge every sin/cos pair into one sincos call."
        )
    )
    wi = results.get("what_if", {})
    if wi:
        parts = []
        all_merged = True
        for label, w in wi.items():
            s2 = w["libm_sites"].get("ph15_gen", {})
            all_merged = all_merged and s2 == {"sincos": 3}
            parts.append(
                f"{label}: {_sites_text(s2)}, fused/trig {w['fused_over_trig']['median']:.2f}, "
                f"float {w['float_fused_over_float_trig']['median']:.2f}"
            )
        note = (
            "control experiments (same run, not the firmware build; as built: fused/trig "
            f"{fr['median']:.2f}, float {ff['median']:.2f}): " + "; ".join(parts) + "."
        )
        if not merged and all_merged:
            note += (
                " So the split calls come from the CasADi input reads `arg[i]? arg[i][j] : 0`, "
                f"which repeat one NULL test ({src.get('guarded_input_reads')} reads): jump "
                "threading duplicates the code between the tests, and the sin and cos of one "
                "angle then no longer dominate each other, which GCC's sincos pass requires."
            )
        notes.append(note)
    ent = c["entries"]
    if "ir_per_call" in ent.get("dynamics", {}) and "ir_per_call" in ent.get("trig", {}):
        rest = ent["dynamics"]["ir_per_call"] - ent["trig"]["ir_per_call"]
        ops = results.get("casadi_ops", {}).get("dynamics", {}).get("ops")
        notes.append(
            f"instructions beyond the trig floor: {rest:.0f} per fused call, for {ops} CasADi "
            f"ops, {src.get('guarded_output_stores')} NULL-guarded output stores and the "
            "extra libm call overhead."
        )
    return notes


def _pct(x: float) -> str:
    return f"{x:.3f}" if x < 0.1 else f"{x:.2f}"


def render(results: dict[str, Any], markdown: bool) -> str:
    lines: list[str] = []
    cfg = results["config"]
    m = results["machine"]

    def h(text: str) -> None:
        lines.append(("## " if markdown else "") + text)
        lines.append("" if markdown else "-" * len(text))

    def table(head: Sequence[str], rows: Sequence[Sequence[str]], align: str) -> None:
        if markdown:
            lines.append("| " + " | ".join(head) + " |")
            lines.append("|" + "|".join("---:" if a == "r" else "---" for a in align) + "|")
            lines.extend("| " + " | ".join(r) + " |" for r in rows)
        else:
            widths = [max(len(x) for x in col) for col in zip(head, *rows, strict=True)]

            def fmt(r: Sequence[str]) -> str:
                cells = [
                    x.rjust(w) if a == "r" else x.ljust(w)
                    for x, w, a in zip(r, widths, align, strict=True)
                ]
                return "  ".join(cells).rstrip()

            lines.append(fmt(head))
            lines.extend(fmt(r) for r in rows)
        lines.append("")

    title = "ph15 model benchmark"
    lines.append(("# " if markdown else "") + title)
    lines.append("")
    pin = f"taskset -c {cfg['cpu']}" if cfg["cpu"] is not None else "unpinned"
    lines.append(
        f"{m['cpu']}, {m['nproc']} cores, load average {m['loadavg_start'][0]:.2f} at start, "
        f"{m.get('loadavg_end', [float('nan')])[0]:.2f} at end; {m['cc']}; casadi "
        f"{m['casadi']}. C: {cfg['cc']} {' '.join(CFLAGS)}, one object per source, no LTO, "
        f"{pin}. Per entry and round: {cfg['warmup']:,} warm-up calls, then "
        f"{cfg['calls']:,} calls in {cfg['slices']} slices interleaved over the entries; a "
        f"round's figure is the median over its slices. {cfg['rounds']} rounds x "
        f"{cfg['procs']} processes; tables give the median over rounds [min-max]. Ratios are "
        "taken per round, then the median. Benchmarks, not tests: nothing is asserted."
    )
    lines.append("")

    h("Pipeline (wall clock, unpinned, as `make` runs it)")
    rows = []
    d = results.get("derive")
    if d and d.get("ok"):
        rows.append(
            [
                "make derive",
                f"{d['median_s']:.2f} s",
                f"{d['budget_s']:.0f} s",
                _pct(d["fraction_of_budget"]),
                "met" if d["met"] else "NOT MET",
                f"{len(d['runs_s'])} run(s), {d['files']} files",
            ]
        )
    elif d:
        rows.append(["make derive", "failed", f"{DERIVE_BUDGET_S:.0f} s", "-", "-", "error"])
    v = results.get("verify")
    if v:
        rows.append(
            [
                "make verify",
                f"{v['wall_s']:.2f} s",
                f"{v['budget_s']:.0f} s",
                _pct(v["fraction_of_budget"]),
                "met" if v["met"] else "NOT MET",
                f"{v['tests']} tests: {v['summary']}"
                + ("" if v["ok"] else f" (exit {v['returncode']})"),
            ]
        )
    if rows:
        table(["step", "time", "budget", "of budget", "", "notes"], rows, "lrrrll")
    else:
        lines += ["(skipped)", ""]

    c = results["c"]
    e = c["entries"]

    def row(name: str) -> list[str]:
        en = e[name]
        ns = en["ns"]
        base = "trigf" if name in FLOAT_ENTRIES else "trig"
        ir = en.get("ir_per_call")
        ir_base = e[base].get("ir_per_call")
        lat = en.get("ns_latency")
        return [
            ENTRY_LABELS.get(name, name),
            f"{ns['median']:.1f}",
            f"{ns['min']:.1f}-{ns['max']:.1f}",
            f"{en['x_trig_ns']['median']:.2f}",
            f"{lat['median']:.1f}" if lat else "",
            f"{ir:.0f}" if ir is not None else "",
            f"{ir / ir_base:.2f}" if ir is not None and ir_base else "",
        ]

    head = ["entry", "ns/call", "range", "x trig", "ns lat", "instr/call", "instr x trig"]
    h("Generated C model, double (ph15_gen), throughput mode")
    table(head, [row(n) for n in DOUBLE_ROWS if n in e], "lrrrrrr")
    h("Generated C model, float (ph15_genf)")
    table(head, [row(n) for n in FLOAT_ROWS if n in e], "lrrrrrr")

    h("Ratios (each per round inside one process, then the median [min-max])")
    r = c["ratios"]
    ir_r = c["ir_ratios"]
    py = results.get("python", {})
    fused_ns = e["dynamics"]["ns"]["median"]
    rat_rows = [
        [
            "fused dynamics / trig floor (double)",
            _stat_fmt(r["fused_over_trig"]),
            _fmt_opt(ir_r.get("fused_over_trig")),
            f"<= {TRIG_TARGET}: "
            + ("met" if r["fused_over_trig"]["median"] <= TRIG_TARGET else "NOT MET"),
        ]
    ]
    if "fused_over_trig_latency" in r:
        rat_rows.append(
            [
                "  same, latency mode (dependent calls)",
                _stat_fmt(r["fused_over_trig_latency"]),
                "",
                "",
            ]
        )
    rat_rows += [
        [
            "six separate functions (sum of their times) / fused",
            _stat_fmt(r["separate_sum_over_fused"]),
            _fmt_opt(ir_r.get("separate_sum_over_fused")),
            "anchors §5.4: 2.08 (CasADi, 5 terms)",
        ],
        [
            "  six calls back to back in one entry / fused",
            _stat_fmt(r["separate_wrapper_over_fused"]),
            "",
            "",
        ],
        [
            "dynamics_p (lumps inside) / fused",
            _stat_fmt(r["dynamics_p_over_fused"]),
            _fmt_opt(ir_r.get("dynamics_p_over_fused")),
            "",
        ],
    ]
    for key, label in (
        ("call", "CasADi Python f(q, qd, pi) numpy / fused C"),
        ("buffer", "CasADi Function.buffer() fixed inputs / fused C"),
        ("buffer_copy", "CasADi Function.buffer() + copy q, qd / fused C"),
    ):
        if key in py.get("ns", {}):
            ns = py["ns"][key]["median"]
            rat_rows.append([label, f"{ns / fused_ns:.0f}", "", f"{ns:,.0f} ns/call"])
    rat_rows += [
        [
            "float fused / sinf+cosf floor",
            _stat_fmt(r["float_fused_over_float_trig"]),
            _fmt_opt(ir_r.get("float_fused_over_float_trig")),
            f"<= {TRIG_TARGET}: "
            + ("met" if r["float_fused_over_float_trig"]["median"] <= TRIG_TARGET else "NOT MET"),
        ],
    ]
    if "float_fused_over_float_trig_latency" in r:
        rat_rows.append(
            ["  same, latency mode", _stat_fmt(r["float_fused_over_float_trig_latency"]), "", ""]
        )
    rat_rows.append(
        ["float fused / double fused", _stat_fmt(r["float_fused_over_double_fused"]), "", ""]
    )
    table(["ratio", "time", "instructions", "notes"], rat_rows, "lrrl")

    if py.get("ns"):
        h("CasADi from Python (pinned, in-process)")
        prow = []
        labels = {
            "python_loop": "bare Python loop iteration (context)",
            "call": "dynamics(q, qd, pi) with numpy args",
            "buffer": "Function.buffer() eval, fixed inputs",
            "buffer_copy": "Function.buffer() eval + copy q, qd",
        }
        for k, st in py["ns"].items():
            prow.append(
                [
                    labels.get(k, k),
                    f"{st['median']:,.0f}",
                    f"{st['min']:,.0f}-{st['max']:,.0f}",
                    f"{st['median'] / fused_ns:,.1f}",
                ]
            )
        table(["call", "ns/call", "range", "x fused C"], prow, "lrrr")

    h("Diagnostics")
    for note in results["notes"]:
        lines.append(("- " if markdown else "* ") + note)
    lines.append("")
    sites = results.get("static_libm_sites", {})
    if sites:
        lines.append(
            ("- " if markdown else "* ")
            + "static libm call sites reachable from: "
            + "; ".join(f"{k}: {v}" for k, v in sites.items())
        )
    ops = results.get("casadi_ops", {})
    for name, om in ops.items():
        top = ", ".join(f"{k} {v}" for k, v in list(om["by_op"].items())[:6])
        lines.append(
            ("- " if markdown else "* ")
            + f"CasADi {name}: {om['n_instructions']} instructions, {om['ops']} ops ({top})"
        )
    anchors = ", ".join(
        f"{ENTRY_LABELS[k].split(':')[0]} {v['ns']} ns / {v['ir']} instr"
        for k, v in ANCHORS.items()
    )
    lines.append(
        ("- " if markdown else "* ")
        + f"perf_anchors.md §5.3 (AMD EPYC Zen 4 guest; compare ratios, not ns): {anchors}."
    )
    lines.append("")
    lines.append(f"Total bench time {results['elapsed_s']:.0f} s.")
    lines.append("")
    return "\n".join(lines)


def _stat_fmt(d: dict[str, Any]) -> str:
    return f"{d['median']:.2f} [{d['min']:.2f}-{d['max']:.2f}]"


def _fmt_opt(x: float | None) -> str:
    return "" if x is None else f"{x:.2f}"


# --------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The options of ``python -m bench`` that the model benchmark reads (bench/__main__.py
    adds the runtime benchmark's)."""
    ap = argparse.ArgumentParser(
        prog="python -m bench",
        description="Model benchmark (issue #2): pipeline times and the generated C model, "
        "as ratios against baselines measured in the same run.",
    )
    ap.add_argument("--quick", action="store_true", help="3 rounds x 1 process, fewer calls")
    ap.add_argument("--skip-verify", action="store_true", help="do not time `make verify`")
    ap.add_argument("--skip-derive", action="store_true", help="do not time `make derive`")
    ap.add_argument("--no-callgrind", action="store_true", help="skip instruction counts")
    ap.add_argument(
        "--no-what-if", action="store_true", help="skip the control experiments (other flags)"
    )
    ap.add_argument("--rounds", type=int, help="rounds per harness process (default 7)")
    ap.add_argument("--procs", type=int, help="harness processes (default 3)")
    ap.add_argument(
        "--calls", type=int, help="model: timed calls per entry and round (default 1e6)"
    )
    ap.add_argument("--cpu", type=int, help="CPU to pin timing runs to (default 1)")
    ap.add_argument("--no-pin", action="store_true", help="do not pin timing runs")
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder")
    return ap


def config_from_args(a: argparse.Namespace) -> Config:
    quick = a.quick
    return Config(
        rounds=a.rounds or (3 if quick else 7),
        procs=a.procs or (1 if quick else 3),
        calls=a.calls or (200_000 if quick else 1_000_000),
        slices=10,
        warmup=10_000 if quick else 20_000,
        derive_runs=1 if quick else 3,
        py_rounds=3 if quick else 7,
        py_calls=500 if quick else 2_000,
        py_buffer_calls=20_000 if quick else 100_000,
        callgrind=not a.no_callgrind and shutil.which("valgrind") is not None,
        skip_what_if=a.no_what_if,
        skip_derive=a.skip_derive,
        skip_verify=a.skip_verify,
        cpu=choose_cpu(a.cpu, a.no_pin),
        out=a.out.resolve(),
        cc=os.environ.get("CC", "gcc"),
    )


def parse_args(argv: Sequence[str] | None) -> Config:
    return config_from_args(build_parser().parse_args(argv))


def main(argv: Sequence[str] | None = None) -> int:
    return run(parse_args(argv))


def run(cfg: Config) -> int:
    start = time.perf_counter()
    cfg.out.mkdir(parents=True, exist_ok=True)
    results: dict[str, Any] = {
        "config": {
            "rounds": cfg.rounds,
            "procs": cfg.procs,
            "calls": cfg.calls,
            "slices": cfg.slices,
            "warmup": cfg.warmup,
            "cpu": cfg.cpu,
            "cflags": list(CFLAGS),
            "cc": cfg.cc,
        },
        "machine": machine_info(cfg),
    }

    if not cfg.skip_derive:
        log(f"timing make derive ({cfg.derive_runs} run(s)) ...")
        results["derive"] = time_derive(cfg.derive_runs)
    if not cfg.skip_verify:
        log("timing make verify ...")
        results["verify"] = time_verify()

    log("building the C harness ...")
    exe, cmds = build_harness(cfg)
    results["build"] = {"commands": cmds, "binary": repo_relative(exe)}
    inputs_path = cfg.out / "inputs.bin"
    inputs = write_inputs(inputs_path)
    results["inputs"] = {
        "sets": N_SETS,
        "param_set": inputs["param_set"],
        "seed": inputs["seed"],
        "q": "uniform in the device joint box and coupling limits (params file [device])",
        "qd": f"uniform in [-{QD_RANGE}, {QD_RANGE}] rad/s",
    }

    log(f"timing C entries ({cfg.procs} x {cfg.rounds} rounds, {cfg.calls:,} calls) ...")
    thr_mean: dict[tuple[int, int], dict[str, float]] = {}
    thr = run_timing(
        exe, inputs_path, cfg, mode="thr", entries=None, procs=cfg.procs, mean=thr_mean
    )
    lat = run_timing(exe, inputs_path, cfg, mode="lat", entries=LATENCY_ENTRIES, procs=1)

    ir: dict[str, float] = {}
    if cfg.callgrind:
        log("counting instructions (callgrind) ...")
        entries = sorted({e for r in thr.values() for e in r})
        cg = instruction_counts(exe, inputs_path, cfg, entries)
        ir = cg["ir_per_call"]
        results["callgrind"] = cg
    if shutil.which("objdump"):
        results["static_libm_sites"] = static_libm_sites(
            exe, ["ph15_gen_dynamics_eval", "ph15_genf_dynamics_eval", "bench_trig", "bench_trigf"]
        )

    results["dynamics_source"] = {
        v: dynamics_source(v) for v in (Path(n).stem for n in GENERATED_SOURCES)
    }
    if not cfg.skip_what_if and shutil.which("objdump"):
        log("control experiments on sin/cos merging ...")
        results["what_if"] = what_if(cfg, inputs_path)

    log("timing CasADi from Python ...")
    from derive import codegen  # local: heavy import

    funcs = codegen.casadi_functions()
    results["casadi_ops"] = casadi_op_mix(funcs, ["dynamics", "dynamics_p"])
    results["python"] = time_python(funcs, inputs, cfg)

    c = c_figures(thr, lat, ir, thr_mean)
    c.pop("_stats")
    results["c"] = c
    results["notes"] = diagnose(results)
    results["machine"]["loadavg_end"] = list(os.getloadavg())
    results["elapsed_s"] = time.perf_counter() - start

    text = render(results, markdown=False)
    print(text)
    (cfg.out / "model.md").write_text(render(results, markdown=True))
    (cfg.out / "model.json").write_text(json.dumps(results, indent=2, sort_keys=True) + "\n")
    log(f"wrote {cfg.out / 'model.json'} and {cfg.out / 'model.md'}")
    return 0
