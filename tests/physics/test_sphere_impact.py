"""Hertz impact: an elastic sphere striking a rigid flat (configs/sphere_impact.toml, an axisymmetric
half-disk on the axis) against Hertz's contact time and peak force, through the path `simcontact
accuracy` takes (exact_solution = "hertz_impact"); docs/hertz-impact.md has the figures."""

import math

import pytest

from simcontact.accuracy.study import run_study

CONFIG = "configs/sphere_impact.toml"


def _study(tmp_path, cells: tuple[int, int]):
    (row,) = run_study(CONFIG, [1], [2], [1e-8], tmp_path, [f"bodies.ball.cells=[{cells[0]}, {cells[1]}]"])
    return row
