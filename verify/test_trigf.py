"""The float model's own sine and cosine (``ph15_genf_sincos`` in generated/ph15_genf.c,
emitted by derive/trigf.py): constants, accuracy over every float of the joint range and
beyond, special values, and its build properties (no libm, no double, small stack).

Reference: the host's double sin/cos (glibc, below 1 ulp of double, i.e. below 2^-28 ulp of
float; P. Zimmermann, "Accuracy of mathematical functions", 2021). Error unit: ulps of the
exact value, ulp(v) = 2^(floor(log2 |v|) - 23) (at least 2^-149), so that an error of e ulp
is at most e 2^-23 |v| = 2 e u |v|: the float rounding analysis of
verify/test_generated_c.py charges every sin/cos with 1 ulp <= 2u|result|, which holds
when the measured maximum is below 1.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import mpmath
import numpy as np
import pytest

from derive import trigf
from verify import trigf_tools as tt

GENERATED = tt.GENERATED
FULL = os.environ.get("PH15_TRIGF_FULL") == "1"  # every float, also |x| >= 32 (~3 min)
N_RANDOM = 10_000_000
LARGE_STRIDE = 61  # prime: every 61st bit pattern of the finite floats with |x| >= 32


def _bits(v: float) -> int:
    return int(np.array(v, dtype=np.float32).view(np.uint32))


def _ordered(b: int) -> int:
    """Float bits as an integer that is monotone in the float's value."""
    return -(b & 0x7FFFFFFF) if b & 0x80000000 else b


def _float(b: int) -> float:
    return float(np.array(b, dtype=np.uint32).view(np.float32))


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> Path:
    if tt.cc() is None:
        pytest.skip("no C compiler")
    return tt.build_sweep(tmp_path_factory.mktemp("trigf"))


def _record(proof, label: str, r: tt.SweepResult) -> None:
    proof.record(
        f"{label}: {r.n} arguments; max error sin {r.ulp['sin']:.4f} ulp "
        f"(x = {_float(r.at['sin']):.9g}), cos {r.ulp['cos']:.4f} ulp "
        f"(x = {_float(r.at['cos']):.9g}); not the correctly rounded float: "
        f"sin {r.not_cr['sin'] / r.n:.2%}, cos {r.not_cr['cos'] / r.n:.2%}, "
        f"never by more than {max(r.dist.values())} ulp"
    )


def _check(r: tt.SweepResult) -> None:
    for fn in ("sin", "cos"):
        assert r.ulp[fn] < trigf.ULP_BOUND, (fn, r.ulp[fn], hex(r.at[fn]))
        assert r.dist[fn] <= 1, (fn, r.dist[fn])


