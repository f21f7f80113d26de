"""Two-body contact stage: a side of body ``+`` against the facing side of body ``-``.

Two rectangles take :mod:`simcontact.contact.body_contact` (one normal per side); a pair with a
mapped body takes :mod:`simcontact.contact.mapped_body_contact` (a normal and a length per face,
the rectangle's side repeating its one normal): :class:`MappedBodyContact`.

Two passes, then passes on top: each side is master once (:func:`body_contact_pass`: its
points kept out of the other's surface) and the two passes' tractions are averaged; then the
passes alternate on top of what is applied (the faces' state as the passes so far left it), each
adding only the push its points still need, until a pass of each side in turn changes no face
velocity by more than would move a point by 1e-3 of a cell in the step (at most ``MAX_SWEEPS``
of each). Each side's traction is the sum, and its face velocity follows through the boundary
contract ``w = v0 + Z^{-1}(t - t0)``. Every pass puts equal and opposite forces on the two bodies, so their sum does
too: total momentum is conserved to round-off. On matching grids the two passes agree, the
average changes nothing and the passes on top add nothing.

Why the passes on top: on grids that do not match, the two passes put their forces on different
points, and the average enforces neither pass's constraint where they differ most, at the ends
of the contact: a master point pushes its two slave faces with the weights of its position, and
near the end no other master point pushes those faces too, so the slave gives way less than the
point's problem assumes (a striker's corner sank 2.6 % of a cell within 15 steps; with the
passes on top 0.15 %). Why the average first: in the bulk each pass alone pushes the faces of
the other side unevenly (by how the grids interleave), and the passes on top only add pushes,
so starting from one pass alone would keep its unevenness as extra push (a rebound 6.0e-3 m/s
too fast on 150 against 200 cells; from the average within 7e-4 m/s, as before).
"""

from __future__ import annotations

import numpy as np

from ..bodies import GridBody
from ..contact.body_contact import body_contact_pass_coulomb, body_contact_pass_frictionless
from ..contact.mapped_body_contact import mapped_body_contact_pass_coulomb, mapped_body_contact_pass_frictionless
from ..kernels.boundary import face_state, traction_field_side
from ..kernels.mapped_boundary import mapped_face_state, mapped_traction_field_side
from ..scenario.checks import OVERLAP_TOLERANCE_CELLS
from ..scenario.models import Solver
from .base import CONTACT_FIELDS, ContactPoints, ContactStage
from .friction import CoulombFriction
from .registry import stage_kind
from .targets import ContactTarget, Target

# Alternations of the two passes at most per step (measured: the penetration left near a corner
# falls about 3x per alternation; configs/striker.toml takes 4-7 passes a step, mean 6).
MAX_SWEEPS = 8


