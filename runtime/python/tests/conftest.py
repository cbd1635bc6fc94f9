"""Fixtures of the runtime's Python tests (the proof report comes from the root conftest.py)."""

from __future__ import annotations

from typing import Any

import pytest


class PlantModel:
    """The generated double model (derive.cmodel) as the plant of closed-loop tests."""

    def __init__(self) -> None:
        from derive import cmodel, codegen

        self._cm = cmodel.load(codegen.DOUBLE)

    def lump(self, p: Any) -> Any:
        return self._cm.lump(p)[0]

    def missing_gravity(self, tool_kg: float, q: Any, set_name: str = "cavusoglu2002") -> Any:
        """g_model(q) - g_true(q): the gravity torque of a tip tool of tool_kg that the
        controller's model (the set without payload) does not know, from the generated model
        evaluated with and without the tool."""
        import numpy as np

        from verify import support

        z = np.zeros(3)
        g_true = self.plant(support.pvec(set_name, payload=tool_kg), q).terms(q, z)[5]
        g_model = self.plant(support.pvec(set_name), q).terms(q, z)[5]
        return g_model - g_true

    def plant(self, p: Any, q0: Any, substeps: int = 1) -> Any:
        import closed_loop as sim

        return sim.Plant(self._cm.functions["dynamics"].fn, self.lump(p), q0,
                         substeps=substeps)


@pytest.fixture(scope="session")
def plant_model() -> PlantModel:
    return PlantModel()
