"""Simulation: bodies + the stages of the plan + the time-step loop.

The simulation builds what the plan names: for each plan entry, its kind's builder
(:mod:`simcontact.stages.registry`). One step from ``t`` to ``t + dt``::

    around stages: before(t, dt)            # a split source's first half (axisymmetric, order 2)
    for (axes, sweep) in this step's sequence:
        boundary stages of those axes       # boundary contract: face state -> w, t
        that sweep of every body            # Godunov, fluxes from the boundary faces
    around stages: after(t, dt)             # its second half (or held back: synchronize())
    post stages                             # plastic correction, displacement

The sequence is the interior updates' (:func:`.stages.elastic.step_sequences`): 1D: x. 2D first
order (the march, :mod:`.stages.march`): x stages, the x sweep of the rows the y stages read, y
stages, one march doing the rest of x, y and (row by row) the cell stages. 2D second order: x
then y, and y then x on the next step (Strang over step pairs); unsplit: every side's stages,
one update.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bodies import GridBody
from .plan import Plan, PlanEntry
from .scenario.kinematics import is_finite
from .scenario.models import Scenario
from .state import V1, V2
from .stages import registry
from .geometry.die_motion import motion_of
from .geometry.rigid_die import rotation_centre
from .stages.base import ContactStage, Stage
from .stages.die_dynamics import DieDynamics
from .stages.targets import BodyTarget, ContactTarget, Target


@dataclass
class HistoryRow:
    step: int
    kinetic_energy: float
    strain_energy: float
    plastic_work: float
    friction_work: float
    external_work: float
    contact_force_x: float
    contact_force_y: float
    max_iterations: int
    unconverged_solves: int
    contact_iterations: int


class ElapsedTime:
    """A sum of time steps without accumulated round-off: ``steps * dt`` (one rounding) while
    every step has had the same length ``dt``, else a Neumaier-compensated sum of the steps.

    A running float sum of ``n`` equal steps drifts by up to ``n`` roundings (3e-5 s became
    2.9999999999999997e-05); the product is the nearest float to the exact time.
    """

    def __init__(self) -> None:
        self.steps = 0
        self.dt: float | None = None  # the length of every step so far (None once they differ)
        self._sum = 0.0
        self._compensation = 0.0

    def add(self, dt: float) -> None:
        if self.steps == 0:
            self.dt = dt
        elif self.dt is not None and dt != self.dt:
            self.dt = None
        self.steps += 1
        total = self._sum + dt  # Neumaier: the low-order bits each addition loses, kept apart
        if abs(self._sum) >= abs(dt):
            self._compensation += (self._sum - total) + dt
        else:
            self._compensation += (dt - total) + self._sum
        self._sum = total

    @property
    def value(self) -> float:
        """The time reached (s)."""
        if self.dt is not None:
            return self.steps * self.dt
        return self._sum + self._compensation


class Simulation:
    """The model state and the stages that advance it."""

    def __init__(self, scenario: Scenario, plan: Plan):
        self.scenario = scenario
        self.plan = plan
        finite = is_finite(scenario)
        self.bodies = {name: GridBody.from_model(name, b, scenario.materials[b.material], moving=finite)
                       for name, b in scenario.bodies.items()}
        if scenario.axisymmetric:  # the (r, z) grids measured around the axis (whole-body sums)
            from .axisymmetric import make_axisymmetric

            for body in self.bodies.values():
                make_axisymmetric(body)
        self.t = 0.0  # what the stages see: the step lengths summed as the steps go (kept as it was)
        self.step = 0
        self.clock = ElapsedTime()  # the same time without accumulated round-off: what is recorded
        self.objects: dict[tuple[str, Target], object] = {}  # what each plan entry built
        self._entries = {(e.stage, e.target): e for e in plan.entries}
        for e in plan.entries:
            self.built(e.stage, e.target)
        # every stage in plan order (a friction law is built for its contact, not stepped); the
        # loop's views of them follow
        stages = [o for o in (self.objects[e.stage, e.target] for e in plan.entries) if isinstance(o, Stage)]
        self.stages: tuple[Stage, ...] = tuple(stages)
        self.boundary: dict[str, list[Stage]] = {ax: [st for st in stages if st.phase == ax] for ax in ("x", "y")}
        self.sweeps: list[Stage] = [st for st in stages if st.phase == "sweep"]
        self.post: list[Stage] = [st for st in stages if st.phase == "post"]
        #: source stages split around the sweeps (Strang): ``before(t, dt)`` ahead of this step's
        #: sweeps, ``after(t, dt)`` behind them (stages.axisymmetric)
        self.around: list[Stage] = [st for st in stages if st.phase == "around"]
        self.contacts: dict[str, ContactStage] = {st.target.contact: st for st in stages
                                                  if isinstance(st, ContactStage)}
        #: the dies with mass (their state and step), and every die whose motion the history
        #: follows (a table's or a die with mass: ``step(t, dt)`` gives pose and velocity)
        self.rigid_dies: dict[str, DieDynamics] = {st.target.die: st for st in stages if isinstance(st, DieDynamics)}
        self.followed_dies = {name: self.rigid_dies.get(name) or motion_of(d, rotation_centre(d))
                              for name, d in scenario.dies.items()
                              if d.rigid_body is not None or d.motion.table is not None}
        sequences = {sw.sequences for sw in self.sweeps}
        if len(sequences) != 1:  # pragma: no cover - the plan gives every body the same scheme
            raise ValueError(f"the bodies' interior updates step in different sequences: {sequences}")
        self.sequences = sequences.pop()
        c1_max = max(b.material.c1 for b in self.bodies.values())
        self.dt_max = scenario.solver.cfl * min(b.min_spacing for b in self.bodies.values()) / c1_max
        #: the stages that move a grid (finite mode): each gives its body's next time step
        self.moving_grids = [st for st in stages if hasattr(st, "next_time_step")]
        if self.moving_grids:
            self.dt_max = min(st.next_time_step for st in self.moving_grids)

    # ------------------------------------------------------------------ building
    def built(self, stage: str, target: Target):
        """The object the plan's ``stage`` entry on ``target`` builds (built once, on the first
        call), or None where the plan has no such entry. Builders call it for the entries their
        object is made with (a contact asks for its friction law)."""
        key = (stage, target)
        if key not in self.objects:
            entry: PlanEntry | None = self._entries.get(key)
            if entry is None:
                return None
            self.objects[key] = registry.kind(stage).build(self, entry)
        return self.objects[key]

    # ------------------------------------------------------------------ stepping
    def advance(self, dt: float) -> None:
        """One time step of length ``dt`` (s). A scene with a source split around the sweeps
        (axisymmetric, order 2) may leave the state half a source step behind ``t``: read it
        after :meth:`synchronize`."""
        t = self.t
        for stage in self.around:
            stage.before(t, dt)
        # every sweep covers [t, t + dt]: its boundary stages see the state at the sweep's start
        for stage_axes, sweep_axis in self.sequences[self.step % len(self.sequences)]:
            for axis in stage_axes:
                for stage in self.boundary[axis]:
                    stage.apply(t, dt)
            for sweep in self.sweeps:
                sweep.sweep(sweep_axis, dt)
        for stage in self.around:
            stage.after(t, dt)
        for stage in self.post:
            stage.apply(t, dt)
        if self.moving_grids:  # the next step from the smallest current cell
            self.dt_max = min(st.next_time_step for st in self.moving_grids)
        self.step += 1
        self.t = t + dt
        self.clock.add(dt)

    def synchronize(self) -> None:
        """Bring the state to ``t``: a source stage split around the sweeps may hold the second
        half of the last step back, to take it with the first half of the next in one pass
        (:class:`.stages.axisymmetric.AxisymmetricSource`); whatever reads the state between
        steps (the run's writers and checks, :meth:`history_row`, :meth:`body_fields`,
        :meth:`momentum`) calls this first. Nothing to do in a scene without such a stage."""
        for stage in self.around:
            stage.synchronize()

    @property
    def time(self) -> float:
        """The simulated time reached (s) without accumulated round-off (:class:`ElapsedTime`):
        the time written with each output. It differs from ``t`` (the running sum the stages
        see) by round-off only."""
        return self.clock.value

    # ------------------------------------------------------------------ diagnostics
    def work(self, key: str) -> float:
        """The total of one energy term the stages book (``external_work``, ``plastic_work``,
        ``friction_work``), J per unit area (1D) or depth (2D)."""
        return sum(st.work.get(key, 0.0) for st in self.stages)

    def history_row(self) -> HistoryRow:
        self.synchronize()
        ke = se = 0.0
        for b in self.bodies.values():
            k, s_, _ = b.energy_sums()
            ke += k
            se += s_
        # the total contact force on the bodies comes from outside them (dies): two-body forces cancel
        fx = sum(c.external_force[0] for c in self.contacts.values())
        fy = sum(c.external_force[1] for c in self.contacts.values())
        return HistoryRow(self.step, ke, se, self.work("plastic_work"), self.work("friction_work"),
                          self.work("external_work"), fx, fy,
                          max((c.max_iterations for c in self.contacts.values()), default=0),
                          sum(c.unconverged for c in self.contacts.values()),
                          sum(c.total_iterations for c in self.contacts.values()))

    def momentum(self) -> tuple[float, float]:
        """Total momentum of the bodies and the dies with mass (kg m/s per unit area in 1D, per
        unit depth in 2D)."""
        self.synchronize()
        px = py = 0.0
        for b in self.bodies.values():
            if b._area_flat is not None:  # each cell its own measure; around the axis v_r sums to 0
                m = b.material.density * b._area_flat
                px += 0.0 if b.axisymmetric else float((m * b.flat[V1]).sum())
                py += float((m * b.flat[V2]).sum())
                continue
            m = b.material.density * b.cell_volume
            px += m * float(b.q[V1].sum())
            py += m * float(b.q[V2].sum())
        for d in self.rigid_dies.values():
            dx, dy = d.momentum
            px += dx
            py += dy
        return px, py

    def body_fields(self, name: str) -> dict[str, np.ndarray]:
        """The output fields of body ``name`` that the plan's stages write (1D: one row)."""
        self.synchronize()
        b = self.bodies[name]
        fields = {f.name: f.read(b) for f in self.plan.fields(BodyTarget(name))}
        if b.dimension == 1:
            fields = {k: v[0] for k, v in fields.items()}
        return fields

    def contact_fields(self, name: str) -> dict[str, np.ndarray]:
        """The per-point output fields of contact ``name``."""
        c = self.contacts[name]
        return {f.name: f.read(c) for f in self.plan.fields(ContactTarget(name))}
