"""The stages of the finite-deformation mode (``solver.kinematics = "finite"``): the grid moves
with the material and the stresses turn with it. Only finite scenes build them.

After the sweeps and the other cell stages of a step (plastic return, displacement)::

    grid_motion        node velocities (kernels/finite.py's rule), nodes moved over the step,
                       face normals, lengths, cell areas, densities and the sides' normals,
                       lengths and face centres from the moved nodes; the grid's quality
                       checked (a folded or collapsed cell ends the run); the next time step
                       from the smallest current cell
    jaumann_rotation   each cell's stress turned by its spin over the step (objective rate)

The next step's Godunov fluxes, boundary conditions and die contact then work on the current
geometry. See docs/finite-deformation.md.
"""

from __future__ import annotations

from ..kernels.finite import (grid_geometry, jaumann_rotation, move_nodes, node_velocities, side_geometry,
                              step_node_velocities)
from ..moving_bodies import MovingGridBody
from ..scenario.kinematics import is_finite
from ..watchdog import RunFailure
from .base import Stage
from .registry import Field, stage_kind
from .targets import BodyTarget, Target

import numpy as np

#: a cell whose time-step length (area over longest face) falls below this fraction of the
#: smallest one at t = 0 has collapsed: the run would need this many times more steps
COLLAPSE_FRACTION = 0.02


#: the current grid of a moving body, written at every output time (in place of a fixed grid's
#: undeformed coordinates of the same names): plots, xarray and the XDMF sidecar show it deformed
GRID_FIELDS = (
    Field("node_x", "m", "grid node x (current)", lambda b: b.nodes[0], dims=("node_j", "node_i")),
    Field("node_y", "m", "grid node y (current)", lambda b: b.nodes[1], dims=("node_j", "node_i")),
    Field("cell_x", "m", "cell centroid x (current)", lambda b: b.centroids[0]),
    Field("cell_y", "m", "cell centroid y (current)", lambda b: b.centroids[1]),
    Field("cell_area", "m^2", "cell area (current, per unit depth)", lambda b: b.area),
)


@stage_kind("grid_motion", "moving grid (updated Lagrangian)", section="cell", rank=20, fields=GRID_FIELDS)
class GridMotion(Stage):
    """Moves the grid of one body with the material, recomputes its geometry and density,
    watches its quality and gives the next time step (``next_time_step``, s)."""

    @staticmethod
    def needs(s):
        if not is_finite(s):
            return []
        return [(BodyTarget(name), "solver.kinematics = 'finite': the nodes move with the material (inside: the "
                 "mass-weighted velocity of their cells; on the sides: that of their faces), face normals, lengths, "
                 "cell areas and densities (rho0 A0 / A) follow the moved nodes every step; the time step from the "
                 "smallest current cell; a folded or collapsed cell ends the run") for name in s.bodies]

    @staticmethod
    def build(sim, entry):
        return GridMotion(entry.target, sim.bodies[entry.target.body], sim.scenario.solver.cfl)

    def __init__(self, target: Target, body: MovingGridBody, cfl: float):
        super().__init__(target)
        self.body = body
        self.cfl = cfl
        self.c1 = body.material.c1
        self.rho0 = body.material.density
        self._v_end = np.zeros_like(body.node_velocity)
        sides = [body.sides[k] for k in ("left", "right", "bottom", "top")]
        self._side_arrays = (tuple(s.normals for s in sides), tuple(s.lengths for s in sides),
                             tuple(s.x for s in sides), tuple(s.y for s in sides))
        self.h_start = body.min_spacing
        self.next_time_step = self._time_step(body.quality)

    def _time_step(self, quality) -> float:
        _, _, h_min, _, inv_rho_max = quality
        # the star state weighs the jumps with the undeformed impedance: where the density fell,
        # Z0 / rho (> c1) is the fastest signal speed of the update (docs/finite-deformation.md)
        return self.cfl * h_min / (self.c1 * max(1.0, self.rho0 * inv_rho_max))

    def apply(self, t: float, dt: float) -> None:
        b = self.body
        xi_ln, eta_ln, inv = b.grid
        node_velocities(b.q, b.mass, b.centroids, b.nodes, self._v_end)
        step_node_velocities(b.node_velocity, self._v_end, xi_ln, eta_ln, b.side_velocities(), b.node_step_velocity)
        move_nodes(b.nodes, b.node_step_velocity, dt)
        quality = grid_geometry(b.nodes, b.inv_mass, xi_ln, eta_ln, inv, b.area, b.h_cell, b.centroids)
        side_geometry(b.nodes, xi_ln, eta_ln, *self._side_arrays)
        b.quality = quality
        worst, worst_cell, h_min, h_cell, _ = quality
        if not worst > 0.0:  # also NaN
            raise RunFailure(self._where("folded (a corner turns clockwise: the grid tangles)", worst_cell, t + dt))
        if h_min < COLLAPSE_FRACTION * self.h_start:
            raise RunFailure(self._where(
                f"collapsed (area over longest face {h_min:.3g} m, below {COLLAPSE_FRACTION:g} x the smallest at "
                f"t = 0, {self.h_start:.3g} m)", h_cell, t + dt))
        self.next_time_step = self._time_step(quality)

    def _where(self, what: str, cell: int, t: float) -> str:
        b = self.body
        j, i = divmod(int(cell), b.nx)
        x = 0.25 * (b.nodes[0, j, i] + b.nodes[0, j, i + 1] + b.nodes[0, j + 1, i + 1] + b.nodes[0, j + 1, i])
        y = 0.25 * (b.nodes[1, j, i] + b.nodes[1, j, i + 1] + b.nodes[1, j + 1, i + 1] + b.nodes[1, j + 1, i])
        return (f"grid tangled at t = {t:.6g} s: body {b.name}, cell (x={i}, y={j}) near ({x:.6g}, {y:.6g}) m is "
                f"{what}; the finite-deformation mode has reached the deformation its grid can follow "
                "(docs/finite-deformation.md)")


@stage_kind("jaumann_rotation", "objective stress rate (Jaumann)", section="cell", rank=30)
class JaumannRotation(Stage):
    """Turns the stresses of one body's cells by their spin over the step (the Jaumann rate),
    after :class:`GridMotion` has moved its nodes."""

    @staticmethod
    def needs(s):
        if not is_finite(s):
            return []
        return [(BodyTarget(name), "solver.kinematics = 'finite': the stress turns with the material, Jaumann rate "
                 "(spin of each cell by Green–Gauss on the current cell from the node velocities), integrated as an "
                 "exact rotation (invariants kept)") for name in s.bodies]

    @staticmethod
    def build(sim, entry):
        return JaumannRotation(entry.target, sim.bodies[entry.target.body])

    def __init__(self, target: Target, body: MovingGridBody):
        super().__init__(target)
        self.body = body

    def apply(self, t: float, dt: float) -> None:
        b = self.body
        jaumann_rotation(b.q, b.nodes, b.node_step_velocity, b.inv, dt)
