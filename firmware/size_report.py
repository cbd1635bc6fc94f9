#!/usr/bin/env python3
"""Size and stack report of the Cortex-M builds, with budgets (stdlib only).

For each target directory (``build/firmware/<target>/``, made by firmware/Makefile) this
reads

* the objects' sizes (``arm-none-eabi-size``: .text/.data/.bss per object as compiled),
* the footprint image ``baremetal_isr.elf`` and its link map: what the linker kept after
  ``--gc-sections``, per object and per symbol (``arm-none-eabi-nm -S``), and which
  library members were pulled in and for which symbol,
* the ``.ci`` call graphs of ``-fcallgraph-info=su`` (each node carries its static frame
  size, the ``.su`` figure) for the runtime, the generated model and the example,
* the disassembly (``arm-none-eabi-objdump -d``) of the library functions the image
  links (newlib's libm/libc are not built with -fstack-usage): their frames are the sum
  of the prologue's pushes and ``sub sp`` (an over-estimate if a function pushes on two
  exclusive paths) and their calls are the ``bl``/tail ``b`` to other functions,

and prints

* per object: .text/.data/.bss as compiled and as linked, with totals,
* .text of the model (generated code) and of the runtime reachable from ``ph15_step``
  (the 1 kHz path, "model + step"), and what ph15_init/ph15_reset add,
* the library members linked (libm, libc, libgcc) and the symbols that pulled them,
* the worst stack depth of every public function of ph15.h (own frame + deepest callee
  chain, library callees included; no recursion is allowed), with the chain, and of the
  example's SysTick ISR including the exception frame (Armv7-M with FPU: 26 words + the
  alignment word = 108 B when the interrupted context used the FPU),

then checks the budgets of firmware/budgets.toml and exits 1 naming every violated one.
"""

from __future__ import annotations

import argparse
import fnmatch
import re
import subprocess
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HEADER = ROOT / "runtime" / "include" / "ph15" / "ph15.h"
IMAGE = "baremetal_isr"
ISR = "SysTick_Handler"
RESET = "Reset_Handler"
MAIN = "main"
RESERVE_SYMBOL = "_stack_reserve"
#: Armv7-M exception entry with an FP context (B1.5.7): 8 basic + 18 FP words + 1 align
EXC_FRAME_FP = 4 * (8 + 18 + 1)


def out(line: str = "") -> None:
    sys.stdout.write(line + "\n")


def run(cmd: list[str]) -> str:
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


# --------------------------------------------------------------------------------------
# link map
# --------------------------------------------------------------------------------------


@dataclass
class InputSection:
    name: str
    addr: int
    size: int
    obj: str  # "/path/libph15.a(ph15_step.o)" or "/path/app/baremetal_isr.o"


def kind_of(section: str) -> str | None:
    if section.startswith((".text", ".rodata", ".isr_vector", ".ARM.ex", ".glue", ".vfp11")):
        return "text"
    if section.startswith(".data"):
        return "data"
    if section.startswith((".bss", "COMMON")):
        return "bss"
    return None


def category(obj: str) -> str:
    m = re.search(r"([^/]+)\.a\(([^)]+)\)$", obj)
    if m:
        lib, member = m.groups()
        if lib == "libph15":
            return "model" if member.startswith("ph15_gen") else "runtime"
        return lib  # libm, libc, libgcc, ...
    return "app" if "/app/" in obj else Path(obj).name


def member_name(obj: str) -> str:
    m = re.search(r"\(([^)]+)\)$", obj)
    return m.group(1) if m else Path(obj).name


