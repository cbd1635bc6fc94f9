"""Cortex-M builds of the runtime + generated model (issue #6): size and stack budgets, the
float build under QEMU against the host double build, the bare-metal ISR example.

Needs the Debian packages gcc-arm-none-eabi and libnewlib-arm-none-eabi (build, sizes,
stacks) and qemu-system-arm (QEMU tests); without them the tests SKIP and say which. The
QEMU replay also needs the host libraries (`make build`: build/runtime/libph15.so and
libph15f.so, or $PH15RT_LIB_DIR). Everything is built by firmware/Makefile into
build/firmware/ (about 15 s on the 2-core reference machine the first time).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
import tomllib
from argparse import Namespace
from functools import cache
from pathlib import Path

import pytest

FW = Path(__file__).resolve().parents[1]
ROOT = FW.parent
OUT = ROOT / "build" / "firmware"
sys.path.insert(0, str(FW))

import size_report  # noqa: E402

TOOLS = Namespace(nm="arm-none-eabi-nm", size="arm-none-eabi-size", objdump="arm-none-eabi-objdump")
HAVE_GCC = (
    shutil.which("arm-none-eabi-gcc") is not None and Path("/usr/lib/arm-none-eabi/newlib").is_dir()
)  # libnewlib-arm-none-eabi
HAVE_QEMU = shutil.which("qemu-system-arm") is not None
needs_gcc = pytest.mark.skipif(
    not HAVE_GCC,
    reason="ARM toolchain not installed (apt-get install gcc-arm-none-eabi "
    "libnewlib-arm-none-eabi)",
)
needs_qemu = pytest.mark.skipif(
    not (HAVE_GCC and HAVE_QEMU),
    reason="ARM toolchain or QEMU not installed (apt-get "
    "install gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm)",
)
BUDGETS = tomllib.loads((FW / "budgets.toml").read_text())


def _make(*targets: str) -> float:
    """Run firmware/Makefile; fail with its output (compiler errors are failures)."""
    env = dict(os.environ)
    args = ["make", "-C", str(FW), "--no-print-directory", *targets]
    if "PH15RT_LIB_DIR" in env:
        args.append(f"HOST_LIB_DIR={env['PH15RT_LIB_DIR']}")
    t0 = time.monotonic()
    p = subprocess.run(args, capture_output=True, text=True, env=env, check=False)
    assert p.returncode == 0, (
        f"make {' '.join(targets)} failed:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    )
    return time.monotonic() - t0


@cache
def built() -> float:
    return _make("build")


@cache
def target(name: str) -> size_report.Target:
    built()
    return size_report.load_target(OUT / name, TOOLS)


@cache
def qemu_images() -> float:
    built()
    return _make("qemu-images")


def _step_figures(t: size_report.Target) -> tuple[int, int, int, int]:
    step = t.closure(["ph15_step"])
    model = sum(t.funcs[k].size for k in step if t.funcs[k].cat == "model")
    rt = sum(t.funcs[k].size for k in step if t.funcs[k].cat == "runtime")
    return model, rt, t.stack("ph15_step")[0], len(step)


@needs_gcc
@pytest.mark.parametrize("name", ["m4f", "m7"])
def test_builds_link_and_call_graph_is_complete(name, proof):
    """Both Cortex-M builds (M4F float, M7 double) compile warning-free at -O2 with the host's
    -Werror sets, link the bare-metal ISR example, and every function on the call graph of
    the public API has a stack figure (no recursion, no dynamic stack allocation)."""
    seconds = built()
    t = target(name)
    for p in size_report.public_functions():
        if p in t.funcs:
            t.stack(p)
    assert not t.problems, t.problems
    img = {k: sum(r[k] for r in t.linked_cat.values()) for k in ("text", "data", "bss")}
    model, rt, stack, nfun = _step_figures(t)
    proof.record(
        f"{name}: image .text {img['text']} B, .data {img['data']} B, .bss "
        f"{img['bss']} B; ph15_step reaches {nfun} functions: model {model} B + "
        f"runtime {rt} B .text; worst static stack of ph15_step {stack} B "
        f"(build of both targets {seconds:.1f} s)"
    )


@needs_gcc
def test_float_build_has_no_double_arithmetic(proof):
    """The Cortex-M4F float build links no soft-float double helper (__aeabi_d*, f2d/d2f) and
    no double libm function (sin, cos, sqrt, expm1, ...): it runs on the single-precision FPU
    only (-Wdouble-promotion also holds at compile time)."""
    t = target("m4f")
    pats = BUDGETS["m4f"]["forbidden_symbols"]
    hits = sorted(s for s in t.symbols for p in pats if re.fullmatch(p.replace("*", ".*"), s))
    assert not hits, hits
    libm = sorted(
        {size_report.member_name(m) for m, _, _ in t.pulled if size_report.category(m) == "libm"}
    )
    proof.record(
        f"m4f: none of {len(pats)} forbidden patterns linked; libm members: {', '.join(libm)}"
    )


@needs_gcc
@pytest.mark.parametrize("name", ["m4f", "m7"])
def test_libc_subset(name, proof):
    """The runtime and the model pull nothing from libc but memcpy and memset (a freestanding-
    compatible subset, GCC emits them for struct copies/clears); what libm itself pulls in
    (errno) is reported."""
    t = target(name)
    allowed = set(BUDGETS[name]["libc_allowed"])
    direct, via_libm = [], []
    for m, ref, sym in t.pulled:
        if size_report.category(m) != "libc":
            continue
        if size_report.category(ref) in ("runtime", "model", "app"):
            direct.append(sym)
        else:
            via_libm.append(f"{size_report.member_name(m)} ({sym})")
    assert set(direct) <= allowed, direct
    data = t.linked_cat.get("libc", {}).get("data", 0)
    proof.record(
        f"{name}: libc used directly: {', '.join(sorted(direct))}; pulled by libm: "
        f"{', '.join(via_libm) or 'nothing'} ({data} B of libc .data in the image)"
    )


@needs_gcc
def test_budget_check_enforces_the_issue_targets(proof, tmp_path):
    """size_report.py measures the Cortex-M4F float build against firmware/budgets.toml (the
    issue #6 targets, <= 4 KB .text for model + step and <= 512 B worst stack of ph15_step)
    and fails the build exactly when a budget is exceeded. The .text target is NOT met today
    (see the proof report line and the issue note); `make firmware` fails for it."""
    built()
    cmd = [sys.executable, str(FW / "size_report.py"), "--out", str(OUT), "--budgets"]
    p = subprocess.run(
        [*cmd, str(FW / "budgets.toml"), "m4f", "m7"], capture_output=True, text=True, check=False
    )
    model, rt, stack, _ = _step_figures(target("m4f"))
    b = BUDGETS["m4f"]
    over = model + rt > b["text_step"] or stack > b["stack_step"]
    proof.record(
        f"m4f: model + step .text {model + rt} B (budget {b['text_step']}): "
        f"{'NOT MET' if model + rt > b['text_step'] else 'met'}; worst static stack "
        f"of ph15_step {stack} B (budget {b['stack_step']}): "
        f"{'NOT MET' if stack > b['stack_step'] else 'met'}"
    )
    assert (p.returncode != 0) == over, p.stdout[-2000:]
    if over:
        assert "FIRMWARE BUDGET CHECK FAILED:" in p.stdout
    # the same check passes once the budgets sit above what was measured
    text = (FW / "budgets.toml").read_text()
    relaxed = text.replace(f"text_step = {b['text_step']}", f"text_step = {model + rt}")
    relaxed = relaxed.replace(f"stack_step = {b['stack_step']}", f"stack_step = {stack}")
    (tmp_path / "budgets.toml").write_text(relaxed)
    p2 = subprocess.run(
        [*cmd, str(tmp_path / "budgets.toml"), "m4f", "m7"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert p2.returncode == 0, p2.stdout[-2000:]


@needs_gcc
def test_float_step_stack_within_budget(proof):
    """The worst static stack of ph15_step in the Cortex-M4F float build is within its budget
    (budgets.toml stack_step, issue #6: 512 B), and its deepest chain ends in the model's own
    sincos, not in libm (no sinf/cosf/rem_pio2 is linked: forbidden_symbols)."""
    built()
    static, chain = target("m4f").stack("ph15_step")
    proof.record(
        f"m4f ph15_step: {static} B <= {BUDGETS['m4f']['stack_step']} B; chain {' > '.join(chain)}"
    )
    assert static <= BUDGETS["m4f"]["stack_step"], chain
    assert not any("rem_pio2" in f or f in ("sinf", "cosf") for f in chain), chain


def test_linker_script_refuses_a_ram_too_small(proof, tmp_path):
    """examples/cortexm.ld asserts that .data + .bss + the 2 KiB stack reserve fit in RAM:
    the footprint image links with the MPS2 map, and the same objects with a RAM that
    holds .data + .bss with less than the reserve to spare fail to link with the script's
    message instead of giving an image whose stack grows into .bss."""
    built()
    script = (FW / "examples" / "cortexm.ld").read_text()
    assert "LENGTH = 4M\n}" in script
    reserve = int(re.search(r"_stack_reserve = (0x[0-9a-fA-F]+);", script).group(1), 16)
    ln = subprocess.run(["arm-none-eabi-size", str(OUT / "m4f" / "baremetal_isr.elf")],
                        capture_output=True, text=True, check=True).stdout.splitlines()[1]
    data, bss = int(ln.split()[1]), int(ln.split()[2])
    ram_k = -(-(data + bss + reserve // 2) // 1024)  # fits .data + .bss, not the reserve
    assert data + bss < ram_k * 1024 < data + bss + reserve
    small = tmp_path / "small.ld"
    small.write_text(script.replace("LENGTH = 4M\n}", f"LENGTH = {ram_k}K\n}}"))
    m4f = ("-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard")
    objs = [str(OUT / "m4f" / "app" / "baremetal_isr.o"), str(OUT / "m4f" / "libph15.a")]

    def link(ld: Path) -> subprocess.CompletedProcess:
        return subprocess.run(
            ["arm-none-eabi-gcc", *m4f, "-nostartfiles", "-Wl,--gc-sections", f"-Wl,-T,{ld}",
             *objs, "-lm", "-lc", "-lgcc", "-o", str(tmp_path / "img.elf")],
            capture_output=True, text=True, timeout=120, check=False)

    ok = link(FW / "examples" / "cortexm.ld")
    assert ok.returncode == 0, ok.stderr
    bad = link(small)
    assert bad.returncode != 0 and "RAM too small" in bad.stderr, bad.stderr
    proof.record(f"4 MiB RAM links; {ram_k} KiB (.data + .bss = {data + bss} B): "
                 + bad.stderr.strip().splitlines()[-1][:120])


def test_main_stack_fits_the_linker_reserve(proof):
    """size_report.main_stack: the footprint image's worst main stack (set-up down to
    ph15_reset, or Reset_Handler + main frames + the SysTick ISR with its FP exception
    frame) is at most cortexm.ld's _stack_reserve, read from the linked image and equal to
    the script's text; a reserve one byte short of it is a budget failure. (An audit of
    the reserve found the M7 image at 2776 B with main's 1.3 KiB config on the stack.)"""
    built()
    script = (FW / "examples" / "cortexm.ld").read_text()
    reserve = int(re.search(r"_stack_reserve = (0x[0-9a-fA-F]+);", script).group(1), 16)
    figures = []
    for name in ("m4f", "m7"):
        t = target(name)
        assert t.stack_reserve == reserve
        msp = size_report.main_stack(t)
        assert msp is not None
        isr = t.stack(size_report.ISR)[0] + size_report.EXC_FRAME_FP
        assert msp[0] >= max(t.stack(size_report.RESET)[0], isr)
        assert size_report.main_stack_problems(t, msp) == [], msp
        assert msp[0] <= reserve
        t.stack_reserve = msp[0] - 1
        short = size_report.main_stack_problems(t, msp)
        assert len(short) == 1 and "exceeds the linker script" in short[0]
        t.stack_reserve = None
        assert "cannot be checked" in size_report.main_stack_problems(t, msp)[0]
        figures.append(f"{name}: {msp[0]} B ({msp[1].split(':')[0]})")
    proof.record(f"reserve {reserve} B; " + "; ".join(figures))


def test_call_edges_without_a_node_are_problems(proof):
    """size_report.prune_call_edges: an edge to an inline-expanded builtin (memset) is
    dropped quietly; an indirect call (gcc's __indirect_call node) or any callee without a
    function node is a problem, so the budget check fails instead of under-counting the
    stack; and the call scan follows 16-bit tail calls (b.n)."""
    f = size_report.Func("ph15_step", "ph15_step", "ph15_step.o", "runtime")
    f.calls = {"memset", "__indirect_call", "ghost", "ph15_step"}
    problems = size_report.prune_call_edges({"ph15_step": f})
    assert f.calls == {"ph15_step"}
    assert len(problems) == 2 and any("__indirect_call" in p for p in problems)
    assert any("ghost" in p for p in problems)
    m = size_report.CALL.match("b.n\t8a40 <xflowf>")  # objdump text after the address
    assert m is not None and m.group(2) == "xflowf"
    proof.record("; ".join(problems))


def test_timer_shift_allowance_comes_from_the_reference_only(proof):
    """compare_qemu.shift_allowance (an audit finding): a timer flag that differs where the
    double reference changes none (within one cycle) is a foreign mismatch with no
    allowance, so a target that raised HANDS_ON and moved its torque cannot earn its own
    error as tolerance; a genuine one-cycle shift of the reference's blend onset keeps an
    allowance, sized from the reference's own per-cycle changes."""
    import compare_qemu
    import numpy as np

    n = 40
    blend = int(compare_qemu.binding.Flag.BLENDING)
    hands = int(compare_qemu.binding.Flag.HANDS_ON)

    def trace():
        return {"flags": np.zeros(n, dtype=np.int64), "tau_comp": np.zeros((n, 3)),
                "tau_ndob": np.zeros((n, 3)), "tau": np.zeros((n, 3))}

    ref, got = trace(), trace()
    ref["flags"][20:25] = blend  # the reference blends over cycles 20..24
    ref["tau_comp"][20:25, 1] = np.linspace(0.001, 0.005, 5)
    ref["tau_comp"][25:, 1] = 0.005  # the blend's target, held
    got["flags"][21:26] = blend  # the target's blend starts one cycle later: a shift
    got["tau_comp"][21:26, 1] = np.linspace(0.001, 0.005, 5)
    got["tau_comp"][26:, 1] = 0.005
    got["flags"][5] = hands  # a spurious timer flag far from any reference edge ...
    got["tau_comp"][5, 1] = 0.1  # ... with a large torque change of the target's own
    allowance, shifts, foreign = compare_qemu.shift_allowance(got, ref)
    assert 5 in shifts and 5 in foreign and allowance[5] == 0.0
    assert 20 in shifts and 20 not in foreign and 25 not in foreign
    assert 0.0 < allowance[20] <= 0.002  # the reference's steps (0.001 each, + its onset)
    assert allowance.max() < 0.1  # never the target's 0.1 N m
    proof.record(f"spurious flag at 5: foreign, allowance 0; shift at 20/25: allowance "
                 f"{allowance.max():.3g} N m from the reference")


@needs_qemu
def test_qemu_float_build_matches_host_double(proof):
    """The Cortex-M4F float build, run under qemu-system-arm (mps2-an386) on 2000 recorded
    cycles of a closed loop (host and filtered velocity, hand force, a stale sample, a gap,
    ONLINE -> OFFLINE -> AUTO), gives the host double build's statuses and, every cycle, a
    torque within the derived float bound (16 ε κ(J)² law error + observer accumulation;
    compare_qemu.py); timer decisions may fall one cycle apart."""
    qemu_images()
    import compare_qemu

    c = compare_qemu.compare(
        OUT / "qemu" / "replay_m4f.elf",
        OUT / "qemu" / "recorded.npz",
        "qemu-system-arm",
        float(BUDGETS["qemu"]["timeout_s"]),
    )
    proof.record(compare_qemu.summary(c))
    assert c.determinism_ok
    assert not c.status_mismatch, c.status_mismatch
    assert not c.flag_foreign, c.flag_foreign
    assert c.max_ratio <= BUDGETS["qemu"]["max_error_over_bound"], c.worst_cycle


@needs_qemu
def test_static_stack_bound_covers_qemu_measurement(proof):
    """The static worst stack of ph15_step (call graph + frames) is an upper bound of the
    deepest stack use measured under QEMU by painting the stack before every replayed step."""
    qemu_images()
    import compare_qemu

    run = compare_qemu.run_qemu(
        "qemu-system-arm", OUT / "qemu" / "replay_m4f.elf", float(BUDGETS["qemu"]["timeout_s"])
    )
    static, chain = target("m4f").stack("ph15_step")
    proof.record(
        f"m4f ph15_step: measured {run.stack} B under QEMU, static bound {static} B "
        f"(deepest chain ends in {chain[-1]})"
    )
    assert 0 < run.stack <= static


@needs_qemu
def test_baremetal_isr_example_runs(proof):
    """examples/baremetal_isr.c (vector table, SysTick at 1 kHz calling ph15_step, no vendor
    headers) runs under QEMU for 200 ticks with every step PH15_OK, no fault and no overrun,
    holding the tip where it was at reset (x_d = x on every tick)."""
    qemu_images()
    import compare_qemu

    t0 = time.monotonic()
    # -icount: virtual time advances with the instructions executed (2^5 ns each), not with
    # host time, so the run is deterministic and host effects (QEMU translating the step's
    # code on its first call took > 1 ms of host time) do not show up as overruns. QEMU is
    # not cycle-accurate: the ISR length in SysTick counts it prints is no timing figure.
    # sleep=off: while the core idles in WFI the virtual clock jumps to the next timer
    # deadline instead of following host time (with sleep=on a busy host showed up as one
    # overrun in about 25 runs of `make test` on two loaded cores).
    p = subprocess.run(
        [
            "qemu-system-arm",
            *compare_qemu.QEMU_ARGS,
            "-icount",
            "shift=5,sleep=off",
            "-kernel",
            str(OUT / "qemu" / "baremetal_isr_qemu.elf"),
        ],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    text = p.stdout + p.stderr
    proof.record(
        f"{text.strip().splitlines()[0] if text.strip() else '(no output)'} "
        f"({time.monotonic() - t0:.2f} s)"
    )
    assert p.returncode == 0 and "BAREMETAL OK" in text, text
    m = re.search(
        r"ticks (\d+) status (\S+) faults (\d+) not_ok (\d+) overruns (\d+) "
        r"max_isr_counts (\d+) max_ref_err_nm (\d+)",
        text,
    )
    assert m and int(m.group(1)) >= 200 and m.group(2) == "PH15_OK"
    # every step PH15_OK (not only the last: a rejected sample once passed), no fault, no
    # overrun
    assert int(m.group(3)) == 0 and int(m.group(4)) == 0 and int(m.group(5)) == 0
    # the tip is held where it was at reset (the fake board rests away from home): the
    # reference is x(q_reset) on every tick (an audit found the example ramping it to the
    # home pose, 121 mm away for a real arm, with every step PH15_OK)
    assert int(m.group(7)) == 0


@cache
def cost_report() -> list[dict]:
    """`make -C firmware cost` (both cost images under QEMU -icount), its cost.json."""
    built()
    _make("cost")
    import json

    return json.loads((OUT / "cost.json").read_text())


@needs_qemu
@pytest.mark.parametrize("name", ["m4f", "m7"])
def test_qemu_cost_instruction_counts(name, proof):
    """`make -C firmware cost` counts the instructions of every ph15_step call of the recorded
    sequence on the M4F float build (mps2-an386) and the M7 double build (mps2-an500) under
    QEMU -icount, with the tick-to-instruction conversion calibrated in the same run. Checked:
    every status as recorded; the torque that of the host build of the same scalar type (the
    M7's double FPU computes in double under QEMU); the check loop's measured instructions
    per iteration equal its disassembly count; every count an integer within the timer's
    resolution, finite and positive. Instruction counts, not timings: nothing is compared
    with a time target."""
    r = {x["target"]: x for x in cost_report()}[name]
    cal = r["calibration"]
    assert r["status_matches_recording"]
    assert r["cycles"] == len(r["per_cycle"]["step"]) > 0
    body = cal["loop_body_disassembly"]
    assert (body["loop2"], body["loop5"]) == (2, 5)  # firmware/qemu/cost_cal.S
    # resolution of one slope: 2 ticks over 2000 iterations, in instructions per iteration
    assert abs(cal["check_loop_measured_instructions_per_iteration"] - body["loop5"]) < 0.01
    assert cal["max_residual_instructions"] < 0.25
    assert 0.99 < cal["measured_over_nominal"] < 1.01  # 2^shift ns per instruction at 25 MHz
    for key in ("step", "trig", "dynamics"):
        v = r["per_cycle"][key]
        assert all(isinstance(x, int) and x > 0 for x in v), key
    assert r["step_by_status"]["OK"]["n"] > 0
    if r["scalar"] == "double":
        # float arithmetic would differ by ~1e-7 relative: the double FPU works in QEMU
        assert r["tau_vs_host_same_scalar"]["max_rel"] < 1e-10
    s, ra, e = r["step_normal"], r["ratios"], r["estimate"]
    assert s["n"] > 0 and s["median"] > 0 and r["trig"]["median"] > 0
    proof.record(
        f"{name} ({r['core']}, {r['scalar']}, -M {r['qemu_machine']}): ph15_step "
        f"instructions per call over {s['n']} normal cycles: median {s['median']:.0f}, min "
        f"{s['min']:.0f}, max {s['max']:.0f}; statuses {r['status_counts']}; trig floor "
        f"{r['trig']['median']:.0f}, dynamics {r['dynamics']['median']:.0f}; step/trig "
        f"{ra['step_over_trig']:.2f}, step/dynamics {ra['step_over_dynamics']:.2f}; "
        f"calibration {cal['ticks_per_instruction']:.5f} ticks/instruction, check loop "
        f"{cal['check_loop_measured_instructions_per_iteration']:.4f}/{body['loop5']}; "
        f"ESTIMATE {e['us_at_1_ipc']:.1f} us at {e['part']} and 1 instruction/cycle"
    )


@needs_qemu
def test_qemu_cost_run_is_deterministic():
    """Two -icount runs of the M4F cost image give the same SysTick reading for every call."""
    cost_report()
    import cost_qemu

    spec = cost_qemu.TARGETS["m4f"]
    elf = OUT / "qemu" / "cost_m4f.elf"
    a, b = (cost_qemu.run_image("qemu-system-arm", elf, spec, 10, 60.0) for _ in range(2))
    assert a.cal == b.cal and a.null == b.null
    for k in a.ticks:
        assert (a.ticks[k] == b.ticks[k]).all(), k


def _readme_rows() -> dict[str, re.Match]:
    readme = (ROOT / "README.md").read_text()
    m4f = re.search(
        r"\| Cortex-M4F, float [^|]*\| ([\d ]+) B \(model (\d+) \+ runtime (\d+)\)[^|]*\| "
        r"(\d+) B \(budget \d+ B: met; (\d+) B measured under QEMU\) \| (\d+) \((\d+)–(\d+)\), "
        r"QEMU \| ≥ ([\d.]+) µs at 168 MHz", readme)
    m7 = re.search(
        r"\| Cortex-M7, double [^|]*\| ([\d ]+) B \(model (\d+) \+ runtime (\d+)\) \| "
        r"(\d+) B [^|]*\| (\d+) \((\d+)–(\d+)\), QEMU \| ≥ ([\d.]+) µs at 216 MHz[^|]*, "
        r"([\d.]+) µs at one instruction per cycle", readme)
    assert m4f and m7, "README's Cortex-M rows changed shape: update this test with them"
    return {"m4f": m4f, "m7": m7}


@needs_qemu
def test_readme_sizes_and_costs_are_this_build(proof):
    """The README's "Sizes and per-step costs" rows for the Cortex-M builds print this
    build's figures: .text reachable from ph15_step (total, model, runtime), the worst static
    stack, the stack measured under QEMU (M4F), the QEMU instruction counts (median, min,
    max of the normal path) and the time estimates derived from them (an audit found them
    stale after runtime changes)."""
    import compare_qemu

    rows = _readme_rows()
    cost = {x["target"]: x for x in cost_report()}
    for name, m in rows.items():
        model, rt, stack, _ = _step_figures(target(name))
        c = cost[name]
        s = c["step_normal"]
        assert int(m.group(1).replace(" ", "")) == model + rt, name
        assert (int(m.group(2)), int(m.group(3)), int(m.group(4))) == (model, rt, stack), name
        k = 6 if name == "m4f" else 5
        assert (int(m.group(k)), int(m.group(k + 1)), int(m.group(k + 2))) == (
            round(s["median"]), round(s["min"]), round(s["max"])), name
        e = c["estimate"]
        assert float(m.group(k + 3)) == round(e["us_lower_bound"], 1), name
        if name == "m7":
            assert float(m.group(k + 4)) == round(e["us_at_1_ipc"], 1)
    run = compare_qemu.run_qemu(
        "qemu-system-arm", OUT / "qemu" / "replay_m4f.elf", float(BUDGETS["qemu"]["timeout_s"])
    )
    assert int(rows["m4f"].group(5)) == run.stack
    proof.record("README rows: " + "; ".join(f"{n}: {m.group(0)[:60]}..." for n, m in
                                              rows.items()))


def _cost_table_rows(cost: dict[str, dict]) -> list[tuple[str, str, str]]:
    """firmware/README.md's instruction table as cost.json gives it (same rounding)."""
    a, b = cost["m4f"], cost["m7"]

    def n(x: float) -> str:
        return f"{round(x)}"

    def mm(r: dict, k: str) -> str:
        v = r[k]
        return f"{n(v['median'])} ({n(v['min'])}–{n(v['max'])})"

    def both(fn) -> tuple[str, str]:
        return fn(a), fn(b)

    rows = [
        ("`ph15_step`, OK, normal path (1998 calls): median",
         *both(lambda r: f"**{n(r['step_normal']['median'])}**")),
        ("min / max", *both(lambda r: f"{n(r['step_normal']['min'])} / "
                                      f"{n(r['step_normal']['max'])}")),
        ("spread (max−min)/median", *both(lambda r: f"{100 * r['step_normal']['spread']:.1f} %")),
        ("with host velocity (998): median (min–max)",
         *both(lambda r: mm(r, "step_normal_host_qd"))),
        ("with the built-in filter (1000): median (min–max)",
         *both(lambda r: mm(r, "step_normal_filter_qd"))),
        ("first call after `ph15_reset`", *both(lambda r: f"{r['step_first_after_reset']}")),
        ("`ph15_step`, REJECTED (the stale sample, 1 call)",
         *both(lambda r: n(r["step_by_status"]["REJECTED"]["median"]))),
        ("trig floor (3 × sin + cos): median (min–max)", *both(lambda r: mm(r, "trig"))),
        ("fused dynamics: median (min–max)", *both(lambda r: mm(r, "dynamics"))),
        ("step / trig floor (medians)", *both(lambda r: f"{r['ratios']['step_over_trig']:.2f}")),
        ("step / dynamics", *both(lambda r: f"{r['ratios']['step_over_dynamics']:.2f}")),
        ("dynamics / trig floor", *both(lambda r: f"{r['ratios']['dynamics_over_trig']:.2f}")),
    ]
    return rows


@needs_qemu
def test_firmware_readme_cost_table_is_this_build(proof):
    """firmware/README.md's table of instructions per call and its time estimates are this
    run's `make -C firmware cost` figures (cost.json), at the table's rounding."""
    cost = {x["target"]: x for x in cost_report()}
    text = (FW / "README.md").read_text()
    for label, m4f, m7 in _cost_table_rows(cost):
        assert f"| {label} | {m4f} | {m7} |" in text, (label, m4f, m7)
    a, b = cost["m4f"], cost["m7"]
    assert (f"{round(a['step_normal']['median'])} / 168 MHz = "
            f"**{a['estimate']['us_at_1_ipc']:.1f} µs** per median step, "
            f"{a['estimate']['max_us_at_1_ipc']:.1f} µs") in text
    assert (f"{round(b['step_normal']['median'])} / 216 MHz = "
            f"{b['estimate']['us_at_1_ipc']:.1f} µs at one instruction per cycle") in text
    assert f"half of that, {b['estimate']['us_lower_bound']:.1f} µs" in text
    proof.record(f"{len(_cost_table_rows(cost))} table rows and 3 estimates match cost.json")
