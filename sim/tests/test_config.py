"""Scenario files (sim/config.py, sim/scenarios/*.toml): what the shipped files hold and how
invalid files are rejected (file, dotted key, reason)."""

from __future__ import annotations

import math
import re
from dataclasses import fields
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim import config
from sim.scenario import ControllerSpec, Force, ForceKind, PlantSpec

REPO = Path(__file__).resolve().parents[2]
HEADER = REPO / "runtime" / "include" / "ph15" / "ph15.h"
PARAMS_H = REPO / "generated" / "ph15_gen_params.h"

# Table I, "Simulation" column (paper Sec. III-B) and "pHRI Application" column.
TABLE_I_K, TABLE_I_D = 7.5, 2.0 * math.sqrt(7.5)
TABLE_I_MHAT, TABLE_I_Y = 1.0e-3, 9.58e-3
PHRI_K, PHRI_D = 0.0, 7.5

MINIMAL = """
schema = "ph15-sim/1"
condition = "tiny"
duration = 1.0
[controller]
reference = "circle"
[cases.11]
payload = [{ t = 0.0, mass_kg = 0.022 }]
"""


@pytest.fixture(scope="module")
def files() -> dict[str, config.StudyFile]:
    return {f.condition: f for f in config.load_all()}


def _err(text: str, path: str = "bad.toml") -> config.ConfigError:
    with pytest.raises(config.ConfigError) as exc:
        config.loads(text, path)
    return exc.value


def test_shipped_files_hold_the_papers_runs(files, proof):
    """Every scenario file loads and holds the paper's cases (Case-XY) in the ideal and the
    experiment-like variant, and the pHRI file its three switching cases."""
    want = {
        "condition1": ["00", "01", "10", "11"],
        "condition2a": ["10", "11"],
        "condition2b": ["10", "11"],
        "condition3": ["10", "11"],
        "phri": ["explicit", "auto", "online"],
    }
    assert sorted(files) == sorted(want)
    n = 0
    for cond, cases in want.items():
        f = files[cond]
        assert list(f.cases) == cases
        assert f.variants == (config.BASE_VARIANT, "exp")
        ids = [r.run_id for r in f.runs]
        assert ids == cases + [f"{c}-exp" for c in cases]
        n += len(ids)
        for r in f.runs:
            assert r.scenario.name == f"{cond}/{r.run_id}"
    proof.record(f"{len(files)} files, {n} runs")


def test_table_i_gains_and_paper_settings(files, proof):
    """The runs carry Table I's gains (K = 7.5 I, D = 2 sqrt(7.5) I, Mhat = 1e-3 I,
    Y = 9.58e-3 I; pHRI: K = 0, D = 7.5 I) and the conditions' settings of Sec. III-IV."""
    for f in files.values():
        for r in f.runs:
            c = r.scenario.controller
            ov = dict(c.overrides)
            assert ov["ndob_Mhat"] == (TABLE_I_MHAT,) * 3
            assert ov["ndob_Y"] == (TABLE_I_Y,) * 3
            if f.condition == "phri":
                assert (c.K, c.D) == (PHRI_K, PHRI_D)
            else:
                assert c.K == TABLE_I_K and c.D == pytest.approx(TABLE_I_D, rel=1e-15)
    c1 = files["condition1"]
    for r in c1.runs:  # Sec. III-C: law V2, circle R = 0.02 m, t1 = 5 s, 22 g
        ov = dict(r.scenario.controller.overrides)
        assert r.scenario.controller.law == 2 and r.scenario.controller.reference == 1
        assert (ov["circle_radius"], ov["circle_period"]) == (0.02, 5.0)
        assert r.scenario.payload == (((0.0, 0.022),) if r.case[0] == "1" else ())
        assert r.scenario.controller.ndob_mode == (1 if r.case[1] == "1" else 0)
    f2a = files["condition2a"].run("11").scenario.force  # eq. 13 with Sec. III-D's values
    assert f2a.kind is ForceKind.SINUSOID
    assert f2a.amplitude == (0.01, 0.2, 0.01) and f2a.period == (2.0, 5.0, 2.0)
    assert files["condition2b"].run("10").scenario.payload == ((0.0, 0.022), (5.5, 0.045))
    s3 = files["condition3"].run("11").scenario  # Sec. III-E
    assert s3.controller.law == 3 and s3.controller.reference == 2
    assert s3.controller.setpoint == (0.01, 0.04, 0.0)
    assert s3.controller.setpoint_ramp_time == 2.0
    assert s3.payload == ((0.0, 0.022),)
    f3 = s3.force
    assert (f3.kind, f3.t_on, f3.t_off, f3.amplitude[1], f3.period[1]) == (
        ForceKind.HALF_SINE, 6.0, 7.0, 2.0, 2.0)
    ph = files["phri"]
    assert ph.run("explicit").scenario.modes == ((2.0, 2), (6.05, 1))
    assert ph.run("auto").scenario.controller.ndob_mode == 3  # PH15_NDOB_AUTO
    assert ph.run("online").scenario.modes == ()
    for r in (*c1.runs, *ph.runs):
        exp = r.variant == "exp"
        assert r.scenario.plant.parameter_set == "cavusoglu2002"
        assert r.scenario.controller.parameter_set == ("mahi_cad" if exp else "cavusoglu2002")
        assert r.scenario.plant.rotor_inertia == exp and r.scenario.plant.friction == exp
    proof.record("Table I gains, eq. 12/13 settings, Condition 2b/3 events checked in all runs")


