"""Energies, displacement integration and finiteness checks of a body's state."""

import numpy as np
from numba import njit

from ..state import NQ, S11, S12, S22, S33, V1, V2


@njit(cache=True)
def energies(q, rho, lam, mu, cell_volume):
    """Kinetic and elastic strain energy of ``q`` (NQ, n_cells), J (per unit depth/area).

    Strain energy density ``(s:s - lam/(3 lam + 2 mu) (tr s)^2) / (4 mu)``, the isotropic
    compliance written in Lame constants (the sums of :func:`watch_sums`).
    """
    kinetic, strain, _ = watch_sums(q, rho, lam, mu, cell_volume)
    return kinetic, strain


@njit(cache=True, nogil=True)
def displacement_range(q, u, dt, k0, k1):
    """``u += dt v`` for cells ``k0 .. k1 - 1``; ``u`` is (2, n_cells) in m."""
    if k0 < 0:  # tells LLVM that k >= 0: no negative-index wraparound, the loop vectorises
        return
    for m in range(k1 - k0):
        k = k0 + m
        u[0, k] += dt * q[V1, k]
        u[1, k] += dt * q[V2, k]


@njit(cache=True, nogil=True, fastmath={"reassoc"})
def _nonfinite_probe(q):
    """NaN when some value of ``q`` is NaN or infinite (``x * 0`` is NaN exactly then), else 0:
    a reassociating sum, so that the scan vectorises."""
    acc = 0.0
    for c in range(NQ):
        for k in range(q.shape[1]):
            acc += q[c, k] * 0.0
    return acc


@njit(cache=True, nogil=True)
def _first_nonfinite_search(q):
    for k in range(q.shape[1]):
        for c in range(NQ):
            if not np.isfinite(q[c, k]):
                return c, k
    return -1, -1


def first_nonfinite(q):
    """Index ``(component, cell)`` of the first non-finite value of ``q`` (NQ, n), or (-1, -1).

    A vectorised probe of the whole state first; the cell-by-cell search only when it fails.
    """
    if _nonfinite_probe(q) == 0.0:
        return -1, -1
    return _first_nonfinite_search(q)


@njit(cache=True, nogil=True)
def watch_sums(q, rho, lam, mu, cell_volume):
    """``(kinetic, strain, v2_max)`` of ``q`` (NQ, n_cells) in one pass: the kinetic and
    elastic strain energy (J per unit depth/area; density as in :func:`energies`) and the
    largest squared speed (m^2/s^2).

    A NaN or an infinity anywhere in ``q`` makes the sum of the two energies non-finite.
    """
    kinetic = 0.0
    strain = 0.0
    v2_max = 0.0
    c = lam / (3.0 * lam + 2.0 * mu)
    for k in range(q.shape[1]):
        v2 = q[V1, k] * q[V1, k] + q[V2, k] * q[V2, k]
        kinetic += v2
        if v2 > v2_max:
            v2_max = v2
        s11 = q[S11, k]
        s22 = q[S22, k]
        s33 = q[S33, k]
        s12 = q[S12, k]
        tr = s11 + s22 + s33
        strain += s11 * s11 + s22 * s22 + s33 * s33 + 2.0 * s12 * s12 - c * tr * tr
    return 0.5 * rho * kinetic * cell_volume, strain / (4.0 * mu) * cell_volume, v2_max


@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})
def energy_range(q, k0, k1, rho, lam, mu, cell_volume):
    """Kinetic + elastic strain energy (J per unit depth/area) of cells ``k0 .. k1 - 1`` of ``q``
    (NQ, n_cells): the densities of :func:`watch_sums`, equal to them to round-off.

    The watchdog's every-step energy, so written for speed: the squares summed apart (|v|^2,
    s11^2 + s22^2 + s33^2, s12^2, (tr s)^2) and combined once at the end, 9 vector operations a
    cell; reassociated (several partial sums: the loop vectorises) and contracted to FMAs
    (0.44 ns a cell against 0.60 for the density summed per cell, 1.9 for :func:`watch_sums`).
    ``reassoc`` and ``contract`` keep IEEE NaN and infinity: a non-finite ``q`` gives a
    non-finite sum."""
    if k0 < 0:  # tells LLVM that k >= 0: no negative-index wraparound, the loop vectorises
        return 0.0
    speed2 = 0.0
    normal2 = 0.0
    shear2 = 0.0
    trace2 = 0.0
    for m in range(k1 - k0):
        k = k0 + m
        v1 = q[V1, k]
        v2 = q[V2, k]
        s11 = q[S11, k]
        s22 = q[S22, k]
        s33 = q[S33, k]
        s12 = q[S12, k]
        speed2 += v1 * v1 + v2 * v2
        normal2 += s11 * s11 + s22 * s22 + s33 * s33
        shear2 += s12 * s12
        tr = s11 + s22 + s33
        trace2 += tr * tr
    c = lam / (3.0 * lam + 2.0 * mu)
    return (0.5 * rho * speed2 + (normal2 + 2.0 * shear2 - c * trace2) / (4.0 * mu)) * cell_volume


@njit(cache=True, nogil=True)
def energy_sum(q, rho, lam, mu, cell_volume):
    """Kinetic + elastic strain energy (J per unit depth/area) of all of ``q`` (NQ, n_cells):
    :func:`energy_range` over every cell."""
    return energy_range(q, 0, q.shape[1], rho, lam, mu, cell_volume)


@njit(cache=True, nogil=True)
def fastest_cell(q):
    """Index of the cell with the largest speed |v| (m/s) in ``q`` (NQ, n_cells)."""
    best = 0
    v2_max = -1.0
    for k in range(q.shape[1]):
        v2 = q[V1, k] * q[V1, k] + q[V2, k] * q[V2, k]
        if v2 > v2_max:
            v2_max = v2
            best = k
    return best


@njit(cache=True, nogil=True)
def boundary_power(velocities, tractions, face_areas):
    """Power of the tractions on a body through its sides, W (per unit depth): the sum over the
    sides ``s`` and their faces ``k`` of ``t_s[:, k] . w_s[:, k] * face_areas[s]``, with
    ``velocities`` and ``tractions`` tuples of each side's (2, n_s) face velocities (m/s) and
    tractions (Pa, sigma.n with the outward normal) as the boundary stages left them for the
    sweeps.

    For an update that is a cell average of exact solutions (first-order Godunov at CFL <= 1),
    this times ``dt`` bounds the body's energy gain in the step (docs/output.md)."""
    power = 0.0
    for s in range(len(face_areas)):
        w = velocities[s]
        t = tractions[s]
        side = 0.0
        for k in range(w.shape[1]):
            side += t[0, k] * w[0, k] + t[1, k] * w[1, k]
        power += side * face_areas[s]
    return power
