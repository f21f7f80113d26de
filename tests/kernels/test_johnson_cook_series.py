"""The Johnson–Cook return with each cell's memo (the one a run uses) against the reference return
and an independent evaluation of the flow curve, over many steps of steady straining: the
equation ``sigma_tr - 3 mu d = Y(eps_p + d, d / dt, T)`` holds after every step to the Newton
tolerance, the polynomial tiers take most cell-steps (so that they are what is checked), and
the states stay those of the reference return to the tolerance the two solves allow; over a
sweep of states the first tier's accepted returns meet the tolerance."""

from __future__ import annotations

import numpy as np
import pytest

from simcontact.kernels import johnson_cook_series as series
from simcontact.kernels.hardening import JOHNSON_COOK, NEWTON_TOLERANCE, return_kernel
from simcontact.state import NQ, S11, S12, S22, S33

MU = 46e9
DT = 1e-8
JC = np.array([90e6, 292e6, 0.31, 0.025, 1.0, 1.09, 294.0, 1356.0, 0.9 / (8960 * 383)])
STEPS = 150


def _equivalent(q):
    p = (q[S11] + q[S22] + q[S33]) / 3
    return np.sqrt(1.5 * ((q[S11] - p) ** 2 + (q[S22] - p) ** 2 + (q[S33] - p) ** 2 + 2 * q[S12] ** 2)), p


def _jc_flow(e, d, temp):
    a, b, n, c, rate0, m, t_room, t_melt = JC[:8]
    ts = np.clip((temp - t_room) / (t_melt - t_room), 0.0, 1.0)
    r = np.maximum(d / (DT * rate0), 1.0)
    return (a + b * e ** n) * (1 + c * np.log(r)) * (1 - ts ** m)


def _strain(q, rates):
    """One step of deviatoric straining at ``rates`` (1/s): uniaxial-strain deviator with shear."""
    de = 2 * MU * rates * DT
    q[S11] += de * 2 / 3
    q[S22] -= de / 3
    q[S33] -= de / 3
    q[S12] += 0.3 * de


