"""PH15_ABI_VERSION is bumped whenever the public layout changes (ph15.h: "Bumped whenever a
public struct's layout or an enum value changes"). The fingerprint below is the sha256 of
the layout-bearing text of ph15.h and of the generated sizes it uses: every typedef
struct/enum body and every
numeric #define except the version macros, with comments and whitespace removed (so editing a
comment changes nothing; adding, removing, reordering or retyping a field, or renumbering an
enum or a flag, does). A golden value by design, as a regeneration test's file is: when it
fails, bump PH15_ABI_VERSION (and the Python binding's ABI_VERSION) and record the new
fingerprint for the new version here. An audit found nothing tying the layout to the
number: the binding's mirrors and the header were checked against each other only."""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
HEADER = REPO / "runtime" / "include" / "ph15" / "ph15.h"
GEN_PARAMS = REPO / "generated" / "ph15_gen_params.h"

#: ABI version -> layout fingerprint. A new version gets a new line; old lines stay.
FINGERPRINTS = {
    7: "9b1a0c50f6c82efb4a8f28bd692777e906dd6dfba6feb778f5f84a47f8dca18d",
}


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def layout_text(header_text: str | None = None) -> str:
    header = _strip_comments(HEADER.read_text() if header_text is None else header_text)
    blocks = re.findall(r"typedef\s+(?:struct|enum)\b[^{;]*\{.*?\}\s*\w+\s*;", header, re.S)
    defines = [d for d in re.findall(r"#define\s+(PH15_\w+)\s+([^\s]+)", header)
               if not d[0].startswith(("PH15_VERSION_", "PH15_ABI_VERSION"))
               and re.fullmatch(r"[0-9xXa-fA-FuU.()+-]+", d[1])]
    gen = _strip_comments(GEN_PARAMS.read_text())
    gen_defines = re.findall(r"#define\s+(PH15_N\w*)\s+(\d+)", gen)
    parts = [" ".join(b.split()) for b in blocks]
    parts += [f"{k} {v}" for k, v in defines + gen_defines]
    return "\n".join(parts)


def fingerprint(header_text: str | None = None) -> str:
    return hashlib.sha256(layout_text(header_text).encode()).hexdigest()


def abi_version() -> int:
    return int(re.search(r"#define PH15_ABI_VERSION (\d+)u", HEADER.read_text()).group(1))


def test_layout_fingerprint_belongs_to_the_abi_version(proof) -> None:
    """The layout fingerprint of ph15.h is the one recorded for its PH15_ABI_VERSION (and
    the text it covers is not empty: structs, enums, flags and sizes are all in it)."""
    text = layout_text()
    for needle in ("ph15_state", "ph15_output", "PH15_FLAG_RAMP_FORCED", "PH15_RECORD_LEN",
                   "PH15_NP", "ph15_cause"):
        assert needle in text, needle
    v, fp = abi_version(), fingerprint()
    assert v in FINGERPRINTS, (
        f"PH15_ABI_VERSION {v} has no recorded fingerprint: add {v}: \"{fp}\" to FINGERPRINTS")
    assert FINGERPRINTS[v] == fp, (
        f"the public layout changed under PH15_ABI_VERSION {v}: bump it (ph15.h and "
        f"runtime/python/ph15rt/binding.py) and record {v + 1}: \"{fp}\" in FINGERPRINTS")
    proof.record(f"ABI {v}: layout fingerprint {fp[:16]}... over {len(text.splitlines())} "
                 "blocks and constants")


def test_a_field_change_changes_the_fingerprint(proof) -> None:
    """Non-vacuous: one more field in a struct, or one renumbered flag, changes it; an edited
    comment does not."""
    base = fingerprint()
    src = HEADER.read_text()
    variants = {
        "field": src.replace("int32_t ramp_forced;", "int32_t ramp_forced; int32_t extra;", 1),
        "flag": src.replace("#define PH15_FLAG_RAMP_FORCED 0x1000u",
                            "#define PH15_FLAG_RAMP_FORCED 0x2000u", 1),
        "comment": src.replace("/**< set by ph15_reset() */", "/**< set by the reset */", 1),
    }
    got = {}
    for name, text in variants.items():
        assert text != src, name
        got[name] = fingerprint(text)
    assert got["field"] != base and got["flag"] != base and got["comment"] == base
    proof.record("a field or a flag value changes the fingerprint; a comment does not")
