"""Interior update of a body on a mapped grid: the face-normal Godunov sweeps of
:mod:`simcontact.kernels.mapped` (first order) and :mod:`simcontact.kernels.mapped2` (second
order). Planned only for bodies of ``kind = "mapped"``; rectangles keep their own kernels."""

from __future__ import annotations

import numpy as np

from .. import threads
from ..kernels.limiters import LIMITER_CODES
from ..kernels.mapped import NF, mapped_march_rows, mapped_x_rows, mapped_y_faces
from ..mapped_bodies import MappedGridBody
from ..scenario.kinematics import on_mapped_grid
from .base import Stage
from .elastic import STATE_FIELDS, periodic_axes, step_sequences
from .registry import stage_kind
from .targets import BodyTarget, Target

#: the second order's sweep names; first order marches the two sweeps in one pass ("x ends",
#: "y after x ends", as the rectangles' first-order march)
_SWEEP_AXIS = {"x": "x", "y": "y"}


def mapped_bodies(s):
    """Names of the scenario's bodies on mapped grids (every 2D body of a finite scene)."""
    return [name for name in s.bodies if on_mapped_grid(s, name)]


@stage_kind("mapped_elastic_update", "elastic Godunov update on a mapped grid", section="body", rank=0,
            fields=STATE_FIELDS)
class MappedElasticUpdate(Stage):
    """Godunov update of one mapped body: the Riemann problem in each face's normal frame, fluxes
    times face lengths, updates over cell areas; x (xi) and y (eta) sweeps split as on the
    rectangle. Scratch allocated here, none in the time loop."""

    phase = "sweep"

    @staticmethod
    def needs(s):
        order = "first-order" if s.solver.order == 1 else f"second-order ({s.solver.limiter} limiter)"
        out = []
        for name in mapped_bodies(s):
            b = s.bodies[name]
            cells = f"{b.cells[0]}x{b.cells[1]}" if b.cells is not None else "file-given"
            what = (f"bodies.{name}.kind = 'mapped' ({b.shape.kind}, {cells} cells)" if b.kind == "mapped" else
                    f"bodies.{name} (block, {cells} cells) with solver.kinematics = 'finite': its rectangle's grid, "
                    "moving")
            out.append((BodyTarget(name), f"{what}: "
                        f"{order} Godunov scheme in each face's normal frame, fluxes x face length / cell area, "
                        f"split x, y; CFL {s.solver.cfl}"))
        return out

    @staticmethod
    def build(sim, entry):
        s, name = sim.scenario, entry.target.body
        return MappedElasticUpdate(entry.target, sim.bodies[name], s.solver.order, s.solver.limiter,
                                   periodic_axes(sim, name))

    def __init__(self, target: Target, body: MappedGridBody, order: int = 1, limiter: str = "mc",
                 periodic: tuple[str, ...] = ()):
        super().__init__(target)
        self.body = body
        self.order = order
        self.limiter = LIMITER_CODES[limiter]
        self.periodic_x = "x" in periodic
        self.periodic_y = "y" in periodic
        m = body.material
        self.mat = (m.density, m.lam, m.mu)
        ny, nx = body.ny, body.nx
        if order == 1:
            # the xi sweep of each row chunk's end rows first (the bottom/top boundary stages
            # and the chunk-interface faces read them), then one march over the rows
            self.sequences = (((("x",), "x ends"), (("y",), "y after x ends")),)
        else:
            self.sequences = step_sequences(2, order, False)
        self.x_chunks = threads.bounds(ny, threads.chunk_count(ny * nx, ny))
        self.y_chunks = threads.bounds(ny, threads.chunk_count(ny * nx, ny, min_rows=4))
        cx, cy = len(self.x_chunks), len(self.y_chunks)
        if order == 1:
            self._x_faces = np.zeros((cy, NF, nx + 1))
            self._y_ends = np.zeros((cy + 1, NF, nx))
            self._y_march = np.zeros((cy, 2, NF, nx))
        else:
            from ..kernels.mapped2 import x_scratch, y_scratch

            self._x2 = [x_scratch(nx) for _ in range(cx)]
            # the y sweep's row ranges: at least 4 rows each (a range reads three wave rows)
            self.y2_chunks = self.y_chunks
            self._y2 = [y_scratch(nx) for _ in self.y2_chunks]
            self._y2_ends = (np.zeros((len(self.y2_chunks) + 1, NF, nx)), np.zeros((len(self.y2_chunks) + 1, 4, nx)))

    def _sides(self, a: str, b: str):
        sa, sb = self.body.sides[a], self.body.sides[b]
        return (sa.velocity, sa.traction, sb.velocity, sb.traction)

    def sweep(self, axis: str, dt: float) -> None:
        b = self.body
        if self.order == 2:
            from ..kernels.mapped2 import sweep2

            sweep2(self, _SWEEP_AXIS[axis], dt)
            return
        x_sides = self._sides("left", "right")
        if axis == "x ends":
            for c, (j0, j1) in enumerate(self.y_chunks):
                for j in sorted({j0, j1 - 1}):
                    mapped_x_rows(b.q, j, j + 1, self.mat, b.grid, dt, x_sides, self._x_faces[c])
            return
        assert axis == "y after x ends", axis
        sides = self._sides("bottom", "top")
        chunks, ends = self.y_chunks, self._y_ends
        n = len(chunks)
        # the face rows at the ends of every row range, from the state before the sweep
        mapped_y_faces(b.q, 0, self.mat, b.grid, sides, ends[0])
        mapped_y_faces(b.q, b.ny, self.mat, b.grid, sides, ends[n])
        for c in range(1, n):
            mapped_y_faces(b.q, chunks[c][0], self.mat, b.grid, sides, ends[c])
        threads.run_chunks(mapped_march_rows, [(b.q, j0, j1, self.mat, b.grid, dt, x_sides, (ends[c], ends[c + 1]),
                                                self._y_march[c], self._x_faces[c]) for c, (j0, j1) in enumerate(chunks)])
