"""The 2D first-order march: the x sweep, the y sweep and the cell stages in one pass.

Chosen by the plan for every 2D body at first order: it takes the body's elastic update,
displacement and (with a yield stress) plastic correction as its parts and runs them on each row
while the row is in cache, instead of as passes of their own over the state. Per step::

    x boundary stages;  x sweep of the end rows of each row chunk ("x ends": the y stages read them)
    y boundary stages;  one march over the rows: the x update of the other rows, the y update,
                        the plastic return and u += dt v on each row ("y after x ends")
"""

from __future__ import annotations

from ..bodies import GridBody
from ..kernels.godunov import x_rows
from .elastic import ElasticUpdate, periodic_axes
from .registry import stage_kind
from .targets import BodyTarget, Target


@stage_kind("first_order_march", "first-order march", section="body", rank=0,
            absorbs=("elastic_update", "displacement", "plastic_correction"))
class FirstOrderMarch(ElasticUpdate):
    """The first-order elastic update of one body with its cell stages fused into the y march.

    ``yield_stress`` (Pa) or None: the plastic return on each row (and the ``plastic_work`` it
    books); ``displacement``: ``u += dt v`` on each row.
    """

    @staticmethod
    def needs(s):
        if s.dimension != 2 or s.solver.order != 1:
            return []
        return [(BodyTarget(name), "2D, solver.order = 1: the x and y sweeps and the stages below in one pass "
                 "over the state, on each row while it is in cache (equal to separate passes to round-off)")
                for name, b in s.bodies.items() if b.kind != "mapped"]

    @staticmethod
    def build(sim, entry):
        name = entry.target.body
        body = sim.bodies[name]
        plastic = entry.part("plastic_correction") is not None
        return FirstOrderMarch(entry.target, body, periodic_axes(sim, name),
                               body.material.yield_stress if plastic else None,
                               entry.part("displacement") is not None)

    def __init__(self, target: Target, body: GridBody, periodic: tuple[str, ...], yield_stress: float | None,
                 displacement: bool):
        super().__init__(target, body, 1, "mc", periodic)
        self.yield_stress = yield_stress
        self.displacement = displacement
        if yield_stress is not None:
            self.work = {"plastic_work": 0.0}
        self.sequences = (((("x",), "x ends"), (("y",), "y after x ends")),)

    def sweep(self, axis: str, dt: float) -> None:
        b = self.body
        if axis == "x ends":
            left, right = b.sides["left"], b.sides["right"]
            for c, (j0, j1) in enumerate(self.y_chunks):
                for j in sorted({j0, j1 - 1}):
                    x_rows(b.q, j, j + 1, (self.rho, self.lam, self.mu), b.dx, dt,
                           (left.velocity, left.traction, right.velocity, right.traction), self._x_faces[c, 0])
            return
        assert axis == "y after x ends", axis
        work = self._y_first_order(dt, True, self.yield_stress, self.displacement)
        if self.yield_stress is not None:
            self.work["plastic_work"] += work