class _Side:
    """Per-side arrays of the contact: deformed points, accumulated tractions, pass outputs."""

    def __init__(self, body: GridBody, side: str):
        self.body = body
        self.name = side
        self.side = body.sides[side]
        n = self.side.x.shape[0]
        self.n = n
        self.u_face = np.zeros((2, n))
        self.x = np.zeros(n)
        self.y = np.zeros(n)
        self.t_own = np.zeros((2, n))  # traction from the pass where this side is master
        self.t_other = np.zeros((2, n))  # traction from the pass where it is slave
        self.traction = np.zeros((2, n))
        # pressure, shear, gap, slip velocity, initial overlap (the kernel's rows; the last is set
        # by the first step: NaN until then)
        self.out = np.zeros((5, n))
        self.out[4] = np.nan
        self.overlap0 = self.out[4]
        self.points = ContactPoints(self.side.x.copy(), self.side.y.copy(), *self.out[:4],
                                    np.zeros(n, dtype=np.int8), np.zeros(n, dtype=np.int32))
        self.n_hat = np.zeros((2, n))
        self.dual = np.zeros((4, n))
        self.axis = 0 if side in ("bottom", "top") else 1
        self.half_spacing = 0.5 * (body.dx if self.axis == 0 else body.dy)
        m = body.material
        self.z1, self.z2 = m.z1, m.z2
        self.constants = np.array([*self.side.normal, m.z1, m.z2, self.side.face_area])
        # the passes after the first: the face traction less what is applied so far, and their
        # per-point outputs (the output keeps each side's first pass as master)
        self.t0_applied = np.zeros((2, n))
        self.more_out = np.zeros((5, n))
        self.more_state = np.zeros(n, dtype=np.int8)
        self.more_iterations = np.zeros(n, dtype=np.int32)
        self.more_n_hat = np.zeros((2, n))
        self.more_dual = np.zeros((4, n))
        self.t_before = np.zeros((2, n))  # t_own before a pass on top, to see what it added

    def offset(self) -> None:
        """The face traction as the passes so far left it: ``t0 - t_own - t_other``."""
        np.subtract(self.side.face_state_traction, self.t_own, out=self.t0_applied)
        self.t0_applied -= self.t_other

    def prepare(self) -> None:
        s = self.side
        face_state(self.body.q, s.code, s.face_state_velocity, s.face_state_traction)
        np.add(s.x, self.u_face[0], out=self.x)
        np.add(s.y, self.u_face[1], out=self.y)
        self.t_own[...] = 0.0
        self.t_other[...] = 0.0

    def finish(self, dt: float) -> None:
        """The summed traction applied: the face velocity through the boundary contract, the
        contact points moved by it."""
        np.add(self.t_own, self.t_other, out=self.traction)
        side = self.side
        traction_field_side(side.face_state_velocity, side.face_state_traction, side.normal[0], side.normal[1],
                            self.z1, self.z2, self.traction, side.velocity, side.traction)
        self.u_face += dt * side.velocity

    def force(self) -> tuple[float, float]:
        """The force of the applied traction on the body, N per unit depth."""
        area = self.side.face_area
        return float(self.traction[0].sum()) * area, float(self.traction[1].sum()) * area


class _FacedSide(_Side):
    """A side with a normal and a length per face, for a pair with a mapped body (a rectangle's
    side in such a pair repeats its one normal): the arrays of
    :mod:`simcontact.contact.mapped_body_contact`."""

    def __init__(self, body: GridBody, side: str):
        super().__init__(body, side)
        s = self.side
        n = self.n
        if body.mapped:
            normals, lengths = s.normals, s.lengths
        else:
            normals, lengths = np.repeat(np.array(s.normal, dtype=float)[:, None], n, axis=1), np.full(n, s.face_area)
        self.normals = np.ascontiguousarray(normals)
        self.lengths = np.ascontiguousarray(lengths)
        self.geometry = np.ascontiguousarray(np.vstack([self.normals, self.lengths[None]]))
        self.pos = np.zeros((2, n))  # deformed face centres, m (x and y are its rows)
        self.x, self.y = self.pos[0], self.pos[1]
        # the undeformed tangents at the first and last faces, pointing away from the side
        ends = []
        for k, inner in ((0, 1), (n - 1, n - 2)):
            tx, ty = -self.normals[1, k], self.normals[0, k]
            if n > 1 and tx * (s.x[k] - s.x[inner]) + ty * (s.y[k] - s.y[inner]) < 0.0:
                tx, ty = -tx, -ty
            ends += [tx, ty]
        self.constants = np.array([self.z1, self.z2, *ends])

    def prepare(self) -> None:
        s = self.side
        mapped_face_state(self.body.q, s.code, self.normals, s.face_state_velocity, s.face_state_traction)
        np.add(s.x, self.u_face[0], out=self.x)
        np.add(s.y, self.u_face[1], out=self.y)
        self.t_own[...] = 0.0
        self.t_other[...] = 0.0

    def finish(self, dt: float) -> None:
        np.add(self.t_own, self.t_other, out=self.traction)
        side = self.side
        mapped_traction_field_side(side.face_state_velocity, side.face_state_traction, self.normals, self.lengths,
                                   self.z1, self.z2, self.traction, side.velocity, side.traction)
        self.u_face += dt * side.velocity

    def force(self) -> tuple[float, float]:
        return float(self.traction[0] @ self.lengths), float(self.traction[1] @ self.lengths)


