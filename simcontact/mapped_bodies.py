"""Runtime state of a deformable body on a body-fitted (mapped) 2D grid.

The state arrays are the rectangle's (:class:`.bodies.GridBody`); what differs is the grid: node
coordinates, per-face unit normals and lengths, per-cell areas (from
:mod:`.geometry.mapped_grids`), and sides whose faces each have their own outward normal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bodies import BoundarySide, GridBody
from .geometry.mapped_grids import GridGeometry, mapped_nodes
from .kernels.boundary import SIDE_CODES
from .kernels.mapped_cells import area_energy_sum, area_watch_sums
from .scenario.models import Material
from .state import NQ, V1, V2


@dataclass
class MappedSide(BoundarySide):
    """A side of a mapped body: ``normals`` (2, n_points) the outward unit normal of each face,
    ``lengths`` (n_points,) m; ``normal`` and ``face_area`` (the rectangle's one normal and
    face size) are NaN."""

    normals: np.ndarray = None
    lengths: np.ndarray = None


class MappedGridBody(GridBody):
    """A :class:`.bodies.GridBody` on a mapped grid: ``geometry`` (:class:`GridGeometry`),
    ``grid = (xi_ln, eta_ln, inv_area)`` the kernels' arrays (:mod:`.kernels.mapped`)."""

    mapped = True

    @classmethod
    def from_mapped_model(cls, name: str, model, material: Material) -> "MappedGridBody":
        return cls.from_nodes(name, model, material, *mapped_nodes(model))

    @classmethod
    def from_nodes(cls, name: str, model, material: Material, X: np.ndarray, Y: np.ndarray) -> "MappedGridBody":
        """The body of ``model`` (its velocity, wave, sides) on the grid of nodes ``X, Y``."""
        geo = GridGeometry.of(X, Y)
        nx, ny = geo.cells
        q = np.zeros((NQ, ny, nx))
        q[V1] = model.initial_velocity[0]
        q[V2] = model.initial_velocity[1]
        if model.initial_wave is not None:
            from .exact.plane_wave import plane_wave_state

            w = model.initial_wave
            q += plane_wave_state(w.kind, w.direction, w.amplitude, w.wavelength, material.density,
                                  material.lam, material.mu, geo.centroid_x, geo.centroid_y)
        body = cls(name, 2, material, nx, ny, float("nan"), float("nan"), (float(X[0, 0]), float(Y[0, 0])), q,
                   np.zeros((2, ny, nx)), np.zeros((ny, nx)), np.zeros((ny, nx), dtype=np.int8))
        body.geometry = geo
        xi_ln = np.ascontiguousarray(np.concatenate([geo.xi_normal, geo.xi_length[None]]))
        eta_ln = np.ascontiguousarray(np.concatenate([geo.eta_normal, geo.eta_length[None]]))
        body.area = np.ascontiguousarray(geo.area)
        body._area_flat = body.area.reshape(-1)
        body.grid = (xi_ln, eta_ln, np.ascontiguousarray(1.0 / geo.area))
        for side in ("left", "right", "bottom", "top"):
            body.sides[side] = body._make_mapped_side(side)
        return body

    def _make_mapped_side(self, side: str) -> MappedSide:
        g = self.geometry
        X, Y = g.X, g.Y
        if side in ("left", "right"):
            i = 0 if side == "left" else -1
            sgn = -1.0 if side == "left" else 1.0
            normals = sgn * g.xi_normal[:, :, i]
            lengths = g.xi_length[:, i]
            xs, ys = 0.5 * (X[:-1, i] + X[1:, i]), 0.5 * (Y[:-1, i] + Y[1:, i])
        else:
            j = 0 if side == "bottom" else -1
            sgn = -1.0 if side == "bottom" else 1.0
            normals = sgn * g.eta_normal[:, j, :]
            lengths = g.eta_length[j, :]
            xs, ys = 0.5 * (X[j, :-1] + X[j, 1:]), 0.5 * (Y[j, :-1] + Y[j, 1:])
        n = lengths.shape[0]
        z = lambda: np.zeros((2, n))  # noqa: E731
        nan = float("nan")
        return MappedSide(SIDE_CODES[side], (nan, nan), z(), z(), z(), z(), nan, xs.copy(), ys.copy(),
                          np.ascontiguousarray(normals), np.ascontiguousarray(lengths))

    # ------------------------------------------------------------------ derived views
    def energy_sums(self) -> tuple[float, float, float]:
        m = self.material
        return area_watch_sums(self.flat, m.density, m.lam, m.mu, self._area_flat)

    def energy(self) -> float:
        m = self.material
        return area_energy_sum(self.flat, m.density, m.lam, m.mu, self._area_flat)

    @property
    def cell_volume(self) -> float:  # pragma: no cover - a mapped body has no single one
        raise AttributeError("a mapped body's cells differ in area: use body.area")

    @property
    def cell_x(self) -> np.ndarray:
        """Logical cell index along xi (the output's axis; positions are node_x, node_y)."""
        return np.arange(self.nx, dtype=np.float64)

    @property
    def cell_y(self) -> np.ndarray:
        return np.arange(self.ny, dtype=np.float64)

    @property
    def min_spacing(self) -> float:
        return float(self.geometry.time_step_size().min())
