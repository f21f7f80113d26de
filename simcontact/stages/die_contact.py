"""Rigid-die contact stage: one body side against one die, frictionless or with Coulomb friction."""

from __future__ import annotations

import numpy as np

from ..bodies import GridBody
from ..contact.die_contact import die_contact_coulomb, die_contact_frictionless
from ..geometry.rigid_die import RigidDie
from ..scenario.models import Solver
from .base import Stage


class DieContact(Stage):
    """Solves problem (2.1) at every point of the side, then moves the contact points.

    The gap uses the deformed position ``x + u`` at ``t - dt`` (the start of the step), as
    in the paper's constraint (1.3). With ``friction is None`` the frictionless kernel is used
    and no friction code runs.
    """

    stage = "die_contact"

    def __init__(self, target: str, body: GridBody, side: str, die: RigidDie,
                 friction: float | None, solver: Solver):
        super().__init__(target)
        self.body = body
        self.side_name = side
        self.side = body.sides[side]
        self.phase = "x" if side in ("left", "right") else "y"
        self.die = die
        self.friction = friction
        m = body.material
        self.z1, self.z2 = m.z1, m.z2
        n = self.side.x.shape[0]
        self.n_points = n
        self.u_face = np.zeros((2, n))  # displacement of the contact points, m
        self.gap = np.zeros(n)
        self.n_hat = np.zeros((2, n))
        self.v_die = np.zeros((2, n))
        self.pressure = np.zeros(n)
        self.shear = np.zeros(n)
        self.slip = np.zeros(n)
        self.state = np.zeros(n, dtype=np.int8)
        self.iterations = np.zeros(n, dtype=np.int32)
        self._x = np.zeros(n)
        self._y = np.zeros(n)
        self.force = np.zeros(2)  # force on the body in the last step (N/m^2 in 1D, N/m in 2D)
        self.max_iterations = 0  # since the last output
        self.unconverged = 0  # solves that missed the tolerance, whole run
        self.total_iterations = 0  # Uzawa iterations, whole run
        self.work = {"friction_work": 0.0, "external_work": 0.0}
        # without friction the kernel holds the projection P_K only: no Uzawa code at all
        self._kernel = die_contact_frictionless if friction is None else die_contact_coulomb
        self.f = 0.0 if friction is None else friction
        self._dual = np.zeros((2, n))
        # the gap at t = 0 where negative, m: an overlap the validation accepted counts as
        # touching (the kernel keeps each gap >= this instead of pushing the overlap out)
        gap0 = np.zeros(n)
        die.gaps(self.side.x, self.side.y, 0.0, gap0, np.zeros((2, n)), np.zeros((2, n)))
        self._overlap0 = np.minimum(gap0, 0.0)
        self.eps = solver.contact_tolerance
        self.tau = 0.0 if solver.uzawa_tau == "auto" else float(solver.uzawa_tau)
        self.max_outer = solver.max_outer_iterations
        self.max_inner = solver.max_inner_iterations
        self.diagonal = solver.diagonal_sequence

    def apply(self, t: float, dt: float) -> None:
        s = self.side
        np.add(s.x, self.u_face[0], out=self._x)
        np.add(s.y, self.u_face[1], out=self._y)
        self.die.gaps(self._x, self._y, t, self.gap, self.n_hat, self.v_die)
        # the kernel reads the face state from q and moves the contact points (u_face += dt w)
        res = self._kernel(self.body.q, s.code, s.face_state_velocity, s.face_state_traction,
                           s.normal[0], s.normal[1], self.z1, self.z2, self.gap, self._overlap0, self.n_hat,
                           self.v_die, dt, self.f, self.eps, self.tau, self.max_outer, self.max_inner,
                           self.diagonal, s.velocity, s.traction, self.pressure, self.shear, self.slip,
                           self.state, self.iterations, self._dual, self.u_face)
        die_power, friction_power, fx, fy, max_it, unconverged, iterations = res
        area = s.face_area
        self.work["external_work"] += die_power * area * dt
        self.work["friction_work"] += friction_power * area * dt
        self.force[0], self.force[1] = fx * area, fy * area
        self.max_iterations = max(self.max_iterations, max_it)
        self.unconverged += unconverged
        self.total_iterations += iterations
