"""Two-body contact where a side has a normal per face: :mod:`.body_contact` for mapped bodies.

The pass of :mod:`.body_contact` (problem (2.1) with ``m = 2d`` per master point, the master
point against the closest point of the slave's deformed boundary, the reaction shared by the
slave's two faces) with what a mapped side has: every face ``k`` its own undeformed outward
normal and length (``geometry[:, k] = (n1, n2, L)``, dimensionless and m), so that

- the master point's impedance is ``Z(n_k)`` of its face, the slave point's ``Z(n_s)`` of the
  normal interpolated between its two faces (renormalised), each face's free-surface velocity
  taken with the face's own normal before the interpolation;
- the reaction on the slave's face ``j`` is the master's force ``L_k t_k`` times the
  interpolation weight, over ``L_j``: the forces on the two bodies cancel to round-off;
- the slave's polyline (its deformed face centres) is searched by distance from the previous
  point's segment (a side need not run along an axis), and its ends are judged along each end
  face's undeformed tangent, pointing away from the side, with half that face's length as the
  end's half cell.

A rectangle's side in a mixed pair is given the same way (its one normal repeated, its face
size as the length); a pair of rectangles keeps :mod:`.body_contact`, whose compiled code is
unchanged. Sums are weighted by the face lengths: powers in W and forces in N per unit depth.
"""

import numpy as np
from numba import njit

from ..kernels.boundary import free_surface_point, impedance_matrix
from .problem import STATE_OPEN as OPEN
from .problem import classify_state, solve_frictionless, solve_with_friction

SQRT2 = np.sqrt(2.0)


@njit(cache=True, inline="always")
def _segment_distance(px, py, xs, ys, j):
    """Squared distance (m^2) from ``(px, py)`` to segment ``j`` of the polyline and the
    segment parameter ``s`` in [0, 1] of the closest point."""
    ex = xs[j + 1] - xs[j]
    ey = ys[j + 1] - ys[j]
    l2 = ex * ex + ey * ey
    s = ((px - xs[j]) * ex + (py - ys[j]) * ey) / l2 if l2 > 0 else 0.0
    s = min(1.0, max(0.0, s))
    dx = px - (xs[j] + s * ex)
    dy = py - (ys[j] + s * ey)
    return dx * dx + dy * dy, s


@njit(cache=True)
def closest_on_curve(px, py, xs, ys, start, scan):
    """Segment ``j`` and parameter ``s`` of the point of the polyline through ``(xs, ys)``
    closest to ``(px, py)``. With ``scan`` every segment is looked at; otherwise the search
    goes downhill in distance from segment ``start`` and then looks at two segments either side
    (the master points come in order along their side, so the previous point's segment is
    close)."""
    n = xs.shape[0]
    best = np.inf
    bj = 0
    bs = 0.0
    if scan:
        lo, hi = 0, n - 1
    else:
        j0 = max(0, min(start, n - 2))
        d0, _ = _segment_distance(px, py, xs, ys, j0)
        while j0 > 0:
            d, _ = _segment_distance(px, py, xs, ys, j0 - 1)
            if d >= d0:
                break
            j0 -= 1
            d0 = d
        while j0 < n - 2:
            d, _ = _segment_distance(px, py, xs, ys, j0 + 1)
            if d >= d0:
                break
            j0 += 1
            d0 = d
        lo, hi = max(0, j0 - 2), min(n - 1, j0 + 3)
    for j in range(lo, hi):
        d, s = _segment_distance(px, py, xs, ys, j)
        if d < best:
            best = d
            bj = j
            bs = s
    return bj, bs


