"""The 10^5-step soak (reliability.md (b) row 20; CI version of soak/RESULTS.md's 10^7 run).

soak/soak.c drives the ph15 runtime (static double library) in closed loop with the
simulated PHANToM (sim/c/ph15sim.c: MAHI CAD parameters against the controller's
Cavusoglu model, unknown payload, friction, soft hard stops, noise + quantisation) under tip
pushes, NDOB mode switches and random injections from the fault table (every type at least
once, shuffle bag), with operator recovery after each fault. The properties and their bounds
are derived in soak/run_soak.py (module docstring); this file asserts them.
"""

from __future__ import annotations

import math
import shutil
from typing import Any

import pytest

from sim import engine
from soak import run_soak

STEPS = 100_000
SEED = 1
RATE = 3e-3  # injections per idle cycle: about 80 injections in 100 s of simulated time
PARAM_PERIOD_US = 0.0  # row 21: the writer thread publishes as fast as it can
TSAN_STEPS = 30_000

pytestmark = pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")


@pytest.fixture(scope="module")
def soak() -> dict[str, Any]:
    exe = run_soak.build()
    have_vg = shutil.which("valgrind") is not None
    return run_soak.summarize(STEPS, SEED, RATE, cost=have_vg, memory=have_vg, exe=exe,
                              param_writer=PARAM_PERIOD_US)


def _check(res: dict[str, Any], prefix: str) -> dict[str, Any]:
    rows = [r for r in res["checks"] if r["property"].startswith(prefix)]
    assert len(rows) == 1, prefix
    return rows[0]


def test_torque_bounded_and_rate_limited(soak, proof):
    """Over 10^5 closed-loop cycles with injections, |tau_i| <= tau_max_i, every change is
    within dtau_max dt_eff, rejected samples hold the torque bit for bit and RAMP never
    increases |tau_i|."""
    for p in ("|tau_i| <= tau_max_i", "|dtau| <= dtau_max", "rejected sample holds",
              "RAMP: |tau_i| never grows"):
        r = _check(soak, p)
        assert r["ok"], r
    s = soak["summary"]
    step = [round(v, 4) for v in s["max_dtau_per_cycle"]]
    proof.record(f"max |tau| {[round(v, 4) for v in s['max_abs_tau']]} N m (tau_max "
                 f"{s['tau_max']}); max per-cycle change {step} N m")


def test_limit_guards_act_in_closed_loop(soak, proof):
    """The joint-limit guards of row 9 are exercised by the soak, not only by the unit tests:
    the speed limit near the limits (SPEED_LIMIT), the joint walls and the workspace walls
    each act in accepted cycles while every bound above holds."""
    f = soak["summary"]["flags_ok_cycles"]
    assert f["speed_limit"] > 0 and f["joint_wall"] > 0 and f["workspace"] > 0, f
    proof.record(f"accepted cycles with SPEED_LIMIT {f['speed_limit']}, JOINT_WALL "
                 f"{f['joint_wall']}, WORKSPACE {f['workspace']} of {STEPS}")


def test_observer_and_state_bounded(soak, proof):
    """|tau_NDOB,i| and |tau_comp,i| stay below B_u,i + Y_i V_i (B_u: max|ghat| + max |Shat qd|
    + Y V + tau_max over the plausible box), |qd_used,i| <= V_i = v_max_i + jump_margin_i /
    dt_min, and q (used, and the plant's while controlled) stays inside the plausible box."""
    for p in ("|tau_NDOB,i| <=", "|tau_comp,i| <=", "|qd_used,i| <= V_i", "q used inside",
              "plant q inside"):
        r = _check(soak, p)
        assert r["ok"], r
    m = soak["model_maxima"]
    assert m["q1_invariance_dev"] <= 1e-12  # g and S independent of q1 (the grid is 2-D)
    s, b = soak["summary"], soak["bounds"]
    proof.record(f"max |tau_NDOB| {[round(v, 4) for v in s['max_abs_tau_ndob']]} <= "
                 f"{[round(v, 3) for v in b['tau_ndob']]} N m; max |qd_used| "
                 f"{[round(v, 2) for v in s['max_abs_qd_used']]} <= {b['V']} rad/s")


