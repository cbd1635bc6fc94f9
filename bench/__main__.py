"""Command line: ``python -m bench [--quick] [--skip-verify] ...`` (``make bench``).

Runs the model benchmark (bench/model_bench.py, issue #2: build/bench/model.{json,md}) and
then the runtime benchmark (bench/runtime_bench.py, issue #3: build/bench/runtime.{json,md})
and the simulation throughput (bench/sim_bench.py, issue #4: build/bench/sim.{json,md});
``--skip-model`` / ``--skip-runtime`` / ``--skip-sim`` leave one out. ``--help`` lists every option.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from bench import model_bench, runtime_bench, sim_bench


def main(argv: Sequence[str] | None = None) -> int:
    ap = model_bench.build_parser()
    runtime_bench.add_arguments(ap)
    ap.add_argument("--skip-sim", action="store_true", help="skip the simulation throughput")
    a = ap.parse_args(argv)
    rc = 0
    if not a.skip_model:
        rc |= model_bench.run(model_bench.config_from_args(a))
    if not a.skip_runtime:
        rc |= runtime_bench.run(runtime_bench.config_from_args(a))
    if not a.skip_sim:
        rc |= sim_bench.run(Path("build/bench"), repeats=1 if a.quick else 3)
    return rc


if __name__ == "__main__":
    sys.exit(main())