def parse_map(path: Path) -> tuple[list[InputSection], list[tuple[str, str, str]]]:
    """Input sections kept in the image, and (archive member, referencing file, symbol)."""
    text = path.read_text()
    pulled: list[tuple[str, str, str]] = []
    head, _, rest = text.partition("Linker script and memory map")
    if "Archive member included" in head:
        block = head.split("Archive member included to satisfy reference by file (symbol)")[1]
        block = re.split(r"\n(?:Discarded input sections|Memory Configuration|"
                         r"Allocating common symbols)", block)[0]
        lines = [ln for ln in block.splitlines() if ln.strip()]
        for a, b in zip(lines[0::2], lines[1::2], strict=False):
            m = re.match(r"\s+(\S+) \((.+)\)$", b)
            if m:
                pulled.append((a.strip(), m.group(1), m.group(2)))
    sections: list[InputSection] = []
    pending: str | None = None
    one = re.compile(r"^ (\.\S+|COMMON)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    name_only = re.compile(r"^ (\.\S+|COMMON)\s*$")
    cont = re.compile(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    for ln in rest.splitlines():
        m = one.match(ln)
        if m:
            name, addr, size, obj = m.groups()
            pending = None
        else:
            m2 = name_only.match(ln)
            if m2:
                pending = m2.group(1)
                continue
            m3 = cont.match(ln) if pending else None
            if not m3:
                pending = None
                continue
            name = pending
            addr, size, obj = m3.groups()
            pending = None
        sz = int(size, 16)
        if sz and kind_of(name) and not obj.startswith("load address"):
            sections.append(InputSection(name, int(addr, 16), sz, obj.strip()))
    return sections, pulled


# --------------------------------------------------------------------------------------
# symbols, call graph, stack
# --------------------------------------------------------------------------------------


@dataclass
class Func:
    key: str  # unique: "name" for globals, "member:name" for file-local functions
    name: str
    obj: str  # object (member) name
    cat: str
    size: int = 0  # .text bytes in the image (0: not linked)
    frame: int | None = None  # static stack frame [B]
    frame_src: str = ""  # "su" (gcc) or "disasm" (prologue estimate)
    dynamic: bool = False
    calls: set[str] = field(default_factory=set)


def parse_nm(nm: str, elf: Path, sections: list[InputSection]) -> list[tuple[str, int, int, str]]:
    """(name, addr, size, obj) of the image's function symbols."""
    rows = []
    spans = sorted((s.addr, s.addr + s.size, s.obj) for s in sections)
    for ln in run([nm, "-S", "--defined-only", str(elf)]).splitlines():
        parts = ln.split()
        if len(parts) != 4 or parts[2] not in "tTwW":
            continue
        addr, size, name = int(parts[0], 16) & ~1, int(parts[1], 16), parts[3]
        obj = next((o for a, b, o in spans if a <= addr < b), "?")
        rows.append((name, addr, size, obj))
    return rows


CI_NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
CI_EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')


def ci_key(title: str, member: str) -> str:
    if ":" in title:  # file-local: "<source path>:<name>"
        return f"{member}:{title.rsplit(':', 1)[1]}"
    return title


def parse_ci(files: list[Path]) -> tuple[dict[str, tuple[int, bool]], dict[str, set[str]],
                                         dict[str, str]]:
    """frames {key: (bytes, dynamic)}, edges {key: {key}}, key -> object member."""
    frames: dict[str, tuple[int, bool]] = {}
    edges: dict[str, set[str]] = {}
    owner: dict[str, str] = {}
    for f in files:
        member = f.with_suffix(".o").name
        txt = f.read_text()
        for title, label in CI_NODE.findall(txt):
            m = re.search(r"\\n(\d+) bytes \(([^)]*)\)", label)
            if m:  # defined here (externals have no size)
                key = ci_key(title, member)
                frames[key] = (int(m.group(1)), "dynamic" in m.group(2))
                owner[key] = member
        for src, dst in CI_EDGE.findall(txt):
            edges.setdefault(ci_key(src, member), set()).add(ci_key(dst, member))
    return frames, edges, owner


PUSH = re.compile(r"^\s*(push|stmdb\s+sp!,|vpush|vstmdb\s+sp!,)\s*\{([^}]*)\}")
SUBSP = re.compile(r"^\s*sub(?:\.w|w)?\s+sp,\s*(?:sp,\s*)?#(\d+)")
STRPRE = re.compile(r"^\s*str(?:\.w)?\s+\w+,\s*\[sp,\s*#-(\d+)\]!")
DYNSP = re.compile(r"^\s*(sub|mov)(?:\.w)?\s+sp,\s*(?:sp,\s*)?r\d+")
CALL = re.compile(r"^\s*(bl|b(?:\.[nw])?|b\w\w(?:\.[nw])?)\s+[0-9a-f]+ <([^+>]+)>")


#: builtins GCC may expand inline, leaving a call-graph edge without a function node
INLINE_BUILTINS = frozenset({"memset", "memcpy", "memmove", "__builtin_memset",
                             "__builtin_memcpy", "__builtin_memmove"})


def reg_bytes(regs: str) -> int:
    n = 0
    for part in regs.split(","):
        part = part.strip()
        m = re.match(r"([rsd])(\d+)-[rsd](\d+)$", part)
        width = 8 if part.startswith("d") else 4
        n += width * (int(m.group(3)) - int(m.group(2)) + 1) if m else width
    return n


def parse_disasm(objdump: str, elf: Path) -> dict[str, tuple[int, bool, set[str]]]:
    """name -> (frame estimate, dynamic, callees) from the image's disassembly."""
    res: dict[str, tuple[int, bool, set[str]]] = {}
    cur: str | None = None
    frame, dyn, calls = 0, False, set()
    for ln in run([objdump, "-d", "--no-show-raw-insn", str(elf)]).splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", ln)
        if m:
            if cur is not None:
                res[cur] = (frame, dyn, calls)
            cur, frame, dyn, calls = m.group(1), 0, False, set()
            continue
        if cur is None or ":\t" not in ln:
            continue
        ins = ln.split(":\t", 1)[1]
        if pm := PUSH.match(ins):
            frame += reg_bytes(pm.group(2))
        elif sm := SUBSP.match(ins):
            frame += int(sm.group(1))
        elif st := STRPRE.match(ins):
            frame += int(st.group(1))
        elif DYNSP.match(ins):
            dyn = True
        if cm := CALL.match(ins):
            if cm.group(2) != cur:
                calls.add(cm.group(2))
    if cur is not None:
        res[cur] = (frame, dyn, calls)
    return res


def public_functions() -> list[str]:
    names = []
    for ln in HEADER.read_text().splitlines():
        s = ln.strip()
        if s.startswith(("/*", "*", "#", "typedef", "}")):
            continue
        names += re.findall(r"\b(ph15_[a-z0-9_]+)\s*\(", s)
    return sorted(set(names))


# --------------------------------------------------------------------------------------
# one target
# --------------------------------------------------------------------------------------


@dataclass
class Target:
    name: str
    objects: list[tuple[str, int, int, int]]  # compiled: member, text, data, bss
    linked: dict[str, dict[str, int]]  # member -> kind -> bytes (kept in the image)
    linked_cat: dict[str, dict[str, int]]
    pulled: list[tuple[str, str, str]]
    funcs: dict[str, Func]
    symbols: set[str]
    stack_reserve: int | None = None  # cortexm.ld's _stack_reserve [B], from the image
    worst: dict[str, tuple[int, list[str]]] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)

    def closure(self, roots: list[str]) -> set[str]:
        seen: set[str] = set()
        todo = [r for r in roots if r in self.funcs]
        while todo:
            k = todo.pop()
            if k in seen:
                continue
            seen.add(k)
            todo += [c for c in self.funcs[k].calls if c in self.funcs]
        return seen

    def stack(self, key: str, trail: tuple[str, ...] = ()) -> tuple[int, list[str]]:
        if key in self.worst:
            return self.worst[key]
        if key in trail:
            self.problems.append("recursion: " + " -> ".join((*trail, key)))
            return 0, [key]
        f = self.funcs.get(key)
        if f is None or f.frame is None:
            self.problems.append(f"no stack figure for {key}")
            return 0, [key]
        if f.dynamic:
            self.problems.append(f"dynamic stack allocation in {key}")
        best, chain = 0, []
        for c in sorted(f.calls):
            d, ch = self.stack(c, (*trail, key))
            if d > best:
                best, chain = d, ch
        self.worst[key] = (f.frame + best, [key, *chain])
        return self.worst[key]


def load_target(d: Path, tools: argparse.Namespace) -> Target:
    name = d.name
    objs = sorted([*d.glob("rt/*.o"), *d.glob("gen/*.o"), *d.glob("app/*.o")])
    compiled = []
    for o in objs:
        ln = run([tools.size, str(o)]).splitlines()[1].split()
        compiled.append((o.name, int(ln[0]), int(ln[1]), int(ln[2])))
    sections, pulled = parse_map(d / f"{IMAGE}.map")
    linked: dict[str, dict[str, int]] = {}
    linked_cat: dict[str, dict[str, int]] = {}
    for s in sections:
        k = kind_of(s.name)
        assert k is not None
        for table, key in ((linked, member_name(s.obj)), (linked_cat, category(s.obj))):
            row = table.setdefault(key, {"text": 0, "data": 0, "bss": 0})
            row[k] += s.size
    elf = d / f"{IMAGE}.elf"
    funcs: dict[str, Func] = {}
    frames, edges, owner = parse_ci(sorted(d.glob("*/*.ci")))
    local_names = {}
    for key, member in owner.items():
        if ":" in key:
            local_names.setdefault((member, key.split(":", 1)[1]), key)
    symbols: set[str] = set()
    for sym, _addr, size, obj in parse_nm(tools.nm, elf, sections):
        symbols.add(sym)
        member = member_name(obj)
        key = local_names.get((member, sym), sym)
        funcs[key] = Func(key, sym, member, category(obj), size)
    for key, (fr, dyn) in frames.items():
        f = funcs.get(key)
        if f is None:  # not linked (gc'ed); keep its frame for the object-level graph
            f = funcs[key] = Func(key, key.split(":")[-1], owner[key],
                                  "model" if owner[key].startswith("ph15_gen") else "runtime")
        f.frame, f.dynamic, f.frame_src = fr, dyn, "su"
        f.calls = set(edges.get(key, set()))
    dis = parse_disasm(tools.objdump, elf)
    for f in funcs.values():
        if f.frame is None and f.name in dis:
            fr, dyn, calls = dis[f.name]
            f.frame, f.dynamic, f.frame_src, f.calls = fr, dyn, "disasm", set(calls)
    problems = prune_call_edges(funcs)
    return Target(name, compiled, linked, linked_cat, pulled, funcs, symbols,
                  stack_reserve=absolute_symbol(tools.nm, elf, RESERVE_SYMBOL),
                  problems=problems)


def absolute_symbol(nm: str, elf: Path, name: str) -> int | None:
    """The value of an absolute linker-script symbol (nm type A), or None."""
    for ln in run([nm, str(elf)]).splitlines():
        parts = ln.split()
        if len(parts) == 3 and parts[1] in ("A", "a") and parts[2] == name:
            return int(parts[0], 16)
    return None


def main_stack(t: Target) -> tuple[int, str] | None:
    """Worst depth of the main stack (MSP) of the footprint image [B] and how it arises, or
    None when the image has no Reset_Handler/main/ISR. Two phases (examples/
    baremetal_isr.c): before SysTick is enabled, Reset_Handler -> main -> the deepest
    library call (ph15_init, ph15_reset); afterwards main's loop calls nothing but wfi (the
    QEMU build's finish() runs after SysTick is stopped), so the ISR with its FP exception
    frame sits on Reset_Handler's and main's own frames."""
    need = (RESET, MAIN, ISR)
    if any(k not in t.funcs or t.funcs[k].frame is None for k in need):
        return None
    before, chain = t.stack(RESET)
    isr_d, _ = t.stack(ISR)
    frames = (t.funcs[RESET].frame or 0) + (t.funcs[MAIN].frame or 0)
    during = frames + isr_d + EXC_FRAME_FP
    if before >= during:
        return before, "before SysTick: " + " > ".join(t.funcs[c].name for c in chain
                                                        if c in t.funcs)
    return during, (f"in the ISR: {RESET} + {MAIN} frames {frames} B + {ISR} {isr_d} B + "
                    f"exception frame {EXC_FRAME_FP} B")


def prune_call_edges(funcs: dict[str, Func]) -> list[str]:
    """Drop call-graph edges to builtins the compiler expanded inline (memset: no node);
    return a problem for every other edge without a function node (an indirect call, gcc's
    __indirect_call, a callee with no symbol or frame): dropping it silently would
    under-count the stack (an audit finding: a call through a pointer to a 2 KiB frame was
    reported as 408 B)."""
    problems: list[str] = []
    for f in funcs.values():
        for c in sorted(f.calls - set(funcs)):
            if c.split(":")[-1] not in INLINE_BUILTINS:
                problems.append(f"call graph edge {f.key} -> {c} has no function node "
                                "(indirect call or unknown callee): stack not bounded")
        f.calls = {c for c in f.calls if c in funcs}
    return problems


def fmt_row(cols: list[str], widths: list[int]) -> str:
    return "  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(cols, widths,
                                                                                   strict=True)))


