"""Static and semantic analysis of the C runtime and the generated model, plus ruff.

    python analysis/lint.py [--tools ruff,cppcheck,clang-tidy,gcc,eva] [--install]

Tools (each prints one PASS/FAIL line; the run exits 1 on any unjustified finding and 2
when a tool is missing):

* ruff       every Python file of the repository (pyproject.toml settings)
* cppcheck   cppcheck 2.10 with the MISRA C:2012 addon over runtime/ and generated/, double
             and float builds; MISRA findings must be deviated per rule and scope in
             analysis/misra_deviations.md, cppcheck's own findings justified in
             analysis/justified.toml
* clang-tidy cert-*, bugprone-*, clang-analyzer-* (analysis/.clang-tidy) over runtime/src
             (double and float) and generated/*.c; findings justified in justified.toml
* gcc        gcc -fanalyzer with -Wall -Wextra -Wconversion -Wdouble-promotion
             -Wfloat-equal over runtime/src and generated/*.c (double and float)
* eva        Frama-C Eva over every generated function with the declared input box
             (analysis/frama-c/eva_harness.c); alarms must be justified in
             analysis/frama-c/ALARMS.md; a canary run with a widened box must report alarms

``--install`` (as root): apt-get the Debian packages cppcheck, clang-tidy, frama-c-base
when missing. Raw outputs go to build/analysis/.
"""

from __future__ import annotations

import argparse
import fnmatch
import os
import re
import shutil
import subprocess
import sys
import tomllib
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "build" / "analysis"
PY = ROOT / ".venv" / "bin" / "python"
RUFF = ROOT / ".venv" / "bin" / "ruff"
RUFF_DIRS = (".",)  # the whole repository (ruff skips .venv/, build/ by default)
APT = {"cppcheck": "cppcheck", "clang-tidy": "clang-tidy", "frama-c": "frama-c-base",
       "gcc": "gcc"}
RUNTIME_C = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "runtime" / "src").glob("*.c"))
INC = ["-I", "runtime/include", "-I", "runtime/src", "-I", "generated"]
# the two builds: (defines, generated model source)
BUILDS = (("-UPH15_USE_FLOAT", "generated/ph15_gen.c"), ("-DPH15_USE_FLOAT",
                                                          "generated/ph15_genf.c"))
TOOLS = ("ruff", "cppcheck", "clang-tidy", "gcc", "eva")


def say(msg: str) -> None:
    sys.stdout.write(msg + "\n")
    sys.stdout.flush()


@dataclass(frozen=True)
class Finding:
    tool: str
    rule: str
    path: str
    line: int
    message: str

    def source(self) -> str:
        try:
            return (ROOT / self.path).read_text(errors="replace").splitlines()[self.line - 1]
        except (OSError, IndexError):
            return ""

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: [{self.tool} {self.rule}] {self.message}"


@dataclass
class Result:
    tool: str
    ok: bool
    findings: list[Finding] = field(default_factory=list)
    unjustified: list[Finding] = field(default_factory=list)
    note: str = ""


def rel(path: str) -> str:
    p = Path(path)
    if not p.is_absolute():
        p = ROOT / p
    try:
        return str(p.resolve().relative_to(ROOT))
    except ValueError:
        return str(p)


def run(cmd: list[str], log: Path, **kw) -> subprocess.CompletedProcess:
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, **kw)
    log.parent.mkdir(parents=True, exist_ok=True)
    log.write_text(f"$ {' '.join(cmd)}\n{r.stdout}\n{r.stderr}")
    return r


# --------------------------------------------------------------------------------------
# justification files
# --------------------------------------------------------------------------------------


def load_justified() -> list[dict]:
    with (ROOT / "analysis" / "justified.toml").open("rb") as fh:
        return tomllib.load(fh).get("finding", [])


def load_deviations() -> dict[str, set[str]]:
    """MISRA rule -> scopes, from the table of analysis/misra_deviations.md."""
    text = (ROOT / "analysis" / "misra_deviations.md").read_text()
    out: dict[str, set[str]] = {}
    for m in re.finditer(r"^\|\s*(\d+\.\d+)\s*\|\s*[AR]M?\s*\|\s*([^|]+)\|\s*([^|]+)\|", text,
                         re.M):
        if len(m.group(3).strip()) < 20:
            raise SystemExit(f"misra_deviations.md: rule {m.group(1)} has no real reason")
        out[m.group(1)] = {s.strip() for s in m.group(2).split(",") if s.strip()}
    return out


