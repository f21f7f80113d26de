"""The Johnson–Cook return of a running simulation: each cell remembers its power, its plastic
rate and a prediction of the next one, and its temperature factor, so that a step's return is
polynomial arithmetic that vectorises.

The reference return (:func:`.hardening.return_kernel`) takes per yielding cell one power
``eps_p^n``, a power ``T*^m`` with heating, and a logarithm of the rate in each of its 4 to 6
Newton iterations: scalar library calls (this numba has no SVML) of ~1 µs a cell, 30 times the
elastic update. Here each cell keeps in ``memo`` (:data:`MEMO_ROWS` x n_cells):

- ``M_EPS``, ``M_POWER``: the plastic strain at which ``M_POWER = eps_p^n`` was taken;
- ``M_RATE``, ``M_LOG_RATE``: the plastic rate (1/s) predicted for the next step and
  ``ln(rate / rate0)`` of it: the last rate times ``M_RATIO``, the ratio of the last rate to the
  one before (``M_LOG_RATIO`` its logarithm), a geometric extrapolation that is exact for a rate
  changing by a constant factor a step;
- ``M_TEMPERATURE``, ``M_THERMAL``: the temperature at which ``M_THERMAL = min(T*, 1)^m`` was taken.

A step's return is tried in three tiers, each exact to :data:`.hardening.NEWTON_TOLERANCE`:

1. :func:`_series_pass`, branch-free over all the cells (it vectorises): one Newton step from the
   predicted increment ``d0 = rate dt``, where ``ln(d0 / (dt rate0))`` is the memo's and the
   power ``(eps_p + d0)^n = eps_p^n (1 + d0 / eps_p)^n`` a series to the 12th power (Estrin's
   scheme; its first left-out term is below 1.3e-17 relative inside :data:`SERIES_RANGE`), with
   the exact derivative. Its end ``d1`` is accepted where the residual there, bounded by
   Taylor's remainder ``|g(d1)| = |Y''(xi)| (d1 - d0)^2 / 2 <= |Y''(d0)| (d1 - d0)^2`` (a factor
   two for the change of ``Y''`` over ``|d1 - d0| <= 1e-4 d0``), is at most
   ``NEWTON_TOLERANCE sigma_tr``: the prediction must be within ~1e-5 of the root, as in a flow
   whose rate changes steadily (a forming process, the homogeneous compression of the benchmark).
2. The cells it defers that have a valid memo: two Newton steps from ``d0`` with the series of
   the power and of ``ln(1 + (d - d0) / d0)`` (:func:`_two_steps`, scalar), the second step's end
   accepted on Newton's remainder bound; this takes rates that changed by up to 5 % a step.
3. Every other cell — a memo that does not match the cell's strain or temperature (the first
   step, every :data:`REFRESH_STEPS` steps, a temperature factor that left its series range), a
   rate below ``rate0``, a rate or strain that changed too much for the series, a residual above
   the tolerance — gets the reference return, which also takes the memo afresh with the
   library's ``pow`` and ``log``: Newton from the predicted rate first
   (:func:`_newton_from_guess`), the bracketed return where that does not converge.

The result differs from the reference kernel's only by the Newton tolerance and round-off (the
remembered power and logarithms drift by ~1e-16 relative per step between refreshes).
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33
from .hardening import NEWTON_TOLERANCE, _jc_flow, _jc_return, _thermal_factor

M_EPS, M_POWER, M_RATE, M_LOG_RATE, M_RATIO, M_LOG_RATIO, M_TEMPERATURE, M_THERMAL = range(8)
MEMO_ROWS = 8
#: |x| at most for the series of ln(1 + x) (x the relative change of the rate) and of (1 + x)^n
#: (x = d / eps_p, or dT / (T - T_room) with heating), both to x^12: the first left-out term,
#: below 0.05^13 < 1.3e-17 relative, is under round-off.
SERIES_RANGE = 0.05
#: Steps between two refreshes of the memo with the library's pow and log (the stage forgets the
#: memo then): bounds the drift of the remembered power by ~1e-13 at 1e-16 a step.
REFRESH_STEPS = 1024


def new_memo(n_cells: int) -> np.ndarray:
    """An empty memo (NaN strains and temperatures match no cell: the first pass defers every
    cell to the reference return, which fills it)."""
    memo = np.zeros((MEMO_ROWS, n_cells))
    forget(memo)
    return memo


def forget(memo: np.ndarray) -> None:
    """Make every cell's next return the reference one (which takes the memo afresh)."""
    memo[M_EPS] = np.nan
    memo[M_TEMPERATURE] = np.nan


