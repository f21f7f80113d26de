"""The run's watchdog: a state that explodes, or gains energy, never ends as ``completed``.

**Every step** (:meth:`Watchdog.each_step`) the energy balance below is checked: an energy
spike that the schemes dissipate again within a few steps (a faulty contact once gained 28 % in
one step, gone before the next look 16 steps later) fails the run at the step it appears,
naming the body that gained and where its energy density peaks. The energy costs little: a body
advanced by the first-order march sums it on each row while the row is in cache
(:class:`.stages.march.FirstOrderMarch`, ``end_energy``), any other body in one vectorised pass
(:func:`..kernels.diagnostics.energy_sum`); docs/output.md gives the measured cost.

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
  margin costs a few steps of detection and never flags a sound run;
* the energy a march summed differs from the state's (a stage changed the state after the
  march: the every-step check would have missed what it did).
"""

from __future__ import annotations

import math

import numpy as np

from .geometry.die_motion import TableMotion
from .geometry.rigid_die import rotation_centre
from .kernels.diagnostics import fastest_cell, first_nonfinite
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
#: Allowed difference between a march's energy and the state's, relative to the energy: the
#: same cell energies summed in another order differ by round-off (~1e-13 on 10^5 cells).
MARCH_ENERGY_TOLERANCE = 1e-9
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
        self.initial_energy = self._energy_and_check()
        self._checked_step = sim.step
        # the every-step energy of each body: its march's sum where the march is the step's last
        # change of the body's state (no post stage acts on the body), else a pass of its own
        changed_after = {st.target.body for st in sim.post if isinstance(st.target, BodyTarget)}
        self._marches = {st.target.body: st for st in sim.sweeps
                         if isinstance(st, FirstOrderMarch) and st.target.body not in changed_after}
        self._passes = tuple((name, b) for name, b in sim.bodies.items() if name not in self._marches)
        self._booking = tuple(st for st in sim.stages if st.work)  # the stages that book energy terms
        self._body_energy = {name: b.energy() for name, b in sim.bodies.items()}  # after the last step

    def each_step(self, sim=None) -> None:
        """The energy balance after this step (the cheap check of every step, see the module)."""
        sim = self.sim
        energies = {name: st.end_energy for name, st in self._marches.items()}
        for name, b in self._passes:
            energies[name] = b.energy()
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
        previous, self._body_energy = self._body_energy, energies
        if not total + dissipated <= budget + ENERGY_TOLERANCE * scale:  # NaN too
            if not math.isfinite(total):
                self._checked_step = -1
                self()  # the full check names the non-finite value or the runaway cell
            raise RunFailure(self._energy_message(total + dissipated, budget, scale, energies, previous))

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
            raise RunFailure(self._energy_message(total, budget, scale, None, None))
        if sim.step > 0:
            self._check_marches(scale)

    def _check_marches(self, scale: float) -> None:
        """Each march's energy is the state's (the every-step check relies on it)."""
        sim = self.sim
        for name, march in self._marches.items():
            kinetic, strain, _ = sim.bodies[name].energy_sums()
            if not abs(march.end_energy - (kinetic + strain)) <= MARCH_ENERGY_TOLERANCE * max(scale, kinetic + strain):
                raise RunFailure(
                    f"energy bookkeeping at step {sim.step}, t = {sim.t:.6g} s, body {name}: the state holds "
                    f"{kinetic + strain:.9g} J, its march summed {march.end_energy:.9g} J: something changed the "
                    f"state after the march, unseen by the every-step energy check")

    def _energy_message(self, total: float, budget: float, scale: float, energies, previous) -> str:
        sim = self.sim
        excess = (total - budget) / scale if scale > 0 else math.inf
        text = (f"energy from nowhere at step {sim.step}, t = {sim.t:.6g} s: kinetic + strain energy + "
                f"dissipation = {total:.6g} J exceeds initial energy + external work = {budget:.6g} J "
                f"by {excess:.3g} of it (allowed {ENERGY_TOLERANCE:g})")
        if energies is not None:  # the every-step check: which body gained in this step
            name = max(energies, key=lambda n: energies[n] - previous[n])
            text += (f"; in this step body {name} gained {energies[name] - previous[name]:.6g} J "
                     f"({(energies[name] - previous[name]) / scale if scale > 0 else math.inf:.3g} of it), "
                     f"{self._peak(name)}")
        else:
            text += f"; {self._peak(max(sim.bodies, key=lambda n: sim.bodies[n].energy()))}"
        text += ": the update is unstable" if energies is None else ": the update created energy"
        if sim.rigid_dies:
            text += ("; a die with mass gains about a/2 of the energy it exchanges, a = the mass of the cells "
                     "it touches / its mass (docs/die-motion.md): a die that light needs a finer grid or more mass")
        return text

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
            contacts = [c for c, spec in self.scenario.contacts.items()
                        if (spec.body, spec.side) == (name, side) or (spec.other_body, spec.other_side) == (name, side)]
            text += f", next to side {side}" + (f" (contacts.{contacts[0]})" if contacts else "")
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


def _where(b, cell: int) -> str:
    j, i = divmod(cell, b.nx)
    return f"cell {i}" if b.dimension == 1 else f"cell (x={i}, y={j})"
