"""The ctypes binding (runtime/python/ph15rt/binding.py): ABI and size checks on load, the
struct and enum mirrors against ph15.h (parsed here, so the mirror cannot drift), and the
friendly Controller's basic contract."""

from __future__ import annotations

import ctypes
import os
import re
from pathlib import Path

import numpy as np
import pytest

from ph15rt import binding
from verify import support

REPO = Path(__file__).resolve().parents[3]
HEADER = REPO / "runtime" / "include" / "ph15" / "ph15.h"
GEN_PARAMS = REPO / "generated" / "ph15_gen_params.h"
PRECISIONS = ("double", "float")


# --------------------------------------------------------------------------------------
# A small parser for the subset of C that ph15.h uses in its public declarations
# --------------------------------------------------------------------------------------


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def header_structs() -> dict[str, list[tuple[str, str, str | None]]]:
    """typedef struct NAME { ... } NAME; -> [(field, C type, array length token)]."""
    text = _strip_comments(HEADER.read_text())
    out: dict[str, list[tuple[str, str, str | None]]] = {}
    for m in re.finditer(r"typedef\s+struct\s+(\w+)\s*\{(.*?)\}\s*(\w+)\s*;", text, re.S):
        assert m.group(1) == m.group(3), m.group(0)[:80]
        fields: list[tuple[str, str, str | None]] = []
        for decl in m.group(2).split(";"):
            decl = " ".join(decl.split())
            if not decl:
                continue
            dm = re.fullmatch(r"(const\s+char\s*\*|\w+)\s*(.+)", decl)
            assert dm, decl
            ctype = re.sub(r"\s+", " ", dm.group(1)).replace(" *", "*").strip()
            for d in dm.group(2).split(","):
                am = re.fullmatch(r"\s*(\w+)\s*(?:\[\s*(\w+)\s*\])?\s*", d)
                assert am, d
                fields.append((am.group(1), ctype, am.group(2)))
        out[m.group(1)] = fields
    return out


def header_enums() -> dict[str, dict[str, int]]:
    text = _strip_comments(HEADER.read_text())
    out: dict[str, dict[str, int]] = {}
    for m in re.finditer(r"typedef\s+enum\s+(\w+)\s*\{(.*?)\}\s*(\w+)\s*;", text, re.S):
        assert m.group(1) == m.group(3)
        out[m.group(1)] = {
            k: int(v) for k, v in re.findall(r"(PH15_\w+)\s*=\s*(-?\d+)", m.group(2))
        }
    return out


def header_defines(path: Path) -> dict[str, str]:
    return dict(re.findall(r"^#define\s+(PH15_\w+)\s+(\S+)", path.read_text(), re.M))


# --------------------------------------------------------------------------------------
# The mirror agrees with the header
# --------------------------------------------------------------------------------------


def test_struct_mirrors_match_header(proof):
    """Every public struct of ph15.h is mirrored with the same fields, in the same order,
    with the same C types and array lengths (parsed from the header text)."""
    parsed = header_structs()
    assert set(parsed) == set(binding.STRUCT_SPECS), set(parsed) ^ set(binding.STRUCT_SPECS)
    n_fields = 0
    for name, fields in parsed.items():
        assert fields == list(binding.STRUCT_SPECS[name]), name
        n_fields += len(fields)
    proof.record(f"{len(parsed)} structs, {n_fields} fields identical to ph15.h")


def test_constants_match_headers(proof):
    """ABI version, record length, PH15_NP and PH15_NPI of the binding equal the headers'
    (and PH15_NP equals derive.layout.NP)."""
    from derive import layout

    d = header_defines(HEADER) | header_defines(GEN_PARAMS)
    assert int(d["PH15_ABI_VERSION"].rstrip("u")) == binding.ABI_VERSION
    assert int(d["PH15_RECORD_LEN"]) == binding.RECORD_LEN
    assert int(d["PH15_NP"]) == binding.NP == layout.NP
    assert int(d["PH15_NPI"]) == binding.NPI
    proof.record(f"ABI {binding.ABI_VERSION}, RECORD_LEN {binding.RECORD_LEN}, "
                 f"NP {binding.NP}, NPI {binding.NPI}")


