"""Runtime state of a body in the finite-deformation mode (``solver.kinematics = "finite"``):
a mapped body whose grid moves with the material (updated Lagrangian).

A block of a finite scene is built here too, as the mapped grid of its rectangle (its faces'
normals are exactly the axes, so at t = 0 it is the rectangle). On top of the
:class:`.mapped_bodies.MappedGridBody` arrays it holds the current nodes, the node velocities,
each cell's mass ``rho0 A0`` (kg per unit depth, constant: the density is ``mass / A``), and the
kernels' ``inv`` array (2, ny, nx) = (1/A, 1/rho) that replaces the fixed grid's 1/A
(:func:`.kernels.mapped.cell_factors`). :mod:`.stages.finite` moves it.
"""

from __future__ import annotations

import numpy as np

from .geometry.mapped_grids import GridGeometry, rotated_rectangle, stretched
from .kernels.finite import grid_geometry, mass_watch_sums, node_velocities
from .mapped_bodies import MappedGridBody
from .scenario.models import Material


def block_nodes(model) -> tuple[np.ndarray, np.ndarray]:
    """The nodes ``(X, Y)`` (ny + 1, nx + 1) of a block's uniform grid (m)."""
    nx, ny = model.cells
    return rotated_rectangle(model.origin, model.width, model.height, 0.0, stretched(nx), stretched(ny))


class MovingGridBody(MappedGridBody):
    """A mapped body on a moving grid: see the module docstring. ``nodes`` (2, ny + 1, nx + 1)
    m, current; ``nodes0`` the initial ones; ``node_velocity`` (2, ny + 1, nx + 1) m/s at the
    end of the last step; ``node_step_velocity`` those the nodes moved with over it; ``mass``
    (ny, nx) kg/m; ``h_cell`` (ny, nx) m the time-step length of each current cell."""

    moving = True

    @classmethod
    def from_model_moving(cls, name: str, model, material: Material) -> "MovingGridBody":
        if model.kind == "mapped":
            from .geometry.mapped_grids import mapped_nodes

            X, Y = mapped_nodes(model)
        else:
            X, Y = block_nodes(model)
        body = cls.from_nodes(name, model, material, X, Y)
        body._start_moving()
        return body

    def _start_moving(self) -> None:
        g = self.geometry
        ny, nx = self.ny, self.nx
        self.nodes = np.ascontiguousarray(np.stack([g.X, g.Y]))
        self.nodes0 = self.nodes.copy()
        self.area0 = self.area.copy()
        self.mass = np.ascontiguousarray(self.material.density * g.area)
        self._mass_flat = self.mass.reshape(-1)
        xi_ln, eta_ln, _ = self.grid
        self.inv = np.zeros((2, ny, nx))
        self.h_cell = np.zeros((ny, nx))
        self.grid = (xi_ln, eta_ln, self.inv)
        # the sides' arrays are written in place each step: own copies (not views of the geometry)
        for side in self.sides.values():
            side.normals = np.ascontiguousarray(side.normals.copy())
            side.lengths = np.ascontiguousarray(side.lengths.copy())
        self.centroids = np.zeros((2, ny, nx))
        self.inv_mass = 1.0 / self.mass
        self.quality = grid_geometry(self.nodes, self.inv_mass, xi_ln, eta_ln, self.inv, self.area, self.h_cell,
                                     self.centroids)
        self.node_velocity = np.zeros((2, ny + 1, nx + 1))
        self.node_step_velocity = np.zeros((2, ny + 1, nx + 1))
        self.start_node_velocities()

    def start_node_velocities(self) -> None:
        """The node velocities of the cells' velocities as they are (at t = 0, or after a test
        sets the state): the start of the first step's trapezoidal rule."""
        node_velocities(self.q, self.mass, self.centroids, self.nodes, self.node_velocity)

    def side_velocities(self):
        s = self.sides
        return (s["left"].velocity, s["right"].velocity, s["bottom"].velocity, s["top"].velocity)

    # ------------------------------------------------------------------ derived views
    def energy_sums(self) -> tuple[float, float, float]:
        m = self.material
        return mass_watch_sums(self.flat, self._mass_flat, m.lam, m.mu, self._area_flat)

    def energy(self) -> float:
        """Kinetic + strain energy (J per unit depth) with each cell's own mass and current area
        (the density changes with the grid): the watchdog's every-step sum."""
        kinetic, strain, _ = self.energy_sums()
        return kinetic + strain

    def current_geometry(self) -> GridGeometry:
        """The geometry of the current nodes (for the output: centroids, areas, nodes)."""
        return GridGeometry.of(self.nodes[0].copy(), self.nodes[1].copy())

    @property
    def density(self) -> np.ndarray:
        """Each cell's current density ``mass / A`` (kg/m^3), (ny, nx)."""
        return self.mass / self.area

    @property
    def min_spacing(self) -> float:
        return float(self.h_cell.min())
