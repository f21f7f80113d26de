"""First-order Godunov sweeps of the elastic velocity–stress system on a mapped (body-fitted) grid.

The state ``q`` (NQ, ny, nx) keeps its Cartesian components (v1, v2, s11, s22, s12, s33) in
every cell; only the faces know the grid. At a face of unit normal ``n`` (pointing to the
increasing logical index) and length ``L`` the Riemann problem is the rectangle's, in the face's
own frame ``(n, t)``, ``t = (-n2, n1)``::

    rotate:  vn = v.n, vt = v.t, tn = (sigma n).n, tt = (sigma n).t     (each side)
    solve:   (vn*, tn*) acoustic star with Z1,  (vt*, tt*) with Z2      (godunov._star's)
    back:    v* = vn* n + vt* t,   T* = tn* n + tt* t                   (traction sigma* n)

and the face's flux of the linear system is, per unit length, ``-T*/rho`` for the velocity and
``-(lam (v*.n) I + mu (v* n^T + n v*^T))`` for the stress (only v* and T* enter: the other stress
components jump across the waves but carry no flux). A cell's update is the sum over its faces of
``L`` times that flux with the outward normal, divided by its area ``A``::

    rho A dv/dt = sum L T*(out),      A dsigma/dt = sum L [lam (v*.n_out) I + mu (v* n_out^T + n_out v*^T)]

A side face takes ``v* = w``, ``T* = t`` (``sigma n_out``) from its boundary stage, exactly as on
the rectangle. The x (xi) and y (eta) sweeps are split as on the rectangle (stable for
``c1 dt L / A <= 1`` at every face of each sweep); a rectangle given as a mapped grid gives the
rectangle's scheme to round-off.

Geometry arguments come grouped: ``grid = (xi_ln, eta_ln, inv_area)``, ``xi_ln`` (3, ny, nx + 1)
the xi faces' unit normal (two rows) and length (third row), ``eta_ln`` (3, ny + 1, nx) the eta
faces', ``inv_area`` (ny, nx) 1/m^2 (or, on the moving grid of the finite-deformation mode, (2, ny, nx)
with each cell's 1/rho: :func:`cell_factors`). Face scratch rows hold per face
``(L T1, L T2, F11, F22, F12, F33)``: the flux terms already times the face length.
"""

from numba import njit

from ..state import S11, S12, S22, S33, V1, V2
from .godunov import _impedances

NF = 6  # flux terms per face


@njit(cache=True, error_model="numpy")
def cell_factors(inv_area, inv_rho, dt, j, i):
    """``(dt / A, 1 / rho)`` of cell (j, i): ``inv_area`` (ny, nx) 1/m^2 with the body's one
    ``inv_rho`` (a fixed grid), or (2, ny, nx) holding 1/A and each cell's own 1/rho (the moving
    grid of the finite-deformation mode, :mod:`.finite`, whose density follows the cell's area).
    The array's rank picks the branch when the kernel is compiled (numba prunes the other)."""
    if inv_area.ndim == 3:
        return dt * inv_area[0, j, i], inv_area[1, j, i]
    return dt * inv_area[j, i], inv_rho


@njit(cache=True, error_model="numpy")
def cell_inv_area(inv_area, j, i):
    """``1 / A`` of cell (j, i) (1/m^2) from either layout of :func:`cell_factors`."""
    if inv_area.ndim == 3:
        return inv_area[0, j, i]
    return inv_area[j, i]


@njit(cache=True, inline="always", error_model="numpy")
def face_impedances(mat):
    """``(Z1 / 2, Z2 / 2, 1 / (2 Z1), 1 / (2 Z2))`` of ``mat = (rho, lam, mu)``: the factors
    :func:`_face_star` takes (computed once per sweep, no division per face)."""
    z1, z2 = _impedances(mat)
    return 0.5 * z1, 0.5 * z2, 0.5 / z1, 0.5 / z2