def load_alarm_justifications() -> list[tuple[str, str]]:
    """(file glob, source fragment) rows of the table in analysis/frama-c/ALARMS.md."""
    text = (ROOT / "analysis" / "frama-c" / "ALARMS.md").read_text()
    part = text.split("## Justified alarms", 1)[-1]
    rows = []
    for line in part.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0] not in ("file", "---") and not cells[0].startswith("-"):
            rows.append((cells[0], cells[1].strip("`")))
    return rows


def justify(findings: list[Finding], entries: list[dict], used: Counter) -> list[Finding]:
    bad = []
    for f in findings:
        for i, e in enumerate(entries):
            if (e["tool"] == f.tool and fnmatch.fnmatch(f.rule, e["rule"])
                    and fnmatch.fnmatch(f.path, e["path"])
                    and ("source" not in e or e["source"] in f.source())):
                used[i] += 1
                break
        else:
            bad.append(f)
    return bad


# --------------------------------------------------------------------------------------
# tools
# --------------------------------------------------------------------------------------


def tool_ruff() -> Result:
    if not RUFF.exists():
        return Result("ruff", False, note="ruff not installed (make setup)")
    r = run([str(RUFF), "check", *RUFF_DIRS], OUT / "ruff.log")
    found = [Finding("ruff", m.group(3), rel(m.group(1)), int(m.group(2)), "")
             for m in re.finditer(r"^(\S+?):(\d+):\d+: (\w+\d+)", r.stdout, re.M)]
    if r.returncode != 0 and not found:
        n = re.search(r"Found (\d+) error", r.stdout)
        found = [Finding("ruff", "?", "?", 0, r.stdout.strip()[:200])] * int(
            n.group(1) if n else 1)
    return Result("ruff", r.returncode == 0, found, found if r.returncode else [])


_CPPCHECK_LINE = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+):(?P<sev>\w+):(?P<id>[\w.-]+):"
                            r"(?P<msg>.*)$", re.M)


def tool_cppcheck(entries: list[dict], used: Counter) -> Result:
    if shutil.which("cppcheck") is None:
        return Result("cppcheck", False, note="cppcheck not installed")
    deviations = load_deviations()
    findings: set[Finding] = set()
    for n, (define, model) in enumerate(BUILDS):
        build = OUT / "cppcheck" / str(n)
        # fresh every run: the MISRA addon's whole-program data in a reused build dir kept a
        # header's old line numbers after a regeneration and reported its typedef twice
        # (rule 5.6) against the file as it is now
        shutil.rmtree(build, ignore_errors=True)
        build.mkdir(parents=True, exist_ok=True)
        r = run(["cppcheck", "--std=c99", "--enable=warning,style,performance,portability",
                 "--inline-suppr", "--addon=misra", "--error-exitcode=0", "-q",
                 "--template={file}:{line}:{severity}:{id}:{message}", define, *INC,
                 f"--cppcheck-build-dir={build}", "runtime/src", model],
                OUT / f"cppcheck_{n}.log")
        for m in _CPPCHECK_LINE.finditer(r.stderr):
            if m.group("id") in ("missingIncludeSystem", "unmatchedSuppression",
                                 "checkersReport"):
                continue
            findings.add(Finding("cppcheck", m.group("id"), rel(m.group("file")),
                                 int(m.group("line")), m.group("msg").strip()))
    ordered = sorted(findings, key=lambda f: (f.path, f.line, f.rule))
    misra = [f for f in ordered if f.rule.startswith("misra-c2012-")]
    other = [f for f in ordered if not f.rule.startswith("misra-c2012-")]
    bad = []
    per_rule: Counter = Counter()
    for f in misra:
        rule = f.rule.removeprefix("misra-c2012-")
        scope = f.path.split("/", 1)[0]
        per_rule[(rule, scope)] += 1
        if scope not in deviations.get(rule, set()):
            bad.append(f)
    unused = sorted(f"{r} ({s})" for r, scopes in deviations.items() for s in scopes
                    if per_rule[(r, s)] == 0)
    bad += justify(other, entries, used)
    rules = ", ".join(f"{r}:{s[0]}={n}" for (r, s), n in sorted(
        per_rule.items(), key=lambda kv: (tuple(int(x) for x in kv[0][0].split(".")),
                                          kv[0][1])))
    note = (f"{len(misra)} MISRA findings in {len(per_rule)} rule/scope pairs [{rules}]; "
            f"{len(other)} cppcheck findings")
    if unused:
        note += f"; deviations not needed by this run: {', '.join(unused)}"
    return Result("cppcheck", not bad, ordered, bad, note)


_DIAG = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+):\d+: (?P<kind>warning|error): "
                   r"(?P<msg>.*?) \[(?P<rule>[^\]]+)\]$", re.M)


