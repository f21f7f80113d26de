"""Boundary stages of the boundary contract: free, prescribed velocity/traction, symmetry."""

from __future__ import annotations

from ..bodies import GridBody
from ..kernels.boundary import (face_state, free_side, periodic_faces, symmetry_side, traction_side,
                               velocity_side)
from .base import Stage


class BoundaryStage(Stage):
    """Common part: read the face state of one side, let a kernel fill velocity and traction."""

    def __init__(self, target: str, body: GridBody, side: str):
        super().__init__(target)
        self.body = body
        self.side = body.sides[side]
        self.phase = "x" if side in ("left", "right") else "y"
        m = body.material
        self.z1, self.z2 = m.z1, m.z2
        self.work = {"external_work": 0.0}

    def _face_state(self):
        s = self.side
        face_state(self.body.q, s.code, s.face_state_velocity, s.face_state_traction)
        return s.face_state_velocity, s.face_state_traction


class FreeSurface(BoundaryStage):
    stage = "free_surface"

    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        free_side(v0, t0, s.normal[0], s.normal[1], self.z1, self.z2, s.velocity, s.traction)


class Symmetry(BoundaryStage):
    stage = "symmetry"

    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        symmetry_side(v0, t0, s.normal[0], s.normal[1], self.z1, self.z2, s.velocity, s.traction)


def ramp(t: float, ramp_time: float) -> float:
    """Linear ramp factor from 0 at t = 0 to 1 at ``ramp_time`` (1 at once when 0)."""
    return 1.0 if ramp_time <= 0.0 else min(1.0, max(0.0, t / ramp_time))


class PrescribedVelocity(BoundaryStage):
    stage = "prescribed_velocity"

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


class PrescribedTraction(BoundaryStage):
    stage = "prescribed_traction"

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


class Periodic(Stage):
    """Two opposite sides of one body glued together (a periodic direction)."""

    stage = "periodic"

    def __init__(self, target: str, body: GridBody, side_a: str, side_b: str):
        super().__init__(target)
        self.body = body
        self.a, self.b = body.sides[side_a], body.sides[side_b]
        self.phase = "x" if side_a == "left" else "y"
        self.z1, self.z2 = body.material.z1, body.material.z2

    def apply(self, t: float, dt: float) -> None:
        a, b, q = self.a, self.b, self.body.q
        face_state(q, a.code, a.face_state_velocity, a.face_state_traction)
        face_state(q, b.code, b.face_state_velocity, b.face_state_traction)
        periodic_faces(a.face_state_velocity, a.face_state_traction, b.face_state_velocity,
                       b.face_state_traction, b.normal[0], b.normal[1], self.z1, self.z2,
                       a.velocity, a.traction, b.velocity, b.traction)
