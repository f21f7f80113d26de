"""Hertz contact of an elastic body with a rigid flat (docs/hertz-impact.md has the derivations).

- :func:`cylinder_static` — plane strain: a cylinder of radius ``R`` pressed by a force ``P`` per
  unit depth: half-width ``a = sqrt(4 P R / (pi E*))``, peak ``p0 = 2 P / (pi a)``;
- :func:`sphere_static` — a sphere pressed by a force ``P``: contact radius
  ``a = (3 P R / (4 E*))^(1/3)``, peak ``p0 = 3 P / (2 pi a^2)``, profile ``p0 sqrt(1 - r^2/a^2)``,
  approach ``a^2 / R``;
- :func:`sphere_impact` — a sphere of mass ``m`` striking the flat at ``v0``, quasi-static Hertz
  contact and rigid-body inertia, ``m x'' = -(4/3) E* sqrt(R) x^(3/2)``: maximum approach ``d_m``,
  contact time ``t_c``, peak force ``F_m`` and the whole history of approach and force.

``E*`` is the contact modulus of the body against a rigid flat, ``E / (1 - nu^2)``
(:func:`contact_modulus`). SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: ``t_c v0 / d_m``: twice the time (in units of ``d_m / v0``) the scaled approach ``xi`` takes from
#: 0 to 1 under ``xi' = sqrt(1 - xi^(5/2))``, i.e. ``2 int_0^1 (1 - u^(5/2))^(-1/2) du
#: = (4/5) B(2/5, 1/2) = (4/5) sqrt(pi) Gamma(2/5) / Gamma(9/10)`` = 2.9432 (Hertz's "2.94").
CONTACT_TIME_FACTOR = 0.8 * math.sqrt(math.pi) * math.gamma(0.4) / math.gamma(0.9)

# Gauss-Legendre nodes for the half-contact integral in the variable w = sqrt(1 - xi), whose
# integrand is smooth (see _half_time); 48 nodes reach ~1e-12 of CONTACT_TIME_FACTOR
_GL_X, _GL_W = np.polynomial.legendre.leggauss(48)


def contact_modulus(youngs_modulus: float, poissons_ratio: float) -> float:
    """``E* = E / (1 - nu^2)`` (Pa) of an elastic body against a rigid flat."""
    return youngs_modulus / (1.0 - poissons_ratio ** 2)


@dataclass(frozen=True)
class CylinderContact:
    half_width: float  # m, a = sqrt(4 P R / (pi E*))
    peak_pressure: float  # Pa, p0 = 2 P / (pi a)


def cylinder_static(force_per_depth: float, radius: float, e_star: float) -> CylinderContact:
    """Plane-strain Hertz contact of a cylinder (radius m) pressed by ``force_per_depth`` (N/m)."""
    a = math.sqrt(4.0 * force_per_depth * radius / (math.pi * e_star))
    return CylinderContact(a, 2.0 * force_per_depth / (math.pi * a))


@dataclass(frozen=True)
class SphereContact:
    radius: float  # m, contact radius a = (3 P R / (4 E*))^(1/3)
    peak_pressure: float  # Pa, p0 = 3 P / (2 pi a^2)
    approach: float  # m, delta = a^2 / R (the sphere's centre towards the flat)

    def pressure(self, r) -> np.ndarray:
        """Contact pressure (Pa) at distance ``r`` (m) from the axis: ``p0 sqrt(1 - r^2/a^2)``, 0 outside."""
        q = 1.0 - (np.asarray(r, float) / self.radius) ** 2
        return self.peak_pressure * np.sqrt(np.clip(q, 0.0, None))


def sphere_static(force: float, radius: float, e_star: float) -> SphereContact:
    """Hertz contact of a sphere (radius m) pressed on a rigid flat by ``force`` (N)."""
    a = (3.0 * force * radius / (4.0 * e_star)) ** (1.0 / 3.0)
    return SphereContact(a, 3.0 * force / (2.0 * math.pi * a * a), a * a / radius)


@dataclass(frozen=True)
class SphereImpact:
    """Hertz impact of a sphere on a rigid flat: the rebound is elastic (``-v0``), symmetric in time."""

    mass: float  # kg
    speed: float  # m/s, v0 (approach speed at first touch)
    stiffness: float  # N/m^(3/2), k = (4/3) E* sqrt(R): F = k x^(3/2)
    max_approach: float  # m, d_m = (15 m v0^2 / (16 E* sqrt(R)))^(2/5)
    contact_time: float  # s, t_c = CONTACT_TIME_FACTOR d_m / v0
    peak_force: float  # N, F_m = k d_m^(3/2)
    max_contact_radius: float  # m, sqrt(R d_m)
    peak_pressure: float  # Pa, 3 F_m / (2 pi R d_m)

    def approach(self, t) -> np.ndarray:
        """Approach ``x`` (m) of the centre of mass towards the flat at times ``t`` (s) after first
        touch; 0 before the touch and after the separation at ``t_c``."""
        return self.max_approach * _scaled_approach(np.asarray(t, float) * self.speed / self.max_approach)

    def force(self, t) -> np.ndarray:
        """Contact force (N) at times ``t`` (s) after first touch: ``k x^(3/2)``."""
        return self.peak_force * _scaled_approach(np.asarray(t, float) * self.speed / self.max_approach) ** 1.5


def sphere_impact(mass: float, speed: float, radius: float, e_star: float) -> SphereImpact:
    """Hertz impact of an elastic sphere (mass kg, radius m, ``E*`` Pa) on a rigid flat at ``speed`` (m/s > 0)."""
    k = 4.0 / 3.0 * e_star * math.sqrt(radius)
    d_m = (15.0 * mass * speed ** 2 / (16.0 * e_star * math.sqrt(radius))) ** 0.4
    f_m = k * d_m ** 1.5
    return SphereImpact(mass, speed, k, d_m, CONTACT_TIME_FACTOR * d_m / speed, f_m,
                        math.sqrt(radius * d_m), 3.0 * f_m / (2.0 * math.pi * radius * d_m))


def _g(w: np.ndarray) -> np.ndarray:
    """Integrand of the half-contact time in ``w = sqrt(1 - xi)``: ``2 w / sqrt(1 - (1 - w^2)^(5/2))``
    (smooth; its limit at ``w = 0`` is ``2 / sqrt(5/2)``)."""
    w = np.maximum(w, 1e-12)  # the limit 2/sqrt(5/2) to round-off below it
    with np.errstate(divide="ignore"):  # log1p(-1) = -inf at w = 1, where h = 1
        h = -np.expm1(2.5 * np.log1p(-np.minimum(w * w, 1.0)))  # 1 - (1 - w^2)^(5/2) without cancellation
    return 2.0 * w / np.sqrt(h)


def _half_time(w: np.ndarray) -> np.ndarray:
    """``G(w) = int_0^w g``: the scaled time from the maximum approach back to ``xi = 1 - w^2``."""
    nodes = 0.5 * w[..., None] * (1.0 + _GL_X)
    return 0.5 * w * (_g(nodes) * _GL_W).sum(axis=-1)


def _scaled_approach(tau: np.ndarray) -> np.ndarray:
    """``xi(tau)`` of ``xi'' = -(5/4) xi^(3/2)``, ``xi(0) = 0``, ``xi'(0) = 1`` (``tau = t v0/d_m``),
    0 outside the contact ``0 <= tau <= CONTACT_TIME_FACTOR``.

    The motion is symmetric about the maximum at ``T/2`` (``T = CONTACT_TIME_FACTOR``); the time
    left to it from ``xi = 1 - w^2`` is ``G(w)``, which Newton inverts (``G' = g`` lies in
    [1.26, 2]: a few iterations reach round-off).
    """
    half = 0.5 * CONTACT_TIME_FACTOR
    shape = np.shape(tau)
    tau = np.atleast_1d(tau)
    inside = (tau > 0.0) & (tau < CONTACT_TIME_FACTOR)
    target = np.where(inside, half - np.minimum(tau, CONTACT_TIME_FACTOR - tau), 0.0)  # G(w) wanted
    w = np.clip(target / 1.6, 0.0, 1.0)
    for _ in range(30):
        step = (_half_time(w) - target) / _g(w)
        w = np.clip(w - step, 0.0, 1.0)
        if np.all(np.abs(step) < 1e-14):
            break
    return np.where(inside, 1.0 - w * w, 0.0).reshape(shape)
