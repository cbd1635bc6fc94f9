"""The thin host adapters build with the strict flags and pass their tests (issue #6).

adapters/CMakeLists.txt (configured into build/adapters) builds the OpenHaptics servo
callback against a recording fake of the HD API and the Simulink wrappers, each for the
double and the float runtime, with their cmocka tests registered in ctest. The ros2_control
controller's ROS-independent core is compiled with g++ (no ROS headers) and run.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BUILD = REPO / "build" / "adapters"
CXX_FLAGS = ["-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
TIMEOUT = 600

pytestmark = pytest.mark.skipif(
    shutil.which("cmake") is None,
    reason="cmake is needed to build the adapters (.ci/run installs it)")


def _run(cmd: list[str], cwd: Path | None = None) -> str:
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT, check=False)
    assert r.returncode == 0, f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout[-6000:]}\n" \
                              f"{r.stderr[-4000:]}"
    return r.stdout + r.stderr


@pytest.fixture(scope="module")
def built() -> Path:
    _run(["cmake", "-S", str(REPO / "adapters"), "-B", str(BUILD), "-DCMAKE_BUILD_TYPE=Release"])
    log = _run(["cmake", "--build", str(BUILD), "-j2"])
    assert "warning" not in log.lower(), log  # -Werror everywhere; belt and braces
    return BUILD


def test_adapters_ctest(built: Path, proof) -> None:
    """The OpenHaptics callback (against the fake HD API) and the Simulink wrappers pass
    their cmocka tests for both the double and the float runtime."""
    out = _run(["ctest", "--output-on-failure", "-V"], cwd=built)
    summary = re.search(r"(\d+)% tests passed, (\d+) tests failed out of (\d+)", out)
    assert summary is not None, out[-3000:]
    assert summary[2] == "0"
    names = set(re.findall(r"Test +#\d+: (\S+)", out))
    expected = {f"test_{a}_{v}" for a in ("openhaptics", "simulink") for v in ("ph15", "ph15f")}
    assert expected <= names, names
    cases = re.findall(r"\[==========\] (\d+) test\(s\) run\.", out)
    failed = re.findall(r"\[  FAILED  \] (\d+) test", out)
    assert cases and not failed, out[-3000:]
    proof.record(f"ctest: {summary[3]} executables, {sum(map(int, cases))} cmocka cases, "
                 f"0 failed")
    for pattern in (r"power mismatch max [^\n]+", r"peak \|tau\| [^\n]+",
                    r"error 0x0300: [^\n]+", r"\d+ samples bit-identical[^\n]+"):
        hits = re.findall(pattern, out)
        if hits:
            proof.record(hits[0].strip())  # the double build's figure


def test_ros2_core_on_host(built: Path, tmp_path: Path, proof) -> None:
    """The ros2_control controller's core (include/ph15_ros2/core.hpp, no ROS headers)
    compiles with g++ -std=c++17 -Wall -Wextra -Wpedantic -Werror, converts joint
    conventions power-consistently, matches direct ph15_step calls, and allocates nothing
    in activate()/update()."""
    gxx = shutil.which("g++")
    if gxx is None:
        pytest.skip("g++ is not installed: the ROS 2 core test is C++17 (apt: g++)")
    lib = built / "runtime" / "libph15.a"
    assert lib.is_file(), f"{lib} was not built by the adapters project"
    exe = tmp_path / "test_core"
    _run([gxx, *CXX_FLAGS, "-I", str(REPO / "adapters/ros2/include"),
          "-I", str(REPO / "runtime/include"), "-I", str(REPO / "generated"),
          str(REPO / "adapters/ros2/test/test_core.cpp"), str(lib), "-lm", "-o", str(exe)])
    out = _run([str(exe)])
    m = re.search(r"(\d+) of (\d+) checks passed", out)
    assert m is not None and m[1] == m[2], out
    alloc = re.search(r"heap allocations in activate\(\)\+update\(\): (\d+)", out)
    assert alloc is not None and alloc[1] == "0", out
    for line in out.strip().splitlines():
        proof.record(line)
