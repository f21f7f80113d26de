"""First-order Godunov sweeps of the linear elastic velocity–stress system (plane strain).

The body state ``q`` has shape ``(NQ, ny, nx)`` (see :mod:`simcontact.state`); a 1D layer is the
same array with ``ny = 1`` and only the x sweep. Each sweep solves, at every face, the exact
Riemann problem of two decoupled acoustic systems: the P wave (normal velocity, normal stress,
impedance ``Z1 = rho c1``) and the S wave (tangential velocity, shear stress, ``Z2 = rho c2``)::

      cell i        face i+1/2        cell i+1
    (v_L, s_L)   <- c |  | c ->      (v_R, s_R)
                 v* = (v_L + v_R)/2 + (s_R - s_L)/(2 Z)
                 s* = (s_L + s_R)/2 + Z (v_R - v_L)/2

The faces on the body's sides take their velocity and traction from the boundary stage
(arrays ``w_side``, ``t_side`` of shape ``(2, n_points)``, traction ``t = sigma . n`` with the
outward normal ``n``): every boundary kind enters the scheme the same way.
Stable for ``dt c1 / dx <= 1`` in each sweep (dimensional splitting).

Layout for speed (issue 8): a sweep is two passes per row of faces, first the star states of the
whole row into a small scratch row (the state only read), then the cell update (each cell read
and written once): a loop that updated a cell next to the reads of its neighbour would carry a
dependence from one cell to the next and not vectorise. The kernels take a range of rows and
release the GIL, so that :mod:`simcontact.threads` can run row chunks on several threads
(the y sweep's faces between chunks are computed first, from the state before the sweep); every
face and cell value is computed with the same arithmetic either way, so serial and threaded
results are identical.

The 2D first-order step is one march up the rows (:func:`y_march_kernel` with ``interleave_x``): row
j + 1 is x-swept just before the y faces under it are needed. On long rows each row's work is a
single loop over its cells (:func:`_one_pass_row`: x faces two rows ahead, x update of the next
row, y faces and y update of this row, displacement), so that the rows ahead stream in from
memory while the arithmetic runs on the rows in cache; as separate loops, the loops on cached
rows left the memory idle and time per cell grew ~45 % from 200^2 to 800^2 cells.

Arguments come grouped: ``mat = (rho, lam, mu)`` (kg/m^3, Pa, Pa), ``x_sides = (w_left,
t_left, w_right, t_right)`` the left (n = -x) and right (n = +x) sides' velocities (m/s) and
tractions (Pa), each (2, ny). What a march does (interleave the x sweep, the plastic return,
the displacement) is chosen when the kernel is picked (:func:`y_march_kernel`), not read at run
time: a variant without plasticity holds no plastic code.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2
from .diagnostics import displacement_range
from .plastic import return_cells

# Rows at least this long do the fused march's work for a row in one loop (_one_pass_row): its
# vectorised loop starts with ~400 runtime alias checks (~350 ns), which shorter rows do not
# repay (measured on the project's machine: slower up to ~480 cells, 25-30 % faster per cell at 800
# and 1600).
ONE_PASS_MIN_CELLS = 512


@njit(cache=True, inline="always", error_model="numpy")
def _star(vl, vr, sl, sr, z):
    """Star state ``(v*, s*)`` of the acoustic Riemann problem between a left state
    ``(vl, sl)`` and a right state ``(vr, sr)`` (m/s, Pa) of impedance ``z`` (Pa s/m): the P wave
    with the normal velocity and stress, the S wave with the tangential ones (module sketch)."""
    return 0.5 * (vl + vr) + 0.5 * (sr - sl) / z, 0.5 * (sl + sr) + 0.5 * z * (vr - vl)


@njit(cache=True, inline="always", error_model="numpy")
def _update_factors(mat, h, dt):
    """``dt/h`` times 1/rho, lam + 2 mu, lam and mu: the cell update's factors for cell size
    ``h`` (m) and step ``dt`` (s)."""
    rho, lam, mu = mat
    return dt / (rho * h), dt * (lam + 2.0 * mu) / h, dt * lam / h, dt * mu / h


@njit(cache=True, inline="always", error_model="numpy")
def _impedances(mat):
    """P and S impedances ``(z1, z2)`` (Pa s/m) of ``mat = (rho, lam, mu)``."""
    rho, lam, mu = mat
    return np.sqrt(rho * (lam + 2.0 * mu)), np.sqrt(rho * mu)


@njit(cache=True, nogil=True, error_model="numpy")
def x_rows(q, j0, j1, mat, dx, dt, x_sides, faces):
    """Advance rows ``j0 .. j1 - 1`` of ``q`` by ``dt`` with the x-direction operator, in place.

    Parameters
    ----------
    q : (NQ, ny, nx) float64 — velocities m/s, stresses Pa.
    j0, j1 : first and one-past-last row.
    mat : (rho, lam, mu), density kg/m^3, Lame constants Pa.
    dx, dt : cell size m, time step s.
    x_sides : (w_left, t_left, w_right, t_right), each (2, ny): boundary velocity (m/s) and
        traction (Pa) on the left (n = -x) and right (n = +x) sides.
    faces : (4, nx + 1) float64 scratch, the star states (v1*, s11*, v2*, s12*) of one row.
    """
    nx = q.shape[2]
    z1, z2 = _impedances(mat)
    a_v, a_p, a_l, a_s = _update_factors(mat, dx, dt)
    for j in range(j0, j1):
        _x_side_faces(j, x_sides, faces)
        for i in range(nx - 1):
            _x_face(q, j, i, faces, z1, z2)
        for i in range(nx):
            _x_cell(q, j, i, faces, a_v, a_p, a_l, a_s)


@njit(cache=True, inline="always", error_model="numpy")
def _x_side_faces(j, x_sides, f):
    """Faces 0 and nx of row j's x faces ``f`` (4, nx + 1) from the side velocities and
    tractions: t = sigma.n with n = -x on the left (sigma_xx = -t_x, sigma_xy = -t_y), +x on
    the right."""
    w_left, t_left, w_right, t_right = x_sides
    nx = f.shape[1] - 1
    f[0, 0] = w_left[0, j]
    f[1, 0] = -t_left[0, j]
    f[2, 0] = w_left[1, j]
    f[3, 0] = -t_left[1, j]
    f[0, nx] = w_right[0, j]
    f[1, nx] = t_right[0, j]
    f[2, nx] = w_right[1, j]
    f[3, nx] = t_right[1, j]


@njit(cache=True, inline="always", error_model="numpy")
def _x_face(q, j, i, f, z1, z2):
    """Star state (v1*, s11*, v2*, s12*) of the x face between cells i and i + 1 of row j into
    ``f[:, i + 1]``."""
    f[0, i + 1], f[1, i + 1] = _star(q[V1, j, i], q[V1, j, i + 1], q[S11, j, i], q[S11, j, i + 1], z1)
    f[2, i + 1], f[3, i + 1] = _star(q[V2, j, i], q[V2, j, i + 1], q[S12, j, i], q[S12, j, i + 1], z2)


@njit(cache=True, inline="always", error_model="numpy")
def _x_cell(q, j, i, f, a_v, a_p, a_l, a_s):
    """x update of cell i of row j from its faces ``f[:, i]``, ``f[:, i + 1]``; ``a_*`` are dt/dx
    times 1/rho, lam + 2 mu, lam and mu."""
    dvp = f[0, i + 1] - f[0, i]
    q[V1, j, i] += a_v * (f[1, i + 1] - f[1, i])
    q[V2, j, i] += a_v * (f[3, i + 1] - f[3, i])
    q[S11, j, i] += a_p * dvp
    q[S22, j, i] += a_l * dvp
    q[S33, j, i] += a_l * dvp
    q[S12, j, i] += a_s * (f[2, i + 1] - f[2, i])


@njit(cache=True, inline="always", error_model="numpy")
def _xy_cell(q, j, i, xf, yf, z, xa, ya):
    """Cell i of two rows: the x update of row j + 1 from its faces ``xf`` (:func:`_x_cell`),
    the y face between rows j and j + 1 from that result (:func:`y_faces`), and the y update of
    row j from it and the face below, ``yf[:, i]``, which it then replaces. ``z = (z1, z2)``,
    ``xa``, ``ya`` the x and y update factors of :func:`_update_factors`. Returns row j's new
    velocity (v1, v2). The same arithmetic as the separate passes, so the same bits."""
    z1, z2 = z
    xv, xp, xl, xs = xa
    yv, yp, yl, ys = ya
    dvp = xf[0, i + 1] - xf[0, i]
    v1u = q[V1, j + 1, i] + xv * (xf[1, i + 1] - xf[1, i])
    v2u = q[V2, j + 1, i] + xv * (xf[3, i + 1] - xf[3, i])
    s11u = q[S11, j + 1, i] + xp * dvp
    s22u = q[S22, j + 1, i] + xl * dvp
    q[S33, j + 1, i] += xl * dvp
    s12u = q[S12, j + 1, i] + xs * (xf[2, i + 1] - xf[2, i])
    q[V1, j + 1, i] = v1u
    q[V2, j + 1, i] = v2u
    q[S11, j + 1, i] = s11u
    q[S22, j + 1, i] = s22u
    q[S12, j + 1, i] = s12u
    vl = q[V2, j, i]
    sl = q[S22, j, i]
    b0, b1 = _star(vl, v2u, sl, s22u, z1)
    wl = q[V1, j, i]
    tl = q[S12, j, i]
    b2, b3 = _star(wl, v1u, tl, s12u, z2)
    dvp = b0 - yf[0, i]
    v2 = vl + yv * (b1 - yf[1, i])
    v1 = wl + yv * (b3 - yf[3, i])
    q[V2, j, i] = v2
    q[V1, j, i] = v1
    q[S22, j, i] = sl + yp * dvp
    q[S11, j, i] += yl * dvp
    q[S33, j, i] += yl * dvp
    q[S12, j, i] = tl + ys * (b2 - yf[2, i])
    yf[0, i] = b0
    yf[1, i] = b1
    yf[2, i] = b2
    yf[3, i] = b3
    return v1, v2


@njit(cache=True, nogil=True, error_model="numpy")
def _one_pass_row(q, j, xc, xn, yf, z, xa, ya, displacement, u, dt):
    """One loop over the cells of row j doing: the x faces of row j + 2 (into ``xn``), the x
    update of row j + 1 (its faces ``xc``), the y faces between rows j and j + 1 and the y
    update of row j (the face row below in ``yf``, replaced), and with ``displacement`` row j's
    ``u += dt v`` (``u`` (2, ny, nx) m). The rows ahead then stream in from memory while the
    rows in cache are computed on, instead of in loops of their own. ``z``, ``xa``, ``ya`` as in
    :func:`_xy_cell`. (``displacement`` is a constant of each march variant; read once per row.)"""
    nx = q.shape[2]
    z1, z2 = z
    if displacement:
        for i in range(nx - 1):
            _x_face(q, j + 2, i, xn, z1, z2)
            v1, v2 = _xy_cell(q, j, i, xc, yf, z, xa, ya)
            u[0, j, i] += dt * v1
            u[1, j, i] += dt * v2
    else:
        for i in range(nx - 1):
            _x_face(q, j + 2, i, xn, z1, z2)
            _xy_cell(q, j, i, xc, yf, z, xa, ya)
    v1, v2 = _xy_cell(q, j, nx - 1, xc, yf, z, xa, ya)
    if displacement:
        u[0, j, nx - 1] += dt * v1
        u[1, j, nx - 1] += dt * v2


@njit(cache=True, nogil=True, error_model="numpy")
def y_faces(q, j, mat, row):
    """Star states (v2*, s22*, v1*, s12*) of the faces between rows ``j`` and ``j + 1`` into
    ``row`` (4, nx); ``mat = (rho, lam, mu)``."""
    z1, z2 = _impedances(mat)
    for i in range(q.shape[2]):
        row[0, i], row[1, i] = _star(q[V2, j, i], q[V2, j + 1, i], q[S22, j, i], q[S22, j + 1, i], z1)
        row[2, i], row[3, i] = _star(q[V1, j, i], q[V1, j + 1, i], q[S12, j, i], q[S12, j + 1, i], z2)


@njit(cache=True, nogil=True, error_model="numpy")
def y_side_faces(w_bottom, t_bottom, w_top, t_top, bottom, top):
    """Face rows of the bottom (n = -y) and top (n = +y) sides from the boundary velocity and
    traction (2, nx): ``sigma_yy = -t_y`` and ``sigma_xy = -t_x`` below, ``+t`` above."""
    for i in range(bottom.shape[1]):
        bottom[0, i] = w_bottom[1, i]
        bottom[1, i] = -t_bottom[1, i]
        bottom[2, i] = w_bottom[0, i]
        bottom[3, i] = -t_bottom[0, i]
        top[0, i] = w_top[1, i]
        top[1, i] = t_top[1, i]
        top[2, i] = w_top[0, i]
        top[3, i] = t_top[0, i]


@njit(cache=True, inline="always", error_model="numpy")
def _y_march(interleave_x, plastic, displacement, q, j0, j1, mat, dx, dy, dt, ends, scratch, x_sides, cells,
             plastic_law):
    """Advance rows ``j0 .. j1 - 1`` by ``dt`` with the y-direction operator, in place,
    marching up. The flags are constants of each variant (:func:`y_march_kernel`).

    ``ends = (below, above)``, each (4, nx): the faces under row ``j0`` and over row ``j1 - 1``,
    taken from the state before the sweep (a side, or the faces between row chunks: read only).
    ``scratch = (march, x_faces)``: ``march`` (2, 4, nx), the face row under the row being
    updated, and the next; ``x_faces`` (2, 4, nx + 1), the x faces of two rows.

    ``interleave_x``: the x sweep of the step is done in the same march (one pass over the
    state instead of two, for memory bandwidth): row ``j + 1`` is x-swept just before the faces
    between rows ``j`` and ``j + 1`` are computed. The end rows ``j0`` and ``j1 - 1`` must have been
    x-swept before (they are what the y boundary stages read); ``dx`` and ``x_sides`` as in
    :func:`x_rows`. Rows of at least :data:`ONE_PASS_MIN_CELLS` cells do all of a row's work
    in one loop (:func:`_one_pass_row`). The result is that of the x sweep followed by the y
    sweep, to the bit.

    The step's cell-by-cell stages can run in the same march, on each row right after its last
    update (no later sweep reads it again): ``plastic``, the radial return of
    :func:`.plastic.return_cells` (``plastic_law = (yield_stress, cell_volume)``, Pa and m^3),
    and ``displacement``, ``u += dt v``; ``cells = (flat, u, eps_p, yielding)``: ``q`` as
    (NQ, n_cells), ``u`` (2, n_cells) m, ``eps_p`` and ``yielding`` (n_cells,). Returns the
    plastic work (J), 0 without ``plastic``.
    """
    below, above = ends
    march, x_faces = scratch
    flat, u, eps_p, yielding = cells
    yield_stress, cell_volume = plastic_law
    mu = mat[2]
    nx = q.shape[2]
    z1, z2 = _impedances(mat)
    a_v, a_p, a_l, a_s = _update_factors(mat, dy, dt)
    xa = _update_factors(mat, dx, dt)
    xv, xp, xl, xs = xa
    u_rows = u.reshape(2, q.shape[1], nx)
    one_pass = interleave_x and nx >= ONE_PASS_MIN_CELLS
    xc = x_faces[0]  # x faces of the next row to x-sweep
    xn = x_faces[1]  # and of the one after
    if one_pass and j0 + 1 < j1 - 1:
        _x_side_faces(j0 + 1, x_sides, xc)
        for i in range(nx - 1):
            _x_face(q, j0 + 1, i, xc, z1, z2)
    work = 0.0
    row_yielded = False  # the row below yielded: the return goes straight to this row
    # the face row under row j: the one-pass rows update it in place, the others alternate
    # between the two rows of ``march``
    k = 0
    if one_pass:
        march[0, :, :] = below
        fa = march[0]
    else:
        fa = below
    for j in range(j0, j1):
        if one_pass and j + 2 < j1 - 1:
            _x_side_faces(j + 2, x_sides, xn)
            _one_pass_row(q, j, xc, xn, fa, (z1, z2), xa, (a_v, a_p, a_l, a_s), displacement, u_rows, dt)
            xc, xn = xn, xc
        else:
            if j < j1 - 1:
                if one_pass and j + 1 < j1 - 1:
                    # the one-pass rows (or the start) already left row j + 1's x faces in xc
                    for i in range(nx):
                        _x_cell(q, j + 1, i, xc, xv, xp, xl, xs)
                elif interleave_x and j + 1 < j1 - 1:
                    x_rows(q, j + 1, j + 2, mat, dx, dt, x_sides, xn)
                fb = march[1 - k]
                y_faces(q, j, mat, fb)
            else:
                fb = above
            for i in range(nx):
                dvp = fb[0, i] - fa[0, i]
                q[V2, j, i] += a_v * (fb[1, i] - fa[1, i])
                q[V1, j, i] += a_v * (fb[3, i] - fa[3, i])
                q[S22, j, i] += a_p * dvp
                q[S11, j, i] += a_l * dvp
                q[S33, j, i] += a_l * dvp
                q[S12, j, i] += a_s * (fb[2, i] - fa[2, i])
            fa = fb
            k = 1 - k
            if displacement:
                displacement_range(flat, u, dt, j * nx, (j + 1) * nx)
        if plastic:
            w, row_yielded = return_cells(flat, j * nx, (j + 1) * nx, mu, yield_stress, eps_p, yielding,
                                          cell_volume, row_yielded)
            work += w
    return work


def _march_variant(interleave_x, plastic, displacement):
    # a compiled entry point per static choice: numba folds the constant flags and prunes the
    # dead branches (numba's on-disk cache keys a closure by the values it closes over)
    @njit(cache=True, nogil=True, error_model="numpy")
    def y_march(q, j0, j1, mat, dx, dy, dt, ends, scratch, x_sides, cells, plastic_law):
        return _y_march(interleave_x, plastic, displacement, q, j0, j1, mat, dx, dy, dt, ends, scratch, x_sides,
                        cells, plastic_law)

    return y_march


_MARCH_VARIANTS = {(i, p, d): _march_variant(i, p, d) for i in (False, True) for p in (False, True)
                   for d in (False, True)}


def y_march_kernel(interleave_x: bool, plastic: bool, displacement: bool):
    """The y march compiled for these static choices (see :func:`_y_march`), called as
    ``kernel(q, j0, j1, mat, dx, dy, dt, ends, scratch, x_sides, cells, plastic_law)``; returns
    the plastic work (J)."""
    return _MARCH_VARIANTS[(bool(interleave_x), bool(plastic), bool(displacement))]
