"""Builds around the float model's own sine/cosine (``ph15_genf_sincos``, derive/trigf.py).

The function is ``static`` in generated/ph15_genf.c, so both helpers compile a translation
unit that includes the generated file itself: what is measured is the emitted code.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from derive import cmodel

GENERATED = cmodel.GENERATED
SWEEP_SRC = Path(__file__).resolve().parent / "trigf_sweep.c"

_WRAPPER = """#include "ph15_genf.c"
void ph15_test_sincosf(float x, float *s, float *c);
void ph15_test_sincosf(float x, float *s, float *c) {
  const ph15_genf_sc r = ph15_genf_sincos(x);
  *s = r.s;
  *c = r.c;
}
"""


def cc() -> str | None:
    return shutil.which("cc") or shutil.which("gcc")


def build_sweep(out_dir: Path, extra_flags: tuple[str, ...] = ()) -> Path:
    """verify/trigf_sweep.c (including generated/ph15_genf.c) as an executable."""
    compiler = cc()
    assert compiler, "no C compiler"
    exe = out_dir / ("trigf_sweep" + "".join(f.replace("=", "_") for f in extra_flags))
    cmd = [
        compiler,
        "-std=c99",
        "-O2",
        "-D_POSIX_C_SOURCE=200809L",
        *extra_flags,
        f"-I{GENERATED}",
        "-o",
        str(exe),
        str(SWEEP_SRC),
        "-lm",
        "-lpthread",
    ]
    subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=120)
    return exe


@dataclass(frozen=True)
class SweepResult:
    n: int
    ulp: dict[str, float]  # "sin"/"cos" -> max error in ulps of the exact value
    at: dict[str, int]  # argument bits of that maximum
    not_cr: dict[str, int]  # results != the double result rounded to float
    dist: dict[str, int]  # max distance from it in float ulps
    mirror_bad: int


def run_sweep(exe: Path, *args: str, timeout: float = 600) -> SweepResult:
    """Run one sweep of trigf_sweep (see its header) and parse its key=value line."""
    threads = str(max(1, min(os.cpu_count() or 1, 16)))
    out = subprocess.run(
        [str(exe), *args, threads], check=True, capture_output=True, text=True, timeout=timeout
    ).stdout
    kv = dict(item.split("=", 1) for item in out.split())
    fns = ("sin", "cos")
    return SweepResult(
        n=int(kv["n"]),
        ulp={f: float(kv[f"{f}_ulp"]) for f in fns},
        at={f: int(kv[f"{f}_at"], 16) for f in fns},
        not_cr={f: int(kv[f"{f}_not_cr"]) for f in fns},
        dist={f: int(kv[f"{f}_dist"]) for f in fns},
        mirror_bad=int(kv["mirror_bad"]),
    )


def sincosf_library(out_dir: Path) -> ctypes.CDLL:
    """A shared library exporting ``ph15_test_sincosf(x, &s, &c)`` = ph15_genf_sincos."""
    compiler = cc()
    assert compiler, "no C compiler"
    src = out_dir / "ph15_test_sincosf.c"
    src.write_text(_WRAPPER)
    lib = out_dir / "libph15_test_sincosf.so"
    subprocess.run(
        [compiler, *cmodel.CFLAGS, "-shared", f"-I{GENERATED}", "-o", str(lib), str(src)],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    )
    dll = ctypes.CDLL(str(lib))
    fn = dll.ph15_test_sincosf
    fn.argtypes = [ctypes.c_float, ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_float)]
    fn.restype = None
    return dll
