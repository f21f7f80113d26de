"""The run's watchdog: a state that explodes, or gains energy, never ends as ``completed``.

**Every step** (:meth:`Watchdog.each_step`) the energy balance below is checked, so that an
energy spike the schemes dissipate again within a few steps (a faulty two-body pairing once
gained 28 % in one step, gone before the next look 16 steps later) fails the run at the step it
appears, naming the body that gained and where. What the balance takes as a body's energy:

* a body the first-order march advances (:class:`.stages.march.FirstOrderMarch`, with no stage
  after it in the step changing the body's state, and in no two-body contact): its energy at
  the last full check plus the work the tractions did on it through its sides since
  (:func:`..kernels.diagnostics.boundary_power` over the face velocities and tractions the
  sweeps used), less the plastic work booked since.
  That is an upper bound of its energy: a first-order Godunov sweep at CFL <= 1 is the cell
  average of exact solutions, so no cell gains more than what flows through its faces (Jensen:
  the energy is convex), and the radial return removes at least the work it books
  (docs/output.md). It costs a pass over the sides only; a fault that brings energy in through
  a side (a contact's) shows in the step it does, naming the side and the face;
* any other body (second order, unsplit, mapped, 1D, plasticity with hardening, two-body
  contact): its energy, in one vectorised pass (:func:`..kernels.diagnostics.energy_sum`).
  Those updates are not cell averages of exact solutions (a limiter can raise the energy:
  docs/accuracy.md), a later stage changes the state, or the faces' work does not cancel
  between two bodies.

**Every** :data:`WATCH_EVERY` **steps** and at every output time, in one pass over each body
(:func:`..kernels.diagnostics.watch_sums`), the full check ends the run with
:class:`RunFailure` naming the quantity, step, time, body and cell when

* a value of the state is NaN or infinite;
* a speed exceeds the *velocity limit* ``c1_max + 10 V_load``, where ``c1_max`` is the largest
  P-wave speed of the scene and ``V_load`` the largest speed its loads impose (initial
  velocities and waves, prescribed velocities, die translation plus rotation at the farthest
  body point — a motion table's largest rates, a die with mass its initial speed plus what its
  applied force and the bodies' whole initial kinetic energy could give it — prescribed
  tractions divided by the shear impedance). A particle speed above the
  wave speed is a strain above 1: far outside small strain, and in practice only reached by an
  unstable update;
* energy appears from nowhere: kinetic + strain energy (of the bodies, and the kinetic energy
  of the dies with mass) + plastic and friction dissipation exceeds the initial energy plus the
  work of loads, moving dies and the forces applied to dies with mass by more than
  :data:`ENERGY_TOLERANCE` of the larger of the two. The schemes dissipate energy (the test
  scenes keep this balance to 1e-9); an unstable update grows it exponentially, so a 1e-3
  margin costs a few steps of detection and never flags a sound run. Each full check starts
  the marched bodies' bounds again from their energy.
"""

from __future__ import annotations

import math

import numpy as np

from .geometry.die_motion import TableMotion
from .geometry.rigid_die import rotation_centre
from .kernels.diagnostics import boundary_power, fastest_cell, first_nonfinite
from .scenario.models import Block, Scenario
from .stages.march import FirstOrderMarch
from .stages.targets import BodyTarget
from .state import NAMES, S11, S12, S22, S33, V1, V2

#: Steps between two checks (the run also checks at every output time and at its end).
WATCH_EVERY = 16
#: Allowed excess of (energy + dissipation) over (initial energy + external work), relative.
ENERGY_TOLERANCE = 1e-3
#: The velocity limit is the largest P-wave speed plus this multiple of the largest load speed.
LOAD_SPEED_MULTIPLE = 10.0
#: A cell this many cells or fewer from a side is "next to" it in the failure message.
NEXT_TO_SIDE_CELLS = 2


class RunFailure(RuntimeError):
    """The state is no longer a solution: the run stops with ``status = failed``."""