@njit(cache=True, inline="always", error_model="numpy")
def _log1p_series(x):
    """ln(1 + x) for |x| <= SERIES_RANGE (the caller checks the range): x - x^2/2 + ... - x^12/12,
    in Estrin's scheme (pairs of terms, then x^2, x^4, x^8: a short chain of dependent
    operations, which the vectorised loop needs more than few operations)."""
    x2 = x * x
    x4 = x2 * x2
    x8 = x4 * x4
    p01 = 1.0 - 0.5 * x
    p23 = 1.0 / 3.0 - 0.25 * x
    p45 = 0.2 - (1.0 / 6.0) * x
    p67 = 1.0 / 7.0 - 0.125 * x
    p89 = 1.0 / 9.0 - 0.1 * x
    p1011 = 1.0 / 11.0 - (1.0 / 12.0) * x
    low = (p01 + x2 * p23) + x4 * (p45 + x2 * p67)
    high = p89 + x2 * p1011
    return x * (low + x8 * high)


@njit(cache=True, inline="always", error_model="numpy")
def _binomial_coefficients(n):
    """The coefficients ``binom(n, k)``, k = 1 .. 12, of (1 + x)^n."""
    c1 = n
    c2 = c1 * (n - 1.0) / 2.0
    c3 = c2 * (n - 2.0) / 3.0
    c4 = c3 * (n - 3.0) / 4.0
    c5 = c4 * (n - 4.0) / 5.0
    c6 = c5 * (n - 5.0) / 6.0
    c7 = c6 * (n - 6.0) / 7.0
    c8 = c7 * (n - 7.0) / 8.0
    c9 = c8 * (n - 8.0) / 9.0
    c10 = c9 * (n - 9.0) / 10.0
    c11 = c10 * (n - 10.0) / 11.0
    c12 = c11 * (n - 11.0) / 12.0
    return (c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12)


@njit(cache=True, inline="always", error_model="numpy")
def _power_series(c, x):
    """(1 + x)^n for |x| <= SERIES_RANGE, ``c`` the coefficients of :func:`_binomial_coefficients`
    (Estrin's scheme, as :func:`_log1p_series`)."""
    x2 = x * x
    x4 = x2 * x2
    x8 = x4 * x4
    p01 = 1.0 + c[0] * x
    p23 = c[1] + c[2] * x
    p45 = c[3] + c[4] * x
    p67 = c[5] + c[6] * x
    p89 = c[7] + c[8] * x
    p1011 = c[9] + c[10] * x
    low = (p01 + x2 * p23) + x4 * (p45 + x2 * p67)
    high = p89 + x2 * p1011 + x4 * c[11]
    return low + x8 * high


@njit(cache=True, inline="always", error_model="numpy")
def _power_series_8(c, x):
    """(1 + x)^n to x^8 (error below 4e-12 relative for |x| <= SERIES_RANGE), Estrin's scheme."""
    x2 = x * x
    x4 = x2 * x2
    low = (1.0 + c[0] * x + x2 * (c[1] + c[2] * x)) + x4 * (c[3] + c[4] * x + x2 * (c[5] + c[6] * x))
    return low + x4 * x4 * c[7]


@njit(cache=True, inline="always", error_model="numpy")
def _flow_series(a, b, c, cn, thermal, pe, inv_e, n_inv_e, lnr, d0, inv_d0, d):
    """Flow stress (Pa) at increment ``d``, the power ``(e + d)^n``, ``ln(d / (dt rate0))``, the
    hardening factor ``A + B (e + d)^n`` (Pa) and its derivative in ``d`` (Pa); whether both
    series lay inside their range (``inv_e = 1 / e``, ``n_inv_e = n / e``)."""
    u = d * inv_e
    pw = pe * _power_series(cn, u)
    x = (d - d0) * inv_d0
    lr = lnr + _log1p_series(x)
    hard = a + b * pw
    # d(A + B (e + d)^n)/dd = B n (e + d)^n / (e (1 + u)), 1 / (1 + u) to u^3 (u^4 < 7e-6 of a
    # term ~30 % of g' at most: Newton stays quadratic to ~1e-6)
    dhard = b * pw * n_inv_e * (1.0 - u * (1.0 - u * (1.0 - u)))
    ok = (u >= 0.0) & (u <= SERIES_RANGE) & (abs(x) <= SERIES_RANGE) & (lr > 0.0)
    return hard * (1.0 + c * lr) * thermal, pw, lr, hard, dhard, ok