def test_constants_are_fdlibm_and_two_over_pi(proof) -> None:
    """The emitted table is a zero word and the first 224 bits of 2/pi (recomputed here at
    600 bits); the kernel coefficients and the Cody-Waite constants round to fdlibm's
    float words (k_sinf.c, k_cosf.c, e_rem_pio2f.c); pio2_1 and pio2_2 have <= 17
    significant bits (n pio2_1, n pio2_2 exact for |n| < 2^7), the three parts sum to
    pi/2 within 2^-57 (fdlibm's pio2_2t is not the nearest float: 5.7e-18), and the
    fixed-point pi/2 of the Payne-Hanek path is round(pi/4 2^32)."""
    src = trigf.C_SOURCE
    table = re.search(r"ph15_genf_2opi\[8\] = \{(.*?)\};", src, re.S)
    assert table
    words = [int(w.rstrip("u"), 16) for w in re.findall(r"0x[0-9a-f]{8}u", table.group(1))]
    with mpmath.workprec(600):
        bits = int(mpmath.floor(2 / mpmath.pi * mpmath.mpf(2) ** 224))
        want = [0] + [(bits >> (32 * (6 - i))) & 0xFFFFFFFF for i in range(7)]
        pio2 = mpmath.pi / 2
        k = int(mpmath.nint(mpmath.pi / 4 * mpmath.mpf(2) ** 32))
    assert words == want
    assert f"0x{k:08x}u" in src
    fdlibm = {
        "S1": ("-1.6666667163e-01f", 0xBE2AAAAB),
        "S2": ("8.3333337680e-03f", 0x3C088889),
        "S3": ("-1.9841270114e-04f", 0xB9500D01),
        "S4": ("2.7557314297e-06f", 0x3638EF1B),
        "S5": ("-2.5050759689e-08f", 0xB2D72F34),
        "S6": ("1.5896910177e-10f", 0x2F2EC9D3),
        "C1": ("4.1666667908e-02f", 0x3D2AAAAB),
        "C2": ("-1.3888889225e-03f", 0xBAB60B61),
        "C3": ("2.4801587642e-05f", 0x37D00D01),
        "C4": ("-2.7557314297e-07f", 0xB493F27C),
        "C5": ("2.0875723372e-09f", 0x310F74F6),
        "C6": ("-1.1359647598e-11f", 0xAD47D74E),
        "invpio2": ("6.3661980629e-01f", 0x3F22F984),
        "pio2_1": ("1.5707855225e+00f", 0x3FC90F80),
        "pio2_2": ("1.0804273188e-05f", 0x37354400),
        "pio2_2t": ("6.0770999344e-11f", 0x2E85A308),
    }
    for name, (literal, word) in fdlibm.items():
        assert literal in src, name
        assert _bits(float(literal.rstrip("f"))) == word, name
    for name in ("pio2_1", "pio2_2"):
        mant = (fdlibm[name][1] & 0x7FFFFF) | 0x800000
        assert 24 - ((mant & -mant).bit_length() - 1) <= 17, name
    parts = [mpmath.mpf(_float(fdlibm[n][1])) for n in ("pio2_1", "pio2_2", "pio2_2t")]
    with mpmath.workprec(600):
        gap = abs(pio2 - sum(parts))
    assert gap < mpmath.mpf(2) ** -57
    proof.record(
        f"table = 0 + 2/pi bits {' '.join(f'{w:08x}' for w in words[1:])}; "
        f"{len(fdlibm)} fdlibm constants bit-exact; |pi/2 - (pio2_1 + pio2_2 + pio2_2t)| = "
        f"2^{float(mpmath.log(gap, 2)):.1f}; pi/2 fixed point 0x{k:08x}"
    )


def test_every_float_below_32_is_accurate(sweep, proof) -> None:
    """Every float with |x| < 32 (all of the joint range |q| <= 4 rad, the Cody-Waite path,
    the tiny-argument path, subnormals, +-0): sin and cos within ULP_BOUND (0.87) ulp of
    the exact value and at most 1 ulp from the correctly rounded float; the negative half
    is the exact mirror (sin(-x) = -sin x, cos(-x) = cos x bit for bit), so it is covered
    by the positive sweep."""
    r = tt.run_sweep(sweep, "range", "0", "0x42000000", "1")
    assert r.n == 0x42000000
    _check(r)
    _record(proof, "every float in [0, 32)", r)
    joint = tt.run_sweep(sweep, "range", "0x39800000", "0x40800001", "1")
    _check(joint)
    _record(proof, "of which [2^-12, 4] (the joint range without the exact tiny path)", joint)
    m = tt.run_sweep(sweep, "mirror", "0", "0x42000000")
    assert m.n == 0x42000000 and m.mirror_bad == 0
    proof.record(f"mirror: {m.n} negative floats, (sin, cos)(-x) = (-sin x, cos x) bit for bit")


