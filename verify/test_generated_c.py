"""The generated C (generated/ph15_gen*.c), compiled and called through ctypes, against the
SymPy model evaluated in 30-digit arithmetic, and its build hygiene.

Error metric: for one output (x, J, Jdot, M, S or g) at one state,
``max_j |c_j - ref_j| / ||ref||_inf``, i.e. the largest entry error relative to the norm of
that output. Entry-wise relative error would be meaningless for entries that are
structurally zero or cancel (M12 is 0 for the C02 set); the norm-relative metric is what a
controller using the matrix sees.

Reference: the SymPy energy derivation (derive.model_sympy, independent of the CasADi code
graph) lambdified once with ``modules="mpmath"`` at mp.dps = 30 and kept as a double-double
(hi + lo), so the reference error (~1e-30) is negligible against the 1e-12 double target.

Error bound (float and double): a first-order running error analysis (Wilkinson) of the
emitted instruction list, replayed in numpy over all states. With unit roundoff u (2^-24
float, 2^-53 double), every value carries a bound E on |computed - exact|:
input x: u|x| for float (double inputs rounded to float), 0 for double; constant c: 0 if
representable else u|c|; a +- b: Ea + Eb + u(|a +- b| + Ea + Eb); a*b: |a|Eb + |b|Ea +
EaEb + u(|a| + Ea)(|b| + Eb); a^2 likewise; 2a: 2Ea; -a: Ea; sin/cos: Ea (Lipschitz 1)
+ 1 ulp <= 2u(|result| + Ea) for the call (double: glibc sin/cos/sincos, below 1 ulp:
Zimmermann 2021, "Accuracy of mathematical functions"; float: the model's own
ph15_genf_sincos, below 0.87 ulp for every float, verify/test_trigf.py; both checked here on
every argument used). |.| are bounds on exact magnitudes (computed value + E).
The C kernels evaluate exactly this instruction list (CasADi emits one C statement per
instruction; -std=c99 disables FP contraction), so the bound is rigorous to first order in
u, and every measured entry error must lie below it. It is what the float build's error
is bounded by; its maximum over the sampled workspace is reported.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import re
import shutil
import subprocess
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import casadi as ca
import mpmath
import numpy as np
import pytest
import sympy as sp

from derive import cmodel, codegen, layout
from derive import model_sympy as ms
from verify import support, trigf_tools

GENERATED = cmodel.GENERATED
QUANTITIES = ("x", "J", "Jdot", "M", "S", "g")
N_STATES = 1000  # per parameter set
U = {"double": 2.0**-53, "float": 2.0**-24}
DOUBLE_TARGET = 1e-12  # issue requirement
#: Allowance for the reference's own error, relative to the output norm: 30 digits less the
#: cancellation inside the unsimplified SymPy expressions (structurally zero entries such as
#: S22 come out as ~1e-34 against norms ~1e-3), far below u_double = 1.1e-16.
REF_TOL = 1e-24

STRICT = ("-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wdouble-promotion", "-Werror")
EXTRA = ("-Wconversion", "-Wshadow", "-Wstrict-prototypes", "-Wmissing-prototypes")


# --- states and reference -------------------------------------------------------------------


@dataclass(frozen=True)
class States:
    q: np.ndarray  # (N, 3)
    qd: np.ndarray  # (N, 3)
    p: np.ndarray  # (N, NP)
    ref_hi: dict[str, np.ndarray]  # quantity -> (N, n)
    ref_lo: dict[str, np.ndarray]


@cache
def _reference_function():
    m = ms.derive_model()
    args = (list(ms.Q), list(ms.QD), list(ms.P_SYMBOLS))
    return sp.lambdify(args, [getattr(m, n) for n in QUANTITIES], modules="mpmath", cse=True)


@cache
def _states(set_name: str) -> States:
    """N_STATES states: q uniform in the joint box (80 % inside the coupling limits, 20 %
    not), |qd_i| <= 10 rad/s, p perturbed +-30 % entry-wise, with tip payload on two
    thirds of them and rotor inertia on half."""
    rng = np.random.default_rng(20240 + support.SET_NAMES.index(set_name))
    n_uncoupled = N_STATES // 5
    q = np.vstack(
        [
            support.sample_q(rng, N_STATES - n_uncoupled),
            support.sample_q(rng, n_uncoupled, coupled=False),
        ]
    )
    qd = rng.uniform(-10.0, 10.0, size=(N_STATES, 3))
    payloads = (0.0, 0.022, 0.045)
    bases = {
        (pl, rot): support.pvec(set_name, payload=pl, rotor=rot)
        for pl in payloads
        for rot in (False, True)
    }
    p = np.array(
        [support.perturbed(bases[(payloads[k % 3], k % 2 == 0)], rng, 0.3) for k in range(N_STATES)]
    )
    f = _reference_function()
    hi = {n: np.zeros((N_STATES, 3 if n in ("x", "g") else 9)) for n in QUANTITIES}
    lo = {n: np.zeros_like(v) for n, v in hi.items()}
    with mpmath.workdps(30):
        for k in range(N_STATES):
            outs = f(*([mpmath.mpf(float(v)) for v in a] for a in (q[k], qd[k], p[k])))
            for name, mat in zip(QUANTITIES, outs, strict=True):
                flat = [mat[i, j] for i in range(mat.rows) for j in range(mat.cols)]  # row-major
                for j, v in enumerate(flat):
                    h = float(v)
                    hi[name][k, j] = h
                    lo[name][k, j] = float(v - h)
    return States(q, qd, p, hi, lo)


# --- running error bound ------------------------------------------------------------------------


def _replay(
    f: ca.Function,
    values: list[np.ndarray],
    errors: list[np.ndarray],
    u: float,
    representable,
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Evaluate f's instruction list vectorised over states (inputs: (nnz, N) arrays) with
    the running error bound of the module docstring. Returns (values, bounds) per output."""
    n = values[0].shape[1]
    val: dict[int, np.ndarray] = {}
    err: dict[int, np.ndarray] = {}
    out_v = [np.zeros((f.nnz_out(i), n)) for i in range(f.n_out())]
    out_e = [np.zeros((f.nnz_out(i), n)) for i in range(f.n_out())]
    for k in range(f.n_instructions()):
        op = f.instruction_id(k)
        ins = f.instruction_input(k)
        o = f.instruction_output(k)
        if op == ca.OP_INPUT:
            val[o[0]], err[o[0]] = values[ins[0]][ins[1]], errors[ins[0]][ins[1]]
            continue
        if op == ca.OP_OUTPUT:
            out_v[o[0]][o[1]], out_e[o[0]][o[1]] = val[ins[0]], err[ins[0]]
            continue
        if op == ca.OP_CONST:
            c = f.instruction_constant(k)
            val[o[0]] = np.full(n, c)
            err[o[0]] = np.full(n, 0.0 if representable(c) else u * abs(c))
            continue
        a, ea = val[ins[0]], err[ins[0]]
        ma = np.abs(a) + ea
        if op in (ca.OP_ADD, ca.OP_SUB):
            b, eb = val[ins[1]], err[ins[1]]
            v = a + b if op == ca.OP_ADD else a - b
            e = ea + eb + u * (np.abs(v) + ea + eb)
        elif op == ca.OP_MUL:
            b, eb = val[ins[1]], err[ins[1]]
            mb = np.abs(b) + eb
            v = a * b
            e = np.abs(a) * eb + np.abs(b) * ea + ea * eb + u * ma * mb
        elif op == ca.OP_SQ:
            v = a * a
            e = 2 * np.abs(a) * ea + ea * ea + u * ma * ma
        elif op == ca.OP_TWICE:
            v, e = 2 * a, 2 * ea
        elif op == ca.OP_NEG:
            v, e = -a, ea
        elif op in (ca.OP_SIN, ca.OP_COS):
            v = np.sin(a) if op == ca.OP_SIN else np.cos(a)
            e = ea + 2 * u * (np.abs(v) + ea)
        elif op == ca.OP_ASSIGN:
            v, e = a, ea
        else:  # test_singularities proves no other operation occurs
            raise ValueError(f"operation {op} not covered by the error analysis")
        val[o[0]], err[o[0]] = v, e
    return out_v, out_e


