"""Consistency checks across a scenario's tables, run before any computing starts.

Each problem is one line that starts with the dotted key it is about.
"""

from __future__ import annotations

import math

from ..geometry.polygon import polygon_problems
from .kinematics import finite_problems
from .axisymmetric_checks import check_axisymmetric
from .models import OPPOSITE, SIDES_1D, SIDES_2D, Layer, PlaneDie, PolygonDie, Scenario
from .shapes import LevelSetDie, ProfileDie

# A mapped side whose faces turn by less than this (rad) is straight: a pressure on it is allowed.
# On a curved side (a disk under a slow all-around pressure) the mapped scheme ends 0.085-0.1 % of
# the work above it, for 16^2 to 64^2 cells, CFL 0.45 and 0.9, orders 1 and 2, any p (the
# watchdog's allowance); straight-sided turned and skewed grids dissipate as the rectangle does.
STRAIGHT_SIDE_TURN = 1e-9
# A die may touch the body at t = 0; overlapping it by more than this fraction of a cell is refused.
OVERLAP_TOLERANCE_CELLS = 1e-3
# A run of more steps than this never ends in practice (at a million steps per second, the rate
# of a small 1D scene, it takes 12 days): such an end_time or cell size is a mistake.
MAX_STEPS = 10**12
# Points per side of a block's outline tested against a die at t = 0 (4 per cell up to this).
MAX_OUTLINE_SAMPLES = 1_000_000

# The unsplit update's largest CFL at a corner where two contact sides of a body meet: there the
# transverse parts of both sides are dropped (a contact side's condition changes from point to
# point), and a random perturbation grows from CFL 0.98 on (nu >= 0.49, four open contact sides:
# 0.9 % per step; two open ones at a corner: 1.2e-5 per step at CFL 0.99, 2 % at 1); measured
# stable at 0.975 for nu = 0 to 0.4999. Other corners reflect those parts and are stable to CFL 1.
UNSPLIT_CONTACT_CORNER_CFL = 0.97
ADJACENT_2D = (("left", "bottom"), ("left", "top"), ("right", "bottom"), ("right", "top"))


def check_scene(s: Scenario) -> list[str]:
    """All cross-table problems of ``s`` (empty when the scene can be built)."""
    problems: list[str] = []
    kinds = {isinstance(b, Layer) for b in s.bodies.values()}
    if len(kinds) > 1:
        problems.append("bodies: 1D layers and 2D blocks cannot be mixed in one scenario")
        return problems
    for name, body in s.bodies.items():
        if body.material not in s.materials:
            problems.append(f"bodies.{name}.material: unknown material {body.material!r} "
                            f"(materials: {', '.join(s.materials)})")
        for side, cond in body.sides.items():
            if cond.kind == "periodic":
                other = body.sides.get(OPPOSITE[side])
                if other is None or other.kind != "periodic":
                    problems.append(f"bodies.{name}.sides.{side}.kind: periodic needs "
                                    f"bodies.{name}.sides.{OPPOSITE[side]}.kind = \"periodic\" too")
    bad_dies = set()
    for name, die in s.dies.items():
        if isinstance(die, (ProfileDie, LevelSetDie)):
            from ..geometry.shape_checks import shape_die_problems

            shape = shape_die_problems(name, die)
            problems += shape
            if shape:
                bad_dies.add(name)
        if isinstance(die, PolygonDie):
            shape = polygon_problems(die.vertices)
            problems += [f"dies.{name}.vertices: {p}" for p in shape]
            if shape:
                bad_dies.add(name)
    for name, m in s.materials.items():
        problems += _check_material(name, m)
    for name, body in s.bodies.items():
        if body.kind == "mapped":
            problems += _check_mapped(s, name, body)
    problems += finite_problems(s)
    if problems:
        return problems
    problems += check_axisymmetric(s)
    if problems:
        return problems
    problems += _check_steps(s)
    for name, die in s.dies.items():
        problems += _check_die_motion(s, name, die)
    problems += _check_unsplit_corners(s)
    names = list(s.bodies)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            problems += _check_overlap(s, a, b)
    claimed: dict[tuple[str, str], str] = {}
    for cname, c in s.contacts.items():
        key = f"contacts.{cname}"
        body = s.bodies.get(c.body)
        if body is None:
            problems.append(f"{key}.body: unknown body {c.body!r} (bodies: {', '.join(s.bodies)})")
            continue
        sides = SIDES_1D if isinstance(body, Layer) else SIDES_2D
        if c.side not in sides:
            problems.append(f"{key}.side: {c.side!r} is not a side of a {body.kind} (allowed: {', '.join(sides)})")
            continue
        if (c.body, c.side) in claimed:
            problems.append(f"{key}.side: {c.body}.{c.side} is already the contact side of "
                            f"contacts.{claimed[(c.body, c.side)]}")
        claimed[(c.body, c.side)] = cname
        if c.side in body.sides:
            problems.append(f"{key}.side: bodies.{c.body}.sides.{c.side} also sets a boundary condition; "
                            "a contact side takes none (it is free while the gap is open)")
        if c.is_two_body:
            problems += _check_two_body(s, key, cname, c, claimed)
            continue
        die = s.dies.get(c.die)
        if die is None:
            problems.append(f"{key}.die: unknown die {c.die!r} (dies: {', '.join(s.dies) or 'none declared'})")
            continue
        if c.die in bad_dies:
            continue  # its shape is refused above; its overlap with the body means nothing
        if isinstance(body, Layer) != isinstance(die, PlaneDie):
            allowed = "plane" if isinstance(body, Layer) else "half_plane, circle, polygon, profile, level_set"
            problems.append(f"dies.{c.die}.kind: a {body.kind} needs a die of kind {allowed}, got {die.kind!r}")
            continue
        if isinstance(body, Layer):
            problems += _check_layer_die(key, c.side, body, c.die, die)
        else:
            problems += _check_block_die(c.body, body, c.die, die)
    return problems + _check_output(s)