@njit(cache=True, inline="always", error_model="numpy")
def _face_star(q, ja, ia, jb, ib, n1, n2, zz):
    """``(v*, T*)`` of the face of unit normal ``n`` from cell (ja, ia) (behind) to (jb, ib);
    ``zz`` from :func:`face_impedances`. The acoustic star state of each wave family, written
    in Cartesian components: ``v* = mean v + (dT.n) n / (2 Z1) + (dT.t) t / (2 Z2)``, ``T* =
    mean T + Z1 (dv.n) n / 2 + Z2 (dv.t) t / 2`` (``d`` the jump b - a, ``t = (-n2, n1)``)."""
    hz1, hz2, hi1, hi2 = zz
    va1, va2 = q[V1, ja, ia], q[V2, ja, ia]
    vb1, vb2 = q[V1, jb, ib], q[V2, jb, ib]
    ta1 = q[S11, ja, ia] * n1 + q[S12, ja, ia] * n2
    ta2 = q[S12, ja, ia] * n1 + q[S22, ja, ia] * n2
    tb1 = q[S11, jb, ib] * n1 + q[S12, jb, ib] * n2
    tb2 = q[S12, jb, ib] * n1 + q[S22, jb, ib] * n2
    dv1, dv2 = vb1 - va1, vb2 - va2
    dt1, dt2 = tb1 - ta1, tb2 - ta2
    # normal and tangential parts of the jumps, scaled by the family's factor
    pn = (dt1 * n1 + dt2 * n2) * hi1
    pt = (dt2 * n1 - dt1 * n2) * hi2
    qn = (dv1 * n1 + dv2 * n2) * hz1
    qt = (dv2 * n1 - dv1 * n2) * hz2
    return (0.5 * (va1 + vb1) + pn * n1 - pt * n2, 0.5 * (va2 + vb2) + pn * n2 + pt * n1,
            0.5 * (ta1 + tb1) + qn * n1 - qt * n2, 0.5 * (ta2 + tb2) + qn * n2 + qt * n1)


@njit(cache=True, inline="always", error_model="numpy")
def _store_flux(f, k, v1, v2, T1, T2, n1, n2, length, lam, mu):
    """Flux terms of face ``k`` into ``f`` (NF, .) from its ``v*``, ``T*``, normal and length."""
    a1 = length * n1
    a2 = length * n2
    p = v1 * a1
    r = v2 * a2
    f[0, k] = length * T1
    f[1, k] = length * T2
    f[2, k] = (lam + 2.0 * mu) * p + lam * r
    f[3, k] = lam * p + (lam + 2.0 * mu) * r
    f[4, k] = mu * (v1 * a2 + v2 * a1)
    f[5, k] = lam * (p + r)


@njit(cache=True, inline="always", error_model="numpy")
def _apply_flux(q, j, i, f, k0, k1, dt_a, inv_rho):
    """``q[:, j, i] += dt/A (f[:, k1] - f[:, k0])`` (velocities also / rho); ``dt_a = dt / A``."""
    q[V1, j, i] += dt_a * inv_rho * (f[0, k1] - f[0, k0])
    q[V2, j, i] += dt_a * inv_rho * (f[1, k1] - f[1, k0])
    q[S11, j, i] += dt_a * (f[2, k1] - f[2, k0])
    q[S22, j, i] += dt_a * (f[3, k1] - f[3, k0])
    q[S12, j, i] += dt_a * (f[4, k1] - f[4, k0])
    q[S33, j, i] += dt_a * (f[5, k1] - f[5, k0])


@njit(cache=True, inline="always", error_model="numpy")
def _remove_geometric(q, j, i, g1, g2, dt_a, inv_rho, lam, mu):
    """Subtract ``dt/A`` times the sweep's geometric term: the flux of the cell's own state
    through the sum ``g = (L n)_ahead - (L n)_behind`` of its two faces of this sweep (zero on a
    straight grid; the two sweeps' terms cancel in the sum, each alone moves a uniform state)."""
    s11, s22, s12 = q[S11, j, i], q[S22, j, i], q[S12, j, i]
    v1, v2 = q[V1, j, i], q[V2, j, i]
    p = v1 * g1
    r = v2 * g2
    q[V1, j, i] -= dt_a * inv_rho * (s11 * g1 + s12 * g2)
    q[V2, j, i] -= dt_a * inv_rho * (s12 * g1 + s22 * g2)
    q[S11, j, i] -= dt_a * ((lam + 2.0 * mu) * p + lam * r)
    q[S22, j, i] -= dt_a * (lam * p + (lam + 2.0 * mu) * r)
    q[S12, j, i] -= dt_a * mu * (v1 * g2 + v2 * g1)
    q[S33, j, i] -= dt_a * lam * (p + r)


