"""What a run writes of its bodies: the field subset (``output.fields``), the storage precision
(``output.precision``) and the cells of each probe (``output.probes``).

These follow from the scenario alone, so that a scenario is checked before a plan exists
(:func:`probe_problems`, :func:`field_problems`); the layout (:mod:`.layout`) applies them to
the fields the plan's stages declare.
"""

from __future__ import annotations

import math

from dataclasses import dataclass

import numpy as np

from ..scenario.models import SIDES_1D, SIDES_2D, Block, Layer, Probe, Scenario
from ..state import NAMES

#: the fields every body writes, and those a body with a yield stress adds
ALWAYS_FIELDS = (*NAMES, "u1", "u2")
PLASTIC_FIELDS = ("eps_p", "yielding")
#: numpy dtype of the body fields' float variables, by ``output.precision``
FLOAT_DTYPE = {"float64": "f8", "float32": "f4"}


def body_field_names(s: Scenario, body: str) -> tuple[str, ...]:
    """The fields the plan's stages write on ``body`` (the state, the displacement, and the
    plastic strain and zone when its material has a yield stress)."""
    plastic = s.materials[s.bodies[body].material].yield_stress is not None
    return ALWAYS_FIELDS + (PLASTIC_FIELDS if plastic else ())


#: a moving grid's coordinates (finite mode): written whatever ``output.fields`` keeps
GRID_COORDINATES = ("node_x", "node_y", "cell_x", "cell_y", "cell_area")


def written_fields(s: Scenario, body: str, names) -> list[str]:
    """Of ``names`` (the plan's fields of ``body``, in order), those ``output.fields`` keeps
    (and a moving grid's coordinates, :data:`GRID_COORDINATES`)."""
    if s.output.fields is None:
        return list(names)
    return [n for n in names if n in s.output.fields or n in GRID_COORDINATES]


def field_dtype(s: Scenario, dtype: str) -> str:
    """The stored dtype of a body field declared as ``dtype``: floats follow ``output.precision``."""
    return FLOAT_DTYPE[s.output.precision] if np.dtype(dtype).kind == "f" else dtype


@dataclass(frozen=True)
class ProbeCells:
    """The cells a probe samples: row and column indices into its body's grid, their centres."""

    name: str
    body: str
    iy: np.ndarray  # (n,) int
    ix: np.ndarray  # (n,) int
    x: np.ndarray  # (n,) m, undeformed cell centres
    y: np.ndarray
    is_point: bool
    fields: tuple[str, ...]


def _grid(body: Layer | Block):
    if isinstance(body, Layer):
        return body.cells, 1, body.thickness / body.cells, 1.0, (body.position, 0.0)
    (nx, ny) = body.cells
    return nx, ny, body.width / nx, body.height / ny, body.origin


def _mapped_centroids(body) -> tuple[np.ndarray, np.ndarray]:
    """The cell centroids (ny, nx) of a mapped body, m (its grid built from the shape)."""
    from ..geometry.mapped_grids import GridGeometry, mapped_nodes

    g = GridGeometry.of(*mapped_nodes(body))
    return g.centroid_x, g.centroid_y


