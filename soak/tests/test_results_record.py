"""soak/RESULTS.md and the README quote the recorded 10^7-cycle soak: soak/summary_1e7.json,
the summary `make soak` wrote for that run (its replay hash is reproducible: `make soak`
prints the same hash for the same sources). These tests check that every figure the two
pages print from it is the record's, at the pages' rounding, so the pages cannot drift from
the run they cite (an audit found the README quoting an older run). They do not re-run the
soak: that takes minutes (`make soak`)."""

from __future__ import annotations

import json
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
RECORD = json.loads((REPO / "soak" / "summary_1e7.json").read_text())
RESULTS = (REPO / "soak" / "RESULTS.md").read_text()
README = (REPO / "README.md").read_text()
FAULTS = (REPO / "docs" / "fault_table.md").read_text()


def _n(x: int) -> str:
    return f"{x:,}".replace(",", " ")


def test_the_record_is_a_passing_10e7_run(proof) -> None:
    """The recorded run is the documented command's (10^7 steps, seed 1, rate 1e-3) and
    passed every check, with its replay reproduced and the parameter writer's replay
    identical."""
    s = RECORD["summary"]
    assert (s["steps"], s["seed"], s["rate"]) == (10_000_000, 1, 0.001)
    assert RECORD["ok"] is True
    assert RECORD["replay"]["identical"] and RECORD["replay"]["other_seed_differs"]
    assert RECORD["param_update"]["identical"]
    proof.record(f"hash {s['hash']}, {s['recoveries']} recoveries, all checks ok")


def test_results_page_quotes_the_record(proof) -> None:
    """soak/RESULTS.md's figures table: statuses, recoveries, records, hashes, thermal
    foldback, parameter writer, instructions per step."""
    s, d = RECORD["summary"], RECORD
    st, fl = s["status"], s["flags_ok_cycles"]
    w = d["param_update"]["writer_summary"]
    want = [
        f"OK {_n(st['ok'])}, REJECTED {_n(st['rejected'])}, FAULTED {_n(st['faulted'])}",
        f"{_n(s['recoveries'])} recoveries (RAMP {_n(s['ramp_recoveries'])}, HOLD "
        f"{_n(s['hold_recoveries'])};",
        f"{_n(s['records']['checked'])} checked at the latch: 0 mismatched",
        f"`{d['replay']['hash_a']}` twice for seed 1; seed 2 `{d['replay']['hash_other_seed']}`",
        f"hottest modelled winding {s['max_T_winding']:.2f} °C",
        f"foldback (THERMAL) in {_n(fl['thermal'])} of {_n(st['ok'])} OK cycles",
        f"{_n(w['published'])} sets published, {_n(w['applied'])} applied",
        f"{_n(w['refused'])} invalid ones refused",
        f"{d['callgrind']['ph15_step']:,.1f}".replace(",", " ") + "; trig floor "
        f"{d['callgrind']['soak_trig_floor']:.1f}",
        f"(hash `{d['sanitized']['hash']}`)",
    ]
    missing = [x for x in want if x not in RESULTS]
    assert not missing, missing
    proof.record(f"{len(want)} figures of soak/RESULTS.md are the record's")


def test_readme_and_fault_table_quote_the_record(proof) -> None:
    """The README's soak row and the fault table's soak figures (rows 6 and 11)."""
    s, d = RECORD["summary"], RECORD
    w = d["param_update"]["writer_summary"]
    fl = s["flags_ok_cycles"]
    want_readme = [
        f"({_n(w['published'])} published, {_n(w['applied'])} applied, {_n(w['refused'])} "
        "invalid ones refused, 0 torn)",
        f"every fault record complete ({s['records']['checked']} checked)",
        f"(peak {s['max_T_winding']:.1f} °C; the thermal foldback acts in "
        f"{round(100 * fl['thermal'] / s['status']['ok'])} % of the OK cycles,",
        f"{_n(round(d['callgrind']['ph15_step']))} instructions per step",
    ]
    missing = [x for x in want_readme if x not in README]
    frozen = s["injections"]["encoder_frozen"]["max_abs_qd_true"]
    want_faults = [f"up to {frozen:.1f} rad/s in the soak",
                   f"{s['disturbances']['mode_switches']} switches in 10^7 cycles"]
    missing += [x for x in want_faults if x not in FAULTS]
    assert not missing, missing
    proof.record(f"{len(want_readme)} README and {len(want_faults)} fault-table figures")