def report(t: Target, budgets: dict) -> list[str]:
    out(f"=== {t.name} ===")
    w = [22, 8, 8, 8, 10, 10, 10]
    out(fmt_row(["object", "text", "data", "bss", "text(lnk)", "data(lnk)", "bss(lnk)"], w))
    tot = [0] * 6
    for member, tx, da, bs in t.objects:
        ln = t.linked.get(member, {"text": 0, "data": 0, "bss": 0})
        vals = [tx, da, bs, ln["text"], ln["data"], ln["bss"]]
        tot = [a + b for a, b in zip(tot, vals, strict=True)]
        out(fmt_row([member, *map(str, vals)], w))
    out(fmt_row(["total (ours)", *map(str, tot)], w))
    out("linked image by origin (text / data / bss):")
    img = {"text": 0, "data": 0, "bss": 0}
    for cat in sorted(t.linked_cat):
        row = t.linked_cat[cat]
        out(f"  {cat:<10} {row['text']:>7} {row['data']:>6} {row['bss']:>6}")
        for k in img:
            img[k] += row[k]
    out(f"  {'image':<10} {img['text']:>7} {img['data']:>6} {img['bss']:>6}")

    step = t.closure(["ph15_step"])
    init = t.closure(["ph15_config_default", "ph15_init", "ph15_reset"]) - step

    def text_of(keys: set[str], cats: tuple[str, ...]) -> int:
        return sum(t.funcs[k].size for k in keys if t.funcs[k].cat in cats)

    model_step = text_of(step, ("model",))
    rt_step = text_of(step, ("runtime",))
    lib_step = sum(t.funcs[k].size for k in step if t.funcs[k].cat.startswith("lib"))
    model_all = t.linked_cat.get("model", {}).get("text", 0)
    rt_all = t.linked_cat.get("runtime", {}).get("text", 0)
    out(f".text reachable from ph15_step: model {model_step} + runtime {rt_step} = "
        f"{model_step + rt_step} B (libm/libc on that path: {lib_step} B)")
    out(f".text model in the image (incl. lump for ph15_init): {model_all} B; runtime in the "
        f"image: {rt_all} B; init/reset-only code: "
        f"{text_of(init, ('model', 'runtime'))} B")
    big = sorted((t.funcs[k] for k in step), key=lambda f: -f.size)[:8]
    out("largest on the step path: " + ", ".join(f"{f.name} {f.size}" for f in big))
    libs = [(m, ref, sym) for m, ref, sym in t.pulled if "libph15" not in m]
    out("library members linked (member <- referenced by (symbol)):")
    for m, ref, sym in libs:
        out(f"  {member_name(m):<22} <- {member_name(ref)} ({sym})")

    out("worst stack per public function (own frame + deepest callee chain):")
    pubs = public_functions()
    for p in pubs:
        if p not in t.funcs or t.funcs[p].frame is None:
            continue
        d, chain = t.stack(p)
        out(f"  {p:<24} {d:>5} B  " + " > ".join(
            f"{t.funcs[c].name}({t.funcs[c].frame}"
            f"{'*' if t.funcs[c].frame_src == 'disasm' else ''})" for c in chain
            if c in t.funcs))
    isr_d = None
    if ISR in t.funcs:
        isr_d, _ = t.stack(ISR)
        out(f"  {ISR} (example ISR) {isr_d} B + exception frame {EXC_FRAME_FP} B = "
            f"{isr_d + EXC_FRAME_FP} B")
    out("  (* frame estimated from the disassembly: library code without -fstack-usage)")
    msp = main_stack(t)
    if msp is not None:
        out(f"  main stack (MSP) of the image: {msp[0]} B, {msp[1]}; linker reserve "
            f"{RESERVE_SYMBOL} = {t.stack_reserve} B")

    # ---- budgets ----------------------------------------------------------------------
    b = budgets.get(t.name, {})
    fails: list[str] = [f"{t.name}: {p}" for p in sorted(set(t.problems))]
    step_stack = t.stack("ph15_step")[0] if "ph15_step" in t.funcs else None
    checks = {
        "text_step": model_step + rt_step,
        "text_image": img["text"],
        "data_image": img["data"],
        "bss_image": img["bss"],
        "stack_step": step_stack,
        "stack_public": max((t.stack(p)[0] for p in pubs if p in t.funcs
                             and t.funcs[p].frame is not None), default=0),
        "stack_isr": None if isr_d is None else isr_d + EXC_FRAME_FP,
    }
    fails += main_stack_problems(t, msp)
    out("budgets (budgets.toml [" + t.name + "]):")
    for key, value in checks.items():
        limit = b.get(key)
        if limit is None or value is None:
            continue
        ok = value <= limit
        out(f"  {key:<14} {value:>7} <= {limit:<7} {'ok' if ok else 'EXCEEDED'}")
        if not ok:
            fails.append(f"{t.name}: {key} = {value} B exceeds the budget {limit} B "
                         f"(firmware/budgets.toml [{t.name}] {key})")
    allowed = b.get("libc_allowed")
    if allowed is not None:
        ours = ("runtime", "model", "app")
        for m, ref, sym in t.pulled:
            if category(m) != "libc":
                continue
            direct = category(ref) in ours
            if direct and sym not in allowed:
                fails.append(f"{t.name}: libc member {member_name(m)} ({sym}) pulled in by "
                             f"{member_name(ref)}; allowed: {allowed} (budgets.toml "
                             f"[{t.name}] libc_allowed)")
            out(f"  libc {member_name(m):<16} ({sym}) "
                + ("direct, allowed" if direct and sym in allowed else
                   "direct, NOT ALLOWED" if direct else f"via {member_name(ref)} (libm)"))
    for pat in b.get("forbidden_symbols", []):
        hits = sorted(s for s in t.symbols if fnmatch.fnmatchcase(s, pat))
        out(f"  forbidden {pat!r:<14} {'linked: ' + ', '.join(hits) if hits else 'absent'}")
        if hits:
            fails.append(f"{t.name}: forbidden symbol(s) linked: {', '.join(hits)} "
                         f"(pattern {pat!r}, budgets.toml [{t.name}] forbidden_symbols)")
    out()
    return fails


