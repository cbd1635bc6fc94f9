"""Line and branch coverage of the C runtime (runtime/src), ``make coverage``.

1. Builds the runtime with ``--coverage -O0`` into ``build/coverage/runtime`` (its cmocka
   tests included, double and float) and the soak against that runtime into
   ``build/coverage/soak`` (soak/CMakeLists.txt).
2. Clears the counters, then runs: ctest (every runtime/tests/test_*.c, both precisions,
   and the servo-loop example), the Python runtime tests (runtime/python/tests) against the
   coverage build's libph15.so / libph15f.so (``PH15RT_LIB_DIR``), and the soak (10^5
   cycles with injections, plus a host-velocity run and a RAMP-only run).
3. Reads the counters with gcc's own ``gcov --json-format`` (no extra tool needed; gcovr and
   lcov read the same data) from every object of every build variant (static/shared,
   double/float, the soak's copy) and merges them per (source line, branch): a branch counts
   as taken if any variant took it.
4. Reports line and branch coverage per file (``build/coverage/coverage.txt`` and
   ``coverage.json``) and **fails** if any branch in runtime/src/ph15_safety.c or in the
   fault paths of runtime/src/ph15_step.c (the functions named in ``FAULT_FUNCTIONS``, and
   every branch of step_impl) is not taken, listing each uncovered branch with its source
   line. ``coverage/exclusions.json`` lists the branches shown unreachable, each keyed by
   (file, function, source text, branch index) with the argument why; an exclusion that no
   longer matches a branch fails the run (it cannot silently go stale).

    python coverage/run_coverage.py [--skip-build] [--no-python] [--no-soak]
"""

from __future__ import annotations

import argparse
import gzip
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "build" / "coverage"
RT_BUILD = OUT / "runtime"
SOAK_BUILD = OUT / "soak"
SRC = REPO / "runtime" / "src"
EXCLUSIONS = REPO / "coverage" / "exclusions.json"

#: every branch of these files must be taken
STRICT_FILES = ("ph15_safety.c",)
#: in ph15_step.c: every branch of these functions (the fault and rejection paths)
FAULT_FUNCTIONS = ("latch", "fault_reaction", "latched_reaction", "reject", "step_impl")
FLAGS = ["-DCMAKE_BUILD_TYPE=Debug", "-DCMAKE_C_FLAGS=--coverage -O0", "-DPH15_SELFCHECK=ON",
         "-DCMAKE_EXE_LINKER_FLAGS=--coverage", "-DCMAKE_SHARED_LINKER_FLAGS=--coverage"]


def sh(cmd: list[str], cwd: Path | None = None, env: dict[str, str] | None = None,
       check: bool = True, log: Path | None = None) -> subprocess.CompletedProcess[str]:
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if log is not None:
        log.write_text(p.stdout + p.stderr)
    if check and p.returncode != 0:
        tail = (p.stdout + p.stderr)[-3000:]
        raise RuntimeError(f"{' '.join(cmd)} exited {p.returncode}:\n{tail}")
    return p


def build() -> None:
    sh(["cmake", "-S", str(REPO / "runtime"), "-B", str(RT_BUILD), *FLAGS])
    sh(["cmake", "--build", str(RT_BUILD), "-j2"])
    sh(["cmake", "-S", str(REPO / "soak"), "-B", str(SOAK_BUILD), *FLAGS])
    sh(["cmake", "--build", str(SOAK_BUILD), "-j2"])


def clear_counters() -> None:
    for p in OUT.rglob("*.gcda"):
        p.unlink()


def run_suites(python: bool, soak: bool) -> dict[str, Any]:
    res: dict[str, Any] = {}
    p = sh(["ctest", "--output-on-failure"], cwd=RT_BUILD, check=False, log=OUT / "ctest.log")
    m = re.search(r"(\d+)% tests passed, (\d+) tests failed out of (\d+)", p.stdout)
    res["ctest"] = {"returncode": p.returncode, "summary": m.group(0) if m else p.stdout[-300:]}
    if python:
        env = dict(os.environ, PH15RT_LIB_DIR=str(RT_BUILD), PYTHONPATH=str(REPO))
        p = sh([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                str(REPO / "runtime" / "python" / "tests")], cwd=REPO, env=env, check=False,
               log=OUT / "pytest.log")
        tail = [ln for ln in p.stdout.splitlines() if ln.strip()][-1:] or [""]
        res["pytest"] = {"returncode": p.returncode, "summary": tail[0]}
    if soak:
        exe = SOAK_BUILD / "soak"
        runs = []
        for args in (["--steps", "100000", "--rate", "3e-3"],
                     ["--steps", "30000", "--rate", "3e-3", "--host-qd", "--seed", "2"],
                     ["--steps", "30000", "--rate", "3e-3", "--reaction", "ramp", "--seed", "3"],
                     ["--steps", "30000", "--rate", "3e-3", "--reaction", "hold", "--seed", "4"]):
            with tempfile.TemporaryDirectory() as td:
                js = Path(td) / "s.json"
                p = sh([str(exe), *args, "--quiet", "--json", str(js)], check=False)
                ok = p.returncode == 0 and js.exists()
                runs.append({"args": " ".join(args), "returncode": p.returncode,
                             "hash": json.loads(js.read_text())["hash"] if ok else None})
        res["soak"] = runs
    return res


