"""Emit the model as C99 with CasADi's code generator, in a double and a float variant.

CasADi writes the kernels; this module only chooses the functions, names and options and
then applies a small, documented post-processing pass (``_postprocess``) because CasADi
3.8.2 by itself (prior_art.md (b), ecosystem.md (b)):

1. leaves ``iw``, ``w`` and ``mem`` unused (``-Wextra`` warnings): ``(void)`` casts added;
2. in float mode keeps double literals and calls ``sin``/``cos``: literals get an ``f``
   suffix, so the float build is clean under ``-Wdouble-promotion`` and never leaves single
   precision, and the sin/cos pair of each angle becomes one call of the file's own
   ``ph15_genf_sincos`` (derive/trigf.py: Cody-Waite / Payne-Hanek reduction, fdlibm
   kernels), so the float model links no libm trigonometry (newlib's sinf/cosf carry a
   480 B-stack large-argument path on the Cortex-M4F);
3. names the scalar types ``casadi_real``/``casadi_int`` behind ``#ifndef`` guards, so a
   double and a float model could not share a translation unit: they are renamed
   ``ph15_gen_real``/``ph15_genf_real`` (typedefs) and ``int``;
4. exports its ``casadi_sq`` helper: it is made ``static``;
5. guards every input read with a NULL test, which costs the sin/cos -> sincos merge in
   GCC: inputs are read directly, so input pointers must not be NULL (outputs may be).

Every file gets a banner naming its inputs (with hashes), the generator versions, the
licence, and "generated - do not edit". Output is byte-for-byte reproducible: no dates,
no absolute paths, sorted iteration everywhere.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import casadi as ca

from derive import layout, trigf
from derive import lumped as lm
from derive.model_code import CodeGraphs, code_graphs, with_p

REPO = Path(__file__).resolve().parents[1]

#: Files whose content determines the generated code (hashed into the banner/manifest).
INPUT_FILES: tuple[str, ...] = (
    "derive/codegen.py",
    "derive/layout.py",
    "derive/lumped.py",
    "derive/mechanism.py",
    "derive/model_code.py",
    "derive/model_sympy.py",
    "derive/params.py",
    "derive/trigf.py",
    "params/phantom_premium_1_5a.toml",
)

TOOLS: tuple[str, ...] = ("casadi", "sympy")


@dataclass(frozen=True)
class Variant:
    """One scalar type of the generated model."""

    prefix: str  # symbol and file prefix, e.g. "ph15_gen"
    real: str  # C type
    macro: str  # upper-case prefix for macros


DOUBLE = Variant("ph15_gen", "double", "PH15_GEN")
FLOAT = Variant("ph15_genf", "float", "PH15_GENF")
VARIANTS: tuple[Variant, ...] = (DOUBLE, FLOAT)


@dataclass(frozen=True)
class FunctionSpec:
    name: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    doc: str


OUTPUT_DOC = {
    "x": "tip position x(q) [m], paper frame, x(0) = 0",
    "J": "Jacobian dx/dq [m/rad], row-major",
    "Jdot": "time derivative of J [m/(rad s)], row-major",
    "M": "joint-space inertia matrix [kg m^2], row-major",
    "S": "Coriolis/centrifugal matrix (Christoffel) [kg m^2/s], row-major",
    "g": "gravity torque dU/dq [N m]",
    "pi": "lumped parameters (PH15_PI_* in ph15_gen_params.h)",
}
INPUT_DOC = {
    "q": "joint angles [rad] (theta3 absolute, phantom_model.md §1.1)",
    "qd": "joint velocities [rad/s]",
    "p": "model parameters, PH15_NP entries (PH15_P_* in ph15_gen_params.h)",
    "pi": "lumped parameters from *_lump(p), PH15_NPI entries",
}

FUNCTIONS: tuple[FunctionSpec, ...] = (
    FunctionSpec("lump", ("p",), ("pi",), "lumped parameters pi(p); call once per p"),
    FunctionSpec(
        "dynamics",
        ("q", "qd", "pi"),
        ("x", "J", "Jdot", "M", "S", "g"),
        "fused hot path: all model terms, one sin/cos per joint",
    ),
    FunctionSpec(
        "dynamics_p",
        ("q", "qd", "p"),
        ("x", "J", "Jdot", "M", "S", "g"),
        "as dynamics, from p (lumps inside; for callers whose p changes each call)",
    ),
    FunctionSpec("fk", ("q", "p"), ("x",), "forward kinematics"),
    FunctionSpec("jac", ("q", "p"), ("J",), "Jacobian"),
    FunctionSpec("jacdot", ("q", "qd", "p"), ("Jdot",), "Jacobian time derivative"),
    FunctionSpec("mass", ("q", "p"), ("M",), "inertia matrix"),
    FunctionSpec("coriolis", ("q", "qd", "p"), ("S",), "Coriolis matrix S(q, qd)"),
    FunctionSpec("gravity", ("q", "p"), ("g",), "gravity torque"),
)


def casadi_functions(
    graphs: CodeGraphs | None = None, prefix: str = "ph15_gen_"
) -> dict[str, ca.Function]:
    """The CasADi Functions emitted as C, keyed by short name (named prefix + name)."""
    graphs = graphs or code_graphs()
    symbols = {"q": graphs.q, "qd": graphs.qd, "p": graphs.p, "pi": graphs.pi}
    out: dict[str, ca.Function] = {}
    for spec in FUNCTIONS:
        if spec.name == "lump":
            exprs = [graphs.lump]
        elif "p" in spec.inputs:
            exprs = [with_p(graphs.outputs[o], graphs) for o in spec.outputs]
        else:
            exprs = [graphs.outputs[o] for o in spec.outputs]
        out[spec.name] = ca.Function(
            prefix + spec.name,
            [symbols[i] for i in spec.inputs],
            exprs,
            list(spec.inputs),
            list(spec.outputs),
            {"cse": True},
        )
    return out


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def tool_versions() -> dict[str, str]:
    return {tool: metadata.version(tool) for tool in TOOLS}


def input_hashes() -> dict[str, str]:
    return {path: _sha256((REPO / path).read_bytes()) for path in INPUT_FILES}


def banner(title: str) -> str:
    tools = ", ".join(f"{k} {v}" for k, v in tool_versions().items())
    lines = [
        f"{title}",
        "",
        "GENERATED - DO NOT EDIT. Regenerate with `make derive`; `make verify` checks it.",
        f"Generator: derive/codegen.py with {tools} (pinned in pyproject.toml).",
        "Inputs (sha256):",
        *[f"  {path}  {digest[:16]}" for path, digest in input_hashes().items()],
        "",
        "License: MIT (see LICENSE). The kernels are emitted by CasADi's code generator,",
        "whose output is not copyrighted by CasADi; CasADi runtime snippets are MIT-0.",
    ]
    return "/*\n" + "\n".join((" * " + line).rstrip() for line in lines) + "\n */\n"


_CASADI_BANNER = re.compile(r"\A/\* This file was automatically generated by CasADi.*?\*/\n", re.S)
_FLOAT_LITERAL = re.compile(r"(?<![\w.])(\d+\.\d*(?:e[+-]?\d+)?)(?![\w.])")


def _postprocess(text: str, variant: Variant, title: str, is_header: bool) -> str:
    text = _CASADI_BANNER.sub(banner(title), text, count=1)
    real_block = re.compile(r"#ifndef casadi_real\n#define casadi_real \w+\n#endif\n\n?")
    typedef = f"typedef {variant.real} {variant.prefix}_real;\n\n" if is_header else ""
    text = real_block.sub(typedef, text, count=1)
    text = re.sub(r"#ifndef casadi_int\n#define casadi_int \w+\n#endif\n\n?", "", text)
    text = re.sub(r"\bcasadi_real\b", f"{variant.prefix}_real", text)
    text = re.sub(r"\bcasadi_int\b", "int", text)
    text = re.sub(
        r"^(static int casadi_f\d+\(.*\) \{)$",
        r"\1\n  (void)iw; (void)w; (void)mem;",
        text,
        flags=re.M,
    )
    text = re.sub(
        r"^(CASADI_SYMBOL_EXPORT void \w+_release\(int mem\) \{)$",
        r"\1\n  (void)mem;",
        text,
        flags=re.M,
    )
    text = re.sub(r"^(\w+_real casadi_sq\()", r"static \1", text, flags=re.M)
    # Inputs are read without CasADi's per-element NULL test (`arg[i]? arg[i][j] : 0`):
    # the repeated tests make GCC's jump threading split the code so that sin and cos of
    # one angle are no longer merged into sincos (measured by bench/: 3 sincos instead of
    # 2 sin + 2 cos + 1 sincos, about 100 fewer instructions). Inputs must be non-NULL.
    text = re.sub(r"arg\[(\d+)\]\? (arg\[\1\]\[\d+\]) : 0", r"\2", text)
    if variant.real == "float":
        code_start = text.index("*/\n") + 3  # keep the banner's text as it is
        body = text[code_start:]
        body = _FLOAT_LITERAL.sub(r"\1f", body)
        body = re.sub(r"\b(sin|cos|sqrt|fabs)\(", r"\1f(", body)
        text = text[:code_start] + body
        if not is_header:
            text = trigf.merge_sincos(text)
            real = f"{variant.prefix}_real"
            helper = f"static {real} casadi_sq({real} x) {{ return x*x;}}\n"
            assert helper in text
            text = text.replace(helper, helper + trigf.C_SOURCE, 1)
    return text


def _typed_wrappers(variant: Variant, functions: dict[str, ca.Function]) -> tuple[str, str]:
    """Plain-array wrappers ``<prefix>_<name>_eval`` around the CasADi calling convention."""
    decls: list[str] = []
    defs: list[str] = []
    real = f"{variant.prefix}_real"
    for spec in FUNCTIONS:
        f = functions[spec.name]
        fname = f"{variant.prefix}_{spec.name}"
        params = [f"const {real} {n}[{f.size1_in(i)}]" for i, n in enumerate(spec.inputs)] + [
            f"{real} {n}[{f.size1_out(i)}]" for i, n in enumerate(spec.outputs)
        ]
        sig = f"int {fname}_eval({', '.join(params)})"
        doc = [f"/** {spec.doc}."]
        doc += [f" *  in  {n}[{f.size1_in(i)}]: {INPUT_DOC[n]}" for i, n in enumerate(spec.inputs)]
        doc += [
            f" *  out {n}[{f.size1_out(i)}]: {OUTPUT_DOC[n]} (NULL: not computed)"
            for i, n in enumerate(spec.outputs)
        ]
        doc += [" *  Returns 0. Reentrant; uses only the stack (no heap, no statics). */"]
        decls.append("\n".join(doc) + f"\n{sig};\n")
        m = fname
        body = [
            f"{sig} {{",
            f"  const {real}* arg[{m}_SZ_ARG];",
            f"  {real}* res[{m}_SZ_RES];",
            f"  int iw[{m}_SZ_IW > 0 ? {m}_SZ_IW : 1];",
            f"  {real} w[{m}_SZ_W > 0 ? {m}_SZ_W : 1];",
            *[f"  arg[{i}] = {n};" for i, n in enumerate(spec.inputs)],
            *[f"  res[{i}] = {n};" for i, n in enumerate(spec.outputs)],
            f"  return {fname}(arg, res, iw, w, 0);",
            "}",
        ]
        defs.append("\n".join(body) + "\n")
    return "\n".join(decls), "\n".join(defs)


def _emit_variant(variant: Variant, tmp: Path) -> dict[str, str]:
    """Run CasADi's generator for one variant; returns {file name: text}."""
    opts = {
        "with_header": True,
        "casadi_int": "int",
        "casadi_real": variant.real,
    }
    functions = casadi_functions(prefix=variant.prefix + "_")
    gen = ca.CodeGenerator(variant.prefix, opts)
    for spec in FUNCTIONS:
        gen.add(functions[spec.name])
    tmp.mkdir(parents=True, exist_ok=True)
    gen.generate(str(tmp) + "/")
    c_text = (tmp / f"{variant.prefix}.c").read_text()
    h_text = (tmp / f"{variant.prefix}.h").read_text()
    title = f"{variant.prefix}: PHANToM Premium 1.5A model, {variant.real} precision."
    c_text = _postprocess(c_text, variant, title, is_header=False)
    h_text = _postprocess(h_text, variant, title, is_header=True)
    decls, defs = _typed_wrappers(variant, functions)
    if variant.real == "float":
        # the model's own sin/cos, public so that the float runtime's reference generator
        # (eq. 12's circle) needs no libm trig either (firmware stack budget)
        decls += (
            "\n/** sin x and cos x of the float model's own trigonometry (derive/trigf.py):"
            " below\n *  0.87 ulp for every finite float; NaN for NaN and +-Inf. No libm. */\n"
            f"void {variant.prefix}_sincos_eval(float x, float *sin_x, float *cos_x);\n"
        )
        defs += (
            f"\nvoid {variant.prefix}_sincos_eval(float x, float *sin_x, float *cos_x) {{\n"
            f"  const {variant.prefix}_sc r = {variant.prefix}_sincos(x);\n"
            "  *sin_x = r.s;\n"
            "  *cos_x = r.c;\n"
            "}\n"
        )
    guard = f"{variant.macro}_H"
    # guard + include the parameter layout; wrappers declared before the extern "C" close
    h_text = h_text.replace(
        '#ifdef __cplusplus\nextern "C" {\n#endif\n',
        f'#ifndef {guard}\n#define {guard}\n\n#include "ph15_gen_params.h"\n\n'
        '#ifdef __cplusplus\nextern "C" {\n#endif\n',
        1,
    )
    tail = '#ifdef __cplusplus\n} /* extern "C" */\n#endif\n'
    assert h_text.endswith(tail)
    h_text = h_text[: -len(tail)] + "\n" + decls + "\n" + tail + f"\n#endif /* {guard} */\n"
    std = "#include <stdint.h>\n" if variant.real == "float" else ""  # ph15_genf_sincos
    c_text = c_text.replace(
        "#include <math.h>\n", f'#include <math.h>\n{std}\n#include "{variant.prefix}.h"\n', 1
    )
    assert c_text.endswith(tail)
    c_text = c_text[: -len(tail)] + "\n/* Plain-array wrappers. */\n" + defs + "\n" + tail
    return {f"{variant.prefix}.c": c_text, f"{variant.prefix}.h": h_text}


