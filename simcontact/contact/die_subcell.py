"""Rigid-die contact with the sub-cell release: problem (2.1) per sub-interval of the step.

The contact pressure is ``Z1 max(w_bar.n, ...)`` of the free-surface velocity ``w_bar``, the
incoming invariants of the cell next to the face. Solved on the cell mean, a release front
inside that cell lowers the pressure early, and the part of the front that would need tension
is cut: the impulse falls short by about a quarter cell per release (docs/accuracy.md). Here
each incoming invariant of the boundary cell (normal: the P wave at ``c1``; tangential: the S
wave at ``c2``) is a step between its upstream neighbour's value and the value the face saw in
the last step (:func:`simcontact.kernels.bvd.step_profile`), placed so that the cell mean is
kept. Over the step the face then sees at most two values of each invariant: at most three
sub-intervals with a constant ``w_bar``. The contact problem is solved on each (pointwise in
time; the gap bound ``h`` is the step's), and the face's velocity and traction are the
duration-weighted means, which the flux-consistent side faces of
:mod:`simcontact.kernels.godunov2_bvd` pass into the body as the boundary face correction.
The powers are booked per sub-interval (``sum f_k t_k . V_die`` and the friction's
``- sum f_k t_tau,k (w_k - V_die)_tau``), so the energy balance closes.

Arguments and outputs as :mod:`.die_contact`, plus ``nu = (c1 dt/h, c2 dt/h)`` (the Courant
numbers normal to the side) and ``ghost`` (2, n_points): the normal and tangential incoming
invariants the face saw in the last step (m/s), updated here.
"""

from numba import njit

from ..kernels.boundary import face_state, free_surface_point, impedance_entries
from ..kernels.boundary_subcell import upstream_free_velocity
from ..kernels.bvd import step_profile
from .die_point import project_die_point, solve_die_point
from .problem import STATE_OPEN, STATE_SLIP, STATE_STICK, classify_state


@njit(cache=True)
def _interval_frictionless(a00, a01, a11, i00, i01, i11, alpha, wb0, wb1, nx, ny, h, vd0, vd1, f, eps, tau,
                           max_outer, max_inner, diagonal, q_dual):
    """Problem (2.1) without friction at one point for one constant ``w_bar``: ``(w0, w1, tx,
    ty, inner, ok, q_dual)`` (velocity m/s, traction Pa, Uzawa count, converged, dual)."""
    if -(wb0 * nx + wb1 * ny) >= h:
        return wb0, wb1, 0.0, 0.0, 0, True, 0.0
    w0, w1 = project_die_point(i00, i01, i11, wb0, wb1, nx, ny, h)[:2]
    d0 = w0 - wb0
    d1 = w1 - wb1
    return w0, w1, a00 * d0 + a01 * d1, a01 * d0 + a11 * d1, 0, True, q_dual


@njit(cache=True)
def _interval_coulomb(a00, a01, a11, i00, i01, i11, alpha, wb0, wb1, nx, ny, h, vd0, vd1, f, eps, tau,
                      max_outer, max_inner, diagonal, q_dual):
    """As :func:`_interval_frictionless` with Coulomb friction ``f`` (the one-point solver)."""
    if -(wb0 * nx + wb1 * ny) >= h:
        return wb0, wb1, 0.0, 0.0, 0, True, 0.0
    w0, w1, gamma, q_dual, outer, inner, ok = solve_die_point(
        a00, a01, a11, i00, i01, i11, alpha, wb0, wb1, nx, ny, h, vd0, vd1, f, eps, tau, max_outer, max_inner,
        diagonal, q_dual)
    d0 = w0 - wb0
    d1 = w1 - wb1
    return w0, w1, a00 * d0 + a01 * d1, a01 * d0 + a11 * d1, inner, ok, q_dual


