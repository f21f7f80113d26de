"""Node coordinates of body-fitted (mapped, logically rectangular) 2D grids, and their checks.

A mapped body is a map of the unit square (logical coordinates ``xi`` along the rows, ``eta``
across them) onto its shape; the grid is the image of a uniform (or stretched) logical grid.
Nodes are returned as ``(X, Y)``, each of shape ``(ny + 1, nx + 1)`` in m: node ``[j, i]`` is
the lower-left corner of cell ``(i, j)``. The four sides keep the rectangle's names: ``left``
is ``i = 0``, ``right`` ``i = nx``, ``bottom`` ``j = 0``, ``top`` ``j = ny``; with the map
orientation-preserving (counter-clockwise cells, checked) their outward normals point out of
the body as the rectangle's do.

Shapes (one function each): rotated rectangle, straight-sided quadrilateral (bilinear), patch of
four curves (Coons/transfinite interpolation of polylines and circular arcs parametrised by arc
length), disk and half-disk (the logically rectangular disk map of Calhoun, Helzel and LeVeque,
SIAM Review 50 (2008): the rings of the logical square go to circular arcs whose radius is the
disk's, so the centre is a Cartesian patch with no singular point), ring sector, bar with a
rounded nose (a Coons patch), and nodes read from a ``.npy`` file or a gmsh mesh.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


# --------------------------------------------------------------------------- logical grid
def stretched(n: int, ratio: float = 1.0, towards_start: bool = True) -> np.ndarray:
    """``n + 1`` logical node coordinates in [0, 1]; with ``ratio > 1`` the cells grow
    geometrically-smoothly (exponential map) so that the cell at the far end is ``ratio`` times
    the one at the concentrated end (``towards_start``: at 0)."""
    s = np.linspace(0.0, 1.0, n + 1)
    if ratio == 1.0:
        return s
    beta = math.log(ratio)
    f = np.expm1(beta * s) / math.expm1(beta)
    f[0], f[-1] = 0.0, 1.0
    return f if towards_start else (1.0 - f[::-1])


# --------------------------------------------------------------------------- curves
@dataclass(frozen=True)
class Segment:
    """A straight segment ``a -> b`` or (``radius`` > 0) a circular arc about ``center`` from
    angle ``start`` to ``end`` (rad, counter-clockwise where end > start)."""

    a: tuple[float, float]
    b: tuple[float, float]
    center: tuple[float, float] | None = None
    radius: float = 0.0
    start: float = 0.0
    end: float = 0.0

    @property
    def length(self) -> float:
        if self.center is None:
            return math.hypot(self.b[0] - self.a[0], self.b[1] - self.a[1])
        return self.radius * abs(self.end - self.start)

    def at(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points at the fractions ``t`` of the segment's length."""
        if self.center is None:
            return self.a[0] + t * (self.b[0] - self.a[0]), self.a[1] + t * (self.b[1] - self.a[1])
        ang = self.start + t * (self.end - self.start)
        return self.center[0] + self.radius * np.cos(ang), self.center[1] + self.radius * np.sin(ang)


def line(a, b) -> Segment:
    return Segment(tuple(a), tuple(b))


def arc(center, radius: float, start_deg: float, end_deg: float) -> Segment:
    s, e = math.radians(start_deg), math.radians(end_deg)
    c = tuple(center)
    return Segment((c[0] + radius * math.cos(s), c[1] + radius * math.sin(s)),
                   (c[0] + radius * math.cos(e), c[1] + radius * math.sin(e)), c, radius, s, e)


def polyline(points) -> list[Segment]:
    return [line(points[k], points[k + 1]) for k in range(len(points) - 1)]


