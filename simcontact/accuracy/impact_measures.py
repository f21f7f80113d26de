"""What an impact on a rigid die did, read from a run: contact time, peak force, rebound velocity
(coefficient of restitution) and the energy left in the body's vibration.

- the contact interval from the history of the contact's normal force: near first touch and
  separation a Hertz force goes as ``F ~ x^(3/2)`` with the approach ``x`` linear in time, so
  ``F^(2/3)`` is extrapolated linearly to zero from the two samples next to each end (one sample
  interval would otherwise be the error);
- the peak force: the largest sample;
- the rebound: the body's mass-weighted mean velocity at the run's last output time (weights
  ``rho A``, and ``rho A r`` for a body of revolution: the volume ``2 pi r A`` of each cell);
- the vibration: the body's kinetic plus strain energy at the end less the rigid-body part
  ``M V^2 / 2`` of its mean velocity ``V``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ContactInterval:
    start: float  # s, first touch (extrapolated)
    end: float  # s, separation (extrapolated)
    peak_force: float  # force units of the history, the largest sample
    peak_time: float  # s

    @property
    def duration(self) -> float:
        """Contact time (s)."""
        return self.end - self.start


class NoImpact(ValueError):
    """The history holds no complete contact (no force, or the run ends before separation)."""


def _zero_of_two(t0: float, f0: float, t1: float, f1: float) -> float:
    """Where the line through (t0, f0^(2/3)) and (t1, f1^(2/3)) reaches zero."""
    g0, g1 = f0 ** (2.0 / 3.0), f1 ** (2.0 / 3.0)
    if g0 == g1:
        return t0
    return t0 - g0 * (t1 - t0) / (g1 - g0)


def contact_interval(time: np.ndarray, force: np.ndarray) -> ContactInterval:
    """The first contact in a force history: ``force`` (> 0 pressing) sampled at ``time`` (s).

    The contact runs from the first sample with ``force > 0`` to the first zero after the peak of
    that stretch of positive samples; each end is extrapolated on ``F^(2/3)`` from its two nearest
    positive samples (the inner one a sample further in when the stretch is shorter than four).
    """
    t = np.asarray(time, float)
    f = np.asarray(force, float)
    on = np.flatnonzero(f > 0.0)
    if on.size == 0:
        raise NoImpact("the contact force is zero throughout the run")
    i0 = int(on[0])
    off = np.flatnonzero(f[i0:] <= 0.0)
    if off.size == 0:
        raise NoImpact(f"the body is still in contact at the end of the run (t = {t[-1]:.4g} s): "
                       "end_time must pass the separation")
    i1 = i0 + int(off[0]) - 1  # the last positive sample
    k = i0 + int(np.argmax(f[i0:i1 + 1]))
    if i1 - i0 < 3:
        raise NoImpact(f"the contact lasts {i1 - i0 + 1} history samples; record the history more often "
                       "(output.history_every_steps or output.history_interval)")
    start = _zero_of_two(t[i0], f[i0], t[i0 + 1], f[i0 + 1])
    end = _zero_of_two(t[i1], f[i1], t[i1 - 1], f[i1 - 1])
    # the extrapolation stays within the samples' gaps next to the ends
    start = min(max(start, t[i0 - 1] if i0 > 0 else -np.inf), t[i0])
    end = max(min(end, t[i1 + 1]), t[i1])
    return ContactInterval(float(start), float(end), float(f[k]), float(t[k]))


def mass_weights(density: float, area: np.ndarray, radius: np.ndarray | None) -> np.ndarray:
    """Each cell's mass, kg (per unit depth in plane strain, per radian about the axis for a
    body of revolution, ``radius`` its centroid's r): ``rho A`` or ``rho A r``."""
    w = density * np.asarray(area, float)
    return w if radius is None else w * np.asarray(radius, float)


@dataclass(frozen=True)
class Rebound:
    mass: float  # kg: per unit depth, or of the whole body of revolution
    velocity: tuple[float, float]  # m/s, mass-weighted mean (v1, v2); (0, v_z) for a body of revolution
    rigid_kinetic_energy: float  # J (per unit depth, or whole body), M |V|^2 / 2
    vibration_energy: float  # J, kinetic + strain - the rigid part


def rebound(weights: np.ndarray, v1: np.ndarray, v2: np.ndarray, kinetic_energy: float,
            strain_energy: float, whole_revolution: bool) -> Rebound:
    """The body's mean velocity and the energy it holds beyond its rigid motion.

    ``weights``: each cell's mass per unit depth or per radian (:func:`mass_weights`); the energies
    in the history's units (whole body of revolution: ``whole_revolution``, the mass times 2 pi).
    """
    w = np.asarray(weights, float).ravel()
    mass = float(w.sum())
    v = (float((w * np.asarray(v1).ravel()).sum()) / mass, float((w * np.asarray(v2).ravel()).sum()) / mass)
    if whole_revolution:
        # a body of revolution translates along its axis only: the mean of v_r is no rigid motion
        mass *= 2.0 * np.pi
        v = (0.0, v[1])
    rigid = 0.5 * mass * (v[0] ** 2 + v[1] ** 2)
    return Rebound(mass, v, rigid, kinetic_energy + strain_energy - rigid)


@dataclass(frozen=True)
class PressureDisc:
    radius: float  # m, a = sqrt(5/2 <r^2>): the radius of the Hertz disc with the same second moment
    peak_pressure: float  # Pa, the largest pressure of the points
    force: float  # N, 2 pi int p r dr over the points (trapezoid in r)


def pressure_disc(r: np.ndarray, pressure: np.ndarray) -> PressureDisc:
    """The contact disc of an axisymmetric pressure sampled at radii ``r`` (m, increasing from
    the axis), by moments: Hertz's ``p0 sqrt(1 - r^2/a^2)`` has the load-weighted mean square
    radius ``<r^2> = 2 a^2 / 5``, so ``a = sqrt(5 <r^2> / 2)``. The moments are integrals in r
    over the points by the trapezoid rule, with ``p = 0`` at the last point's far neighbour
    (a second moment smears less than the edge of ``p > 0``, which moves by whole points)."""
    r = np.asarray(r, float)
    p = np.clip(np.asarray(pressure, float), 0.0, None)
    if not np.any(p > 0.0):
        raise NoImpact("the contact carries no pressure")
    last = int(np.flatnonzero(p > 0.0)[-1])
    stop = min(last + 2, r.size)
    rr = np.concatenate([[0.0], r[:stop]])  # from the axis, where the pressure is that of the first point
    pp = np.concatenate([[p[0]], p[:stop]])
    load = np.trapezoid(pp * rr, rr)
    second = np.trapezoid(pp * rr ** 3, rr)
    return PressureDisc(float(np.sqrt(2.5 * second / load)), float(p.max()), float(2.0 * np.pi * load))
