"""The boundary contract on a mapped side: every face with its own outward normal.

The same relations as :mod:`.boundary` (``t = t0 + Z (w - v0)``, ``Z = Z1 nn + Z2 (I - nn)``),
point by point with the outward unit normal ``normals[:, k]`` of face ``k`` (2, n_points).
The kernels return the power ``sum_k L_k t_k . w_k`` (W per unit depth) with the face lengths
``lengths`` (m), so that a stage books the work as ``power * dt``.
"""

from numba import njit

from ..state import S11, S12, S22, V1, V2
from .boundary import periodic_point, store_periodic, symmetry_point, traction_point, velocity_point


@njit(cache=True)
def mapped_face_state(q, side, normals, v0, t0):
    """Adjacent-cell velocity ``v0`` and traction ``t0 = sigma . n`` (outward ``normals``) of one
    side (codes of :data:`.boundary.SIDE_CODES`), each (2, n_points)."""
    ny, nx = q.shape[1], q.shape[2]
    n = v0.shape[1]
    for k in range(n):
        if side == 0 or side == 1:
            j, i = k, (0 if side == 0 else nx - 1)
        else:
            j, i = (0 if side == 2 else ny - 1), k
        n1, n2 = normals[0, k], normals[1, k]
        v0[0, k] = q[V1, j, i]
        v0[1, k] = q[V2, j, i]
        t0[0, k] = q[S11, j, i] * n1 + q[S12, j, i] * n2
        t0[1, k] = q[S12, j, i] * n1 + q[S22, j, i] * n2


@njit(cache=True)
def mapped_free_side(v0, t0, normals, z1, z2, w, t):
    """Free surface: ``t = 0``, ``w = v0 - Z^{-1} t0``. Returns the power (zero)."""
    for k in range(v0.shape[1]):
        n1, n2 = normals[0, k], normals[1, k]
        tn = t0[0, k] * n1 + t0[1, k] * n2
        w[0, k] = v0[0, k] - tn * n1 / z1 - (t0[0, k] - tn * n1) / z2
        w[1, k] = v0[1, k] - tn * n2 / z1 - (t0[1, k] - tn * n2) / z2
        t[0, k] = 0.0
        t[1, k] = 0.0
    return 0.0


@njit(cache=True)
def mapped_velocity_side(v0, t0, normals, lengths, z1, z2, vx, vy, w, t):
    """Prescribed velocity ``(vx, vy)`` m/s: ``t = t0 + Z (V - v0)``. Returns ``sum L t.w``."""
    power = 0.0
    for k in range(v0.shape[1]):
        w[0, k] = vx
        w[1, k] = vy
        t[0, k], t[1, k] = velocity_point(v0[0, k], v0[1, k], t0[0, k], t0[1, k], normals[0, k], normals[1, k],
                                          z1, z2, vx, vy)
        power += lengths[k] * (t[0, k] * vx + t[1, k] * vy)
    return power


@njit(cache=True)
def mapped_traction_side(v0, t0, normals, lengths, z1, z2, tx, ty, w, t):
    """Prescribed traction ``(tx, ty)`` Pa: ``w = v0 + Z^{-1} (T - t0)``. Returns ``sum L t.w``."""
    power = 0.0
    for k in range(v0.shape[1]):
        t[0, k] = tx
        t[1, k] = ty
        w[0, k], w[1, k] = traction_point(v0[0, k], v0[1, k], t0[0, k], t0[1, k], normals[0, k], normals[1, k],
                                          z1, z2, tx, ty)
        power += lengths[k] * (tx * w[0, k] + ty * w[1, k])
    return power


@njit(cache=True)
def mapped_symmetry_side(v0, t0, normals, z1, z2, w, t):
    """Plane of symmetry at each face: ``w.n = 0`` and zero shear traction. Returns zero."""
    for k in range(v0.shape[1]):
        w[0, k], w[1, k], t[0, k], t[1, k] = symmetry_point(v0[0, k], v0[1, k], t0[0, k], t0[1, k],
                                                            normals[0, k], normals[1, k], z1, z2)
    return 0.0


@njit(cache=True)
def mapped_periodic_faces(v0a, t0a, v0b, t0b, normals_b, z1, z2, wa, ta, wb, tb):
    """Opposite sides glued together, face by face: side ``b``'s outward normal ``n`` is side
    ``a``'s inward one (a periodic grid repeats its nodes). The exact Riemann problem across each
    wrapped face, cell ``b`` behind, cell ``a`` ahead; returns zero power."""
    for k in range(v0a.shape[1]):
        w0, w1, s0, s1 = periodic_point(v0a, t0a, v0b, t0b, k, normals_b[0, k], normals_b[1, k], z1, z2)
        store_periodic(k, w0, w1, s0, s1, wa, ta, wb, tb)
    return 0.0


@njit(cache=True)
def mapped_traction_field_side(v0, t0, normals, lengths, z1, z2, traction, w, t):
    """Given traction per face ``traction`` (2, n) Pa (a two-body contact's, a pressure's):
    ``t = T`` and ``w = v0 + Z(n_k)^{-1} (T - t0)`` with each face's outward normal
    ``normals[:, k]``. Returns ``sum L t.w`` (W per unit depth)."""
    power = 0.0
    for k in range(v0.shape[1]):
        t[0, k] = traction[0, k]
        t[1, k] = traction[1, k]
        w[0, k], w[1, k] = traction_point(v0[0, k], v0[1, k], t0[0, k], t0[1, k], normals[0, k], normals[1, k],
                                          z1, z2, traction[0, k], traction[1, k])
        power += lengths[k] * (t[0, k] * w[0, k] + t[1, k] * w[1, k])
    return power