def test_enum_mirrors_match_header(proof):
    """Each Python IntEnum/IntFlag has exactly the members and values of its C enum or
    PH15_FLAG_* define; the library's cause and status names agree with the members."""
    enums = header_enums()
    assert set(enums) == set(binding.C_ENUMS)
    count = 0
    for cname, (py, prefix) in binding.C_ENUMS.items():
        c_members = {k: v for k, v in enums[cname].items() if k != "PH15_CAUSE_COUNT"}
        py_members = {prefix + m.name: int(m.value) for m in py}
        assert py_members == c_members, cname
        count += len(py_members)
    assert enums["ph15_cause"]["PH15_CAUSE_COUNT"] == binding.CAUSE_COUNT == len(binding.Cause)
    flags = {k: int(v.rstrip("u"), 16) for k, v in header_defines(HEADER).items()
             if k.startswith("PH15_FLAG_")}
    assert flags == {"PH15_FLAG_" + f.name: int(f.value) for f in binding.Flag}
    for prec in PRECISIONS:
        lib = binding.load(prec)
        for c in binding.Cause:
            assert lib.cause_name(c) == c.name.lower()
        for s in binding.Status:
            assert lib.status_name(s) == "PH15_" + s.name
        assert lib.cause_name(binding.CAUSE_COUNT) == "unknown"
    proof.record(f"{count} enum values and {len(flags)} flags identical to ph15.h")


@pytest.mark.parametrize("precision", PRECISIONS)
def test_library_loads_and_sizes_agree(precision, proof):
    """The library of each precision loads through the checks, and every ph15_sizeof_*
    equals ctypes.sizeof of its mirror."""
    lib = binding.load(precision)
    sizes = []
    for cname, (attr, fn) in binding.STRUCT_ATTRS.items():
        if fn is None:
            continue
        n = int(getattr(lib.cdll, fn)())
        assert n == ctypes.sizeof(getattr(lib.types, attr)), cname
        sizes.append(f"{cname.removeprefix('ph15_')} {n}")
    assert lib.cdll.ph15_sizeof_real() == ctypes.sizeof(lib.real)
    proof.record(f"{lib.version}: sizeof " + ", ".join(sizes) + " bytes")


# --------------------------------------------------------------------------------------
# The loader refuses a mismatch
# --------------------------------------------------------------------------------------


def test_loader_refuses_wrong_abi_version(monkeypatch, proof):
    """A binding written for another ABI version refuses to load the library."""
    monkeypatch.setattr(binding, "ABI_VERSION", binding.ABI_VERSION + 1)
    with pytest.raises(binding.AbiMismatchError, match="ph15_abi_version") as exc:
        binding.open_library("double")
    proof.record(f"refused: {exc.value}")


def test_loader_refuses_wrong_real_type(proof):
    """The float library opened through the double mirrors (and the reverse) is refused,
    naming ph15_real."""
    for lib_prec, mirror_prec in (("float", "double"), ("double", "float")):
        path = binding.library_path(lib_prec)
        with pytest.raises(binding.AbiMismatchError, match=r"sizeof\(ph15_real\)") as exc:
            binding.open_library(mirror_prec, path)
        proof.record(f"{path.name} as {mirror_prec}: {str(exc.value).split(': ', 1)[1]}")


@pytest.mark.parametrize("cname", [c for c, (_, fn) in binding.STRUCT_ATTRS.items() if fn])
def test_loader_refuses_wrong_struct_size(cname, monkeypatch, proof):
    """A mirror with one field too many is detected by ph15_sizeof_* and the loader's error
    names that struct."""
    t = binding.DOUBLE_TYPES
    attr = binding.STRUCT_ATTRS[cname][0]
    good = getattr(t, attr)
    bad = type(f"{attr}_bad", (ctypes.Structure,),
               {"_fields_": [*good._fields_, ("extra", ctypes.c_double)]})
    monkeypatch.setattr(t, attr, bad)
    with pytest.raises(binding.AbiMismatchError, match=rf"sizeof\({cname}\)") as exc:
        binding.open_library("double")
    proof.record(str(exc.value).split(": ", 1)[1].split(" mirror")[0] + " mirror")


def test_loader_reports_missing_or_stale_library(monkeypatch, tmp_path, proof):
    """A missing library, or one older than its sources, raises an error telling the user
    to run `make build`."""
    monkeypatch.setenv("PH15RT_LIB_DIR", str(tmp_path))
    with pytest.raises(binding.LibraryNotFoundError, match="make build") as exc:
        binding.library_path("double")
    proof.record(f"missing: {str(exc.value)[:60]}...")
    monkeypatch.delenv("PH15RT_LIB_DIR")
    newer = tmp_path / "newer.c"
    newer.write_text("")
    lib = binding.library_path("double")
    os.utime(newer, (lib.stat().st_mtime + 10, lib.stat().st_mtime + 10))
    monkeypatch.setattr(binding, "_sources", lambda: [newer])
    monkeypatch.setattr(binding, "REPO", tmp_path)
    with pytest.raises(binding.LibraryNotFoundError, match=r"older than newer\.c"):
        binding.library_path("double")
    proof.record("stale: refused a library older than a source")


