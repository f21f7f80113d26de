"""Per-cell kernels of a mapped body, whose cells differ in area: energies and the plastic work
weighted by each cell's area (the rectangle's kernels take one cell volume)."""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33, V1, V2
from .plastic import _deviator


@njit(cache=True, nogil=True)
def area_watch_sums(q, rho, lam, mu, area):
    """``(kinetic J, strain J, largest squared speed m^2/s^2)`` of ``q`` (NQ, n_cells) with the
    cell areas ``area`` (n_cells,) m^2 (per unit depth): the densities of
    :func:`.diagnostics.watch_sums`, each cell times its own area."""
    kinetic = 0.0
    strain = 0.0
    v2_max = 0.0
    c = lam / (3.0 * lam + 2.0 * mu)
    for k in range(q.shape[1]):
        v2 = q[V1, k] * q[V1, k] + q[V2, k] * q[V2, k]
        kinetic += v2 * area[k]
        if v2 > v2_max:
            v2_max = v2
        s11 = q[S11, k]
        s22 = q[S22, k]
        s33 = q[S33, k]
        s12 = q[S12, k]
        tr = s11 + s22 + s33
        strain += (s11 * s11 + s22 * s22 + s33 * s33 + 2.0 * s12 * s12 - c * tr * tr) * area[k]
    return 0.5 * rho * kinetic, strain / (4.0 * mu), v2_max


@njit(cache=True, nogil=True, fastmath={"reassoc"})
def area_energy_sum(q, rho, lam, mu, area):
    """Kinetic + elastic strain energy (J per unit depth) of ``q`` (NQ, n_cells) with the cell
    areas ``area`` (n_cells,) m^2: the densities of :func:`area_watch_sums` in one reassociating
    (vectorising) pass, as :func:`.diagnostics.energy_range`; the watchdog's every-step energy."""
    kinetic = 0.0
    strain = 0.0
    c = lam / (3.0 * lam + 2.0 * mu)
    for k in range(q.shape[1]):
        v1 = q[V1, k]
        v2 = q[V2, k]
        kinetic += (v1 * v1 + v2 * v2) * area[k]
        s11 = q[S11, k]
        s22 = q[S22, k]
        s33 = q[S33, k]
        s12 = q[S12, k]
        tr = s11 + s22 + s33
        strain += (s11 * s11 + s22 * s22 + s33 * s33 + 2.0 * s12 * s12 - c * tr * tr) * area[k]
    return 0.5 * rho * kinetic + strain / (4.0 * mu)


@njit(cache=True, nogil=True, error_model="numpy")
def area_return_range(q, k0, k1, mu, yield_stress, eps_p, yielding, area):
    """Radial return to von Mises of cells ``k0 .. k1 - 1`` (as :func:`.plastic.return_range`),
    the plastic work summed with each cell's area ``area`` (n_cells,) m^2. Returns the work (J
    per unit depth)."""
    limit2 = (2.0 / 3.0) * yield_stress * yield_stress
    limit = np.sqrt(limit2)
    strain_per_excess = np.sqrt(2.0 / 3.0) / (2.0 * mu)
    work_per_excess = limit / (2.0 * mu)
    work = 0.0
    for k in range(k0, k1):
        s11, s22, s33, s12, p, d11, d22, d33, norm2 = _deviator(q, k)
        if norm2 > limit2:
            norm = np.sqrt(norm2)
            scale = limit / norm
            q[S11, k] = p + scale * d11
            q[S22, k] = p + scale * d22
            q[S33, k] = p + scale * d33
            q[S12, k] = scale * s12
            excess = norm - limit
            eps_p[k] += strain_per_excess * excess
            yielding[k] = 1
            work += work_per_excess * excess * area[k]
    return work


@njit(cache=True, nogil=True, error_model="numpy")
def area_plastic_work(q, eps_before, eps_p, area):
    """The plastic work (J per unit depth) of a hardening return that took ``eps_p`` from
    ``eps_before`` (n_cells,): per cell that flowed, ``Y d`` times its area ``area`` m^2, with
    ``d`` the increment of eps_p and ``Y = sqrt(3/2) |dev s|`` the equivalent stress the return
    reached (the flow stress, :mod:`.hardening`)."""
    work = 0.0
    for k in range(q.shape[1]):
        d = eps_p[k] - eps_before[k]
        if d > 0.0:
            s11, s22, s33, s12, p, d11, d22, d33, norm2 = _deviator(q, k)
            work += np.sqrt(1.5 * norm2) * d * area[k]
    return work