def _mapped_probe_cells(body, probe: Probe) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(iy, ix, x, y)`` of a probe on a mapped body: the cells located by their centroids
    (``point`` the nearest, ``box`` those inside), ``side`` the row or column along it."""
    cx, cy = _mapped_centroids(body)
    ny, nx = cx.shape
    if probe.point is not None:
        k = int(np.argmin((cx - probe.point[0]) ** 2 + (cy - probe.point[1]) ** 2))
        iy, ix = np.array([k // nx]), np.array([k % nx])
    elif probe.side is not None:
        if probe.side in ("left", "right"):
            iy, ix = np.arange(ny), np.full(ny, 0 if probe.side == "left" else nx - 1)
        else:
            iy, ix = np.full(nx, 0 if probe.side == "bottom" else ny - 1), np.arange(nx)
    else:
        lo, hi = probe.box
        iy, ix = np.nonzero((cx >= lo[0]) & (cx <= hi[0]) & (cy >= lo[1]) & (cy <= hi[1]))
    return iy, ix, cx[iy, ix].copy(), cy[iy, ix].copy()


def probe_cell_count(s: Scenario, probe: Probe) -> int:
    """How many cells probe ``probe`` samples, counted without building its index arrays (the
    resource estimate runs before a too-large grid is refused; a mapped body's grid is built,
    the validation having built it already)."""
    body = s.bodies[probe.body]
    if body.kind == "mapped":
        return int(_mapped_probe_cells(body, probe)[0].size)
    nx, ny, dx, dy, (x0, y0) = _grid(body)
    if probe.point is not None:
        return 1
    if probe.side is not None:
        return ny if probe.side in ("left", "right") else nx

    def centres_within(lo: float, hi: float, start: float, h: float, n: int) -> int:
        first = max(math.ceil((lo - start) / h - 0.5), 0)
        last = min(math.floor((hi - start) / h - 0.5), n - 1)
        return max(last - first + 1, 0)

    lo, hi = probe.box
    count = centres_within(lo[0], hi[0], x0, dx, nx)
    return count * (centres_within(lo[1], hi[1], y0, dy, ny) if isinstance(body, Block) else 1)


def probe_cells(s: Scenario, name: str, probe: Probe) -> ProbeCells:
    """The cells of probe ``name`` (the scenario is checked: the probe names cells that exist)."""
    body = s.bodies[probe.body]
    fields = tuple(probe.fields) if probe.fields else body_field_names(s, probe.body)
    if body.kind == "mapped":
        iy, ix, x, y = _mapped_probe_cells(body, probe)
        return ProbeCells(name, probe.body, iy.astype(np.intp), ix.astype(np.intp), x, y, probe.point is not None,
                          fields)
    nx, ny, dx, dy, (x0, y0) = _grid(body)
    xc = x0 + (np.arange(nx) + 0.5) * dx
    yc = y0 + (np.arange(ny) + 0.5) * dy if isinstance(body, Block) else np.zeros(1)
    if probe.point is not None:
        ix = np.array([min(max(int(np.floor((probe.point[0] - x0) / dx)), 0), nx - 1)])
        iy = np.array([0 if ny == 1 else min(max(int(np.floor((probe.point[1] - y0) / dy)), 0), ny - 1)])
    elif probe.side is not None:
        if probe.side in ("left", "right"):
            iy = np.arange(ny)
            ix = np.full(ny, 0 if probe.side == "left" else nx - 1)
        else:
            ix = np.arange(nx)
            iy = np.full(nx, 0 if probe.side == "bottom" else ny - 1)
    else:
        lo, hi = probe.box
        inx = (xc >= lo[0]) & (xc <= hi[0])
        iny = (yc >= lo[1]) & (yc <= hi[1]) if isinstance(body, Block) else np.ones(1, bool)
        IY, IX = np.nonzero(iny[:, None] & inx[None, :])
        iy, ix = IY, IX
    return ProbeCells(name, probe.body, iy.astype(np.intp), ix.astype(np.intp), xc[ix].copy(), yc[iy].copy(),
                      probe.point is not None, fields)


def field_problems(s: Scenario) -> list[str]:
    """``output.fields`` names fields some body writes."""
    if s.output.fields is None:
        return []
    allowed = list(dict.fromkeys(n for b in s.bodies for n in body_field_names(s, b)))
    problems = []
    for n in s.output.fields:
        if n not in allowed:
            problems.append(f"output.fields: {n!r} is not a field of this scene's bodies (allowed: {', '.join(allowed)})")
    if len(set(s.output.fields)) != len(s.output.fields):
        problems.append("output.fields: a field is named twice")
    return problems


def probe_problems(s: Scenario) -> list[str]:
    """Each probe names a body, a place on it that holds cells, and fields that body writes."""
    problems = []
    for name, p in s.output.probes.items():
        key = f"output.probes.{name}"
        body = s.bodies.get(p.body)
        if body is None:
            problems.append(f"{key}.body: unknown body {p.body!r} (bodies: {', '.join(s.bodies)})")
            continue
        if body.kind == "mapped":
            problems += _mapped_probe_problems(s, key, name, p, body)
            continue
        dim = 1 if isinstance(body, Layer) else 2
        nx, ny, dx, dy, (x0, y0) = _grid(body)
        lo_b = (x0, y0)
        hi_b = (x0 + nx * dx, y0 + ny * dy)
        coords = "[x]" if dim == 1 else "[x, y]"
        if p.point is not None:
            if len(p.point) != dim:
                problems.append(f"{key}.point: a {body.kind} takes {coords} (got {len(p.point)} numbers)")
            elif any(not (lo_b[i] <= p.point[i] <= hi_b[i]) for i in range(dim)):
                bounds = " x ".join(f"[{lo_b[i]:g}, {hi_b[i]:g}]" for i in range(dim))
                problems.append(f"{key}.point: {p.point} lies outside bodies.{p.body} ({bounds} m); "
                                "allowed: a point of the body")
        if p.side is not None:
            sides = SIDES_1D if dim == 1 else SIDES_2D
            if p.side not in sides:
                problems.append(f"{key}.side: {p.side!r} is not a side of a {body.kind} (allowed: {', '.join(sides)})")
        if p.box is not None:
            lo, hi = p.box
            if len(lo) != dim or len(hi) != dim:
                problems.append(f"{key}.box: a {body.kind} takes [{coords}, {coords}] (lower and upper corner)")
            elif any(lo[i] > hi[i] for i in range(dim)):
                problems.append(f"{key}.box: the lower corner {lo} is above the upper corner {hi} in some coordinate")
            elif probe_cells(s, name, p).ix.size == 0:
                problems.append(f"{key}.box: no cell centre of bodies.{p.body} lies in {p.box}; allowed: a box "
                                f"holding at least one cell centre (cells {dx:g} x {dy:g} m from {lo_b})"
                                if dim == 2 else f"{key}.box: no cell centre of bodies.{p.body} lies in {p.box}")
        if p.fields is not None:
            allowed = body_field_names(s, p.body)
            for n in p.fields:
                if n not in allowed:
                    problems.append(f"{key}.fields: {n!r} is not a field of bodies.{p.body} (allowed: {', '.join(allowed)})")
    return problems


def _mapped_probe_problems(s: Scenario, key: str, name: str, p: Probe, body) -> list[str]:
    """A probe on a mapped body: a point [x, y] inside the body's outline, one of its four sides,
    a box holding at least one cell centroid, fields the body writes."""
    from shapely.geometry import Point, Polygon

    from ..geometry.mapped_grids import boundary_ring, mapped_nodes

    problems = []
    if p.point is not None:
        if len(p.point) != 2:
            problems.append(f"{key}.point: a mapped body takes [x, y] (got {len(p.point)} numbers)")
        else:
            outline = Polygon(boundary_ring(*mapped_nodes(body)))
            if not outline.covers(Point(*p.point)):
                x0, y0, x1, y1 = outline.bounds
                problems.append(f"{key}.point: {p.point} lies outside bodies.{p.body} (its outline within "
                                f"[{x0:g}, {x1:g}] x [{y0:g}, {y1:g}] m); allowed: a point of the body")
    if p.side is not None and p.side not in SIDES_2D:
        problems.append(f"{key}.side: {p.side!r} is not a side of a mapped body (allowed: {', '.join(SIDES_2D)})")
    if p.box is not None:
        lo, hi = p.box
        if len(lo) != 2 or len(hi) != 2:
            problems.append(f"{key}.box: a mapped body takes [[x, y], [x, y]] (lower and upper corner)")
        elif lo[0] > hi[0] or lo[1] > hi[1]:
            problems.append(f"{key}.box: the lower corner {lo} is above the upper corner {hi} in some coordinate")
        elif probe_cells(s, name, p).ix.size == 0:
            problems.append(f"{key}.box: no cell centroid of bodies.{p.body} lies in {p.box}; allowed: a box "
                            "holding at least one cell centroid")
    if p.fields is not None:
        allowed = body_field_names(s, p.body)
        problems += [f"{key}.fields: {n!r} is not a field of bodies.{p.body} (allowed: {', '.join(allowed)})"
                     for n in p.fields if n not in allowed]
    return problems
