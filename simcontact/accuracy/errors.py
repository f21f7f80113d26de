"""Error of a finished run against the exact solution its scenario names (``exact_solution``).

Each function takes the scenario and the run's DataTree and returns a relative error (1):

- ``layer``: mean normal velocity of the layer after rebound, error relative to ``vn0``
  (the metric of docs/verification.md), and the tangential one;
- ``bars``: two equal bars: velocities exchanged after separation, error relative to ``|va - vb|``;
- ``plane_wave``: relative L1 error of the velocity field against the translated wave;
- ``hertz``: contact half-width (second moment of the pressure) and peak pressure against
  Hertz for the force the contact carries; the larger of the two errors;
- ``hertz_impact``: an elastic sphere (a half-disk on the axis of an axisymmetric scene) striking a
  rigid flat: contact time and peak force against Hertz's impact (:func:`simcontact.exact.hertz.sphere_impact`);
  the larger of the two errors, with the coefficient of restitution and the share of the impact
  energy left in vibration (:mod:`simcontact.accuracy.impact_measures`).
"""

from __future__ import annotations

import numpy as np

from ..exact.hertz import contact_modulus, cylinder_static, sphere_impact
from ..exact.layer import layer_rebound
from ..exact.plane_wave import plane_wave_state
from ..scenario.mapped import HalfDisk
from ..scenario.models import CircleDie, HalfPlaneDie, Layer, Scenario
from .impact_measures import NoImpact, contact_interval, mass_weights, rebound


class NoExactSolution(ValueError):
    """The scenario does not fit the exact solution it names."""


def layer_error(s: Scenario, tree) -> dict[str, float]:
    if len(s.bodies) != 1 or len(s.contacts) != 1:
        raise NoExactSolution("exact_solution = 'layer' needs one layer and one die contact")
    (bname, body), c = next(iter(s.bodies.items())), next(iter(s.contacts.values()))
    if not isinstance(body, Layer) or c.die is None:
        raise NoExactSolution("exact_solution = 'layer' needs a layer against a plane die")
    m = s.materials[body.material]
    sign = 1.0 if c.side == "right" else -1.0
    vn0, vt0 = sign * body.initial_velocity[0], body.initial_velocity[1]
    if vn0 <= 0:
        raise NoExactSolution("the layer must move towards the die (normal velocity > 0)")
    ex = layer_rebound(m.density, m.c1, m.c2, body.thickness, vn0, vt0, c.friction)
    if s.end_time < 1.05 * ex.contact_time:
        raise NoExactSolution(f"end_time must pass the rebound at 2H/c1 = {ex.contact_time:.4g} s")
    b = tree[f"bodies/{bname}"].ds.isel(time=-1)
    vn = sign * float(b.v1.mean())
    vt = float(b.v2.mean())
    return {"error": abs(vn - ex.mean_normal_velocity_after) / vn0,
            "error_tangential": abs(vt - ex.mean_tangential_velocity_after) / vn0}


def bars_error(s: Scenario, tree) -> dict[str, float]:
    names = list(s.bodies)
    if len(names) != 2 or len(s.contacts) != 1:
        raise NoExactSolution("exact_solution = 'bars' needs two layers and one two-body contact")
    a, b = (s.bodies[n] for n in names)
    if not (isinstance(a, Layer) and isinstance(b, Layer)) or a.thickness != b.thickness or \
            s.materials[a.material] != s.materials[b.material]:
        raise NoExactSolution("exact_solution = 'bars' needs two equal bars (same material and length)")
    m = s.materials[a.material]
    if s.end_time < 1.05 * 2 * a.thickness / m.c1:
        raise NoExactSolution("end_time must pass the separation at 2L/c1")
    va, vb = a.initial_velocity[0], b.initial_velocity[0]
    fa = float(tree[f"bodies/{names[0]}"].ds.v1.isel(time=-1).mean())
    fb = float(tree[f"bodies/{names[1]}"].ds.v1.isel(time=-1).mean())
    return {"error": max(abs(fa - vb), abs(fb - va)) / abs(va - vb)}


def plane_wave_error(s: Scenario, tree) -> dict[str, float]:
    errs = []
    for name, body in s.bodies.items():
        if body.initial_wave is None:
            raise NoExactSolution(f"exact_solution = 'plane_wave' needs bodies.{name}.initial_wave")
        w = body.initial_wave
        m = s.materials[body.material]
        ds = tree[f"bodies/{name}"].ds.isel(time=-1)
        x = ds.x.values
        y = ds.y.values if "y" in ds.dims else np.zeros(1)
        X, Y = np.meshgrid(x, y)
        q = plane_wave_state(w.kind, w.direction, w.amplitude, w.wavelength, m.density, m.lam, m.mu, X, Y,
                             float(ds.time))
        v1 = ds.v1.values.reshape(X.shape) - body.initial_velocity[0]
        v2 = ds.v2.values.reshape(X.shape) - body.initial_velocity[1]
        errs.append((np.abs(v1 - q[0]).sum() + np.abs(v2 - q[1]).sum()) / (np.abs(q[0]).sum() + np.abs(q[1]).sum()))
    return {"error": float(max(errs))}