def load_speed(s: Scenario) -> float:
    """The largest speed (m/s) the scenario's loads impose: see the module docstring."""
    speeds = [0.0]
    extent = 0.0  # largest distance from the origin to a body corner, for die rotations
    z2_min = min(m.z2 for m in s.materials.values())
    for b in s.bodies.values():
        speeds.append(math.hypot(*b.initial_velocity))
        if b.initial_wave is not None:
            speeds.append(abs(b.initial_wave.amplitude))
        for cond in b.sides.values():
            if cond.kind == "velocity":
                speeds.append(math.hypot(*cond.velocity))
            elif cond.kind == "traction":
                speeds.append(math.hypot(*cond.traction) / z2_min)
            elif cond.kind == "pressure":
                speeds.append(max(abs(v) for v in cond.pressure.values) / z2_min)
            elif cond.kind == "traction_table":
                speeds.append(max(math.hypot(*v) for v in cond.traction.values) / z2_min)
        if b.kind == "mapped":
            from .geometry.mapped_grids import mapped_nodes

            X, Y = mapped_nodes(b)
            extent = max(extent, float(np.hypot(X, Y).max()))
        elif isinstance(b, Block):
            x0, y0 = b.origin
            for x in (x0, x0 + b.width):
                for y in (y0, y0 + b.height):
                    extent = max(extent, math.hypot(x, y))
        else:
            extent = max(extent, abs(b.position), abs(b.position + b.thickness))
    kinetic = sum(0.5 * s.materials[b.material].density * _size(b) * (b.initial_velocity[0] ** 2
                                                                       + b.initial_velocity[1] ** 2)
                  for b in s.bodies.values())
    for d in s.dies.values():
        m = d.motion
        centre = rotation_centre(d)
        arm = extent + math.hypot(*centre)
        rb = d.rigid_body
        if rb is not None:
            # the contacts can give the die at most all the bodies' initial kinetic energy
            gained = math.sqrt(2.0 * kinetic / rb.mass) + math.hypot(*rb.force) * s.end_time / rb.mass
            spin = abs(rb.initial_angular_velocity) + (
                math.sqrt(2.0 * kinetic / rb.moment_of_inertia) if rb.moment_of_inertia else 0.0)
            speeds.append(math.hypot(*rb.initial_velocity) + gained + spin * arm)
        elif m.table is not None:
            speeds.append(TableMotion(*centre, m.table).max_speed(arm))
        else:
            speeds.append(math.hypot(*m.velocity) + abs(m.angular_velocity) * arm)
    return max(speeds)


def _size(b) -> float:
    """A body's length (1D, m: per unit area) or area (2D, m^2: per unit depth)."""
    if b.kind == "mapped":  # the area its boundary encloses
        from shapely.geometry import Polygon

        from .geometry.mapped_grids import boundary_ring, mapped_nodes

        return float(Polygon(boundary_ring(*mapped_nodes(b))).area)
    return b.width * b.height if isinstance(b, Block) else b.thickness