def _check_output(s: Scenario) -> list[str]:
    """``output.fields`` and ``output.probes`` name fields and places of the scene's bodies."""
    from ..output.selection import field_problems, probe_problems

    return field_problems(s) + probe_problems(s)


def _check_die_motion(s: Scenario, name: str, die) -> list[str]:
    """A die with mass takes no prescribed motion; what a 1D wall cannot do (rotate) is refused;
    a motion table reaches end_time."""
    key = f"dies.{name}"
    one_d = s.dimension == 1
    rb = die.rigid_body
    problems = []
    if rb is not None:
        if die.motion.moving or die.motion.center is not None:
            problems.append(f"{key}.motion: a die with rigid_body moves by Newton's laws; allowed: no motion "
                            f"table (give {key}.rigid_body.initial_velocity, initial_angular_velocity, force)")
        if one_d:
            for k, v, default in (("moment_of_inertia", rb.moment_of_inertia, None),
                                  ("initial_angular_velocity", rb.initial_angular_velocity, 0.0),
                                  ("center_of_mass", rb.center_of_mass, None)):
                if v != default:
                    problems.append(f"{key}.rigid_body.{k}: {v} given for a 1D wall, which only translates; "
                                    "allowed: leave it out in 1D")
        elif rb.moment_of_inertia is None:
            problems.append(f"{key}.rigid_body.moment_of_inertia: required key is missing in 2D (moment of "
                            "inertia about the centre of mass per unit depth, kg m; a disk: mass radius^2 / 2)")
    table = die.motion.table
    if table is not None:
        src = f" (from {table.file})" if table.file else ""
        if table.time[-1] < s.end_time:
            problems.append(f"{key}.motion.table.time{src}: the last row is at {table.time[-1]:g} s, before "
                            f"end_time = {s.end_time:g} s; allowed: a table reaching end_time")
        if one_d and table.rotates:
            problems.append(f"{key}.motion.table{src}: a 1D wall only translates; allowed: no angular_velocity "
                            "or angle column in 1D")
    return problems


