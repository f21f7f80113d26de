"""The stages only an axisymmetric scene (``geometry = "axisymmetric"``) builds: the hoop
source terms of every body, and the axis r = 0 as a side condition.

The flux update stays the plane-strain one (x = r, y = z, S33 = the hoop stress); the terms the
cylindrical equations add to it are a source step of their own, integrated exactly per cell
(:mod:`..kernels.axisymmetric`) and split around the flux update. At second order half a step
before the sweeps and half after, ``S(dt/2) F(dt) S(dt/2)`` (Strang: the splitting keeps the
scheme's second order); at first order one step after them (Godunov splitting, first order like
the scheme). One whole source step per pair of steps at each end of the pair,
``S(dt) X Y | Y X S(dt)``, would cost one pass less but is unstable: next to the axis the source
turns (v_r, s_rr - s_tt) by omega 2 dt = 2.8 rad between two pairs, and the composition with the
flux update grows (measured: 1e39 within 400 steps); with halves the turn is at most 1.4 rad
and the composition is stable. The second half of a step is held back and taken with the first
half of the next in one pass (the exact flows compose: the same scheme to round-off, one pass
over the state per step) in an elastic body; whatever reads the state between steps first
completes it (:meth:`simcontact.simulation.Simulation.synchronize`). A plastic body keeps the two
passes, so that its return stays after the source. docs/axisymmetric.md.
"""

from __future__ import annotations

import numpy as np

from .. import threads
from ..bodies import GridBody
from ..geometry.axis import axis_sides
from ..kernels.axisymmetric import NCOEF, hoop_source_rows, source_coefficients
from .base import Stage
from .mapped_boundaries import MappedSymmetry
from .registry import stage_kind
from .targets import BodyTarget, SideTarget, Target


@stage_kind("axisymmetric_source", "axisymmetric hoop terms", section="body", rank=1)
class AxisymmetricSource(Stage):
    """The hoop source terms of one body, exact over each (half) step at the cell centroid
    radii. ``phase`` "around" (order 2: half the step ``before`` the sweeps, half ``after``,
    the second half held back for the next step's first while ``merge_halves``) or
    "post" (order 1: ``apply`` the whole step after them). Books no work: the terms move energy
    between the flux update's plane-strain measure and the ring's."""

    @staticmethod
    def needs(s):
        if not s.axisymmetric:
            return []
        split = ("Strang: half a step before and half after the sweeps" if s.solver.order == 2
                 else "one step after the sweeps (first order, as the scheme)")
        return [(BodyTarget(name), "geometry = 'axisymmetric': the cylindrical terms (s_rr - s_tt)/r, s_rz/r, "
                 f"lam v_r/r, (lam + 2 mu) v_r/r at the cell centroid radii, exact per cell; {split}")
                for name in s.bodies]

    @staticmethod
    def build(sim, entry):
        return AxisymmetricSource(entry.target, sim.bodies[entry.target.body], sim.scenario.solver.order)

    def __init__(self, target: Target, body: GridBody, order: int):
        super().__init__(target)
        self.phase = "around" if order == 2 else "post"
        self.body = body
        m = body.material
        self.rho, self.lam, self.mu = m.density, m.lam, m.mu
        self._tables: dict[float, np.ndarray] = {}  # step length -> coefficient table
        #: order 2: hold each step's second half back and take it with the next step's first
        #: (one pass over the state per step instead of two; equal to round-off). Not with
        #: plasticity: the return after the sweeps must stay the step's last word on the stress
        #: (a held-back half would move it off the yield surface after the return)
        self.merge_halves = body.material.yield_stress is None
        self._pending = 0.0  # the held-back half step, s
        ny, nx = body.ny, body.nx
        self._chunks = threads.bounds(ny, threads.chunk_count(ny * nx, ny))

    def before(self, t: float, dt: float) -> None:
        """Order 2: the first half of the step ahead of the sweeps, with the last step's second
        half when it was held back (one pass: the exact flows compose, S(a) S(b) = S(a + b))."""
        self.apply(t, 0.5 * dt + self._pending)
        self._pending = 0.0

    def after(self, t: float, dt: float) -> None:
        """Order 2: the second half behind the sweeps; held back for the next step's first half
        when ``merge_halves`` (:meth:`synchronize` completes it before the state is read)."""
        if self.merge_halves:
            self._pending = 0.5 * dt
        else:
            self.apply(t + 0.5 * dt, 0.5 * dt)

    def synchronize(self) -> None:
        """Apply the held-back second half of the last step, if any."""
        if self._pending:
            h, self._pending = self._pending, 0.0
            self.apply(0.0, h)

    def coefficients(self, h: float) -> np.ndarray:
        """The coefficient table of a step of ``h`` s, kept for the last few lengths (a step, its
        half, the last step before an end)."""
        coef = self._tables.get(h)
        if coef is None:
            if len(self._tables) >= 3:
                self._tables.pop(next(iter(self._tables)))
            coef = np.zeros((NCOEF, *self.body.radius.shape))
            source_coefficients(self.body.radius, h, self.rho, self.mu, coef)
            self._tables[h] = coef
        return coef

    def apply(self, t: float, dt: float) -> None:
        coef = self.coefficients(dt)
        threads.run_chunks(hoop_source_rows, [(self.body.q, j0, j1, coef, self.lam, self.mu)
                                              for j0, j1 in self._chunks])


@stage_kind("axis", "axis of symmetry", section="body", rank=0)
class Axis(MappedSymmetry):
    """The axis r = 0: v_r = 0 and s_rz = 0 on the faces (the symmetry relations, each face with
    its normal), set on every side lying on x = 0 of an axisymmetric scene."""

    @staticmethod
    def needs(s):
        return [(SideTarget(name, side), f"geometry = 'axisymmetric' and bodies.{name} side {side} lies on "
                 "r = 0: v_r = 0, s_rz = 0") for name, side in sorted(axis_sides(s), key=_side_order(s))]

    @classmethod
    def build(cls, sim, entry):
        t = entry.target
        return cls(t, sim.bodies[t.body], t.side)


def _side_order(s):
    bodies = list(s.bodies)
    sides = ("left", "right", "bottom", "top")
    return lambda bs: (bodies.index(bs[0]), sides.index(bs[1]))
