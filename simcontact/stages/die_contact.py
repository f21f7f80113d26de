"""Rigid-die contact stage: one body side against one die, frictionless or with Coulomb friction."""

from __future__ import annotations

import numpy as np

from ..bodies import GridBody
from ..contact.die_contact import die_contact_coulomb, die_contact_frictionless
from ..contact.die_subcell import die_subcell_coulomb, die_subcell_frictionless
from ..kernels.boundary_subcell import initial_ghost
from ..geometry.rigid_die import RigidDie
from ..scenario.models import Scenario, Solver
from ..scenario.reconstruction import uses_thinc_bvd
from .base import CONTACT_FIELDS, ContactPoints, ContactStage
from .friction import CoulombFriction
from .registry import stage_kind
from .targets import ContactTarget, DieTarget, Target


def subcell_release(s: Scenario, body: str) -> bool:
    """Whether the body's die contacts resolve the release inside the boundary cell
    (contact/die_subcell.py): where it runs the THINC-BVD reconstruction, whose flux-consistent
    side faces take the step means."""
    return uses_thinc_bvd(s, body)


@stage_kind("die_contact", "rigid-die contact", section="contact", rank=0, fields=CONTACT_FIELDS)
class DieContact(ContactStage):
    """Solves problem (2.1) at every point of the side, then moves the contact points.

    The gap uses the deformed position ``x + u`` at ``t - dt`` (the start of the step), as
    in the paper's constraint (1.3). With ``friction is None`` the frictionless kernel is used
    and no friction code runs.
    """

    @staticmethod
    def needs(s):
        out = []
        for name, c in s.contacts.items():
            if c.is_two_body:
                continue
            die = s.dies[c.die]
            how = ("with mass" if die.rigid_body is not None else "moving by motion.table"
                   if die.motion.table is not None else "moving" if die.motion.moving else "fixed")
            # profile and level-set dies say which mapping pi (kernel) they are built with
            mapping = getattr(die, "mapping", None)
            shown = "" if mapping is None else f", pi: {mapping.kind.replace('_', ' ')}"
            solve = "problem (2.1) per boundary point"
            if subcell_release(s, c.body):
                solve = ("problem (2.1) per boundary point and sub-interval of the step: sub-cell release "
                         f"(THINC-BVD on bodies.{c.body})")
            out.append((ContactTarget(name), f"contacts.{name} puts bodies.{c.body} side {c.side} against "
                        f"dies.{c.die} ({die.kind}{shown}, {how}); {solve}"))
        return out

    @staticmethod
    def build(sim, entry):
        s = sim.scenario
        c = s.contacts[entry.target.contact]
        # a die with mass moves by its own state, which every contact against it shares
        dynamics = sim.built("die_dynamics", DieTarget(c.die))
        die = RigidDie(s.dies[c.die], facing_side=c.side, motion=dynamics)
        body = sim.bodies[c.body]
        kind = (MovingDieContact if body.moving else AxisymmetricDieContact if body.axisymmetric
                else MappedDieContact if body.mapped else DieContact)
        stage = kind(entry.target, body, c.side, die, sim.built("coulomb_friction", entry.target), s.solver,
                     subcell=subcell_release(s, c.body))
        if dynamics is not None:
            dynamics.attach(stage)
        return stage

    def __init__(self, target: Target, body: GridBody, side: str, die: RigidDie,
                 friction: CoulombFriction | None, solver: Solver, subcell: bool = False):
        super().__init__(target, side)
        self.body = body
        self.side_name = side
        self.side = body.sides[side]
        self.die = die
        self.friction = friction
        m = body.material
        self.z1, self.z2 = m.z1, m.z2
        n = self.side.x.shape[0]
        self.points = ContactPoints.zeros(self.side.x.copy(), self.side.y.copy())
        self.u_face = np.zeros((2, n))  # displacement of the contact points, m
        self.n_hat = np.zeros((2, n))
        self.v_die = np.zeros((2, n))
        self._x = np.zeros(n)
        self._y = np.zeros(n)
        self.work = {"friction_work": 0.0, "external_work": 0.0}
        self.last_die_work = 0.0  # the die's work on the body in the last step, J/m^2 (1D) or J/m
        # without friction the kernel holds the projection P_K only: no Uzawa code at all
        self._kernel = die_contact_frictionless if friction is None else die_contact_coulomb
        self.f = 0.0 if friction is None else friction.coefficient
        self._dual = np.zeros((2, n))
        # the gap at t = 0 where negative, m: an overlap the validation accepted counts as
        # touching (the kernel keeps each gap >= this instead of pushing the overlap out)
        gap0 = np.zeros(n)
        die.gaps(self.side.x, self.side.y, 0.0, gap0, np.zeros((2, n)), np.zeros((2, n)))
        self._overlap0 = np.minimum(gap0, 0.0)
        self.eps = solver.contact_tolerance
        self.tau = 0.0 if solver.uzawa_tau == "auto" else float(solver.uzawa_tau)
        self.max_outer = solver.max_outer_iterations
        self.max_inner = solver.max_inner_iterations
        self.diagonal = solver.diagonal_sequence
        # the sub-cell release: the incoming invariants the face saw in the last step
        self.subcell = subcell
        if self.subcell:
            self._kernel = die_subcell_frictionless if friction is None else die_subcell_coulomb
            self._ghost = np.zeros((2, n))
            initial_ghost(body.q, self.side.code, self.side.normal[0], self.side.normal[1], self.z1, self.z2,
                          self._ghost)
            self._normal_spacing = body.dx if side in ("left", "right") else body.dy

    @property
    def contact_x(self) -> np.ndarray:
        """x (m) of the deformed contact points at the start of the last step (where the gaps
        were taken from)."""
        return self._x

    @property
    def contact_y(self) -> np.ndarray:
        return self._y

    def apply(self, t: float, dt: float) -> None:
        s = self.side
        np.add(s.x, self.u_face[0], out=self._x)
        np.add(s.y, self.u_face[1], out=self._y)
        p = self.points
        self.die.gaps(self._x, self._y, t, p.gap, self.n_hat, self.v_die, dt)
        # the kernel reads the face state from q and moves the contact points (u_face += dt w)
        if self.subcell:
            r = dt / (self._normal_spacing * self.body.material.density)
            res = self._kernel(self.body.q, s.code, s.face_state_velocity, s.face_state_traction,
                               s.normal[0], s.normal[1], self.z1, self.z2, (self.z1 * r, self.z2 * r), self._ghost,
                               p.gap, self._overlap0, self.n_hat, self.v_die, dt, self.f, self.eps, self.tau,
                               self.max_outer, self.max_inner, self.diagonal, s.velocity, s.traction, p.pressure,
                               p.shear, p.slip, p.state, p.iterations, self._dual, self.u_face)
        else:
            res = self._kernel(self.body.q, s.code, s.face_state_velocity, s.face_state_traction,
                               s.normal[0], s.normal[1], self.z1, self.z2, p.gap, self._overlap0, self.n_hat,
                               self.v_die, dt, self.f, self.eps, self.tau, self.max_outer, self.max_inner,
                               self.diagonal, s.velocity, s.traction, p.pressure, p.shear, p.slip,
                               p.state, p.iterations, self._dual, self.u_face)
        die_power, friction_power, fx, fy, max_it, unconverged, iterations = res
        area = s.face_area
        self.last_die_work = die_power * area * dt
        self.work["external_work"] += self.last_die_work
        self.work["friction_work"] += friction_power * area * dt
        self.force[0], self.force[1] = fx * area, fy * area
        self.max_iterations = max(self.max_iterations, max_it)
        self.unconverged += unconverged
        self.total_iterations += iterations