def _check_mapped(s: Scenario, name: str, body) -> list[str]:
    """A mapped body's grid: the shape's curves join, the nodes (built or read) form
    counter-clockwise cells of positive area and a boundary that does not cross itself; what the
    mapped scheme does not do yet is refused."""
    from ..geometry.mapped_grids import curve_problems, grid_problems, mapped_nodes

    key = f"bodies.{name}"
    problems = curve_problems(body.shape, f"{key}.shape")
    if problems:
        return problems
    try:
        X, Y = mapped_nodes(body)
    except ValueError as e:
        return [f"{key}.shape.path: {e}"]
    if body.cells is not None and body.shape.kind == "file" and tuple(body.cells) != (X.shape[1] - 1, X.shape[0] - 1):
        problems.append(f"{key}.cells: {list(body.cells)} but {body.shape.path!r} has "
                        f"{[X.shape[1] - 1, X.shape[0] - 1]} cells; allowed: the file's, or omit cells")
    problems += grid_problems(X, Y, f"{key}.shape")
    if s.solver.order == 2 and s.solver.unsplit:
        problems.append(f"solver.unsplit: true is not available on mapped grids ({key}.kind = 'mapped'); "
                        "allowed: false (the split second-order scheme)")
    for cname, c in s.contacts.items():
        if c.is_two_body:
            continue
        if c.body == name and getattr(s.dies.get(c.die), "rigid_body", None) is not None:
            problems.append(f"contacts.{cname}: a die with mass (dies.{c.die}.rigid_body) against a mapped body "
                            f"({key}) is not available; allowed: a die with prescribed motion against a mapped body")
    for side, cond in body.sides.items():
        turn = _side_turn(X, Y, side) if cond.kind == "pressure" else 0.0
        if turn > STRAIGHT_SIDE_TURN:
            problems.append(f"{key}.sides.{side}.kind: 'pressure' on a curved side of a mapped body is not available "
                            f"(its faces turn by {math.degrees(turn):.3g} deg; the mapped scheme gains about 0.1 % "
                            "of a pressure's work on a disk); allowed: pressure on a straight side, or "
                            "traction_table, traction, velocity, free, symmetry, periodic")
    if s.solver.order == 2 and s.solver.reconstruction == "mc_thinc_bvd":  # "auto" takes MC here
        problems.append(f"solver.reconstruction: {s.solver.reconstruction!r} is not available on mapped grids "
                        f"({key}.kind = 'mapped'); allowed: 'mc' or 'auto' (which takes MC there)")
    return problems


def _side_turn(X, Y, side: str) -> float:
    """The largest angle (rad) between the first face of a mapped side and any other of its
    faces: 0 for a straight side."""
    import numpy as np

    row = {"left": (X[:, 0], Y[:, 0]), "right": (X[:, -1], Y[:, -1]),
           "bottom": (X[0, :], Y[0, :]), "top": (X[-1, :], Y[-1, :])}[side]
    dx, dy = np.diff(row[0]), np.diff(row[1])
    return float(np.abs(np.arctan2(dx[0] * dy - dy[0] * dx, dx[0] * dx + dy[0] * dy)).max())


def _check_material(name: str, m) -> list[str]:
    """The wave speeds and impedances derived from the constants are finite and positive (each
    constant may be finite while lambda + 2 mu overflows or density underflows them)."""
    elastic = ("density", "youngs_modulus", "poissons_ratio", "lame_lambda", "lame_mu")
    given = ", ".join(f"{k} = {v:g}" for k, v in m.model_dump(exclude_none=True, include=set(elastic)).items())
    for what, value, unit in (("c1", m.c1, "m/s"), ("c2", m.c2, "m/s"), ("Z1", m.z1, "Pa s/m"), ("Z2", m.z2, "Pa s/m")):
        if not (math.isfinite(value) and value > 0):
            return [f"materials.{name}: the constants give {what} = {value:g} {unit} ({given}); allowed: "
                    "constants whose wave speeds and impedances are finite positive numbers"]
    return []


def _check_steps(s: Scenario) -> list[str]:
    from .resources import min_spacing, time_step

    dt = time_step(s)
    if not (math.isfinite(dt) and dt > 0):
        return [f"solver.cfl, bodies: the time step cfl x smallest cell / largest c1 = {dt:g} s "
                f"(smallest cell {min_spacing(s):g} m); allowed: a finite positive time step"]
    steps = s.end_time / dt
    if not steps <= MAX_STEPS:
        return [f"end_time: {s.end_time:g} s takes {steps:.3g} time steps of {dt:.3g} s (smallest cell "
                f"{min_spacing(s):.3g} m); allowed: at most {MAX_STEPS:.0e} steps"]
    return []


