"""The installed C runtime is a self-contained, Python-free package (issue #6).

One module-scoped fixture configures, builds and installs runtime/ (tests off) into a
temporary prefix with every ``python*`` on PATH replaced by a shim that records its use,
then MOVES the installed tree elsewhere (so nothing can lean on the build tree, the source
tree or the configure-time prefix). Separate consumer projects are then built against the
moved tree only: packaging/consumer_cmake with ``find_package(ph15)`` (copied out of the
repository first) and the same source with ``cc $(pkg-config --cflags --libs ph15[f])``.
Each consumer runs one ph15_step; its printed (hexadecimal, exact) results are compared
bit for bit with the same step driven through ph15rt on the installed shared library, and
its tip position / det J with the closed forms of phantom_model.md §1.1.
"""

from __future__ import annotations

import math
import os
import shlex
import shutil
import stat
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CONSUMER = REPO / "packaging" / "consumer_cmake"
CONSUMER_SRC = CONSUMER / "ph15_consumer.c"
STRICT_C = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion",
            "-Wdouble-promotion", "-Werror"]
PYTHON_NAMES = ("python", "python3", "python3.11", "python3.12", "python3.13")
TIMEOUT = 600

Q0 = (0.1, 0.2, 0.3)  # the consumer's joint angles [rad] (ph15_consumer.c)
X_D = (0.01, 0.0, 0.0)  # its desired tip position [m]

pytestmark = pytest.mark.skipif(
    any(shutil.which(t) is None for t in ("cmake", "cc", "pkg-config")),
    reason="cmake, cc and pkg-config are needed to build and consume the runtime "
           "(.ci/run installs them)",
)


@dataclass
class Install:
    prefix: Path  # the moved installed tree (the only thing consumers may use)
    libdir: Path
    build: Path
    stage: Path  # configure-time prefix (deleted after the move)
    env: dict[str, str]
    marker: Path  # written by a python shim if anything ran Python
    build_seconds: float


def _run(cmd: list[str], env: dict[str, str], cwd: Path | None = None) -> str:
    r = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True,
                       timeout=TIMEOUT, check=False)
    assert r.returncode == 0, (
        f"{shlex.join(cmd)} failed ({r.returncode}):\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}")
    return r.stdout


def _poisoned_env(root: Path) -> tuple[dict[str, str], Path]:
    """PATH with every python name shadowed by a shim that records the call and fails."""
    shims = root / "python-shims"
    shims.mkdir()
    marker = root / "python-was-called"
    for name in PYTHON_NAMES:
        shim = shims / name
        shim.write_text(f'#!/bin/sh\necho "{name} $*" >> "{marker}"\nexit 127\n')
        shim.chmod(shim.stat().st_mode | stat.S_IXUSR)
    venv_bin = str(REPO / ".venv" / "bin")
    path = [p for p in os.environ.get("PATH", "").split(os.pathsep) if p and p != venv_bin]
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTHON", "VIRTUAL_ENV", "PKG_CONFIG", "CMAKE_"))}
    env["PATH"] = os.pathsep.join([str(shims), *path])
    return env, marker


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Install:
    import time

    root = tmp_path_factory.mktemp("ph15pkg")
    env, marker = _poisoned_env(root)
    build, stage, prefix = root / "build", root / "stage", root / "relocated" / "ph15"
    t0 = time.perf_counter()
    _run(["cmake", "-S", str(REPO / "runtime"), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
          "-DPH15_BUILD_TESTS=OFF", f"-DCMAKE_INSTALL_PREFIX={stage}"], env)
    _run(["cmake", "--build", str(build), "-j2"], env)
    _run(["cmake", "--install", str(build)], env)
    seconds = time.perf_counter() - t0
    prefix.parent.mkdir(parents=True)
    shutil.move(str(stage), str(prefix))  # relocate: the configure-time prefix is gone
    pcs = sorted(prefix.glob("**/pkgconfig/ph15.pc"))
    assert len(pcs) == 1, f"expected one ph15.pc under {prefix}, found {pcs}"
    return Install(prefix, pcs[0].parent.parent, build, stage, env, marker, seconds)


def _assert_no_python(inst: Install) -> None:
    assert not inst.marker.exists(), (
        "Python was run while building/installing/consuming the C runtime:\n"
        + inst.marker.read_text())


# --------------------------------------------------------------------------------------
# The installed tree
# --------------------------------------------------------------------------------------