@njit(cache=True, inline="always")
def _mapped_body_contact_pass(frictional, pos_m, v0m, t0m, geo_m, con_m, pos_s, v0s, t0s, geo_s, con_s, dt, f,
                              eps, tau, max_outer, max_inner, diagonal, t_master, t_slave, out, state,
                              iterations, n_hat_out, dual, scratch, work):
    """One pass, master side against slave side; adds tractions (Pa) to ``t_master`` (2, n_m)
    and ``t_slave`` (2, n_s). Returns ``(friction_power, fx, fy, max_iterations,
    unconverged)``: the friction dissipation (W per unit depth) and the force on the master
    body (N per unit depth).

    ``pos_*`` (2, n) the deformed face centres (m), ``v0*``, ``t0*`` (2, n) the face states
    (the traction with each face's own outward normal), ``geo_*`` (3, n) each face's outward
    unit normal and length (m), ``con_m = (Z1, Z2)``, ``con_s = (Z1, Z2, e0x, e0y, e1x, e1y)``
    with ``e0``, ``e1`` the slave's undeformed unit tangents at its first and last face,
    pointing away from the side. ``out`` (5, n_m): pressure (Pa), shear (Pa), gap (m), slip
    velocity (m/s), the overlap the scene starts with (m, NaN until the first gap sets it), as
    in :func:`.body_contact._body_contact_pass`; ``scratch`` (16, 4), ``work`` (8, 4),
    ``dual`` (4, n_m). ``frictional`` is a constant of the two kernels below.
    """
    xm = pos_m[0]
    ym = pos_m[1]
    xs = pos_s[0]
    ys = pos_s[1]
    z1m, z2m = con_m[0], con_m[1]
    z1s, z2s = con_s[0], con_s[1]
    e0x, e0y, e1x, e1y = con_s[2], con_s[3], con_s[4], con_s[5]
    pressure = out[0]
    shear = out[1]
    gap = out[2]
    slip = out[3]
    overlap0 = out[4]
    A = scratch[0:4, :]
    A_inv = scratch[4:8, :]
    w_bar = scratch[8, :]
    g = scratch[9, :]
    w = scratch[10, :]
    b = scratch[11, :]
    T = scratch[12:16, 0:1]
    w_ref = scratch[12:16, 1]  # zeros: omega is of v+ - v-
    lam = scratch[12:16, 2]
    for i in range(4):
        w_ref[i] = 0.0
        for k in range(4):
            A[i, k] = 0.0
            A_inv[i, k] = 0.0
    alpha = min(z2m, z2s)
    inv_z1m, inv_z2m, inv_z1s, inv_z2s = 1.0 / z1m, 1.0 / z2m, 1.0 / z1s, 1.0 / z2s
    ns = xs.shape[0]
    last = ns - 1
    half0 = 0.5 * geo_s[2, 0]
    half1 = 0.5 * geo_s[2, last]
    friction_power = 0.0
    fx = 0.0
    fy = 0.0
    max_it = 0
    unconverged = 0
    j = 0
    scan = True  # the first point with a partner looks at the whole slave side
    for k in range(xm.shape[0]):
        nm1, nm2, lm = geo_m[0, k], geo_m[1, k], geo_m[2, k]
        past0 = (xm[k] - xs[0]) * e0x + (ym[k] - ys[0]) * e0y  # > 0: beyond the first face centre
        past1 = (xm[k] - xs[last]) * e1x + (ym[k] - ys[last]) * e1y
        if ns > 1 and (past0 > half0 or past1 > half1):
            pressure[k] = 0.0
            shear[k] = 0.0
            gap[k] = np.nan
            slip[k] = 0.0
            state[k] = OPEN
            iterations[k] = 0
            continue
        if ns > 1:
            j, s = closest_on_curve(xm[k], ym[k], xs, ys, j, scan)
            scan = False
            j1 = j + 1
            ex = xs[j1] - xs[j]
            ey = ys[j1] - ys[j]
            le = np.sqrt(ex * ex + ey * ey)
            # the slave's deformed outward normal: the segment normal on the side of its faces' normals
            qx = ey / le
            qy = -ex / le
            if qx * (geo_s[0, j] + geo_s[0, j1]) + qy * (geo_s[1, j] + geo_s[1, j1]) < 0.0:
                qx = -qx
                qy = -qy
        else:
            s = 0.0
            j1 = 0
            qx = geo_s[0, 0]
            qy = geo_s[1, 0]
        nx = -qx
        ny = -qy
        px = (1.0 - s) * xs[j] + s * xs[j1]
        py = (1.0 - s) * ys[j] + s * ys[j1]
        d = (px - xm[k]) * nx + (py - ym[k]) * ny
        beyond_start = ns > 1 and past0 > 0.0
        beyond_end = ns > 1 and past1 > 0.0
        if beyond_start or beyond_end:
            # over the end face's half cell: the slave's corner, the meet of its side (depth -d
            # along the end face's undeformed normal) and its end wall half a face past the end
            # face centre along the tangent e (depth -d_wall); inside by the smaller depth (the
            # rectangle's rule, :func:`.body_contact._body_contact_pass`, in the end face's frame)
            j, j1, s, end, ex, ey, half = last - 1, last, 1.0, last, e1x, e1y, half1
            if beyond_start:
                j, j1, s, end, ex, ey, half = 0, 1, 0.0, 0, e0x, e0y, half0
            px = xs[end]
            py = ys[end]
            d = (xm[k] - px) * geo_s[0, end] + (ym[k] - py) * geo_s[1, end]
            nx = -geo_s[0, end]
            ny = -geo_s[1, end]
            d_wall = (xm[k] - px) * ex + (ym[k] - py) * ey - half
            if d_wall > d:
                d = d_wall
                nx = -ex
                ny = -ey
        # the slave point's undeformed normal, between its two faces' (for its impedance)
        sn1 = (1.0 - s) * geo_s[0, j] + s * geo_s[0, j1]
        sn2 = (1.0 - s) * geo_s[1, j] + s * geo_s[1, j1]
        sl = np.sqrt(sn1 * sn1 + sn2 * sn2)
        sn1 /= sl
        sn2 /= sl
        impedance_matrix(nm1, nm2, z1m, z2m, A[0:2, 0:2], A_inv[0:2, 0:2])
        impedance_matrix(sn1, sn2, z1s, z2s, A[2:4, 2:4], A_inv[2:4, 2:4])
        # free-surface velocities of the master point and of the slave point (each slave face
        # with its own normal, then interpolated)
        w_bar[0], w_bar[1] = free_surface_point(v0m[0, k], v0m[1, k], t0m[0, k], t0m[1, k], nm1, nm2,
                                                inv_z1m, inv_z2m)
        a0, a1 = free_surface_point(v0s[0, j], v0s[1, j], t0s[0, j], t0s[1, j], geo_s[0, j], geo_s[1, j],
                                    inv_z1s, inv_z2s)
        c0, c1 = free_surface_point(v0s[0, j1], v0s[1, j1], t0s[0, j1], t0s[1, j1], geo_s[0, j1], geo_s[1, j1],
                                    inv_z1s, inv_z2s)
        w_bar[2] = (1.0 - s) * a0 + s * c0
        w_bar[3] = (1.0 - s) * a1 + s * c1
        g[0] = -nx
        g[1] = -ny
        g[2] = nx
        g[3] = ny
        if np.isnan(overlap0[k]):
            overlap0[k] = min(d, 0.0)
        h = -(d - overlap0[k]) / dt
        tx = -ny
        ty = nx
        if w_bar[0] * g[0] + w_bar[1] * g[1] + w_bar[2] * g[2] + w_bar[3] * g[3] >= h:
            # both free-surface velocities keep the gap open: no traction
            pressure[k] = 0.0
            shear[k] = 0.0
            gap[k] = d
            slip[k] = (w_bar[0] - w_bar[2]) * tx + (w_bar[1] - w_bar[3]) * ty
            state[k] = OPEN
            iterations[k] = 0
            n_hat_out[0, k] = nx
            n_hat_out[1, k] = ny
            for i in range(4):
                dual[i, k] = 0.0
            continue
        T[0, 0] = tx / SQRT2
        T[1, 0] = ty / SQRT2
        T[2, 0] = -tx / SQRT2
        T[3, 0] = -ty / SQRT2
        b[0] = 0.5 * (A[0, 0] * nx + A[0, 1] * ny)
        b[1] = 0.5 * (A[1, 0] * nx + A[1, 1] * ny)
        b[2] = -0.5 * (A[2, 2] * nx + A[2, 3] * ny)
        b[3] = -0.5 * (A[3, 2] * nx + A[3, 3] * ny)
        for i in range(4):
            lam[i] = dual[i, k]
        if frictional:
            outer, inner, ok = solve_with_friction(A, A_inv, alpha, w_bar, g, h, T, SQRT2, w_ref, f, b, eps,
                                                   tau, max_outer, max_inner, diagonal, w, lam, work)
        else:
            solve_frictionless(A_inv, w_bar, g, h, w)
            inner, ok = 0, True
        for i in range(4):
            dual[i, k] = lam[i]
        d0 = w[0] - w_bar[0]
        d1 = w[1] - w_bar[1]
        tm0 = A[0, 0] * d0 + A[0, 1] * d1
        tm1 = A[1, 0] * d0 + A[1, 1] * d1
        t_master[0, k] += tm0
        t_master[1, k] += tm1
        # the master's force L_k t, shared by the slave's faces j, j1 and spread over their lengths
        fj = (1.0 - s) * lm / geo_s[2, j]
        t_slave[0, j] -= fj * tm0
        t_slave[1, j] -= fj * tm1
        if ns > 1:
            fj1 = s * lm / geo_s[2, j1]
            t_slave[0, j1] -= fj1 * tm0
            t_slave[1, j1] -= fj1 * tm1
        p = -(tm0 * nx + tm1 * ny)
        sh = tm0 * tx + tm1 * ty
        sv = (w[0] - w[2]) * tx + (w[1] - w[3]) * ty
        pressure[k] = p
        shear[k] = sh
        gap[k] = d
        slip[k] = sv
        n_hat_out[0, k] = nx
        n_hat_out[1, k] = ny
        state[k] = classify_state(p, abs(sv), eps)
        iterations[k] = inner
        max_it = max(max_it, inner)
        if not ok:
            unconverged += 1
        friction_power -= sh * sv * lm
        fx += tm0 * lm
        fy += tm1 * lm
    return friction_power, fx, fy, max_it, unconverged


