"""Second-order (wave-propagation, limited) sweeps on a mapped grid, with capacity.

Each face's Riemann problem is the first-order one of :mod:`.mapped` (rotated into the face's
frame ``(n, t)``); its jump splits into four waves as on the rectangle (:mod:`.godunov2`): P
left/right, strength ``a`` on ``(vn, tn)`` with eigenvector ``(1, +/-Z1)`` and ``lam/(lam + 2 mu)``
of the normal-stress jump in ``sigma_tt`` and ``sigma_zz``; S left/right on ``(vt, tt)`` with
``(1, +/-Z2)``. LeVeque's high-resolution correction (FVMHP ch. 23: capacity-form differencing)
adds at each interior face the flux ``L F~``, written back in Cartesian components::

    F~ = sum_p 1/2 c_p (1 - nu_p) phi(theta_p) a_p r_p,
    nu_p = dt c_p L (1/A_behind + 1/A_ahead) / 2   (the Courant number with the face length and
                                                    the mean capacity of the two cells)

``theta_p`` is the strength of the same wave family at the upwind face of the same sweep over
this face's (strengths in neighbouring face frames: the frames turn smoothly with the grid).
Side faces keep the boundary contract's star state (no correction, first order there, the
contract exact), their one-sided waves enter the neighbouring face's limiter; the seam of a
periodic direction is an interior face. Sweeps split as on the rectangle, the order of x and y
alternating over step pairs (Strang).

The y sweep marches up the rows on one thread with a ring of three rows of wave strengths
(computed two face rows ahead of the update, from the state before it) and two rows of fluxes.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2
from .godunov import _impedances
from .godunov2 import PL, PR, SL, SR, _phi
from .mapped import NF, _face_star, _store_flux, _update_cell, cell_factors, cell_inv_area, face_impedances


def x_scratch(nx: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One row range's x-sweep scratch: the fluxes (NF, nx + 1), wave strengths and limited
    correction strengths (4, nx + 1 each) of a row of faces (separate arrays, so that the
    compiler knows they do not overlap and vectorises the face loops)."""
    return np.zeros((NF, nx + 1)), np.zeros((4, nx + 1)), np.zeros((4, nx + 1))