def main_stack_problems(t: Target, msp: tuple[int, str] | None) -> list[str]:
    """The image's main stack must fit the RAM cortexm.ld keeps free for it (its ASSERT
    only checks that .data + .bss + the reserve fit the RAM): not a budgets.toml key, the
    linker script's own figure, checked for every target."""
    if msp is None:
        return []
    if t.stack_reserve is None:
        return [f"{t.name}: the image has no {RESERVE_SYMBOL} symbol (firmware/examples/"
                f"cortexm.ld): the main stack cannot be checked"]
    if msp[0] > t.stack_reserve:
        return [f"{t.name}: main stack {msp[0]} B ({msp[1]}) exceeds the linker script's "
                f"{RESERVE_SYMBOL} = {t.stack_reserve} B (firmware/examples/cortexm.ld)"]
    return []


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("targets", nargs="+")
    ap.add_argument("--out", type=Path, required=True, help="build/firmware")
    ap.add_argument("--budgets", type=Path, required=True)
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    args = ap.parse_args()
    budgets = tomllib.loads(args.budgets.read_text())
    fails: list[str] = []
    for name in args.targets:
        fails += report(load_target(args.out / name, args), budgets)
    if fails:
        out("FIRMWARE BUDGET CHECK FAILED:")
        for f in fails:
            out("  " + f)
        return 1
    out("firmware budgets: all met")
    return 0


if __name__ == "__main__":
    sys.exit(main())