@njit(cache=True, inline="always", error_model="numpy")
def _update_cell(q, j, i, fa, ka, fb, kb, g1, g2, dt_a, inv_rho, lam, mu):
    """One sweep's update of cell (j, i) in one pass over its state: ``dt/A`` times the flux
    terms of its face ahead (``fb[:, kb]``) less those of the face behind (``fa[:, ka]``) less
    the geometric term of :func:`_remove_geometric` (``g``); ``dt_a = dt / A``."""
    s11, s22, s12 = q[S11, j, i], q[S22, j, i], q[S12, j, i]
    v1, v2 = q[V1, j, i], q[V2, j, i]
    p = v1 * g1
    r = v2 * g2
    dv = dt_a * inv_rho
    q[V1, j, i] = v1 + dv * ((fb[0, kb] - fa[0, ka]) - (s11 * g1 + s12 * g2))
    q[V2, j, i] = v2 + dv * ((fb[1, kb] - fa[1, ka]) - (s12 * g1 + s22 * g2))
    q[S11, j, i] = s11 + dt_a * ((fb[2, kb] - fa[2, ka]) - ((lam + 2.0 * mu) * p + lam * r))
    q[S22, j, i] = s22 + dt_a * ((fb[3, kb] - fa[3, ka]) - (lam * p + (lam + 2.0 * mu) * r))
    q[S12, j, i] = s12 + dt_a * ((fb[4, kb] - fa[4, ka]) - mu * (v1 * g2 + v2 * g1))
    q[S33, j, i] += dt_a * ((fb[5, kb] - fa[5, ka]) - lam * (p + r))


@njit(cache=True, nogil=True, error_model="numpy")
def mapped_x_rows(q, j0, j1, mat, grid, dt, x_sides, faces):
    """First-order xi sweep of rows ``j0 .. j1 - 1``, in place.

    ``mat = (rho, lam, mu)``; ``grid`` as in the module docstring; ``x_sides = (w_left,
    t_left, w_right, t_right)``, each (2, ny): the side faces' velocity (m/s) and traction
    ``sigma n_out`` (Pa); ``faces`` (NF, nx + 1) scratch.
    """
    rho, lam, mu = mat
    zz = face_impedances(mat)
    xi_ln, _, inv_area = grid
    w_left, t_left, w_right, t_right = x_sides
    nx = q.shape[2]
    inv_rho = 1.0 / rho
    for j in range(j0, j1):
        # side faces: v* = w; the face normal points to +i, so sigma n = -t on the left
        n1, n2, ln = xi_ln[0, j, 0], xi_ln[1, j, 0], xi_ln[2, j, 0]
        _store_flux(faces, 0, w_left[0, j], w_left[1, j], -t_left[0, j], -t_left[1, j], n1, n2, ln, lam, mu)
        n1, n2, ln = xi_ln[0, j, nx], xi_ln[1, j, nx], xi_ln[2, j, nx]
        _store_flux(faces, nx, w_right[0, j], w_right[1, j], t_right[0, j], t_right[1, j], n1, n2, ln, lam, mu)
        for i in range(1, nx):
            n1, n2, ln = xi_ln[0, j, i], xi_ln[1, j, i], xi_ln[2, j, i]
            v1, v2, T1, T2 = _face_star(q, j, i - 1, j, i, n1, n2, zz)
            _store_flux(faces, i, v1, v2, T1, T2, n1, n2, ln, lam, mu)
        for i in range(nx):
            dt_a, ir = cell_factors(inv_area, inv_rho, dt, j, i)
            g1 = xi_ln[2, j, i + 1] * xi_ln[0, j, i + 1] - xi_ln[2, j, i] * xi_ln[0, j, i]
            g2 = xi_ln[2, j, i + 1] * xi_ln[1, j, i + 1] - xi_ln[2, j, i] * xi_ln[1, j, i]
            _update_cell(q, j, i, faces, i, faces, i + 1, g1, g2, dt_a, ir, lam, mu)


@njit(cache=True, nogil=True, error_model="numpy")
def mapped_y_faces(q, g, mat, grid, y_sides, row):
    """Flux terms of face row ``g`` (0 .. ny; row g is under cell row g) into ``row`` (NF, nx),
    from the state as it is: interior rows from the cells on both sides, rows 0 and ny from the
    bottom and top sides' ``y_sides = (w_bottom, t_bottom, w_top, t_top)`` (2, nx)."""
    rho, lam, mu = mat
    zz = face_impedances(mat)
    _, eta_ln, _ = grid
    w_bottom, t_bottom, w_top, t_top = y_sides
    ny, nx = q.shape[1], q.shape[2]
    if g == 0:
        for i in range(nx):
            _store_flux(row, i, w_bottom[0, i], w_bottom[1, i], -t_bottom[0, i], -t_bottom[1, i],
                        eta_ln[0, 0, i], eta_ln[1, 0, i], eta_ln[2, 0, i], lam, mu)
    elif g == ny:
        for i in range(nx):
            _store_flux(row, i, w_top[0, i], w_top[1, i], t_top[0, i], t_top[1, i],
                        eta_ln[0, ny, i], eta_ln[1, ny, i], eta_ln[2, ny, i], lam, mu)
    else:
        _interior_y_faces(q, g, mat, grid, row)


