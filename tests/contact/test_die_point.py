"""The one-point die solver ``solve_die_point`` is the general solver written in scalars.

Checked against ``solve_with_friction`` (same iterates: the same counts, ``w`` to round-off)
and against the independent oracle of ``test_problem`` (exact solution of (2.1)), on tilted die
problems below, at and far above the contraction bound, with warm starts, a given ``tau`` and
the diagonal sequence.
"""

import numpy as np
import pytest

from simcontact.contact.die_point import solve_die_point

from .test_problem import (
    EPS_REL,
    OSCILLATING_CASES,
    TOL_REL,
    check_against,
    die_problem,
    oracle_fixed_point,
    random_tilted_die,
)


def _solve_point(P, eps, tau=0.0, max_outer=500, max_inner=20000, diagonal=False, lam0=None):
    A, Ai = P.A, P.A_inv
    nx, ny = P.n_hat
    q0 = 0.0 if lam0 is None else float(-ny * lam0[0] + nx * lam0[1])
    w0, w1, gamma, q, outer, inner, conv = solve_die_point(
        A[0, 0], A[0, 1], A[1, 1], Ai[0, 0], Ai[0, 1], Ai[1, 1], P.alpha, P.w_bar[0], P.w_bar[1],
        nx, ny, P.h, P.w_ref[0], P.w_ref[1], P.f, eps, tau, max_outer, max_inner, diagonal, q0)
    return np.array([w0, w1]), np.array([-ny * q, nx * q]), (outer, inner, conv), gamma


def _compare(P, **kw):
    # the same arithmetic in another order: the iterates agree to round-off
    rel = 1e-12
    eps = EPS_REL * P.V
    w_g, lam_g, counts_g, gamma_g = P.solve(eps=eps, **kw)
    w_p, lam_p, counts_p, gamma_p = _solve_point(P, eps, **kw)
    assert counts_p == counts_g
    assert np.linalg.norm(w_p - w_g) <= rel * P.V
    assert abs(gamma_p - gamma_g) <= rel * P.V * np.linalg.norm(P.A)
    assert np.linalg.norm(lam_p - lam_g) <= 1e3 * rel
    return w_p, counts_p


@pytest.mark.parametrize("f_frac", [0.0, 0.3, 0.9, 1.5])
def test_same_iterates_as_general_solver(f_frac):
    rng = np.random.default_rng(int(100 * f_frac) + 7)
    n_friction = 0
    for _ in range(300):
        P = random_tilted_die(rng, 2, f_frac)
        w, (outer, inner, conv) = _compare(P)
        assert conv
        n_friction += inner > 0
        if f_frac <= 0.9:
            check_against(P, w, oracle_fixed_point(P))
    assert (n_friction > 100) == (f_frac > 0.0)


def test_same_iterates_with_warm_start_given_tau_and_diagonal_sequence():
    rng = np.random.default_rng(11)
    for k in range(200):
        P = random_tilted_die(rng, 2, 0.7)
        lam0 = rng.uniform(-2.0, 2.0, 2)  # outside B too: the solver projects it first
        _compare(P, lam0=lam0)
        _compare(P, diagonal=True, max_inner=50)
        if P.f > 0.0:
            _compare(P, tau=0.5 * P.alpha / (P.f * np.linalg.norm(P.b) * P.V))  # < 2 alpha / c


@pytest.mark.parametrize("n_face,n_hat,w_bar,V", OSCILLATING_CASES)
def test_same_under_relaxation_far_above_the_bound(n_face, n_hat, w_bar, V):
    # f = 5: the two cases where the successive approximation oscillates (test_problem)
    P = die_problem(n_face, n_hat, np.array(w_bar), np.array(V), 0.0, 5.0)
    w, (outer, inner, conv) = _compare(P, max_outer=2000)
    assert conv and outer > 10
    assert np.linalg.norm(w - P.solve(max_outer=2000)[0]) <= TOL_REL * P.V


def test_unconverged_is_reported():
    rng = np.random.default_rng(5)
    P = random_tilted_die(rng, 2, 0.5)
    while P.w_bar @ P.g >= P.h:
        P = random_tilted_die(rng, 2, 0.5)
    _, _, (outer, inner, conv), _ = _solve_point(P, EPS_REL * P.V, max_outer=1, max_inner=1)
    assert not conv and outer == 1 and inner == 1
