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
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2


@njit(cache=True)
def sweep_x(q, rho, lam, mu, dx, dt, w_left, t_left, w_right, t_right):
    """Advance ``q`` by ``dt`` with the x-direction operator, in place.

    Parameters
    ----------
    q : (NQ, ny, nx) float64 — velocities m/s, stresses Pa.
    rho, lam, mu : density kg/m^3, Lame constants Pa.
    dx, dt : cell size m, time step s.
    w_left, t_left, w_right, t_right : (2, ny) boundary velocity (m/s) and traction (Pa)
        on the left (n = -x) and right (n = +x) sides.
    """
    ny, nx = q.shape[1], q.shape[2]
    m = lam + 2.0 * mu
    z1 = np.sqrt(rho * m)
    z2 = np.sqrt(rho * mu)
    a_v = dt / (rho * dx)
    a_p = dt * m / dx
    a_l = dt * lam / dx
    a_s = dt * mu / dx
    for j in range(ny):
        # left boundary face: t = sigma.n with n = -x, so sigma_xx = -t_x, sigma_xy = -t_y
        vp_prev = w_left[0, j]
        sp_prev = -t_left[0, j]
        vs_prev = w_left[1, j]
        ss_prev = -t_left[1, j]
        for i in range(nx):
            if i < nx - 1:
                vl = q[V1, j, i]
                vr = q[V1, j, i + 1]
                sl = q[S11, j, i]
                sr = q[S11, j, i + 1]
                vp = 0.5 * (vl + vr) + 0.5 * (sr - sl) / z1
                sp = 0.5 * (sl + sr) + 0.5 * z1 * (vr - vl)
                vl = q[V2, j, i]
                vr = q[V2, j, i + 1]
                sl = q[S12, j, i]
                sr = q[S12, j, i + 1]
                vs = 0.5 * (vl + vr) + 0.5 * (sr - sl) / z2
                ss = 0.5 * (sl + sr) + 0.5 * z2 * (vr - vl)
            else:
                vp = w_right[0, j]
                sp = t_right[0, j]
                vs = w_right[1, j]
                ss = t_right[1, j]
            dvp = vp - vp_prev
            q[V1, j, i] += a_v * (sp - sp_prev)
            q[V2, j, i] += a_v * (ss - ss_prev)
            q[S11, j, i] += a_p * dvp
            q[S22, j, i] += a_l * dvp
            q[S33, j, i] += a_l * dvp
            q[S12, j, i] += a_s * (vs - vs_prev)
            vp_prev = vp
            sp_prev = sp
            vs_prev = vs
            ss_prev = ss


@njit(cache=True)
def sweep_y(q, rho, lam, mu, dy, dt, w_bottom, t_bottom, w_top, t_top, face_prev, face_next):
    """Advance ``q`` by ``dt`` with the y-direction operator, in place.

    Parameters
    ----------
    q : (NQ, ny, nx) float64.
    w_bottom, t_bottom, w_top, t_top : (2, nx) boundary velocity and traction on the bottom
        (n = -y) and top (n = +y) sides.
    face_prev, face_next : (4, nx) scratch rows of face values (v2*, s22*, v1*, s12*).
    """
    ny, nx = q.shape[1], q.shape[2]
    m = lam + 2.0 * mu
    z1 = np.sqrt(rho * m)
    z2 = np.sqrt(rho * mu)
    a_v = dt / (rho * dy)
    a_p = dt * m / dy
    a_l = dt * lam / dy
    a_s = dt * mu / dy
    for i in range(nx):
        face_prev[0, i] = w_bottom[1, i]
        face_prev[1, i] = -t_bottom[1, i]
        face_prev[2, i] = w_bottom[0, i]
        face_prev[3, i] = -t_bottom[0, i]
    for j in range(ny):
        if j < ny - 1:
            for i in range(nx):
                vl = q[V2, j, i]
                vr = q[V2, j + 1, i]
                sl = q[S22, j, i]
                sr = q[S22, j + 1, i]
                face_next[0, i] = 0.5 * (vl + vr) + 0.5 * (sr - sl) / z1
                face_next[1, i] = 0.5 * (sl + sr) + 0.5 * z1 * (vr - vl)
                vl = q[V1, j, i]
                vr = q[V1, j + 1, i]
                sl = q[S12, j, i]
                sr = q[S12, j + 1, i]
                face_next[2, i] = 0.5 * (vl + vr) + 0.5 * (sr - sl) / z2
                face_next[3, i] = 0.5 * (sl + sr) + 0.5 * z2 * (vr - vl)
        else:
            for i in range(nx):
                face_next[0, i] = w_top[1, i]
                face_next[1, i] = t_top[1, i]
                face_next[2, i] = w_top[0, i]
                face_next[3, i] = t_top[0, i]
        for i in range(nx):
            dvp = face_next[0, i] - face_prev[0, i]
            q[V2, j, i] += a_v * (face_next[1, i] - face_prev[1, i])
            q[V1, j, i] += a_v * (face_next[3, i] - face_prev[3, i])
            q[S22, j, i] += a_p * dvp
            q[S11, j, i] += a_l * dvp
            q[S33, j, i] += a_l * dvp
            q[S12, j, i] += a_s * (face_next[2, i] - face_prev[2, i])
            face_prev[0, i] = face_next[0, i]
            face_prev[1, i] = face_next[1, i]
            face_prev[2, i] = face_next[2, i]
            face_prev[3, i] = face_next[3, i]
