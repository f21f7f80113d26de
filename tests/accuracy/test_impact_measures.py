"""The impact measures of a run (simcontact.accuracy.impact_measures) on histories whose answer is
known: Hertz's own force history, sampled as a run's history is, and bodies in rigid motion."""

import math

import numpy as np
import pytest

from simcontact.accuracy.impact_measures import NoImpact, contact_interval, mass_weights, pressure_disc, rebound
from simcontact.exact.hertz import contact_modulus, sphere_impact, sphere_static

R = 0.010
EX = sphere_impact(7850.0 * 4.0 / 3.0 * math.pi * R ** 3, 1.0, R, contact_modulus(210.0e9, 0.3))


# measured: start and duration off by 2.4e-4 and 2.8e-4 of t_c at 20 samples, 7.5e-8 and 8.9e-8 at
# 200 (the error falls as samples^-3.5: F^(2/3) is the approach, linear in time near both ends up
# to a t^(7/2) term); the bounds leave 3.5x and 10x of margin
@pytest.mark.parametrize("samples, tol", [(20, 1e-3), (200, 1e-6)])
def test_contact_interval_of_a_sampled_hertz_history(samples, tol):
    """Hertz's force history sampled `samples` times over the contact (the first sample 0.3 of an
    interval after the touch, force-free samples before and after): the F^(2/3) extrapolation finds
    the touch and the contact time to 1e-3 of t_c at 20 samples, where one sample interval would be
    5 %; the peak is the largest sample (within (pi/samples)^2 of F_m)."""
    dt = EX.contact_time / samples
    t = -3.3 * dt + dt * np.arange(samples + 8)
    got = contact_interval(t, EX.force(t))
    assert abs(got.start) < tol * EX.contact_time
    assert got.duration == pytest.approx(EX.contact_time, rel=tol)
    assert got.peak_force == pytest.approx(EX.peak_force, rel=(math.pi / samples) ** 2)
    assert got.peak_time == pytest.approx(0.5 * EX.contact_time, abs=dt)


def test_contact_interval_stops_at_the_first_separation():
    """A second touch after the separation is not part of the contact."""
    t = np.linspace(-0.1, 2.5, 600) * EX.contact_time
    f = EX.force(t) + EX.force(t - 1.5 * EX.contact_time)
    assert contact_interval(t, f).duration == pytest.approx(EX.contact_time, rel=1e-4)


def test_contact_interval_refuses_incomplete_histories():
    """No force, a contact still on at the end, or one seen in too few samples: NoImpact naming why."""
    t = np.linspace(0.0, 1.0, 50) * EX.contact_time
    with pytest.raises(NoImpact, match="zero throughout"):
        contact_interval(t, np.zeros_like(t))
    with pytest.raises(NoImpact, match="end_time must pass"):
        contact_interval(t[:30], EX.force(t[:30] + 1e-9))
    coarse = np.linspace(-0.5, 1.5, 5) * EX.contact_time
    with pytest.raises(NoImpact, match="history more often"):
        contact_interval(coarse, EX.force(coarse))


def test_rebound_of_rigid_motion_and_of_a_vibration():
    """A body of revolution in rigid axial motion: mean velocity, mass 2 pi sum(rho A r) and no
    vibration energy (round-off); a radial breathing mode on top adds its kinetic energy to the
    vibration and nothing to the mean (the mean of v_r is no rigid motion)."""
    rng = np.random.default_rng(1)
    area, r = rng.uniform(0.5, 1.5, 100) * 1e-8, rng.uniform(0.0, 0.01, 100)
    w = mass_weights(7850.0, area, r)
    mass = 2.0 * math.pi * w.sum()
    vz = np.full(100, 0.8)
    ke = 0.5 * mass * 0.64
    got = rebound(w, np.zeros(100), vz, ke, 0.0, whole_revolution=True)
    assert got.mass == pytest.approx(mass, rel=1e-14)
    assert got.velocity == (0.0, pytest.approx(0.8, rel=1e-14))
    assert abs(got.vibration_energy) < 1e-12 * ke
    vr = 0.05 * r / 0.01
    ke_r = 0.5 * 2.0 * math.pi * float((w * vr ** 2).sum())
    got = rebound(w, vr, vz, ke + ke_r, 0.0, whole_revolution=True)
    assert got.velocity[0] == 0.0
    assert got.vibration_energy == pytest.approx(ke_r, rel=1e-10)
    # plane strain: per unit depth, both components are rigid motion
    got = rebound(mass_weights(7850.0, area, None), np.full(100, 0.6), vz, 0.5 * 7850.0 * area.sum(), 0.0,
                  whole_revolution=False)
    assert got.velocity == (pytest.approx(0.6, rel=1e-14), pytest.approx(0.8, rel=1e-14))
    assert abs(got.vibration_energy) < 1e-12 * got.rigid_kinetic_energy


@pytest.mark.parametrize("offset", [0.5, 0.2])
def test_pressure_disc_of_a_sampled_hertz_profile(offset):
    """Hertz's static pressure sampled at 20 points across the contact radius (the first `offset`
    of a spacing off the axis): the second moment gives a within 0.5 % (measured +0.23 % / -0.25 %:
    the trapezoid rule on the square-root edge, falling as n^-1.5), the peak is the first point's
    (p0 sqrt(1 - (offset/20)^2), to round-off), and the force 2 pi int p r dr within 1 %
    (measured +0.22 % / -0.43 %)."""
    st = sphere_static(2.0e4, R, contact_modulus(210.0e9, 0.3))
    h = st.radius / 20
    r = h * (np.arange(60) + offset)
    got = pressure_disc(r, st.pressure(r))
    assert got.radius == pytest.approx(st.radius, rel=5e-3)
    assert got.peak_pressure / st.peak_pressure == pytest.approx(math.sqrt(1.0 - (offset / 20) ** 2), rel=1e-12)
    assert got.force == pytest.approx(2.0e4, rel=1e-2)
    with pytest.raises(NoImpact, match="no pressure"):
        pressure_disc(r, np.zeros_like(r))