# --------------------------------------------------------------------------------------
# Controller basics
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("precision", PRECISIONS)
def test_default_config_is_table1_and_cavusoglu(precision, proof):
    """ph15_config_default gives p_model = cavusoglu2002 (support.pvec, to the real type's
    rounding), law V2, NDOB ONLINE, K = 7.5 I, D = 2 sqrt(7.5) I, Mhat = 1e-3 I, Y = 9.58e-3 I
    (Table I simulation column)."""
    cfg = binding.Controller.config_default(precision)
    dtype = binding.load(precision).dtype
    p = np.ctypeslib.as_array(cfg.p_model)
    np.testing.assert_array_equal(p, support.pvec("cavusoglu2002").astype(dtype))
    assert cfg.law == binding.Law.V2 and cfg.ndob_mode == binding.NdobMode.ONLINE
    eye = np.eye(3).ravel()
    np.testing.assert_array_equal(binding.to_array(cfg.K), (7.5 * eye).astype(dtype))
    np.testing.assert_allclose(binding.to_array(cfg.D), 2 * np.sqrt(7.5) * eye, rtol=1e-7)
    np.testing.assert_array_equal(binding.to_array(cfg.ndob_Mhat), np.full(3, 1e-3, dtype))
    np.testing.assert_array_equal(binding.to_array(cfg.ndob_Y), np.full(3, 9.58e-3, dtype))
    proof.record(f"{precision}: {binding.NP} p_model entries equal cavusoglu2002")


def test_config_error_names_field(proof):
    """init() raises ConfigError(field, reason) with the field the C validator names, and
    the controller cannot be stepped afterwards."""
    c = binding.Controller()
    seen = []
    for mutate, field in (
        (lambda cfg: setattr(cfg, "law", 7), "law"),
        (lambda cfg: cfg.tau_max.__setitem__(1, -1.0), "tau_max"),
        (lambda cfg: cfg.K.__setitem__(1, 1.0), "K"),
        (lambda cfg: setattr(cfg, "dt_min", float("nan")), "dt_min"),
        (lambda cfg: setattr(cfg, "handson_off_N", 1.0), "handson_on_N"),
    ):
        cfg = binding.Controller.config_default()
        mutate(cfg)
        with pytest.raises(binding.ConfigError) as exc:
            c.init(cfg)
        assert exc.value.field == field, (exc.value.field, field)
        seen.append(f"{exc.value.field}: {exc.value.reason}")
        with pytest.raises(binding.Ph15Error):
            c.reset(np.zeros(3))
    proof.record("; ".join(seen))


def test_step_contract(proof):
    """step() before reset raises; after reset it returns (Status, output copy), auto-
    increments the sample id, and a repeated sample id is REJECTED as stale."""
    c = binding.Controller(binding.Controller.config_default())
    with pytest.raises(binding.Ph15Error):
        c.step(np.zeros(3), 1e-3)
    c.reset(np.zeros(3), sample_id=10)
    st, out = c.step(np.zeros(3), 1e-3, qd=np.zeros(3))
    assert st == binding.Status.OK and c.last_sample_id == 11
    out.tau[0] = 99.0  # a copy: the next step does not see it
    st2, out2 = c.step(np.zeros(3), 1e-3, sample_id=11, qd=np.zeros(3))
    assert st2 == binding.Status.REJECTED and out2.reject_cause == binding.Cause.STALE
    assert out2.tau[0] != 99.0
    rec = c.record()
    assert len(rec) == 2 and rec["sample_id"].tolist() == [11, 11]
    assert rec["status"].tolist() == [binding.Status.OK, binding.Status.REJECTED]
    st3, _ = c.step(np.full(3, np.nan), 1e-3)
    assert st3 == binding.Status.REJECTED
    proof.record(f"statuses {st.name}, {st2.name} ({binding.Cause(out2.reject_cause).name}), "
                 f"{st3.name}; record of {len(c.record())} entries")


def test_set_mode_and_state_access(proof):
    """set_mode() accepts the four modes and refuses others (Ph15Error ERR_ARG); the live
    state reflects the request."""
    c = binding.Controller(binding.Controller.config_default())
    c.reset(np.zeros(3))
    for m in binding.NdobMode:
        c.set_mode(m)
        assert c.state.mode_request == m
    with pytest.raises(binding.Ph15Error) as exc:
        c.set_mode(9)
    assert exc.value.status == binding.Status.ERR_ARG
    assert c.params.magic != 0 and c.state.magic != 0
    proof.record(f"modes {[m.name for m in binding.NdobMode]} accepted; 9 -> {exc.value}")
