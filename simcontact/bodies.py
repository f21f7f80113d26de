"""Runtime state of a deformable body on a structured grid (1D layer or 2D block).

A layer is stored like a block with one row (``ny = 1``), uniform in y: the same kernels serve
both, and the layer only gets the x sweep.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .kernels.boundary import OUTWARD_NORMALS, SIDE_CODES
from .kernels.diagnostics import energy_sum, watch_sums
from .scenario.models import Block, Layer, Material
from .state import NQ, V1, V2


@dataclass
class BoundarySide:
    """Velocity and traction of the faces of one side, as the boundary stage found them."""

    code: int
    normal: tuple[float, float]
    velocity: np.ndarray  # (2, n_points) m/s
    traction: np.ndarray  # (2, n_points) Pa, sigma.n
    face_state_velocity: np.ndarray  # (2, n_points) adjacent-cell velocity
    face_state_traction: np.ndarray  # (2, n_points) adjacent-cell sigma.n
    face_area: float  # m^2 per unit area (1D) or m per unit depth (2D)
    x: np.ndarray  # (n_points,) undeformed face-centre positions, m
    y: np.ndarray


@dataclass
class GridBody:
    """A body's grid, material constants and state arrays (all float64, allocated once)."""

    name: str
    dimension: int
    material: Material
    nx: int
    ny: int
    dx: float
    dy: float
    origin: tuple[float, float]
    q: np.ndarray
    u: np.ndarray
    eps_p: np.ndarray
    yielding: np.ndarray
    sides: dict[str, BoundarySide] = field(default_factory=dict)
    #: (ny, nx) K, only for a body heated by its plastic work (stages.plastic.AdiabaticHeating)
    temperature: np.ndarray | None = None
    #: a body-fitted grid (:class:`simcontact.mapped_bodies.MappedGridBody`) or the rectangle
    mapped = False
    #: a grid that moves with the material (:class:`simcontact.moving_bodies.MovingGridBody`)
    moving = False
    #: a body of revolution in the (r, z) half-plane (:func:`simcontact.axisymmetric.make_axisymmetric`)
    axisymmetric = False
    #: each cell's own measure (n_cells,): a mapped cell's area (m^2 per unit depth) or, in an
    #: axisymmetric scene, its ring volume (m^3); None: every cell has ``cell_volume``
    _area_flat = None

    @property
    def per_face(self) -> bool:
        """Whether the sides carry a normal and a weight per face and the cells a measure each
        (a mapped grid, or any body of an axisymmetric scene): such a body takes the per-face
        boundary and contact stages (:mod:`simcontact.stages.mapped_boundaries`)."""
        return self.mapped or self.axisymmetric

    @classmethod
    def from_model(cls, name: str, model: Layer | Block, material: Material, moving: bool = False) -> "GridBody":
        """The body of ``model``; ``moving``: on the moving grid of the finite-deformation mode
        (:mod:`simcontact.moving_bodies`)."""
        if moving:
            from .moving_bodies import MovingGridBody

            return MovingGridBody.from_model_moving(name, model, material)
        if model.kind == "mapped":
            from .mapped_bodies import MappedGridBody

            return MappedGridBody.from_mapped_model(name, model, material)
        if isinstance(model, Layer):
            nx, ny, dim = model.cells, 1, 1
            dx = model.thickness / nx
            dy = 1.0  # unit depth across the layer: energies are per unit area
            origin = (model.position, 0.0)
            side_names = ("left", "right")
        else:
            (nx, ny), dim = model.cells, 2
            dx, dy = model.width / nx, model.height / ny
            origin = model.origin
            side_names = ("left", "right", "bottom", "top")
        q = np.zeros((NQ, ny, nx))
        q[V1] = model.initial_velocity[0]
        q[V2] = model.initial_velocity[1]
        if model.initial_wave is not None:
            from .exact.plane_wave import plane_wave_state

            w = model.initial_wave
            xc = origin[0] + (np.arange(nx) + 0.5) * dx
            yc = origin[1] + (np.arange(ny) + 0.5) * dy if dim == 2 else np.zeros(1)
            X, Y = np.meshgrid(xc, yc)
            q += plane_wave_state(w.kind, w.direction, w.amplitude, w.wavelength, material.density,
                                  material.lam, material.mu, X, Y)
        body = cls(name, dim, material, nx, ny, dx, dy, origin, q,
                   np.zeros((2, ny, nx)), np.zeros((ny, nx)), np.zeros((ny, nx), dtype=np.int8))
        for side in side_names:
            body.sides[side] = body._make_side(side)
        return body

    def _make_side(self, side: str) -> BoundarySide:
        code = SIDE_CODES[side]
        x0, y0 = self.origin
        xc = x0 + (np.arange(self.nx) + 0.5) * self.dx
        yc = y0 + (np.arange(self.ny) + 0.5) * self.dy
        if side in ("left", "right"):
            n = self.ny
            xs = np.full(n, x0 if side == "left" else x0 + self.nx * self.dx)
            ys = yc if self.dimension == 2 else np.zeros(1)
            area = self.dy if self.dimension == 2 else 1.0
        else:
            n = self.nx
            xs = xc
            ys = np.full(n, y0 if side == "bottom" else y0 + self.ny * self.dy)
            area = self.dx
        z = lambda: np.zeros((2, n))  # noqa: E731
        return BoundarySide(code, OUTWARD_NORMALS[code], z(), z(), z(), z(), area, xs, ys)

    # ------------------------------------------------------------------ derived views
    @property
    def cell_volume(self) -> float:
        """Cell volume: m (per unit area) in 1D, m^2 (per unit depth) in 2D."""
        return self.dx if self.dimension == 1 else self.dx * self.dy

    def energy_sums(self) -> tuple[float, float, float]:
        """``(kinetic J, strain J, largest squared speed m^2/s^2)`` of the state (per unit
        depth/area): :func:`.kernels.diagnostics.watch_sums` with the cell volume."""
        m = self.material
        if self._area_flat is not None:  # an axisymmetric body: each cell its ring volume
            from .kernels.mapped_cells import area_watch_sums

            return area_watch_sums(self.flat, m.density, m.lam, m.mu, self._area_flat)
        return watch_sums(self.flat, m.density, m.lam, m.mu, self.cell_volume)

    def energy(self) -> float:
        """Kinetic + strain energy of the state (J per unit depth/area) in one vectorised pass
        (:func:`.kernels.diagnostics.energy_sum`): the watchdog's every-step sum. An axisymmetric
        body's cells are weighted by their ring volumes (J of the whole body)."""
        m = self.material
        if self._area_flat is not None:
            from .kernels.mapped_cells import area_energy_sum

            return area_energy_sum(self.flat, m.density, m.lam, m.mu, self._area_flat)
        return energy_sum(self.flat, m.density, m.lam, m.mu, self.cell_volume)

    @property
    def flat(self) -> np.ndarray:
        """``q`` as (NQ, n_cells), a view."""
        return self.q.reshape(NQ, -1)

    @property
    def cell_x(self) -> np.ndarray:
        return self.origin[0] + (np.arange(self.nx) + 0.5) * self.dx

    @property
    def cell_y(self) -> np.ndarray:
        return self.origin[1] + (np.arange(self.ny) + 0.5) * self.dy

    @property
    def min_spacing(self) -> float:
        return self.dx if self.dimension == 1 else min(self.dx, self.dy)