#: Evaluations of the flow stress at most in the second pass's Newton from the last rate, before
#: the bracketed return takes over.
GUESS_EVALUATIONS = 4


@njit(cache=True, inline="always", error_model="numpy")
def _newton_from_guess(law, thermal, e, pe, trial, three_mu, dt, guess):
    """Newton with the library's pow and log from ``guess`` (the last step's increment): the
    increment once ``|g| <= NEWTON_TOLERANCE sigma_tr`` (``g`` decreases strictly in ``d``: its
    root is unique, any such ``d`` is it to the tolerance), -1 where that takes more than
    :data:`GUESS_EVALUATIONS` evaluations or a step leaves ``(0, sigma_tr / 3 mu)``."""
    hi = trial / three_mu
    d = guess
    if not 0.0 < d < hi:
        return -1.0
    for i in range(GUESS_EVALUATIONS):
        y, dy = _jc_flow(law, thermal, e, pe, d, dt)
        g = trial - three_mu * d - y
        if abs(g) <= NEWTON_TOLERANCE * trial:
            return d
        d = d + g / (three_mu + dy)
        if not 0.0 < d < hi:
            return -1.0
    return -1.0


#: The second tier runs branch-free over all the cells (vectorised, ~9 ns a cell here) where more
#: than 1 / VECTOR_SECOND_TIER of them are deferred, cell by cell (~45 ns) otherwise.
VECTOR_SECOND_TIER = 8
#: |(d - d0) / d0| at most for the first tier's step: there the memo's ln(d / d0) is a series to
#: the 4th power and ((e + d) / (e + d0))^n one to the 3rd (left-out terms below 1e-20).
STEP_RANGE = 1e-4


@njit(cache=True, inline="always", error_model="numpy")
def _two_steps(a, b, n, c, cn, thermal, trial, three_mu, e, pe, lnr, d0):
    """The second tier (module docstring): two Newton steps from ``d0`` about the memo (``pe =
    e^n``, ``lnr = ln(d0 / (dt rate0))``). Returns whether the second step's end ``d2`` is
    accepted, ``d2``, ``(e + d2)^n`` and ``ln(d2 / (dt rate0))``."""
    inv_d0 = 1.0 / d0
    inv_e = 1.0 / e
    n_inv_e = n * inv_e
    # the first step: there ln(d / (dt rate0)) is the memo's, and the power's series to u^8
    # suffices (its 1e-11 error only moves the step's end)
    u = d0 * inv_e
    pw = pe * _power_series_8(cn, u)
    hard = a + b * pw
    dhard = b * pw * n_inv_e * (1.0 - u * (1.0 - u * (1.0 - u)))
    g = trial - three_mu * d0 - hard * (1.0 + c * lnr) * thermal
    d1 = d0 + g * d0 / (d0 * (three_mu + dhard * (1.0 + c * lnr) * thermal) + hard * c * thermal)
    # the second step, from the full series at d1; its end d2 is not evaluated again: with g'
    # exact, g(d2) = -Y''(xi) (d2 - d1)^2 / 2, bounded with twice |Y''(d1)|
    y_flow, pw, lr, hard, dhard, ok = _flow_series(a, b, c, cn, thermal, pe, inv_e, n_inv_e, lnr, d0, inv_d0, d1)
    inv_d1 = 1.0 / d1
    inv_ed1 = 1.0 / (e + d1)
    dhard = b * n * pw * inv_ed1
    rate = 1.0 + c * lr
    g = trial - three_mu * d1 - y_flow
    step = g / (three_mu + (dhard * rate + hard * c * inv_d1) * thermal)
    d = d1 + step
    curvature = (dhard * abs(1.0 - n) * inv_ed1 * rate + 2.0 * dhard * c * inv_d1
                 + hard * c * inv_d1 * inv_d1) * thermal
    r = step * inv_d1
    eps_rel = step * inv_ed1
    # the memo at d2 from d1's: (1 + eps)^n and ln(1 + r) to second and third order
    # (|r| <= 1e-4: the terms left out are below 1e-16 relative)
    pw = pw * (1.0 + n * eps_rel * (1.0 + 0.5 * (n - 1.0) * eps_rel))
    lr = lr + r * (1.0 - r * (0.5 - r * (1.0 / 3.0)))
    accept = ok & (curvature * step * step <= NEWTON_TOLERANCE * trial) & (d > 0.0) & (abs(r) <= 1e-4)
    return accept, d, pw, lr