def _check_unsplit_corners(s: Scenario) -> list[str]:
    """The unsplit update is refused above :data:`UNSPLIT_CONTACT_CORNER_CFL` on a body with
    contact sides meeting at a corner."""
    if not (s.solver.order == 2 and s.solver.unsplit) or s.solver.cfl <= UNSPLIT_CONTACT_CORNER_CFL:
        return []
    contact_sides: dict[str, set[str]] = {}
    for c in s.contacts.values():
        contact_sides.setdefault(c.body, set()).add(c.side)
        if c.is_two_body:
            contact_sides.setdefault(c.other_body, set()).add(c.other_side)
    problems = []
    for name, sides in contact_sides.items():
        body = s.bodies.get(name)
        if body is None or isinstance(body, Layer):  # an unknown body has its own message
            continue
        corners = [f"{a}-{b}" for a, b in ADJACENT_2D if a in sides and b in sides]
        if corners:
            problems.append(
                f"solver.cfl: {s.solver.cfl} is above {UNSPLIT_CONTACT_CORNER_CFL}, the stable limit of the "
                f"unsplit update (solver.unsplit = true) at a corner between two contact sides "
                f"(bodies.{name}: {', '.join(corners)}); allowed: cfl <= {UNSPLIT_CONTACT_CORNER_CFL}, "
                "or the split scheme (solver.unsplit = false), stable up to 1")
    return problems


def _check_two_body(s: Scenario, key: str, cname: str, c, claimed: dict) -> list[str]:
    """The other body and side exist, face the first side, are not claimed twice, and the two
    bodies do not overlap at t = 0."""
    other = s.bodies.get(c.other_body)
    if other is None:
        return [f"{key}.other_body: unknown body {c.other_body!r} (bodies: {', '.join(s.bodies)})"]
    if c.other_body == c.body:
        return [f"{key}.other_body: a body cannot be in contact with itself here"]
    sides = SIDES_1D if isinstance(other, Layer) else SIDES_2D
    if c.other_side not in sides:
        return [f"{key}.other_side: {c.other_side!r} is not a side of a {other.kind} (allowed: {', '.join(sides)})"]
    # a mapped body's side names say nothing about which way it faces: any of its sides may
    # meet any side of the other body
    mapped = "mapped" in (s.bodies[c.body].kind, other.kind)
    if not mapped and OPPOSITE[c.side] != c.other_side:
        return [f"{key}.other_side: {c.other_side!r} does not face side {c.side!r} "
                f"(allowed: {OPPOSITE[c.side]!r})"]
    problems = []
    if (c.other_body, c.other_side) in claimed:
        problems.append(f"{key}.other_side: {c.other_body}.{c.other_side} is already the contact side of "
                        f"contacts.{claimed[(c.other_body, c.other_side)]}")
    claimed[(c.other_body, c.other_side)] = cname
    if c.other_side in other.sides:
        problems.append(f"{key}.other_side: bodies.{c.other_body}.sides.{c.other_side} also sets a boundary "
                        "condition; a contact side takes none")
    return problems


def _box(body) -> tuple[float, float, float, float, float]:
    """Extent (x0, x1, y0, y1) of a body at t = 0 and its smallest cell size."""
    if isinstance(body, Layer):
        x0 = body.position
        return x0, x0 + body.thickness, -1.0, 1.0, body.thickness / body.cells
    x0, y0 = body.origin
    h = min(body.width / body.cells[0], body.height / body.cells[1])
    return x0, x0 + body.width, y0, y0 + body.height, h


def _outline(body):
    """The body's outline at t = 0 as a shapely polygon."""
    from shapely.geometry import Polygon, box

    if body.kind != "mapped":
        x0, x1, y0, y1, _ = _box(body)
        return box(x0, y0, x1, y1)
    from ..geometry.mapped_grids import boundary_ring, mapped_nodes

    return Polygon(boundary_ring(*mapped_nodes(body)))


