"""Which groups and variables a run's HDF5 file holds, derived from the simulation's stages.

The fields of a body or a contact group are those the plan's stages on it declare
(:class:`simcontact.stages.registry.Field`); the history is the simulation's.
"""

from __future__ import annotations

import os
from datetime import datetime, timezone

import numpy as np

from ..scenario.models import Scenario
from ..simulation import Simulation
from ..stages.targets import BodyTarget, ContactTarget
from .selection import GRID_COORDINATES, ProbeCells, field_dtype, probe_cells, written_fields
from .writer import Axis, GroupLayout, Variable

#: The named output writers of a run file: the fields of bodies and contacts, and the history.
FIELDS, HISTORY = "fields", "history"
#: The environment variable whose value is written as the run file's ``institution``.
INSTITUTION_ENV = "SIMCONTACT_INSTITUTION"


def history_meta(dimension: int, axisymmetric: bool = False) -> tuple[tuple[str, str, str, str], ...]:
    energy = "J/m^2" if dimension == 1 else "J/m"
    force = "N/m^2" if dimension == 1 else "N/m"
    per = "per unit area" if dimension == 1 else "per unit depth"
    if axisymmetric:  # the (r, z) half-plane's sums taken around the axis (2 pi r)
        energy, force, per = "J", "N", "of the whole bodies of revolution"
    return (
        ("step", "1", "time steps taken (also on a killed run, whose root attribute steps stays 0)", "i8"),
        ("kinetic_energy", energy, f"kinetic energy of all bodies, {per}", "f8"),
        ("strain_energy", energy, f"elastic strain energy of all bodies, {per}", "f8"),
        ("plastic_work", energy, "plastic dissipation since t = 0", "f8"),
        ("friction_work", energy, "friction dissipation since t = 0", "f8"),
        ("external_work", energy, "work of prescribed loads and moving dies since t = 0", "f8"),
        ("contact_force_x", force, "total contact force on the bodies, x", "f8"),
        ("contact_force_y", force, "total contact force on the bodies, y", "f8"),
        ("max_iterations", "1", "largest Uzawa iteration count since the previous output", "i4"),
        ("unconverged_solves", "1", "contact solves that missed the tolerance since t = 0", "i4"),
        ("contact_iterations", "1", "Uzawa iterations of all contact solves since t = 0", "i8"),
    )


def die_history_meta(sim: Simulation) -> list[tuple[str, str, str]]:
    """The history of the dies whose motion is followed (a table's, a die with mass): pose and
    velocity over the next step; for a die with mass also its contact force and kinetic energy,
    and once the total momentum of bodies and dies. Empty for a scene without such a die."""
    dim = sim.scenario.dimension
    energy = "J/m^2" if dim == 1 else "J/m"
    force = "N/m^2" if dim == 1 else "N/m"
    momentum = "kg/(m s)" if dim == 1 else "kg/s"
    out = []
    for name in sim.followed_dies:
        where = "centre of mass" if name in sim.rigid_dies else "rotation centre"
        out += [(f"{name}_x", "m", f"dies.{name}: {where} x" if dim == 2 else f"dies.{name}: wall position x")]
        if dim == 2:
            out += [(f"{name}_y", "m", f"dies.{name}: {where} y"),
                    (f"{name}_angle", "rad", f"dies.{name}: rotation angle since t = 0")]
        out += [(f"{name}_vx", "m/s", f"dies.{name}: velocity x over the next step"),
                (f"{name}_vy", "m/s", f"dies.{name}: velocity y over the next step")]
        if dim == 2:
            out += [(f"{name}_angular_velocity", "rad/s", f"dies.{name}: rotation rate over the next step")]
        if name in sim.rigid_dies:
            out += [(f"{name}_force_x", force, f"dies.{name}: contact force on the die in the last step, x"),
                    (f"{name}_force_y", force, f"dies.{name}: contact force on the die in the last step, y"),
                    (f"{name}_kinetic_energy", energy, f"dies.{name}: kinetic energy")]
    if sim.rigid_dies:
        out += [("momentum_x", momentum, "total momentum of the bodies and the dies with mass, x"),
                ("momentum_y", momentum, "total momentum of the bodies and the dies with mass, y")]
    return out


def cell_bounds(start: float, spacing: float, n: int) -> np.ndarray:
    """The two ends of each of ``n`` cells of width ``spacing`` from ``start`` (m), shape (n, 2):
    the CF ``bounds`` of a cell-centre coordinate, and the corners the XDMF sidecar meshes."""
    nodes = start + np.arange(n + 1) * spacing
    return np.stack([nodes[:-1], nodes[1:]], axis=1)


