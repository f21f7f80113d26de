"""Boundary stages of the boundary contract: free, prescribed velocity/traction, symmetry, periodic."""

from __future__ import annotations

import numpy as np

from ..bodies import GridBody
from ..geometry.axis import axis_sides
from ..kernels.boundary import (face_state, free_side, periodic_faces, symmetry_side, traction_field_side,
                               traction_side, velocity_side)
from ..kernels.side_loads import move_points, pressure_tractions
from ..kernels.boundary_subcell import free_side_subcell, initial_ghost
from ..scenario.models import Layer, Scenario
from ..scenario.reconstruction import uses_thinc_bvd
from .base import Stage
from .registry import stage_kind
from .targets import PeriodicTarget, SideTarget, Target, side_axis


def open_sides(s: Scenario):
    """``(body name, side, condition or None)`` of every side no contact names and not on the
    axis of an axisymmetric scene (:mod:`.axisymmetric`), in body order and the order left,
    right, bottom, top."""
    in_contact = {(c.body, c.side) for c in s.contacts.values()}
    in_contact.update((c.other_body, c.other_side) for c in s.contacts.values() if c.is_two_body)
    in_contact.update(axis_sides(s))
    for name, body in s.bodies.items():
        sides = ("left", "right") if isinstance(body, Layer) else ("left", "right", "bottom", "top")
        for side in sides:
            if (name, side) not in in_contact:
                yield name, side, body.sides.get(side)


def _sides_of_kind(s: Scenario, kind: str, detail=None):
    """The needs of the side stage for ``sides.<side>.kind = kind``; ``detail(cond)``, when given,
    adds to the reason."""
    return [(SideTarget(name, side), f"bodies.{name}.sides.{side}.kind = {kind!r}"
             + (f" {detail(cond)}" if detail is not None else ""))
            for name, side, cond in open_sides(s) if cond is not None and cond.kind == kind]


def variant(cls, body: GridBody):
    """The class of a boundary stage kind for ``body``: on a mapped body (or any body of an
    axisymmetric scene) its variant with a normal and a weight per face
    (:mod:`.mapped_boundaries`), else ``cls`` itself."""
    if not body.per_face:
        return cls
    from .mapped_boundaries import MAPPED_VARIANTS

    return MAPPED_VARIANTS[cls]


class BoundaryStage(Stage):
    """Common part: read the face state of one side, let a kernel fill velocity and traction."""

    @classmethod
    def build(cls, sim, entry):
        t = entry.target
        return variant(cls, sim.bodies[t.body])(t, sim.bodies[t.body], t.side)

    def __init__(self, target: Target, body: GridBody, side: str):
        super().__init__(target)
        self.body = body
        self.side = body.sides[side]
        self.phase = side_axis(side)
        m = body.material
        self.z1, self.z2 = m.z1, m.z2
        self.work = {"external_work": 0.0}

    def _face_state(self):
        s = self.side
        face_state(self.body.q, s.code, s.face_state_velocity, s.face_state_traction)
        return s.face_state_velocity, s.face_state_traction


def subcell_sides(s: Scenario, body: str) -> bool:
    """Whether the body's free side faces read the boundary cell's incoming invariants as a
    sub-cell step (kernels/boundary_subcell.py): where it runs the THINC-BVD reconstruction,
    whose flux-form side faces take the step means."""
    return uses_thinc_bvd(s, body)


