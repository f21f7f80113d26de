"""Hertz impact: an elastic sphere striking a rigid flat (configs/sphere_impact.toml, an axisymmetric
half-disk on the axis) against Hertz's contact time and peak force, through the path `simcontact
accuracy` takes (exact_solution = "hertz_impact"); docs/hertz-impact.md has the figures."""

import pytest

from simcontact.accuracy.study import run_study

CONFIG = "configs/sphere_impact.toml"


def _study(tmp_path, cells: tuple[int, int]):
    (row,) = run_study(CONFIG, [1], [2], [1e-8], tmp_path, [f"bodies.ball.cells=[{cells[0]}, {cells[1]}]"])
    return row


def test_sphere_impact_coarse_grid_through_the_accuracy_path(tmp_path):
    """An elastic sphere (R = 10 mm, steel, 1 m/s) striking a rigid flat on the coarse 64 x 32
    grid: `simcontact accuracy`'s path measures contact time, peak force, restitution and
    vibration against Hertz; the errors are those of docs/hertz-impact.md at this grid (t_c
    -4.8 %, F_m -3.5 %: bounds 6 % and 5 %, the margin for round-off order changes only, the run
    is deterministic), the rebound is slower than the strike (restitution 0.80: the scheme's
    dissipation at the contact, 33 % of the energy here, falling to 10 % at 4x the cells) and no
    energy is created."""
    row = _study(tmp_path, (64, 32))
    m = row.metrics
    assert abs(m["contact_time_error"]) < 0.06
    assert abs(m["peak_force_error"]) < 0.05
    assert 0.75 < m["restitution"] < 1.0
    # the energy left in vibration: positive, a few per cent of the impact energy (measured 3.6 %)
    assert 0.0 < m["vibration_energy_share"] < 0.1
    assert row.error == max(abs(m["contact_time_error"]), abs(m["peak_force_error"]))


@pytest.mark.long  # make test-long: about 75 s warm, 4 min on a loaded machine
def test_sphere_impact_within_three_percent_of_hertz(tmp_path):
    """Hertz impact (the issue's target): at 256 x 128 cells (the pole's cells 7 um, 30 points
    across the largest contact radius a_m = 0.42 mm) the contact time and the peak force are
    within 3 % of Hertz's t_c = 2.94 d_m / v0 and F_m = (4/3) E* sqrt(R) d_m^(3/2) (measured
    -2.8 % and +0.8 %); the restitution is near 1 (measured 0.943) and the vibration share small
    (measured 0.8 %). About 4 minutes on one core."""
    row = _study(tmp_path, (256, 128))
    m = row.metrics
    assert abs(m["contact_time_error"]) < 0.03
    assert abs(m["peak_force_error"]) < 0.03
    assert m["restitution"] > 0.93
    assert 0.0 < m["vibration_energy_share"] < 0.02