@njit(cache=True)
def mapped_body_contact_pass_frictionless(pos_m, v0m, t0m, geo_m, con_m, pos_s, v0s, t0s, geo_s, con_s, dt, f,
                                          eps, tau, max_outer, max_inner, diagonal, t_master, t_slave, out,
                                          state, iterations, n_hat_out, dual, scratch, work):
    """One frictionless pass (see :func:`_mapped_body_contact_pass`): the projection ``P_K`` only."""
    return _mapped_body_contact_pass(False, pos_m, v0m, t0m, geo_m, con_m, pos_s, v0s, t0s, geo_s, con_s, dt, f,
                                     eps, tau, max_outer, max_inner, diagonal, t_master, t_slave, out, state,
                                     iterations, n_hat_out, dual, scratch, work)


@njit(cache=True)
def mapped_body_contact_pass_coulomb(pos_m, v0m, t0m, geo_m, con_m, pos_s, v0s, t0s, geo_s, con_s, dt, f, eps,
                                     tau, max_outer, max_inner, diagonal, t_master, t_slave, out, state,
                                     iterations, n_hat_out, dual, scratch, work):
    """One pass with Coulomb friction ``f`` (see :func:`_mapped_body_contact_pass`)."""
    return _mapped_body_contact_pass(True, pos_m, v0m, t0m, geo_m, con_m, pos_s, v0s, t0s, geo_s, con_s, dt, f,
                                     eps, tau, max_outer, max_inner, diagonal, t_master, t_slave, out, state,
                                     iterations, n_hat_out, dual, scratch, work)