def test_every_run_is_a_valid_runtime_config(files, proof):
    """Each run's ControllerSpec becomes a ph15_config that the runtime's own validation
    (ph15_config_validate) accepts."""
    from sim import engine

    n = 0
    for f in files.values():
        for r in f.runs:
            engine.controller_config(r.scenario.controller)
            n += 1
    proof.record(f"{n} configurations accepted by ph15_config_validate")


def _header_config_fields() -> dict[str, tuple[str, int]]:
    text = HEADER.read_text()
    body = re.search(r"typedef struct ph15_config \{(.*?)\} ph15_config;", text, re.S).group(1)
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.S)
    np_ = int(re.search(r"#define PH15_NP (\d+)", PARAMS_H.read_text()).group(1))
    out: dict[str, tuple[str, int]] = {}
    for m in re.finditer(r"(ph15_real|int32_t)\s+(\w+)(?:\[(\w+)\])?\s*;", body):
        kind = "real" if m.group(1) == "ph15_real" else "int"
        n = m.group(3)
        out[m.group(2)] = (kind, 0 if n is None else (np_ if n == "PH15_NP" else int(n)))
    return out


def test_config_field_table_matches_the_header(proof):
    """sim.config.CONFIG_FIELDS lists exactly the ph15_config members of ph15.h, in order,
    with their types and array lengths."""
    hdr = _header_config_fields()
    assert list(hdr.items()) == list(config.CONFIG_FIELDS.items())
    assert set(config.RESERVED_CONFIG_FIELDS) <= set(hdr)
    proof.record(f"{len(hdr)} fields agree with ph15.h")


def test_schema_covers_the_dataclasses(proof):
    """The [plant], [controller] and [force] tables accept exactly the fields of PlantSpec,
    ControllerSpec and Force (so no dataclass field is unreachable from a file)."""
    for cls, schema in ((PlantSpec, config._PLANT), (ControllerSpec, config._CONTROLLER),
                        (Force, config._FORCE)):
        names = {f.name for f in fields(cls)} - {"overrides"}
        assert set(schema) == names, cls.__name__
    proof.record("PlantSpec, ControllerSpec, Force fields = schema keys")


def test_layers_merge_base_variant_case():
    """A run is base <- variant <- case: tables merge key by key, arrays are replaced."""
    text = MINIMAL + """
[plant]
friction = true
noise_std = [1e-6, 1e-6, 1e-6]
[controller.overrides]
blend_time = 0.1
[variants.v]
plant = { noise_std = [0.0, 0.0, 0.0] }
controller = { overrides = { frozen_time = 0.2 } }
[cases.01]
controller = { overrides = { blend_time = 0.2 } }
"""
    f = config.loads(text)
    r = f.run("01-v")
    assert r.scenario.plant.friction is True  # from the base
    assert r.scenario.plant.noise_std == (0.0, 0.0, 0.0)  # variant replaced the array
    assert dict(r.scenario.controller.overrides) == {"blend_time": 0.2, "frozen_time": 0.2}
    assert f.run("11").scenario.payload == ((0.0, 0.022),)
    assert f.run("01").scenario.payload == ()


BAD_CASES = [
    # (edit of MINIMAL, key expected in the message, reason fragment)
    ("bogus = 1", "bogus", "unknown key"),
    ("[plant]\nfrictoin = true", "plant.frictoin", "did you mean 'friction'"),
    ("[plant]\nfriction = 1", "plant.friction", "expected true or false"),
    ("[plant]\nq0 = [0.0, 0.0]", "plant.q0", "expected 3 elements"),
    ("[plant]\nq0 = [0.0, 3.5, 0.0]", "plant.q0[1]", "outside the joint limits"),
    ("[plant]\nparameter_set = \"mahi\"", "plant.parameter_set", "unknown parameter set"),
    ("[plant]\nnoise_std = [nan, 0.0, 0.0]", "plant.noise_std[0]", "must be finite"),
    ("dt = 0.0", "dt", "must be >="),
    ("[controller.overrides]\nK = [7.5]", "controller.overrides.K", "controller.K"),
    ("[controller.overrides]\nblend_tim = 0.1", "controller.overrides.blend_tim",
     "not a ph15_config field"),
    ("[controller.overrides]\nv_max = [1.0, 2.0]", "controller.overrides.v_max",
     "expected 3 elements"),
    ("[controller.overrides]\nmax_dt_cycles = 2.5", "controller.overrides.max_dt_cycles",
     "expected an integer"),
    ("[metrics]\nsteady_window = [0.5, 2.0]", "metrics.steady_window", "ends after the run"),
    ("[metrics]\nsteady_window = [0.5, 0.2]", "metrics.steady_window", "after its start"),
    ("[force]\nkind = \"hand\"\nt_off = 1.0", "force.hand_k", "stiffness > 0"),
    ("[force]\nkind = \"half_sine\"", "force.t_off", "finite t_off"),
    ("[force]\nkind = \"pulse\"", "force.kind", "unknown value 'pulse'"),
    # a [force] table without kind once loaded as "no force", amplitude and all
    ("[force]\namplitude = [0.0, 2.0, 0.0]\nt_on = 1.0\nt_off = 2.0", "force.kind", "missing"),
    # a period the runtime rejects as a dt fault on every sample (default dt in [0.5, 1.5] ms)
    ("dt = 0.002", "dt", "outside the runtime's accepted sample interval"),
]


