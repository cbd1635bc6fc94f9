"""Command line: ``python -m derive {generate,check}``.

``generate`` (``make derive``) rewrites generated/; ``check`` regenerates into a temporary
folder and exits 1 with a unified diff when generated/ is stale.
"""

from __future__ import annotations

import argparse
import difflib
import logging
import sys
import tempfile
import time
from pathlib import Path

from derive import codegen

GENERATED = codegen.REPO / "generated"


def stale_diff(reference: Path) -> str:
    """Unified diff between a fresh generation and ``reference`` ('' when identical)."""
    with tempfile.TemporaryDirectory(prefix="ph15-derive-") as tmp:
        fresh = Path(tmp) / "out"
        codegen.generate(fresh, Path(tmp) / "work")
        names = sorted(
            {p.name for p in fresh.iterdir()} | {p.name for p in reference.iterdir() if p.is_file()}
        )
        chunks: list[str] = []
        for name in names:
            new = (fresh / name).read_text().splitlines(True) if (fresh / name).exists() else []
            old = (
                (reference / name).read_text().splitlines(True)
                if (reference / name).exists()
                else []
            )
            if new != old:
                chunks.extend(
                    difflib.unified_diff(old, new, f"generated/{name}", f"fresh/{name}", n=2)
                )
        return "".join(chunks)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m derive", description=__doc__)
    parser.add_argument("-v", "--verbose", action="store_true")
    sub = parser.add_subparsers(dest="cmd", required=True)
    gen = sub.add_parser("generate", help="regenerate the C model into generated/")
    gen.add_argument("--out", type=Path, default=GENERATED)
    sub.add_parser("check", help="fail with a diff when generated/ is stale")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING)

    start = time.perf_counter()
    if args.cmd == "generate":
        with tempfile.TemporaryDirectory(prefix="ph15-derive-") as tmp:
            written = codegen.generate(args.out, Path(tmp))
        for path in written:
            shown = path.relative_to(codegen.REPO) if path.is_relative_to(codegen.REPO) else path
            print(f"wrote {shown}")
        print(f"derive: {len(written)} files in {time.perf_counter() - start:.1f} s")
        return 0
    diff = stale_diff(GENERATED)
    if diff:
        sys.stdout.write(diff)
        print("generated/ is stale: run `make derive` and commit the result.")
        return 1
    print(f"generated/ is fresh ({time.perf_counter() - start:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
