"""The plan: which stages a scenario needs, and why each is there.

The plan is derived from the validated scenario alone and decides what gets built: a stage
that is not in the plan has no object in the simulation (a frictionless elastic scene runs no
friction and no plasticity code). ``simcontact plan SCENARIO`` prints it; every output file
stores it.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass

from .scenario.models import Block, Layer, Scenario

STAGE_TITLES = {
    "elastic_update": "elastic Godunov update",
    "displacement": "displacement integration",
    "free_surface": "free surface",
    "prescribed_velocity": "prescribed velocity",
    "prescribed_traction": "prescribed traction",
    "symmetry": "plane of symmetry",
    "periodic": "periodic sides",
    "die_contact": "rigid-die contact",
    "body_contact": "two-body contact",
    "coulomb_friction": "Coulomb friction",
    "plastic_correction": "plastic correction",
}

SIDE_STAGES = {"free": "free_surface", "velocity": "prescribed_velocity",
               "traction": "prescribed_traction", "symmetry": "symmetry"}


@dataclass(frozen=True)
class PlanEntry:
    """One stage of the run: what it is, what it acts on (a dotted key), and why it is there."""

    stage: str
    target: str
    reason: str

    @property
    def title(self) -> str:
        return STAGE_TITLES[self.stage]


@dataclass(frozen=True)
class Plan:
    scenario: str
    dimension: int
    entries: tuple[PlanEntry, ...]

    def stages(self) -> list[str]:
        """Stage names in order (with repeats, one per target)."""
        return [e.stage for e in self.entries]

    def has(self, stage: str, target: str | None = None) -> bool:
        return any(e.stage == stage and (target is None or e.target == target) for e in self.entries)

    def to_text(self) -> str:
        lines = [f"Plan for {self.scenario} ({self.dimension}D): {len(self.entries)} stages"]
        width = max(len(e.title) for e in self.entries)
        twidth = max(len(e.target) for e in self.entries)
        for i, e in enumerate(self.entries, 1):
            lines.append(f"{i:3d}. {e.title:<{width}}  {e.target:<{twidth}}  {e.reason}")
        return "\n".join(lines)

    def to_json(self) -> str:
        return json.dumps({"scenario": self.scenario, "dimension": self.dimension,
                           "entries": [asdict(e) for e in self.entries]})


def build_plan(s: Scenario) -> Plan:
    """The stages ``s`` needs, each with its reason, in execution order."""
    entries: list[PlanEntry] = []
    contact_sides = {(c.body, c.side): name for name, c in s.contacts.items()}
    contact_sides.update({(c.other_body, c.other_side): name for name, c in s.contacts.items() if c.is_two_body})
    order = "first-order" if s.solver.order == 1 else f"second-order ({s.solver.limiter} limiter)"
    in_march = _in_march(s)
    for name, body in s.bodies.items():
        key = f"bodies.{name}"
        if isinstance(body, Layer):
            shape = f"1D layer of {body.cells} cells"
            sides = ("left", "right")
        else:
            assert isinstance(body, Block)
            if s.solver.order == 1:
                split = "Godunov splitting x, y"
            elif s.solver.unsplit:
                split = "unsplit, transverse corrections (solver.unsplit = true)"
            else:
                split = "Strang splitting by alternating x, y and y, x"
            shape = f"2D plane-strain block of {body.cells[0]}x{body.cells[1]} cells, {split}"
            sides = ("left", "right", "bottom", "top")
        entries.append(PlanEntry("elastic_update", key,
                                 f"{shape}; {order} Godunov scheme, exact Riemann solver, CFL {s.solver.cfl}"))
        for side in sides:
            if (name, side) in contact_sides:
                continue
            cond = body.sides.get(side)
            if cond is not None and cond.kind == "periodic":
                if side in ("left", "bottom"):
                    other = "right" if side == "left" else "top"
                    entries.append(PlanEntry("periodic", f"{key}.sides.{side}+{other}",
                                             f"{key}.sides.{side}.kind = {other}.kind = 'periodic'"))
                continue
            if cond is None:
                entries.append(PlanEntry("free_surface", f"{key}.sides.{side}",
                                         "no condition given and no contact names it: free by default"))
            else:
                entries.append(PlanEntry(SIDE_STAGES[cond.kind], f"{key}.sides.{side}",
                                         f"{key}.sides.{side}.kind = {cond.kind!r}"))
    for cname, c in s.contacts.items():
        key = f"contacts.{cname}"
        if c.is_two_body:
            entries.append(PlanEntry("body_contact", key,
                                     f"{key} puts bodies.{c.body} side {c.side} against bodies.{c.other_body} "
                                     f"side {c.other_side}; problem (2.1) with m = 2d, closest-point pairing, "
                                     "two passes averaged"))
        else:
            die = s.dies[c.die]
            moving = die.motion.velocity != (0.0, 0.0) or die.motion.angular_velocity != 0.0
            motion = "moving" if moving else "fixed"
            entries.append(PlanEntry("die_contact", key,
                                     f"{key} puts bodies.{c.body} side {c.side} against dies.{c.die} "
                                     f"({die.kind}, {motion}); problem (2.1) per boundary point"))
        if c.friction > 0:
            entries.append(PlanEntry("coulomb_friction", key,
                                     f"{key}.friction = {c.friction:g} > 0: successive approximation + Uzawa "
                                     f"({'diagonal sequence' if s.solver.diagonal_sequence else 'full'}), "
                                     f"eps = {s.solver.contact_tolerance:g} m/s"))
    for name, body in s.bodies.items():
        mat = s.materials[body.material]
        if mat.yield_stress is not None:
            entries.append(PlanEntry("plastic_correction", f"bodies.{name}",
                                     f"materials.{body.material}.yield_stress = {mat.yield_stress:g} Pa is set: "
                                     "radial return to von Mises" + in_march))
    for name in s.bodies:
        entries.append(PlanEntry("displacement", f"bodies.{name}",
                                 "always: the deformed shape x + u is output and feeds the contact gap" + in_march))
    return Plan(s.name or "scenario", s.dimension, tuple(entries))


def _in_march(s: Scenario) -> str:
    """How the cell-by-cell stages run: in 2D at first order, on each row within the sweep."""
    return "; on each row within the first-order sweep" if s.dimension == 2 and s.solver.order == 1 else ""
