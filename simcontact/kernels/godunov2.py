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
(first order at the boundary face, so the boundary contract stays exact).
The 2D scheme uses Strang splitting (x/2, y, x/2) to keep second order.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2
from .limiters import limit

# wave index in the strength arrays
PL, PR, SL, SR = 0, 1, 2, 3


@njit(cache=True, inline="always")
def _phi(limiter, a_up, a):
    if a == 0.0:
        return 0.0
    return limit(limiter, a_up / a)


@njit(cache=True)
def sweep_x2(q, rho, lam, mu, dx, dt, w_left, t_left, w_right, t_right, limiter, alpha):
    """Second-order x sweep, in place. ``alpha`` is (4, nx + 1) scratch; ``limiter`` a code
    of :data:`simcontact.kernels.limiters.LIMITER_CODES`. Other arguments as :func:`godunov.sweep_x`."""
    ny, nx = q.shape[1], q.shape[2]
    m = lam + 2.0 * mu
    z1 = np.sqrt(rho * m)
    z2 = np.sqrt(rho * mu)
    c1 = z1 / rho
    c2 = z2 / rho
    r = dt / dx
    k1 = 0.5 * c1 * (1.0 - r * c1)
    k2 = 0.5 * c2 * (1.0 - r * c2)
    ratio = lam / m
    for j in range(ny):
        # ---- wave strengths at faces 0..nx (face f is left of cell f)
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
        dv = w_right[0, j] - q[V1, j, nx - 1]
        ds = t_right[0, j] - q[S11, j, nx - 1]
        alpha[PL, nx] = 0.5 * (dv + ds / z1)
        alpha[PR, nx] = 0.0
        dv = w_right[1, j] - q[V2, j, nx - 1]
        ds = t_right[1, j] - q[S12, j, nx - 1]
        alpha[SL, nx] = 0.5 * (dv + ds / z2)
        alpha[SR, nx] = 0.0
        # ---- update: fluctuations from faces i (right-going) and i+1 (left-going), corrections
        cp_prev = 0.0  # limited correction strengths at the face left of cell i
        cpr_prev = 0.0
        cs_prev = 0.0
        csr_prev = 0.0
        for i in range(nx):
            f = i + 1
            if f < nx:
                cpl = k1 * _phi(limiter, alpha[PL, f + 1], alpha[PL, f]) * alpha[PL, f]
                cpr = k1 * _phi(limiter, alpha[PR, f - 1], alpha[PR, f]) * alpha[PR, f]
                csl = k2 * _phi(limiter, alpha[SL, f + 1], alpha[SL, f]) * alpha[SL, f]
                csr = k2 * _phi(limiter, alpha[SR, f - 1], alpha[SR, f]) * alpha[SR, f]
            else:
                cpl = 0.0
                cpr = 0.0
                csl = 0.0
                csr = 0.0
            # A+dQ at face i: +c alpha_R (1, -Z); A-dQ at face i+1: -c alpha_L (1, Z)
            dq_v1 = c1 * alpha[PR, i] - c1 * alpha[PL, f]
            dq_s11 = -z1 * c1 * alpha[PR, i] - z1 * c1 * alpha[PL, f]
            dq_v2 = c2 * alpha[SR, i] - c2 * alpha[SL, f]
            dq_s12 = -z2 * c2 * alpha[SR, i] - z2 * c2 * alpha[SL, f]
            # correction flux difference F_{i+1/2} - F_{i-1/2}, W = alpha (1, +Z) left, (1, -Z) right
            df_v1 = (cpl + cpr) - (cp_prev + cpr_prev)
            df_s11 = z1 * (cpl - cpr) - z1 * (cp_prev - cpr_prev)
            df_v2 = (csl + csr) - (cs_prev + csr_prev)
            df_s12 = z2 * (csl - csr) - z2 * (cs_prev - csr_prev)
            ds11 = -r * (dq_s11 + df_s11)
            q[V1, j, i] -= r * (dq_v1 + df_v1)
            q[S11, j, i] += ds11
            q[S22, j, i] += ratio * ds11
            q[S33, j, i] += ratio * ds11
            q[V2, j, i] -= r * (dq_v2 + df_v2)
            q[S12, j, i] -= r * (dq_s12 + df_s12)
            cp_prev = cpl
            cpr_prev = cpr
            cs_prev = csl
            csr_prev = csr


