"""The README's simulation-study table against a full-length run of the whole study.

`make sim` writes claims.json (sim.claims: each paper claim, the measured figure, the
first-principles prediction and a verdict decided by a physics criterion) and metrics.json.
Here the same study runs at full length (C loop, every scenario file) and two things are
checked:

* every claim gets the verdict the README states for it. The verdicts come from
  sim.claims' criteria (measurement against an independent prediction or bound), so this is
  where the C1, C2, P and E criteria run on real, full-length runs (test_claims.py covers
  the verdict logic on synthetic metrics only);
* every figure the README's table (and the paragraph explaining C3 case 11) prints is the
  figure this run computes, at the README's rounding.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path

import pytest

from sim.__main__ import main

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text()

#: The verdict the README's table states for each claim of sim.claims. C1.1 is the README's
#: "reproduced, approximately" (the coincidence holds to the predicted 0.17 mm residual).
EXPECTED_VERDICTS = {
    "C1.1": "reproduced", "C1.2": "reproduced", "C1.3": "reproduced",
    "C2.1": "reproduced", "C2.2": "reproduced", "C2.3": "reproduced", "C2.4": "reproduced",
    "C3.1": "reproduced", "C3.2": "reproduced", "C3.3": "not reproduced",
    "C3.4": "reproduced",
    "P.1": "reproduced", "P.2": "reproduced", "P.3": "reproduced",
    "E1.1": "reproduced", "E1.2": "reproduced", "E2.1": "reproduced", "E3.1": "reproduced",
}


class Study:
    """claims.json and metrics.json of one full run."""

    def __init__(self, out: Path) -> None:
        self.claims = {c["id"]: c for c in json.loads((out / "claims.json").read_text())}
        self.metrics = json.loads((out / "metrics.json").read_text())

    def data(self, claim_id: str, key: str) -> float:
        return float(self.claims[claim_id]["data"][key])

    def phri_auto(self, key: str) -> float:
        return float(self.metrics["runs"]["phri"]["auto"]["hand"][key])

    def auto_offline_delay(self) -> float:
        """Seconds from the grasp to the detector's switch to OFFLINE (mode 2)."""
        auto = self.metrics["runs"]["phri"]["auto"]
        off = [s["t"] for s in auto["modes"]["switches"] if s["to"] == 2]
        return float(off[0] - auto["hand"]["t_on"])


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Study:
    out = tmp_path_factory.mktemp("study")
    assert main(["run", "--out", str(out), "--no-csv", "--no-figures", "--no-progress"]) == 0
    return Study(out)


def _row(first_cell: str) -> str:
    """The README table row whose first cell starts with first_cell."""
    rows = [ln for ln in README.splitlines() if ln.startswith(f"| {first_cell}")]
    assert len(rows) == 1, f"README: {len(rows)} rows start with {first_cell!r}"
    return rows[0]


def _paragraph(start: str) -> str:
    m = re.search(re.escape(start) + r".*?(?:\n\n|\Z)", README, re.S)
    assert m, f"README lacks the paragraph {start!r}"
    return m.group(0)