def _representable(real: str):
    if real == "double":
        return lambda c: True
    return lambda c: float(np.float32(c)) == c


@cache
def _bounds(set_name: str, real: str) -> dict[str, dict[str, np.ndarray]]:
    """function -> output -> (N, n) error bound for the C build of precision ``real``."""
    st = _states(set_name)
    u = U[real]
    fs = codegen.casadi_functions()
    rep = _representable(real)
    inputs = {"q": st.q.T, "qd": st.qd.T, "p": st.p.T}
    in_err = {
        k: (u * np.abs(v) if real == "float" else np.zeros_like(v)) for k, v in inputs.items()
    }
    (pi_v,), (pi_e,) = _replay(fs["lump"], [inputs["p"]], [in_err["p"]], u, rep)
    inputs["pi"], in_err["pi"] = pi_v, pi_e
    out: dict[str, dict[str, np.ndarray]] = {}
    for spec in codegen.FUNCTIONS:
        if spec.name == "lump":
            continue
        _, errs = _replay(
            fs[spec.name],
            [inputs[i] for i in spec.inputs],
            [in_err[i] for i in spec.inputs],
            u,
            rep,
        )
        out[spec.name] = {o: e.T for o, e in zip(spec.outputs, errs, strict=True)}
    return out


# --- C evaluation ---------------------------------------------------------------------------