@njit(cache=True)
def sweep_y2(q, rho, lam, mu, dy, dt, w_bottom, t_bottom, w_top, t_top, limiter, alpha, corr):
    """Second-order y sweep, in place. ``alpha`` is (4, ny + 1, nx) scratch, ``corr`` (4, nx)
    (correction strengths of the previous and current face row)."""
    ny, nx = q.shape[1], q.shape[2]
    m = lam + 2.0 * mu
    z1 = np.sqrt(rho * m)
    z2 = np.sqrt(rho * mu)
    c1 = z1 / rho
    c2 = z2 / rho
    r = dt / dy
    k1 = 0.5 * c1 * (1.0 - r * c1)
    k2 = 0.5 * c2 * (1.0 - r * c2)
    ratio = lam / m
    # in y the P wave lives on (v2, s22), the S wave on (v1, s12)
    for i in range(nx):
        dv = q[V2, 0, i] - w_bottom[1, i]
        ds = q[S22, 0, i] + t_bottom[1, i]
        alpha[PL, 0, i] = 0.0
        alpha[PR, 0, i] = 0.5 * (dv - ds / z1)
        dv = q[V1, 0, i] - w_bottom[0, i]
        ds = q[S12, 0, i] + t_bottom[0, i]
        alpha[SL, 0, i] = 0.0
        alpha[SR, 0, i] = 0.5 * (dv - ds / z2)
    for f in range(1, ny):
        for i in range(nx):
            dv = q[V2, f, i] - q[V2, f - 1, i]
            ds = q[S22, f, i] - q[S22, f - 1, i]
            alpha[PL, f, i] = 0.5 * (dv + ds / z1)
            alpha[PR, f, i] = 0.5 * (dv - ds / z1)
            dv = q[V1, f, i] - q[V1, f - 1, i]
            ds = q[S12, f, i] - q[S12, f - 1, i]
            alpha[SL, f, i] = 0.5 * (dv + ds / z2)
            alpha[SR, f, i] = 0.5 * (dv - ds / z2)
    for i in range(nx):
        dv = w_top[1, i] - q[V2, ny - 1, i]
        ds = t_top[1, i] - q[S22, ny - 1, i]
        alpha[PL, ny, i] = 0.5 * (dv + ds / z1)
        alpha[PR, ny, i] = 0.0
        dv = w_top[0, i] - q[V1, ny - 1, i]
        ds = t_top[0, i] - q[S12, ny - 1, i]
        alpha[SL, ny, i] = 0.5 * (dv + ds / z2)
        alpha[SR, ny, i] = 0.0
        for p in range(4):
            corr[p, i] = 0.0
    for j in range(ny):
        f = j + 1
        for i in range(nx):
            if f < ny:
                cpl = k1 * _phi(limiter, alpha[PL, f + 1, i], alpha[PL, f, i]) * alpha[PL, f, i]
                cpr = k1 * _phi(limiter, alpha[PR, f - 1, i], alpha[PR, f, i]) * alpha[PR, f, i]
                csl = k2 * _phi(limiter, alpha[SL, f + 1, i], alpha[SL, f, i]) * alpha[SL, f, i]
                csr = k2 * _phi(limiter, alpha[SR, f - 1, i], alpha[SR, f, i]) * alpha[SR, f, i]
            else:
                cpl = 0.0
                cpr = 0.0
                csl = 0.0
                csr = 0.0
            dq_v2 = c1 * alpha[PR, j, i] - c1 * alpha[PL, f, i]
            dq_s22 = -z1 * c1 * alpha[PR, j, i] - z1 * c1 * alpha[PL, f, i]
            dq_v1 = c2 * alpha[SR, j, i] - c2 * alpha[SL, f, i]
            dq_s12 = -z2 * c2 * alpha[SR, j, i] - z2 * c2 * alpha[SL, f, i]
            df_v2 = (cpl + cpr) - (corr[PL, i] + corr[PR, i])
            df_s22 = z1 * (cpl - cpr) - z1 * (corr[PL, i] - corr[PR, i])
            df_v1 = (csl + csr) - (corr[SL, i] + corr[SR, i])
            df_s12 = z2 * (csl - csr) - z2 * (corr[SL, i] - corr[SR, i])
            ds22 = -r * (dq_s22 + df_s22)
            q[V2, j, i] -= r * (dq_v2 + df_v2)
            q[S22, j, i] += ds22
            q[S11, j, i] += ratio * ds22
            q[S33, j, i] += ratio * ds22
            q[V1, j, i] -= r * (dq_v1 + df_v1)
            q[S12, j, i] -= r * (dq_s12 + df_s12)
            corr[PL, i] = cpl
            corr[PR, i] = cpr
            corr[SL, i] = csl
            corr[SR, i] = csr
