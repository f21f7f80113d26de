"""Stress correction of hardening von Mises materials: radial return to a flow stress that grows
with the equivalent plastic strain (and, for Johnson–Cook, with the strain rate, and falls with
the temperature).

The return is the backward-Euler one of the ideally plastic kernel (:mod:`.plastic`), with the
flow stress taken at the end of the step: with ``sigma_tr = sqrt(3/2) |dev s_trial|`` the trial
equivalent stress and ``d`` the increment of the equivalent plastic strain ``eps_p``, the return
solves the scalar equation::

    g(d) = sigma_tr - 3 mu d - Y(eps_p + d, d / dt, T) = 0,       dev s = (1 - 3 mu d / sigma_tr) dev s_trial

The equivalent stress after the return is ``sigma_tr - 3 mu d = Y``, the plastic work of the
cell ``Y d`` (J/m^3) and ``eps_p`` the same measure as the ideally plastic kernel's
(``sqrt(2/3) |d eps_plastic|`` summed). Each model is a compiled variant (:func:`return_kernel`):

- linear hardening ``Y = Y0 + H eps_p``: ``d = (sigma_tr - Y0 - H eps_p) / (3 mu + H)``, exact,
  branch-free so that it vectorises (:func:`_linear_cells`);
- tabulated, piecewise linear (constant beyond its last point): the same formula on each segment,
  moving to the next segment while the root lies beyond the current one; exact;
- Johnson–Cook ``Y = (A + B eps_p^n)(1 + C ln(max(rate / rate0, 1)))(1 - T*^m)``, rate = d / dt:
  Newton's method on ``g`` kept inside the bracket ``[0, sigma_tr / (3 mu)]`` (``g`` > 0 at 0,
  <= 0 at the top; a step leaving the bracket is a bisection), stopped at
  ``|g| <= NEWTON_TOLERANCE * sigma_tr`` or at a bracket narrower than ``1e-15`` of the
  increment. A run takes this return only for the cells that the polynomial tiers of
  :mod:`.johnson_cook_series` defer (their first steps of flow, a rate below rate0, a rate that
  changed by more than 5 % a step). The power ``eps_p^n`` is taken once per cell (a binomial series
  about it inside the iteration, :data:`SERIES_RATIO`).
  The temperature is that of the step's start (explicit in T); with heating the cell then warms
  by ``beta Y d / (rho c_p)``.

Cells whose trial stress lies inside the yield surface keep their stresses bit for bit.
"""

import numpy as np
from numba import njit

from ..state import S11, S12, S22, S33

LINEAR, TABLE, JOHNSON_COOK = 1, 2, 3
MODEL_CODES = {"linear hardening": LINEAR, "tabulated flow curve": TABLE, "Johnson–Cook": JOHNSON_COOK}
#: Newton's stopping residual |g| relative to the trial equivalent stress (round-off in g is ~1e-16).
NEWTON_TOLERANCE = 1e-12
#: Newton iterations at most (each failed Newton step halves the bracket: 60 halvings reach round-off).
NEWTON_MAX_ITERATIONS = 60


@njit(cache=True, inline="always", error_model="numpy")
def _table_segment(table, e):
    """Index ``i`` of the segment ``[table[0, i], table[0, i + 1])`` holding ``e``; the last point's
    index beyond the table (where the flow stress stays constant, ``table[2, last] = 0``)."""
    n = table.shape[1]
    i = 0
    while i < n - 1 and e >= table[0, i + 1]:
        i += 1
    return i


@njit(cache=True, inline="always", error_model="numpy")
def _table_return(table, e, trial, three_mu):
    """Exact return on the piecewise-linear flow curve ``table = (eps_p, stress, slope)``:
    the increment ``d`` of eps_p (trial equivalent stress ``trial`` above the flow stress)."""
    n = table.shape[1]
    i = _table_segment(table, e)
    while True:
        slope = table[2, i]
        d = (trial - table[1, i] - slope * (e - table[0, i])) / (three_mu + slope)
        if i == n - 1 or e + d <= table[0, i + 1]:
            return d
        i += 1


#: Below this ratio d / eps_p the hardening term's power is a binomial series about eps_p^n (its
#: first left-out term, ~0.03 (d / eps_p)^4, is below round-off): one power per cell, not one per
#: Newton iteration.
SERIES_RATIO = 1e-4


