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

    def plant(self, p: Any, q0: Any, substeps: int = 1) -> Any:
        import closed_loop as sim

        return sim.Plant(self._cm.functions["dynamics"].fn, self.lump(p), q0,
                         substeps=substeps)


@pytest.fixture(scope="session")
def plant_model() -> PlantModel:
    return PlantModel()