def _variant(heating):
    @njit(cache=True, nogil=True, error_model="numpy", fastmath={"reassoc", "contract"})
    def _series_pass(q, k0, k1, mu, law, eps_p, yielding, temperature, memo, deferred, dt):
        """The branch-free first tier over cells ``k0 .. k1 - 1``: returns the plastic work (J/m^3
        summed) of the accepted cells and the number of deferred cells (``deferred[k] = 1``
        where :func:`_deferred_pass` must return)."""
        a, b, n, c = law[0], law[1], law[2], law[3]
        t_room, heat = law[6], law[8]
        cn = _binomial_coefficients(n)
        cm = _binomial_coefficients(law[5])
        three_mu = 3.0 * mu
        bend = abs(1.0 - n)
        work = 0.0
        n_deferred = 0
        if k0 < 0:  # k >= 0 for LLVM: no negative-index wraparound, the loop vectorises
            return work, n_deferred
        for j in range(k1 - k0):
            k = k0 + j
            s11 = q[S11, k]
            s22 = q[S22, k]
            s33 = q[S33, k]
            s12 = q[S12, k]
            p = (s11 + s22 + s33) * (1.0 / 3.0)
            d11 = s11 - p
            d22 = s22 - p
            d33 = s33 - p
            trial = np.sqrt(1.5 * (d11 * d11 + d22 * d22 + d33 * d33 + 2.0 * s12 * s12))
            e = eps_p[k]
            memo_e = memo[M_EPS, k]
            pe = memo[M_POWER, k]
            rate = memo[M_RATE, k]
            lnr = memo[M_LOG_RATE, k]
            ratio = memo[M_RATIO, k]
            ln_ratio = memo[M_LOG_RATIO, k]
            valid = memo_e == e
            d0 = rate * dt
            ed0 = e + d0
            if heating:
                temp = temperature[k]
                tsm = memo[M_THERMAL, k]
                valid = valid & (memo[M_TEMPERATURE, k] == temp)
                thermal = 1.0 - tsm
                # (1 before the first heating, where the memo of T*^m is forgotten anyway)
                inv_base = 1.0 / (temp - t_room if temp > t_room else 1.0)
            else:
                thermal = 1.0
            outside = trial > (a + b * pe) * thermal
            # three divisions apart (1 / e, 1 / (e + d0), 1 / (T - T_room)): merged into one and
            # products the pass was 5-15 % slower (a longer chain of dependent operations)
            u = d0 / e
            w = d0 / ed0
            # one Newton step in x = (d - d0) / d0 from x = 0, where ln(d / (dt rate0)) is the
            # memo's: g(x) = sigma_tr - 3 mu d0 (1 + x) - Y, -dg/dx = 3 mu d0 + d0 dY/dd
            pw = pe * _power_series(cn, u)
            hard = a + b * pw
            rate_factor = 1.0 + c * lnr
            g = trial - three_mu * d0 - hard * rate_factor * thermal
            dh = b * n * pw * w  # d0 dH/dd
            x = g / (three_mu * d0 + (dh * rate_factor + hard * c) * thermal)
            d = d0 + d0 * x
            # d0^2 |Y''| at d0, |H''| R + 2 H' R' + H |R''| with R' = C / d, R'' = -C / d^2: the
            # residual at d is at most curvature x^2 (twice Taylor's remainder at d0: the margin
            # for the change of Y'' over |x| <= STEP_RANGE)
            curvature = (dh * bend * w * rate_factor + (2.0 * dh + hard) * c) * thermal
            # the memo at d: (e + d)^n = (e + d0)^n (1 + x w)^n and ln(d / d0) = ln(1 + x)
            z = x * w
            pw = pw * (1.0 + n * z * (1.0 + 0.5 * (n - 1.0) * z * (1.0 + (n - 2.0) * (1.0 / 3.0) * z)))
            l1 = x * (1.0 - x * (0.5 - x * (1.0 / 3.0 - 0.25 * x)))
            lr = lnr + l1
            accept = (valid & outside & (u >= 0.0) & (u <= SERIES_RANGE) & (abs(x) <= STEP_RANGE) & (lnr > 0.0)
                      & (lr > 0.0) & (curvature * x * x <= NEWTON_TOLERANCE * trial))
            y_new = trial - three_mu * d
            scale = y_new / trial
            q[S11, k] = p + scale * d11 if accept else s11
            q[S22, k] = p + scale * d22 if accept else s22
            q[S33, k] = p + scale * d33 if accept else s33
            q[S12, k] = scale * s12 if accept else s12
            e_new = e + d
            eps_p[k] = e_new if accept else e
            memo[M_EPS, k] = e_new if accept else memo_e
            memo[M_POWER, k] = pw if accept else pe
            # the next step's rate predicted: this step's, d / dt, times its ratio to the last
            ratio_new = ratio + ratio * x
            ln_ratio_new = ln_ratio + l1
            memo[M_RATE, k] = (rate + rate * x) * ratio_new if accept else rate
            memo[M_LOG_RATE, k] = lr + ln_ratio_new if accept else lnr
            memo[M_RATIO, k] = ratio_new if accept else ratio
            memo[M_LOG_RATIO, k] = ln_ratio_new if accept else ln_ratio
            if heating:
                warming = heat * y_new * d
                temp_new = temp + warming
                # (T_new - T_room)^m = (T - T_room)^m (1 + dT / (T - T_room))^m; a factor outside
                # the series' range (the first heating, T* reaching 1) forgets the memo
                rise = warming * inv_base
                tsm_new = tsm * _power_series(cm, rise)
                fits = (temp > t_room) & (rise <= SERIES_RANGE) & (tsm_new < 1.0)
                temperature[k] = temp_new if accept else temp
                memo[M_THERMAL, k] = tsm_new if accept else tsm
                memo[M_TEMPERATURE, k] = (temp_new if fits else np.nan) if accept else memo[M_TEMPERATURE, k]
            yielding[k] = yielding[k] | accept
            defer = (not valid) | (outside & (not accept))
            deferred[k] = defer
            n_deferred += defer
            work += y_new * d if accept else 0.0
        return work, n_deferred

    @njit(cache=True, nogil=True, error_model="numpy", fastmath={"reassoc", "contract"})
    def _two_step_pass(q, k0, k1, mu, law, eps_p, yielding, temperature, memo, deferred, dt):
        """The second tier branch-free over cells ``k0 .. k1 - 1`` (it vectorises), for the
        deferred cells with a valid memo (outside the yield surface, by the first tier's flags):
        returns the plastic work (J/m^3 summed) of the cells it accepts (their flag cleared) and
        the number still deferred (flag 2: the second tier tried)."""
        a, b, n, c = law[0], law[1], law[2], law[3]
        t_room, heat = law[6], law[8]
        cn = _binomial_coefficients(n)
        cm = _binomial_coefficients(law[5])
        three_mu = 3.0 * mu
        work = 0.0
        n_deferred = 0
        if k0 < 0:  # k >= 0 for LLVM: no negative-index wraparound, the loop vectorises
            return work, n_deferred
        for j in range(k1 - k0):
            k = k0 + j
            s11 = q[S11, k]
            s22 = q[S22, k]
            s33 = q[S33, k]
            s12 = q[S12, k]
            p = (s11 + s22 + s33) * (1.0 / 3.0)
            d11 = s11 - p
            d22 = s22 - p
            d33 = s33 - p
            trial = np.sqrt(1.5 * (d11 * d11 + d22 * d22 + d33 * d33 + 2.0 * s12 * s12))
            e = eps_p[k]
            flag = deferred[k]
            memo_e = memo[M_EPS, k]
            pe = memo[M_POWER, k]
            rate = memo[M_RATE, k]
            lnr = memo[M_LOG_RATE, k]
            ratio = memo[M_RATIO, k]
            ln_ratio = memo[M_LOG_RATIO, k]
            active = (flag == 1) & (memo_e == e)
            if heating:
                temp = temperature[k]
                tsm = memo[M_THERMAL, k]
                memo_temp = memo[M_TEMPERATURE, k]
                active = active & (memo_temp == temp)
                thermal = 1.0 - tsm
                inv_base = 1.0 / (temp - t_room if temp > t_room else 1.0)
            else:
                thermal = 1.0
            d0 = rate * dt
            ok, d, pw, lr = _two_steps(a, b, n, c, cn, thermal, trial, three_mu, e, pe, lnr, d0)
            accept = active & ok
            y_new = trial - three_mu * d
            scale = y_new / trial
            q[S11, k] = p + scale * d11 if accept else s11
            q[S22, k] = p + scale * d22 if accept else s22
            q[S33, k] = p + scale * d33 if accept else s33
            q[S12, k] = scale * s12 if accept else s12
            e_new = e + d
            eps_p[k] = e_new if accept else e
            memo[M_EPS, k] = e_new if accept else memo_e
            memo[M_POWER, k] = pw if accept else pe
            ratio_new = ratio * (d / d0)
            ln_ratio_new = ln_ratio + (lr - lnr)
            memo[M_RATE, k] = d / dt * ratio_new if accept else rate
            memo[M_LOG_RATE, k] = lr + ln_ratio_new if accept else lnr
            memo[M_RATIO, k] = ratio_new if accept else ratio
            memo[M_LOG_RATIO, k] = ln_ratio_new if accept else ln_ratio
            if heating:
                warming = heat * y_new * d
                temp_new = temp + warming
                rise = warming * inv_base
                tsm_new = tsm * _power_series(cm, rise)
                fits = (temp > t_room) & (rise <= SERIES_RANGE) & (tsm_new < 1.0)
                temperature[k] = temp_new if accept else temp
                memo[M_THERMAL, k] = tsm_new if accept else tsm
                memo[M_TEMPERATURE, k] = (temp_new if fits else np.nan) if accept else memo_temp
            yielding[k] = yielding[k] | accept
            still = (flag != 0) & (not accept)
            deferred[k] = 2 if still else 0
            n_deferred += still
            work += y_new * d if accept else 0.0
        return work, n_deferred

    @njit(cache=True, nogil=True, error_model="numpy")
    def _deferred_pass(q, k0, k1, mu, law, eps_p, yielding, temperature, memo, deferred, dt):
        """The second and third tiers for the deferred cells among ``k0 .. k1 - 1`` (clears their
        flag); returns their plastic work (J/m^3 summed)."""
        a, b, n, c = law[0], law[1], law[2], law[3]
        t_room, heat = law[6], law[8]
        cn = _binomial_coefficients(n)
        cm = _binomial_coefficients(law[5])
        three_mu = 3.0 * mu
        work = 0.0
        for k in range(k0, k1):
            flag = deferred[k]
            if not flag:
                continue
            deferred[k] = 0
            s11 = q[S11, k]
            s22 = q[S22, k]
            s33 = q[S33, k]
            s12 = q[S12, k]
            p = (s11 + s22 + s33) * (1.0 / 3.0)
            d11 = s11 - p
            d22 = s22 - p
            d33 = s33 - p
            trial = np.sqrt(1.5 * (d11 * d11 + d22 * d22 + d33 * d33 + 2.0 * s12 * s12))
            e = eps_p[k]
            valid = memo[M_EPS, k] == e
            if heating:
                valid = valid and memo[M_TEMPERATURE, k] == temperature[k]
            if valid and flag == 1:
                # a valid memo is deferred only outside the yield surface (the first pass's flags);
                # flag 2: the vectorised second tier tried
                thermal = 1.0 - memo[M_THERMAL, k] if heating else 1.0
                lnr = memo[M_LOG_RATE, k]
                d0 = memo[M_RATE, k] * dt
                accept, d, pw, lr = _two_steps(a, b, n, c, cn, thermal, trial, three_mu, e, memo[M_POWER, k], lnr,
                                               d0)
                if accept:
                    y = trial - three_mu * d
                    scale = y / trial
                    q[S11, k] = p + scale * d11
                    q[S22, k] = p + scale * d22
                    q[S33, k] = p + scale * d33
                    q[S12, k] = scale * s12
                    eps_p[k] = e + d
                    yielding[k] = 1
                    work += y * d
                    ratio = memo[M_RATIO, k] * (d / d0)
                    ln_ratio = memo[M_LOG_RATIO, k] + (lr - lnr)
                    memo[M_EPS, k] = e + d
                    memo[M_POWER, k] = pw
                    memo[M_RATE, k] = d / dt * ratio
                    memo[M_LOG_RATE, k] = lr + ln_ratio
                    memo[M_RATIO, k] = ratio
                    memo[M_LOG_RATIO, k] = ln_ratio
                    if heating:
                        temp = temperature[k]
                        warming = heat * y * d
                        rise = warming / (temp - t_room) if temp > t_room else np.inf
                        tsm_new = memo[M_THERMAL, k] * _power_series(cm, rise)
                        temperature[k] = temp + warming
                        fits = rise <= SERIES_RANGE and tsm_new < 1.0
                        memo[M_THERMAL, k] = tsm_new if fits else 1.0 - _thermal_factor(law, temp + warming)
                        memo[M_TEMPERATURE, k] = temp + warming
                    continue
            # the reference return of this cell (hardening._return_cells), taking the memo afresh
            thermal = _thermal_factor(law, temperature[k]) if heating else 1.0
            pe = e ** n
            memo[M_EPS, k] = e
            memo[M_POWER, k] = pe
            if heating:
                memo[M_TEMPERATURE, k] = temperature[k]
                memo[M_THERMAL, k] = 1.0 - thermal
            if trial <= (a + b * pe) * thermal:
                continue
            d = _newton_from_guess(law, thermal, e, pe, trial, three_mu, dt, memo[M_RATE, k] * dt)
            if d < 0.0:
                d = _jc_return(law, thermal, e, pe, trial, three_mu, dt)
            y = trial - three_mu * d
            scale = y / trial
            q[S11, k] = p + scale * d11
            q[S22, k] = p + scale * d22
            q[S33, k] = p + scale * d33
            q[S12, k] = scale * s12
            eps_p[k] = e + d
            yielding[k] = 1
            work += y * d
            memo[M_EPS, k] = e + d
            memo[M_POWER, k] = (e + d) ** n
            memo[M_RATE, k] = d / dt
            memo[M_LOG_RATE, k] = np.log(d / (dt * law[4]))
            memo[M_RATIO, k] = 1.0  # no last rate to extrapolate from: the next step starts here
            memo[M_LOG_RATIO, k] = 0.0
            if heating:
                temperature[k] += heat * y * d
                memo[M_TEMPERATURE, k] = temperature[k]
                memo[M_THERMAL, k] = 1.0 - _thermal_factor(law, temperature[k])
        return work

    @njit(cache=True, nogil=True, error_model="numpy")
    def return_johnson_cook(q, k0, k1, mu, law, eps_p, yielding, temperature, memo, deferred, cell_volume, dt):
        work, n_deferred = _series_pass(q, k0, k1, mu, law, eps_p, yielding, temperature, memo, deferred, dt)
        if n_deferred * VECTOR_SECOND_TIER > k1 - k0:
            more, n_deferred = _two_step_pass(q, k0, k1, mu, law, eps_p, yielding, temperature, memo, deferred, dt)
            work += more
        if n_deferred > 0:
            work += _deferred_pass(q, k0, k1, mu, law, eps_p, yielding, temperature, memo, deferred, dt)
        return work * cell_volume

    return _series_pass, _deferred_pass, return_johnson_cook, _two_step_pass


#: heating -> (the first tier, the second and third tiers cell by cell, the whole return, the second
#: tier vectorised)
_VARIANTS = {False: _variant(False), True: _variant(True)}


def series_kernel(heating: bool):
    """The Johnson–Cook return with the memo, called as ``kernel(q, k0, k1, mu, law, eps_p,
    yielding, temperature, memo, deferred, cell_volume, dt)`` on cells ``k0 .. k1 - 1``, in place:
    the arguments of :func:`.hardening.return_kernel` (no ``table``) and ``memo`` ((MEMO_ROWS,
    n_cells), :func:`new_memo`), ``deferred`` (n_cells,) int8 zeros (scratch). Returns the plastic
    work (J, per unit depth/area)."""
    return _VARIANTS[bool(heating)][2]