def tool_clang_tidy(entries: list[dict], used: Counter) -> Result:
    if shutil.which("clang-tidy") is None:
        return Result("clang-tidy", False, note="clang-tidy not installed")
    cfg = str(ROOT / "analysis" / ".clang-tidy")
    findings: set[Finding] = set()
    jobs = [(f, d) for d, _ in BUILDS for f in RUNTIME_C]
    jobs += [(model, "") for _, model in BUILDS]
    for n, (src, define) in enumerate(jobs):
        args = ["-std=c99", *INC] + ([define] if define.startswith("-D") else [])
        r = run(["clang-tidy", "--quiet", f"--config-file={cfg}", src, "--", *args],
                OUT / "clang-tidy" / f"{n}_{Path(src).stem}.log")
        for m in _DIAG.finditer(r.stdout):
            findings.add(Finding("clang-tidy", m.group("rule"), rel(m.group("file")),
                                 int(m.group("line")), m.group("msg")))
        if r.returncode != 0 and not _DIAG.search(r.stdout):
            findings.add(Finding("clang-tidy", "tool-error", src, 0, r.stderr.strip()[:300]))
    ordered = sorted(findings, key=lambda f: (f.path, f.line, f.rule))
    bad = justify(ordered, entries, used)
    rules = Counter(f.rule for f in ordered)
    return Result("clang-tidy", not bad, ordered, bad,
                  f"{len(ordered)} findings " + str(dict(rules)) if rules else "no findings")


def tool_gcc(entries: list[dict], used: Counter) -> Result:
    if shutil.which("gcc") is None:
        return Result("gcc", False, note="gcc not installed")
    flags = ["-std=c99", "-O1", "-fanalyzer", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion",
             "-Wdouble-promotion", "-Wfloat-equal", "-Wshadow", *INC, "-c", "-o", os.devnull]
    findings: set[Finding] = set()
    for n, (define, model) in enumerate(BUILDS):
        for src in [*RUNTIME_C, model]:
            extra = [define] if define.startswith("-D") else []
            is_gen = src.startswith("generated/")
            # the generated files are built with PH15_GEN_FLAGS (no -Wconversion) by CMake;
            # analyse them with the same set plus -fanalyzer and -Wfloat-equal
            fl = [f for f in flags if not (is_gen and f == "-Wconversion")]
            r = run(["gcc", *fl, *extra, src], OUT / "gcc" / f"{n}_{Path(src).stem}.log")
            for m in _DIAG.finditer(r.stderr):
                findings.add(Finding("gcc", m.group("rule"), rel(m.group("file")),
                                     int(m.group("line")), m.group("msg")))
            if r.returncode != 0 and not _DIAG.search(r.stderr):
                findings.add(Finding("gcc", "compile-error", src, 0, r.stderr.strip()[:300]))
    ordered = sorted(findings, key=lambda f: (f.path, f.line, f.rule))
    bad = justify(ordered, entries, used)
    analyzer = [f for f in ordered if f.rule.startswith("-Wanalyzer")]
    rules = Counter(f.rule for f in ordered)
    return Result("gcc", not bad, ordered, bad,
                  f"{len(analyzer)} -fanalyzer findings; all warnings: {dict(rules) or 0}")


_ALARM = re.compile(r"^\[eva:alarm\] (?P<file>[^:\n]+):(?P<line>\d+): Warning: *\n\s*(?P<msg>.*)$",
                    re.M)