def test_no_nan_no_heap_no_surprises(soak, proof):
    """No non-finite value in any ph15_output, zero heap calls after init (counted through
    --wrap), every injection gives its expected status and cause cycle by cycle, and nothing
    is rejected or latched without an injection."""
    for p in ("non-finite outputs", "heap calls after init", "injection outcomes",
              "rejections / faults without", "latched fault sticky", "every injection type"):
        r = _check(soak, p)
        assert r["ok"], r
    s = soak["summary"]
    n = sum(v["count"] for v in s["injections"].values())
    proof.record(f"{n} injections of {len(s['injections'])} types, "
                 f"{sum(s['faults_by_cause'].values())} faults latched and recovered; "
                 f"heap calls init {s['allocs_init']}, loop {s['allocs_loop']}")


def test_detection_latency(soak, proof):
    """Invalid values, stale/reordered samples, dt errors and device errors are detected in
    the cycle they arrive (0 cycles) and latch after exactly max_*_cycles + 1 samples."""
    inj = soak["summary"]["injections"]
    zero = [k for k, v in inj.items() if k not in ("encoder_frozen", "payload_step")]
    for k in zero:
        assert inj[k]["detect_cycles"] == [0, 0], (k, inj[k])
    expect_latch = {"q_nonfinite_persistent": 2, "q_range_persistent": 2,
                    "qd_nonfinite_persistent": 2, "qd_range_persistent": 2,
                    "ref_nonfinite_persistent": 2, "ref_range_persistent": 2,
                    "encoder_jump_persistent": 2, "dt_persistent": 4, "device_error": 1,
                    "state_corruption": 1}
    for k, n in expect_latch.items():
        assert inj[k]["latch_index"] == [n, n], (k, inj[k])
        assert inj[k]["latched"] == inj[k]["count"], (k, inj[k])
    proof.record("detection 0 cycles for " + ", ".join(zero) + "; latch index: " +
                 ", ".join(f"{k} {v}" for k, v in expect_latch.items()))
    fr = inj["encoder_frozen"]
    proof.record(f"frozen encoder: detected after {fr['detect_cycles']} cycles, outcomes "
                 f"{fr['outcomes']}")


def test_fault_records_complete(soak, proof):
    """Row 22: every latched fault's record equals the last min(50, cycles since reset)
    cycles logged by the soak, ends with the faulting cycle and its first cause, and is
    unchanged until the operator's reset; none dropped."""
    r = _check(soak, "fault records complete")
    assert r["ok"], r
    proof.record(f"records checked / mismatched / changed / dropped: {r['measured']}")


def test_replay_bit_identical(soak, proof):
    """Two runs with the same seed give the same FNV-1a hash of every ph15_output (and of
    the plant state); another seed gives another hash."""
    rep = soak["replay"]
    assert rep["identical"] and rep["other_seed_differs"], rep
    proof.record(f"hash {rep['hash_a']} twice; seed {SEED + 1}: {rep['hash_other_seed']}")


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind not installed")
def test_instructions_per_step_within_budget(soak, proof):
    """Callgrind on a 3000-cycle normal-path slice: instructions per ph15_step <= 10 x the
    trig floor (sin + cos of q1..q3) measured in the same binary."""
    cg = soak["callgrind"]
    assert cg["ph15_step"] <= cg["budget"], cg
    proof.record(f"{cg['ph15_step']:.1f} instructions per step, trig floor "
                 f"{cg['soak_trig_floor']:.1f} ({cg['ratio']:.2f} x; budget "
                 f"{run_soak.STEP_BUDGET_X_TRIG:g} x)")


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind not installed")
def test_memcheck_flat(soak, proof):
    """Valgrind memcheck of 2000- and 10000-cycle soaks with injections: no error, no leak,
    and the same number of heap allocations (libc's included) whatever the length."""
    mc = soak["memcheck"]
    assert mc["errors"] == 0 and mc["flat"], mc
    proof.record("allocations by length: " +
                 ", ".join(f"{r['steps']}: {r['allocs']}" for r in mc["runs"]))


def test_alloc_counter_sees_a_loop_allocation(proof):
    """The heap counter is live inside the loop: --alloc-canary's single malloc is counted."""
    s = run_soak.run(2000, SEED, RATE, extra=("--alloc-canary",))
    assert s["allocs_loop"] == 1 and s["frees_loop"] == 1, s
    proof.record(f"canary: loop allocations {s['allocs_loop']}, frees {s['frees_loop']}")