class Watchdog:
    """Ends a run whose state is not finite, runs away, or gains energy (see the module)."""

    def __init__(self, sim, scenario: Scenario):
        self.sim = sim
        self.scenario = scenario
        c1_max = max(b.material.c1 for b in sim.bodies.values())
        self.velocity_limit = c1_max + LOAD_SPEED_MULTIPLE * load_speed(scenario)
        self._v2_limit = self.velocity_limit ** 2
        self._fresh: dict[str, float] = {}  # each body's energy at the last full check, J
        self.initial_energy = self._energy_and_check()
        self._checked_step = sim.step
        # the bodies whose every-step energy is bounded by the work through their sides: those
        # the first-order march advances, when no later stage of the step changes their state
        # and no two-body contact touches them (the non-matching faces of two bodies exchange
        # tractions whose work does not cancel face by face: up to 3.4e-4 of the energy in 16
        # steps on the striker at half resolution, dissipated by the scheme; their own energy
        # is summed instead). A body with a normal and a weight per face (mapped, moving, or of
        # revolution: the hoop terms act inside its cells, and its faces are rings) is summed too.
        not_bounded = {st.target.body for st in sim.post if isinstance(st.target, BodyTarget)}
        not_bounded |= {name for name, b in sim.bodies.items() if getattr(b, "per_face", False)}
        not_bounded |= {body for c in scenario.contacts.values() if c.is_two_body for body in (c.body, c.other_body)}
        self._marches = {st.target.body: st for st in sim.sweeps
                         if isinstance(st, FirstOrderMarch) and st.target.body not in not_bounded}
        self._faces = {name: _side_arrays(sim.bodies[name]) for name in self._marches}
        self._passes = tuple((name, b) for name, b in sim.bodies.items() if name not in self._marches)
        self._booking = tuple(st for st in sim.stages if st.work)  # the stages that book energy terms
        self._t = sim.t
        self._entered: dict[str, float] = {}  # a marched body's E + plastic work, bounded (J)
        self._reset_bounds()
        self._energy = dict(self._fresh)  # each body's every-step energy (or bound) after the last step

    def _reset_bounds(self) -> None:
        """Start the marched bodies' bounds again from their energy at this full check."""
        for name, march in self._marches.items():
            self._entered[name] = self._fresh[name] + march.work.get("plastic_work", 0.0)

    def each_step(self, sim=None) -> None:
        """The energy balance after this step (the cheap check of every step, see the module)."""
        sim = self.sim
        dt = sim.t - self._t
        self._t = sim.t
        energies = {}
        for name, b in self._passes:
            energies[name] = b.energy()
        for name, march in self._marches.items():
            velocities, tractions, areas = self._faces[name]
            self._entered[name] += boundary_power(velocities, tractions, areas) * dt
            energies[name] = self._entered[name] - march.work.get("plastic_work", 0.0)
        total = sum(energies.values())
        for d in sim.rigid_dies.values():
            total += d.kinetic_energy
        external = dissipated = 0.0
        for st in self._booking:
            w = st.work
            external += w.get("external_work", 0.0)
            dissipated += w.get("plastic_work", 0.0) + w.get("friction_work", 0.0)
        budget = self.initial_energy + external
        scale = max(abs(self.initial_energy), abs(budget))
        previous, self._energy = self._energy, energies
        if not total + dissipated <= budget + ENERGY_TOLERANCE * scale:  # NaN too
            if not math.isfinite(total):
                self._checked_step = -1
                self()  # the full check names the non-finite value or the runaway cell
            raise RunFailure(self._energy_message(total + dissipated, budget, scale, energies, previous, dt))

    def __call__(self, sim=None) -> None:
        sim = self.sim
        if sim.step == self._checked_step:  # once a step, however many writers ask
            return
        self._checked_step = sim.step
        energy = self._energy_and_check()
        budget = self.initial_energy + sim.work("external_work")
        total = energy + sim.work("plastic_work") + sim.work("friction_work")
        scale = max(abs(self.initial_energy), abs(budget))
        if total > budget + ENERGY_TOLERANCE * scale:
            raise RunFailure(self._energy_message(total, budget, scale, None, None, 0.0))
        self._reset_bounds()
        self._energy.update({name: self._fresh[name] for name in self._marches})

    def _energy_message(self, total: float, budget: float, scale: float, energies, previous, dt: float) -> str:
        sim = self.sim
        excess = (total - budget) / scale if scale > 0 else math.inf
        text = (f"energy from nowhere at step {sim.step}, t = {sim.t:.6g} s: kinetic + strain energy + "
                f"dissipation = {total:.6g} J exceeds initial energy + external work = {budget:.6g} J "
                f"by {excess:.3g} of it (allowed {ENERGY_TOLERANCE:g})")
        if energies is not None:  # the every-step check: which body gained in this step, and where
            name = max(energies, key=lambda n: energies[n] - previous[n])
            gain = energies[name] - previous[name]
            text += (f"; in this step body {name} gained {gain:.6g} J "
                     f"({gain / scale if scale > 0 else math.inf:.3g} of it)")
            text += f", {self._entry(name, dt)}" if name in self._marches else f", {self._peak(name)}"
            text += ": the update created energy"
        else:
            text += f"; {self._peak(max(sim.bodies, key=lambda n: sim.bodies[n].energy()))}: the update is unstable"
        if sim.rigid_dies:
            text += ("; a die with mass gains about a/2 of the energy it exchanges, a = the mass of the cells "
                     "it touches / its mass (docs/die-motion.md): a die that light needs a finer grid or more mass")
        return text

    def _entry(self, name: str, dt: float) -> str:
        """Where the work of the tractions brought energy into a marched body in this step: the
        side with the most, and its face with the most."""
        b = self.sim.bodies[name]
        work = {}
        for side, s in b.sides.items():
            work[side] = (s.traction[0] * s.velocity[0] + s.traction[1] * s.velocity[1]) * s.face_area * dt
        side = max(work, key=lambda k: float(work[k].sum()))
        face = int(np.argmax(work[side]))
        s = b.sides[side]
        return (f"{float(work[side].sum()):.6g} J of it through side {side}{self._contact_on(name, side)}, "
                f"most at its face {face} (x = {float(s.x[face]):.6g} m, y = {float(s.y[face]):.6g} m: "
                f"{float(work[side][face]):.6g} J)")

    def _contact_on(self, name: str, side: str) -> str:
        contacts = [c for c, spec in self.scenario.contacts.items()
                    if (spec.body, spec.side) == (name, side) or (spec.other_body, spec.other_side) == (name, side)]
        return f" (contacts.{contacts[0]})" if contacts else ""

    def _peak(self, name: str) -> str:
        """Where body ``name``'s energy density (J/m^3) peaks, and the side (contact) it is next to."""
        b = self.sim.bodies[name]
        m = b.material
        q = b.flat
        tr = q[S11] + q[S22] + q[S33]
        density = (0.5 * m.density * (q[V1] ** 2 + q[V2] ** 2)
                   + (q[S11] ** 2 + q[S22] ** 2 + q[S33] ** 2 + 2.0 * q[S12] ** 2
                      - m.lam / (3.0 * m.lam + 2.0 * m.mu) * tr ** 2) / (4.0 * m.mu))
        cell = int(np.argmax(np.where(np.isfinite(density), density, np.inf)))
        j, i = divmod(cell, b.nx)
        text = f"its energy density peaks at {_where(b, cell)} ({float(density[cell]):.6g} J/m^3)"
        distance = {"left": i, "right": b.nx - 1 - i}
        if b.dimension == 2:
            distance.update(bottom=j, top=b.ny - 1 - j)
        side = min(distance, key=distance.get)
        if distance[side] <= NEXT_TO_SIDE_CELLS:
            text += f", next to side {side}{self._contact_on(name, side)}"
        return text

    def _energy_and_check(self) -> float:
        """Kinetic + strain energy of all bodies (J); raise on a non-finite or runaway state."""
        sim = self.sim
        total = 0.0
        for name, b in sim.bodies.items():
            kinetic, strain, v2_max = b.energy_sums()
            if not math.isfinite(kinetic + strain):
                comp, cell = first_nonfinite(b.flat)
                if comp < 0:  # finite values whose energy overflows: the speed tells where
                    raise RunFailure(self._runaway(name, b, int(fastest_cell(b.flat))))
                raise RunFailure(f"non-finite {NAMES[comp]} at step {sim.step}, t = {sim.t:.6g} s, "
                                 f"body {name}, {_where(b, int(cell))}")
            if v2_max > self._v2_limit:
                raise RunFailure(self._runaway(name, b, int(fastest_cell(b.flat))))
            self._fresh[name] = kinetic + strain
            total += kinetic + strain
        for name, d in sim.rigid_dies.items():
            e = d.kinetic_energy
            if not math.isfinite(e):
                raise RunFailure(f"non-finite velocity of dies.{name} (a die with mass) at step {sim.step}, "
                                 f"t = {sim.t:.6g} s: the update is unstable")
            total += e
        return total

    def _runaway(self, name: str, b, cell: int) -> str:
        speed = float(np.hypot(b.flat[V1, cell], b.flat[V2, cell]))
        return (f"runaway velocity at step {self.sim.step}, t = {self.sim.t:.6g} s, body {name}, "
                f"{_where(b, cell)}: |v| = {speed:.6g} m/s exceeds the limit {self.velocity_limit:.6g} m/s "
                f"(largest wave speed + {LOAD_SPEED_MULTIPLE:g} x the largest load speed): the update is unstable")


def _side_arrays(b) -> tuple:
    """A body's sides as :func:`..kernels.diagnostics.boundary_power` takes them (the arrays
    the boundary stages write in place, so taken once)."""
    sides = list(b.sides.values())
    return (tuple(s.velocity for s in sides), tuple(s.traction for s in sides),
            np.array([s.face_area for s in sides]))


def _where(b, cell: int) -> str:
    j, i = divmod(cell, b.nx)
    return f"cell {i}" if b.dimension == 1 else f"cell (x={i}, y={j})"