@njit(cache=True, inline="always", error_model="numpy")
def _jc_flow(law, thermal, e, pe, d, dt):
    """Johnson–Cook flow stress at ``eps_p = e + d``, rate ``d / dt`` (Pa), and its derivative in
    ``d`` (Pa). ``law = (A, B, n, C, rate0, ...)``; ``thermal = 1 - T*^m``; ``pe = e^n``."""
    a, b, n, c, rate0 = law[0], law[1], law[2], law[3], law[4]
    ep = e + d
    if d < SERIES_RATIO * e:
        x = d / e
        pw = pe * (1.0 + n * x * (1.0 + 0.5 * (n - 1.0) * x * (1.0 + (n - 2.0) / 3.0 * x)))
        dpw = pe * n / e * (1.0 + (n - 1.0) * x * (1.0 + 0.5 * (n - 2.0) * x))
        hard = a + b * pw
        dhard = b * dpw
    elif ep > 0.0:
        pw = ep ** n
        hard = a + b * pw
        dhard = b * n * pw / ep
    else:
        hard = a
        dhard = np.inf if n < 1.0 else b
    r = d / (dt * rate0)
    if r > 1.0:
        rate = 1.0 + c * np.log(r)
        drate = c / d
    else:
        rate = 1.0
        drate = 0.0
    return hard * rate * thermal, (dhard * rate + hard * drate) * thermal


@njit(cache=True, inline="always", error_model="numpy")
def _jc_return(law, thermal, e, pe, trial, three_mu, dt):
    """Safeguarded Newton for the Johnson–Cook increment ``d`` (module docstring). The rate
    factor has a kink where the plastic rate reaches rate0, ``d = rate0 dt``: the bracket is
    first cut there, so that Newton works on a smooth piece (3-4 iterations instead of ~14 when
    the kink lies in the bracket). Every step's residual is checked: near ``eps_p = 0`` the
    power ``d^n`` bends ``g`` so much that a step from ``|g| ~ 1e-7 sigma_tr`` can still miss
    :data:`NEWTON_TOLERANCE` (measured 4e-12 at d ~ 5e-11), so no last step goes unchecked."""
    lo = 0.0
    hi = trial / three_mu
    kink = law[4] * dt
    y_lo = -1.0
    if kink < hi:
        y, dy = _jc_flow(law, thermal, e, pe, kink, dt)
        if trial - three_mu * kink - y > 0.0:
            lo = kink
            y_lo = y
        else:
            hi = kink
    if y_lo < 0.0:
        y_lo = _jc_flow(law, thermal, e, pe, lo, dt)[0]
    # two upper ends of the root, each leaving out a term that lowers g: the elastic one
    # without the rise of Y, and (on the rate piece) the rate one without 3 mu d and hardening
    d = lo + (trial - three_mu * lo - y_lo) / three_mu
    if lo > 0.0 and law[3] > 0.0:
        d = min(d, kink * np.exp(min((trial / y_lo - 1.0) / law[3], 700.0)))
    if not lo < d < hi:
        d = 0.5 * (lo + hi)
    for _ in range(NEWTON_MAX_ITERATIONS):
        y, dy = _jc_flow(law, thermal, e, pe, d, dt)
        g = trial - three_mu * d - y
        if abs(g) <= NEWTON_TOLERANCE * trial:
            break
        if g > 0.0:
            lo = d
        else:
            hi = d
        step = d + g / (three_mu + dy)  # g' = -(3 mu + dY/dd)
        if hi - lo <= 1e-15 * hi:
            break
        d = step if lo < step < hi else 0.5 * (lo + hi)
    return d


@njit(cache=True, inline="always", error_model="numpy")
def _thermal_factor(law, temperature):
    """``1 - T*^m`` with ``T* = (T - T_room) / (T_melt - T_room)`` clipped to [0, 1]."""
    m, t_room, t_melt = law[5], law[6], law[7]
    ts = (temperature - t_room) / (t_melt - t_room)
    if ts <= 0.0:
        return 1.0
    if ts >= 1.0:
        return 0.0
    return 1.0 - ts ** m


