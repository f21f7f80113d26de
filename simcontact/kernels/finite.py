"""Kernels of the finite-deformation (updated Lagrangian) mode: the grid moves with the material.

A body's nodes ``nodes`` (2, ny + 1, nx + 1) m move every step with node velocities taken from
the cell-centred scheme (:func:`node_velocities`); its geometry (the mapped kernels' face
normals and lengths ``xi_ln``, ``eta_ln``, the cells' ``1/A`` and ``1/rho``) is recomputed from
the moved nodes (:func:`grid_geometry`), and the stresses are turned with each cell's spin
(:func:`jaumann_rotation`). Node ``[j, i]`` is the lower-left corner of cell ``(j, i)``; a cell's
corners counter-clockwise are ``(j, i), (j, i + 1), (j + 1, i + 1), (j + 1, i)``.

The node velocity rule::

    every node:  the linear field fitted (least squares, weighted by the cells' masses rho0 A0)
                 to the velocities of the 2 x 2 cells nearest to it (its four cells inside; at a
                 side the two beside it and the two inward of them; at a corner the corner's
                 2 x 2 block), evaluated at the node; at the step's start and end, averaged
    side node:   its normal part replaced by the normal velocity of its two side faces
                 (interpolated to the node; w_f the face's velocity over the step from its boundary stage
                 or contact solve; n the node's normal, of the faces' L n summed)
    corner node: the velocity whose normal parts are the two sides' normal velocities, each
                 extrapolated along its side from its two end faces (where the sides meet at
                 less than 30 degrees, as a side node between the two end faces)

The fit is exact for a linear velocity field on any grid (a rigid rotation turns the grid
rigidly, to the time integration's (omega dt)^2 per radian); on a uniform grid inside it is the
mass-weighted average of the four cells. The faces' normal velocity is what the boundary
condition imposes (a prescribed velocity, a die's non-penetration); their tangential velocity is
their cell's, half a cell inward, which would let a spinning body's sides slide against the
interior, so the tangential part comes from the fit.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2


@njit(cache=True, nogil=True, error_model="numpy")
def node_velocities(q, mass, centroids, nodes, out):
    """Node velocities (m/s) of the cells' velocities into ``out`` (2, ny + 1, nx + 1): the
    mass-weighted least-squares linear fit of the 2 x 2 cells nearest to each node, at the node
    (module docstring). ``q`` (NQ, ny, nx); ``mass`` (ny, nx) kg/m; ``centroids`` (2, ny, nx) and
    ``nodes`` (2, ny + 1, nx + 1) the current ones, m."""
    ny, nx = q.shape[1], q.shape[2]
    for j in range(ny + 1):
        j0 = min(max(j - 1, 0), ny - 2)
        for i in range(nx + 1):
            i0 = min(max(i - 1, 0), nx - 2)
            _fit_node(q, mass, centroids, nodes[0, j, i], nodes[1, j, i], j0, i0, out, j, i)


@njit(cache=True, inline="always")
def _fit_node(q, mass, centroids, px, py, j0, i0, out, j, i):
    """``out[:, j, i]``: at (px, py) the weighted least-squares linear fit ``v = a + B d`` (``d``
    from the point) of the cells ``j0 .. j0 + 1``, ``i0 .. i0 + 1``: ``a = (r0 - s.M^-1 r) / (S -
    s.M^-1 s)`` with ``S = sum w``, ``s = sum w d``, ``M = sum w d d^T``, ``r0 = sum w v``, ``r =
    sum w d v``."""
    S = 0.0
    s1 = 0.0
    s2 = 0.0
    m11 = 0.0
    m12 = 0.0
    m22 = 0.0
    a0 = 0.0
    a1 = 0.0
    b0 = 0.0
    b1 = 0.0
    c0 = 0.0
    c1 = 0.0
    for jj in range(j0, j0 + 2):
        for ii in range(i0, i0 + 2):
            w = mass[jj, ii]
            d1 = centroids[0, jj, ii] - px
            d2 = centroids[1, jj, ii] - py
            u = q[V1, jj, ii]
            v = q[V2, jj, ii]
            S += w
            s1 += w * d1
            s2 += w * d2
            m11 += w * d1 * d1
            m12 += w * d1 * d2
            m22 += w * d2 * d2
            a0 += w * u
            a1 += w * v
            b0 += w * d1 * u
            b1 += w * d2 * u
            c0 += w * d1 * v
            c1 += w * d2 * v
    inv_det = 1.0 / (m11 * m22 - m12 * m12)
    # g = M^-1 s
    g1 = (m22 * s1 - m12 * s2) * inv_det
    g2 = (m11 * s2 - m12 * s1) * inv_det
    den = 1.0 / (S - (g1 * s1 + g2 * s2))
    out[0, j, i] = (a0 - (g1 * b0 + g2 * b1)) * den
    out[1, j, i] = (a1 - (g1 * c0 + g2 * c1)) * den


@njit(cache=True, nogil=True, error_model="numpy")
def step_node_velocities(v_start, v_end, xi_ln, eta_ln, sides, v_mid):
    """The velocity each node moves with over the step into ``v_mid`` (2, ny + 1, nx + 1):
    ``(v_start + v_end) / 2`` of the fits at the step's start and end (the trapezoidal rule: a
    rigid rotation moves a node along its chord), the side nodes' normal part replaced by their
    faces' (``sides = (w_left, w_right, w_bottom, w_top)`` (2, n_faces) m/s, the faces'
    velocities over the step; ``xi_ln``, ``eta_ln`` the current normals and lengths). Then
    ``v_start = v_end`` (the next step's start)."""
    ny1, nx1 = v_mid.shape[1], v_mid.shape[2]
    ny, nx = ny1 - 1, nx1 - 1
    for j in range(ny1):
        for i in range(nx1):
            for c in range(2):
                v_mid[c, j, i] = 0.5 * (v_start[c, j, i] + v_end[c, j, i])
                v_start[c, j, i] = v_end[c, j, i]
    w_left, w_right, w_bottom, w_top = sides
    for j in range(1, ny):  # left (i = 0) and right (i = nx): xi faces j - 1, j (grid normal to +i)
        _side_normal(v_mid, j, 0, -1.0, xi_ln, j - 1, 0, j, 0, w_left, j - 1, j)
        _side_normal(v_mid, j, nx, 1.0, xi_ln, j - 1, nx, j, nx, w_right, j - 1, j)
    for i in range(1, nx):  # bottom (j = 0) and top (j = ny): eta faces i - 1, i (grid normal to +j)
        _side_normal(v_mid, 0, i, -1.0, eta_ln, 0, i - 1, 0, i, w_bottom, i - 1, i)
        _side_normal(v_mid, ny, i, 1.0, eta_ln, ny, i - 1, ny, i, w_top, i - 1, i)
    # corners: the normal velocity of each of the two sides, extrapolated along it from its two end
    # faces (exact for a linear field; a die contact's uniform normal velocity kept)
    _corner(v_mid, 0, 0, -1.0, xi_ln, 0, 0, 1, 0, w_left, 0, 1, -1.0, eta_ln, 0, 0, 0, 1, w_bottom, 0, 1)
    _corner(v_mid, 0, nx, 1.0, xi_ln, 0, nx, 1, nx, w_right, 0, 1, -1.0, eta_ln, 0, nx - 1, 0, nx - 2, w_bottom,
            nx - 1, nx - 2)
    _corner(v_mid, ny, 0, -1.0, xi_ln, ny - 1, 0, ny - 2, 0, w_left, ny - 1, ny - 2, 1.0, eta_ln, ny, 0, ny, 1,
            w_top, 0, 1)
    _corner(v_mid, ny, nx, 1.0, xi_ln, ny - 1, nx, ny - 2, nx, w_right, ny - 1, ny - 2, 1.0, eta_ln, ny, nx - 1,
            ny, nx - 2, w_top, nx - 1, nx - 2)


@njit(cache=True, inline="always")
def _end_normal(sgn, ln, j0, i0, j1, i1, w, k0, k1):
    """``(n1, n2, wn, l0, w0n)``: the outward normal of a side's end face 0 (``ln[:, j0, i0]``),
    the side's normal velocity extrapolated from faces 0 and 1 to the end node (face centres at
    L0 / 2 and L0 + L1 / 2 from it), face 0's length and its own normal velocity."""
    l0 = ln[2, j0, i0]
    l1 = ln[2, j1, i1]
    n1 = sgn * ln[0, j0, i0]
    n2 = sgn * ln[1, j0, i0]
    w0 = w[0, k0] * n1 + w[1, k0] * n2
    w1 = w[0, k1] * sgn * ln[0, j1, i1] + w[1, k1] * sgn * ln[1, j1, i1]
    return n1, n2, w0 + (w0 - w1) * l0 / (l0 + l1), l0, w0


#: a corner whose sides' normals are at least this far from parallel (|n_a x n_b|, 30 degrees) is
#: a corner of the body; below, the sides meet nearly straight (the disk map's 45-degree points)
CORNER_SINE = 0.5


@njit(cache=True, inline="always")
def _corner(v, j, i, sa, la, ja0, ia0, ja1, ia1, wa, ka0, ka1, sb, lb, jb0, ib0, jb1, ib1, wb, kb0, kb1):
    """Corner node (j, i) of sides a and b: the velocity whose normal parts are the two sides'
    normal velocities (:func:`_end_normal`); where the sides meet nearly straight
    (|n_a x n_b| < :data:`CORNER_SINE`) it is a side node between the two end faces (their
    normal velocity interpolated to it along their mean normal, the tangential part kept)."""
    a1, a2, wa_n, l_a, wa0 = _end_normal(sa, la, ja0, ia0, ja1, ia1, wa, ka0, ka1)
    b1, b2, wb_n, l_b, wb0 = _end_normal(sb, lb, jb0, ib0, jb1, ib1, wb, kb0, kb1)
    det = a1 * b2 - a2 * b1
    if abs(det) > CORNER_SINE:
        v[0, j, i] = (wa_n * b2 - wb_n * a2) / det
        v[1, j, i] = (a1 * wb_n - b1 * wa_n) / det
        return
    m1 = l_a * a1 + l_b * b1
    m2 = l_a * a2 + l_b * b2
    inv = 1.0 / np.sqrt(m1 * m1 + m2 * m2)
    m1 *= inv
    m2 *= inv
    # each face's full velocity along the node's normal, interpolated (the other's length weighs)
    wn = ((l_b * wa[0, ka0] + l_a * wb[0, kb0]) * m1 + (l_b * wa[1, ka0] + l_a * wb[1, kb0]) * m2) / (l_a + l_b)
    dn = wn - (v[0, j, i] * m1 + v[1, j, i] * m2)
    v[0, j, i] += dn * m1
    v[1, j, i] += dn * m2


@njit(cache=True, inline="always")
def _side_normal(v, j, i, sgn, ln, fja, fia, fjb, fib, w, ka, kb):
    """Side node (j, i) between the side faces a = ``ln[:, fja, fia]`` and b (normals and lengths
    of :mod:`.mapped`, ``sgn`` turns them outward; velocities ``w[:, ka]``, ``w[:, kb]``): its
    normal velocity (along the normal of the faces' ``L n`` summed) replaced by the faces',
    interpolated to the node."""
    la = ln[2, fja, fia]
    lb = ln[2, fjb, fib]
    m1 = la * ln[0, fja, fia] + lb * ln[0, fjb, fib]
    m2 = la * ln[1, fja, fia] + lb * ln[1, fjb, fib]
    inv = sgn / np.sqrt(m1 * m1 + m2 * m2)
    m1 *= inv
    m2 *= inv
    # the faces' centres lie L_a / 2 and L_b / 2 from the node: interpolated to it (exact for a
    # linear field along a straight side), each weighs with the other's length
    wn = ((lb * w[0, ka] + la * w[0, kb]) * m1 + (lb * w[1, ka] + la * w[1, kb]) * m2) / (la + lb)
    dn = wn - (v[0, j, i] * m1 + v[1, j, i] * m2)
    v[0, j, i] += dn * m1
    v[1, j, i] += dn * m2


@njit(cache=True, nogil=True, error_model="numpy")
def move_nodes(nodes, v_mid, dt):
    """``nodes += dt v_mid``, in place (m; ``v_mid`` from :func:`step_node_velocities`)."""
    for j in range(nodes.shape[1]):
        for i in range(nodes.shape[2]):
            for c in range(2):
                nodes[c, j, i] += dt * v_mid[c, j, i]


@njit(cache=True, nogil=True, error_model="numpy")
def grid_geometry(nodes, inv_mass, xi_ln, eta_ln, inv, area, h_cell, centroids):
    """The mapped kernels' geometry of the current ``nodes``, in place: face normals and lengths
    (``xi_ln`` (3, ny, nx + 1), ``eta_ln`` (3, ny + 1, nx), as
    :class:`..geometry.mapped_grids.GridGeometry`), cell areas ``area`` (ny, nx) m^2, ``inv``
    (2, ny, nx) = (1/A, 1/rho) with ``rho = mass / A`` (``inv_mass`` (ny, nx) 1/kg per m), ``h_cell`` (ny, nx) the length that
    sets the time step (area over longest face, m) and ``centroids`` (2, ny, nx) m.

    Returns ``(worst_turn, worst_cell, h_min, h_min_cell, inv_rho_max)``: the smallest corner
    cross product of a cell over its area (1 for a square, in general ``sin(angle) l_a l_b / A``;
    <= 0: a corner turns clockwise, the cell is folded) and the flat index of its cell, the
    smallest ``h_cell`` and its cell, the largest ``1/rho``.
    """
    X = nodes[0]
    Y = nodes[1]
    ny, nx = area.shape
    for j in range(ny):
        for i in range(nx + 1):
            dx = X[j + 1, i] - X[j, i]
            dy = Y[j + 1, i] - Y[j, i]
            ln = np.sqrt(dx * dx + dy * dy)
            r = 1.0 / ln
            xi_ln[0, j, i] = dy * r
            xi_ln[1, j, i] = -dx * r
            xi_ln[2, j, i] = ln
    for j in range(ny + 1):
        for i in range(nx):
            dx = X[j, i + 1] - X[j, i]
            dy = Y[j, i + 1] - Y[j, i]
            ln = np.sqrt(dx * dx + dy * dy)
            r = 1.0 / ln
            eta_ln[0, j, i] = -dy * r
            eta_ln[1, j, i] = dx * r
            eta_ln[2, j, i] = ln
    worst = np.inf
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
            # centroid: the triangles (0, 1, 2) and (0, 2, 3) weighted by their areas
            t1 = 0.5 * ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0))
            t2 = a - t1
            inv_a = 1.0 / a
            third = inv_a * (1.0 / 3.0)
            centroids[0, j, i] = (t1 * (x0 + x1 + x2) + t2 * (x0 + x2 + x3)) * third
            centroids[1, j, i] = (t1 * (y0 + y1 + y2) + t2 * (y0 + y2 + y3)) * third
            inv[0, j, i] = inv_a
            ir = a * inv_mass[j, i]
            inv[1, j, i] = ir
            if ir > inv_rho_max:
                inv_rho_max = ir
            # the corners' cross products (the turn of the boundary at each) over the area
            l01 = eta_ln[2, j, i]
            l12 = xi_ln[2, j, i + 1]
            l23 = eta_ln[2, j + 1, i]
            l30 = xi_ln[2, j, i]
            s = min(min(_turn(x3, y3, x0, y0, x1, y1), _turn(x0, y0, x1, y1, x2, y2)),
                    min(_turn(x1, y1, x2, y2, x3, y3), _turn(x2, y2, x3, y3, x0, y0))) * inv_a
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
def _turn(xa, ya, xb, yb, xc, yc):
    """Cross product of the path a -> b -> c at corner b (> 0 turning counter-clockwise), m^2."""
    return (xb - xa) * (yc - yb) - (yb - ya) * (xc - xb)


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
    ``sigma' = W sigma - sigma W`` integrated as a rotation, ``sigma <- R sigma R^T``, ``R`` the
    Cayley (Hughes–Winget) rotation of ``W dt`` (``exp(W dt)`` to ``O((w dt)^3)``, exactly
    orthogonal: the stress invariants are kept to round-off; ``w = W_12``).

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
            # the Cayley (Hughes–Winget) rotation (I - W dt / 2)^-1 (I + W dt / 2): orthogonal to
            # round-off (c^2 + s^2 = 1) without trigonometry, its angle a + O(a^3)
            h = 0.25 * a * a
            inv_h = 1.0 / (1.0 + h)
            c = (1.0 - h) * inv_h
            s = a * inv_h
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