def y_scratch(nx: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One row range's y-sweep scratch: fluxes (2, NF, nx), the ring of flux rows; waves
    (3, 4, nx), the ring of wave rows; the limited correction strengths of one face row
    (4, nx)."""
    return np.zeros((2, NF, nx)), np.zeros((3, 4, nx)), np.zeros((4, nx))


@njit(cache=True, inline="always", error_model="numpy")
def _frame(q, j, i, n1, n2):
    """``(vn, vt, tn, tt)`` of cell (j, i) in the frame of the unit normal ``n``."""
    t1, t2 = -n2, n1
    v1, v2 = q[V1, j, i], q[V2, j, i]
    T1 = q[S11, j, i] * n1 + q[S12, j, i] * n2
    T2 = q[S12, j, i] * n1 + q[S22, j, i] * n2
    return v1 * n1 + v2 * n2, v1 * t1 + v2 * t2, T1 * n1 + T2 * n2, T1 * t1 + T2 * t2


@njit(cache=True, inline="always", error_model="numpy")
def _side_frame(w, T, k, n1, n2):
    """The side's ``(vn, vt, tn, tt)`` at point k: velocity ``w`` and traction ``T = sigma n``."""
    t1, t2 = -n2, n1
    return (w[0, k] * n1 + w[1, k] * n2, w[0, k] * t1 + w[1, k] * t2,
            T[0] * n1 + T[1] * n2, T[0] * t1 + T[1] * t2)


@njit(cache=True, inline="always", error_model="numpy")
def _store_waves(wv, k, a, b, zz, left, right):
    """Wave strengths of the jump from state ``a`` to ``b`` (each (vn, vt, tn, tt)) into
    ``wv[:4, k]``; ``left``/``right``: keep the left-/right-going waves (a side face keeps only
    the one that enters the body); ``zz`` from :func:`.mapped.face_impedances`."""
    hi1, hi2 = zz[2], zz[3]
    dvn = 0.5 * (b[0] - a[0])
    dtn = hi1 * (b[2] - a[2])
    dvt = 0.5 * (b[1] - a[1])
    dtt = hi2 * (b[3] - a[3])
    wv[PL, k] = dvn + dtn if left else 0.0
    wv[PR, k] = dvn - dtn if right else 0.0
    wv[SL, k] = dvt + dtt if left else 0.0
    wv[SR, k] = dvt - dtt if right else 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _store_face(f, wv, k, q, ja, ia, jb, ib, n1, n2, length, zz, lam, mu):
    """First-order flux terms (``f[:, k]``) and wave strengths (``wv[:4, k]``) of the interior
    face of unit normal ``n`` and ``length`` from cell (ja, ia) to (jb, ib): both cells turned
    into the face frame once, the star state of :func:`.mapped._face_star` from the frames."""
    hz1, hz2, hi1, hi2 = zz
    a = _frame(q, ja, ia, n1, n2)
    b = _frame(q, jb, ib, n1, n2)
    dvn = 0.5 * (b[0] - a[0])
    dtn = hi1 * (b[2] - a[2])
    dvt = 0.5 * (b[1] - a[1])
    dtt = hi2 * (b[3] - a[3])
    wv[PL, k] = dvn + dtn
    wv[PR, k] = dvn - dtn
    wv[SL, k] = dvt + dtt
    wv[SR, k] = dvt - dtt
    vn = 0.5 * (a[0] + b[0]) + dtn
    vt = 0.5 * (a[1] + b[1]) + dtt
    tn = 0.5 * (a[2] + b[2]) + hz1 * (b[0] - a[0])
    tt = 0.5 * (a[3] + b[3]) + hz2 * (b[1] - a[1])
    _store_flux(f, k, vn * n1 - vt * n2, vn * n2 + vt * n1, tn * n1 - tt * n2, tn * n2 + tt * n1, n1, n2, length,
                lam, mu)


@njit(cache=True, inline="always", error_model="numpy")
def _add_correction(f, k, n1, n2, length, cpl, cpr, csl, csr, rho, z1, z2, ratio):
    """Add the correction ``-L F~`` (the flux terms' sign, :mod:`.mapped`) of the limited,
    scaled strengths ``c* = c (1 - nu) phi a / 2`` to face ``k`` of the flux row ``f``."""
    t1, t2 = -n2, n1
    vn = cpl + cpr
    snn = z1 * (cpl - cpr)
    stt = ratio * snn
    vt = csl + csr
    snt = z2 * (csl - csr)
    f[0, k] -= rho * length * (vn * n1 + vt * t1)
    f[1, k] -= rho * length * (vn * n2 + vt * t2)
    f[2, k] -= length * (snn * n1 * n1 + stt * t1 * t1 + 2.0 * snt * n1 * t1)
    f[3, k] -= length * (snn * n2 * n2 + stt * t2 * t2 + 2.0 * snt * n2 * t2)
    f[4, k] -= length * (snn * n1 * n2 + stt * t1 * t2 + snt * (n1 * t2 + n2 * t1))
    f[5, k] -= length * stt


@njit(cache=True, inline="always", error_model="numpy")
def _correct_face(f, k, w_lo, w_here, w_hi, kl, n1, n2, length, inv_ab, dt, c1, c2, limiter, rho, z1, z2, ratio):
    """The limited correction of face ``k`` from the strengths of this face (``w_here``) and
    its upwind neighbours (``w_lo`` behind for right-going waves, ``w_hi`` ahead for left-going),
    each a (4+, n) array read at ``kl`` (the neighbours' and this face's index there).
    ``inv_ab = (1/A_behind + 1/A_ahead) / 2`` (1/m^2)."""
    r = dt * length * inv_ab
    k1 = 0.5 * c1 * (1.0 - r * c1)
    k2 = 0.5 * c2 * (1.0 - r * c2)
    i_lo, i_here, i_hi = kl
    cpl = k1 * _phi(limiter, w_hi[PL, i_hi], w_here[PL, i_here]) * w_here[PL, i_here]
    cpr = k1 * _phi(limiter, w_lo[PR, i_lo], w_here[PR, i_here]) * w_here[PR, i_here]
    csl = k2 * _phi(limiter, w_hi[SL, i_hi], w_here[SL, i_here]) * w_here[SL, i_here]
    csr = k2 * _phi(limiter, w_lo[SR, i_lo], w_here[SR, i_here]) * w_here[SR, i_here]
    _add_correction(f, k, n1, n2, length, cpl, cpr, csl, csr, rho, z1, z2, ratio)


@njit(cache=True, nogil=True, error_model="numpy")
def mapped2_x_rows(q, j0, j1, mat, grid, dt, x_sides, limiter, periodic, scratch):
    """Second-order xi sweep of rows ``j0 .. j1 - 1``, in place; ``scratch`` (:func:`x_scratch`):
    the flux terms and wave strengths of one row of faces. ``periodic``: the seam (faces 0 and
    nx) is an interior face. Other arguments as :func:`.mapped.mapped_x_rows`."""
    rho, lam, mu = mat
    z1, z2 = _impedances(mat)
    zz = face_impedances(mat)
    c1, c2 = z1 / rho, z2 / rho
    ratio = lam / (lam + 2.0 * mu)
    xi_ln, _, inv_area = grid
    w_left, t_left, w_right, t_right = x_sides
    nx = q.shape[2]
    f, wv, cw = scratch
    inv_rho = 1.0 / rho
    for j in range(j0, j1):
        # ---- first-order fluxes and wave strengths of every face
        n1, n2, ln = xi_ln[0, j, 0], xi_ln[1, j, 0], xi_ln[2, j, 0]
        _store_flux(f, 0, w_left[0, j], w_left[1, j], -t_left[0, j], -t_left[1, j], n1, n2, ln, lam, mu)
        if periodic:
            _store_waves(wv, 0, _frame(q, j, nx - 1, n1, n2), _frame(q, j, 0, n1, n2), zz, True, True)
        else:
            side = _side_frame(w_left, (-t_left[0, j], -t_left[1, j]), j, n1, n2)
            _store_waves(wv, 0, side, _frame(q, j, 0, n1, n2), zz, False, True)
        m1, m2, lm = xi_ln[0, j, nx], xi_ln[1, j, nx], xi_ln[2, j, nx]
        _store_flux(f, nx, w_right[0, j], w_right[1, j], t_right[0, j], t_right[1, j], m1, m2, lm, lam, mu)
        if periodic:
            for p in range(4):
                wv[p, nx] = wv[p, 0]
        else:
            side = _side_frame(w_right, (t_right[0, j], t_right[1, j]), j, m1, m2)
            _store_waves(wv, nx, _frame(q, j, nx - 1, m1, m2), side, zz, True, False)
        for i in range(1, nx):
            n1, n2, ln = xi_ln[0, j, i], xi_ln[1, j, i], xi_ln[2, j, i]
            _store_face(f, wv, i, q, j, i - 1, j, i, n1, n2, ln, zz, lam, mu)
        # ---- limited corrections of the interior faces (and the seam)
        # (the limiter in a loop of its own, which vectorises, then the corrections' flux terms)
        for i in range(1, nx):
            r = dt * xi_ln[2, j, i] * 0.5 * (cell_inv_area(inv_area, j, i - 1) + cell_inv_area(inv_area, j, i))
            k1 = 0.5 * c1 * (1.0 - r * c1)
            k2 = 0.5 * c2 * (1.0 - r * c2)
            cw[PL, i] = k1 * _phi(limiter, wv[PL, i + 1], wv[PL, i]) * wv[PL, i]
            cw[PR, i] = k1 * _phi(limiter, wv[PR, i - 1], wv[PR, i]) * wv[PR, i]
            cw[SL, i] = k2 * _phi(limiter, wv[SL, i + 1], wv[SL, i]) * wv[SL, i]
            cw[SR, i] = k2 * _phi(limiter, wv[SR, i - 1], wv[SR, i]) * wv[SR, i]
        for i in range(1, nx):
            _add_correction(f, i, xi_ln[0, j, i], xi_ln[1, j, i], xi_ln[2, j, i], cw[PL, i], cw[PR, i], cw[SL, i],
                            cw[SR, i], rho, z1, z2, ratio)
        if periodic:
            inv_ab = 0.5 * (cell_inv_area(inv_area, j, nx - 1) + cell_inv_area(inv_area, j, 0))
            _correct_face(f, 0, wv, wv, wv, (nx - 1, 0, 1), xi_ln[0, j, 0], xi_ln[1, j, 0], xi_ln[2, j, 0],
                          inv_ab, dt, c1, c2, limiter, rho, z1, z2, ratio)
            for p in range(NF):
                f[p, nx] = f[p, 0]
        # ---- update
        for i in range(nx):
            dt_a, ir = cell_factors(inv_area, inv_rho, dt, j, i)
            g1 = xi_ln[2, j, i + 1] * xi_ln[0, j, i + 1] - xi_ln[2, j, i] * xi_ln[0, j, i]
            g2 = xi_ln[2, j, i + 1] * xi_ln[1, j, i + 1] - xi_ln[2, j, i] * xi_ln[1, j, i]
            _update_cell(q, j, i, f, i, f, i + 1, g1, g2, dt_a, ir, lam, mu)


@njit(cache=True, inline="always", error_model="numpy")
def _y_waves(q, g, mat, grid, y_sides, periodic, wv):
    """Wave strengths of face row ``g`` (0 .. ny) into ``wv[:4]`` (.., nx)."""
    z1, z2 = _impedances(mat)
    zz = face_impedances(mat)
    eta_ln = grid[1]
    w_bottom, t_bottom, w_top, t_top = y_sides
    ny, nx = q.shape[1], q.shape[2]
    if 0 < g < ny or periodic:
        lo = g - 1 if g > 0 else ny - 1
        hi = g if g < ny else 0
        for i in range(nx):
            n1, n2 = eta_ln[0, g, i], eta_ln[1, g, i]
            _store_waves(wv, i, _frame(q, lo, i, n1, n2), _frame(q, hi, i, n1, n2), zz, True, True)
    elif g == 0:
        for i in range(nx):
            n1, n2 = eta_ln[0, g, i], eta_ln[1, g, i]
            side = _side_frame(w_bottom, (-t_bottom[0, i], -t_bottom[1, i]), i, n1, n2)
            _store_waves(wv, i, side, _frame(q, 0, i, n1, n2), zz, False, True)
    else:
        for i in range(nx):
            n1, n2 = eta_ln[0, g, i], eta_ln[1, g, i]
            side = _side_frame(w_top, (t_top[0, i], t_top[1, i]), i, n1, n2)
            _store_waves(wv, i, _frame(q, ny - 1, i, n1, n2), side, zz, True, False)


@njit(cache=True, inline="always", error_model="numpy")
def _y_fluxes(q, g, mat, grid, dt, y_sides, limiter, periodic, w_lo, w_here, w_hi, f, cw):
    """Flux terms of face row ``g`` into ``f`` (NF, nx): first order (side rows from the sides),
    plus the limited correction at interior rows (and the seam) from the wave rows below, at and
    above it; ``cw`` (4, nx) scratch: the limited strengths."""
    rho, lam, mu = mat
    z1, z2 = _impedances(mat)
    zz = face_impedances(mat)
    c1, c2 = z1 / rho, z2 / rho
    ratio = lam / (lam + 2.0 * mu)
    eta_ln, inv_area = grid[1], grid[2]
    w_bottom, t_bottom, w_top, t_top = y_sides
    ny, nx = q.shape[1], q.shape[2]
    if g == 0:
        for i in range(nx):
            _store_flux(f, i, w_bottom[0, i], w_bottom[1, i], -t_bottom[0, i], -t_bottom[1, i], eta_ln[0, g, i],
                        eta_ln[1, g, i], eta_ln[2, g, i], lam, mu)
    elif g == ny:
        for i in range(nx):
            _store_flux(f, i, w_top[0, i], w_top[1, i], t_top[0, i], t_top[1, i], eta_ln[0, g, i], eta_ln[1, g, i],
                        eta_ln[2, g, i], lam, mu)
    else:
        for i in range(nx):
            n1, n2, ln = eta_ln[0, g, i], eta_ln[1, g, i], eta_ln[2, g, i]
            v1, v2, T1, T2 = _face_star(q, g - 1, i, g, i, n1, n2, zz)
            _store_flux(f, i, v1, v2, T1, T2, n1, n2, ln, lam, mu)
    if 0 < g < ny or periodic:
        lo = g - 1 if g > 0 else ny - 1
        hi = g if g < ny else 0
        # (the limiter in a loop of its own, which vectorises, then the corrections' flux terms)
        for i in range(nx):
            r = dt * eta_ln[2, g, i] * 0.5 * (cell_inv_area(inv_area, lo, i) + cell_inv_area(inv_area, hi, i))
            k1 = 0.5 * c1 * (1.0 - r * c1)
            k2 = 0.5 * c2 * (1.0 - r * c2)
            cw[PL, i] = k1 * _phi(limiter, w_hi[PL, i], w_here[PL, i]) * w_here[PL, i]
            cw[PR, i] = k1 * _phi(limiter, w_lo[PR, i], w_here[PR, i]) * w_here[PR, i]
            cw[SL, i] = k2 * _phi(limiter, w_hi[SL, i], w_here[SL, i]) * w_here[SL, i]
            cw[SR, i] = k2 * _phi(limiter, w_lo[SR, i], w_here[SR, i]) * w_here[SR, i]
        for i in range(nx):
            _add_correction(f, i, eta_ln[0, g, i], eta_ln[1, g, i], eta_ln[2, g, i], cw[PL, i], cw[PR, i], cw[SL, i],
                            cw[SR, i], rho, z1, z2, ratio)


@njit(cache=True, inline="always", error_model="numpy")
def _wave_row(q, h, mat, grid, y_sides, periodic, wv):
    """Wave strengths of face row ``h`` (0 .. ny) into ``wv``; the seam's row ny is row 0."""
    if periodic and h == q.shape[1]:
        h = 0
    _y_waves(q, h, mat, grid, y_sides, periodic, wv)


@njit(cache=True, nogil=True, error_model="numpy")
def mapped2_y_end(q, g, mat, grid, dt, y_sides, limiter, periodic, f_out, w_out, scratch):
    """Flux terms (``f_out`` (NF, nx)) and wave strengths (``w_out`` (4, nx)) of face row ``g``
    (0 .. ny; periodic: row ny is the seam, row 0), from the state before the sweep: the rows at
    the ends of the row ranges of :func:`mapped2_y_rows`, computed before any range is updated
    so that the ranges can run on separate threads. ``scratch`` as :func:`mapped2_y_rows`'s."""
    ny = q.shape[1]
    _, wave_rows, cw = scratch
    if periodic and g == ny:
        g = 0
    _wave_row(q, g, mat, grid, y_sides, periodic, w_out)
    if 0 < g < ny or periodic:
        w_lo, w_hi = wave_rows[0], wave_rows[1]
        _wave_row(q, g - 1 if g > 0 else ny - 1, mat, grid, y_sides, periodic, w_lo)
        _wave_row(q, g + 1, mat, grid, y_sides, periodic, w_hi)
        _y_fluxes(q, g, mat, grid, dt, y_sides, limiter, periodic, w_lo, w_out, w_hi, f_out, cw)
    else:  # a side row: first order, the waves unused
        _y_fluxes(q, g, mat, grid, dt, y_sides, limiter, periodic, w_out, w_out, w_out, f_out, cw)


@njit(cache=True, nogil=True, error_model="numpy")
def mapped2_y_rows(q, j0, j1, mat, grid, dt, y_sides, limiter, periodic, ends, scratch):
    """Second-order eta sweep of rows ``j0 .. j1 - 1``, in place, marching up: the waves of face
    row ``j + 2`` and the fluxes of row ``j + 1`` are computed (from cells not yet updated) just
    before row ``j`` is updated. ``ends = (f_below, w_below, f_above, w_above)``: the flux terms
    and waves of face rows ``j0`` and ``j1`` from :func:`mapped2_y_end` (read only); ``scratch``
    (:func:`y_scratch`): the ring of flux rows, the ring of wave rows, the limited strengths."""
    rho, lam, mu = mat
    eta_ln, inv_area = grid[1], grid[2]
    nx = q.shape[2]
    inv_rho = 1.0 / rho
    f_below, w_below, f_above, w_above = ends
    flux_rows, wave_rows, cw = scratch
    waves = wave_rows[0:3]
    fluxes = flux_rows[0:2]
    waves[j0 % 3, :, :] = w_below
    if j0 + 1 < j1:
        _wave_row(q, j0 + 1, mat, grid, y_sides, periodic, waves[(j0 + 1) % 3])
    fa = f_below
    for j in range(j0, j1):
        g = j + 1
        if g == j1:
            fb = f_above
        else:
            if g + 1 == j1:
                waves[(g + 1) % 3, :, :] = w_above  # its lower cell is the next range's
            else:
                _wave_row(q, g + 1, mat, grid, y_sides, periodic, waves[(g + 1) % 3])
            fb = fluxes[g % 2]
            _y_fluxes(q, g, mat, grid, dt, y_sides, limiter, periodic, waves[(g - 1) % 3], waves[g % 3],
                      waves[(g + 1) % 3], fb, cw)
        for i in range(nx):
            dt_a, ir = cell_factors(inv_area, inv_rho, dt, j, i)
            g1 = eta_ln[2, j + 1, i] * eta_ln[0, j + 1, i] - eta_ln[2, j, i] * eta_ln[0, j, i]
            g2 = eta_ln[2, j + 1, i] * eta_ln[1, j + 1, i] - eta_ln[2, j, i] * eta_ln[1, j, i]
            _update_cell(q, j, i, fa, i, fb, i, g1, g2, dt_a, ir, lam, mu)
        fa = fb


def sweep2(stage, axis: str, dt: float) -> None:
    """One second-order sweep of a :class:`simcontact.stages.mapped.MappedElasticUpdate`."""
    from .. import threads

    b = stage.body
    if axis == "x":
        sides = stage._sides("left", "right")
        threads.run_chunks(mapped2_x_rows, [(b.q, j0, j1, stage.mat, b.grid, dt, sides, stage.limiter,
                                             stage.periodic_x, stage._x2[c])
                                            for c, (j0, j1) in enumerate(stage.x_chunks)])
        return
    sides = stage._sides("bottom", "top")
    chunks, (f_ends, w_ends) = stage.y2_chunks, stage._y2_ends
    n = len(chunks)
    # the face rows at the ends of every row range, from the state before the sweep
    for c in range(n + 1):
        g = chunks[c][0] if c < n else b.ny
        mapped2_y_end(b.q, g, stage.mat, b.grid, dt, sides, stage.limiter, stage.periodic_y, f_ends[c], w_ends[c],
                      stage._y2[0])
    threads.run_chunks(mapped2_y_rows, [(b.q, j0, j1, stage.mat, b.grid, dt, sides, stage.limiter, stage.periodic_y,
                                         (f_ends[c], w_ends[c], f_ends[c + 1], w_ends[c + 1]), stage._y2[c])
                                        for c, (j0, j1) in enumerate(chunks)])


__all__ = ["mapped2_x_rows", "mapped2_y_end", "mapped2_y_rows", "sweep2", "x_scratch", "y_scratch", "np"]
