"""The Python side builds as a wheel from the repository (issue #6).

``pip wheel . --no-deps`` runs on a copy of the repository's files (tracked and untracked,
not ignored: what a checkout holds, without build/ or .venv/), so the build neither writes
into the working tree nor picks up stale setuptools output. pyproject.toml asks for
setuptools>=77 in an isolated build environment (from PyPI or pip's cache). The wheel is
then inspected against the source tree and unpacked outside the repository to import it.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tomllib
import zipfile
from dataclasses import dataclass
from email.parser import Parser
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
#: wheel top-level package -> its directory in the source tree (pyproject.toml)
PACKAGES = {"derive": "derive", "sim": "sim", "ph15rt": "runtime/python/ph15rt",
            "bench": "bench"}
NETWORK_HINTS = ("No matching distribution found for setuptools", "Could not fetch URL",
                 "NewConnectionError", "Temporary failure in name resolution",
                 "Network is unreachable", "ConnectionError")


def _req(text: str) -> tuple[str, frozenset[str]]:
    """'numpy>=1.26,<3' -> ('numpy', {'>=1.26', '<3'}): specifier order is not significant."""
    m = re.fullmatch(r"\s*([A-Za-z0-9_.\-]+)\s*(.*?)\s*", text.split(";")[0])
    assert m is not None, text
    return m[1].lower(), frozenset(x.strip() for x in m[2].split(",") if x.strip())


def _checkout_copy(dst: Path) -> None:
    r = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=REPO,
                       capture_output=True, check=False)
    if r.returncode == 0:
        for rel in filter(None, r.stdout.decode().split("\0")):
            src = REPO / rel
            if src.is_file():  # skip deleted-but-tracked files
                (dst / rel).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(src, dst / rel)
    else:  # no git: the same thing by exclusion
        shutil.copytree(REPO, dst, dirs_exist_ok=True, ignore=shutil.ignore_patterns(
            ".git", ".venv", "build", "*.egg-info", "__pycache__", ".pytest_cache",
            ".ruff_cache", ".hypothesis", "*.so", "*.o"))


@dataclass
class Built:
    wheel: Path
    src: Path  # the snapshot of the repository the wheel was built from


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> Built:
    root = tmp_path_factory.mktemp("ph15wheel")
    src, out = root / "src", root / "dist"
    _checkout_copy(src)
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHONPATH")}
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", ".", "--no-deps", "-w", str(out),
                        "--disable-pip-version-check"], cwd=src, env=env,
                       capture_output=True, text=True, timeout=600, check=False)
    if r.returncode != 0 and any(h in r.stdout + r.stderr for h in NETWORK_HINTS):
        pytest.skip("the isolated build needs setuptools>=77 from PyPI (or pip's cache), "
                    "which is unreachable here: " + (r.stderr.strip().splitlines() or [""])[-1])
    assert r.returncode == 0, f"pip wheel failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    wheels = sorted(out.glob("ph15-*.whl"))
    assert len(wheels) == 1, wheels
    return Built(wheels[0], src)


def test_wheel_contains_the_packages_and_scenarios(built: Built, proof) -> None:
    """The wheel holds every module of derive/, sim/, ph15rt/ and bench/ byte for byte plus
    the scenario TOMLs, no tests, and the metadata of pyproject.toml."""
    wheel, src = built.wheel, built.src
    project = tomllib.loads((src / "pyproject.toml").read_text())["project"]
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        for pkg, rel in PACKAGES.items():
            d = src / rel
            modules = sorted(p.name for p in d.glob("*.py"))
            assert f"{pkg}/__init__.py" in names
            for m in modules:
                assert z.read(f"{pkg}/{m}") == (d / m).read_bytes(), f"{pkg}/{m}"
            shipped = sorted(n.split("/", 1)[1] for n in names
                             if n.startswith(f"{pkg}/") and n.endswith(".py"))
            assert shipped == modules, pkg  # nothing more: no tests, no stale modules
        tomls = sorted(p.name for p in (src / "sim" / "scenarios").glob("*.toml"))
        assert tomls, "no scenario files in sim/scenarios"
        for t in tomls:
            assert z.read(f"sim/scenarios/{t}") == (src / "sim/scenarios" / t).read_bytes()
        assert not [n for n in names if "/tests/" in n or n.startswith(("verify/", "tests/"))]
        dist = f"ph15-{project['version']}.dist-info"
        meta = Parser().parsestr(z.read(f"{dist}/METADATA").decode())
    assert meta["Name"] == project["name"] and meta["Version"] == project["version"]
    assert meta["Requires-Python"] == project["requires-python"]
    requires = [_req(r) for r in meta.get_all("Requires-Dist") if "extra ==" not in r]
    base = project["dependencies"]
    assert sorted(requires) == sorted(_req(b) for b in base), (base, requires)
    n_py = sum(n.endswith(".py") for n in names)
    proof.record(f"{wheel.name}: {len(names)} entries, {n_py} modules of "
                 f"{', '.join(PACKAGES)}, {len(tomls)} scenario TOMLs; "
                 f"Requires-Dist {', '.join(base)}")


def _probe(wheel: Path, tmp: Path, code: str) -> subprocess.CompletedProcess[str]:
    """Run code with only the unpacked wheel (and the venv's dependencies) importable."""
    site = tmp / "site"
    with zipfile.ZipFile(wheel) as z:
        z.extractall(site)
    cwd = tmp / "elsewhere"
    cwd.mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    env["PYTHONPATH"] = str(site)
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300, check=False)


def test_wheel_imports_outside_the_repository(built: Built, tmp_path: Path, proof) -> None:
    """Unpacked outside the repository, the wheel's four packages import from the wheel (not
    from the source tree) and sim finds its scenario files next to its modules."""
    r = _probe(built.wheel, tmp_path, (
        "import derive, sim, ph15rt, bench, derive.codegen, derive.params, sim.config\n"
        "for m in (derive, sim, ph15rt, bench): print(m.__file__)\n"
        "import json\n"
        "print(json.dumps(sorted(p.name for p in sim.config.SCENARIO_DIR.glob('*.toml'))))\n"))
    assert r.returncode == 0, r.stderr
    *files, tomls = r.stdout.strip().splitlines()
    site = str(tmp_path / "site")
    assert all(f.startswith(site) for f in files), files
    assert json.loads(tomls) == sorted(p.name for p in (built.src / "sim/scenarios").glob("*.toml"))
    proof.record("imported from the unpacked wheel: " + ", ".join(
        Path(f).parent.name for f in files))


def test_wheel_loads_robot_and_scenarios_outside_the_repository(built: Built,
                                                                 tmp_path: Path) -> None:
    """Unpacked outside the repository, the wheel loads the robot parameter file and every
    shipped scenario."""
    r = _probe(built.wheel, tmp_path, (
        "import derive.params, sim.config\n"
        "derive.params.load_robot()\n"
        "print(len(sim.config.load_all()))\n"))
    assert r.returncode == 0, r.stderr[-2000:]