def test_large_arguments_are_accurate(sweep, proof) -> None:
    """Finite floats with |x| >= 32 (the Payne-Hanek path up to FLT_MAX): every 61st bit
    pattern, and 10^7 random ones of both signs, within ULP_BOUND ulp of the exact value
    and at most 1 ulp from the correctly rounded float (PH15_TRIGF_FULL=1: every one)."""
    step = "1" if FULL else str(LARGE_STRIDE)
    r = tt.run_sweep(sweep, "range", "0x42000000", "0x7f800000", step, timeout=3600)
    _check(r)
    _record(proof, f"|x| in [32, FLT_MAX], every {step}. float", r)
    for bits in trigf.WORST_ARGUMENTS:
        _check(tt.run_sweep(sweep, "range", str(bits), str(bits + 1), "1"))
    proof.record(
        "the maxima of the exhaustive run (derive/trigf.py), "
        + ", ".join(f"x = {_float(b):.9g}" for b in trigf.WORST_ARGUMENTS)
        + f": within {trigf.ULP_BOUND} ulp"
    )
    rnd = tt.run_sweep(sweep, "random", str(N_RANDOM), "20261214")
    assert rnd.n == N_RANDOM
    _check(rnd)
    _record(proof, "random |x| >= 32, both signs", rnd)


def test_special_values(sweep, proof) -> None:
    """Special inputs: sin(+-0) = +-0 and cos = 1; sin x = x bit for bit and cos x = 1 for
    subnormals and |x| < 2^-12; +-Inf and NaN give NaN for both; FLT_MAX, pi/4 and the path
    boundaries (2^-12, 32) match the correctly rounded results within 1 ulp."""
    out = subprocess.run([str(sweep), "special"], check=True, capture_output=True, text=True)
    rows = [tuple(int(v, 16) for v in line.split()) for line in out.stdout.splitlines()]
    assert len(rows) == 22
    one = 0x3F800000
    checked = []
    for x, s, c in rows:
        xf = _float(x)
        if (x & 0x7FFFFFFF) >= 0x7F800000:  # Inf or NaN
            assert (s & 0x7F800000) == 0x7F800000 and (s & 0x7FFFFF) != 0, hex(x)
            assert (c & 0x7F800000) == 0x7F800000 and (c & 0x7FFFFF) != 0, hex(x)
            checked.append(f"{xf}: NaN, NaN")
        elif (x & 0x7FFFFFFF) < 0x39800000:
            assert s == x and c == one, hex(x)
        else:
            with mpmath.workdps(60):
                for got, exact in ((s, mpmath.sin(xf)), (c, mpmath.cos(xf))):
                    diff = abs(_ordered(got) - _ordered(_bits(float(exact))))
                    assert diff <= 1, (hex(x), hex(got), float(exact))
    assert rows[1][1] == 0x80000000  # sin(-0) = -0
    proof.record(
        f"{len(rows)} special inputs: +-0, +-subnormals, 2^-12 boundary, pi/4, 32 boundary, "
        f"2^24, +-FLT_MAX; " + "; ".join(checked)
    )


def _fma_available() -> bool:
    try:
        return " fma " in Path("/proc/cpuinfo").read_text() + " "
    except OSError:
        return False