@pytest.mark.parametrize("vector_second_tier", [False, True])
@pytest.mark.parametrize("heating", [False, True])
def test_series_return_holds_the_flow_curve_over_many_steps(heating, vector_second_tier):
    """Cells strained steadily at 1e3 to 1e5 1/s (rates differing per cell, some below the
    reference rate's kink, some unloading half-way), with the second tier cell by cell or
    vectorised: every returned cell ends each step on the flow curve (the Newton tolerance 1e-12
    of sigma_tr plus round-off), cells inside are untouched, the first tier returns over 40 % of
    the cell-steps; after the run the stresses and
    plastic strains are those of the reference return to 1e-9 relative (each step the two roots
    differ by at most 2e-12 sigma_tr / 3 mu, the return does not amplify a difference: 150 steps
    give < 1e-9 of the stress)."""
    n = 400
    rng = np.random.default_rng(11)
    rates = 10 ** rng.uniform(3, 5, n)
    unload = rng.random(n) < 0.2
    q = np.zeros((NQ, n))
    q[S11] = q[S22] = q[S33] = -rng.uniform(0, 1e8, n)  # a pressure, unchanged by the return
    eps = rng.choice([0.0, 0.01, 0.1], n)
    temp = np.full(n, JC[6]) + rng.uniform(0, 300, n) * heating
    ref = [q.copy(), eps.copy(), temp.copy()]
    memo, deferred = series.new_memo(n), np.zeros(n, dtype=np.int8)
    first, second, kernel, two_steps = series._VARIANTS[heating]
    reference = return_kernel(JOHNSON_COOK, heating)
    series_steps = first_tier = 0
    for step in range(STEPS):
        if step == STEPS // 2:
            rates[unload] *= -1.0
        _strain(q, rates)
        _strain(ref[0], rates)
        q0, eps0, temp0 = q.copy(), eps.copy(), temp.copy()
        yielding = np.zeros(n, dtype=np.int8)
        work, n_deferred = first(q, 0, n, MU, JC, eps, yielding, temp, memo, deferred, DT)
        first_tier += np.count_nonzero(yielding)
        if vector_second_tier:
            more, n_deferred = two_steps(q, 0, n, MU, JC, eps, yielding, temp, memo, deferred, DT)
            work += more
        series_steps += n - n_deferred
        work += second(q, 0, n, MU, JC, eps, yielding, temp, memo, deferred, DT)
        assert not deferred.any()
        reference(ref[0], 0, n, MU, JC, np.zeros((3, 1)), ref[1], np.zeros(n, dtype=np.int8), ref[2], 1.0, DT)
        trial, p0 = _equivalent(q0)
        seq, p = _equivalent(q)
        out = yielding.astype(bool)
        # the increment from the stresses (eps - eps0 loses digits where d << eps), but eps itself
        # where eps0 = 0: there d^n makes the flow stress ill-conditioned in d (1e-4 Pa from
        # the stresses' round-off at d ~ 1e-11), and eps = 0 + d is exact
        d = np.where(eps0 == 0.0, eps - eps0, (trial - seq) / (3 * MU))
        assert np.array_equal(q[:, ~out], q0[:, ~out]) and np.array_equal(eps[~out], eps0[~out])
        assert np.all(trial[~out] <= _jc_flow(eps0[~out], 0.0, temp0[~out]))
        flow = _jc_flow(eps0 + d, d, temp0)
        assert np.all(np.abs(seq[out] - flow[out]) <= (NEWTON_TOLERANCE + 1e-13) * trial[out] + 1e-15 * flow[out])
        assert np.allclose(p, p0, rtol=1e-14, atol=1e-6)
        assert work == pytest.approx(np.sum(seq[out] * d[out]), rel=1e-12)
        if heating:
            assert np.allclose(temp - temp0, JC[8] * seq * d, rtol=1e-9, atol=1e-13 * temp0.max())
    # the tiers checked are the ones taken (measured: the first tier returns 47-50 % of the
    # cell-steps, the first tier and the cells inside 75 %, with the vectorised second tier 87 %)
    assert first_tier > 0.4 * n * STEPS
    assert series_steps > (0.8 if vector_second_tier else 0.6) * n * STEPS
    scale = np.abs(ref[0][[S11, S22, S33, S12]]).max()
    assert np.abs(q - ref[0]).max() <= 1e-9 * scale
    assert np.allclose(eps, ref[1], rtol=1e-9, atol=1e-15)
    assert np.allclose(temp, ref[2], rtol=1e-12)


def test_a_stale_memo_is_not_used():
    """A cell whose plastic strain or temperature changed behind the memo's back (a restart, a
    remap) is returned by the reference return and its memo taken afresh."""
    n = 8
    memo, deferred = series.new_memo(n), np.zeros(n, dtype=np.int8)
    first, _, kernel = series._VARIANTS[True][:3]
    q = np.zeros((NQ, n))
    eps, temp = np.full(n, 0.05), np.full(n, 400.0)
    kernel(q, 0, n, MU, JC, eps, np.zeros(n, np.int8), temp, memo, deferred, 1.0, DT)
    assert np.array_equal(memo[series.M_POWER], eps ** JC[2]) and np.array_equal(memo[series.M_EPS], eps)
    eps[:4] = 0.2
    temp[4:] = 500.0
    q[S11], q[S22] = 4e8, -4e8  # far outside: every cell returns
    _, n_deferred = first(q.copy(), 0, n, MU, JC, eps.copy(), np.zeros(n, np.int8), temp.copy(), memo.copy(),
                          deferred, DT)
    assert n_deferred == n


