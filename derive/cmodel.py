"""ctypes binding of the generated C model (generated/ph15_gen*.c), for tests and benches.

``load()`` compiles both scalar variants into one shared library under build/ (only when
the content of a source or header, the flags or the compiler differ from what the library
was built from: a digest beside it, not file times, so a restored or touched-back file
cannot leave a stale library under test) with the same strict flags the firmware build
uses, then exposes each generated function as a numpy-in, numpy-out call.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import subprocess
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from derive import codegen

GENERATED = codegen.REPO / "generated"
BUILD = codegen.REPO / "build"
SOURCES = ("ph15_gen.c", "ph15_genf.c")

#: Flags required of generated code by the project (issue #2); -O2 as in firmware.
CFLAGS = (
    "-std=c99",
    "-O2",
    "-fPIC",
    "-Wall",
    "-Wextra",
    "-Wpedantic",
    "-Wdouble-promotion",
    "-Werror",
)


def library_path(build_dir: Path = BUILD) -> Path:
    return build_dir / "libph15_gen_test.so"


def build_digest(files: list[Path], cmd: list[str]) -> str:
    """sha256 over the compile command and the bytes of every file it reads."""
    h = hashlib.sha256("\0".join(cmd).encode())
    for p in sorted(files):
        h.update(b"\0" + p.name.encode() + b"\0" + p.read_bytes())
    return h.hexdigest()


def build(build_dir: Path = BUILD, cc: str | None = None) -> Path:
    """Compile generated/*.c into a shared library (skipped when the digest of the sources,
    headers and command equals the one recorded beside the library)."""
    out = library_path(build_dir)
    sources = [GENERATED / s for s in SOURCES]
    headers = sorted(GENERATED.glob("*.h"))
    compiler = cc or os.environ.get("CC", "cc")
    tmp = out.with_suffix(".so.tmp")
    cmd = [compiler, *CFLAGS, "-shared", "-o", str(tmp), *map(str, sources), "-lm"]
    digest = build_digest(sources + headers, cmd)
    stamp = out.with_suffix(".so.sha256")
    if out.exists() and stamp.exists() and stamp.read_text().strip() == digest:
        return out
    build_dir.mkdir(parents=True, exist_ok=True)
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    tmp.replace(out)
    stamp.write_text(digest + "\n")
    return out


@dataclass(frozen=True)
class CFunction:
    """One generated function through its plain-array ``*_eval`` wrapper."""

    fn: ctypes._CFuncPtr  # type: ignore[name-defined]
    dtype: type
    in_sizes: tuple[int, ...]
    out_sizes: tuple[int, ...]

    def __call__(self, *inputs: np.ndarray) -> list[np.ndarray]:
        if len(inputs) != len(self.in_sizes):
            raise TypeError(f"expected {len(self.in_sizes)} inputs, got {len(inputs)}")
        ins = []
        for arr, n in zip(inputs, self.in_sizes, strict=True):
            a = np.ascontiguousarray(arr, dtype=self.dtype).ravel()
            if a.size != n:
                raise ValueError(f"input of size {a.size}, expected {n}")
            ins.append(a)
        outs = [np.zeros(n, dtype=self.dtype) for n in self.out_sizes]
        ptrs = [a.ctypes.data_as(ctypes.c_void_p) for a in ins + outs]
        status = self.fn(*ptrs)
        if status != 0:
            raise RuntimeError(f"generated function returned {status}")
        return outs


@dataclass(frozen=True)
class CModel:
    """All generated functions of one scalar variant."""

    variant: codegen.Variant
    functions: dict[str, CFunction]

    def __getattr__(self, name: str) -> CFunction:
        try:
            return self.functions[name]
        except KeyError as exc:
            raise AttributeError(name) from exc


@cache
def _library() -> ctypes.CDLL:
    return ctypes.CDLL(str(build()))


def load(variant: codegen.Variant = codegen.DOUBLE) -> CModel:
    """Bind every generated function of ``variant`` (compiling first if needed)."""
    lib = _library()
    dtype = np.float64 if variant.real == "double" else np.float32
    sizes = codegen.casadi_functions()
    functions: dict[str, CFunction] = {}
    for spec in codegen.FUNCTIONS:
        f = sizes[spec.name]
        fn = getattr(lib, f"{variant.prefix}_{spec.name}_eval")
        n_args = len(spec.inputs) + len(spec.outputs)
        fn.argtypes = [ctypes.c_void_p] * n_args
        fn.restype = ctypes.c_int
        functions[spec.name] = CFunction(
            fn,
            dtype,
            tuple(f.size1_in(i) for i in range(f.n_in())),
            tuple(f.size1_out(i) for i in range(f.n_out())),
        )
    return CModel(variant, functions)
