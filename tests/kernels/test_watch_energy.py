"""The watchdog's every-step sums: the vectorised energy equals the per-cell densities summed
(to round-off) and is non-finite on a non-finite state; the work through the sides is
sum(t . w) x face area; and on a sound first-order scene the marched body's energy never
exceeds its bound (its energy at the last full check plus the work through its sides since,
less the plastic work), as the Jensen argument of docs/output.md says."""

from __future__ import annotations

import numpy as np
import pytest

from simcontact.kernels.diagnostics import boundary_power, energy_range, energy_sum, watch_sums
from simcontact.kernels.mapped_cells import area_energy_sum, area_watch_sums
from simcontact.plan import build_plan
from simcontact.scenario import load_scenario
from simcontact.simulation import Simulation
from simcontact.state import NQ
from simcontact.watchdog import Watchdog

RHO, LAM, MU = 7850.0, 121.15e9, 80.77e9
# velocities ~1 m/s, stresses ~ their impedance times that
SCALE = np.array([1.0, 1.0, 4.6e7, 4.6e7, 2.5e7, 4.6e7])[:, None]


def test_energy_sum_is_the_densities_summed():
    rng = np.random.default_rng(5)
    q = rng.normal(size=(NQ, 1001)) * SCALE  # odd: the vector loop's remainder too
    kinetic, strain, _ = watch_sums(q, RHO, LAM, MU, 2e-8)
    # the same densities summed in another order: ~1e3 additions, 1e-13 is 500 roundings of margin
    assert energy_sum(q, RHO, LAM, MU, 2e-8) == pytest.approx(kinetic + strain, rel=1e-13)
    k2, s2, _ = watch_sums(q[:, 100:700], RHO, LAM, MU, 2e-8)
    assert energy_range(q, 100, 700, RHO, LAM, MU, 2e-8) == pytest.approx(k2 + s2, rel=1e-13)
    area = rng.uniform(1e-8, 3e-8, size=1001)
    k3, s3, _ = area_watch_sums(q, RHO, LAM, MU, area)
    assert area_energy_sum(q, RHO, LAM, MU, area) == pytest.approx(k3 + s3, rel=1e-13)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_energy_sum_of_a_non_finite_state_is_not_finite(bad):
    """fastmath reassoc/contract keep IEEE NaN and infinity: the every-step check sees them."""
    q = np.ones((NQ, 257))
    q[3, 200] = bad
    assert not np.isfinite(energy_sum(q, RHO, LAM, MU, 1.0))
    assert not np.isfinite(area_energy_sum(q, RHO, LAM, MU, np.ones(257)))


def test_boundary_power_is_traction_times_velocity_over_the_faces():
    rng = np.random.default_rng(7)
    w = tuple(rng.normal(size=(2, n)) for n in (5, 5, 9, 9))
    t = tuple(rng.normal(size=(2, n)) * 1e7 for n in (5, 5, 9, 9))
    areas = np.array([1e-3, 1e-3, 2e-3, 2e-3])
    expected = sum(float((ti * wi).sum()) * a for wi, ti, a in zip(w, t, areas))
    size = sum(float(np.abs(ti * wi).sum()) * a for wi, ti, a in zip(w, t, areas))
    # terms of both signs summed in another order: round-off of the terms' size (56 terms)
    assert boundary_power(w, t, areas) == pytest.approx(expected, abs=1e-14 * size)


@pytest.mark.parametrize("config, overrides", [
    ("configs/machining.toml", ["bodies.specimen.cells=[60, 8]", "end_time=2e-6"]),  # die contact, plastic
    ("configs/forging.toml", ["bodies.plate.cells=[100, 5]", "end_time=2e-6"]),  # pressure table, profile die
])
def test_marched_body_energy_stays_under_its_bound(config, overrides):
    """Every step, the marched body's own energy <= its bound + round-off (1e-12 of the
    watchdog's scale, the larger of the initial energy and it plus the external work: the bound
    and the energy are sums of ~1e3 terms each)."""
    s = load_scenario(config, overrides)
    sim = Simulation(s, build_plan(s))
    dog = Watchdog(sim, s)
    (name, _), = dog._marches.items()
    body = sim.bodies[name]
    worst = -np.inf
    while sim.t < s.end_time - 1e-9 * sim.dt_max:
        sim.advance(sim.dt_max)
        dog.each_step()
        scale = max(abs(dog.initial_energy), abs(dog.initial_energy + sim.work("external_work")))
        worst = max(worst, (body.energy() - dog._energy[name]) / scale)
        if sim.step % 16 == 0:
            dog()
    assert worst <= 1e-12


@pytest.mark.parametrize("config, overrides", [
    ("configs/rod_impact.toml", ["end_time=2e-6"]),  # a rectangle of revolution: ring volumes
    ("configs/sphere_impact.toml", ["end_time=2e-6"]),  # a mapped body of revolution
    ("configs/cylinder_impact.toml", ["end_time=2e-7"]),  # a mapped body
    ("configs/cylinder_impact.toml", ["end_time=2e-7", 'solver.kinematics="finite"']),  # a moving grid
    ("configs/machining.toml", ["bodies.specimen.cells=[60, 8]", "end_time=2e-6"]),  # a rectangle
])
def test_every_step_energy_is_the_full_checks(config, overrides):
    """Each body's every-step energy (``energy()``) is the full check's kinetic + strain
    (``energy_sums()``), with the same cell measure (ring volume, area, mass): the same sums in
    another order, 1e-12 relative (~1e4 terms)."""
    s = load_scenario(config, overrides)
    sim = Simulation(s, build_plan(s))
    for _ in range(5):
        sim.advance(sim.dt_max)
    sim.synchronize()
    for name, body in sim.bodies.items():
        kinetic, strain, _ = body.energy_sums()
        assert kinetic + strain > 0, name
        assert body.energy() == pytest.approx(kinetic + strain, rel=1e-12), name