@cache
def _c_outputs(set_name: str, real: str) -> dict[str, dict[str, np.ndarray]]:
    """function -> output -> (N, n) values computed by the C build (dynamics: via lump)."""
    st = _states(set_name)
    model = cmodel.load(codegen.DOUBLE if real == "double" else codegen.FLOAT)
    out: dict[str, dict[str, list[np.ndarray]]] = {}
    for k in range(N_STATES):
        args = {"q": st.q[k], "qd": st.qd[k], "p": st.p[k]}
        (args["pi"],) = model.lump(st.p[k])
        for spec in codegen.FUNCTIONS:
            if spec.name == "lump":
                continue
            res = model.functions[spec.name](*[args[i] for i in spec.inputs])
            slot = out.setdefault(spec.name, {o: [] for o in spec.outputs})
            for o, v in zip(spec.outputs, res, strict=True):
                slot[o].append(v.astype(np.float64))
    return {f: {o: np.array(v) for o, v in d.items()} for f, d in out.items()}


def _errors(set_name: str, real: str) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """(function, output) -> (abs entry errors (N, n), ||ref||_inf (N,))."""
    st = _states(set_name)
    c = _c_outputs(set_name, real)
    out = {}
    for fname, outs in c.items():
        for o, vals in outs.items():
            err = np.abs((vals - st.ref_hi[o]) - st.ref_lo[o])
            norm = np.max(np.abs(st.ref_hi[o]), axis=1)
            assert np.all(norm > 0)
            out[(fname, o)] = (err, norm)
    return out


def _label(fname: str, o: str) -> str:
    return "lump->dynamics" + f".{o}" if fname == "dynamics" else f"{fname}.{o}"


