"""The README's promises that a test can check directly."""

from __future__ import annotations

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text()
#: where the tests the README cites live (pyproject's testpaths and the C tests)
TEST_DIRS = (
    "verify",
    "runtime",
    "sim/tests",
    "soak/tests",
    "firmware/tests",
    "packaging/tests",
    "adapters",
    "fuzz",
)


def test_servo_loop_example_is_the_built_file(proof) -> None:
    """The servo loop shown in the README is byte-for-byte the example that ctest builds
    and runs (runtime/examples/servo_loop.c)."""
    m = re.search(
        r"<!-- servo-loop-example -->\n```c\n(.*?)```\n<!-- /servo-loop-example -->", README, re.S
    )
    assert m, "README lacks the marked servo-loop example"
    assert m.group(1) == (REPO / "runtime/examples/servo_loop.c").read_text()
    proof.record(f"{m.group(1).count(chr(10))} lines identical")


def test_readme_commands_are_make_targets(proof) -> None:
    """Every `make <target>` the README names is a target of the Makefile."""
    makefile = (REPO / "Makefile").read_text()
    targets = set(re.findall(r"^([a-z][a-z-]*):", makefile, re.M))
    named = set(re.findall(r"`make ([a-z-]+)`", README)) | set(
        re.findall(r"^make ([a-z-]+)", README, re.M)
    )
    missing = sorted(named - targets)
    assert not missing, f"README names missing make targets: {missing}"
    proof.record(f"targets named: {', '.join(sorted(named))}")


def test_readme_names_existing_tests(proof) -> None:
    """Every test file and test function the README cites as evidence exists."""
    cited = re.findall(r"`((?:verify|runtime|sim)/[\w/]+\.py)(?:::(\w+)\*?)?`", README)
    bare = re.findall(r"`(test_\w+\.py)(?:::(\w+)\*?)?`", README)
    for f, t in bare:  # a bare file name: the test directory that holds it
        hits = sorted(p for d in TEST_DIRS for p in (REPO / d).rglob(f))
        assert hits, f"{f} not found in {TEST_DIRS}"
        cited.append((str(hits[0].relative_to(REPO)), t))
    assert cited
    for path, func in cited:
        text = (REPO / path).read_text()
        if func:
            assert f"def {func}" in text, f"{path}::{func} not found"
    proof.record(f"{len(cited)} citations resolved")


def test_readme_images_exist(proof) -> None:
    """Every image the README shows is in the repository."""
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README)
    assert images
    missing = [i for i in images if not (REPO / i).is_file()]
    assert not missing, missing
    proof.record(f"{len(images)} images present")


def test_readme_carries_the_fault_table(proof) -> None:
    """The README's fault table is the projection (row, injection, tests, measured latency)
    of docs/fault_table.md's 25 rows, and every test function it names exists."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("rft", REPO / "docs" / "readme_fault_table.py")
    assert spec and spec.loader
    rft = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(rft)
    full = (REPO / "docs" / "fault_table.md").read_text()
    m = re.search(re.escape(rft.START) + r"\n(.*?)" + re.escape(rft.END), README, re.S)
    assert m, "README lacks the fault-table block"
    assert m.group(1) == rft.readme_block(full), "regenerate: python docs/readme_fault_table.py"
    sources = "".join(
        p.read_text() for d in TEST_DIRS for p in (REPO / d).rglob("*") if p.suffix in (".c", ".py")
    )
    names = set(re.findall(r"`(test_\w+?)`", m.group(1)))
    missing = sorted(n for n in names if not re.search(rf"\b{n}\b", sources))
    assert not missing, missing
    proof.record(f"25 rows identical to docs/fault_table.md; {len(names)} test names found")


def test_readme_operation_counts(proof) -> None:
    """The model section's figures: the fused hot path's SX operation count, the energy
    form's (the Lagrangian graph with the same CSE) and their ratio, and the number of
    lumped parameters (20 coefficients plus l1, l2), recomputed from derive/."""
    import casadi as ca

    from derive import codegen, model_casadi

    fused = codegen.casadi_functions()["dynamics"].n_instructions()
    m = model_casadi.derive_model()
    energy = ca.Function("energy", [m.q, m.qd, m.p], [m.x, m.J, m.Jdot, m.M, m.S, m.g],
                         {"cse": True}).n_instructions()
    n_pi = int(codegen.code_graphs().pi.numel())
    text = " ".join(README.split())
    assert f"needs {fused} SX operations for x, J, J̇, M, S and g together" in text
    assert f"needs {energy}, {energy / fused:.1f}× as many" in text
    assert n_pi == 22 and "Those 20 coefficients (plus l1, l2)" in text
    proof.record(f"fused {fused} SX operations, energy form {energy} ({energy / fused:.2f}x), "
                 f"{n_pi} lumped parameters")


def _registered_tests() -> set[str]:
    """Names of the tests that run: cmocka_unit_test(...) registrations in C and C++ test
    files, `def test_*` in Python test files, `static void test_*()` called from a C++
    main (the ROS 2 core test)."""
    names: set[str] = set()
    for d in TEST_DIRS:
        for p in (REPO / d).rglob("*"):
            if p.suffix not in (".c", ".cpp", ".py") or "build" in p.parts:
                continue
            text = p.read_text(errors="replace")
            names |= set(re.findall(r"cmocka_unit_test\((test_\w+)\)", text))
            names |= set(re.findall(r"^def (test_\w+)\(", text, re.M))
            if p.suffix == ".cpp":
                names |= set(re.findall(r"^\s+(test_\w+)\(\);", text, re.M))
    return names


def test_every_cited_test_name_is_a_registered_test(proof) -> None:
    """Every `test_*` name the README and docs/fault_table.md cite in backticks is a test
    that runs (a registered cmocka test or a pytest function), not only a word somewhere in
    the sources; and every "`X.c` (double and float, N tests)" count equals X.c's
    registrations (an audit found 13 claimed for 14)."""
    docs = README + (REPO / "docs" / "fault_table.md").read_text()
    cited = set(re.findall(r"`(test_\w+)`", docs))  # a file name (`test_x.py`) has a dot
    registered = _registered_tests()
    missing = sorted(c for c in cited if c not in registered)
    assert not missing, f"cited but not registered tests: {missing}"
    counts = re.findall(r"`(\w+\.c)` \(double and float, (\d+) tests\)", docs)
    for fname, n in counts:
        path = next((REPO / "runtime" / "tests").glob(fname))
        got = len(re.findall(r"cmocka_unit_test\(test_\w+\)", path.read_text()))
        assert got == int(n), f"{fname}: {n} tests claimed, {got} registered"
    proof.record(f"{len(cited)} cited test names registered; {len(counts)} test counts match")
