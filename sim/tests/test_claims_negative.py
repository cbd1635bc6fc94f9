"""Negative controls of the claim verdicts (an audit of sim.claims): a broken or detuned
controller must not read "reproduced". Each case runs one shipped scenario file with one
edit and checks the verdict of the claims that file feeds:

* condition 2b with an observer 10x slower than Table I (Y = 0.958e-3): the claims built on
  the scenario's own L said "reproduced"; now every claim on a run whose gains differ from
  Table I reads "not evaluated";
* the pHRI task switching ONLINE 2 s after the release: P.2's bound grew with the delay
  (12.2 mm of drift passed); now "not evaluated" (the paper switches at the release);
* the pHRI task with blend_time = 0: P.3 could not see the missing blend (a hand moved at the
  switch); now "not reproduced";
* Condition 1 with the NDOB switched off 1 ms into case 11: C1.3 said "partly"; a failed
  criterion now reads "not reproduced".
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sim.__main__ import main

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def _verdicts(tmp_path: Path, name: str, old: str, new: str) -> dict[str, dict]:
    text = (SCENARIOS / name).read_text()
    assert old in text, (name, old)
    cfg = tmp_path / name
    cfg.write_text(text.replace(old, new, 1))
    out = tmp_path / "out"
    assert main(["run", "--config", str(cfg), "--out", str(out), "--no-csv", "--no-figures",
                 "--no-progress"]) == 0
    return {c["id"]: c for c in json.loads((out / "claims.json").read_text())}


def test_slow_observer_is_not_evaluated_against_the_paper(tmp_path, proof) -> None:
    c = _verdicts(tmp_path, "condition2b_payload_step.toml",
                  "ndob_Y = [9.58e-3, 9.58e-3, 9.58e-3]", "ndob_Y = [0.958e-3, 0.958e-3, 0.958e-3]")
    for cid in ("C2.3", "C2.4"):
        assert c[cid]["verdict"] == "not evaluated", (cid, c[cid])
        assert "differ from Table I" in c[cid]["explanation"]
    proof.record(f"C2.3: {c['C2.3']['explanation'][:120]}")


def test_late_online_switch_is_not_evaluated(tmp_path, proof) -> None:
    c = _verdicts(tmp_path, "phri.toml", "{ t = 6.05, mode = \"online\" }",
                  "{ t = 8.0, mode = \"online\" }")
    assert c["P.2"]["verdict"] == "not evaluated", c["P.2"]
    assert "after the release" in c["P.2"]["explanation"]
    proof.record(f"P.2: {c['P.2']['explanation']}")


def test_missing_blend_is_not_reproduced(tmp_path, proof) -> None:
    c = _verdicts(tmp_path, "phri.toml", "blend_time = 0.05", "blend_time = 0.0")
    assert c["P.3"]["verdict"] == "not reproduced", c["P.3"]
    proof.record(f"P.3: {c['P.3']['measured']}")


def test_switched_off_observer_is_not_reproduced(tmp_path, proof) -> None:
    case11 = 'description = "Case-11: payload ON, NDOB ON"\n'
    c = _verdicts(tmp_path, "condition1.toml", case11,
                  case11 + 'modes = [{ t = 0.001, mode = "off" }]\n')  # NDOB off after 1 ms
    assert c["C1.3"]["verdict"] == "not reproduced", c["C1.3"]
    proof.record(f"C1.3: {c['C1.3']['measured']}")
