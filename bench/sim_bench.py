"""Simulation throughput (issue #4): simulated seconds per wall second of one 10 s closed-loop
run (Condition 1 case 11), through the Python loop and the C loop, RK4 at 10 kHz and DOPRI5.

Targets: >= 20x real time through Python, >= 1000x with the whole loop in C. Writes
build/bench/sim.json and sim.md. Measurements only: nothing here asserts.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

from sim import engine

log = logging.getLogger(__name__)

TARGETS = {"python": 20.0, "c": 1000.0}


def run(out_dir: Path, repeats: int = 3) -> int:
    rows = engine.throughput(repeats=repeats)
    lines = [
        "# Simulation throughput (10 s of Condition 1 case 11)",
        "",
        "| engine | integrator | x real time | wall [s] | derivative evals per tick | target |",
        "|---|---|---:|---:|---:|---|",
    ]
    for r in rows:
        target = TARGETS[r["engine"]]
        verdict = "met" if r["realtime"] >= target else "NOT MET"
        lines.append(
            f"| {r['engine']} | {r['integrator']} | {r['realtime']:.0f} | {r['wall_s']:.3f} | "
            f"{r['evals_per_tick']:.1f} | >= {target:.0f}x: {verdict} |"
        )
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "sim.json").write_text(json.dumps(rows, indent=2) + "\n")
    (out_dir / "sim.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0