def _params_header(model: lm.LumpedModel, paramsets: dict[str, tuple[float, ...]]) -> str:
    lines = [banner("ph15_gen_params.h: layout of the parameter vectors p and pi.")]
    lines += [
        "#ifndef PH15_GEN_PARAMS_H",
        "#define PH15_GEN_PARAMS_H",
        "",
        "/* p: model parameters (derive/layout.py). SI units; body inertia about the body's",
        " * centre of mass in home-pose paper axes (full tensor entries); COM offsets from the",
        " * body's pivot at the home pose. */",
        f"#define PH15_NP {layout.NP}",
    ]
    width = max(len(layout.c_macro(n)) for n in layout.NAMES)
    for i, name in enumerate(layout.NAMES):
        lines.append(f"#define {layout.c_macro(name):<{width}} {i:2d}  /* [{layout.unit(name)}] */")
    lines += [
        "",
        "/* pi: lumped parameters, pi = *_lump(p) (derive/lumped.py). Name = the entry and",
        " * trigonometric monomial it multiplies first (s2c2 = sin(q2) cos(q2)). */",
        f"#define PH15_NPI {len(model.names)}",
    ]
    width = max(len(n) for n in model.names) + 8
    for i, name in enumerate(model.names):
        lines.append(f"#define {'PH15_PI_' + name.upper():<{width}} {i:2d}")
    lines += ["", "/* Parameter sets of params/phantom_premium_1_5a.toml as initialiser lists"]
    lines += [" * (no payload, no rotor inertia): double and float (f-suffixed) literals. */"]
    for set_name, values in sorted(paramsets.items()):
        for suffix, literal in (("", ""), ("_F", "f")):
            vals = ", ".join(repr(float(v)) + literal for v in values)
            lines.append(f"#define PH15_P_SET_{set_name.upper()}{suffix} {{ {vals} }}")
    lines += ["", "#endif /* PH15_GEN_PARAMS_H */", ""]
    return "\n".join(lines)


