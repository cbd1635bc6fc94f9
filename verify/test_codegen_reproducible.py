"""Code generation is reproducible and generated/ is provably fresh (`make derive`,
`make derive-check`): byte-identical reruns (also in a fresh process with another hash
seed and working directory), a manifest of input hashes and tool versions that matches
the disk and the exact pins of pyproject.toml, banners on every file, and a staleness
check that names the file it finds changed.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import time
import tomllib
from importlib import metadata
from pathlib import Path

from derive import codegen
from derive.__main__ import stale_diff

REPO = codegen.REPO
GENERATED = REPO / "generated"


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _differences(a: dict[str, bytes], b: dict[str, bytes]) -> list[str]:
    return sorted(n for n in set(a) | set(b) if a.get(n) != b.get(n))


def _clear_derive_caches() -> int:
    """Drop the functools caches of the generator's modules (so the next run re-derives)."""
    n = 0
    for name, module in list(sys.modules.items()):
        if f"{name.replace('.', '/')}.py" in codegen.INPUT_FILES:
            for obj in vars(module).values():
                if callable(getattr(obj, "cache_clear", None)):
                    obj.cache_clear()
                    n += 1
    return n


def test_generation_twice_is_byte_identical(tmp_path: Path, proof) -> None:
    """Two generations into fresh folders, the second after clearing every derive cache
    (a full re-derivation), give byte-identical files, identical to generated/."""
    timings = []
    outs = []
    cleared = 0
    for k in range(2):
        if k == 1:
            cleared = _clear_derive_caches()
        start = time.perf_counter()
        codegen.generate(tmp_path / f"out{k}", tmp_path / f"work{k}")
        timings.append(time.perf_counter() - start)
        outs.append(_files(tmp_path / f"out{k}"))
    assert outs[0], "nothing generated"
    assert not _differences(outs[0], outs[1]), _differences(outs[0], outs[1])
    committed = _files(GENERATED)
    assert not _differences(outs[0], committed), (
        f"generated/ differs from a fresh generation in {_differences(outs[0], committed)}: "
        "run `make derive`"
    )
    size = sum(len(v) for v in outs[0].values())
    proof.record(
        f"{len(outs[0])} files, {size} bytes, identical twice and to generated/; "
        f"generation {timings[0]:.2f} s, then {timings[1]:.2f} s after clearing {cleared} caches"
    )


def test_generated_folder_is_fresh(proof) -> None:
    """stale_diff(generated/) (what `make derive-check` runs) is empty."""
    start = time.perf_counter()
    diff = stale_diff(GENERATED)
    elapsed = time.perf_counter() - start
    assert diff == "", "generated/ is stale (run `make derive`):\n" + diff[:20000]
    proof.record(f"stale_diff(generated/) = '' in {elapsed:.2f} s")


def test_fresh_process_other_hash_seed_and_cwd(tmp_path: Path, proof) -> None:
    """`python -m derive generate --out <tmp>` in a new process with PYTHONHASHSEED=123,
    run from another working directory, writes the same bytes as generated/, and imports
    no derive module whose source is not hashed into the manifest."""
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONHASHSEED": "123", "PYTHONPATH": str(REPO)}
    start = time.perf_counter()
    res = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "derive", "generate", "--out", str(out)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    elapsed = time.perf_counter() - start
    assert res.returncode == 0, res.stdout + res.stderr[-5000:]
    fresh, committed = _files(out), _files(GENERATED)
    assert not _differences(fresh, committed), _differences(fresh, committed)
    # import closure of the generator, from -X importtime (stderr: "... | <module>")
    modules = set(re.findall(r"\|\s+(derive(?:\.\w+)*)\s*$", res.stderr, re.M))
    modules.discard("derive")
    assert "derive.codegen" in modules, "importtime output not understood"
    sources = {f"derive/{m.split('.', 1)[1]}.py" for m in modules} - {"derive/__main__.py"}
    missing = sources - set(codegen.INPUT_FILES)
    assert not missing, f"generator imports unhashed sources {missing}"
    # the package __init__ is imported too: it must hold no code (docstring only)
    init = ast.parse((REPO / "derive" / "__init__.py").read_text())
    assert all(isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant) for n in init.body)
    proof.record(
        f"PYTHONHASHSEED=123, cwd={tmp_path.name}: {len(fresh)} files byte-identical "
        f"({elapsed:.2f} s incl. interpreter start); imported: {sorted(modules)}"
    )


def _exact_pins() -> dict[str, str]:
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    pins = {}
    for dep in project["dependencies"]:
        m = re.fullmatch(r"\s*([A-Za-z0-9_.-]+)\s*==\s*([^\s;,]+)\s*", dep)
        if m:
            pins[m.group(1).lower()] = m.group(2)
    return pins


