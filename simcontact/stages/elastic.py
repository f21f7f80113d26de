"""Interior update of a body: the elastic Godunov sweeps, and the displacement integration."""

from __future__ import annotations

import numpy as np

from ..bodies import GridBody
from ..kernels.diagnostics import integrate_displacement
from ..kernels.godunov import sweep_x, sweep_y
from .base import Stage


class ElasticUpdate(Stage):
    """First-order Godunov update of one body (x sweep, then y sweep in 2D)."""

    stage = "elastic_update"
    phase = "sweep"

    def __init__(self, target: str, body: GridBody):
        super().__init__(target)
        self.body = body
        m = body.material
        self.rho, self.lam, self.mu = m.density, m.lam, m.mu
        self.axes = ("x",) if body.dimension == 1 else ("x", "y")
        self._face_prev = np.zeros((4, body.nx))
        self._face_next = np.zeros((4, body.nx))

    def sweep(self, axis: str, dt: float) -> None:
        b = self.body
        if axis == "x":
            left, right = b.sides["left"], b.sides["right"]
            sweep_x(b.q, self.rho, self.lam, self.mu, b.dx, dt,
                    left.velocity, left.traction, right.velocity, right.traction)
        else:
            bottom, top = b.sides["bottom"], b.sides["top"]
            sweep_y(b.q, self.rho, self.lam, self.mu, b.dy, dt, bottom.velocity, bottom.traction,
                    top.velocity, top.traction, self._face_prev, self._face_next)


class Displacement(Stage):
    """``u += dt v`` per cell: the deformed shape for output and for the contact geometry."""

    stage = "displacement"

    def __init__(self, target: str, body: GridBody):
        super().__init__(target)
        self.body = body
        self._q = body.flat
        self._u = body.u.reshape(2, -1)

    def apply(self, t: float, dt: float) -> None:
        integrate_displacement(self._q, self._u, dt)