@pytest.mark.parametrize("set_name", support.SET_NAMES)
def test_double_build_matches_symbolic_model(set_name: str, proof) -> None:
    """Double build: every function (lump->dynamics, dynamics_p, fk, jac, jacdot, mass,
    coriolis, gravity) at 1000 random states has max norm-relative error <= 1e-12 against
    the 30-digit SymPy model, and every entry error is below its running error bound."""
    errs = _errors(set_name, "double")
    bounds = _bounds(set_name, "double")
    worst = []
    overall = 0.0
    for (fname, o), (err, norm) in errs.items():
        bound = bounds[fname][o]
        assert np.all(err <= bound + REF_TOL * norm[:, None]), f"{fname}.{o}: above bound"
        rel = float(np.max(np.max(err, axis=1) / norm))
        overall = max(overall, rel)
        worst.append(f"{_label(fname, o)} {rel:.1e}")
        assert rel <= DOUBLE_TARGET, f"{fname}.{o}: {rel:.3e}"
    proof.record(
        f"{set_name}: {N_STATES} states (q in box, 20 % uncoupled; |qd| <= 10; p +-30 %, "
        f"payload/rotor on some); max relative error {overall:.2e} (target 1e-12)"
    )
    proof.record("per output: " + ", ".join(worst))


@pytest.mark.parametrize("set_name", support.SET_NAMES)
def test_float_build_error_is_bounded(set_name: str, proof) -> None:
    """Float build at the same states: every entry error lies below the first-order running
    error bound of its instruction list (u = 2^-24, float-rounded inputs); the measured and
    bound maxima over the sampled workspace are reported per output."""
    errs = _errors(set_name, "float")
    bounds = _bounds(set_name, "float")
    rows, absolute = [], []
    meas_all, bound_all = 0.0, 0.0
    for (fname, o), (err, norm) in errs.items():
        bound = bounds[fname][o]
        bad = err > bound + REF_TOL * norm[:, None]
        assert not bad.any(), (
            f"{fname}.{o}: {int(bad.sum())} entries above bound, worst ratio "
            f"{float(np.max(err / np.maximum(bound, 1e-300))):.2f}"
        )
        meas = float(np.max(np.max(err, axis=1) / norm))
        bnd = float(np.max(np.max(bound, axis=1) / norm))
        meas_all, bound_all = max(meas_all, meas), max(bound_all, bnd)
        rows.append(f"{_label(fname, o)} {meas:.1e} (bound {bnd:.1e})")
        if fname in ("fk", "jac", "jacdot", "mass", "coriolis", "gravity"):
            absolute.append(f"{o} {float(err.max()):.1e} (bound {float(bound.max()):.1e})")
    u = U["float"]
    proof.record(
        f"{set_name}: max measured relative error {meas_all:.2e} = {meas_all / u:.0f} u; "
        f"max derived bound {bound_all:.2e} = {bound_all / u:.0f} u (u = 2^-24 = {u:.2e})"
    )
    proof.record("per output: " + ", ".join(rows))
    proof.record("max absolute errors [SI units of each output]: " + ", ".join(absolute))
    # Fitness for purpose: the float model's error must stay far below the +-30 % parameter
    # uncertainty the controller and these tests are designed for; 1e-3 is 300x below it.
    # (The relative figures peak where an output nearly cancels, e.g. g of the
    # counterbalanced arm, so they are largest for g and S.)
    assert bound_all < 1e-3


def _libm() -> ctypes.CDLL:
    name = ctypes.util.find_library("m")
    assert name, "libm not found"
    return ctypes.CDLL(name)