def hertz_error(s: Scenario, tree) -> dict[str, float]:
    if len(s.contacts) != 1:
        raise NoExactSolution("exact_solution = 'hertz' needs one contact with a circle die")
    cname, c = next(iter(s.contacts.items()))
    die = s.dies.get(c.die) if c.die else None
    if not isinstance(die, CircleDie):
        raise NoExactSolution("exact_solution = 'hertz' needs a circle die")
    m = s.materials[s.bodies[c.body].material]
    ds = tree[f"contacts/{cname}"].ds.isel(time=-1)
    p = ds.pressure.values
    x = ds.point_x.values if c.side in ("bottom", "top") else ds.point_y.values
    force = float(np.hypot(ds.force_x, ds.force_y))
    if force <= 0 or p.sum() <= 0:
        raise NoExactSolution("the contact carries no load at the end of the run")
    nu = m.lam / (2 * (m.lam + m.mu))
    ex = cylinder_static(force, die.radius, contact_modulus(2 * m.mu * (1 + nu), nu))
    a, p0 = ex.half_width, ex.peak_pressure
    centre = (p * x).sum() / p.sum()
    a_moment = 2 * np.sqrt((p * (x - centre) ** 2).sum() / p.sum())
    return {"error": max(abs(a_moment / a - 1), abs(p.max() / p0 - 1)),
            "error_half_width": abs(a_moment / a - 1), "error_peak_pressure": abs(p.max() / p0 - 1)}


def hertz_impact_error(s: Scenario, tree) -> dict[str, float]:
    if not s.axisymmetric or len(s.bodies) != 1 or len(s.contacts) != 1:
        raise NoExactSolution("exact_solution = 'hertz_impact' needs an axisymmetric scene (geometry = "
                              "'axisymmetric') with one body and one die contact")
    (bname, body), (cname, c) = next(iter(s.bodies.items())), next(iter(s.contacts.items()))
    shape = getattr(body, "shape", None)
    if not isinstance(shape, HalfDisk) or abs(shape.center[0]) > 1e-9 * shape.radius or \
            abs((shape.angle - 90.0) % 360.0) > 1e-9:
        raise NoExactSolution("exact_solution = 'hertz_impact' needs a sphere: a half-disk shape centred on "
                              "the axis (center = [0, z]) and turned by angle = 90 (its arc in r > 0)")
    die = s.dies.get(c.die) if c.die else None
    if not isinstance(die, HalfPlaneDie) or abs(die.normal[0]) > 1e-12 or c.friction != 0.0:
        raise NoExactSolution("exact_solution = 'hertz_impact' needs a frictionless contact (friction = 0) "
                              "with a flat die (kind = 'half_plane', normal along the axis)")
    n = np.sign(die.normal[1])
    v0 = -n * body.initial_velocity[1]
    if v0 <= 0:
        raise NoExactSolution("the sphere must move towards the die")
    m = s.materials[body.material]
    nu = m.lam / (2 * (m.lam + m.mu))
    ex = sphere_impact(m.density * 4.0 / 3.0 * np.pi * shape.radius ** 3, v0, shape.radius,
                       contact_modulus(2 * m.mu * (1 + nu), nu))
    if s.end_time < 1.02 * ex.contact_time:
        raise NoExactSolution(f"end_time must pass the separation at t_c = {ex.contact_time:.4g} s")
    h = tree["history"].ds
    force = n * h[f"{cname}_force_y"].values  # the die pushes the body along its outward normal
    try:
        got = contact_interval(h.time.values, force)
    except NoImpact as err:
        raise NoExactSolution(str(err)) from None
    b = tree[f"bodies/{bname}"].ds.isel(time=-1)
    last = h.isel(time=-1)
    r = rebound(mass_weights(m.density, b.cell_area.values, b.cell_x.values), b.v1.values, b.v2.values,
                float(last.kinetic_energy), float(last.strain_energy), whole_revolution=True)
    impact_energy = 0.5 * ex.mass * v0 ** 2
    e = n * r.velocity[1] / v0
    err_t = got.duration / ex.contact_time - 1.0
    err_f = got.peak_force / ex.peak_force - 1.0
    return {"error": max(abs(err_t), abs(err_f)), "contact_time_error": err_t, "peak_force_error": err_f,
            "restitution": e, "vibration_energy_share": r.vibration_energy / impact_energy}


EXACT = {"layer": layer_error, "bars": bars_error, "plane_wave": plane_wave_error, "hertz": hertz_error,
         "hertz_impact": hertz_impact_error}


def reference_error(tree, reference) -> dict[str, float]:
    """Relative L1 difference of the final velocity fields against a finer run, after
    averaging the finer field onto this run's cells (integer refinement ratios)."""
    num = den = 0.0
    for name in tree["bodies"].children:
        c = tree[f"bodies/{name}"].ds.isel(time=-1)
        f = reference[f"bodies/{name}"].ds.isel(time=-1)
        for v in ("v1", "v2"):
            a, b = c[v].values, f[v].values
            ratios = [nb // na for na, nb in zip(a.shape, b.shape)]
            if any(nb % na for na, nb in zip(a.shape, b.shape)):
                raise NoExactSolution("the finest run's cells must be an integer multiple of every other run's")
            if a.ndim == 1:
                b = b.reshape(a.shape[0], ratios[0]).mean(axis=1)
            else:
                b = b.reshape(a.shape[0], ratios[0], a.shape[1], ratios[1]).mean(axis=(1, 3))
            num += np.abs(a - b).sum()
            den += np.abs(b).sum()
    return {"error": num / den if den > 0 else 0.0}
