"""Connect sim/tests to the proof report of verify/conftest.py (the ``proof`` fixture).

verify/conftest.py is a conftest plugin: pytest applies its path-scoped hooks and its
fixture only below verify/, and ``from verify.conftest import proof`` would import a second
copy of the module whose entry table the report never sees. So, as runtime/python/tests
does: the module pytest loaded is looked up by its path and reused (whole suite), or, when
verify/ is not collected, loaded once and registered as a global plugin under that path
(so every other directory doing the same finds the one instance). One ``_ENTRIES`` table
collects every test; one report is printed.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

VERIFY_CONFTEST = Path(__file__).resolve().parents[2] / "verify" / "conftest.py"
_state: dict[str, Any] = {"plugin": None, "global": False}


def _plugin(config: pytest.Config) -> ModuleType:
    if _state["plugin"] is not None:
        return _state["plugin"]
    pm = config.pluginmanager
    mod = pm.get_plugin(str(VERIFY_CONFTEST)) or pm.get_plugin("ph15-verify-proof")
    if mod is None:
        spec = importlib.util.spec_from_file_location("ph15_verify_proof_plugin", VERIFY_CONFTEST)
        assert spec is not None and spec.loader is not None
        mod = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = mod  # dataclasses look their module up there
        spec.loader.exec_module(mod)
        pm.register(mod, str(VERIFY_CONFTEST))
    # a global plugin records outcomes itself (its makereport hook is not path-scoped)
    _state["global"] = mod not in getattr(pm, "_conftest_plugins", set())
    _state["plugin"] = mod
    return mod


def pytest_sessionstart(session: pytest.Session) -> None:
    _plugin(session.config)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo):  # type: ignore[no-untyped-def]
    outcome = yield
    plugin = _state["plugin"]
    if plugin is None or _state["global"]:
        return
    rep = outcome.get_result()
    entry = plugin._ENTRIES.get(item.nodeid)
    if entry is not None and (rep.when == "call" or (rep.when == "setup"
                                                     and rep.outcome != "passed")):
        entry.outcome = {"passed": "PASS", "failed": "FAIL", "skipped": "SKIP"}[rep.outcome]
        entry.seconds = rep.duration


@pytest.fixture
def proof(request: pytest.FixtureRequest) -> Any:
    """verify/conftest.py's Proof handle for this test (``proof.record(text)``)."""
    plugin = _plugin(request.config)
    node = request.node
    entry = plugin._ENTRIES.get(node.nodeid)
    if entry is None:
        entry = plugin._ENTRIES[node.nodeid] = plugin.Entry(node.nodeid, plugin._claim(node))
    return plugin.Proof(entry)
