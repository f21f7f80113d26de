"""Stress correction of the elastic–ideally-plastic (von Mises) material: radial return.

After the elastic update the stress is projected in the energy norm onto the yield set
``sqrt(3/2) |dev s| <= Y``; for isotropic elasticity that scales the deviator and keeps the
pressure (the paper's "procedure to correct the stresses"). Plane strain and the 1D layer both
carry ``s11, s22, s33, s12`` (``s13 = s23 = 0``).

Cells go in blocks: a cheap read-only test of the whole block first (most of a body stays
elastic in a contact problem), then, where some cell yields, a branch-free return of the block
(every value computed, the new one stored where the cell yields, the old one stored back
elsewhere). Both loops allow reassociation, so that they vectorise (issue 8: the correction
costs a fraction of the elastic step). Cells inside the yield surface
keep their stresses bit for bit; the returned ones and the work sum differ from a strictly
ordered evaluation by round-off.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33

BLOCK = 512  # cells tested together before a return


@njit(cache=True, nogil=True)
def return_range(q, k0, k1, mu, yield_stress, eps_p, yielding, cell_volume):
    """Return stresses outside the yield surface to it, in place, for cells ``k0 .. k1 - 1``.

    Parameters
    ----------
    q : (NQ, n_cells) float64 view of a body's state (stresses Pa).
    mu, yield_stress : shear modulus and yield stress, Pa.
    eps_p : (n_cells,) accumulated equivalent plastic strain (1), incremented.
    yielding : (n_cells,) int8, set to 1 where a correction happened (never reset here).
    cell_volume : m^3 (per unit depth/area in 2D/1D).

    Returns
    -------
    Plastic work of this correction, ``sum s : d eps_p * cell_volume`` (J, per unit depth/area).
    """
    return return_cells(q, k0, k1, mu, yield_stress, eps_p, yielding, cell_volume, False)[0]


@njit(cache=True, nogil=True)
def return_cells(q, k0, k1, mu, yield_stress, eps_p, yielding, cell_volume, plastic_before):
    """:func:`return_range` for a caller that goes through the body in ranges (the first-order
    march, row by row): ``plastic_before`` says that the cells just before ``k0`` yielded, so the
    first block goes straight to the return. Returns ``(plastic work J, whether the last block
    yielded)``, the flag to pass with the next range. The results are those of
    :func:`return_range` whatever the flag: it only decides whether a block is tested first."""
    limit2 = (2.0 / 3.0) * yield_stress * yield_stress
    # |dev s| - limit -> plastic strain and work (see _return_block)
    strain_per_excess = np.sqrt(2.0 / 3.0) / (2.0 * mu)
    work_per_excess = np.sqrt(limit2) / (2.0 * mu) * cell_volume
    work = 0.0
    # blocks of cells: a cheap read-only test first, the return only in blocks where some cell
    # yields (most of a body stays elastic in a contact problem). After a block that yielded the
    # next one is likely to yield too: it goes straight to the return (exact for every cell),
    # which saves the test inside a plastic zone.
    for b0 in range(k0, k1, BLOCK):
        b1 = min(b0 + BLOCK, k1)
        if plastic_before or _outside_count(q, b0, b1, limit2) > 0:
            w, n_out = _return_block(q, b0, b1, limit2, strain_per_excess, work_per_excess, eps_p, yielding)
            work += w
            plastic_before = n_out > 0
    return work, plastic_before


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _deviator(q, k):
    """Stresses of cell ``k``: pressure part ``p``, deviator ``d11, d22, d33`` with ``s11, s22,
    s33, s12``, and ``|dev s|^2``."""
    s11 = q[S11, k]
    s22 = q[S22, k]
    s33 = q[S33, k]
    s12 = q[S12, k]
    p = (s11 + s22 + s33) * (1.0 / 3.0)  # no division: a third of the return's cost
    d11 = s11 - p
    d22 = s22 - p
    d33 = s33 - p
    return s11, s22, s33, s12, p, d11, d22, d33, d11 * d11 + d22 * d22 + d33 * d33 + 2.0 * s12 * s12


@njit(cache=True, nogil=True, error_model="numpy", fastmath={"reassoc"})
def _outside_count(q, k0, k1, limit2):
    """Cells ``k0 .. k1 - 1`` outside the yield surface."""
    count = 0
    if k0 < 0:  # tells LLVM that k >= 0: no negative-index wraparound, the loop vectorises
        return count
    for m in range(k1 - k0):
        norm2 = _deviator(q, k0 + m)[8]
        count += norm2 > limit2
    return count


@njit(cache=True, nogil=True, error_model="numpy", fastmath={"reassoc"})
def _return_block(q, k0, k1, limit2, strain_per_excess, work_per_excess, eps_p, yielding):
    """The return of cells ``k0 .. k1 - 1``, branch-free: every value computed, the new one
    stored where the cell yields, the old one elsewhere. Returns (plastic work J, cells that
    yielded).

    With ``excess = |dev s| - limit`` (Pa) the equivalent plastic strain grows by
    ``strain_per_excess * excess`` and the work by ``work_per_excess * excess``: the forms
    ``sqrt(2/3) (1 - scale) |dev s| / (2 mu)`` and ``scale (1 - scale) |dev s|^2 / (2 mu)`` with
    their divisions taken out of the loop (divisions were most of the return's cost). The caller
    computes the two factors: under this kernel's ``reassoc`` LLVM would move a division by
    ``2 mu`` computed here back into the loop."""
    limit = np.sqrt(limit2)
    work = 0.0
    count = 0
    if k0 < 0:  # tells LLVM that k >= 0: no negative-index wraparound, the loop vectorises
        return work, count
    for m in range(k1 - k0):
        k = k0 + m
        s11, s22, s33, s12, p, d11, d22, d33, norm2 = _deviator(q, k)
        outside = norm2 > limit2
        norm = np.sqrt(norm2)
        scale = limit / norm
        q[S11, k] = p + scale * d11 if outside else s11
        q[S22, k] = p + scale * d22 if outside else s22
        q[S33, k] = p + scale * d33 if outside else s33
        q[S12, k] = scale * s12 if outside else s12
        # plastic strain increment (1 - scale) dev / (2 mu); equivalent strain sqrt(2/3)|.|
        e = eps_p[k]
        excess = norm - limit
        eps_p[k] = e + strain_per_excess * excess if outside else e
        yielding[k] = yielding[k] | outside
        work += work_per_excess * excess if outside else 0.0
        count += outside
    return work, count