@njit(cache=True, inline="always", error_model="numpy")
def _return_cells(model, heating, q, k0, k1, mu, law, table, eps_p, yielding, temperature, cell_volume, dt):
    three_mu = 3.0 * mu
    work = 0.0
    for k in range(k0, k1):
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
        if model == LINEAR:
            if trial <= law[0] + law[1] * e:
                continue
            d = (trial - law[0] - law[1] * e) / (three_mu + law[1])
        elif model == TABLE:
            i = _table_segment(table, e)
            if trial <= table[1, i] + table[2, i] * (e - table[0, i]):
                continue
            d = _table_return(table, e, trial, three_mu)
        else:
            thermal = _thermal_factor(law, temperature[k]) if heating else 1.0
            if trial <= law[0] * thermal:  # below A (1 - T*^m): inside whatever eps_p (no power)
                continue
            pe = e ** law[2]
            if trial <= (law[0] + law[1] * pe) * thermal:
                continue
            d = _jc_return(law, thermal, e, pe, trial, three_mu, dt)
        y = trial - three_mu * d  # the flow stress reached
        scale = y / trial
        q[S11, k] = p + scale * d11
        q[S22, k] = p + scale * d22
        q[S33, k] = p + scale * d33
        q[S12, k] = scale * s12
        eps_p[k] = e + d
        yielding[k] = 1
        work += y * d
        if heating:
            temperature[k] += law[8] * y * d
    return work * cell_volume


@njit(cache=True, nogil=True, error_model="numpy", fastmath={"reassoc"})
def _linear_cells(q, k0, k1, mu, law, eps_p, yielding, cell_volume):
    """The linear-hardening return of cells ``k0 .. k1 - 1``, branch-free (every value computed,
    the new one stored where the cell yields, the old one elsewhere) so that the loop
    vectorises, as the ideally plastic kernel's. Returns the plastic work (J)."""
    y0, h = law[0], law[1]
    three_mu = 3.0 * mu
    inv = 1.0 / (three_mu + h)
    work = 0.0
    if k0 < 0:  # tells LLVM that k >= 0: no negative-index wraparound, the loop vectorises
        return work
    for m in range(k1 - k0):
        k = k0 + m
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
        y = y0 + h * e
        outside = trial > y
        d = (trial - y) * inv
        y_new = trial - three_mu * d
        scale = y_new / trial
        q[S11, k] = p + scale * d11 if outside else s11
        q[S22, k] = p + scale * d22 if outside else s22
        q[S33, k] = p + scale * d33 if outside else s33
        q[S12, k] = scale * s12 if outside else s12
        eps_p[k] = e + d if outside else e
        yielding[k] = yielding[k] | outside
        work += y_new * d if outside else 0.0
    return work * cell_volume


def _variant(model, heating):
    # a compiled entry point per model: numba folds the constants and prunes the other models
    @njit(cache=True, nogil=True, error_model="numpy")
    def return_hardening(q, k0, k1, mu, law, table, eps_p, yielding, temperature, cell_volume, dt):
        if model == LINEAR:
            return _linear_cells(q, k0, k1, mu, law, eps_p, yielding, cell_volume)
        return _return_cells(model, heating, q, k0, k1, mu, law, table, eps_p, yielding, temperature,
                             cell_volume, dt)

    return return_hardening


_VARIANTS = {(LINEAR, False): _variant(LINEAR, False), (TABLE, False): _variant(TABLE, False),
             (JOHNSON_COOK, False): _variant(JOHNSON_COOK, False), (JOHNSON_COOK, True): _variant(JOHNSON_COOK, True)}


def return_kernel(model: int, heating: bool):
    """The return of ``model`` (:data:`MODEL_CODES`), with or without heating (Johnson–Cook only),
    called as ``kernel(q, k0, k1, mu, law, table, eps_p, yielding, temperature, cell_volume, dt)``
    on cells ``k0 .. k1 - 1`` of ``q`` (NQ, n_cells), in place:

    - ``law``: float64 array; linear ``(Y0, H)`` Pa; Johnson–Cook ``(A, B, n, C, rate0, m, T_room,
      T_melt, beta / (rho c_p))`` (Pa, Pa, 1, 1, 1/s, 1, K, K, K m^3/J);
    - ``table``: (3, n_points) eps_p, flow stress (Pa) and the slope of each segment (Pa; 0 after
      the last point) for the tabulated model, any (3, 1) array otherwise;
    - ``eps_p``, ``yielding``: (n_cells,), incremented / set to 1 where a cell returns;
    - ``temperature``: (n_cells,) K, warmed with heating, unread otherwise;
    - ``cell_volume`` m^3 (per unit depth/area), ``dt`` s (the strain rate of Johnson–Cook).

    Returns the plastic work of the correction (J, per unit depth/area)."""
    return _VARIANTS[(model, bool(heating))]