def test_plant_transcription_matches_params_file(soak, proof):
    """The device data and the MAHI CAD parameter vector compiled into soak.c equal the
    params file's (derive.params through sim.engine)."""
    pl = soak["summary"]["plant"]
    dev = engine.robot().device
    p = engine.parameter_vector("mahi_cad", None, False)
    assert pl["p"][5] == 0.0  # the payload entry; soak.c sets payload0 on the plant itself
    assert pl["p"] == list(p)  # %.17g round-trips every double exactly
    assert pl["joint_lower"] == list(dev.joint_lower)
    assert pl["joint_upper"] == list(dev.joint_upper)
    assert pl["coupling"] == [dev.coupling_lower, dev.coupling_upper]
    assert pl["stop_k"] == dev.hard_stop_stiffness and pl["stop_d"] == dev.hard_stop_damping
    assert pl["friction_viscous"] == list(dev.friction_viscous)
    assert pl["friction_coulomb"] == list(dev.friction_coulomb)
    assert pl["friction_tanh_gain"] == dev.friction_smoothing
    for a, b in zip(pl["resolution"], dev.joint_resolution, strict=True):
        assert math.isclose(a, b, rel_tol=1e-12), (a, b)
    proof.record("joint/coupling limits, stops, friction, encoder resolution and the 49 "
                 "MAHI CAD parameters equal the params file")


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc not installed")
def test_sanitized_soak_clean_and_identical(soak, proof):
    """The same 10^5-cycle soak built with ASan + UBSan (float-divide-by-zero and
    float-cast-overflow named, no recovery) and LSan runs without a report, and its output
    hash equals the -O2 build's (bit-identical across optimisation and instrumentation)."""
    san = run_soak.sanitized(STEPS, SEED, RATE)
    assert san["ok"], san
    assert san["hash"] == soak["summary"]["hash"], (san["hash"], soak["summary"]["hash"])
    proof.record(f"sanitized soak rc {san['returncode']}, hash {san['hash']} (= -O2 build)")


def test_param_writer_concurrent_update(soak, proof):
    """Row 21: with a non-RT writer thread publishing configurations (gains, blend time,
    fault reaction; every 50th attempt invalid) as fast as it can through a ph15_update
    mailbox and the RT loop applying at every cycle boundary, every soak check holds, every
    taken set is bit-identical to the published one, versions strictly increase (newest
    taken, older ones skipped), the invalid configs are refused, and the acknowledged
    version is the last one taken."""
    for p in ("param writer: published", "param writer: every soak check"):
        r = _check(soak, p)
        assert r["ok"], r
    u = soak["param_update"]["writer_summary"]
    # the newest-wins path ran (how many sets the loop takes depends on how the OS schedules
    # the two threads, e.g. 62 when they shared one core, ~10^5 on two: not asserted)
    assert u["max_version_gap"] > 1, u
    proof.record(f"{u['published']} sets published, {u['applied']} applied "
                 f"({u['applied_in_fault']} while a fault was latched), {u['refused']} refused, "
                 f"max version gap {u['max_version_gap']}, torn {u['torn']}, version "
                 f"regressions {u['version_regressions']}")


def test_param_writer_run_replays_bit_identical(soak, proof):
    """Row 21 + replay: the writer run's output hash is reproduced bit for bit by a
    single-threaded run that publishes and applies the logged versions at the logged cycles
    (the asynchronous writer changes the run only through its apply schedule; the plain
    same-seed replay without the writer is test_replay_bit_identical)."""
    r = _check(soak, "param writer: threaded run = single-threaded replay")
    assert r["ok"], r
    proof.record(f"writer run hash {r['measured'][0]} = replay {r['measured'][1]} "
                 f"({r['measured'][2]} applies replayed)")


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc not installed")
def test_param_writer_thread_sanitizer(proof):
    """Row 21 "TSan clean during the soak": the writer run built with gcc -fsanitize=thread
    (every object instrumented, the runtime included) gives no ThreadSanitizer report, and
    its schedule replayed by the -O2 build gives the same output hash."""
    ts = run_soak.tsan_param_update(TSAN_STEPS, SEED, RATE)
    if not ts["ok_run"] and "FATAL: ThreadSanitizer" in ts["report"]:
        pytest.skip("ThreadSanitizer cannot start here: " + ts["report"][-300:])
    assert ts["ok_run"], ts["report"]
    assert ts["identical"], ts
    u = ts["writer"]["param_update"]
    proof.record(f"TSan soak {TSAN_STEPS} cycles: no report; {u['published']} sets published, "
                 f"{u['applied']} applied; replay hash identical")