@pytest.mark.parametrize("edit,key,reason", BAD_CASES)
def test_invalid_files_are_rejected_with_file_key_and_reason(edit, key, reason, proof):
    """An invalid value is rejected with a message naming the file, the dotted key and why."""
    # base-layer edits go before [controller] (TOML: top-level keys first)
    text = MINIMAL.replace("[controller]\n", edit + "\n[controller]\n", 1) \
        if not edit.startswith("[") else MINIMAL + "\n" + edit + "\n"
    err = _err(text, "bad.toml")
    msg = str(err)
    assert msg.startswith("bad.toml: ")
    assert key in err.key, (err.key, key)
    assert reason in err.reason, (err.reason, reason)
    proof.record(msg)


def test_structural_errors(proof):
    """Missing or wrong top-level items, case-code mismatches, unsorted events and TOML
    syntax errors are named."""
    msgs = []
    for text, key, reason in [
        (MINIMAL.replace('schema = "ph15-sim/1"', 'schema = "ph15-sim/2"'), "schema",
         "unsupported schema"),
        (MINIMAL.replace("duration = 1.0\n", ""), "cases.11.duration", "missing"),
        (MINIMAL.replace("[cases.11]", "[cases.01]"), "cases.01", "says disturbance OFF"),
        (MINIMAL + "[cases.10]\npayload = [{ t = 0.0, mass_kg = 0.022 }]\n", "cases.10",
         "says NDOB OFF"),
        (MINIMAL.replace("mass_kg = 0.022 }]",
                         "mass_kg = 0.022 }, { t = -1.0, mass_kg = 0.0 }]"),
         "cases.11.payload[1]", "must be >= 0"),
        (MINIMAL.replace("mass_kg = 0.022 }]",
                         "mass_kg = 0.022 }, { t = 0.5, mass_kg = 0.0 }, { t = 0.2, "
                         "mass_kg = 0.1 }]"),
         "cases.11.payload[2].t", "time order"),
        (MINIMAL.replace("mass_kg = 0.022", "mass = 0.022"), "cases.11.payload[0]",
         "unknown key"),
        (MINIMAL + "[cases.bad-name]\n", "cases.bad-name", "letters, digits"),
        ("schema = ", "<toml>", "TOML syntax error"),
    ]:
        err = _err(text)
        assert key in err.key, (err.key, key)
        assert reason in err.reason, (err.reason, reason)
        msgs.append(str(err))
    proof.record(f"{len(msgs)} structural errors named, e.g. {msgs[2]!r}")


_KNOWN = set(config._LAYER_SCALARS) | set(config._LAYER_TABLES) | set(config._TOP_ONLY)


@settings(max_examples=30, deadline=None)
@given(st.from_regex(r"[a-z][a-z0-9_]{0,12}", fullmatch=True).filter(lambda k: k not in _KNOWN))
def test_any_unknown_key_is_rejected(key):
    """Any key outside the schema, at the top level or in a case, is rejected by name."""
    err = _err(MINIMAL.replace("[controller]\n", f"{key} = 1\n[controller]\n", 1))
    assert err.key == key and "unknown key" in err.reason
    err = _err(MINIMAL + f"{key} = 1\n")
    assert err.key == f"cases.11.{key}"


def test_selection_and_quick(files, proof):
    """The CLI selectors pick the right runs; quick() only shortens the duration."""
    all_files = list(files.values())
    assert {r.condition for r in config.select(all_files, condition="2")} == {
        "condition2a", "condition2b"}
    sel = config.select(all_files, condition="1", case="11")
    assert [r.run_id for r in sel] == ["11", "11-exp"]
    assert [r.run_id for r in config.select(all_files, condition="1", case="11-exp")] == [
        "11-exp"]
    assert [r.run_id for r in config.select(all_files, condition="phri",
                                            variant="ideal")] == ["explicit", "auto", "online"]
    with pytest.raises(KeyError):
        config.select(all_files, condition="4")
    r = files["condition3"].run("10")
    q = config.quick(r, 0.5)
    assert q.scenario.duration == 0.5 and q.scenario.force == r.scenario.force
    proof.record(f"{sum(len(f.runs) for f in all_files)} runs selectable")