def curve_points(segments: list[Segment], s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points of the curve made of ``segments`` (joined end to start) at the arc-length
    fractions ``s`` in [0, 1]."""
    lengths = np.array([g.length for g in segments])
    ends = np.concatenate([[0.0], np.cumsum(lengths)]) / lengths.sum()
    x = np.empty_like(s)
    y = np.empty_like(s)
    k = np.clip(np.searchsorted(ends, s, side="right") - 1, 0, len(segments) - 1)
    for m, g in enumerate(segments):
        sel = k == m
        t = (s[sel] - ends[m]) / (ends[m + 1] - ends[m])
        x[sel], y[sel] = g.at(t)
    return x, y


def coons(bottom, right, top, left, xi: np.ndarray, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Transfinite (Coons) interpolation of four curves (each a list of segments): ``bottom``
    and ``top`` run along xi (from the left side to the right side), ``left`` and ``right``
    along eta (from bottom to top). Nodes at the logical coordinates ``xi`` (nx + 1) and
    ``eta`` (ny + 1)."""
    bx, by = curve_points(bottom, xi)
    tx, ty = curve_points(top, xi)
    lx, ly = curve_points(left, eta)
    rx, ry = curve_points(right, eta)
    E, XI = np.meshgrid(eta, xi, indexing="ij")
    out = []
    for b, t, lf, r in ((bx, tx, lx, rx), (by, ty, ly, ry)):
        c00, c10, c01, c11 = b[0], b[-1], t[0], t[-1]
        v = ((1 - E) * b[None, :] + E * t[None, :] + (1 - XI) * lf[:, None] + XI * r[:, None]
             - ((1 - XI) * (1 - E) * c00 + XI * (1 - E) * c10 + (1 - XI) * E * c01 + XI * E * c11))
        out.append(v)
    return out[0], out[1]


def curve_ends(segments: list[Segment]) -> tuple[tuple[float, float], tuple[float, float]]:
    return segments[0].a, segments[-1].b


def _rotate(X, Y, angle_deg: float, about=(0.0, 0.0)):
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    dx, dy = X - about[0], Y - about[1]
    return about[0] + c * dx - s * dy, about[1] + s * dx + c * dy


# --------------------------------------------------------------------------- shapes
def rotated_rectangle(origin, width, height, angle_deg, xi, eta):
    """Rectangle ``width x height`` with its lower-left corner at ``origin``, turned by
    ``angle_deg`` counter-clockwise about that corner."""
    E, XI = np.meshgrid(eta, xi, indexing="ij")
    return _rotate(origin[0] + width * XI, origin[1] + height * E, angle_deg, origin)


def quadrilateral(corners, xi, eta):
    """Bilinear map of the corners (lower-left, lower-right, upper-right, upper-left)."""
    (x0, y0), (x1, y1), (x2, y2), (x3, y3) = corners
    E, XI = np.meshgrid(eta, xi, indexing="ij")
    w00, w10, w11, w01 = (1 - XI) * (1 - E), XI * (1 - E), XI * E, (1 - XI) * E
    return w00 * x0 + w10 * x1 + w11 * x2 + w01 * x3, w00 * y0 + w10 * y1 + w11 * y2 + w01 * y3


def _disk_square(xc, yc, radius):
    """The Calhoun–Helzel–LeVeque map of the logical square [-1, 1]^2 onto the disk of
    ``radius`` about the origin: the square ring ``max(|xc|, |yc|) = d`` goes to four arcs of
    radius ``radius`` through the corners of the square of half-width ``D = radius d / sqrt 2``
    (the outer ring, d = 1, onto the circle itself; small rings onto nearly straight squares)."""
    d = np.maximum(np.abs(xc), np.abs(yc))
    dd = np.where(d > 0, d, 1.0)
    D = radius * d / math.sqrt(2.0)
    R = radius
    centre = D - np.sqrt(R * R - D * D)
    xp = D * np.abs(xc) / dd
    yp = D * np.abs(yc) / dd
    by_x = np.abs(xc) >= np.abs(yc)
    xp = np.where(by_x, centre + np.sqrt(np.maximum(R * R - yp * yp, 0.0)), xp)
    yp = np.where(~by_x, centre + np.sqrt(np.maximum(R * R - xp * xp, 0.0)), yp)
    return np.sign(xc) * xp, np.sign(yc) * yp


def disk(center, radius, xi, eta):
    """Disk of ``radius`` about ``center`` (no singular centre): left, bottom, right and top
    are the quarter arcs facing -x, -y, +x and +y."""
    E, XI = np.meshgrid(2.0 * eta - 1.0, 2.0 * xi - 1.0, indexing="ij")
    X, Y = _disk_square(XI, E, radius)
    return center[0] + X, center[1] + Y


def half_disk(center, radius, angle_deg, xi, eta):
    """Half-disk of ``radius``: the flat side (the diameter through ``center``) is ``top``, the
    round side (left, bottom, right: arcs of 45, 90 and 45 degrees) faces -y, all turned by
    ``angle_deg`` about ``center``. The lower half of :func:`disk`'s map."""
    E, XI = np.meshgrid(eta - 1.0, 2.0 * xi - 1.0, indexing="ij")
    X, Y = _disk_square(XI, E, radius)
    return _rotate(center[0] + X, center[1] + Y, angle_deg, center)


def ring_sector(center, inner_radius, outer_radius, start_deg, end_deg, xi, eta):
    """Ring sector: ``left`` the inner arc, ``right`` the outer one, ``bottom`` the ray at
    ``start_deg``, ``top`` the ray at ``end_deg`` (> start; radius along xi and angle along eta
    keep the cells counter-clockwise). A full ring: end = start + 360, bottom and top periodic."""
    E, XI = np.meshgrid(eta, xi, indexing="ij")
    ang = np.radians(start_deg + E * (end_deg - start_deg))
    r = inner_radius + XI * (outer_radius - inner_radius)
    return center[0] + r * np.cos(ang), center[1] + r * np.sin(ang)


def rounded_bar_curves(width, length):
    """The four curves of a bar of ``width`` (along x) and straight ``length`` above a nose of
    radius ``width / 2`` facing -y, the nose's centre at the origin: ``bottom`` the 90 degree
    arc at the tip, ``left``/``right`` a 45 degree arc then the straight flank, ``top`` the
    flat end at y = length."""
    r = 0.5 * width
    bottom = [arc((0, 0), r, 225.0, 315.0)]
    right = [arc((0, 0), r, 315.0, 360.0), line((r, 0.0), (r, length))]
    left = [arc((0, 0), r, 225.0, 180.0), line((-r, 0.0), (-r, length))]
    top = [line((-r, length), (r, length))]
    return bottom, right, top, left


# --------------------------------------------------------------------------- grid quality
@dataclass(frozen=True)
class GridGeometry:
    """Face normals, face lengths and cell areas of a mapped grid with nodes ``X, Y``
    (ny + 1, nx + 1).

    ``xi_normal`` (2, ny, nx + 1): unit normal of the faces between cells ``i - 1`` and ``i``
    of row ``j`` (pointing to increasing i); ``xi_length`` (ny, nx + 1) m. ``eta_normal``
    (2, ny + 1, nx), ``eta_length`` (ny + 1, nx): the faces between rows (pointing to
    increasing j). ``area`` (ny, nx) m^2 (per unit depth), the signed shoelace area of each
    cell (> 0 for a counter-clockwise cell). Centroids (ny, nx) m.
    """

    X: np.ndarray
    Y: np.ndarray
    xi_normal: np.ndarray
    xi_length: np.ndarray
    eta_normal: np.ndarray
    eta_length: np.ndarray
    area: np.ndarray
    centroid_x: np.ndarray
    centroid_y: np.ndarray

    @classmethod
    def of(cls, X: np.ndarray, Y: np.ndarray) -> GridGeometry:
        # xi faces run from node (j, i) to (j + 1, i): normal = (dy, -dx) / L points to +i
        dx = X[1:, :] - X[:-1, :]
        dy = Y[1:, :] - Y[:-1, :]
        xl = np.hypot(dx, dy)
        xn = np.stack([dy, -dx]) / np.where(xl > 0, xl, 1.0)
        # eta faces run from node (j, i) to (j, i + 1): normal = (-dy, dx) / L points to +j
        ex = X[:, 1:] - X[:, :-1]
        ey = Y[:, 1:] - Y[:, :-1]
        el = np.hypot(ex, ey)
        en = np.stack([-ey, ex]) / np.where(el > 0, el, 1.0)
        x0, x1, x2, x3 = X[:-1, :-1], X[:-1, 1:], X[1:, 1:], X[1:, :-1]
        y0, y1, y2, y3 = Y[:-1, :-1], Y[:-1, 1:], Y[1:, 1:], Y[1:, :-1]
        area = 0.5 * ((x0 - x2) * (y1 - y3) - (x1 - x3) * (y0 - y2))
        # centroid: the two triangles (0, 1, 2) and (0, 2, 3), weighted by their signed areas
        a1 = 0.5 * ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0))
        a2 = 0.5 * ((x2 - x0) * (y3 - y0) - (x3 - x0) * (y2 - y0))
        tot = np.where(a1 + a2 != 0, a1 + a2, 1.0)
        cx = (a1 * (x0 + x1 + x2) + a2 * (x0 + x2 + x3)) / (3.0 * tot)
        cy = (a1 * (y0 + y1 + y2) + a2 * (y0 + y2 + y3)) / (3.0 * tot)
        return cls(X, Y, xn, xl, en, el, area, cx, cy)

    @property
    def cells(self) -> tuple[int, int]:
        return self.X.shape[1] - 1, self.X.shape[0] - 1

    def time_step_size(self) -> np.ndarray:
        """Per cell, the length that sets the time step (m): its area over its longest face
        (a wave crossing a face of length L into the cell of area A moves its front by
        c dt L / A of the cell)."""
        longest = np.maximum.reduce([self.xi_length[:, :-1], self.xi_length[:, 1:],
                                     self.eta_length[:-1, :], self.eta_length[1:, :]])
        return self.area / longest


