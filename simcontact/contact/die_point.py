"""The paper's successive approximation + Uzawa for one boundary point against a rigid die in 2D.

The same iteration as :func:`simcontact.contact.problem.solve_with_friction` for the case
``m = d = 2``, ``k = 1``, ``r = 1`` that every rigid-die point has, written in scalars: the dual
vector ``l = q tau_hat`` lies on the tangent line, ``P_B`` is a clamp of ``q`` to ``[-1, 1]`` and
each Uzawa iteration is a handful of multiplications (no 2 x 2 loops, no scratch arrays).
Every quantity has the unit it has in :mod:`simcontact.contact.problem`. The general solver
stays the reference: the tests check that both give the same iterates.
"""

import math

from numba import njit

from .problem import _NEGLIGIBLE_FRICTION, _OMEGA_MIN, _TAU_FACTOR


@njit(cache=True, inline="always")
def project_die_point(i00, i01, i11, wb0, wb1, nx, ny, h):
    """``P_K^A(w_bar)`` at one die point (``g = -n_hat``): the frictionless solution.

    Returns ``(w0, w1, gamma, ag0, ag1, inv_gag)``: the projection (m/s), its multiplier (Pa, 0
    when the constraint is inactive), ``A^{-1} g`` and ``1 / g.A^{-1} g`` (for the caller's
    further use); ``i..`` is ``A^{-1}``, ``h`` the constraint bound (m/s).
    """
    ag0 = -(i00 * nx + i01 * ny)
    ag1 = -(i01 * nx + i11 * ny)
    inv_gag = 1.0 / -(nx * ag0 + ny * ag1)
    gamma = h + wb0 * nx + wb1 * ny  # h - w_bar.g
    gamma = gamma * inv_gag if gamma > 0.0 else 0.0
    return wb0 + gamma * ag0, wb1 + gamma * ag1, gamma, ag0, ag1, inv_gag


@njit(cache=True)
def solve_die_point(a00, a01, a11, i00, i01, i11, alpha, wb0, wb1, nx, ny, h, vd0, vd1, f,
                    eps, tau, max_outer, max_inner, diagonal, q):
    """Solve (2.1) with Coulomb friction at one die point (see the module docstring).

    ``a..`` is the symmetric impedance matrix ``A`` (Pa s/m), ``i..`` its inverse, ``alpha``
    its smallest eigenvalue; ``(wb0, wb1)`` the free-surface velocity and ``(vd0, vd1)`` the die
    velocity (m/s); ``(nx, ny)`` the unit contact direction ``n_hat`` (``g = -n_hat``, ``b = A
    n_hat``, ``tau_hat = (-ny, nx)``); ``h`` the constraint bound (m/s); ``q`` the warm start
    of the dual coordinate ``l . tau_hat`` (clamped to ``[-1, 1]`` first). The other arguments
    are those of ``solve_with_friction``.

    Returns ``(w0, w1, gamma, q, outer_iterations, inner_iterations_total, converged)``: the
    solution (m/s), the multiplier (Pa, ``A (w - w_bar) = gamma g - c q tau_hat``), the final
    dual coordinate (unchanged when no friction acts), and the counts of ``solve_with_friction``.
    """
    g0 = -nx
    g1 = -ny
    t0 = -ny
    t1 = nx
    # frictionless start w_hat = P_K^A(w_bar), with A^{-1} g and 1 / g.A^{-1} g
    wh0, wh1, gamma0, ag0, ag1, inv_gag = project_die_point(i00, i01, i11, wb0, wb1, nx, ny, h)
    # A^{-1} tau_hat and the products the iteration reads
    at0 = i00 * t0 + i01 * t1
    at1 = i01 * t0 + i11 * t1
    wbg = wb0 * g0 + wb1 * g1
    atg = at0 * g0 + at1 * g1  # g.A^{-1} tau_hat
    wbt = wb0 * t0 + wb1 * t1
    att = at0 * t0 + at1 * t1  # tau_hat.A^{-1} tau_hat
    agt = ag0 * t0 + ag1 * t1  # tau_hat.A^{-1} g
    vdt = vd0 * t0 + vd1 * t1
    b0 = a00 * nx + a01 * ny
    b1 = a01 * nx + a11 * ny

    q = min(1.0, max(-1.0, q))

    gamma = gamma0
    wn0 = wh0
    wn1 = wh1
    dp0 = 0.0
    dp1 = 0.0
    omega = 1.0
    # the outer test on squared residuals: no square root in the loop
    eps2 = eps * eps
    res2_prev = math.inf
    have_prev = False
    outer = 0
    inner_total = 0
    converged = False
    for it in range(1, max_outer + 1):
        outer = it
        c = f * abs(b0 * (wh0 - wb0) + b1 * (wh1 - wb1))
        n_allowed = max_inner
        if diagonal and it < max_inner:
            n_allowed = it
        tau_n = tau
        if tau <= 0.0:
            tau_n = _TAU_FACTOR * alpha / c if c > 0.0 else math.inf
        if c <= _NEGLIGIBLE_FRICTION * eps * alpha or not tau_n < math.inf:
            # no friction to speak of: Q(w_hat) is the frictionless projection
            gamma = gamma0
            wn0 = wb0 + gamma0 * ag0
            wn1 = wb1 + gamma0 * ag1
            inner_ok = True
        else:
            # Uzawa: w^n = P_K^A(w_bar - c q A^{-1} tau_hat), q <- clamp(q + tau (w^n - w_ref).tau_hat);
            # with w^n eliminated, one iteration is q <- clamp(q + k0 - k2 q + k3 max(0, u + k1 q))
            # (gamma^n = max(0, u + k1 q) / g.A^{-1} g): a short chain of dependent operations
            tol = tau_n * eps
            u = h - wbg
            k0 = tau_n * (wbt - vdt)
            k1 = c * atg
            k2 = tau_n * c * att
            k3 = tau_n * agt * inv_gag
            inner_ok = False
            for n in range(n_allowed):
                q_new = min(1.0, max(-1.0, q + k0 - k2 * q + k3 * max(0.0, u + k1 * q)))
                dl = abs(q_new - q)
                q = q_new
                inner_total += 1
                if dl <= tol:
                    inner_ok = True
                    break
            # w from the final q: an exact primal pair, as in the general solver
            z0 = wb0 - c * q * at0
            z1 = wb1 - c * q * at1
            gamma = h - (z0 * g0 + z1 * g1)
            gamma = gamma * inv_gag if gamma > 0.0 else 0.0
            wn0 = z0 + gamma * ag0
            wn1 = z1 + gamma * ag1

        d0 = wn0 - wh0
        d1 = wn1 - wh1
        res2 = d0 * d0 + d1 * d1
        if res2 <= eps2 and inner_ok:
            converged = True
            break
        # under-relax only on a growing oscillation between converged inner solves
        if inner_ok and have_prev and d0 * dp0 + d1 * dp1 < 0.0 and res2 >= res2_prev:
            omega = max(0.5 * omega, _OMEGA_MIN)
        have_prev = inner_ok
        res2_prev = res2
        dp0 = d0
        dp1 = d1
        wh0 += omega * d0
        wh1 += omega * d1
    return wn0, wn1, gamma, q, outer, inner_total, converged