def test_trig_accuracy_on_used_arguments(tmp_path, proof) -> None:
    """The sin/cos the kernels call are within 1 ulp on every joint angle used above, as
    the error bound assumes: libm sin, cos and sincos for the double build, the float
    model's own ph15_genf_sincos (derive/trigf.py) for the float build."""
    lib = _libm()
    args = np.concatenate([_states(s).q.ravel() for s in support.SET_NAMES])
    sin, cos = lib.sin, lib.cos
    for fn in (sin, cos):
        fn.argtypes, fn.restype = [ctypes.c_double], ctypes.c_double
    sincos = lib.sincos
    sincos.argtypes = [ctypes.c_double, *[ctypes.POINTER(ctypes.c_double)] * 2]
    sincos.restype = None
    sincosf = trigf_tools.sincosf_library(tmp_path).ph15_test_sincosf
    worst = {}
    for real, np_t in (("double", np.float64), ("float", np.float32)):
        ctype = ctypes.c_double if real == "double" else ctypes.c_float
        s_out, c_out = ctype(), ctype()
        w = 0.0
        for x in args.astype(np_t):
            xf = float(x)
            if real == "double":
                sincos(xf, ctypes.byref(s_out), ctypes.byref(c_out))
                got = [sin(xf), cos(xf), s_out.value, c_out.value]
            else:
                sincosf(xf, ctypes.byref(s_out), ctypes.byref(c_out))
                got = [s_out.value, c_out.value]
            with mpmath.workdps(30):
                exact_s, exact_c = mpmath.sin(xf), mpmath.cos(xf)
                for g, exact in zip(got, [exact_s, exact_c] * 2, strict=False):
                    ulp = float(np.spacing(np_t(abs(float(exact)))))
                    w = max(w, float(abs(mpmath.mpf(g) - exact)) / ulp)
        worst[real] = w
        assert w <= 1.0, (real, w)
    proof.record(
        f"{args.size} arguments: max error double (libm) {worst['double']:.3f} ulp, "
        f"float (ph15_genf_sincos) {worst['float']:.3f} ulp"
    )


def test_row_major_layout(proof) -> None:
    """Matrix outputs are row-major as the header documents: at one state the C J, Jdot and
    S equal the SymPy matrices entry by entry, and their transposes do not."""
    nm = support.numeric_model()
    p = support.pvec("cavusoglu2002")
    q, qd = np.array([0.4, 0.7, 1.1]), np.array([1.5, -2.0, 3.0])
    model = cmodel.load(codegen.DOUBLE)
    got = {
        "J": model.jac(q, p)[0],
        "Jdot": model.jacdot(q, qd, p)[0],
        "S": model.coriolis(q, qd, p)[0],
    }
    for name, flat in got.items():
        ref = getattr(nm, name)(q, qd, p)
        scale = np.max(np.abs(ref))
        assert np.max(np.abs(flat.reshape(3, 3) - ref)) <= 1e-13 * scale, name
        assert np.max(np.abs(flat.reshape(3, 3).T - ref)) > 1e-2 * scale, name
    J = got["J"]
    assert J[3] == 0.0  # J21 = dy/dq1 = 0 (phantom_model.md §1.1): row 2, column 1
    assert J[1] != 0.0  # J12 = -l1 s1 s2
    proof.record(f"J row-major at q = {q.tolist()}: J[0, 1] = {J[1]:.6f}, J[1, 0] = {J[3]}")


# --- build hygiene ------------------------------------------------------------------------------


def _cc() -> str:
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler")
    return cc


@pytest.fixture(scope="module")
def compiled(tmp_path_factory) -> dict[str, tuple[list[str], subprocess.CompletedProcess]]:
    """Compile every generated .c with the project flags plus -Wconversion -Wshadow
    -Wstrict-prototypes -Wmissing-prototypes at -O0 and -O2 (and a -DNDEBUG -pedantic
    variant, and a unit including both headers), in parallel."""
    cc = _cc()
    tmp = tmp_path_factory.mktemp("cc")
    both = tmp / "both_headers.c"
    both.write_text(
        '#include "ph15_gen.h"\n#include "ph15_genf.h"\n'
        "int ph15_both(void);\n"
        "int ph15_both(void) { return ph15_gen_fk_n_in() + ph15_genf_fk_n_in(); }\n"
    )
    jobs = {}
    for src in cmodel.SOURCES:
        for opt in ("-O0", "-O2"):
            obj = tmp / f"{Path(src).stem}{opt}.o"
            jobs[f"{src} {opt}"] = [
                cc,
                *STRICT,
                *EXTRA,
                opt,
                "-c",
                "-o",
                str(obj),
                str(GENERATED / src),
            ]
    jobs["ph15_gen.c -DNDEBUG -pedantic"] = [
        cc,
        "-DNDEBUG",
        "-std=c99",
        "-pedantic",
        "-Werror",
        "-c",
        "-o",
        str(tmp / "ndebug.o"),
        str(GENERATED / "ph15_gen.c"),
    ]
    jobs["both headers"] = [
        cc,
        *STRICT,
        *EXTRA,
        "-O2",
        f"-I{GENERATED}",
        "-c",
        "-o",
        str(tmp / "both.o"),
        str(both),
    ]
    procs = {
        k: subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for k, cmd in jobs.items()
    }
    results = {}
    for k, proc in procs.items():
        out, err = proc.communicate(timeout=120)
        results[k] = (jobs[k], subprocess.CompletedProcess(jobs[k], proc.returncode, out, err))
    results["_dir"] = tmp  # type: ignore[assignment]
    return results


