"""Every scene shipped in configs/ runs to ``completed`` (the README's scenes are the first thing a
user runs: configs/striker.toml once stopped at step 512 with energy from nowhere, while its test
ran it only at half resolution)."""

from __future__ import annotations

from pathlib import Path

import pytest

from simcontact.output.reader import open_run
from simcontact.runner import run_scenario
from simcontact.scenario import load_scenario

from ..invariants import assert_energy_bound, assert_finite

CONFIGS = sorted(Path("configs").glob("*.toml"))
# Overrides that keep a scene representative and short: machining at a quarter of its cells
# (240 x 30, still 7 cells across the tool's contact at 30 us; 2460 steps, ~2 s); sphere_impact
# over its first 15 us of 56 (~3 s; the whole impact is tests/physics/test_sphere_impact.py's).
# Every other shipped scene runs as shipped (each under ~4 s on one core).
REDUCED = {"machining": ["bodies.specimen.cells=[240, 30]"], "sphere_impact": ["end_time=1.5e-5"]}


def test_every_config_is_covered():
    """The glob finds the shipped scenes (a moved configs/ folder would make the test below vacuous)."""
    assert {"striker", "machining", "bars"} <= {p.stem for p in CONFIGS}


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_shipped_config_completes(tmp_path, path):
    """A shipped scene, as shipped (machining coarser), runs to its end time with status
    ``completed``; its fields are finite; kinetic + strain energy + dissipation never exceed the
    initial energy plus the external work (to 1e-9 of the energy: the schemes only dissipate, and
    the test scenes keep the balance to round-off; the watchdog allows 1e-3)."""
    res = run_scenario(load_scenario(str(path), REDUCED.get(path.stem, [])), out=tmp_path / "run.h5")
    assert res.status == "completed", res.message
    tree = open_run(res.path)
    assert_finite(tree)
    assert_energy_bound(tree, rel_tol=1e-9)