def global_attributes(scenario: Scenario, version: str) -> dict[str, str]:
    """The CF/ACDD global attributes of a run file: ``title``, ``institution`` (from the
    environment variable ``SIMCONTACT_INSTITUTION``, else ``unspecified``), ``source``,
    ``history`` (when and by what it was written)."""
    now = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return {"title": f"simcontact run of scenario {scenario.name}",
            "institution": os.environ.get(INSTITUTION_ENV, "").strip() or "unspecified",
            "source": f"simcontact {version} (Godunov finite volumes with a quasivariational contact solve)",
            "history": f"{now} simcontact {version}: run of scenario {scenario.name}"}


def build_layout(sim: Simulation) -> list[GroupLayout]:
    groups = []
    for name, b in sim.bodies.items():
        aux: tuple = ()
        coordinates = None
        if b.mapped:
            # a mapped body: the axes are the logical cell indices; the cell centroids (2D) and
            # the grid's nodes are coordinates of their own (plots, the XDMF curvilinear mesh)
            g = b.geometry
            axes = [Axis("y", b.cell_y, "1", "logical cell index j (bottom to top)"),
                    Axis("x", b.cell_x, "1", "logical cell index i (left to right)"),
                    Axis("node_j", np.arange(b.ny + 1, dtype=np.float64), "1", "logical node index j"),
                    Axis("node_i", np.arange(b.nx + 1, dtype=np.float64), "1", "logical node index i")]
            aux = (("cell_x", ("y", "x"), g.centroid_x, "m", "cell centroid x (undeformed)"),
                   ("cell_y", ("y", "x"), g.centroid_y, "m", "cell centroid y (undeformed)"),
                   ("cell_area", ("y", "x"), g.area, "m^2", "cell area (per unit depth)"),
                   ("node_x", ("node_j", "node_i"), g.X, "m", "grid node x (undeformed)"),
                   ("node_y", ("node_j", "node_i"), g.Y, "m", "grid node y (undeformed)"))
            if b.moving:  # the current grid is written at every output time (stages/finite.py)
                aux = ()
            dims: tuple[str, ...] = ("y", "x")
            coordinates = "cell_x cell_y"
        else:
            axes = [Axis("x", b.cell_x, "m", "cell centre x (undeformed)", "X",
                         cell_bounds(b.origin[0], b.dx, b.nx))]
            dims = ("x",)
            if b.dimension == 2:
                axes.insert(0, Axis("y", b.cell_y, "m", "cell centre y (undeformed)", "Y",
                                    cell_bounds(b.origin[1], b.dy, b.ny)))
                dims = ("y", "x")
        fields = {f.name: f for f in sim.plan.fields(BodyTarget(name))}
        variables = tuple(Variable(n, fields[n].dims or dims, fields[n].units, fields[n].long_name,
                                   dtype=field_dtype(sim.scenario, fields[n].dtype), flags=fields[n].flags,
                                   coordinates=None if n in GRID_COORDINATES else coordinates)
                          for n in written_fields(sim.scenario, name, fields))
        groups.append(GroupLayout(f"bodies/{name}", tuple(axes), variables, aux, writer=FIELDS))
    for cname, c in sim.contacts.items():
        n = c.n_points
        variables = tuple(Variable(f.name, ("point",), f.units, f.long_name, dtype=f.dtype,
                                   coordinates="point_x point_y", flags=f.flags)
                          for f in sim.plan.fields(ContactTarget(cname)))
        force_units = "N/m^2" if sim.scenario.dimension == 1 else "N/m"
        variables += (Variable("force_x", (), force_units, "contact force on the body, x"),
                      Variable("force_y", (), force_units, "contact force on the body, y"))
        aux = (("point_x", "point", c.points.x.copy(), "m", "contact point x (undeformed)"),
               ("point_y", "point", c.points.y.copy(), "m", "contact point y (undeformed)"))
        groups.append(GroupLayout(f"contacts/{cname}",
                                  (Axis("point", np.arange(n, dtype=np.int32), "1", "contact point index"),),
                                  variables, aux, writer=FIELDS))
    hist = tuple(Variable(n, (), u, ln, dtype=dt) for n, u, ln, dt in history_meta(sim.scenario.dimension, sim.scenario.axisymmetric))
    force_units = "N/m^2" if sim.scenario.dimension == 1 else "N/m"
    for cname in sim.contacts:
        hist += (Variable(f"{cname}_force_x", (), force_units, f"contacts.{cname}: force on bodies.{sim.scenario.contacts[cname].body}, x"),
                 Variable(f"{cname}_force_y", (), force_units, f"contacts.{cname}: force on bodies.{sim.scenario.contacts[cname].body}, y"))
    hist += tuple(Variable(n, (), u, ln) for n, u, ln in die_history_meta(sim))
    axes, aux = [], []
    for p in probes(sim):
        fields = {f.name: f for f in sim.plan.fields(BodyTarget(p.body))}
        where = _probe_place(sim, p)
        dims: tuple[str, ...] = ()
        coords = None
        if not p.is_point:
            dim = f"{p.name}_cell"
            axes.append(Axis(dim, np.arange(p.ix.size, dtype=np.int32), "1", f"probes.{p.name}: cell index"))
            aux += [(f"{p.name}_x", dim, p.x, "m", f"probes.{p.name}: cell centre x (undeformed)"),
                    (f"{p.name}_y", dim, p.y, "m", f"probes.{p.name}: cell centre y (undeformed)")]
            dims, coords = (dim,), f"{p.name}_x {p.name}_y"
        for n in p.fields:
            f = fields[n]
            hist += (Variable(f"{p.name}_{n}", dims, f.units, f"probes.{p.name}: {f.long_name}, {where}",
                              dtype=f.dtype, coordinates=coords),)
    # the history has a writer of its own only when it has a schedule of its own
    groups.append(GroupLayout("history", tuple(axes), hist, tuple(aux),
                              writer=HISTORY if sim.scenario.output.history_has_own_schedule else FIELDS))
    return groups


