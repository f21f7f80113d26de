"""The Hertz solutions of simcontact.exact.hertz against independent oracles: scipy's quadrature
of the contact-time integral and of Boussinesq's surface displacement, scipy's ODE integration of
the impact."""

import math

import numpy as np
import pytest
from scipy.integrate import dblquad, quad, solve_ivp

from simcontact.exact.hertz import (CONTACT_TIME_FACTOR, contact_modulus, cylinder_static, sphere_impact,
                                    sphere_static)

E_STAR = contact_modulus(210.0e9, 0.3)
R = 0.010
MASS = 7850.0 * 4.0 / 3.0 * math.pi * R ** 3


def test_contact_time_factor_is_the_integral():
    """t_c v0 / d_m = 2 int_0^1 (1 - u^(5/2))^(-1/2) du (Hertz's 2.94): the closed form through Gamma
    equals scipy's adaptive quadrature to 1e-12 (both are converged to round-off)."""
    # the (1 - u)^(-1/2) singularity at u = 1 taken by QUADPACK's algebraic weight (QAWS)
    integral, _ = quad(lambda u: math.sqrt((1.0 - u) / (1.0 - u ** 2.5)) if u < 1.0 else math.sqrt(0.4),
                       0.0, 1.0, weight="alg", wvar=(0.0, -0.5), epsabs=1e-15, epsrel=1e-14)
    assert CONTACT_TIME_FACTOR == pytest.approx(2.0 * integral, rel=1e-12)
    assert round(CONTACT_TIME_FACTOR, 2) == 2.94


@pytest.mark.parametrize("speed", [0.1, 1.0, 10.0])
def test_sphere_impact_against_ode_integration(speed):
    """Hertz impact of a sphere on a rigid flat: contact time, peak force, the force history and the
    rebound velocity equal those of scipy's integration of m x'' = -(4/3) E* sqrt(R) x^(3/2)
    (DOP853 at rtol 1e-12: the histories agree to 1e-8 of F_m, the times to 1e-9 of t_c)."""
    ex = sphere_impact(MASS, speed, R, E_STAR)
    k = 4.0 / 3.0 * E_STAR * math.sqrt(R)

    def rhs(t, y):
        return [y[1], -k / MASS * max(y[0], 0.0) ** 1.5]

    def separation(t, y):
        return y[0] if t > 0 else 1.0
    separation.terminal, separation.direction = True, -1
    sol = solve_ivp(rhs, [0.0, 10.0 * ex.contact_time], [0.0, speed], method="DOP853", rtol=1e-12,
                    atol=1e-14 * ex.max_approach, events=separation, dense_output=True)
    t_sep = sol.t_events[0][0]
    assert t_sep == pytest.approx(ex.contact_time, rel=1e-9)
    assert sol.y_events[0][0][1] == pytest.approx(-speed, rel=1e-9)  # elastic: rebound at -v0
    t = np.linspace(0.0, t_sep, 2001)
    x = np.maximum(sol.sol(t)[0], 0.0)
    assert np.max(np.abs(ex.approach(t) - x)) < 1e-8 * ex.max_approach
    assert np.max(np.abs(ex.force(t) - k * x ** 1.5)) < 1e-8 * ex.peak_force
    assert np.max(k * x ** 1.5) == pytest.approx(ex.peak_force, rel=1e-8)
    # outside the contact: no force
    assert np.all(ex.force(np.array([-1e-6, 1.01 * ex.contact_time])) == 0.0)


def test_sphere_impact_closed_forms():
    """d_m from the energy balance (2/5) k d_m^(5/2) = m v0^2 / 2, F_m = k d_m^(3/2), the
    largest contact radius sqrt(R d_m) and its peak pressure 3 F_m / (2 pi a^2), to round-off."""
    ex = sphere_impact(MASS, 2.0, R, E_STAR)
    k = 4.0 / 3.0 * E_STAR * math.sqrt(R)
    assert 0.4 * k * ex.max_approach ** 2.5 == pytest.approx(0.5 * MASS * 2.0 ** 2, rel=1e-13)
    st = sphere_static(ex.peak_force, R, E_STAR)
    assert st.radius == pytest.approx(ex.max_contact_radius, rel=1e-13)
    assert st.peak_pressure == pytest.approx(ex.peak_pressure, rel=1e-13)
    assert st.approach == pytest.approx(ex.max_approach, rel=1e-13)


def test_sphere_static_pressure_carries_the_load():
    """The Hertz pressure p0 sqrt(1 - r^2/a^2) integrated over the contact disc is P (quadrature
    to 1e-10)."""
    P = 1.5e3
    st = sphere_static(P, R, E_STAR)
    carried, _ = quad(lambda r: 2.0 * math.pi * r * st.pressure(r), 0.0, st.radius, epsrel=1e-12)
    assert carried == pytest.approx(P, rel=1e-10)
    assert st.pressure(0.0) == pytest.approx(st.peak_pressure, rel=1e-15)
    assert st.pressure(1.01 * st.radius) == 0.0


def test_sphere_static_displacement_fits_the_sphere():
    """The Hertz pressure pressed on an elastic half-space (Boussinesq: u(x) = 1/(pi E*) int p(s)/|x - s| dA,
    integrated by scipy in polar coordinates about x) displaces the surface by delta - r^2/(2R)
    across the contact, delta = a^2/R: the sphere's profile touches the flat everywhere inside a
    (quadrature to 1e-7 relative)."""
    P = 1.5e3
    st = sphere_static(P, R, E_STAR)
    a = st.radius
    for r in (0.0, 0.6 * a, 0.95 * a):
        def p(rho, theta):
            x, y = r + rho * math.cos(theta), rho * math.sin(theta)
            return float(st.pressure(math.hypot(x, y)))

        def rho_max(theta):  # where the ray from (r, 0) leaves the contact disc
            return -r * math.cos(theta) + math.sqrt(a * a - (r * math.sin(theta)) ** 2)
        u, _ = dblquad(p, 0.0, 2.0 * math.pi, 0.0, rho_max, epsabs=0.0, epsrel=1e-9)
        u /= math.pi * E_STAR
        assert u == pytest.approx(st.approach - r * r / (2.0 * R), rel=1e-7)


def test_cylinder_static_pressure_carries_the_load():
    """Plane strain: p0 sqrt(1 - x^2/a^2) over the half-width a carries P per unit depth, and
    a = sqrt(4 P R / (pi E*)) (quadrature to 1e-10)."""
    P = 2.0e5
    c = cylinder_static(P, R, E_STAR)
    carried, _ = quad(lambda x: c.peak_pressure * math.sqrt(1.0 - (x / c.half_width) ** 2),
                      -c.half_width, c.half_width, epsrel=1e-12)
    assert carried == pytest.approx(P, rel=1e-10)
    assert c.half_width ** 2 == pytest.approx(4.0 * P * R / (math.pi * E_STAR), rel=1e-14)
