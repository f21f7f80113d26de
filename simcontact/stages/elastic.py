"""Interior update of a body: the elastic Godunov sweeps, and the displacement integration."""

from __future__ import annotations

import numpy as np

from ..bodies import GridBody
from ..kernels.diagnostics import integrate_displacement
from ..kernels.godunov import sweep_x, sweep_y
from ..kernels.godunov2 import sweep_x2, sweep_y2
from ..kernels.limiters import LIMITER_CODES
from .base import Stage


class ElasticUpdate(Stage):
    """Godunov update of one body: first order, or second order with a named limiter."""

    stage = "elastic_update"
    phase = "sweep"

    def __init__(self, target: str, body: GridBody, order: int = 1, limiter: str = "mc"):
        super().__init__(target)
        self.body = body
        self.order = order
        m = body.material
        self.rho, self.lam, self.mu = m.density, m.lam, m.mu
        self.axes = ("x",) if body.dimension == 1 else ("x", "y")
        if order == 1:
            self._face_prev = np.zeros((4, body.nx))
            self._face_next = np.zeros((4, body.nx))
        else:
            self.limiter = LIMITER_CODES[limiter]
            self._alpha_x = np.zeros((4, body.nx + 1))
            self._alpha_y = np.zeros((4, body.ny + 1, body.nx))
            self._corr_y = np.zeros((4, body.nx))

    def sweep(self, axis: str, dt: float) -> None:
        b = self.body
        if axis == "x":
            left, right = b.sides["left"], b.sides["right"]
            if self.order == 1:
                sweep_x(b.q, self.rho, self.lam, self.mu, b.dx, dt,
                        left.velocity, left.traction, right.velocity, right.traction)
            else:
                sweep_x2(b.q, self.rho, self.lam, self.mu, b.dx, dt, left.velocity, left.traction,
                         right.velocity, right.traction, self.limiter, self._alpha_x)
        else:
            bottom, top = b.sides["bottom"], b.sides["top"]
            if self.order == 1:
                sweep_y(b.q, self.rho, self.lam, self.mu, b.dy, dt, bottom.velocity, bottom.traction,
                        top.velocity, top.traction, self._face_prev, self._face_next)
            else:
                sweep_y2(b.q, self.rho, self.lam, self.mu, b.dy, dt, bottom.velocity, bottom.traction,
                         top.velocity, top.traction, self.limiter, self._alpha_y, self._corr_y)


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