def _check_overlap(s: Scenario, a: str, b: str) -> list[str]:
    if "mapped" in (s.bodies[a].kind, s.bodies[b].kind):
        from ..geometry.mapped_grids import GridGeometry, mapped_nodes

        pa, pb = _outline(s.bodies[a]), _outline(s.bodies[b])
        h = min(GridGeometry.of(*mapped_nodes(s.bodies[k])).time_step_size().min() if s.bodies[k].kind == "mapped"
                else _box(s.bodies[k])[4] for k in (a, b))
        depth = pa.intersection(pb).area / max(min(pa.length, pb.length), 1e-300)
        tol = OVERLAP_TOLERANCE_CELLS * h
        if depth > tol:
            return [f"bodies.{a}, bodies.{b}: the bodies overlap at t = 0 (overlap area / perimeter {depth:.3g} m; "
                    f"allowed: touching, <= {tol:.2g} m)"]
        return []
    ax0, ax1, ay0, ay1, ha = _box(s.bodies[a])
    bx0, bx1, by0, by1, hb = _box(s.bodies[b])
    tol = OVERLAP_TOLERANCE_CELLS * min(ha, hb)
    ox = min(ax1, bx1) - max(ax0, bx0)
    oy = min(ay1, by1) - max(ay0, by0)
    if ox > tol and oy > tol:
        return [f"bodies.{a}, bodies.{b}: the bodies overlap at t = 0 by {min(ox, oy):.3g} m "
                f"(allowed: touching, overlap <= {tol:.2g} m)"]
    return []


def _check_block_die(body_name: str, body, die_name: str, die) -> list[str]:
    """No point of the block's outline may lie inside the die at t = 0 (beyond the tolerance)."""
    import numpy as np

    from ..geometry.rigid_die import RigidDie

    if body.kind == "mapped":
        from ..geometry.mapped_grids import GridGeometry, boundary_ring, mapped_nodes

        X, Y = mapped_nodes(body)
        tol = OVERLAP_TOLERANCE_CELLS * float(GridGeometry.of(X, Y).time_step_size().min())
        ring = boundary_ring(X, Y)
        # boundary nodes and face midpoints
        mid = 0.5 * (ring + np.roll(ring, -1, axis=0))
        px, py = np.concatenate([ring[:, 0], mid[:, 0]]), np.concatenate([ring[:, 1], mid[:, 1]])
    else:
        nx, ny = body.cells
        x0, y0 = body.origin
        tol = OVERLAP_TOLERANCE_CELLS * min(body.width / nx, body.height / ny)
        # face centres and corners of the outline, a few per cell (at most MAX_OUTLINE_SAMPLES per
        # side, so that validating a grid too large to run does not itself run out of memory)
        sx = np.linspace(x0, x0 + body.width, min(4 * nx, MAX_OUTLINE_SAMPLES) + 1)
        sy = np.linspace(y0, y0 + body.height, min(4 * ny, MAX_OUTLINE_SAMPLES) + 1)
        px = np.concatenate([sx, sx, np.full_like(sy, x0), np.full_like(sy, x0 + body.width)])
        py = np.concatenate([np.full_like(sx, y0), np.full_like(sx, y0 + body.height), sy, sy])
    gap = np.zeros(px.size)
    n_hat = np.zeros((2, px.size))
    v = np.zeros((2, px.size))
    RigidDie(die).gaps(px, py, 0.0, gap, n_hat, v)
    k = int(np.argmin(gap))
    if gap[k] < -tol:
        return [f"dies.{die_name}: overlaps bodies.{body_name} at t = 0 by {-gap[k]:.3g} m at "
                f"({px[k]:.6g}, {py[k]:.6g}) m (allowed: touching, overlap <= {tol:.2g} m)"]
    return []


def _check_layer_die(key: str, side: str, body: Layer, die_name: str, die: PlaneDie) -> list[str]:
    """The wall must not overlap the layer at t = 0 (beyond a small fraction of a cell)."""
    tol = OVERLAP_TOLERANCE_CELLS * body.thickness / body.cells
    left, right = body.position, body.position + body.thickness
    if side == "right" and die.position < right - tol:
        return [f"dies.{die_name}.position: {die.position} m overlaps the layer, whose right face is at "
                f"{right} m (allowed: >= {right} m)"]
    if side == "left" and die.position > left + tol:
        return [f"dies.{die_name}.position: {die.position} m overlaps the layer, whose left face is at "
                f"{left} m (allowed: <= {left} m)"]
    return []


__all__ = ["check_scene"]
