"""The first-order march (x sweep interleaved into the y sweep, the cell stages on each row)
gives the x sweep of all rows followed by the y sweep, to the bit: for short rows (a loop per
task) and for rows long enough for the one-pass loop (:data:`godunov.ONE_PASS_MIN_CELLS`), on a
whole body and on a chunk of rows, with the sides' velocities and tractions, the displacement
update and the plastic return."""

from __future__ import annotations

import numpy as np
import pytest

from simcontact.kernels import godunov
from simcontact.state import NQ

RHO, LAM, MU = 7850.0, 121.15e9, 80.77e9
DX, DY, DT = 1.0e-3, 1.2e-3, 1.0e-7


def _march(q, u, eps_p, yielding, sides, below, above, j0, j1, interleave, plastic, displacement):
    nx = q.shape[2]
    x_faces = np.full((2, 4, nx + 1), np.nan)  # scratch: whatever it holds must not matter
    march = np.full((2, 4, nx), np.nan)
    kernel = godunov.y_march_kernel(interleave, plastic, displacement)
    return kernel(q, j0, j1, (RHO, LAM, MU), DX, DY, DT, (below, above), (march, x_faces), tuple(sides),
                  (q.reshape(NQ, -1), u, eps_p, yielding), (2.0e8, DX * DY))


@pytest.mark.parametrize("nx", [40, godunov.ONE_PASS_MIN_CELLS - 1, godunov.ONE_PASS_MIN_CELLS + 88])
@pytest.mark.parametrize("rows", ["all", "chunk"])
@pytest.mark.parametrize("plastic", [False, True])
def test_march_equals_x_then_y(nx, rows, plastic):
    rng = np.random.default_rng(nx + 7 * plastic)
    ny = 9
    j0, j1 = (0, ny) if rows == "all" else (2, ny - 1)
    # velocities ~1 m/s, stresses ~ their impedance times that, enough to yield some cells
    scale = np.array([1.0, 1.0, 4.6e7, 4.6e7, 2.5e7, 4.6e7])[:, None, None]
    q0 = rng.normal(size=(NQ, ny, nx)) * scale
    u0 = rng.normal(size=(2, ny * nx)) * 1e-6
    sides = [rng.normal(size=(2, ny)) * s for s in (1.0, 4e7, 1.0, 4e7)]  # w_left, t_left, w_right, t_right
    below, above = rng.normal(size=(4, nx)) * 1e7, rng.normal(size=(4, nx)) * 1e7
    runs = []
    for interleave in (True, False):
        q, u = q0.copy(), u0.copy()
        eps_p, yielding = np.zeros(ny * nx), np.zeros(ny * nx, dtype=np.uint8)
        x_faces = np.zeros((4, nx + 1))
        if interleave:  # the end rows come x-swept; the march x-sweeps the others itself
            for j in sorted({j0, j1 - 1}):
                godunov.x_rows(q, j, j + 1, (RHO, LAM, MU), DX, DT, tuple(sides), x_faces)
        else:  # the x sweep of the whole range as a pass of its own
            godunov.x_rows(q, j0, j1, (RHO, LAM, MU), DX, DT, tuple(sides), x_faces)
        work = _march(q, u, eps_p, yielding, sides, below, above, j0, j1, interleave, plastic, True)
        runs.append((q, u, eps_p, yielding, work))
    (q1, u1, e1, y1, w1), (q2, u2, e2, y2, w2) = runs
    assert np.array_equal(q1, q2) and np.array_equal(u1, u2)
    assert np.array_equal(e1, e2) and np.array_equal(y1, y2) and w1 == w2
    assert not np.array_equal(q1, q0)  # the rows did move
    assert (y1.any() and w1 > 0) if plastic else (w1 == 0 and not y1.any())
    # rows outside the range are untouched
    assert np.array_equal(q1[:, :j0], q0[:, :j0]) and np.array_equal(q1[:, j1:], q0[:, j1:])


def test_march_without_displacement_leaves_u():
    nx, ny = godunov.ONE_PASS_MIN_CELLS + 3, 6
    rng = np.random.default_rng(3)
    q = rng.normal(size=(NQ, ny, nx))
    u = np.ones((2, ny * nx))
    sides = [np.zeros((2, ny)) for _ in range(4)]
    _march(q, u, np.zeros(ny * nx), np.zeros(ny * nx, dtype=np.uint8), sides, np.zeros((4, nx)),
           np.zeros((4, nx)), 0, ny, True, False, False)
    assert np.all(u == 1.0)
