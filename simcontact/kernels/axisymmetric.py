"""The geometric (hoop) terms of the axisymmetric velocity–stress equations, integrated exactly.

In the (r, z) half-plane (x = r, y = z, S33 = the hoop stress s_tt) the cylindrical equations are
the plane-strain ones (the Cartesian flux update) plus the source terms, per cell at radius r::

    rho dv_r/dt = (s_rr - s_tt) / r        ds_rr/dt = lam v_r / r
    rho dv_z/dt = s_rz / r                 ds_zz/dt = lam v_r / r
                                           ds_tt/dt = (lam + 2 mu) v_r / r      (s_rz: none)

The source alone is linear with constant coefficients in each cell: v_r and d = s_rr - s_tt
oscillate (dd/dt = -2 mu v_r / r) at omega = sqrt(2 mu / rho) / r, s_rz stays constant. With
theta = omega h, Z = sqrt(2 mu rho), the exact step over h is::

    v_r <- v_r cos(theta) + d sin(theta) / Z
    (1/r) int v_r dt = v_r sin(theta) / (omega r) + d (1 - cos(theta)) / (2 mu)
    s_rr, s_zz += lam (1/r) int v_r dt ;  s_tt += (lam + 2 mu) (1/r) int v_r dt
    v_z += h s_rz / (rho r)

Exact, hence stable for any h: next to the axis (r = dr/2) omega dt reaches 1.4 at CFL 0.9,
where an explicit step of the source would not be.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2

#: rows of the coefficient table of :func:`source_coefficients`
COS, SIN_Z, SIN_R, VERSINE_R, AXIAL = range(5)
NCOEF = 5


def source_coefficients(radius: np.ndarray, h: float, rho: float, mu: float, out: np.ndarray) -> None:
    """Fill ``out`` (NCOEF, *radius.shape) with the exact step's coefficients for a step of ``h``
    seconds at the cell radii ``radius`` (m, > 0): cos(theta), sin(theta)/Z, sin(theta)/(omega r)
    (s/m), (1 - cos(theta))/(2 mu) (1/Pa) and h/(rho r) (s m^2/kg)."""
    c_hoop = np.sqrt(2.0 * mu / rho)  # omega r, m/s
    theta = c_hoop * h / radius
    out[COS] = np.cos(theta)
    out[SIN_Z] = np.sin(theta) / np.sqrt(2.0 * mu * rho)
    out[SIN_R] = np.sin(theta) / c_hoop
    out[VERSINE_R] = (1.0 - out[COS]) / (2.0 * mu)
    out[AXIAL] = h / (rho * radius)


@njit(cache=True, nogil=True)
def hoop_source_rows(q, j0, j1, coef, lam, mu):
    """The exact source step (the module's formulas) on rows ``j0 .. j1 - 1`` of ``q`` (NQ, ny, nx).

    ``coef`` (NCOEF, 1 or ny, nx): one row of coefficients for a rectangle (the radius depends on
    the column only) or one per row (a mapped grid's cell centroids).
    """
    nx = q.shape[2]
    per_row = coef.shape[1] > 1
    lam2mu = lam + 2.0 * mu
    for j in range(j0, j1):
        jc = j if per_row else 0
        for i in range(nx):
            v = q[V1, j, i]
            d = q[S11, j, i] - q[S33, j, i]
            rate = coef[SIN_R, jc, i] * v + coef[VERSINE_R, jc, i] * d  # (1/r) int v_r dt
            q[V1, j, i] = coef[COS, jc, i] * v + coef[SIN_Z, jc, i] * d
            q[V2, j, i] += coef[AXIAL, jc, i] * q[S12, j, i]
            q[S11, j, i] += lam * rate
            q[S22, j, i] += lam * rate
            q[S33, j, i] += lam2mu * rate
    return 0.0
