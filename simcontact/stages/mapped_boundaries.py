"""The boundary stages on the sides of a mapped body: the same kinds as
:mod:`.boundaries` (free, velocity, traction, symmetry, periodic, pressure and traction
tables), each face with its own
outward normal (:mod:`simcontact.kernels.mapped_boundary`). Chosen by the kinds' builders for a
side of a ``kind = "mapped"`` body; the plan's entries are the same kinds."""

from __future__ import annotations

import numpy as np

from ..kernels.mapped_boundary import (mapped_face_state, mapped_free_side, mapped_periodic_faces,
                                       mapped_symmetry_side, mapped_traction_field_side, mapped_traction_side,
                                       mapped_velocity_side)
from ..kernels.side_loads import mapped_pressure_tractions, move_points
from .boundaries import (FreeSurface, Periodic, PrescribedPressure, PrescribedTraction, PrescribedVelocity, Symmetry,
                         TractionFromTable, ramp)


class _MappedFaceState:
    def _face_state(self):
        s = self.side
        mapped_face_state(self.body.q, s.code, s.normals, s.face_state_velocity, s.face_state_traction)
        return s.face_state_velocity, s.face_state_traction


class MappedFreeSurface(_MappedFaceState, FreeSurface):
    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        mapped_free_side(v0, t0, s.normals, self.z1, self.z2, s.velocity, s.traction)


class MappedSymmetry(_MappedFaceState, Symmetry):
    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        mapped_symmetry_side(v0, t0, s.normals, self.z1, self.z2, s.velocity, s.traction)


class MappedPrescribedVelocity(_MappedFaceState, PrescribedVelocity):
    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        a = ramp(t + 0.5 * dt, self.ramp_time)
        power = mapped_velocity_side(v0, t0, s.normals, s.lengths, self.z1, self.z2, a * self.value[0],
                                     a * self.value[1], s.velocity, s.traction)
        self.work["external_work"] += power * dt


class MappedPrescribedTraction(_MappedFaceState, PrescribedTraction):
    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        a = ramp(t + 0.5 * dt, self.ramp_time)
        power = mapped_traction_side(v0, t0, s.normals, s.lengths, self.z1, self.z2, a * self.value[0],
                                     a * self.value[1], s.velocity, s.traction)
        self.work["external_work"] += power * dt


class MappedPrescribedPressure(_MappedFaceState, PrescribedPressure):
    """Pressure normal to the deformed mapped side: each face's own normal and tangent, the
    side's stretch from the undeformed distances between its face centres; the work with the
    face lengths."""

    def __init__(self, target, body, side, table):
        super().__init__(target, body, side, table)
        s = self.side
        self._spacing = np.ascontiguousarray(np.hypot(np.diff(s.x), np.diff(s.y)))
        # the faces' numbering along the tangent s = (-n2, n1) or against it (one way for a side)
        n1, n2 = s.normals[0, 0], s.normals[1, 0]
        self._sign = 1.0 if -n2 * (s.x[1] - s.x[0]) + n1 * (s.y[1] - s.y[0]) > 0.0 else -1.0

    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        p = float(np.interp(t + 0.5 * dt, self.times, self.values))
        mapped_pressure_tractions(p, s.normals, self._sign, self._spacing, self.u_face, self._traction)
        power = mapped_traction_field_side(v0, t0, s.normals, s.lengths, self.z1, self.z2, self._traction,
                                           s.velocity, s.traction)
        move_points(self.u_face, s.velocity, dt)
        self.work["external_work"] += power * dt


class MappedTractionFromTable(_MappedFaceState, TractionFromTable):
    def apply(self, t: float, dt: float) -> None:
        v0, t0 = self._face_state()
        s = self.side
        tm = t + 0.5 * dt
        tx = float(np.interp(tm, self.times, self.values[:, 0]))
        ty = float(np.interp(tm, self.times, self.values[:, 1]))
        power = mapped_traction_side(v0, t0, s.normals, s.lengths, self.z1, self.z2, tx, ty, s.velocity, s.traction)
        self.work["external_work"] += power * dt


class MappedPeriodic(Periodic):
    def apply(self, t: float, dt: float) -> None:
        a, b, q = self.a, self.b, self.body.q
        # side a's outward normals are -b's (the grid repeats its nodes across the seam)
        mapped_face_state(q, a.code, a.normals, a.face_state_velocity, a.face_state_traction)
        mapped_face_state(q, b.code, b.normals, b.face_state_velocity, b.face_state_traction)
        mapped_periodic_faces(a.face_state_velocity, a.face_state_traction, b.face_state_velocity,
                              b.face_state_traction, b.normals, self.z1, self.z2,
                              a.velocity, a.traction, b.velocity, b.traction)


#: the mapped variant of each boundary stage kind
MAPPED_VARIANTS = {FreeSurface: MappedFreeSurface, Symmetry: MappedSymmetry,
                   PrescribedVelocity: MappedPrescribedVelocity, PrescribedTraction: MappedPrescribedTraction,
                   PrescribedPressure: MappedPrescribedPressure, TractionFromTable: MappedTractionFromTable,
                   Periodic: MappedPeriodic}