def boundary_ring(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """The boundary nodes counter-clockwise (bottom, right, top, left), each once: (m, 2) m."""
    return np.concatenate([np.stack([X[0, :], Y[0, :]], 1), np.stack([X[1:, -1], Y[1:, -1]], 1),
                           np.stack([X[-1, -2::-1], Y[-1, -2::-1]], 1), np.stack([X[-2:0:-1, 0], Y[-2:0:-1, 0]], 1)])


def grid_problems(X: np.ndarray, Y: np.ndarray, where: str) -> list[str]:
    """What is wrong with the grid of nodes ``X, Y`` (ny + 1, nx + 1): non-finite nodes, a
    folded, inverted or zero-area cell (a corner where the cell turns clockwise: each of the
    four corner cross products must be positive), a self-intersecting boundary (shapely). Each
    problem names the cell or the point; ``where`` prefixes the messages (the scenario key)."""
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(Y))):
        j, i = np.argwhere(~(np.isfinite(X) & np.isfinite(Y)))[0]
        return [f"{where}: node (i={i}, j={j}) is not finite"]
    out = []
    c = np.stack([X, Y])
    p = [c[:, :-1, :-1], c[:, :-1, 1:], c[:, 1:, 1:], c[:, 1:, :-1]]  # counter-clockwise corners
    scale = max(float(np.ptp(X)), float(np.ptp(Y)), 1e-300)
    worst = None
    for k in range(4):
        a, b, d = p[k], p[(k + 1) % 4], p[(k - 1) % 4]
        cross = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0])
        bad = cross <= 1e-14 * scale * scale
        if np.any(bad):
            j, i = np.argwhere(bad)[0]
            worst = (i, j, float(cross[j, i]))
            break
    if worst is not None:
        i, j, cr = worst
        kind = "zero-area" if abs(cr) <= 1e-14 * scale * scale else "folded or inverted (a corner turns clockwise)"
        out.append(f"{where}: cell (i={i}, j={j}) near ({X[j, i]:.6g}, {Y[j, i]:.6g}) m is {kind}; "
                   "allowed: every cell counter-clockwise (left, bottom, right, top in order) with positive area")
    from shapely.geometry import LinearRing
    from shapely.validation import explain_validity

    ring = boundary_ring(X, Y)
    # a grid closed on itself (a full ring: left = right, or bottom = top) has a seam, not a boundary
    periodic = np.allclose(c[:, :, 0], c[:, :, -1]) or np.allclose(c[:, 0, :], c[:, -1, :])
    if not periodic and not LinearRing(ring).is_simple:
        from shapely.geometry import Polygon

        out.append(f"{where}: the boundary intersects itself ({explain_validity(Polygon(ring))}); allowed: a "
                   "boundary that goes once around the body")
    return out