class MappedDieContact(DieContact):
    """Die contact on a side of a mapped body: each face with its own normal and length
    (:mod:`simcontact.contact.mapped_die_contact`); the gap from the displaced face centres."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        from ..contact.mapped_die_contact import mapped_die_contact_coulomb, mapped_die_contact_frictionless

        self._kernel = mapped_die_contact_frictionless if self.friction is None else mapped_die_contact_coulomb

    def apply(self, t: float, dt: float) -> None:
        s = self.side
        np.add(s.x, self.u_face[0], out=self._x)
        np.add(s.y, self.u_face[1], out=self._y)
        self._solve(t, dt, self._x, self._y)

    def _solve(self, t: float, dt: float, x, y) -> None:
        """The contact solve of the step with the side's points at ``x``, ``y`` (m)."""
        s = self.side
        p = self.points
        self.die.gaps(x, y, t, p.gap, self.n_hat, self.v_die, dt)
        res = self._kernel(self.body.q, s.code, s.normals, s.lengths, s.face_state_velocity, s.face_state_traction,
                           self.z1, self.z2, p.gap, self._overlap0, self.n_hat, self.v_die, dt, self.f, self.eps,
                           self.tau, self.max_outer, self.max_inner, self.diagonal, s.velocity, s.traction,
                           p.pressure, p.shear, p.slip, p.state, p.iterations, self._dual, self.u_face)
        die_power, friction_power, fx, fy, max_it, unconverged, iterations = res
        self.last_die_work = die_power * dt
        self.work["external_work"] += self.last_die_work
        self.work["friction_work"] += friction_power * dt
        self.force[0], self.force[1] = fx, fy
        self.max_iterations = max(self.max_iterations, max_it)
        self.unconverged += unconverged
        self.total_iterations += iterations


class MovingDieContact(MappedDieContact):
    """Die contact on a side of a body whose grid moves (finite mode): the points are the current
    face centres, normals and lengths, which :class:`.finite.GridMotion` keeps (the faces'
    displacement is already in them)."""

    def apply(self, t: float, dt: float) -> None:
        self._solve(t, dt, self.side.x, self.side.y)


class AxisymmetricDieContact(MappedDieContact):
    """Die contact on a side of a body of revolution: the per-face kernel with each face's ring
    area 2 pi r L as its weight, so that the work is J and the force N of the whole body. The
    radial parts of the force cancel around the ring: ``force`` is (0, F_z)."""

    def apply(self, t: float, dt: float) -> None:
        super().apply(t, dt)
        self.force[0] = 0.0