# (README text holding the figures, [(printed form, figure of this run)]): the printed form
# is a format string applied to the figure, e.g. "{:.3f} mm" of a value in mm.
Figure = tuple[str, Callable[[Study], float]]
TABLE: list[tuple[str, list[Figure]]] = [
    ("C1: cases 00 and 01 coincide", [
        ("differ by {:.3f} mm", lambda s: 1e3 * s.data("C1.1", "max_diff")),
        ("predicted {:.3f} mm", lambda s: 1e3 * s.data("C1.1", "predicted")),
    ]),
    ("C1: case 10 deviates largely", [
        ("{:.1f} mm sag", lambda s: 1e3 * s.data("C1.2", "rms")),
        ("case 11 max error {:.3f} mm", lambda s: 1e3 * s.data("C1.3", "max")),
        ("bound from L: {:.3f} mm", lambda s: 1e3 * s.data("C1.3", "bound")),
    ]),
    ("C2: the estimate follows", [
        ("lag {:.0f} ms", lambda s: 1e3 * s.data("C2.2", "lag_y")),
        ("gain {:.3f}", lambda s: s.data("C2.2", "ratio_y")),
        ("63 % after {:.0f} ms", lambda s: 1e3 * s.data("C2.3", "t63")),
        ("1/L = {:.0f} ms", lambda s: 1e3 * s.data("C2.3", "t63_pred")),
    ]),
    ("C3: case 10 constant error", [
        ("{:.2f} mm vs", lambda s: 1e3 * s.data("C3.1", "measured")),
        ("vs {:.2f} mm", lambda s: 1e3 * s.data("C3.1", "predicted")),
    ]),
    ("C3: case 10 deviates", [
        ("{:.1f} cm from the pre-disturbance", lambda s: 1e2 * s.data("C3.2", "dev_from_pre")),
    ]),
    ("C3: case 11", [
        ("**{:.2f} cm**", lambda s: 1e2 * s.data("C3.3", "dev_from_pre")),
    ]),
    ("pHRI: offline lets the hand", [
        ("{:.2f} N hand force", lambda s: s.data("P.1", "peak")),
        ("online throughout: {:.2f} N", lambda s: s.data("P.1", "peak_online")),
        ("{:.1f} mm drift", lambda s: 1e3 * s.data("P.2", "drift")),
        ("{:.2f} mN·m per tick", lambda s: 1e3 * s.data("P.3", "peak")),
    ]),
    ("pHRI with the automatic", [
        ("{:.2f} N peak hand force", lambda s: s.phri_auto("peak_hand_force_moving")),
        ("~{:.1f} s to see", lambda s: s.auto_offline_delay()),
        ("{:.1f} mm drift", lambda s: 1e3 * s.phri_auto("drift_after_release_max")),
    ]),
]

WHY_C3 = [
    ("predicts {:.2f} cm", lambda s: 1e2 * s.data("C3.3", "pred")),
    ("L ≥ {:.1f} s⁻¹", lambda s: s.data("C3.3", "L_needed")),
    ("Y = {:.4f} I", lambda s: 1e-3 * s.data("C3.3", "L_needed")),  # Y = L Mhat, Mhat = 1e-3
]


def test_every_claim_has_the_readme_verdict(study: Study, proof) -> None:
    """Each claim of the full-length study gets the verdict the README states: all
    reproduced except C3 case 11 ("less than 0.5 cm", not reproduced with Table I's L)."""
    assert set(study.claims) == set(EXPECTED_VERDICTS)
    got = {cid: c["verdict"] for cid, c in study.claims.items()}
    wrong = {cid: v for cid, v in got.items() if v != EXPECTED_VERDICTS[cid]}
    assert not wrong, f"verdicts differ from the README: {wrong}"
    proof.record(f"{len(got)} claims; " + ", ".join(f"{k} {v}" for k, v in sorted(got.items())))


@pytest.mark.parametrize("first_cell", [row for row, _ in TABLE])
def test_readme_table_figures_are_this_runs(study: Study, first_cell: str, proof) -> None:
    """Every figure the README's simulation table prints in this row is the full-length
    run's, at the README's rounding."""
    row = _row(first_cell)
    figures = dict(TABLE)[first_cell]
    for form, value in figures:
        printed = form.format(value(study))
        assert printed in row, f"README row {first_cell!r} lacks {printed!r}: {row}"
    proof.record("; ".join(form.format(value(study)) for form, value in figures))


def test_readme_c3_explanation_figures_are_this_runs(study: Study, proof) -> None:
    """The paragraph "Why C3 case 11 does not reproduce" prints the prediction and the
    observer bandwidth it would take, as this run's claim C3.3 computes them."""
    text = _paragraph("**Why C3 case 11 does not reproduce.**")
    for form, value in WHY_C3:
        printed = form.format(value(study))
        assert printed in text, f"README lacks {printed!r}"
    proof.record("; ".join(form.format(value(study)) for form, value in WHY_C3))
