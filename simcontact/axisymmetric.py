"""A body of an axisymmetric scene: its (x, y) = (r, z) grid measured around the axis.

The state and the flux update are the plane-strain ones; what changes is how the body is
measured (Pappus: a plane region at centroid radius r sweeps the volume 2 pi r A):

* each cell's measure is its ring volume ``2 pi r_c A`` (m^3), so that the kinetic and strain
  energy and the plastic work are those of the whole body (J);
* each side face's weight is its ring area ``2 pi r_f L`` (m^2), so that the work of side loads
  and dies, the friction work and the contact forces are the whole body's (J, N);
* ``radius`` holds the cell centroid radii the hoop source terms use
  (:mod:`simcontact.stages.axisymmetric`): (1, nx) for a rectangle, (ny, nx) for a mapped grid.

A rectangle's sides become sides with a normal and a weight per face (the mapped sides'
:class:`.mapped_bodies.MappedSide`), so both grids take the per-face boundary and contact
kernels; the flux update keeps its own grid (the mapped ``grid`` arrays are not touched).
"""

from __future__ import annotations

import math

import numpy as np

from .bodies import GridBody
from .mapped_bodies import MappedSide

TWO_PI = 2.0 * math.pi


def make_axisymmetric(body: GridBody) -> None:
    """Measure ``body`` around the axis (see the module): cell volumes, face ring areas, radii."""
    if body.mapped:
        g = body.geometry
        body.radius = np.ascontiguousarray(g.centroid_x)
        body._area_flat = np.ascontiguousarray((TWO_PI * g.centroid_x * g.area).reshape(-1))
        for s in body.sides.values():
            s.lengths = np.ascontiguousarray(TWO_PI * s.x * s.lengths)
    else:
        r = body.cell_x
        body.radius = np.ascontiguousarray(r[None, :])
        body._area_flat = np.ascontiguousarray(np.broadcast_to(TWO_PI * r * body.dx * body.dy,
                                                               (body.ny, body.nx)).reshape(-1))
        for name, s in list(body.sides.items()):
            n = s.x.shape[0]
            normals = np.ascontiguousarray(np.repeat(np.array(s.normal, float)[:, None], n, axis=1))
            body.sides[name] = MappedSide(s.code, s.normal, s.velocity, s.traction, s.face_state_velocity,
                                          s.face_state_traction, float("nan"), s.x, s.y, normals,
                                          np.ascontiguousarray(TWO_PI * s.x * s.face_area))
    body.axisymmetric = True
