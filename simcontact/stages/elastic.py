"""Interior update of a body: the elastic Godunov sweeps, and the displacement integration."""

from __future__ import annotations

import numpy as np

from ..bodies import GridBody
from .. import threads
from ..kernels.diagnostics import displacement_range
from ..kernels.godunov import x_rows, y_faces, y_march_kernel, y_side_faces
from ..kernels.bvd import GHOSTS
from ..kernels.godunov2 import x2_rows, y2_interface, y2_rows, y2_sides
from ..kernels.godunov2_bvd import TILE, x2_rows_bvd, y2_faces_bvd, y2_rows_bvd
from ..kernels.limiters import LIMITER_CODES
from ..kernels.unsplit2 import FIX_NONE, FIX_SYMMETRY, FIX_TRACTION, FIX_VELOCITY, unsplit_step
from ..scenario.models import Layer
from ..scenario.reconstruction import auto_reason, uses_thinc_bvd
from ..state import NAMES
from .base import Stage
from .registry import Field, stage_kind
from .targets import BodyTarget, SideTarget, Target

_STATE_META = {
    "v1": ("m/s", "velocity x"),
    "v2": ("m/s", "velocity y"),
    "s11": ("Pa", "stress sigma_xx"),
    "s22": ("Pa", "stress sigma_yy"),
    "s12": ("Pa", "stress sigma_xy"),
    "s33": ("Pa", "stress sigma_zz"),
}
#: the state of a body: velocities and stresses (``bodies/<name>`` in the output)
STATE_FIELDS = tuple(Field(n, *_STATE_META[n], read=lambda b, k=k: b.q[k]) for k, n in enumerate(NAMES))
#: the displacement of a body's cells
DISPLACEMENT_FIELDS = (Field("u1", "m", "displacement x", lambda b: b.u[0]),
                       Field("u2", "m", "displacement y", lambda b: b.u[1]))


def periodic_axes(sim, body: str) -> tuple[str, ...]:
    """The axes along which the plan glues ``body``'s opposite sides together."""
    return tuple(e.target.axis for e in sim.plan.entries if e.stage == "periodic" and e.target.body == body)


#: What a side's boundary stage fixes, for the unsplit update's reflection of the transverse
#: parts at its faces (a side without one, a contact side, keeps dropping them: FIX_NONE).
SIDE_FIXES = {"prescribed_velocity": FIX_VELOCITY, "symmetry": FIX_SYMMETRY,
              "free_surface": FIX_TRACTION, "prescribed_traction": FIX_TRACTION}


def side_stages(sim, body: str) -> dict[str, str]:
    """Side -> the name of its boundary stage, for the sides of ``body`` that have one."""
    return {e.target.side: e.stage for e in sim.plan.entries
            if e.stage in SIDE_FIXES and isinstance(e.target, SideTarget) and e.target.body == body}


def step_sequences(dimension: int, order: int, unsplit: bool):
    """Per step, ``(boundary stages of these axes, then this sweep of every body)`` in turn.

    Second order: the sweep order alternates (x, y then y, x), Strang splitting over each pair
    of steps; alternating rather than x/2, y, x/2 keeps every sweep at the full step's Courant
    number, where the limited corrections are least dispersive (on the oblique plane wave 1.4x
    more accurate, with two sweeps per step instead of three). Unsplit: all sides, one update.
    """
    if dimension == 1:
        return (((("x",), "x"),),)
    if order == 1:
        return (((("x",), "x"), (("y",), "y")),)
    if unsplit:
        return (((("x", "y"), "xy"),),)
    return (((("x",), "x"), (("y",), "y")), ((("y",), "y"), (("x",), "x")))