@njit(cache=True, nogil=True, error_model="numpy")
def _interior_y_faces(q, g, mat, grid, row):
    """Flux terms of the interior face row ``g`` (0 < g < ny) into ``row`` (NF, nx)."""
    lam, mu = mat[1], mat[2]
    zz = face_impedances(mat)
    eta_ln = grid[1]
    for i in range(q.shape[2]):
        n1, n2, ln = eta_ln[0, g, i], eta_ln[1, g, i], eta_ln[2, g, i]
        v1, v2, T1, T2 = _face_star(q, g - 1, i, g, i, n1, n2, zz)
        _store_flux(row, i, v1, v2, T1, T2, n1, n2, ln, lam, mu)


@njit(cache=True, nogil=True, error_model="numpy")
def mapped_y_rows(q, j0, j1, mat, grid, dt, ends, scratch):
    """First-order eta sweep of rows ``j0 .. j1 - 1``, in place, marching up.

    ``ends = (below, above)`` (NF, nx): the flux rows under row ``j0`` and over row ``j1 - 1``,
    computed before the sweep (:func:`mapped_y_faces`) so that row ranges can run on separate
    threads; ``scratch`` (2, NF, nx): the face row under the row being updated, and the next.
    """
    rho, lam, mu = mat
    eta_ln, inv_area = grid[1], grid[2]
    below, above = ends
    nx = q.shape[2]
    inv_rho = 1.0 / rho
    fa = below
    k = 0
    for j in range(j0, j1):
        if j < j1 - 1:
            fb = scratch[k]
            _interior_y_faces(q, j + 1, mat, grid, fb)
            k = 1 - k
        else:
            fb = above
        # fa must not be overwritten before row j is updated: scratch alternates
        _update_row_eta(q, j, nx, eta_ln, inv_area, fa, fb, dt, inv_rho, lam, mu)
        fa = fb


@njit(cache=True, nogil=True, error_model="numpy")
def _update_row_eta(q, j, nx, eta_ln, inv_area, fa, fb, dt, inv_rho, lam, mu):
    """Row ``j`` updated by the eta faces below (``fa``) and above (``fb``) it: the eta sweep's
    update of one row, shared by :func:`mapped_y_rows` and :func:`mapped_march_rows`."""
    for i in range(nx):
        g1 = eta_ln[2, j + 1, i] * eta_ln[0, j + 1, i] - eta_ln[2, j, i] * eta_ln[0, j, i]
        g2 = eta_ln[2, j + 1, i] * eta_ln[1, j + 1, i] - eta_ln[2, j, i] * eta_ln[1, j, i]
        dt_a, ir = cell_factors(inv_area, inv_rho, dt, j, i)
        _update_cell(q, j, i, fa, i, fb, i, g1, g2, dt_a, ir, lam, mu)


@njit(cache=True, nogil=True, error_model="numpy")
def mapped_march_rows(q, j0, j1, mat, grid, dt, x_sides, ends, scratch, x_faces):
    """The xi sweep and then the eta sweep of rows ``j0 .. j1 - 1`` in one march up the rows, in
    place: row ``j + 1`` is xi-swept just before the eta faces between rows ``j`` and ``j + 1``
    are computed, so that each row is read from memory once per step instead of twice (the
    sweeps are bound by memory bandwidth). The result is :func:`mapped_x_rows` of all rows
    followed by :func:`mapped_y_rows`, to the bit.

    The end rows ``j0`` and ``j1 - 1`` must have been xi-swept before (the bottom/top boundary
    stages and the chunk-interface faces ``ends`` read them); ``x_sides`` as in
    :func:`mapped_x_rows`, ``ends`` and ``scratch`` as in :func:`mapped_y_rows`; ``x_faces``
    (NF, nx + 1) scratch of the xi sweep.
    """
    rho, lam, mu = mat
    eta_ln, inv_area = grid[1], grid[2]
    below, above = ends
    nx = q.shape[2]
    inv_rho = 1.0 / rho
    fa = below
    k = 0
    for j in range(j0, j1):
        if j < j1 - 1:
            if j + 1 < j1 - 1:
                mapped_x_rows(q, j + 1, j + 2, mat, grid, dt, x_sides, x_faces)
            fb = scratch[k]
            _interior_y_faces(q, j + 1, mat, grid, fb)
            k = 1 - k
        else:
            fb = above
        _update_row_eta(q, j, nx, eta_ln, inv_area, fa, fb, dt, inv_rho, lam, mu)
        fa = fb