def probes(sim: Simulation) -> list[ProbeCells]:
    """The cells of every probe of the scenario (``output.probes``), found once per simulation."""
    cached = getattr(sim, "_probe_cells", None)
    if cached is None:
        cached = [probe_cells(sim.scenario, name, p) for name, p in sim.scenario.output.probes.items()]
        sim._probe_cells = cached
    return cached


def _probe_place(sim: Simulation, p: ProbeCells) -> str:
    probe = sim.scenario.output.probes[p.name]
    if p.is_point:
        centre = f"({p.x[0]:g})" if sim.scenario.dimension == 1 else f"({p.x[0]:g}, {p.y[0]:g})"
        return f"bodies.{p.body}, the cell nearest {list(probe.point)} m (centre {centre} m)"
    if probe.side is not None:
        return f"bodies.{p.body}, the {p.ix.size} cells along side {probe.side}"
    return f"bodies.{p.body}, the {p.ix.size} cells with centres in {probe.box} m"


def frame(sim: Simulation) -> dict[str, dict[str, np.ndarray]]:
    """The values of every group at the current time."""
    return {**field_frame(sim), **history_frame(sim)}


def field_frame(sim: Simulation) -> dict[str, dict[str, np.ndarray]]:
    """The values of the groups of the ``fields`` writer (bodies, contacts) now."""
    out: dict[str, dict[str, np.ndarray]] = {}
    for name in sim.bodies:
        fields = sim.body_fields(name)
        if sim.scenario.output.fields is not None:
            fields = {k: fields[k] for k in written_fields(sim.scenario, name, fields)}
        out[f"bodies/{name}"] = fields
    for cname, c in sim.contacts.items():
        out[f"contacts/{cname}"] = {**sim.contact_fields(cname),
                                    "force_x": np.float64(c.force[0]), "force_y": np.float64(c.force[1])}
    return out


def history_frame(sim: Simulation) -> dict[str, dict[str, np.ndarray]]:
    """The values of the ``history`` writer's group now."""
    out: dict[str, dict[str, np.ndarray]] = {}
    row = sim.history_row()
    out["history"] = {k: np.asarray(v) for k, v in vars(row).items()}
    for cname, c in sim.contacts.items():
        out["history"][f"{cname}_force_x"] = np.float64(c.force[0])
        out["history"][f"{cname}_force_y"] = np.float64(c.force[1])
    h = out["history"]
    dim = sim.scenario.dimension
    for name, motion in sim.followed_dies.items():
        x, y, angle, vx, vy, omega = motion.step(sim.t, sim.dt_max)
        h[f"{name}_x"] = np.float64(x)
        if dim == 2:
            h[f"{name}_y"], h[f"{name}_angle"] = np.float64(y), np.float64(angle)
        h[f"{name}_vx"], h[f"{name}_vy"] = np.float64(vx), np.float64(vy)
        if dim == 2:
            h[f"{name}_angular_velocity"] = np.float64(omega)
        d = sim.rigid_dies.get(name)
        if d is not None:
            h[f"{name}_force_x"], h[f"{name}_force_y"] = np.float64(d.force[0]), np.float64(d.force[1])
            h[f"{name}_kinetic_energy"] = np.float64(d.kinetic_energy)
    if sim.rigid_dies:
        h["momentum_x"], h["momentum_y"] = (np.float64(p) for p in sim.momentum())
    for p in probes(sim):
        body = sim.bodies[p.body]
        fields = {f.name: f for f in sim.plan.fields(BodyTarget(p.body))}
        for n in p.fields:
            values = fields[n].read(body)[p.iy, p.ix]  # a copy of the probe's cells (fancy indexing)
            out["history"][f"{p.name}_{n}"] = values[0] if p.is_point else values
    return out