# --------------------------------------------------------------------------- from the scenario
def _curve(pieces) -> list[Segment]:
    out: list[Segment] = []
    for p in pieces:
        if p.kind == "polyline":
            out += polyline(p.points)
        else:
            out.append(arc(p.center, p.radius, p.start_angle, p.end_angle))
    return out


def patch_curves(shape):
    """The four curves (bottom, right, top, left) of a ``patch`` or ``rounded_bar`` shape."""
    if shape.kind == "patch":
        return tuple(_curve(getattr(shape, k)) for k in ("bottom", "right", "top", "left"))
    return rounded_bar_curves(shape.width, shape.length)


def curve_problems(shape, where: str) -> list[str]:
    """Patch curves that do not join: pieces end to start, curves at the four corners."""
    if shape.kind != "patch":
        return []
    curves = dict(zip(("bottom", "right", "top", "left"), patch_curves(shape)))
    size = max(g.length for c in curves.values() for g in c)
    tol = 1e-9 * size
    out = []
    for name, c in curves.items():
        for k in range(len(c) - 1):
            if math.dist(c[k].b, c[k + 1].a) > tol:
                out.append(f"{where}.{name}: piece {k} ends at {c[k].b} but piece {k + 1} starts at {c[k + 1].a}; "
                           "allowed: pieces that join end to start")
    ends = {k: curve_ends(c) for k, c in curves.items()}
    for corner, (ca, ia), (cb, ib) in (("lower-left", ("bottom", 0), ("left", 0)),
                                       ("lower-right", ("bottom", 1), ("right", 0)),
                                       ("upper-right", ("top", 1), ("right", 1)),
                                       ("upper-left", ("top", 0), ("left", 1))):
        pa, pb = ends[ca][ia], ends[cb][ib]
        if math.dist(pa, pb) > tol:
            out.append(f"{where}: the {ca} and {cb} curves do not meet at the {corner} corner ({pa} vs {pb}); "
                       f"allowed: {ca} and {cb} from the same point")
    return out