def test_cmodel_build_with_project_flags(proof) -> None:
    """derive.cmodel builds both variants with -std=c99 -Wall -Wextra -Wpedantic
    -Wdouble-promotion -Werror, and the float library really computes in float."""
    assert set(STRICT) <= set(cmodel.CFLAGS)
    lib = ctypes.CDLL(str(cmodel.build()))
    sizes = {}
    for variant in codegen.VARIANTS:
        fn = getattr(lib, f"{variant.prefix}_casadi_real_size")
        fn.restype = ctypes.c_int
        sizes[variant.prefix] = fn()
    assert sizes == {"ph15_gen": 8, "ph15_genf": 4}
    proof.record(f"casadi_real_size: {sizes}")


def test_strict_compiles_have_zero_warnings(compiled, proof) -> None:
    """Each generated .c compiles with zero diagnostics under the project flags plus
    -Wconversion -Wshadow -Wstrict-prototypes -Wmissing-prototypes at -O0 and -O2, with
    -DNDEBUG -pedantic, and both headers coexist in one translation unit."""
    names = []
    for key, value in compiled.items():
        if key == "_dir":
            continue
        cmd, res = value
        assert res.returncode == 0 and res.stderr == "" and res.stdout == "", (
            f"{key}: {' '.join(cmd)}\n{res.stderr}"
        )
        names.append(key)
    proof.record(f"{len(names)} compiles, 0 warnings: " + "; ".join(names))
    proof.record("flags: " + " ".join(STRICT + EXTRA))