@pytest.mark.parametrize("heating", [False, True])
def test_first_tier_residual_over_a_sweep_of_states(heating):
    """The vectorised first tier (one Newton step from the predicted rate, accepted on Taylor's
    remainder bound) over a sweep of states — plastic strains 1e-3 to 1, rates 2 to 1e6 1/s,
    temperatures room to 0.9 of melting, the root 0 to 1e-2 of the increment away from the
    prediction, the predicted ratio of rates 0.9 to 1.1: every accepted cell ends on the flow
    curve to the Newton tolerance (1e-12 sigma_tr, plus 1e-13 for the round-off of the equivalent
    stress that the check recomputes), the memo it leaves is the power, rate and logarithm of the
    end state to round-off, and the bound is not idle: it accepts most roots within 1e-6 of the
    prediction (where d0 / eps_p is inside the power's series range) and no root beyond 1e-3."""
    n = 4000
    rng = np.random.default_rng(5)
    a, b, n_exp, c, rate0, m, t_room, t_melt = JC[:8]
    e = 10 ** rng.uniform(-3, 0, n)
    rate = 10 ** rng.uniform(np.log10(2.0), 6, n)  # the predicted rate, above rate0 = 1 1/s
    ratio = rng.uniform(0.9, 1.1, n)
    temp = t_room + heating * rng.uniform(1.0, 0.9 * (t_melt - t_room), n)
    x_root = rng.choice([-1, 1], n) * 10 ** rng.uniform(-9, -2, n)  # the root's offset from d0
    d0 = rate * DT
    d_root = d0 * (1 + x_root)
    trial = _jc_flow(e + d_root, d_root, temp) + 3 * MU * d_root
    q = np.zeros((NQ, n))
    q[S11], q[S22] = trial / np.sqrt(3), -trial / np.sqrt(3)  # pure shear in the plane: sigma_eq = trial
    memo, deferred = series.new_memo(n), np.zeros(n, dtype=np.int8)
    memo[series.M_EPS], memo[series.M_POWER] = e, e ** n_exp
    memo[series.M_RATE], memo[series.M_LOG_RATE] = rate, np.log(rate / rate0)
    memo[series.M_RATIO], memo[series.M_LOG_RATIO] = ratio, np.log(ratio)
    ts = (temp - t_room) / (t_melt - t_room)
    memo[series.M_TEMPERATURE], memo[series.M_THERMAL] = temp, ts ** m
    first = series._VARIANTS[heating][0]
    q0, eps, temp1, yielding = q.copy(), e.copy(), temp.copy(), np.zeros(n, dtype=np.int8)
    first(q, 0, n, MU, JC, eps, yielding, temp1, memo, deferred, DT)
    out = yielding.astype(bool)
    assert np.array_equal(out, deferred == 0)  # every cell is outside: accepted or deferred
    trial0, _ = _equivalent(q0)
    seq, _ = _equivalent(q)
    d = (trial0 - seq) / (3 * MU)
    flow = _jc_flow(e + d, d, temp)
    assert np.all(np.abs(seq[out] - flow[out]) <= (NEWTON_TOLERANCE + 1e-13) * trial0[out] + 1e-15 * flow[out])
    # the memo of the end state: power and logarithm to round-off (1e-14: a few ulps of the short
    # series about d0), the next rate the last one times its ratio to the one before
    rate1 = d / DT
    assert np.allclose(memo[series.M_POWER, out], (e[out] + d[out]) ** n_exp, rtol=1e-14, atol=0)
    ratio1 = ratio[out] * rate1[out] / rate[out]
    assert np.allclose(memo[series.M_RATIO, out], ratio1, rtol=1e-9)  # d from the stresses: ~1e-10
    assert np.allclose(memo[series.M_LOG_RATIO, out], np.log(ratio1), rtol=0, atol=1e-9)
    assert np.allclose(memo[series.M_LOG_RATE, out], np.log(memo[series.M_RATE, out] / rate0), rtol=0, atol=1e-14)
    near, far = (np.abs(x_root) <= 1e-6) & (d0 / e <= 0.9 * series.SERIES_RANGE), np.abs(x_root) >= 1e-3
    assert out[near].mean() > 0.9 and not out[far].any()