@stage_kind("free_surface", "free surface", section="body", rank=0)
class FreeSurface(BoundaryStage):
    @staticmethod
    def needs(s):
        why = "no condition given and no contact names it: free by default"
        sharp = "; the release it reflects kept sharp by a sub-cell step (THINC-BVD on the body)"
        return [(SideTarget(name, side), why + (sharp if subcell_sides(s, name) else ""))
                for name, side, cond in open_sides(s) if cond is None]

    @classmethod
    def build(cls, sim, entry):
        t = entry.target
        body = sim.bodies[t.body]
        if body.per_face:  # no sub-cell step on mapped grids or in RZ (the validation refuses THINC-BVD there)
            return variant(cls, body)(t, body, t.side)
        return cls(t, body, t.side, subcell_sides(sim.scenario, t.body))

    def __init__(self, target: Target, body: GridBody, side: str, subcell: bool = False):
        super().__init__(target, body, side)
        self.subcell = subcell
        if subcell:
            s = self.side
            self._ghost = np.zeros((2, s.velocity.shape[1]))
            initial_ghost(body.q, s.code, s.normal[0], s.normal[1], self.z1, self.z2, self._ghost)
            self._rate = 1.0 / ((body.dx if side in ("left", "right") else body.dy) * body.material.density)

    def apply(self, t: float, dt: float) -> None:
        s = self.side
        if self.subcell:
            r = dt * self._rate
            free_side_subcell(self.body.q, s.code, s.face_state_velocity, s.face_state_traction, s.normal[0],
                              s.normal[1], self.z1, self.z2, (self.z1 * r, self.z2 * r), self._ghost, s.velocity,
                              s.traction)
            return
        v0, t0 = self._face_state()
        free_side(v0, t0, s.normal[0], s.normal[1], self.z1, self.z2, s.velocity, s.traction)


@stage_kind("symmetry", "plane of symmetry", section="body", rank=0)
class Symmetry(BoundaryStage):
    @staticmethod
    def needs(s):
        return _sides_of_kind(s, "symmetry")

    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        symmetry_side(v0, t0, s.normal[0], s.normal[1], self.z1, self.z2, s.velocity, s.traction)


def ramp(t: float, ramp_time: float) -> float:
    """Linear ramp factor from 0 at t = 0 to 1 at ``ramp_time`` (1 at once when 0)."""
    return 1.0 if ramp_time <= 0.0 else min(1.0, max(0.0, t / ramp_time))


@stage_kind("prescribed_velocity", "prescribed velocity", section="body", rank=0)
class PrescribedVelocity(BoundaryStage):
    @staticmethod
    def needs(s):
        return _sides_of_kind(s, "velocity")

    @staticmethod
    def build(sim, entry):
        t = entry.target
        cond = sim.scenario.bodies[t.body].sides[t.side]
        return variant(PrescribedVelocity, sim.bodies[t.body])(t, sim.bodies[t.body], t.side, cond.velocity,
                                                               cond.ramp_time)

    def __init__(self, target, body, side, velocity, ramp_time):
        super().__init__(target, body, side)
        self.value, self.ramp_time = velocity, ramp_time

    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        a = ramp(t + 0.5 * dt, self.ramp_time)
        power = velocity_side(v0, t0, s.normal[0], s.normal[1], self.z1, self.z2,
                              a * self.value[0], a * self.value[1], s.velocity, s.traction)
        self.work["external_work"] += power * s.face_area * dt


@stage_kind("prescribed_traction", "prescribed traction", section="body", rank=0)
class PrescribedTraction(BoundaryStage):
    @staticmethod
    def needs(s):
        return _sides_of_kind(s, "traction")

    @staticmethod
    def build(sim, entry):
        t = entry.target
        cond = sim.scenario.bodies[t.body].sides[t.side]
        return variant(PrescribedTraction, sim.bodies[t.body])(t, sim.bodies[t.body], t.side, cond.traction,
                                                               cond.ramp_time)

    def __init__(self, target, body, side, traction, ramp_time):
        super().__init__(target, body, side)
        self.value, self.ramp_time = traction, ramp_time

    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        a = ramp(t + 0.5 * dt, self.ramp_time)
        power = traction_side(v0, t0, s.normal[0], s.normal[1], self.z1, self.z2,
                              a * self.value[0], a * self.value[1], s.velocity, s.traction)
        self.work["external_work"] += power * s.face_area * dt


def _table_text(table, unit: str) -> str:
    return f"{len(table.times)} points from t = {table.times[0]:g} s to {table.times[-1]:g} s ({unit})"