def _nm(obj: Path) -> list[tuple[str, str]]:
    out = subprocess.run(["nm", str(obj)], check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2:
            rows.append((parts[-2], parts[-1]))
    return rows


def test_no_mutable_statics_and_float_stays_float(compiled, proof) -> None:
    """No kernel has mutable static or global data (no .data/.bss symbols; every `static`
    is a function or `static const`); the float file has no double literal and no
    double libm call, and its object links nothing (its sin/cos are its own)."""
    if shutil.which("nm") is None:
        pytest.skip("nm not available")
    tmp = compiled["_dir"]
    records = []
    for src in cmodel.SOURCES:
        text = (GENERATED / src).read_text()
        for line in text.splitlines():
            if re.search(r"\bstatic\b", line):
                assert re.match(r"^static const ", line) or re.match(
                    r"^static [\w ]+\**\s*\w+\(.*\)\s*\{", line
                ), f"{src}: mutable static? {line!r}"
        rows = _nm(tmp / f"{Path(src).stem}-O2.o")
        mutable = [(t, s) for t, s in rows if t in "bBdDgGsSCvV"]
        assert not mutable, f"{src}: writable data {mutable}"
        undefined = {s for t, s in rows if t == "U"}
        allowed = set() if "genf" in src else {"sin", "cos", "sincos"}
        assert undefined <= allowed, f"{src} links {undefined - allowed}"
        records.append(f"{src}: external calls {sorted(undefined)}, no .data/.bss symbols")
    body = (GENERATED / "ph15_genf.c").read_text()
    code = re.sub(r"/\*.*?\*/", " ", body, flags=re.S)
    code = re.sub(r'"[^"\n]*"', '""', code)
    doubles = re.findall(r"(?<![\w.])(?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?(?![\w.])", code)
    assert not doubles, f"double literals in ph15_genf.c: {doubles[:5]}"
    assert not re.search(r"\b(sin|cos|sqrt|fabs|exp|log|pow|tan)\(", code)
    assert "double" not in code
    records.append("ph15_genf.c: 0 double literals, 0 double libm calls, no 'double'")
    for r in records:
        proof.record(r)


def test_work_size_macros_match_work_functions(proof) -> None:
    """For every function and both variants, <prefix>_<fn>_work() reports exactly the
    _SZ_ARG/_SZ_RES/_SZ_IW/_SZ_W macros of the header, and n_in/n_out match CasADi."""
    lib = ctypes.CDLL(str(cmodel.build()))
    fs = codegen.casadi_functions()
    rows = []
    for variant in codegen.VARIANTS:
        header = (GENERATED / f"{variant.prefix}.h").read_text()
        macros = {
            (m.group(1), m.group(2)): int(m.group(3))
            for m in re.finditer(
                rf"^#define {variant.prefix}_(\w+?)_SZ_(ARG|RES|IW|W) (\d+)$", header, re.M
            )
        }
        for spec in codegen.FUNCTIONS:
            work = getattr(lib, f"{variant.prefix}_{spec.name}_work")
            work.argtypes = [ctypes.POINTER(ctypes.c_int)] * 4
            work.restype = ctypes.c_int
            vals = [ctypes.c_int(-1) for _ in range(4)]
            assert work(*[ctypes.byref(v) for v in vals]) == 0
            got = dict(zip(("ARG", "RES", "IW", "W"), (v.value for v in vals), strict=True))
            want = {k: macros[(spec.name, k)] for k in got}
            assert got == want, (variant.prefix, spec.name, got, want)
            n_in = getattr(lib, f"{variant.prefix}_{spec.name}_n_in")
            n_out = getattr(lib, f"{variant.prefix}_{spec.name}_n_out")
            n_in.restype = n_out.restype = ctypes.c_int
            f = fs[spec.name]
            assert n_in() == f.n_in() == len(spec.inputs)
            assert n_out() == f.n_out() == len(spec.outputs)
            assert got["ARG"] >= f.n_in() and got["RES"] >= f.n_out()
            if variant is codegen.DOUBLE:
                rows.append(f"{spec.name} {got['ARG']}/{got['RES']}/{got['IW']}/{got['W']}")
    assert len(macros) == 4 * len(codegen.FUNCTIONS)
    proof.record("arg/res/iw/w per function (both variants identical): " + ", ".join(rows))


def test_headers_link_from_cpp(compiled, tmp_path, proof) -> None:
    """Both headers compile as C++ (-Wall -Wextra -Wpedantic -Werror) and their extern "C"
    guards let a C++ program link and call the C-compiled objects."""
    cxx = shutil.which("g++") or shutil.which("c++")
    if cxx is None:
        pytest.skip("no C++ compiler")
    tmp = compiled["_dir"]
    src = tmp_path / "use.cpp"
    src.write_text(
        '#include "ph15_gen.h"\n#include "ph15_genf.h"\n#include <cmath>\n'
        "int main() {\n"
        "  const double q[3] = {0.0, 0.0, 0.0}; const double p[PH15_NP] ="
        " PH15_P_SET_CAVUSOGLU2002; double x[3];\n"
        "  const float qf[3] = {0.0f, 0.0f, 0.0f}; const float pf[PH15_NP] ="
        " PH15_P_SET_CAVUSOGLU2002_F; float xf[3];\n"
        "  if (ph15_gen_fk_eval(q, p, x) != 0 || ph15_genf_fk_eval(qf, pf, xf) != 0) return 1;\n"
        "  for (int i = 0; i < 3; ++i)\n"
        "    if (std::fabs(x[i]) > 1e-12 || std::fabs(xf[i]) > 1e-6f) return 2;\n"
        "  return 0;\n}\n"
    )
    exe = tmp_path / "use"
    cmd = [
        cxx,
        "-std=c++11",
        "-Wall",
        "-Wextra",
        "-Wpedantic",
        "-Werror",
        f"-I{GENERATED}",
        "-o",
        str(exe),
        str(src),
        str(tmp / "ph15_gen-O2.o"),
        str(tmp / "ph15_genf-O2.o"),
        "-lm",
    ]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and res.stderr == "", res.stderr
    run = subprocess.run([str(exe)], capture_output=True, timeout=30)
    assert run.returncode == 0, run.returncode
    proof.record(f"{Path(cxx).name} -std=c++11 links both variants; fk(0) = 0 from C++")


def test_parameter_set_initialisers_match_loader(proof) -> None:
    """The PH15_P_SET_* initialisers of ph15_gen_params.h equal the loader's parameter
    vectors (layout order, double exactly, float literals = float-rounded values)."""
    text = (GENERATED / "ph15_gen_params.h").read_text()
    for set_name in support.SET_NAMES:
        for suffix, dtype in (("", np.float64), ("_F", np.float32)):
            m = re.search(rf"#define PH15_P_SET_{set_name.upper()}{suffix} \{{ (.*) \}}", text)
            assert m, set_name
            vals = np.array([float(v.rstrip("f")) for v in m.group(1).split(", ")], dtype=dtype)
            want = support.pvec(set_name).astype(dtype)
            assert vals.shape == (layout.NP,) and np.array_equal(vals, want), (set_name, suffix)
    proof.record(f"{len(support.SET_NAMES)} sets x (double, float) initialisers = loader p")


def test_readme_figures_are_the_measured_ones(proof) -> None:
    """The README's generated-C figures are this suite's measurements: the largest relative
    error of the double build over both parameter sets (README: "max relative error ...
    (double)") and the largest measured float error ("float error measured (<= ...)"),
    from the same states as the two tests above (cached)."""
    dbl = flt = 0.0
    for set_name in support.SET_NAMES:
        for err, norm in _errors(set_name, "double").values():
            dbl = max(dbl, float(np.max(np.max(err, axis=1) / norm)))
        for err, norm in _errors(set_name, "float").values():
            flt = max(flt, float(np.max(np.max(err, axis=1) / norm)))
    support.assert_readme_states(f"max relative error {support.sci(dbl)} (double)")
    support.assert_readme_states(f"float error measured (≤ {support.sci(flt)})")
    proof.record(f"double {dbl:.3e}, float {flt:.3e} over {', '.join(support.SET_NAMES)}")


def test_test_library_is_rebuilt_on_content_not_time(tmp_path, proof):
    """cmodel.build() keys the compiled library under test on a digest of the sources'
    bytes, the headers and the command, not on file times (an audit built a library, edited
    a constant, set the file's time back, and the C-vs-symbolic test passed against the
    stale library): an edited byte changes the digest whatever the mtime; an unchanged tree
    reuses the library; a library whose recorded digest differs is rebuilt."""
    import os

    src = tmp_path / "a.c"
    src.write_text("double f(void) { return -2.0; }\n")
    st = src.stat()
    d0 = cmodel.build_digest([src], ["cc", "-O2"])
    src.write_text("double f(void) { return -2.2; }\n")
    os.utime(src, ns=(st.st_atime_ns, st.st_mtime_ns))  # the time set back
    assert cmodel.build_digest([src], ["cc", "-O2"]) != d0
    assert cmodel.build_digest([src], ["cc", "-O3"]) != cmodel.build_digest([src], ["cc", "-O2"])
    lib = cmodel.build(tmp_path)
    stamp = lib.with_suffix(".so.sha256")
    t_built = lib.stat().st_mtime_ns
    assert cmodel.build(tmp_path) == lib and lib.stat().st_mtime_ns == t_built  # reused
    stamp.write_text("0" * 64 + "\n")  # as if built from other sources
    cmodel.build(tmp_path)
    assert stamp.read_text().strip() != "0" * 64
    proof.record("edited byte with its time set back: new digest; unchanged: reused; "
                 "foreign digest: rebuilt")
