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
and written once). One fused loop that updates a cell next to the reads of its neighbour defeats
LLVM's vectoriser. The kernels take a range of rows and release the GIL, so that
:mod:`simcontact.kernels.threads` can run row chunks on several threads (the y sweep's faces
between chunks are computed first, from the state before the sweep); every face and cell value
is computed with the same arithmetic either way, so serial and threaded results are identical.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2
from .diagnostics import displacement_range
from .plastic import return_cells


@njit(cache=True, nogil=True, error_model="numpy")
def x_rows(q, j0, j1, rho, lam, mu, dx, dt, w_left, t_left, w_right, t_right, faces):
    """Advance rows ``j0 .. j1 - 1`` of ``q`` by ``dt`` with the x-direction operator, in place.

    Parameters
    ----------
    q : (NQ, ny, nx) float64 — velocities m/s, stresses Pa.
    j0, j1 : first and one-past-last row.
    rho, lam, mu : density kg/m^3, Lame constants Pa.
    dx, dt : cell size m, time step s.
    w_left, t_left, w_right, t_right : (2, ny) boundary velocity (m/s) and traction (Pa)
        on the left (n = -x) and right (n = +x) sides.
    faces : (4, nx + 1) float64 scratch, the star states (v1*, s11*, v2*, s12*) of one row.
    """
    nx = q.shape[2]
    m = lam + 2.0 * mu
    z1 = np.sqrt(rho * m)
    z2 = np.sqrt(rho * mu)
    a_v = dt / (rho * dx)
    a_p = dt * m / dx
    a_l = dt * lam / dx
    a_s = dt * mu / dx
    f = faces
    for j in range(j0, j1):
        # left boundary face: t = sigma.n with n = -x, so sigma_xx = -t_x, sigma_xy = -t_y
        f[0, 0] = w_left[0, j]
        f[1, 0] = -t_left[0, j]
        f[2, 0] = w_left[1, j]
        f[3, 0] = -t_left[1, j]
        for i in range(nx - 1):
            vl = q[V1, j, i]
            vr = q[V1, j, i + 1]
            sl = q[S11, j, i]
            sr = q[S11, j, i + 1]
            f[0, i + 1] = 0.5 * (vl + vr) + 0.5 * (sr - sl) / z1
            f[1, i + 1] = 0.5 * (sl + sr) + 0.5 * z1 * (vr - vl)
            vl = q[V2, j, i]
            vr = q[V2, j, i + 1]
            sl = q[S12, j, i]
            sr = q[S12, j, i + 1]
            f[2, i + 1] = 0.5 * (vl + vr) + 0.5 * (sr - sl) / z2
            f[3, i + 1] = 0.5 * (sl + sr) + 0.5 * z2 * (vr - vl)
        f[0, nx] = w_right[0, j]
        f[1, nx] = t_right[0, j]
        f[2, nx] = w_right[1, j]
        f[3, nx] = t_right[1, j]
        for i in range(nx):
            dvp = f[0, i + 1] - f[0, i]
            q[V1, j, i] += a_v * (f[1, i + 1] - f[1, i])
            q[V2, j, i] += a_v * (f[3, i + 1] - f[3, i])
            q[S11, j, i] += a_p * dvp
            q[S22, j, i] += a_l * dvp
            q[S33, j, i] += a_l * dvp
            q[S12, j, i] += a_s * (f[2, i + 1] - f[2, i])


@njit(cache=True, nogil=True, error_model="numpy")
def y_faces(q, j, rho, lam, mu, row):
    """Star states (v2*, s22*, v1*, s12*) of the faces between rows ``j`` and ``j + 1`` into
    ``row`` (4, nx)."""
    z1 = np.sqrt(rho * (lam + 2.0 * mu))
    z2 = np.sqrt(rho * mu)
    for i in range(q.shape[2]):
        vl = q[V2, j, i]
        vr = q[V2, j + 1, i]
        sl = q[S22, j, i]
        sr = q[S22, j + 1, i]
        row[0, i] = 0.5 * (vl + vr) + 0.5 * (sr - sl) / z1
        row[1, i] = 0.5 * (sl + sr) + 0.5 * z1 * (vr - vl)
        vl = q[V1, j, i]
        vr = q[V1, j + 1, i]
        sl = q[S12, j, i]
        sr = q[S12, j + 1, i]
        row[2, i] = 0.5 * (vl + vr) + 0.5 * (sr - sl) / z2
        row[3, i] = 0.5 * (sl + sr) + 0.5 * z2 * (vr - vl)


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


@njit(cache=True, nogil=True, error_model="numpy")
def y_rows(q, j0, j1, rho, lam, mu, dy, dt, below, above, march, interleave_x, dx, w_left, t_left,
           w_right, t_right, x_faces, cells, plastic, yield_stress, eps_p, yielding, cell_volume,
           displacement, u):
    """Advance rows ``j0 .. j1 - 1`` by ``dt`` with the y-direction operator, in place,
    marching up.

    ``below`` / ``above`` (4, nx) are the faces under row ``j0`` and over row ``j1 - 1``, taken
    from the state before the sweep (a side, or the faces between row chunks: read only);
    ``march`` (2, 4, nx) is scratch, the two rows of faces of the march used in turn.

    ``interleave_x``: the x sweep of the step is done in the same march (one pass over the
    state instead of two, for memory bandwidth): row ``j + 1`` is x-swept just before the faces
    between rows ``j`` and ``j + 1`` are computed. The end rows ``j0`` and ``j1 - 1`` must have been
    x-swept before (they are what the y boundary stages read); ``dx``, the left / right side
    velocities and tractions and ``x_faces`` (4, nx + 1) as in :func:`x_rows`. The result is
    that of the x sweep followed by the y sweep, to the bit.

    The step's cell-by-cell stages can run in the same march, on each row right after its last
    update (no later sweep reads it again): ``plastic``, the radial return of
    :func:`.plastic.return_cells` (``yield_stress`` Pa, ``eps_p`` and ``yielding`` (n_cells,),
    ``cell_volume`` m^3), and ``displacement``, ``u += dt v`` with ``u`` (2, n_cells) m; ``cells``
    is ``q`` as (NQ, n_cells). Returns the plastic work (J), 0 without ``plastic``.
    """
    nx = q.shape[2]
    m = lam + 2.0 * mu
    a_v = dt / (rho * dy)
    a_p = dt * m / dy
    a_l = dt * lam / dy
    a_s = dt * mu / dy
    work = 0.0
    row_yielded = False  # the row below yielded: the return goes straight to this row
    fa = below
    for j in range(j0, j1):
        if j < j1 - 1:
            if interleave_x and j + 1 < j1 - 1:
                x_rows(q, j + 1, j + 2, rho, lam, mu, dx, dt, w_left, t_left, w_right, t_right, x_faces)
            fb = march[(j - j0) % 2]
            y_faces(q, j, rho, lam, mu, fb)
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
        if plastic:
            w, row_yielded = return_cells(cells, j * nx, (j + 1) * nx, mu, yield_stress, eps_p, yielding,
                                          cell_volume, row_yielded)
            work += w
        if displacement:
            displacement_range(cells, u, dt, j * nx, (j + 1) * nx)
    return work