def gcov_json(gcda: Path) -> list[dict[str, Any]]:
    """gcov's JSON for one object (the files it covers)."""
    with tempfile.TemporaryDirectory() as td:
        sh(["gcov", "--json-format", "--branch-probabilities", "--object-directory",
            str(gcda.parent), str(gcda)], cwd=Path(td))
        out: list[dict[str, Any]] = []
        for f in Path(td).glob("*.gcov.json.gz"):
            with gzip.open(f, "rt") as fh:
                out.extend(json.load(fh)["files"])
        return out


def collect() -> dict[str, Any]:
    """Merged coverage of runtime/src: per file, per line: count, function, branches."""
    lines: dict[str, dict[int, dict[str, Any]]] = defaultdict(dict)
    variants: dict[str, set[str]] = defaultdict(set)
    for gcda in sorted(OUT.rglob("*.gcda")):
        if "ph15_" not in gcda.name or not gcda.name.endswith(".c.gcda"):
            continue
        for f in gcov_json(gcda):
            path = Path(f["file"])
            if not path.is_absolute():
                path = (gcda.parent / path).resolve()
            try:
                rel = path.resolve().relative_to(SRC)
            except ValueError:
                continue
            name = str(rel)
            variants[name].add(str(gcda.relative_to(OUT)))
            for ln in f["lines"]:
                n = ln["line_number"]
                e = lines[name].setdefault(n, {"count": 0, "function": ln.get("function_name"),
                                               "branches": []})
                e["count"] += ln["count"]
                br = ln.get("branches", [])
                if len(e["branches"]) < len(br):
                    e["branches"].extend([0] * (len(br) - len(e["branches"])))
                for i, b in enumerate(br):
                    e["branches"][i] += b["count"]
    return {"lines": lines, "variants": {k: sorted(v) for k, v in variants.items()}}


def summarize(cov: dict[str, Any]) -> dict[str, Any]:
    files = {}
    for name, lines in sorted(cov["lines"].items()):
        n_lines = len(lines)
        hit = sum(1 for e in lines.values() if e["count"] > 0)
        n_br = sum(len(e["branches"]) for e in lines.values())
        br_hit = sum(1 for e in lines.values() for b in e["branches"] if b > 0)
        files[name] = {"lines": n_lines, "lines_hit": hit, "branches": n_br,
                       "branches_hit": br_hit,
                       "line_pct": 100.0 * hit / n_lines if n_lines else 100.0,
                       "branch_pct": 100.0 * br_hit / n_br if n_br else 100.0,
                       "objects": len(cov["variants"].get(name, []))}
    tot = {k: sum(f[k] for f in files.values())
           for k in ("lines", "lines_hit", "branches", "branches_hit")}
    tot["line_pct"] = 100.0 * tot["lines_hit"] / tot["lines"]
    tot["branch_pct"] = 100.0 * tot["branches_hit"] / tot["branches"]
    return {"files": files, "total": tot}


