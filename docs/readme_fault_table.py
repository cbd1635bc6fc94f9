"""The README's copy of the fault table: rows, tests and latencies of docs/fault_table.md.

docs/fault_table.md is the full table (injection, implemented behaviour, tests, measured
detection latency). The README carries the columns issue #5 asks for (row, injection, the
tests, the latency) between ``<!-- fault-table -->`` markers; ``verify/test_readme.py``
checks that they equal this projection of the full table.

    python docs/readme_fault_table.py          rewrite the README block from the full table
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
START, END = "<!-- fault-table -->", "<!-- /fault-table -->"
_CELL = re.compile(r"(?<!\\)\|")


def _cells(line: str) -> list[str]:
    """Cells of one Markdown table row (escaped pipes ``\\|`` stay inside their cell)."""
    return [c.strip() for c in _CELL.split(line.strip())[1:-1]]


def full_rows(table_md: str) -> list[list[str]]:
    """The numbered rows of docs/fault_table.md: [#, injection, behaviour, tests, latency]."""
    rows = [_cells(ln) for ln in table_md.splitlines() if re.match(r"\|\s*\d+\s*\|", ln)]
    if [int(r[0]) for r in rows] != list(range(1, 26)) or any(len(r) != 5 for r in rows):
        raise ValueError("docs/fault_table.md must hold rows 1..25 with 5 columns each")
    return rows


def readme_block(table_md: str) -> str:
    """The README's table: row, injection, tests, measured detection latency."""
    lines = [
        "| # | Injection | Tests | Measured detection latency |",
        "| --- | --- | --- | --- |",
    ]
    lines += [f"| {r[0]} | {r[1]} | {r[3]} | {r[4]} |" for r in full_rows(table_md)]
    return "\n".join(lines) + "\n"


def main() -> int:
    readme = REPO / "README.md"
    text = readme.read_text()
    block = readme_block((REPO / "docs" / "fault_table.md").read_text())
    pattern = re.compile(re.escape(START) + r"\n.*?" + re.escape(END), re.S)
    if not pattern.search(text):
        raise SystemExit(f"README.md lacks the {START} ... {END} markers")
    readme.write_text(pattern.sub(lambda _: f"{START}\n{block}{END}", text, count=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