def tool_eva() -> Result:
    if shutil.which("frama-c") is None:
        return Result("eva", False, note="frama-c not installed (Debian frama-c-base)")
    r = subprocess.run([str(PY), "fuzz/gen_ranges.py", str(OUT / "ph15_ranges.h")], cwd=ROOT,
                       env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True,
                       text=True)
    if r.returncode != 0:
        return Result("eva", False, note=f"gen_ranges.py failed: {r.stderr.strip()[:300]}")
    justified = load_alarm_justifications()
    findings: list[Finding] = []
    bad: list[Finding] = []
    notes = []
    ok = True
    runs = [(m, e, c) for c in (False, True) for m in BUILDS for e in ("eva_c02", "eva_mahi")
            if not c or e == "eva_c02"]
    for (define, model), entry, canary in runs:
        cpp = f"-I{ROOT / 'generated'} -I{OUT}"
        if define == "-DPH15_USE_FLOAT":
            cpp += " -DEVA_FLOAT"
        if canary:
            cpp += " -DEVA_CANARY"
        tag = f"{entry}{'_f' if 'FLOAT' in cpp else ''}{'_canary' if canary else ''}"
        res = run(["frama-c", f"-cpp-extra-args={cpp}", model,
                   "analysis/frama-c/eva_harness.c", "-eva", "-main", entry,
                   "-eva-msg-key=-initial-state,-final-states"],
                  OUT / "eva" / f"{tag}.log", timeout=900)
        text = res.stdout + res.stderr
        alarms = [Finding("eva", m.group("msg").strip(), rel(m.group("file")),
                          int(m.group("line")), m.group("msg").strip())
                  for m in _ALARM.finditer(text)]
        total = re.search(r"(\d+) alarms? generated", text)
        pre = re.search(r"Preconditions\s+(\d+) valid\s+(\d+) unknown\s+(\d+) invalid", text)
        reached = re.search(r"(\d+) statements reached \(out of (\d+)\): (\d+)% coverage", text)
        if canary:
            if not total or int(total.group(1)) == 0:
                ok = False
                notes.append(f"{tag}: canary reported no alarm: the setup cannot fail")
            else:
                notes.append(f"canary {int(total.group(1))} alarms (expected > 0)")
            continue
        if res.returncode != 0 or not total or not pre or not reached:
            ok = False
            notes.append(f"{tag}: analysis did not complete (see {OUT / 'eva' / tag}.log)")
            continue
        findings += alarms
        for a in alarms:
            if not any(fnmatch.fnmatch(a.path, g) and frag in a.source() for g, frag in justified):
                bad.append(a)
        if int(pre.group(2)) or int(pre.group(3)) or reached.group(3) != "100":
            ok = False
            notes.append(f"{tag}: preconditions unknown/invalid {pre.group(2)}/{pre.group(3)}, "
                         f"coverage {reached.group(3)} %")
        shows = re.findall(r"Frama_C_show_each_(\w+):\s*\n?\s*(.*?)(?=\n\[|\Z)", text, re.S)
        rng = {k: " ".join(v.split()) for k, v in shows}
        notes.append(f"{tag}: {total.group(1)} alarms, {reached.group(1)} statements 100 %, "
                     f"g in {rng.get('g', '?')}")
    return Result("eva", ok and not bad, findings, bad, "; ".join(notes))


# --------------------------------------------------------------------------------------


def install(tools: list[str]) -> None:
    need = []
    for t in tools:
        exe = {"cppcheck": "cppcheck", "clang-tidy": "clang-tidy", "gcc": "gcc",
               "eva": "frama-c"}.get(t)
        if exe and shutil.which(exe) is None:
            need.append(APT[exe])
    if need and os.geteuid() == 0:
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "update", "-qq"], check=True, env=env)
        subprocess.run(["apt-get", "install", "-y", "-qq", *need], check=True, env=env)
    elif need:
        say("lint: missing tools (need root to install): " + " ".join(need))


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tools", default=",".join(TOOLS))
    ap.add_argument("--install", action="store_true")
    args = ap.parse_args(argv[1:])
    tools = [t for t in args.tools.split(",") if t]
    unknown = [t for t in tools if t not in TOOLS]
    if unknown:
        say(f"lint: unknown tools {unknown}; known: {', '.join(TOOLS)}")
        return 2
    if args.install:
        install(tools)
    OUT.mkdir(parents=True, exist_ok=True)
    entries = load_justified()
    used: Counter = Counter()
    results = []
    for t in tools:
        if t == "ruff":
            res = tool_ruff()
        elif t == "cppcheck":
            res = tool_cppcheck(entries, used)
        elif t == "clang-tidy":
            res = tool_clang_tidy(entries, used)
        elif t == "gcc":
            res = tool_gcc(entries, used)
        else:
            res = tool_eva()
        results.append(res)
        status = "PASS" if res.ok else "FAIL"
        say(f"lint: {res.tool}: {status}: {len(res.findings)} findings, "
            f"{len(res.unjustified)} unjustified. {res.note}")
        for f in res.unjustified[:50]:
            say(f"  UNJUSTIFIED {f}")
        if len(res.unjustified) > 50:
            say(f"  ... and {len(res.unjustified) - 50} more")
    ran = {"cppcheck", "clang-tidy", "gcc"} & set(tools)
    stale = [e for i, e in enumerate(entries) if e["tool"] in {
        "cppcheck": "cppcheck", "clang-tidy": "clang-tidy", "gcc": "gcc"}.keys() & ran
        and used[i] == 0]
    for e in stale:
        say(f"lint: note: justified.toml entry matched nothing: {e['tool']} {e['rule']} "
            f"{e['path']}")
    failed = [r.tool for r in results if not r.ok]
    missing = [r.tool for r in results if not r.ok and "not installed" in r.note]
    say(f"lint: {len(results) - len(failed)} passed, {len(failed)} failed"
        + (f" ({', '.join(failed)})" if failed else ""))
    if missing:
        return 2
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