def test_manifest_matches_inputs_tools_and_outputs(proof) -> None:
    """generated/MANIFEST.json hashes every codegen input as it is on disk, records the
    installed casadi/sympy versions, which equal pyproject.toml's exact pins, and hashes
    every generated file; its instruction counts match the CasADi functions."""
    manifest = json.loads((GENERATED / "MANIFEST.json").read_text())
    assert set(manifest["inputs"]) == set(codegen.INPUT_FILES)
    stale = [
        path
        for path, digest in manifest["inputs"].items()
        if _sha256((REPO / path).read_bytes()) != digest
    ]
    assert not stale, f"inputs changed since generation: {stale} (run `make derive`)"
    installed = {tool: metadata.version(tool) for tool in manifest["tools"]}
    assert manifest["tools"] == installed
    pins = _exact_pins()
    assert set(manifest["tools"]) == set(pins), (manifest["tools"], pins)
    assert manifest["tools"] == pins
    files = _files(GENERATED)
    assert set(manifest["outputs"]) == set(files) - {"MANIFEST.json"}
    for name, digest in manifest["outputs"].items():
        assert _sha256(files[name]) == digest, name
    fs = codegen.casadi_functions()
    assert set(manifest["functions"]) == {s.name for s in codegen.FUNCTIONS}
    for spec in codegen.FUNCTIONS:
        entry = manifest["functions"][spec.name]
        assert entry["instructions"] == fs[spec.name].n_instructions()
        assert (tuple(entry["inputs"]), tuple(entry["outputs"])) == (spec.inputs, spec.outputs)
    proof.record(
        f"{len(manifest['inputs'])} input hashes match disk; tools {manifest['tools']} = "
        f"installed = pyproject pins; {len(manifest['outputs'])} output hashes match"
    )


def test_banners(proof) -> None:
    """Every generated C file starts with a banner saying GENERATED - DO NOT EDIT, naming
    the casadi and sympy versions, the input hashes and the licence; no file holds an
    absolute path or a date."""
    versions = {tool: metadata.version(tool) for tool in codegen.TOOLS}
    names = []
    for path in sorted(GENERATED.iterdir()):
        text = path.read_text()
        assert str(REPO) not in text and "/tmp/" not in text, f"{path.name}: absolute path"
        assert not re.search(r"\b20\d\d-\d\d-\d\d\b", text), f"{path.name}: date"
        if path.suffix not in (".c", ".h"):
            continue
        assert text.startswith("/*\n"), path.name
        banner = text[: text.index("*/") + 2]
        assert "GENERATED - DO NOT EDIT" in banner, path.name
        for tool, version in versions.items():
            assert f"{tool} {version}" in banner, (path.name, tool)
        assert "License" in banner, path.name
        for input_path in codegen.INPUT_FILES:
            digest = _sha256((REPO / input_path).read_bytes())[:16]
            assert f"{input_path}  {digest}" in banner, (path.name, input_path)
        names.append(path.name)
    assert {"ph15_gen.c", "ph15_gen.h", "ph15_genf.c", "ph15_genf.h"} <= set(names)
    proof.record(f"banners on {', '.join(names)}; MANIFEST.json is the record itself")


def test_stale_check_names_the_changed_file(tmp_path: Path, proof) -> None:
    """A copy of generated/ with one byte changed in one file and another file deleted is
    reported stale, and the diff names exactly those two files."""
    copy = tmp_path / "generated"
    shutil.copytree(GENERATED, copy)
    target = copy / "ph15_genf.c"
    data = bytearray(target.read_bytes())
    pos = data.index(b"a00=arg[0]")  # first kernel statement
    data[pos + 1] = ord("1") if data[pos + 1] != ord("1") else ord("2")
    target.write_bytes(bytes(data))
    (copy / "ph15_gen_params.h").unlink()
    start = time.perf_counter()
    diff = stale_diff(copy)
    elapsed = time.perf_counter() - start
    assert diff, "stale copy not detected"
    named = set(re.findall(r"^--- generated/(\S+)", diff, re.M))
    assert named == {"ph15_genf.c", "ph15_gen_params.h"}, named
    changed = [
        line
        for line in diff.splitlines()
        if line[:1] in "+-" and not line.startswith(("---", "+++"))
    ]
    in_genf = diff[diff.index("--- generated/ph15_genf.c") :].splitlines()[2:]
    edits = [line for line in in_genf if line[:1] in "+-"]
    # the copy is the "old" side, the fresh generation the "new" one
    assert len(edits) == 2 and edits[0].startswith("-  a10=") and edits[1].startswith("+  a00=")
    proof.record(
        f"1 byte changed + 1 file deleted: diff names {sorted(named)}, {len(changed)} changed "
        f"lines; check took {elapsed:.2f} s"
    )