def load_node_file(path: str) -> np.ndarray:
    """The node array of a ``file`` shape, (2, ny + 1, nx + 1) float64: a ``.npy`` array, or a
    gmsh mesh (``.msh``, :mod:`.gmsh_grids`); ValueError naming what is wrong."""
    if path.lower().endswith(".msh"):
        from .gmsh_grids import load_gmsh_grid

        a = load_gmsh_grid(path)
    else:
        try:
            a = np.load(path, allow_pickle=False)
        except (OSError, ValueError) as e:
            raise ValueError(f"cannot read {path!r} as a .npy array ({e})") from None
    if a.ndim != 3 or a.shape[0] != 2 or a.shape[1] < 3 or a.shape[2] < 3:
        raise ValueError(f"{path!r} holds an array of shape {a.shape}; allowed: (2, ny + 1, nx + 1) with nx, ny >= 2")
    if not np.issubdtype(a.dtype, np.floating) and not np.issubdtype(a.dtype, np.integer):
        raise ValueError(f"{path!r} holds {a.dtype} values; allowed: numbers (m)")
    return np.ascontiguousarray(a, dtype=np.float64)


def logical_coordinates(model) -> tuple[np.ndarray, np.ndarray]:
    """The stretched logical node coordinates (xi (nx + 1), eta (ny + 1)) of a mapped body."""
    nx, ny = model.cells
    xi, eta = stretched(nx), stretched(ny)
    for st in model.stretch:
        if st.side in ("left", "right"):
            xi = stretched(nx, st.ratio, st.side == "left")
        else:
            eta = stretched(ny, st.ratio, st.side == "bottom")
    return xi, eta


def mapped_nodes(model) -> tuple[np.ndarray, np.ndarray]:
    """Node coordinates ``(X, Y)`` (ny + 1, nx + 1), m, of a ``kind = "mapped"`` body."""
    sh = model.shape
    if sh.kind == "file":
        a = load_node_file(sh.path)
        return a[0].copy(), a[1].copy()
    xi, eta = logical_coordinates(model)
    if sh.kind == "rotated_rectangle":
        return rotated_rectangle(sh.origin, sh.width, sh.height, sh.angle, xi, eta)
    if sh.kind == "quadrilateral":
        return quadrilateral(sh.corners, xi, eta)
    if sh.kind == "disk":
        return disk(sh.center, sh.radius, xi, eta)
    if sh.kind == "half_disk":
        return half_disk(sh.center, sh.radius, sh.angle, xi, eta)
    if sh.kind == "ring_sector":
        return ring_sector(sh.center, sh.inner_radius, sh.outer_radius, sh.start_angle, sh.end_angle, xi, eta)
    X, Y = coons(*patch_curves(sh), xi, eta)
    if sh.kind == "rounded_bar":
        X, Y = _rotate(X + sh.nose_center[0], Y + sh.nose_center[1], sh.angle, sh.nose_center)
    return X, Y