@njit(cache=True, inline="always")
def _subcell_side(frictional, q, side, v0, t0, normal, impedances, nu, ghost, gap, overlap0, n_hat, v_die, dt, f,
                  eps, uzawa, w, t, pressure, shear, slip, state, iterations, dual, u_face):
    """Sub-cell die contact of every point of one side (module docstring); returns
    ``(die_power, friction_power, fx, fy, max_iterations, unconverged, total_iterations)``;
    ``normal = (n1, n2)``, ``impedances = (z1, z2)``, ``uzawa = (tau, max_outer, max_inner, diagonal)``
    (grouped: a call of more than 30 arguments is compiled by Python as a ``*args`` call, which
    numba cannot inline); ``frictional`` a constant of the caller (the other law's code pruned)."""
    n1, n2 = normal
    z1, z2 = impedances
    tau, max_outer, max_inner, diagonal = uzawa
    face_state(q, side, v0, t0)
    (a00, a01, a11), (i00, i01, i11) = impedance_entries(n1, n2, z1, z2)
    alpha = min(z1, z2)
    inv_z1 = 1.0 / z1
    inv_z2 = 1.0 / z2
    inv_dt = 1.0 / dt
    nu1 = nu[0]
    nu2 = nu[1]
    # the side's tangent: the S invariant's direction
    e0, e1 = -n2, n1
    die_power = 0.0
    friction_power = 0.0
    fx = 0.0
    fy = 0.0
    max_it = 0
    unconverged = 0
    total_it = 0
    for k in range(v0.shape[1]):
        wb0, wb1 = free_surface_point(v0[0, k], v0[1, k], t0[0, k], t0[1, k], n1, n2, inv_z1, inv_z2)
        up0, up1 = upstream_free_velocity(q, side, k, n1, n2, inv_z1, inv_z2)
        # normal (P) and tangential (S) invariants: a step each, seen first-then-second
        pa, pb, ps = step_profile(up0 * n1 + up1 * n2, wb0 * n1 + wb1 * n2, ghost[0, k], nu1)
        sa, sb, ss = step_profile(up0 * e0 + up1 * e1, wb0 * e0 + wb1 * e1, ghost[1, k], nu2)
        ghost[0, k] = ps * pa + (1.0 - ps) * pb
        ghost[1, k] = ss * sa + (1.0 - ss) * sb
        nxh = n_hat[0, k]
        nyh = n_hat[1, k]
        vd0 = v_die[0, k]
        vd1 = v_die[1, k]
        h = -(gap[k] - overlap0[k]) * inv_dt - (vd0 * nxh + vd1 * nyh)
        s1 = min(ps, ss)
        s2 = max(ps, ss)
        q_dual = -nyh * dual[0, k] + nxh * dual[1, k]
        mw0 = mw1 = mt0 = mt1 = 0.0
        mslip = 0.0
        inner_sum = 0
        all_ok = True
        # the step's state: stick when a touching sub-interval sticks (or two slip opposite
        # ways), else slip when one slips, else open: "slip" keeps meaning on the cone
        any_stick = False
        slip_sign = 0.0
        for part in range(3):
            if part == 0:
                d = s1
                mid = 0.5 * s1
            elif part == 1:
                d = s2 - s1
                mid = 0.5 * (s1 + s2)
            else:
                d = 1.0 - s2
                mid = 0.5 * (s2 + 1.0)
            if d <= 0.0:
                continue
            pn = pa if mid < ps else pb
            st = sa if mid < ss else sb
            c0 = pn * n1 + st * e0
            c1 = pn * n2 + st * e1
            if frictional:
                w0, w1, tx, ty, inner, ok, q_new = _interval_coulomb(
                    a00, a01, a11, i00, i01, i11, alpha, c0, c1, nxh, nyh, h, vd0, vd1, f, eps, tau, max_outer,
                    max_inner, diagonal, q_dual)
            else:
                w0, w1, tx, ty, inner, ok, q_new = _interval_frictionless(
                    a00, a01, a11, i00, i01, i11, alpha, c0, c1, nxh, nyh, h, vd0, vd1, f, eps, tau, max_outer,
                    max_inner, diagonal, q_dual)
            if tx != 0.0 or ty != 0.0:
                q_dual = q_new
            mw0 += d * w0
            mw1 += d * w1
            mt0 += d * tx
            mt1 += d * ty
            s_t = -tx * nyh + ty * nxh
            s_v = -(w0 - vd0) * nyh + (w1 - vd1) * nxh
            mslip += d * s_v
            st_k = classify_state(-(tx * nxh + ty * nyh), abs(s_v), eps)
            if st_k == STATE_STICK:
                any_stick = True
            elif st_k == STATE_SLIP:
                if slip_sign * s_v < 0.0:
                    any_stick = True
                slip_sign = s_v
            die_power += d * (tx * vd0 + ty * vd1)
            friction_power -= d * s_t * s_v
            inner_sum += inner
            all_ok = all_ok and ok
        w[0, k] = mw0
        w[1, k] = mw1
        t[0, k] = mt0
        t[1, k] = mt1
        p = -(mt0 * nxh + mt1 * nyh)
        pressure[k] = p
        shear[k] = -mt0 * nyh + mt1 * nxh
        slip[k] = mslip
        state[k] = STATE_STICK if any_stick else (STATE_SLIP if slip_sign != 0.0 else STATE_OPEN)
        iterations[k] = inner_sum
        dual[0, k] = -nyh * q_dual
        dual[1, k] = nxh * q_dual
        max_it = max(max_it, inner_sum)
        total_it += inner_sum
        if not all_ok:
            unconverged += 1
        fx += mt0
        fy += mt1
        u_face[0, k] += dt * mw0
        u_face[1, k] += dt * mw1
    return die_power, friction_power, fx, fy, max_it, unconverged, total_it


# the two laws as module-level kernels around the inlined side with a literal ``frictional``
# (as contact/die_contact.py): a closure over the interval solver (the former form) missed
# numba's cache in every process and recompiled, about 10 s per run
@njit(cache=True)
def die_subcell_frictionless(q, side, v0, t0, n1, n2, z1, z2, nu, ghost, gap, overlap0, n_hat, v_die, dt, f, eps,
                             tau, max_outer, max_inner, diagonal, w, t, pressure, shear, slip, state, iterations,
                             dual, u_face):
    """Frictionless sub-cell die contact of one side: ``w = P_K^A(w_bar)`` per sub-interval."""
    return _subcell_side(False, q, side, v0, t0, (n1, n2), (z1, z2), nu, ghost, gap, overlap0, n_hat, v_die, dt, f,
                         eps, (tau, max_outer, max_inner, diagonal), w, t, pressure, shear, slip, state, iterations,
                         dual, u_face)


@njit(cache=True)
def die_subcell_coulomb(q, side, v0, t0, n1, n2, z1, z2, nu, ghost, gap, overlap0, n_hat, v_die, dt, f, eps, tau,
                        max_outer, max_inner, diagonal, w, t, pressure, shear, slip, state, iterations, dual,
                        u_face):
    """Sub-cell die contact of one side with Coulomb friction ``f``."""
    return _subcell_side(True, q, side, v0, t0, (n1, n2), (z1, z2), nu, ghost, gap, overlap0, n_hat, v_die, dt, f,
                         eps, (tau, max_outer, max_inner, diagonal), w, t, pressure, shear, slip, state, iterations,
                         dual, u_face)
