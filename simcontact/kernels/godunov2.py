"""Second-order (wave-propagation, limited) sweeps of the elastic velocity–stress system.

The first-order Godunov update written with waves, plus LeVeque's high-resolution correction
fluxes at interior faces::

    Q_i -= dt/dx (A+dQ_{i-1/2} + A-dQ_{i+1/2}) + dt/dx (F_{i+1/2} - F_{i-1/2})
    F = 1/2 sum_p |s_p| (1 - dt/dx |s_p|) phi(theta_p) W_p

Four moving waves per face: P left/right (speed -/+ c1, eigenvector (1, +/-Z1) on the normal
velocity and stress, with ``lam/(lam + 2 mu)`` of the stress jump in the two other normal
stresses) and S left/right (-/+ c2, (1, +/-Z2) on tangential velocity and shear).
Boundary faces take their star state from the boundary stage exactly as the first-order sweep
does; their waves enter the limiter of the neighbouring face but carry no correction
(first order at the boundary face, so the boundary contract stays exact). The seam of a
periodic direction is an interior face: limited and corrected like any other (a first-order
seam face doubled the error of the periodic plane-wave benchmark).
In 2D the simulation alternates the order of the sweeps (x, y then y, x): Strang splitting over
each pair of steps, with every sweep at the full step (see :mod:`simcontact.simulation`).

Layout for speed (issue 8), as in :mod:`.godunov`: three passes per row of faces (wave
strengths with the state only read; limited correction strengths; cell update in place) through
small scratch rows. The y sweep marches up a range of rows with a ring of three rows of wave
strengths and two of corrections (no full-grid scratch); the waves and corrections of the face
rows at the ends of the range come from the state before the sweep, so that ranges can run on
separate threads (:mod:`simcontact.kernels.threads`) with results identical to one thread's.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2
from .limiters import limit

# wave index in the strength arrays
PL, PR, SL, SR = 0, 1, 2, 3


@njit(cache=True, inline="always", error_model="numpy")
def _phi(limiter, a_up, a):
    # branch-free (a select, so that the loops vectorise): a / 0 is inf or nan, then discarded
    phi = limit(limiter, a_up / a)
    return phi if a != 0.0 else 0.0


@njit(cache=True, nogil=True, error_model="numpy")
def x2_rows(q, j0, j1, rho, lam, mu, dx, dt, w_left, t_left, w_right, t_right, limiter, periodic,
            alpha):
    """Second-order x sweep of rows ``j0 .. j1 - 1``, in place.

    ``alpha`` is (8, nx + 1) float64 scratch: the four wave strengths and the four limited
    correction strengths of one row of faces; ``limiter`` a code of
    :data:`simcontact.kernels.limiters.LIMITER_CODES`. ``periodic`` true when the left and
    right sides are glued together: the seam face is then an interior face of the scheme (its
    waves from the cells on both sides, limited with the faces beyond, corrected), and the side
    velocities and tractions are not read. Other arguments as :func:`.godunov.x_rows`.
    """
    nx = q.shape[2]
    m = lam + 2.0 * mu
    z1 = np.sqrt(rho * m)
    z2 = np.sqrt(rho * mu)
    c1 = z1 / rho
    c2 = z2 / rho
    r = dt / dx
    k1 = 0.5 * c1 * (1.0 - r * c1)
    k2 = 0.5 * c2 * (1.0 - r * c2)
    ratio = lam / m
    for j in range(j0, j1):
        # ---- wave strengths at faces 0..nx (face f is left of cell f)
        if periodic:
            dv = q[V1, j, 0] - q[V1, j, nx - 1]
            ds = q[S11, j, 0] - q[S11, j, nx - 1]
            alpha[PL, 0] = 0.5 * (dv + ds / z1)
            alpha[PR, 0] = 0.5 * (dv - ds / z1)
            dv = q[V2, j, 0] - q[V2, j, nx - 1]
            ds = q[S12, j, 0] - q[S12, j, nx - 1]
            alpha[SL, 0] = 0.5 * (dv + ds / z2)
            alpha[SR, 0] = 0.5 * (dv - ds / z2)
        else:
            dv = q[V1, j, 0] - w_left[0, j]
            ds = q[S11, j, 0] + t_left[0, j]
            alpha[PL, 0] = 0.0
            alpha[PR, 0] = 0.5 * (dv - ds / z1)
            dv = q[V2, j, 0] - w_left[1, j]
            ds = q[S12, j, 0] + t_left[1, j]
            alpha[SL, 0] = 0.0
            alpha[SR, 0] = 0.5 * (dv - ds / z2)
        for f in range(1, nx):
            dv = q[V1, j, f] - q[V1, j, f - 1]
            ds = q[S11, j, f] - q[S11, j, f - 1]
            alpha[PL, f] = 0.5 * (dv + ds / z1)
            alpha[PR, f] = 0.5 * (dv - ds / z1)
            dv = q[V2, j, f] - q[V2, j, f - 1]
            ds = q[S12, j, f] - q[S12, j, f - 1]
            alpha[SL, f] = 0.5 * (dv + ds / z2)
            alpha[SR, f] = 0.5 * (dv - ds / z2)
        if periodic:
            for p in range(4):
                alpha[p, nx] = alpha[p, 0]
        else:
            dv = w_right[0, j] - q[V1, j, nx - 1]
            ds = t_right[0, j] - q[S11, j, nx - 1]
            alpha[PL, nx] = 0.5 * (dv + ds / z1)
            alpha[PR, nx] = 0.0
            dv = w_right[1, j] - q[V2, j, nx - 1]
            ds = t_right[1, j] - q[S12, j, nx - 1]
            alpha[SL, nx] = 0.5 * (dv + ds / z2)
            alpha[SR, nx] = 0.0
        # ---- limited correction strengths (rows 4..7); none on boundary faces, the seam's
        # (face 0 = face nx) limited with faces 1 and nx - 1
        for f in range(1, nx):
            alpha[4 + PL, f] = k1 * _phi(limiter, alpha[PL, f + 1], alpha[PL, f]) * alpha[PL, f]
            alpha[4 + PR, f] = k1 * _phi(limiter, alpha[PR, f - 1], alpha[PR, f]) * alpha[PR, f]
            alpha[4 + SL, f] = k2 * _phi(limiter, alpha[SL, f + 1], alpha[SL, f]) * alpha[SL, f]
            alpha[4 + SR, f] = k2 * _phi(limiter, alpha[SR, f - 1], alpha[SR, f]) * alpha[SR, f]
        if periodic:
            alpha[4 + PL, 0] = k1 * _phi(limiter, alpha[PL, 1], alpha[PL, 0]) * alpha[PL, 0]
            alpha[4 + PR, 0] = k1 * _phi(limiter, alpha[PR, nx - 1], alpha[PR, 0]) * alpha[PR, 0]
            alpha[4 + SL, 0] = k2 * _phi(limiter, alpha[SL, 1], alpha[SL, 0]) * alpha[SL, 0]
            alpha[4 + SR, 0] = k2 * _phi(limiter, alpha[SR, nx - 1], alpha[SR, 0]) * alpha[SR, 0]
            for p in range(4, 8):
                alpha[p, nx] = alpha[p, 0]
        else:
            for p in range(4, 8):
                alpha[p, 0] = 0.0
                alpha[p, nx] = 0.0
        # ---- update: fluctuations from faces i (right-going) and i+1 (left-going), corrections
        for i in range(nx):
            f = i + 1
            # A+dQ at face i: +c alpha_R (1, -Z); A-dQ at face i+1: -c alpha_L (1, Z)
            dq_v1 = c1 * alpha[PR, i] - c1 * alpha[PL, f]
            dq_s11 = -z1 * c1 * alpha[PR, i] - z1 * c1 * alpha[PL, f]
            dq_v2 = c2 * alpha[SR, i] - c2 * alpha[SL, f]
            dq_s12 = -z2 * c2 * alpha[SR, i] - z2 * c2 * alpha[SL, f]
            # correction flux difference F_{i+1/2} - F_{i-1/2}, W = alpha (1, +Z) left, (1, -Z) right
            cpl, cpr = alpha[4 + PL, f], alpha[4 + PR, f]
            csl, csr = alpha[4 + SL, f], alpha[4 + SR, f]
            cpl0, cpr0 = alpha[4 + PL, i], alpha[4 + PR, i]
            csl0, csr0 = alpha[4 + SL, i], alpha[4 + SR, i]
            df_v1 = (cpl + cpr) - (cpl0 + cpr0)
            df_s11 = z1 * (cpl - cpr) - z1 * (cpl0 - cpr0)
            df_v2 = (csl + csr) - (csl0 + csr0)
            df_s12 = z2 * (csl - csr) - z2 * (csl0 - csr0)
            ds11 = -r * (dq_s11 + df_s11)
            q[V1, j, i] -= r * (dq_v1 + df_v1)
            q[S11, j, i] += ds11
            q[S22, j, i] += ratio * ds11
            q[S33, j, i] += ratio * ds11
            q[V2, j, i] -= r * (dq_v2 + df_v2)
            q[S12, j, i] -= r * (dq_s12 + df_s12)


# ---------------------------------------------------------------------------------- y sweep
@njit(cache=True, nogil=True, error_model="numpy")
def y2_waves(q, f, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, a):
    """Wave strengths of face row ``f`` (0 .. ny; face row f is below cell row f) into ``a``
    (4, nx); the side faces take the boundary velocity and traction (2, nx)."""
    ny, nx = q.shape[1], q.shape[2]
    z1 = np.sqrt(rho * (lam + 2.0 * mu))
    z2 = np.sqrt(rho * mu)
    # in y the P wave lives on (v2, s22), the S wave on (v1, s12)
    if f == 0:
        for i in range(nx):
            dv = q[V2, 0, i] - w_bottom[1, i]
            ds = q[S22, 0, i] + t_bottom[1, i]
            a[PL, i] = 0.0
            a[PR, i] = 0.5 * (dv - ds / z1)
            dv = q[V1, 0, i] - w_bottom[0, i]
            ds = q[S12, 0, i] + t_bottom[0, i]
            a[SL, i] = 0.0
            a[SR, i] = 0.5 * (dv - ds / z2)
    elif f == ny:
        for i in range(nx):
            dv = w_top[1, i] - q[V2, ny - 1, i]
            ds = t_top[1, i] - q[S22, ny - 1, i]
            a[PL, i] = 0.5 * (dv + ds / z1)
            a[PR, i] = 0.0
            dv = w_top[0, i] - q[V1, ny - 1, i]
            ds = t_top[0, i] - q[S12, ny - 1, i]
            a[SL, i] = 0.5 * (dv + ds / z2)
            a[SR, i] = 0.0
    else:
        for i in range(nx):
            dv = q[V2, f, i] - q[V2, f - 1, i]
            ds = q[S22, f, i] - q[S22, f - 1, i]
            a[PL, i] = 0.5 * (dv + ds / z1)
            a[PR, i] = 0.5 * (dv - ds / z1)
            dv = q[V1, f, i] - q[V1, f - 1, i]
            ds = q[S12, f, i] - q[S12, f - 1, i]
            a[SL, i] = 0.5 * (dv + ds / z2)
            a[SR, i] = 0.5 * (dv - ds / z2)


@njit(cache=True, nogil=True, error_model="numpy")
def y2_corrections(a_lo, a_mid, a_hi, rho, lam, mu, dy, dt, limiter, c):
    """Limited correction strengths of the face row whose waves are ``a_mid`` (4, nx), between
    the face rows below (``a_lo``) and above (``a_hi``), into ``c`` (4, nx)."""
    c1 = np.sqrt((lam + 2.0 * mu) / rho)
    c2 = np.sqrt(mu / rho)
    r = dt / dy
    k1 = 0.5 * c1 * (1.0 - r * c1)
    k2 = 0.5 * c2 * (1.0 - r * c2)
    for i in range(a_mid.shape[1]):
        c[PL, i] = k1 * _phi(limiter, a_hi[PL, i], a_mid[PL, i]) * a_mid[PL, i]
        c[PR, i] = k1 * _phi(limiter, a_lo[PR, i], a_mid[PR, i]) * a_mid[PR, i]
        c[SL, i] = k2 * _phi(limiter, a_hi[SL, i], a_mid[SL, i]) * a_mid[SL, i]
        c[SR, i] = k2 * _phi(limiter, a_lo[SR, i], a_mid[SR, i]) * a_mid[SR, i]


@njit(cache=True, nogil=True, error_model="numpy")
def _y2_update(q, j, z1, z2, c1, c2, r, ratio, a_lo, a_hi, c_lo, c_hi):
    """Update row ``j`` from the waves and corrections of the face rows below (lo) and above (hi)."""
    for i in range(q.shape[2]):
        cpl, cpr, csl, csr = c_hi[PL, i], c_hi[PR, i], c_hi[SL, i], c_hi[SR, i]
        dq_v2 = c1 * a_lo[PR, i] - c1 * a_hi[PL, i]
        dq_s22 = -z1 * c1 * a_lo[PR, i] - z1 * c1 * a_hi[PL, i]
        dq_v1 = c2 * a_lo[SR, i] - c2 * a_hi[SL, i]
        dq_s12 = -z2 * c2 * a_lo[SR, i] - z2 * c2 * a_hi[SL, i]
        df_v2 = (cpl + cpr) - (c_lo[PL, i] + c_lo[PR, i])
        df_s22 = z1 * (cpl - cpr) - z1 * (c_lo[PL, i] - c_lo[PR, i])
        df_v1 = (csl + csr) - (c_lo[SL, i] + c_lo[SR, i])
        df_s12 = z2 * (csl - csr) - z2 * (c_lo[SL, i] - c_lo[SR, i])
        ds22 = -r * (dq_s22 + df_s22)
        q[V2, j, i] -= r * (dq_v2 + df_v2)
        q[S22, j, i] += ds22
        q[S11, j, i] += ratio * ds22
        q[S33, j, i] += ratio * ds22
        q[V1, j, i] -= r * (dq_v1 + df_v1)
        q[S12, j, i] -= r * (dq_s12 + df_s12)


@njit(cache=True, nogil=True, error_model="numpy")
def y2_sides(q, rho, lam, mu, dy, dt, w_bottom, t_bottom, w_top, t_top, limiter, periodic, bottom,
             top, ring):
    """Waves ``[0]`` and corrections ``[1]`` of the bottom and top face rows into ``bottom``,
    ``top`` (2, 4, nx). Sides: the waves from the boundary velocity and traction, no
    corrections. ``periodic`` (bottom and top glued together): both rows are the seam, an
    interior face row between cell rows ny - 1 and 0, limited with face rows ny - 1 and 1;
    ``ring`` (5, 4, nx) is scratch."""
    ny, nx = q.shape[1], q.shape[2]
    if not periodic:
        bottom[1, :, :] = 0.0
        top[1, :, :] = 0.0
        y2_waves(q, 0, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, bottom[0])
        y2_waves(q, ny, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, top[0])
        return
    z1 = np.sqrt(rho * (lam + 2.0 * mu))
    z2 = np.sqrt(rho * mu)
    a = bottom[0]
    for i in range(nx):
        dv = q[V2, 0, i] - q[V2, ny - 1, i]
        ds = q[S22, 0, i] - q[S22, ny - 1, i]
        a[PL, i] = 0.5 * (dv + ds / z1)
        a[PR, i] = 0.5 * (dv - ds / z1)
        dv = q[V1, 0, i] - q[V1, ny - 1, i]
        ds = q[S12, 0, i] - q[S12, ny - 1, i]
        a[SL, i] = 0.5 * (dv + ds / z2)
        a[SR, i] = 0.5 * (dv - ds / z2)
    y2_waves(q, ny - 1, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, ring[0])
    y2_waves(q, 1, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, ring[1])
    y2_corrections(ring[0], a, ring[1], rho, lam, mu, dy, dt, limiter, bottom[1])
    top[:, :, :] = bottom


@njit(cache=True, nogil=True, error_model="numpy")
def y2_interface(q, f, rho, lam, mu, dy, dt, w_bottom, t_bottom, w_top, t_top, limiter, face,
                 ring):
    """Waves ``face[0]`` and corrections ``face[1]`` (2, 4, nx) of the interior face row ``f``
    (``0 < f < ny``) from the current state: the end of a range of rows for a thread. ``ring``
    (5, 4, nx) is scratch."""
    y2_waves(q, f, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, face[0])
    y2_waves(q, f - 1, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, ring[0])
    y2_waves(q, f + 1, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, ring[1])
    y2_corrections(ring[0], face[0], ring[1], rho, lam, mu, dy, dt, limiter, face[1])


@njit(cache=True, nogil=True, error_model="numpy")
def y2_rows(q, j0, j1, rho, lam, mu, dy, dt, w_bottom, t_bottom, w_top, t_top, limiter, below,
            above, ring):
    """Second-order y sweep of rows ``j0 .. j1 - 1``, marching up, in place.

    ``below`` / ``above`` (2, 4, nx) hold the waves ([0]) and corrections ([1]) of face rows
    ``j0`` and ``j1`` from the state before the sweep (read only); ``ring`` (5, 4, nx) is the
    march's scratch: waves of face row f in ``ring[f % 3]``, corrections in ``ring[3 + f % 2]``.
    """
    m = lam + 2.0 * mu
    z1 = np.sqrt(rho * m)
    z2 = np.sqrt(rho * mu)
    c1 = z1 / rho
    c2 = z2 / rho
    r = dt / dy
    ratio = lam / m
    if j0 + 1 < j1:
        y2_waves(q, j0 + 1, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, ring[(j0 + 1) % 3])
    for j in range(j0, j1):
        a_lo = below[0] if j == j0 else ring[j % 3]
        c_lo = below[1] if j == j0 else ring[3 + j % 2]
        if j + 1 < j1:
            a_hi = ring[(j + 1) % 3]
            c_hi = ring[3 + (j + 1) % 2]
            if j + 2 < j1:
                a_up = ring[(j + 2) % 3]
                y2_waves(q, j + 2, rho, lam, mu, w_bottom, t_bottom, w_top, t_top, a_up)
            else:
                a_up = above[0]
            y2_corrections(a_lo, a_hi, a_up, rho, lam, mu, dy, dt, limiter, c_hi)
        else:
            a_hi = above[0]
            c_hi = above[1]
        _y2_update(q, j, z1, z2, c1, c2, r, ratio, a_lo, a_hi, c_lo, c_hi)

