"""Command line: ``python -m bench [--quick] [--skip-verify] ...`` (``make bench``)."""

from __future__ import annotations

import sys

from bench import model_bench

if __name__ == "__main__":
    sys.exit(model_bench.main())
