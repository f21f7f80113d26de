"""Kernels of the finite-deformation (updated Lagrangian) mode: the grid moves with the material.

A body's nodes ``nodes`` (2, ny + 1, nx + 1) m move every step with node velocities taken from
the cell-centred scheme (:func:`node_velocities`); its geometry (the mapped kernels' face
normals and lengths ``xi_ln``, ``eta_ln``, the cells' ``1/A`` and ``1/rho``) is recomputed from
the moved nodes (:func:`grid_geometry`), and the stresses are turned with each cell's spin
(:func:`jaumann_rotation`). Node ``[j, i]`` is the lower-left corner of cell ``(j, i)``; a cell's
corners counter-clockwise are ``(j, i), (j, i + 1), (j + 1, i + 1), (j + 1, i)``.

The node velocity rule::

    interior node:  v = sum m_c v_c / sum m_c        over its four cells (mass m_c = rho0 A0)
    side node:      v = sum L_f w_f / sum L_f        over its two side faces (w_f: the face's
                                                     velocity from its boundary stage or contact)
    corner node:    the same over the two faces of the two sides that meet there

The mass-weighted average is exact for a uniform motion and (on a uniform grid) for a linear
one, so a rigid rotation turns the grid rigidly; a side node takes the velocity the boundary
condition itself gives its faces (the Riemann solution at the side: a prescribed velocity moves
the side exactly with it, a die contact moves it with the contact solution), which the cell
average would only approximate half a cell inside the body.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2


@njit(cache=True, nogil=True, error_model="numpy")
def node_velocities(q, mass, xi_ln, eta_ln, sides, out):
    """Node velocities (m/s) into ``out`` (2, ny + 1, nx + 1) by the rule of the module
    docstring. ``q`` (NQ, ny, nx); ``mass`` (ny, nx) kg/m; ``xi_ln``, ``eta_ln`` the current
    face normals and lengths (:mod:`.mapped`); ``sides = (w_left, w_right, w_bottom, w_top)``,
    each (2, n_faces) m/s."""
    ny, nx = q.shape[1], q.shape[2]
    w_left, w_right, w_bottom, w_top = sides
    for j in range(1, ny):
        for i in range(1, nx):
            m00 = mass[j - 1, i - 1]
            m01 = mass[j - 1, i]
            m10 = mass[j, i - 1]
            m11 = mass[j, i]
            inv = 1.0 / (m00 + m01 + m10 + m11)
            for c in range(2):
                out[c, j, i] = inv * (m00 * q[V1 + c, j - 1, i - 1] + m01 * q[V1 + c, j - 1, i]
                                      + m10 * q[V1 + c, j, i - 1] + m11 * q[V1 + c, j, i])
    for j in range(1, ny):  # left (i = 0) and right (i = nx) sides: xi faces j - 1, j
        la, lb = xi_ln[2, j - 1, 0], xi_ln[2, j, 0]
        ra, rb = xi_ln[2, j - 1, nx], xi_ln[2, j, nx]
        for c in range(2):
            out[c, j, 0] = (la * w_left[c, j - 1] + lb * w_left[c, j]) / (la + lb)
            out[c, j, nx] = (ra * w_right[c, j - 1] + rb * w_right[c, j]) / (ra + rb)
    for i in range(1, nx):  # bottom (j = 0) and top (j = ny) sides: eta faces i - 1, i
        ba, bb = eta_ln[2, 0, i - 1], eta_ln[2, 0, i]
        ta, tb = eta_ln[2, ny, i - 1], eta_ln[2, ny, i]
        for c in range(2):
            out[c, 0, i] = (ba * w_bottom[c, i - 1] + bb * w_bottom[c, i]) / (ba + bb)
            out[c, ny, i] = (ta * w_top[c, i - 1] + tb * w_top[c, i]) / (ta + tb)
    # corners: the end faces of the two sides that meet there
    _corner(out, 0, 0, xi_ln[2, 0, 0], w_left, 0, eta_ln[2, 0, 0], w_bottom, 0)
    _corner(out, 0, nx, xi_ln[2, 0, nx], w_right, 0, eta_ln[2, 0, nx - 1], w_bottom, nx - 1)
    _corner(out, ny, 0, xi_ln[2, ny - 1, 0], w_left, ny - 1, eta_ln[2, ny, 0], w_top, 0)
    _corner(out, ny, nx, xi_ln[2, ny - 1, nx], w_right, ny - 1, eta_ln[2, ny, nx - 1], w_top, nx - 1)


@njit(cache=True, inline="always")
def _corner(out, j, i, la, wa, ka, lb, wb, kb):
    for c in range(2):
        out[c, j, i] = (la * wa[c, ka] + lb * wb[c, kb]) / (la + lb)


@njit(cache=True, nogil=True, error_model="numpy")
def move_nodes(nodes, v_start, v_end, dt, v_mid):
    """Advance the nodes by one step of ``dt`` (s), in place: interior nodes by the trapezoidal
    rule ``x += dt (v_start + v_end) / 2`` (their velocities at the step's start and end, so a
    rigid rotation moves them along the chord: second order), side nodes by ``dt v_end`` (the
    faces' velocities over the step). ``v_mid`` (2, ny + 1, nx + 1) receives the velocity each
    node moved with; ``v_start`` is overwritten by ``v_end`` (the next step's start)."""
    ny1, nx1 = nodes.shape[1], nodes.shape[2]
    for j in range(ny1):
        side_row = j == 0 or j == ny1 - 1
        for i in range(nx1):
            for c in range(2):
                if side_row or i == 0 or i == nx1 - 1:
                    v = v_end[c, j, i]
                else:
                    v = 0.5 * (v_start[c, j, i] + v_end[c, j, i])
                v_mid[c, j, i] = v
                v_start[c, j, i] = v_end[c, j, i]
                nodes[c, j, i] += dt * v


@njit(cache=True, nogil=True, error_model="numpy")
def grid_geometry(nodes, mass, xi_ln, eta_ln, inv, area, h_cell):
    """The mapped kernels' geometry of the current ``nodes``, in place: face normals and lengths
    (``xi_ln`` (3, ny, nx + 1), ``eta_ln`` (3, ny + 1, nx), as
    :class:`..geometry.mapped_grids.GridGeometry`), cell areas ``area`` (ny, nx) m^2, ``inv``
    (2, ny, nx) = (1/A, 1/rho) with ``rho = mass / A``, and ``h_cell`` (ny, nx) the length that
    sets the time step (area over longest face, m).

    Returns ``(worst_sine, worst_cell, h_min, h_min_cell, inv_rho_max)``: the smallest sine of
    a cell's corner angle (<= 0: a corner turns clockwise, the cell is folded) and the flat
    index of its cell, the smallest ``h_cell`` and its cell, the largest ``1/rho``.
    """
    X = nodes[0]
    Y = nodes[1]
    ny, nx = area.shape
    for j in range(ny):
        for i in range(nx + 1):
            dx = X[j + 1, i] - X[j, i]
            dy = Y[j + 1, i] - Y[j, i]
            ln = np.sqrt(dx * dx + dy * dy)
            xi_ln[0, j, i] = dy / ln
            xi_ln[1, j, i] = -dx / ln
            xi_ln[2, j, i] = ln
    for j in range(ny + 1):
        for i in range(nx):
            dx = X[j, i + 1] - X[j, i]
            dy = Y[j, i + 1] - Y[j, i]
            ln = np.sqrt(dx * dx + dy * dy)
            eta_ln[0, j, i] = -dy / ln
            eta_ln[1, j, i] = dx / ln
            eta_ln[2, j, i] = ln
    worst = 2.0
    worst_cell = -1
    h_min = np.inf
    h_cell_min = -1
    inv_rho_max = 0.0
    for j in range(ny):
        for i in range(nx):
            x0, y0 = X[j, i], Y[j, i]
            x1, y1 = X[j, i + 1], Y[j, i + 1]
            x2, y2 = X[j + 1, i + 1], Y[j + 1, i + 1]
            x3, y3 = X[j + 1, i], Y[j + 1, i]
            a = 0.5 * ((x0 - x2) * (y1 - y3) - (x1 - x3) * (y0 - y2))
            area[j, i] = a
            inv[0, j, i] = 1.0 / a
            ir = a / mass[j, i]
            inv[1, j, i] = ir
            if ir > inv_rho_max:
                inv_rho_max = ir
            # corner sines: edges e_k from corner k to k + 1 (lengths: the faces')
            l01 = eta_ln[2, j, i]
            l12 = xi_ln[2, j, i + 1]
            l23 = eta_ln[2, j + 1, i]
            l30 = xi_ln[2, j, i]
            s = min(_sine(x3, y3, x0, y0, x1, y1, l30, l01), _sine(x0, y0, x1, y1, x2, y2, l01, l12),
                    _sine(x1, y1, x2, y2, x3, y3, l12, l23), _sine(x2, y2, x3, y3, x0, y0, l23, l30))
            if s < worst:
                worst = s
                worst_cell = j * nx + i
            longest = max(max(l01, l12), max(l23, l30))
            h = a / longest
            h_cell[j, i] = h
            if h < h_min:
                h_min = h
                h_cell_min = j * nx + i
    return worst, worst_cell, h_min, h_cell_min, inv_rho_max


@njit(cache=True, inline="always")
def _sine(xa, ya, xb, yb, xc, yc, lab, lbc):
    """Sine of the turn at corner b of the path a -> b -> c (> 0 counter-clockwise)."""
    return ((xb - xa) * (yc - yb) - (yb - ya) * (xc - xb)) / (lab * lbc)


@njit(cache=True, nogil=True, error_model="numpy")
def side_geometry(nodes, xi_ln, eta_ln, normals, lengths, xs, ys):
    """The four sides' outward face normals, lengths and face centres (m) from the current
    nodes, in place: ``normals``, ``lengths``, ``xs``, ``ys`` are tuples (left, right, bottom,
    top) of the sides' arrays."""
    X = nodes[0]
    Y = nodes[1]
    ny, nx = X.shape[0] - 1, X.shape[1] - 1
    for s in range(2):  # left (i = 0, normal -n), right (i = nx, +n)
        i = 0 if s == 0 else nx
        sgn = -1.0 if s == 0 else 1.0
        n, ln, x, y = normals[s], lengths[s], xs[s], ys[s]
        for j in range(ny):
            n[0, j] = sgn * xi_ln[0, j, i]
            n[1, j] = sgn * xi_ln[1, j, i]
            ln[j] = xi_ln[2, j, i]
            x[j] = 0.5 * (X[j, i] + X[j + 1, i])
            y[j] = 0.5 * (Y[j, i] + Y[j + 1, i])
    for s in range(2, 4):  # bottom (j = 0, -n), top (j = ny, +n)
        j = 0 if s == 2 else ny
        sgn = -1.0 if s == 2 else 1.0
        n, ln, x, y = normals[s], lengths[s], xs[s], ys[s]
        for i in range(nx):
            n[0, i] = sgn * eta_ln[0, j, i]
            n[1, i] = sgn * eta_ln[1, j, i]
            ln[i] = eta_ln[2, j, i]
            x[i] = 0.5 * (X[j, i] + X[j, i + 1])
            y[i] = 0.5 * (Y[j, i] + Y[j, i + 1])


@njit(cache=True, nogil=True, error_model="numpy")
def jaumann_rotation(q, nodes, v_mid, inv, dt):
    """Turn each cell's stress with its spin over the step, in place: the Jaumann rate
    ``sigma' = W sigma - sigma W`` integrated exactly, ``sigma <- R sigma R^T``, ``R = exp(W dt)``
    (a rotation by ``-w dt``, ``w = W_12``: the stress invariants are kept to round-off).

    ``W = (grad v - grad v^T) / 2`` from the node velocities ``v_mid`` (2, ny + 1, nx + 1) m/s
    (those the nodes moved with over the step) by Green–Gauss on the current cell (``nodes``,
    ``inv[0]`` its 1/A): ``A dv/dx = sum_edges (v_a + v_b)/2 (y_b - y_a)``, ``A dv/dy = -sum_edges
    (v_a + v_b)/2 (x_b - x_a)``, exact for a linear velocity field (a rigid rotation gives
    ``w = -omega`` in every cell). ``s33`` (normal to the plane) does not turn.
    """
    X = nodes[0]
    Y = nodes[1]
    ny, nx = q.shape[1], q.shape[2]
    for j in range(ny):
        for i in range(nx):
            # corners counter-clockwise: 0 (j, i), 1 (j, i + 1), 2 (j + 1, i + 1), 3 (j + 1, i)
            dy02 = Y[j, i] - Y[j + 1, i + 1]
            dy13 = Y[j, i + 1] - Y[j + 1, i]
            dx02 = X[j, i] - X[j + 1, i + 1]
            dx13 = X[j, i + 1] - X[j + 1, i]
            # Green–Gauss on the quadrilateral: A df/dx = ((f0 - f2) dy13 - (f1 - f3) dy02) / 2
            u02 = v_mid[0, j, i] - v_mid[0, j + 1, i + 1]
            u13 = v_mid[0, j, i + 1] - v_mid[0, j + 1, i]
            w02 = v_mid[1, j, i] - v_mid[1, j + 1, i + 1]
            w13 = v_mid[1, j, i + 1] - v_mid[1, j + 1, i]
            dv1_dy = -0.5 * (u02 * dx13 - u13 * dx02) * inv[0, j, i]
            dv2_dx = 0.5 * (w02 * dy13 - w13 * dy02) * inv[0, j, i]
            a = 0.5 * (dv1_dy - dv2_dx) * dt  # W_12 dt
            c = np.cos(a)
            s = np.sin(a)
            s11, s22, s12 = q[S11, j, i], q[S22, j, i], q[S12, j, i]
            # R = [[c, s], [-s, c]]: R sigma R^T
            q[S11, j, i] = c * c * s11 + 2.0 * c * s * s12 + s * s * s22
            q[S22, j, i] = s * s * s11 - 2.0 * c * s * s12 + c * c * s22
            q[S12, j, i] = c * s * (s22 - s11) + (c * c - s * s) * s12


@njit(cache=True, nogil=True)
def mass_watch_sums(q, mass, lam, mu, area):
    """``(kinetic J, strain J, largest squared speed m^2/s^2)`` of a moving grid's state ``q``
    (NQ, n_cells): kinetic energy with each cell's mass ``mass`` (n_cells,) kg/m, strain energy
    density times the current area ``area`` (n_cells,) m^2 (per unit depth)."""
    kinetic = 0.0
    strain = 0.0
    v2_max = 0.0
    c = lam / (3.0 * lam + 2.0 * mu)
    for k in range(q.shape[1]):
        v2 = q[V1, k] * q[V1, k] + q[V2, k] * q[V2, k]
        kinetic += v2 * mass[k]
        if v2 > v2_max:
            v2_max = v2
        s11 = q[S11, k]
        s22 = q[S22, k]
        s33 = q[S33, k]
        s12 = q[S12, k]
        tr = s11 + s22 + s33
        strain += (s11 * s11 + s22 * s22 + s33 * s33 + 2.0 * s12 * s12 - c * tr * tr) * area[k]
    return 0.5 * kinetic, strain / (4.0 * mu), v2_max
