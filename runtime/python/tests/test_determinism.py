"""Determinism of the step (design_notes.md §5): the same input sequence gives bit-identical
outputs and states across fresh controllers, whatever garbage their memory held before
ph15_init/ph15_reset, and across the pure step (ph15_step_pure with separate state objects,
and aliased in place) versus the stateful ph15_step."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

from ph15rt import binding

N_STEPS = 2000
PRECISIONS = ("double", "float")


def _sequence(lib: binding.Library, seed: int = 1234) -> list[tuple[str, object]]:
    """Events: ('step', Input) or ('mode', m) or ('reset', (q, id)). Mixed valid samples
    (host or filtered velocity, noisy q, random reference) and invalid ones (NaN q, stale,
    reordered, gaps, dt out of range, jumps), a device fault and a reset after it."""
    rng = np.random.default_rng(seed)
    q = np.array([0.1, 0.4, 0.6])
    sid = 0
    events: list[tuple[str, object]] = [("reset", (q.copy(), 0))]
    kinds = ["ok"] * 80 + ["nan", "stale", "reorder", "gap", "dt", "jump", "qd_nan"] * 2
    prev_bad = False
    for k in range(N_STEPS):
        if k in (500, 900, 1300):
            events.append(("mode", [binding.NdobMode.OFFLINE, binding.NdobMode.AUTO,
                                    binding.NdobMode.OFF][(500, 900, 1300).index(k)]))
        if k == 1700:
            sid += 1
            events.append(("step", lib.make_input(sample_id=sid, dt=1e-3, q=q, device_ok=0)))
            continue
        if k == 1800:
            sid += 1
            events.append(("reset", (q.copy(), sid)))
        kind = "ok" if prev_bad else str(rng.choice(kinds))
        prev_bad = kind != "ok"
        q = q + rng.normal(0.0, 3e-4, 3)
        dt = 1e-3 * (1.0 + rng.uniform(-0.2, 0.2))
        qd = rng.normal(0.0, 0.3, 3)
        fields = dict(sample_id=sid + 1, dt=dt, q=q, qd=qd, qd_valid=int(rng.integers(0, 2)),
                      x_d=rng.uniform(-0.05, 0.05, 3), xd_d=rng.uniform(-0.1, 0.1, 3),
                      xdd_d=rng.uniform(-1, 1, 3))
        if kind == "nan":
            fields["q"] = np.array([q[0], np.nan, q[2]])
        elif kind == "stale":
            fields["sample_id"] = sid
        elif kind == "reorder":
            fields["sample_id"] = sid - 3
        elif kind == "gap":
            fields["sample_id"] = sid + 3
        elif kind == "dt":
            fields["dt"] = 5e-3
        elif kind == "jump":
            fields["q"] = q + np.array([0.0, 0.05, 0.0])
        elif kind == "qd_nan":
            fields["qd"], fields["qd_valid"] = np.array([np.inf, 0.0, 0.0]), 1
        if kind in ("ok", "gap", "dt", "jump", "qd_nan", "nan"):
            sid = max(sid, int(fields["sample_id"]))
        events.append(("step", lib.make_input(**fields)))
    return events


def _garbage(obj: ctypes.Structure) -> None:
    ctypes.memset(ctypes.addressof(obj), 0xA5, ctypes.sizeof(obj))


def _run_stateful(lib, cfg, events, garbage: bool):
    c = binding.Controller(library=lib)
    if garbage:
        _garbage(c.raw)
    c.init(cfg)
    outs, statuses = [], []
    for kind, ev in events:
        if kind == "reset":
            if garbage:
                # everything ph15_reset must initialise is garbage; the motor thermal model
                # is what reset carries over on purpose (ph15.h: a recovery does not cool
                # the motors), so it is kept as it was
                st = c.raw.state
                kept = (st.thermal_magic, st.T_ambient_ref, st.T_w[:], st.T_h[:])
                _garbage(st)
                st.thermal_magic = kept[0]
                st.T_ambient_ref = kept[1]
                st.T_w[:] = kept[2]
                st.T_h[:] = kept[3]
            c.reset(*ev)
        elif kind == "mode":
            c.set_mode(ev)
        else:
            out = lib.types.Output()
            if garbage:
                _garbage(out)
            st, out = c.step_input(ev, out)
            statuses.append(int(st))
            outs.append(bytes(out))
    return outs, statuses, bytes(c.state)


def _run_pure(lib, cfg, events, aliased: bool):
    c = binding.Controller(cfg, library=lib)
    params = c.params
    states = [lib.types.State(), lib.types.State()]
    _garbage(states[1])
    cur = 0
    outs, statuses = [], []
    for kind, ev in events:
        if kind == "reset":
            q, sid = ev
            assert lib.reset_pure(params, q, sid, states[cur]) == binding.Status.OK
        elif kind == "mode":
            assert lib.set_mode_pure(params, states[cur], ev) == binding.Status.OK
        else:
            out = lib.types.Output()
            nxt = cur if aliased else 1 - cur
            st = lib.step_pure(params, states[cur], ev, states[nxt], out)
            cur = nxt
            statuses.append(int(st))
            outs.append(bytes(out))
    return outs, statuses, bytes(states[cur])


@pytest.mark.parametrize("precision", PRECISIONS)
def test_bit_identical_runs(precision, proof):
    """2000 steps of mixed valid/invalid samples (NaN, stale, reordered, gaps, bad dt,
    jumps, a device fault and a reset) give bit-identical ph15_output bytes, statuses and
    final state in: two fresh controllers (one with 0xA5 garbage in all its memory and in
    every output buffer, and again in its state before the reset except the motor thermal
    model, which reset carries over), the pure step with two alternating state objects, and
    the pure step aliased in place."""
    lib = binding.load(precision)
    cfg = lib.config_default()
    cfg.law = binding.Law.V1
    events = _sequence(lib)
    ref_outs, ref_st, ref_state = _run_stateful(lib, cfg, events, garbage=False)
    for name, run in (
        ("fresh controller, garbage memory", lambda: _run_stateful(lib, cfg, events, True)),
        ("pure, two states", lambda: _run_pure(lib, cfg, events, aliased=False)),
        ("pure, aliased", lambda: _run_pure(lib, cfg, events, aliased=True)),
    ):
        outs, st, state = run()
        assert st == ref_st, name
        diff = [i for i, (a, b) in enumerate(zip(outs, ref_outs, strict=True)) if a != b]
        assert not diff, f"{name}: first differing output at step {diff[:1]}"
        assert state == ref_state, name
    counts = {s.name: ref_st.count(int(s)) for s in binding.Status if ref_st.count(int(s))}
    proof.record(f"{precision}: {len(ref_outs)} steps bit-identical in 4 runs; statuses "
                 f"{counts}; {len(ref_state)}-byte final states identical")
