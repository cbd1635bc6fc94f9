"""Connect these tests to the proof report of verify/conftest.py (the ``proof`` fixture).

verify/conftest.py is a conftest plugin, so pytest only applies it to tests below verify/:
its path-scoped hooks (``pytest_runtest_makereport``) and its fixture are invisible here,
and when this directory is run on its own the plugin is not loaded at all. So:

* whole suite (``pytest`` with both testpaths): the plugin module pytest loaded is looked up
  by its path and reused; only its makereport hook is re-exported for this directory;
* this directory alone: the module is imported and registered as an ordinary (global)
  plugin, so its collection, report and summary hooks run as for verify/.

Either way, one ``_ENTRIES`` table collects every test and one report is printed.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

VERIFY_CONFTEST = Path(__file__).resolve().parents[3] / "verify" / "conftest.py"
_state: dict[str, Any] = {"plugin": None, "registered_here": False}


def _load_plugin(config: pytest.Config) -> ModuleType:
    if _state["plugin"] is not None:
        return _state["plugin"]
    mod = config.pluginmanager.get_plugin(str(VERIFY_CONFTEST))
    if mod is None:  # this directory alone: load verify/conftest.py as a global plugin
        spec = importlib.util.spec_from_file_location("ph15_verify_proof_plugin",
                                                      VERIFY_CONFTEST)
        assert spec is not None and spec.loader is not None
        mod = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = mod  # dataclasses look their module up
        spec.loader.exec_module(mod)
        config.pluginmanager.register(mod, "ph15-verify-proof")
        _state["registered_here"] = True
    _state["plugin"] = mod
    return mod


def pytest_sessionstart(session: pytest.Session) -> None:
    _load_plugin(session.config)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo):  # type: ignore[no-untyped-def]
    outcome = yield
    plugin = _state["plugin"]
    if plugin is None or _state["registered_here"]:
        return  # a globally registered plugin records the outcome itself
    rep = outcome.get_result()
    entry = plugin._ENTRIES.get(item.nodeid)
    if entry is not None and (rep.when == "call" or (rep.when == "setup"
                                                     and rep.outcome != "passed")):
        entry.outcome = {"passed": "PASS", "failed": "FAIL", "skipped": "SKIP"}[rep.outcome]
        entry.seconds = rep.duration


@pytest.fixture
def proof(request: pytest.FixtureRequest) -> Any:
    """verify/conftest.py's Proof handle for this test (``proof.record(text)``)."""
    plugin = _load_plugin(request.config)
    node = request.node
    entry = plugin._ENTRIES.get(node.nodeid)
    if entry is None:  # plugin registered after collection (e.g. `pytest runtime`)
        entry = plugin._ENTRIES[node.nodeid] = plugin.Entry(node.nodeid, plugin._claim(node))
    return plugin.Proof(entry)


class PlantModel:
    """The generated double model (derive.cmodel) as the plant of closed-loop tests."""

    def __init__(self) -> None:
        from derive import cmodel, codegen

        self._cm = cmodel.load(codegen.DOUBLE)

    def lump(self, p: Any) -> Any:
        return self._cm.lump(p)[0]

    def plant(self, p: Any, q0: Any, substeps: int = 1) -> Any:
        from ph15rt import sim

        return sim.Plant(self._cm.functions["dynamics"].fn, self.lump(p), q0,
                         substeps=substeps)


@pytest.fixture(scope="session")
def plant_model() -> PlantModel:
    return PlantModel()