@stage_kind("body_contact", "two-body contact", section="contact", rank=0, fields=CONTACT_FIELDS)
class BodyContact(ContactStage):
    """Contact of a side of body a against a side of body b; its points are body a's."""

    @staticmethod
    def needs(s):
        def faces(c):  # a pair with a mapped body takes each face's own normal and length
            mapped = [n for n in (c.body, c.other_body) if s.bodies[n].kind == "mapped"]
            return f"; per-face normals (mapped: bodies.{', bodies.'.join(mapped)})" if mapped else ""

        return [(ContactTarget(name), f"contacts.{name} puts bodies.{c.body} side {c.side} against "
                 f"bodies.{c.other_body} side {c.other_side}; problem (2.1) with m = 2d, closest-point pairing, "
                 "two passes averaged, passes on top where points stay sunk" + faces(c))
                for name, c in s.contacts.items() if c.is_two_body]

    @staticmethod
    def build(sim, entry):
        c = sim.scenario.contacts[entry.target.contact]
        a, b = sim.bodies[c.body], sim.bodies[c.other_body]
        cls = MappedBodyContact if a.mapped or b.mapped else BodyContact
        return cls(entry.target, a, c.side, b, c.other_side, sim.built("coulomb_friction", entry.target),
                   sim.scenario.solver)

    _side_class = _Side

    def __init__(self, target: Target, body_a: GridBody, side_a: str, body_b: GridBody, side_b: str,
                 friction: CoulombFriction | None, solver: Solver):
        super().__init__(target, side_a)
        self.a = self._side_class(body_a, side_a)
        self.b = self._side_class(body_b, side_b)
        self.points = self.a.points  # the output is body a's points
        self.friction = friction
        # without friction the kernel holds the projection P_K only: no Uzawa code at all
        self._kernel = self._kernels[friction is not None]
        self.f = 0.0 if friction is None else friction.coefficient
        self.eps = solver.contact_tolerance
        self.tau = 0.0 if solver.uzawa_tau == "auto" else float(solver.uzawa_tau)
        self.max_outer = solver.max_outer_iterations
        self.max_inner = solver.max_inner_iterations
        self.diagonal = solver.diagonal_sequence
        self._scratch = np.zeros((16, 4))
        self._work = np.zeros((8, 4))
        self.work = {"friction_work": 0.0}
        self._first = True
        # the passes on top push only points sunk deeper than this, m: the touching tolerance
        # of the validation (1e-3 of the smaller cell). Pushing every point would add the bulk's
        # uneven pushes one-sidedly (a rebound 6.6e-3 m/s too fast on 150 against 200 cells,
        # where the average alone is within 7e-4 m/s and sinks 1.4e-4 of a cell).
        self.allowance = OVERLAP_TOLERANCE_CELLS * min(body_a.min_spacing, body_b.min_spacing)

    #: the pass kernels, frictionless and with Coulomb friction
    _kernels = (body_contact_pass_frictionless, body_contact_pass_coulomb)

    @property
    def external_force(self) -> np.ndarray:
        """Zero: the two bodies' forces on each other cancel in the total on the bodies."""
        return np.zeros(2)

    def _pass(self, master: _Side, slave: _Side, dt, first: bool, on_top: bool):
        """One pass, ``master``'s points against ``slave``'s surface, ``on_top`` of the tractions
        the passes before it applied; a master's ``first`` pass writes its outputs."""
        ms, ss = master.side, slave.side
        if on_top:
            master.offset()
            slave.offset()
            t0m, t0s = master.t0_applied, slave.t0_applied
        else:
            t0m, t0s = ms.face_state_traction, ss.face_state_traction
        if first:
            out, state, iterations, n_hat, dual = (master.out, master.points.state, master.points.iterations, master.n_hat,
                                                   master.dual)
        else:
            # the passes on top leave alone what is within the allowance (see apply)
            np.subtract(master.overlap0, self.allowance, out=master.more_out[4])
            out, state, iterations, n_hat = master.more_out, master.more_state, master.more_iterations, master.more_n_hat
            dual = master.more_dual
            dual[...] = 0.0
        return self._run_kernel(master, slave, t0m, t0s, dt, out, state, iterations, n_hat, dual)

    def _run_kernel(self, master: _Side, slave: _Side, t0m, t0s, dt, out, state, iterations, n_hat, dual):
        """The pass kernel on the two sides' arrays (the rectangles': one normal per side)."""
        ms, ss = master.side, slave.side
        return self._kernel(
            master.x, master.y, ms.face_state_velocity, t0m, master.constants,
            slave.x, slave.y, ss.face_state_velocity, t0s, slave.constants,
            master.axis, slave.half_spacing, dt, self.f, self.eps, self.tau, self.max_outer, self.max_inner,
            self.diagonal, master.t_own, slave.t_other, out, state, iterations, n_hat,
            dual, self._scratch, self._work)

    def apply(self, t: float, dt: float) -> None:
        a, b = self.a, self.b
        a.prepare()
        b.prepare()
        fp_a, fx, fy, it_a, bad_a = self._pass(a, b, dt, True, False)
        fp_b, _, _, it_b, bad_b = self._pass(b, a, dt, True, False)
        if self._first:
            # points that had no partner in the first step started with no overlap
            for s in (a, b):
                np.nan_to_num(s.overlap0, copy=False, nan=0.0)
        # the average of the two passes applied (accurate in the bulk, where the passes differ
        # by how the grids interleave), then passes on top of it add the pushes that points
        # still need (at the ends of the contact); stop when a pass of each side in turn changed
        # no face velocity by more than would move a point by the allowance in this step
        # (|dT| / Z2 <= allowance / dt, the softer side's Z2): a point the last passes left
        # sunk is then within twice the allowance
        for s in (a, b):
            s.t_own *= 0.5
            s.t_other *= 0.5
        friction_power = 0.5 * (fp_a + fp_b)
        max_it = max(it_a, it_b)
        bad = bad_a + bad_b
        tol = min(a.z2, b.z2) * self.allowance / dt
        settled = 0
        for k in range(2 * MAX_SWEEPS):
            master, slave = (a, b) if k % 2 == 0 else (b, a)
            np.copyto(master.t_before, master.t_own)
            fp, _, _, it, nbad = self._pass(master, slave, dt, False, True)
            friction_power += fp
            max_it = max(max_it, it)
            bad += nbad
            np.subtract(master.t_own, master.t_before, out=master.t_before)
            settled = settled + 1 if float(np.abs(master.t_before).max()) <= tol else 0
            if settled == 2:
                break
        self._first = False
        for s in (a, b):
            s.finish(dt)
        # Output: body a's points as solved in the pass where a is master (an exact solution of
        # (2.1), so it obeys the Coulomb law); the applied traction is the average of both passes
        # plus the pushes of the passes on top, which differs only where the two surfaces'
        # normals differ (edges) and at the ends of the contact.
        self.force[0], self.force[1] = a.force()
        self.work["friction_work"] += friction_power * dt
        self.max_iterations = max(self.max_iterations, max_it)
        self.unconverged += bad
        if self.friction is not None:
            self.total_iterations += int(a.points.iterations.sum()) + int(b.points.iterations.sum())


class MappedBodyContact(BodyContact):
    """Two-body contact where one body or both are mapped: every face with its own normal and
    length (:mod:`simcontact.contact.mapped_body_contact`), the points and the slave's surface
    the deformed face centres; the passes and their averaging as for two rectangles."""

    _side_class = _FacedSide
    _kernels = (mapped_body_contact_pass_frictionless, mapped_body_contact_pass_coulomb)

    def _run_kernel(self, master: _FacedSide, slave: _FacedSide, t0m, t0s, dt, out, state, iterations, n_hat, dual):
        return self._kernel(
            master.pos, master.side.face_state_velocity, t0m, master.geometry, master.constants,
            slave.pos, slave.side.face_state_velocity, t0s, slave.geometry, slave.constants,
            dt, self.f, self.eps, self.tau, self.max_outer, self.max_inner, self.diagonal,
            master.t_own, slave.t_other, out, state, iterations, n_hat, dual, self._scratch, self._work)