def required_uncovered(cov: dict[str, Any]) -> list[dict[str, Any]]:
    """Every untaken branch that must be taken (STRICT_FILES, FAULT_FUNCTIONS of ph15_step.c),
    minus the listed exclusions."""
    excl = json.loads(EXCLUSIONS.read_text()) if EXCLUSIONS.exists() else []
    skip = {(e["file"], e["function"], e["source"], int(e["branch"])) for e in excl}
    used: set[tuple[str, str, str, int]] = set()
    out = []
    for name, lines in cov["lines"].items():
        src = (SRC / name).read_text().splitlines()
        for n, e in sorted(lines.items()):
            fn = e.get("function") or ""
            need = name in STRICT_FILES or (name == "ph15_step.c" and fn in FAULT_FUNCTIONS)
            if not need:
                continue
            text = src[n - 1].strip() if n <= len(src) else ""
            for i, b in enumerate(e["branches"]):
                key = (name, fn, text, i)
                if key in skip:
                    used.add(key)
                    continue
                if b == 0:
                    out.append({"file": name, "line": n, "branch": i, "function": fn,
                                "source": text})
    for key in sorted(skip - used):  # an exclusion that no longer matches is an error
        out.append({"file": key[0], "line": 0, "branch": key[3], "function": key[1],
                    "source": f"STALE EXCLUSION (no such branch): {key[2]}"})
    return out


def report(summ: dict[str, Any], missing: list[dict[str, Any]], runs: dict[str, Any]) -> str:
    rows = [f"{'file':<20} {'lines':>13} {'branches':>15}"]
    for name, f in summ["files"].items():
        rows.append(f"{name:<20} {f['lines_hit']:>4}/{f['lines']:<4} {f['line_pct']:5.1f}% "
                    f"{f['branches_hit']:>4}/{f['branches']:<4} {f['branch_pct']:5.1f}%")
    t = summ["total"]
    rows.append(f"{'total':<20} {t['lines_hit']:>4}/{t['lines']:<4} {t['line_pct']:5.1f}% "
                f"{t['branches_hit']:>4}/{t['branches']:<4} {t['branch_pct']:5.1f}%")
    rows.append("")
    rows.append(f"ctest: {runs.get('ctest', {}).get('summary')}")
    if "pytest" in runs:
        rows.append(f"pytest runtime/python/tests: {runs['pytest']['summary']}")
    for r in runs.get("soak", []):
        rows.append(f"soak {r['args']}: rc {r['returncode']} hash {r['hash']}")
    rows.append("")
    if missing:
        rows.append(f"UNCOVERED required branches ({len(missing)}):")
        for m in missing:
            rows.append(f"  {m['file']}:{m['line']} branch {m['branch']} in {m['function']}: "
                        f"{m['source']}")
    else:
        rows.append("every branch of ph15_safety.c and of the fault paths of ph15_step.c "
                    f"({', '.join(FAULT_FUNCTIONS)}) is taken")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--skip-build", action="store_true")
    ap.add_argument("--no-python", action="store_true")
    ap.add_argument("--no-soak", action="store_true")
    a = ap.parse_args(argv)
    if shutil.which("gcov") is None:
        sys.stderr.write("gcov not found (it comes with gcc)\n")
        return 2
    OUT.mkdir(parents=True, exist_ok=True)
    if not a.skip_build:
        build()
    clear_counters()
    runs = run_suites(python=not a.no_python, soak=not a.no_soak)
    cov = collect()
    summ = summarize(cov)
    missing = required_uncovered(cov)
    text = report(summ, missing, runs)
    (OUT / "coverage.txt").write_text(text + "\n")
    (OUT / "coverage.json").write_text(json.dumps(
        {"summary": summ, "uncovered_required": missing, "runs": runs,
         "objects": cov["variants"]}, indent=1) + "\n")
    sys.stdout.write(text + "\n")
    failed_suites = runs["ctest"]["returncode"] != 0 or (
        "pytest" in runs and runs["pytest"]["returncode"] != 0) or any(
        r["returncode"] != 0 for r in runs.get("soak", []))
    if failed_suites:
        sys.stdout.write("a test suite failed under coverage (see build/coverage/*.log)\n")
    stale = readme_mismatch(summ["total"])
    if stale:
        sys.stdout.write(stale + "\n")
    return 1 if missing or failed_suites or stale else 0


def readme_mismatch(total: dict) -> str:
    """'' when the README's coverage row prints this run's totals (at its 0.1 % rounding),
    else what differs: the README's figure is a claim, and this run is its test."""
    readme = (REPO / "README.md").read_text()
    m = re.search(r"lines (\d+\.\d) %, branches (\d+\.\d) %", readme)
    if m is None:
        return "README.md has no 'lines X %, branches Y %' coverage figure"
    want = (f"{total['line_pct']:.1f}", f"{total['branch_pct']:.1f}")
    if (m.group(1), m.group(2)) != want:
        return (f"README.md says lines {m.group(1)} %, branches {m.group(2)} %; this run "
                f"measured lines {want[0]} %, branches {want[1]} %: update the README")
    return ""


if __name__ == "__main__":
    raise SystemExit(main())