def test_installed_tree_is_exactly_the_c_package(installed: Install, proof) -> None:
    """The install holds exactly headers, libraries, CMake and pkg-config files and the
    licence, with no Python, no reference to the source/build tree, and its building ran
    no Python."""
    p, lib = installed.prefix, installed.libdir
    libdir = lib.relative_to(p).as_posix()
    files = sorted(f.relative_to(p).as_posix() for f in p.rglob("*")
                   if f.is_file() or f.is_symlink())
    expected = sorted([
        "include/ph15/ph15.h", "include/ph15/ph15_update.h",
        "include/ph15/ph15_gen_params.h", "include/ph15/ph15_gen.h",
        "include/ph15/ph15_genf.h", "share/doc/ph15/LICENSE",
        *(f"{libdir}/{n}" for n in ("libph15.a", "libph15f.a", "pkgconfig/ph15.pc",
                                    "pkgconfig/ph15f.pc", "cmake/ph15/ph15Config.cmake",
                                    "cmake/ph15/ph15ConfigVersion.cmake",
                                    "cmake/ph15/ph15Targets.cmake",
                                    "cmake/ph15/ph15Targets-release.cmake")),
        *(f"{libdir}/{f.name}" for f in lib.glob("libph15*.so*")),
    ])
    assert files == expected
    # shared libraries: libph15.so -> libph15.so.<ABI> (soname) -> libph15.so.<version>
    abi = _read_define(REPO / "runtime" / "include" / "ph15" / "ph15.h", "PH15_ABI_VERSION")
    for name in ("libph15", "libph15f"):
        link = lib / f"{name}.so"
        assert link.is_symlink() and os.readlink(link) == f"{name}.so.{abi}"
        assert (lib / f"{name}.so.{abi}").resolve().is_file()
    # headers are the sources, byte for byte
    for rel, src in (("ph15.h", REPO / "runtime/include/ph15/ph15.h"),
                     ("ph15_update.h", REPO / "runtime/include/ph15/ph15_update.h"),
                     ("ph15_gen_params.h", REPO / "generated/ph15_gen_params.h"),
                     ("ph15_gen.h", REPO / "generated/ph15_gen.h"),
                     ("ph15_genf.h", REPO / "generated/ph15_genf.h")):
        assert (p / "include/ph15" / rel).read_bytes() == src.read_bytes(), rel
    # no Python anywhere, and nothing points back at the source, build or staging tree
    forbidden = [str(REPO).encode(), str(installed.build).encode(), str(installed.stage).encode()]
    for f in p.rglob("*"):
        if not f.is_file() or f.is_symlink():
            continue
        assert f.suffix not in {".py", ".pyc", ".pyd", ".pth", ".pyi"}, f
        data = f.read_bytes()
        assert not (data.startswith(b"#!") and b"python" in data.split(b"\n", 1)[0]), f
        for s in forbidden:
            assert s not in data, f"{f} mentions {s.decode()}"
    _assert_no_python(installed)
    proof.record(f"{len(files)} installed files (libdir {libdir}), soname ABI {abi}; "
                 f"configure+build+install {installed.build_seconds:.1f} s with python* "
                 "shadowed by recording shims: none called")


def _read_define(header: Path, name: str) -> int:
    for line in header.read_text().splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[0] == "#define" and parts[1] == name:
            return int(parts[2].rstrip("uU"))
    raise AssertionError(f"{name} not in {header}")


# --------------------------------------------------------------------------------------
# Consumers
# --------------------------------------------------------------------------------------