@stage_kind("elastic_update", "elastic Godunov update", section="body", rank=0, fields=STATE_FIELDS)
class ElasticUpdate(Stage):
    """Godunov update of one body: first order, or second order with a named limiter.

    Large bodies split their rows into one chunk per kernel thread (:mod:`simcontact.threads`);
    the y sweep first computes the face rows between chunks from the state before the sweep.
    The unsplit update runs on one thread.
    All scratch is allocated here, none in the time loop.
    """

    phase = "sweep"

    @staticmethod
    def needs(s):
        out = []
        for name, body in s.bodies.items():
            if body.kind == "mapped":  # the mapped grid's own update (stages/mapped.py)
                continue
            if s.solver.order == 1:
                order = "first-order"
            elif uses_thinc_bvd(s, name):
                order = (f"second-order (MUSCL(MC)-THINC-BVD on the P waves, beta {s.solver.thinc_beta:g}: "
                         "release fronts kept sharp; MC on the S waves)")
            else:
                order = f"second-order ({s.solver.limiter} limiter)"
            if auto := auto_reason(s, name):
                order += f" ({auto})"
            if isinstance(body, Layer):
                shape = f"1D layer of {body.cells} cells"
            else:
                if s.solver.order == 1:
                    split = "Godunov splitting x, y"
                elif s.solver.unsplit:
                    split = "unsplit, transverse corrections (solver.unsplit = true)"
                else:
                    split = "Strang splitting by alternating x, y and y, x"
                shape = f"2D plane-strain block of {body.cells[0]}x{body.cells[1]} cells, {split}"
            out.append((BodyTarget(name),
                        f"{shape}; {order} Godunov scheme, exact Riemann solver, CFL {s.solver.cfl}"))
        return out

    @staticmethod
    def build(sim, entry):
        s, name = sim.scenario, entry.target.body
        return ElasticUpdate(entry.target, sim.bodies[name], s.solver.order, s.solver.limiter,
                             periodic_axes(sim, name), unsplit=s.solver.unsplit and s.dimension == 2,
                             side_stages=side_stages(sim, name),
                             thinc_beta=s.solver.thinc_beta if uses_thinc_bvd(s, name) else None)

    def __init__(self, target: Target, body: GridBody, order: int = 1, limiter: str = "mc",
                 periodic: tuple[str, ...] = (), unsplit: bool = False,
                 side_stages: dict[str, str] | None = None, thinc_beta: float | None = None):
        super().__init__(target)
        # THINC-BVD on the P waves (order 2, split) when thinc_beta is given (kernels/godunov2_bvd)
        self.bvd = thinc_beta is not None and order == 2 and not unsplit
        self.thinc_beta = float(thinc_beta) if self.bvd else 0.0
        # axes whose two sides are glued together: their seam is an interior face of the
        # second-order scheme (the first-order one only needs the boundary contract's faces)
        self.periodic_x = "x" in periodic
        self.periodic_y = "y" in periodic
        self.body = body
        self.order = order
        m = body.material
        self.rho, self.lam, self.mu = m.density, m.lam, m.mu
        ny, nx = body.ny, body.nx
        self.limiter = LIMITER_CODES[limiter]
        self.sequences = step_sequences(body.dimension, order, unsplit)
        self._eps_p = body.eps_p.reshape(-1)
        self._yielding = body.yielding.reshape(-1)
        self._u = body.u.reshape(2, -1)
        self.x_chunks = threads.bounds(ny, threads.chunk_count(ny * nx, ny))
        # a y chunk has 4 rows at least: the second-order ends of a chunk read the face rows on
        # both sides of its first row, which must be interior faces of the body
        self.y_chunks = threads.bounds(ny, threads.chunk_count(ny * nx, ny, min_rows=4))
        cx, cy = len(self.x_chunks), len(self.y_chunks)  # cy <= cx
        if order == 1:
            self._x_faces = np.zeros((cx, 2, 4, nx + 1))  # per x chunk, and per y chunk when fused
            self._y_ends = np.zeros((cy + 1, 4, nx))  # bottom side, between chunks, top side
            self._y_march = np.zeros((cy, 2, 4, nx))
        elif unsplit:
            # one update per step (sweep axis "xy"), on one thread; rings of a few rows of
            # waves, corrections and transverse fluxes
            if (self.periodic_x and nx < 2) or (self.periodic_y and ny < 2):
                raise ValueError(f"{target}: solver.unsplit needs at least 2 cells along a periodic direction")
            self._x_scratch = np.zeros((6, 4, nx + 1))
            self._y_scratch = np.zeros((16, 4, nx))
            stages = side_stages or {}
            self._fix = np.array([SIDE_FIXES.get(stages.get(k, ""), FIX_NONE)
                                  for k in ("left", "right", "bottom", "top")], dtype=np.int64)
        elif self.bvd:
            self._x_alpha = np.zeros((cx, 8, nx + 1))
            self._x_lines = np.zeros((cx, 10, nx + 2 * GHOSTS))
            self._x_flags = np.zeros((cx, 2, nx + 2 * GHOSTS), dtype=np.int64)
            if body.dimension == 2:
                # every face row's waves and corrections (the BVD choice reads five face rows)
                self._y_faces = np.zeros((2, 4, ny + 1, nx))
                self._y_tiles = np.zeros((cx, 4, TILE, ny + 2 * GHOSTS))
                self._y_lines = np.zeros((cx, 8, ny + 2 * GHOSTS))
                self._y_flags = np.zeros((cx, 2, ny + 2 * GHOSTS), dtype=np.int64)
                self.y_columns = threads.bounds(nx, cx)
        else:
            self._x_alpha = np.zeros((cx, 8, nx + 1))
            self._y_ends = np.zeros((cy + 1, 2, 4, nx))
            self._y_ring = np.zeros((cy, 5, 4, nx))

    def sweep(self, axis: str, dt: float) -> None:
        b = self.body
        rho, lam, mu = self.rho, self.lam, self.mu
        if axis == "xy":
            left, right, bottom, top = (b.sides[k] for k in ("left", "right", "bottom", "top"))
            xs, ys = self._x_scratch, self._y_scratch
            unsplit_step(b.q, rho, lam, mu, b.dx, b.dy, dt, left.velocity, left.traction, right.velocity,
                         right.traction, bottom.velocity, bottom.traction, top.velocity, top.traction,
                         self.limiter, self.periodic_x, self.periodic_y, self._fix, xs, ys)
            return
        if axis == "x":
            left, right = b.sides["left"], b.sides["right"]
            w_l, t_l, w_r, t_r = left.velocity, left.traction, right.velocity, right.traction
            if self.bvd:
                threads.run_chunks(x2_rows_bvd, [(b.q, j0, j1, (rho, lam, mu), b.dx, dt, (w_l, t_l, w_r, t_r),
                                                  self.limiter, self.periodic_x, self.thinc_beta, self._x_alpha[c],
                                                  self._x_lines[c], self._x_flags[c])
                                                 for c, (j0, j1) in enumerate(self.x_chunks)])
            elif self.order == 1:
                threads.run_chunks(x_rows, [(b.q, j0, j1, (rho, lam, mu), b.dx, dt, (w_l, t_l, w_r, t_r),
                                             self._x_faces[c, 0]) for c, (j0, j1) in enumerate(self.x_chunks)])
            else:
                threads.run_chunks(x2_rows, [(b.q, j0, j1, (rho, lam, mu), b.dx, dt, (w_l, t_l, w_r, t_r),
                                              self.limiter, self.periodic_x, self._x_alpha[c])
                                             for c, (j0, j1) in enumerate(self.x_chunks)])
            return
        if self.order == 1:
            self._y_first_order(dt, False, None, False)
        elif self.bvd:
            bottom, top = b.sides["bottom"], b.sides["top"]
            y_sides = (bottom.velocity, bottom.traction, top.velocity, top.traction)
            faces = self._y_faces
            threads.run_chunks(y2_faces_bvd, [(b.q, i0, i1, (rho, lam, mu), b.dy, dt, y_sides, self.limiter,
                                               self.periodic_y, self.thinc_beta, faces, self._y_tiles[c], self._y_lines[c],
                                               self._y_flags[c]) for c, (i0, i1) in enumerate(self.y_columns)])
            threads.run_chunks(y2_rows_bvd, [(b.q, j0, j1, (rho, lam, mu), b.dy, dt, faces)
                                             for j0, j1 in self.x_chunks])
        else:
            bottom, top = b.sides["bottom"], b.sides["top"]
            w_b, t_b, w_t, t_t = bottom.velocity, bottom.traction, top.velocity, top.traction
            chunks, ends = self.y_chunks, self._y_ends
            n = len(chunks)
            y2_sides(b.q, (rho, lam, mu), b.dy, dt, (w_b, t_b, w_t, t_t), self.limiter, self.periodic_y,
                     ends[0], ends[n], self._y_ring[0])
            for c in range(1, n):
                y2_interface(b.q, chunks[c][0], (rho, lam, mu), b.dy, dt, (w_b, t_b, w_t, t_t),
                             self.limiter, ends[c], self._y_ring[0])
            threads.run_chunks(y2_rows, [(b.q, j0, j1, (rho, lam, mu), b.dy, dt, (w_b, t_b, w_t, t_t),
                                          self.limiter, ends[c], ends[c + 1], self._y_ring[c])
                                         for c, (j0, j1) in enumerate(chunks)])

    def _y_first_order(self, dt: float, fused: bool, yield_stress: float | None, displacement: bool) -> float:
        """The first-order y sweep; ``fused``: with the x update of each row (the rows the
        "x ends" sweep left out), the plastic return (``yield_stress`` Pa, None: none) and the
        displacement (``displacement``) on each row within the march. Returns the plastic work."""
        b = self.body
        rho, lam, mu = self.rho, self.lam, self.mu
        bottom, top = b.sides["bottom"], b.sides["top"]
        w_b, t_b, w_t, t_t = bottom.velocity, bottom.traction, top.velocity, top.traction
        chunks, ends = self.y_chunks, self._y_ends
        n = len(chunks)
        y_side_faces(w_b, t_b, w_t, t_t, ends[0], ends[n])
        for c in range(1, n):
            y_faces(b.q, chunks[c][0] - 1, (rho, lam, mu), ends[c])
        left, right = b.sides["left"], b.sides["right"]
        x_sides = (left.velocity, left.traction, right.velocity, right.traction)
        cells = (b.flat, self._u, self._eps_p, self._yielding)
        law = (yield_stress if yield_stress is not None else 0.0, b.cell_volume)
        # the march's variant is chosen here, compiled per static choice (no runtime flags)
        kernel = y_march_kernel(fused, yield_stress is not None, displacement)
        works = threads.run_chunks(kernel, [
            (b.q, j0, j1, (rho, lam, mu), b.dx, b.dy, dt, (ends[c], ends[c + 1]), (self._y_march[c], self._x_faces[c]),
             x_sides, cells, law) for c, (j0, j1) in enumerate(chunks)])
        return sum(works)


@stage_kind("displacement", "displacement integration", section="cell", rank=0, fields=DISPLACEMENT_FIELDS)
class Displacement(Stage):
    """``u += dt v`` per cell: the deformed shape for output and for the contact geometry."""

    @staticmethod
    def needs(s):
        return [(BodyTarget(name), "always: the deformed shape x + u is output and feeds the contact gap")
                for name in s.bodies]

    @staticmethod
    def build(sim, entry):
        return Displacement(entry.target, sim.bodies[entry.target.body])

    def __init__(self, target: Target, body: GridBody):
        super().__init__(target)
        self.body = body
        self._q = body.flat
        self._u = body.u.reshape(2, -1)
        n = self._q.shape[1]
        self._chunks = threads.bounds(n, threads.chunk_count(n, n))

    def apply(self, t: float, dt: float) -> None:
        threads.run_chunks(displacement_range, [(self._q, self._u, dt, k0, k1) for k0, k1 in self._chunks])