@stage_kind("prescribed_pressure", "pressure from a time table", section="body", rank=0)
class PrescribedPressure(BoundaryStage):
    """Pressure ``p(t)`` normal to the deformed side (:mod:`..kernels.side_loads`), read from a
    piecewise-linear table at mid-step; the work of the load is booked as external work."""

    @staticmethod
    def needs(s):
        return _sides_of_kind(s, "pressure",
                              lambda cond: f"({_table_text(cond.pressure, 'Pa')}), normal to the deformed side")

    @staticmethod
    def build(sim, entry):
        t = entry.target
        cond = sim.scenario.bodies[t.body].sides[t.side]
        return variant(PrescribedPressure, sim.bodies[t.body])(t, sim.bodies[t.body], t.side, cond.pressure)

    def __init__(self, target, body, side, table):
        super().__init__(target, body, side)
        self.times = np.asarray(table.times, float)
        self.values = np.asarray(table.values, float)
        s = self.side
        n = s.x.shape[0]
        self.u_face = np.zeros((2, n))  # displacement of the side's points, m
        self._traction = np.zeros((2, n))
        n1, n2 = s.normal
        # the tangent s = (-n2, n1); the points are numbered along +x (bottom, top) or +y (sides)
        along = (1.0, 0.0) if side in ("bottom", "top") else (0.0, 1.0)
        self._sign = 1.0 if -n2 * along[0] + n1 * along[1] > 0.0 else -1.0

    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        p = float(np.interp(t + 0.5 * dt, self.times, self.values))
        pressure_tractions(p, s.normal[0], s.normal[1], self._sign, s.face_area, self.u_face, self._traction)
        power = traction_field_side(v0, t0, s.normal[0], s.normal[1], self.z1, self.z2, self._traction,
                                    s.velocity, s.traction)
        move_points(self.u_face, s.velocity, dt)
        self.work["external_work"] += power * s.face_area * dt


@stage_kind("traction_table", "traction from a time table", section="body", rank=0)
class TractionFromTable(BoundaryStage):
    """Traction ``T(t)`` (fixed direction) read from a piecewise-linear table at mid-step."""

    @staticmethod
    def needs(s):
        return _sides_of_kind(s, "traction_table", lambda cond: f"({_table_text(cond.traction, 'Pa')})")

    @staticmethod
    def build(sim, entry):
        t = entry.target
        cond = sim.scenario.bodies[t.body].sides[t.side]
        return variant(TractionFromTable, sim.bodies[t.body])(t, sim.bodies[t.body], t.side, cond.traction)

    def __init__(self, target, body, side, table):
        super().__init__(target, body, side)
        self.times = np.asarray(table.times, float)
        self.values = np.asarray(table.values, float)

    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        tm = t + 0.5 * dt
        tx = float(np.interp(tm, self.times, self.values[:, 0]))
        ty = float(np.interp(tm, self.times, self.values[:, 1]))
        power = traction_side(v0, t0, s.normal[0], s.normal[1], self.z1, self.z2, tx, ty, s.velocity, s.traction)
        self.work["external_work"] += power * s.face_area * dt


@stage_kind("periodic", "periodic sides", section="body", rank=0)
class Periodic(Stage):
    """Two opposite sides of one body glued together (a periodic direction)."""

    @staticmethod
    def needs(s):
        # one entry per axis, at its first side (left, bottom); the validation makes sure the
        # opposite side is periodic too
        return [(PeriodicTarget(name, "x" if side == "left" else "y"),
                 f"bodies.{name}.sides.{side}.kind = {'right' if side == 'left' else 'top'}.kind = 'periodic'")
                for name, side, cond in open_sides(s)
                if cond is not None and cond.kind == "periodic" and side in ("left", "bottom")]

    @staticmethod
    def build(sim, entry):
        t = entry.target
        return variant(Periodic, sim.bodies[t.body])(t, sim.bodies[t.body], *t.sides)

    def __init__(self, target: PeriodicTarget, body: GridBody, side_a: str, side_b: str):
        super().__init__(target)
        self.body = body
        self.a, self.b = body.sides[side_a], body.sides[side_b]
        self.phase = target.axis
        self.z1, self.z2 = body.material.z1, body.material.z2

    def apply(self, t: float, dt: float) -> None:
        a, b, q = self.a, self.b, self.body.q
        face_state(q, a.code, a.face_state_velocity, a.face_state_traction)
        face_state(q, b.code, b.face_state_velocity, b.face_state_traction)
        periodic_faces(a.face_state_velocity, a.face_state_traction, b.face_state_velocity,
                       b.face_state_traction, b.normal[0], b.normal[1], self.z1, self.z2,
                       a.velocity, a.traction, b.velocity, b.traction)