def _parse(stdout: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for line in stdout.splitlines():
        key, *vals = line.split()
        out[key] = vals
    return out


def _reference(inst: Install, precision: str) -> dict[str, object]:
    """The consumer's step driven through ph15rt on the INSTALLED shared library."""
    import numpy as np

    from ph15rt import Controller, open_library

    name = "libph15.so" if precision == "double" else "libph15f.so"
    lib = open_library(precision, inst.libdir / name)
    cfg = lib.config_default()
    c = Controller(cfg, library=lib)
    c.reset(Q0, 0)
    status, out = c.step(Q0, 1e-3, sample_id=1, x_d=X_D)
    l1, l2 = float(cfg.p_model[1]), float(cfg.p_model[2])  # PH15_P_L1, PH15_P_L2
    return {"status": int(status), "out": out, "l1": l1, "l2": l2,
            "dtau": np.asarray(cfg.dtau_max[:], dtype=float), "version": lib.version}


def _check_consumer(stdout: str, inst: Install, precision: str, proof, what: str) -> None:
    got = _parse(stdout)
    ref = _reference(inst, precision)
    out = ref["out"]
    assert got["version"] == ref["version"].split()
    assert got["real"] == ["8" if precision == "double" else "4"]
    assert int(got["status"][0]) == ref["status"] == 0, got["status"]
    for key in ("tau", "tau_imp", "x"):
        vals = [float.fromhex(v) for v in got[key]]
        assert vals == [float(v) for v in getattr(out, key)], key  # bit for bit
    det_j = float.fromhex(got["det_J"][0])
    assert det_j == float(out.det_J)
    assert int(got["flags"][0]) == int(out.flags) and int(got["cycles"][0]) == 1
    # physics, independently: FK and det J closed forms (phantom_model.md §1.1; README)
    l1, l2 = ref["l1"], ref["l2"]
    q1, q2, q3 = Q0
    r = l1 * math.cos(q2) + l2 * math.sin(q3)
    x_cf = [math.sin(q1) * r, l2 - l2 * math.cos(q3) + l1 * math.sin(q2), -l1 + math.cos(q1) * r]
    det_cf = l1 * l2 * r * math.cos(q2 - q3)
    tol = 1e-14 if precision == "double" else 2e-6
    x_err = max(abs(a - float.fromhex(b)) for a, b in zip(x_cf, got["x"], strict=True))
    assert x_err < tol
    assert abs(det_j - det_cf) < tol * 0.1
    # first cycle after reset: torque starts from 0, rate-limited to dtau_max * dt
    tau = [float.fromhex(v) for v in got["tau"]]
    bound = ref["dtau"] * 1e-3 * (1 + 1e-6)
    assert all(abs(t) <= b for t, b in zip(tau, bound, strict=True))
    assert all(math.isfinite(t) for t in tau)
    proof.record(f"{what}: status OK, tau/tau_imp/x/det_J/flags bit-identical to ph15rt on "
                 f"the installed .so; |x - FK(q)| = {x_err:.1e} m, det J {det_j:.6e} m^3, "
                 f"max|tau| {max(abs(t) for t in tau):.4f} N m")


def _copy_consumer(root: Path) -> Path:
    dst = root / "consumer_src"
    if not dst.exists():
        shutil.copytree(CONSUMER, dst, ignore=shutil.ignore_patterns("build*"))
    return dst


@pytest.mark.parametrize("target", ["ph15", "ph15f", "ph15_shared", "ph15f_shared"])
def test_cmake_consumer(installed: Install, target: str, tmp_path: Path, proof) -> None:
    """A separate CMake project (find_package(ph15 0.1 REQUIRED), linking ph15::<target>)
    builds with the strict flags against the moved install only and runs one ph15_step
    whose output matches the runtime bit for bit (PH15_USE_FLOAT propagated for ph15f)."""
    src = _copy_consumer(tmp_path)
    bld = tmp_path / "b"
    log = _run(["cmake", "-S", str(src), "-B", str(bld), "-DCMAKE_BUILD_TYPE=Release",
                f"-DCMAKE_PREFIX_PATH={installed.prefix}", f"-DPH15_TARGET={target}",
                "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"], installed.env)
    assert f"from {installed.libdir}/cmake/ph15" in log
    _run(["cmake", "--build", str(bld)], installed.env)
    exe = bld / "ph15_consumer"
    if target.endswith("_shared"):  # linked against the installed .so (build RPATH)
        ldd = _run(["ldd", str(exe)], installed.env) if shutil.which("ldd") else ""
        name = "libph15f.so" if "ph15f" in target else "libph15.so"
        assert not ldd or f"{installed.libdir}/{name}" in ldd, ldd
    stdout = _run([str(exe)], installed.env)
    precision = "float" if target.startswith("ph15f") else "double"
    _check_consumer(stdout, installed, precision, proof, f"cmake ph15::{target}")
    _assert_no_python(installed)


@pytest.mark.parametrize("pc", ["ph15", "ph15f"])
def test_pkgconfig_consumer(installed: Install, pc: str, tmp_path: Path, proof) -> None:
    """`cc -std=c99 <strict flags> ph15_consumer.c $(pkg-config --cflags --libs <pc>)` with
    only the moved install on the pkg-config path builds and runs one correct ph15_step."""
    env = dict(installed.env, PKG_CONFIG_LIBDIR=str(installed.libdir / "pkgconfig"))
    flags = _run(["pkg-config", "--cflags", "--libs", pc], env).split()
    assert (pc == "ph15f") == ("-DPH15_USE_FLOAT" in flags)
    version = _run(["pkg-config", "--modversion", pc], env).strip()
    exe = tmp_path / f"consumer_{pc}"
    _run(["cc", *STRICT_C, str(CONSUMER_SRC), *flags, "-o", str(exe)], env)
    run_env = dict(env, LD_LIBRARY_PATH=str(installed.libdir))
    stdout = _run([str(exe)], run_env)
    _check_consumer(stdout, installed, "float" if pc == "ph15f" else "double", proof,
                    f"pkg-config {pc} {version} "
                    f"({' '.join(flags).replace(str(installed.prefix), '<prefix>')})")
    _assert_no_python(installed)


def test_version_file_refuses_another_minor(installed: Install, tmp_path: Path, proof) -> None:
    """ph15ConfigVersion.cmake accepts 0.1 and refuses 0.2 (SameMinorVersion: the 0.x ABI
    may change with every minor release)."""
    src = _copy_consumer(tmp_path)
    r = subprocess.run(["cmake", "-S", str(src), "-B", str(tmp_path / "b"),
                        f"-DCMAKE_PREFIX_PATH={installed.prefix}", "-DPH15_MIN_VERSION=0.2",
                        "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"],
                       env=installed.env, capture_output=True, text=True, timeout=TIMEOUT,
                       check=False)
    assert r.returncode != 0
    assert "0.1.0" in r.stderr and "ph15" in r.stderr, r.stderr
    proof.record("find_package(ph15 0.2) refused the installed 0.1.0")