def default_paramsets() -> dict[str, tuple[float, ...]]:
    from derive import params  # local import: the loader is heavy only in validation

    robot = params.load_robot(params.DEFAULT_ROBOT_FILE)
    return {name: params.parameter_vector(pset, robot.device) for name, pset in robot.sets.items()}


def generate(
    out_dir: Path,
    tmp_dir: Path,
    paramsets: Callable[[], dict[str, tuple[float, ...]]] = default_paramsets,
) -> list[Path]:
    """Write all generated files into out_dir; returns the written paths (sorted)."""
    functions = casadi_functions()
    files: dict[str, str] = {}
    for variant in VARIANTS:
        files.update(_emit_variant(variant, tmp_dir / variant.prefix))
    files["ph15_gen_params.h"] = _params_header(lm.lumped_model(), paramsets())
    manifest = {
        "generator": "derive/codegen.py",
        "tools": tool_versions(),
        "inputs": input_hashes(),
        "outputs": {name: _sha256(text.encode()) for name, text in sorted(files.items())},
        "functions": {
            spec.name: {
                "inputs": list(spec.inputs),
                "outputs": list(spec.outputs),
                "instructions": functions[spec.name].n_instructions(),
            }
            for spec in FUNCTIONS
        },
    }
    files["MANIFEST.json"] = json.dumps(manifest, indent=2, sort_keys=True) + "\n"
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in sorted(files.items()):
        path = out_dir / name
        path.write_text(text)
        written.append(path)
    return written
