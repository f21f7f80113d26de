"""Pressure on a deformed side: the nominal traction ``-p N`` from the side's displacement.

A side's points are face centres a distance ``h`` apart along the side (the face area per unit
depth). With ``s`` the side's unit tangent that turns the outward normal ``n`` by -90 degrees
(``n = (s_y, -s_x)``) and ``u`` the displacement of the side's points, the deformed tangent per
unit undeformed length is ``T = s + du/ds`` (central differences, one-sided at the ends) and
``N = (T_y, -T_x)``: the deformed outward normal times the stretch of the side, so that
``t = -p N`` is the pressure's force per unit undeformed area, exact for a rotated or stretched
side::

        n ^            N ^ /
          |               /          T = s + du/ds
    ------+------>  s    /-----> T   N = (T_y, -T_x)

In 1D (one point) ``N = n``. On a mapped side (:func:`mapped_pressure_tractions`) each face
has its own ``n`` and ``s``, and ``du/ds`` takes the undeformed distances between the face
centres.
"""

from numba import njit


@njit(cache=True)
def pressure_tractions(p, n1, n2, sign, h, u_face, traction):
    """Fill ``traction`` (2, n) Pa with ``-p N`` of every point (see the module docstring).

    ``p`` Pa; ``(n1, n2)`` the undeformed outward normal; ``sign`` +1 when the points are
    numbered along ``s``, -1 when against it; ``h`` the point spacing (m); ``u_face`` (2, n)
    the points' displacement (m).
    """
    n = u_face.shape[1]
    sx = -n2
    sy = n1
    if n < 2:
        for k in range(n):
            traction[0, k] = -p * n1
            traction[1, k] = -p * n2
        return
    scale = sign / h
    for k in range(n):
        if k == 0:
            du0 = (u_face[0, 1] - u_face[0, 0]) * scale
            du1 = (u_face[1, 1] - u_face[1, 0]) * scale
        elif k == n - 1:
            du0 = (u_face[0, k] - u_face[0, k - 1]) * scale
            du1 = (u_face[1, k] - u_face[1, k - 1]) * scale
        else:
            du0 = 0.5 * (u_face[0, k + 1] - u_face[0, k - 1]) * scale
            du1 = 0.5 * (u_face[1, k + 1] - u_face[1, k - 1]) * scale
        tx = sx + du0
        ty = sy + du1
        traction[0, k] = -p * ty
        traction[1, k] = p * tx


@njit(cache=True)
def mapped_pressure_tractions(p, normals, sign, spacing, u_face, traction):
    """Fill ``traction`` (2, n) Pa with ``-p N`` of every face of a mapped side: as
    :func:`pressure_tractions` with face ``k``'s own outward normal ``normals[:, k]`` and
    tangent ``s_k``, ``du/ds`` by differences over ``spacing`` (n - 1,) m, the undeformed
    distances between consecutive face centres (central inside, one-sided at the ends); ``sign``
    +1 when the faces are numbered along ``s``, -1 when against it."""
    n = u_face.shape[1]
    for k in range(n):
        if n < 2:
            du0 = 0.0
            du1 = 0.0
        elif k == 0:
            du0 = sign * (u_face[0, 1] - u_face[0, 0]) / spacing[0]
            du1 = sign * (u_face[1, 1] - u_face[1, 0]) / spacing[0]
        elif k == n - 1:
            du0 = sign * (u_face[0, k] - u_face[0, k - 1]) / spacing[k - 1]
            du1 = sign * (u_face[1, k] - u_face[1, k - 1]) / spacing[k - 1]
        else:
            h = spacing[k - 1] + spacing[k]
            du0 = sign * (u_face[0, k + 1] - u_face[0, k - 1]) / h
            du1 = sign * (u_face[1, k + 1] - u_face[1, k - 1]) / h
        tx = -normals[1, k] + du0
        ty = normals[0, k] + du1
        traction[0, k] = -p * ty
        traction[1, k] = p * tx


@njit(cache=True)
def move_points(u_face, w, dt):
    """``u_face += dt w`` (m): the side's points follow the boundary velocity ``w`` (m/s)."""
    for k in range(u_face.shape[1]):
        u_face[0, k] += dt * w[0, k]
        u_face[1, k] += dt * w[1, k]
