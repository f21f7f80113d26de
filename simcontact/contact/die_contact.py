"""Rigid-die contact along one side of a body: problem (2.1) with ``m = d = 2`` per point.

For each boundary point: ``A = Z(n)`` of the face normal ``n``, ``w_bar`` the free-surface
velocity, constraint ``(w - V_die).n_hat <= gap / dt`` (i.e. ``g = -n_hat``,
``h = -gap/dt - V_die.n_hat``), ``B = {l : l.n_hat = 0, |l| <= 1}``, ``w_ref = V_die``,
``b = A n_hat`` (physics.md §3). Two kernels share one inlined body with a constant
``frictional``: :func:`die_contact_frictionless` compiles the projection ``P_K`` only (the
constant branch is pruned, so a frictionless scene's kernel holds no Uzawa code) and
:func:`die_contact_coulomb` the paper's successive approximation + Uzawa.

Outputs per point: ``w`` (m/s), ``t = A (w - w_bar)`` (Pa), pressure ``-t.n_hat`` (Pa),
shear ``t.tau`` (Pa) and slip velocity ``(w - V_die).tau`` (m/s) with ``tau = (-n_hat_y,
n_hat_x)``, state (0 open, 1 stick, 2 slip) and Uzawa iterations. Returns
``(die_power, friction_power, fx, fy, max_iterations, unconverged)``: the power of the die's
motion ``sum t.V_die``, the friction dissipation ``-sum t_tau.(w - V_die)_tau`` (W/m^2), the
force on the body ``sum t`` (Pa, times the face area by the caller).
"""

from numba import njit

from ..kernels.boundary import free_surface_point, impedance_matrix
from .problem import STATE_OPEN as OPEN
from .problem import classify_state, solve_frictionless, solve_with_friction


@njit(cache=True, inline="always")
def _die_contact_side(frictional, v0, t0, n1, n2, z1, z2, gap, n_hat, v_die, dt, f, eps, tau,
                     max_outer, max_inner, diagonal, w, t, pressure, shear, slip, state,
                     iterations, dual, scratch, work):
    """Die contact of every point of one side (see the module docstring).

    ``dual`` (2, n_points) keeps each point's Uzawa dual vector between steps (warm start);
    ``scratch`` is (12, 2) float64, ``work`` the solver's scratch (8, 2).
    """
    A = scratch[0:2, :]
    A_inv = scratch[2:4, :]
    w_bar = scratch[4, :]
    g = scratch[5, :]
    wk = scratch[6, :]
    b = scratch[7, :]
    T = scratch[8:10, 0:1]
    w_ref = scratch[10, :]
    lam = scratch[11, :]
    impedance_matrix(n1, n2, z1, z2, A, A_inv)
    alpha = min(z1, z2)
    die_power = 0.0
    friction_power = 0.0
    fx = 0.0
    fy = 0.0
    max_it = 0
    unconverged = 0
    for k in range(v0.shape[1]):
        w_bar[0], w_bar[1] = free_surface_point(v0[0, k], v0[1, k], t0[0, k], t0[1, k], n1, n2, z1, z2)
        nx = n_hat[0, k]
        ny = n_hat[1, k]
        g[0] = -nx
        g[1] = -ny
        h = -gap[k] / dt - (v_die[0, k] * nx + v_die[1, k] * ny)
        if w_bar[0] * g[0] + w_bar[1] * g[1] >= h:
            # the free-surface velocity keeps the gap open: w = w_bar, no traction (exact: then
            # c = f |b.(w - w_bar)| = 0 and w_bar minimises psi over K)
            w[0, k] = w_bar[0]
            w[1, k] = w_bar[1]
            t[0, k] = 0.0
            t[1, k] = 0.0
            pressure[k] = 0.0
            shear[k] = 0.0
            slip[k] = -(w_bar[0] - v_die[0, k]) * ny + (w_bar[1] - v_die[1, k]) * nx
            state[k] = OPEN
            iterations[k] = 0
            dual[0, k] = 0.0
            dual[1, k] = 0.0
            continue
        T[0, 0] = -ny
        T[1, 0] = nx
        b[0] = A[0, 0] * nx + A[0, 1] * ny
        b[1] = A[1, 0] * nx + A[1, 1] * ny
        w_ref[0] = v_die[0, k]
        w_ref[1] = v_die[1, k]
        lam[0] = dual[0, k]
        lam[1] = dual[1, k]
        if frictional:
            outer, inner, ok = solve_with_friction(A, A_inv, alpha, w_bar, g, h, T, 1.0, w_ref, f, b,
                                                   eps, tau, max_outer, max_inner, diagonal, wk, lam, work)
        else:
            solve_frictionless(A_inv, w_bar, g, h, wk)
            inner, ok = 0, True
        dual[0, k] = lam[0]
        dual[1, k] = lam[1]
        w[0, k] = wk[0]
        w[1, k] = wk[1]
        d0 = wk[0] - w_bar[0]
        d1 = wk[1] - w_bar[1]
        t[0, k] = A[0, 0] * d0 + A[0, 1] * d1
        t[1, k] = A[1, 0] * d0 + A[1, 1] * d1
        p = -(t[0, k] * nx + t[1, k] * ny)
        s_t = -t[0, k] * ny + t[1, k] * nx
        s_v = -(wk[0] - v_die[0, k]) * ny + (wk[1] - v_die[1, k]) * nx
        pressure[k] = p
        shear[k] = s_t
        slip[k] = s_v
        state[k] = classify_state(p, abs(s_v), eps)
        iterations[k] = inner
        max_it = max(max_it, inner)
        if not ok:
            unconverged += 1
        die_power += t[0, k] * v_die[0, k] + t[1, k] * v_die[1, k]
        friction_power -= s_t * s_v
        fx += t[0, k]
        fy += t[1, k]
    return die_power, friction_power, fx, fy, max_it, unconverged


@njit(cache=True)
def die_contact_frictionless(v0, t0, n1, n2, z1, z2, gap, n_hat, v_die, dt, f, eps, tau,
                             max_outer, max_inner, diagonal, w, t, pressure, shear, slip, state,
                             iterations, dual, scratch, work):
    """Frictionless die contact of one side: ``w = P_K^A(w_bar)`` per point."""
    return _die_contact_side(False, v0, t0, n1, n2, z1, z2, gap, n_hat, v_die, dt, f, eps, tau,
                             max_outer, max_inner, diagonal, w, t, pressure, shear, slip, state,
                             iterations, dual, scratch, work)


@njit(cache=True)
def die_contact_coulomb(v0, t0, n1, n2, z1, z2, gap, n_hat, v_die, dt, f, eps, tau,
                        max_outer, max_inner, diagonal, w, t, pressure, shear, slip, state,
                        iterations, dual, scratch, work):
    """Die contact of one side with Coulomb friction ``f``."""
    return _die_contact_side(True, v0, t0, n1, n2, z1, z2, gap, n_hat, v_die, dt, f, eps, tau,
                             max_outer, max_inner, diagonal, w, t, pressure, shear, slip, state,
                             iterations, dual, scratch, work)