def test_accuracy_holds_with_contraction_and_clang(tmp_path, proof) -> None:
    """The bound does not depend on the compiler's choices: the sweeps (every 7th float in
    [2^-12, 32), every 997th beyond, 10^6 random) stay within ULP_BOUND when built with
    FMA contraction (gcc -ffp-contract=fast -mfma, as a Cortex-M4F build without -std=c99
    would contract) and with clang."""
    # every variant the docstring names must run: a missing tool is a skip (a failure
    # under CI's PH15_STRICT_SKIPS), never a silently shorter test
    if tt.cc() is None:
        pytest.skip("no C compiler")
    if not _fma_available():
        pytest.skip("this CPU has no FMA: the contraction variant cannot run")
    clang = shutil.which("clang")
    if clang is None:
        pytest.skip("clang not installed")
    rows = []
    for flags in (("-ffp-contract=fast", "-mfma"),):
        exe = tt.build_sweep(tmp_path, flags)
        for args in (
            ("range", "0x39800000", "0x42000000", "7"),
            ("range", "0x42000000", "0x7f800000", "997"),
            ("random", "1000000", "7"),
        ):
            r = tt.run_sweep(exe, *args)
            _check(r)
            rows.append(f"{' '.join(flags)} {' '.join(args)}: {max(r.ulp.values()):.4f} ulp")
    exe = tmp_path / "trigf_sweep_clang"
    subprocess.run(
        [clang, "-std=c99", "-O2", "-D_POSIX_C_SOURCE=200809L", f"-I{GENERATED}", "-o",
         str(exe), str(tt.SWEEP_SRC), "-lm", "-lpthread"],
        check=True, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    for args in (("range", "0x39800000", "0x42000000", "7"), ("random", "1000000", "7")):
        r = tt.run_sweep(exe, *args)
        _check(r)
        rows.append(f"clang {' '.join(args)}: {max(r.ulp.values()):.4f} ulp")
    proof.record("; ".join(rows))


STRICT = (
    "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wdouble-promotion", "-Wconversion",
    "-Wshadow", "-Werror",
)  # fmt: skip
M4F = ("-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard")


def test_float_model_builds_clean_without_libm_on_every_compiler(tmp_path, proof) -> None:
    """generated/ph15_genf.c compiles with zero diagnostics under -std=c99 -Wall -Wextra
    -Wpedantic -Wdouble-promotion -Wconversion -Wshadow -Werror with gcc, clang and
    arm-none-eabi-gcc (Cortex-M4F, -O2 and -Os); no object references any external symbol
    (no libm, no soft-float helper, no double: __aeabi_d*), and on the M4F the frame of
    ph15_genf_sincos (with its inlined reduction and kernels) is at most 64 B."""
    compilers = [
        (name, shutil.which(name), extra)
        for name, extra in (("gcc", ()), ("clang", ()), ("arm-none-eabi-gcc", M4F))
    ]
    # each compiler and tool the docstring names must run: a missing one is a skip (a
    # failure under CI's PH15_STRICT_SKIPS), never a silently shorter test
    for name in [n for n, path, _ in compilers if path is None] + [
        n for n in ("nm", "arm-none-eabi-nm") if shutil.which(n) is None
    ]:
        pytest.skip(f"{name} not installed")
    rows = []
    for name, path, extra in compilers:
        for opt in ("-O2", "-Os"):
            obj = tmp_path / f"{name}{opt}.o"
            cmd = [path, *STRICT, *extra, opt, "-fstack-usage", "-c", "-o", str(obj),
                   str(GENERATED / "ph15_genf.c")]  # fmt: skip
            res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
            assert res.returncode == 0 and res.stderr == "", f"{name} {opt}: {res.stderr}"
            nm = "arm-none-eabi-nm" if name.startswith("arm") else "nm"
            syms = subprocess.run([nm, str(obj)], capture_output=True, text=True).stdout
            undefined = [ln.split()[-1] for ln in syms.splitlines() if " U " in ln]
            assert undefined == [], f"{name} {opt} links {undefined}"
            su = obj.with_suffix(".su")
            assert su.exists(), f"{name} {opt}: -fstack-usage wrote no {su.name}"
            frames = {
                m.group(1): int(m.group(2))
                for m in re.finditer(r":(\w+)\s+(\d+)\s+\w+", su.read_text())
            }
            sc = {k: v for k, v in frames.items() if k.startswith("ph15_genf_sincos")}
            if name.startswith("arm") and sc:
                assert max(sc.values()) <= 64, sc
            frame = f", sincos frame {max(sc.values())} B" if sc else ", sincos inlined"
            rows.append(f"{name} {opt}: 0 diagnostics, no external symbols{frame}")
    proof.record("; ".join(rows))
