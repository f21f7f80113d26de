"""Plastic correction stage: radial return to von Mises after the elastic update."""

from __future__ import annotations

from ..bodies import GridBody
from ..kernels.plastic import radial_return
from .base import Stage


class PlasticCorrection(Stage):
    stage = "plastic_correction"

    def __init__(self, target: str, body: GridBody):
        super().__init__(target)
        self.body = body
        self.mu = body.material.mu
        self.yield_stress = body.material.yield_stress
        self._q = body.flat
        self._eps_p = body.eps_p.reshape(-1)
        self._yielding = body.yielding.reshape(-1)
        self.work = {"plastic_work": 0.0}

    def apply(self, t: float, dt: float) -> None:
        self.work["plastic_work"] += radial_return(self._q, self.mu, self.yield_stress, self._eps_p,
                                                   self._yielding, self.body.cell_volume)
