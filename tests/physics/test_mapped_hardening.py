"""Hardening and Johnson–Cook materials on mapped bodies: the plastic work summed with each cell's
own area, and a turned block that is the rectangle's turned."""

from __future__ import annotations

import numpy as np
import pytest

from ..conftest import STEEL

JC = {"initial_yield_stress": 3.0e8, "hardening_coefficient": 2.0e8, "hardening_exponent": 0.3,
      "strain_rate_coefficient": 0.02, "reference_strain_rate": 1.0, "thermal_softening_exponent": 1.0,
      "melting_temperature": 1800.0, "adiabatic_heating": True, "specific_heat": 470.0}


def _disk(material: dict) -> dict:
    """A disk (R = 5 mm, 12 x 12 cells crowded 4:1 towards its bottom, so the cells differ in area)
    striking a rigid flat at 40 m/s (impact stress ~1.9 GPa, far above the 0.3 GPa yield)."""
    return {"end_time": 2e-6, "materials": {"m": {**STEEL, **material}},
            "bodies": {"d": {"kind": "mapped", "material": "m", "cells": [12, 12], "initial_velocity": [0.0, -40.0],
                             "stretch": [{"side": "bottom", "ratio": 4.0}],
                             "shape": {"kind": "disk", "center": [0.0, 0.005], "radius": 0.005}}},
            "dies": {"floor": {"kind": "half_plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
            "contacts": {"c": {"body": "d", "side": "bottom", "die": "floor"}},
            "solver": {"cfl": 0.9}, "output": {"every_steps": 10}}


def test_hardening_return_on_a_stretched_disk_books_the_area_weighted_work(run_data):
    """Linear hardening with a negligible modulus (H = 1 Pa: H eps_p < 1e-10 of the yield stress)
    behaves as the ideally plastic material, whose return sums the work with each cell's area in
    its kernel: the fields, eps_p and the plastic work agree to 1e-9 relative (the two returns'
    formulas differ in round-off, ~1e-15, amplified by the contact's gap term), on a grid whose
    cells differ in area by 4:1 -- so the hardening path weights each cell by its own area."""
    _, ideal = run_data(_disk({"yield_stress": 3.0e8}))
    res, hard = run_data(_disk({"yield_stress": 3.0e8, "hardening_modulus": 1.0}))
    assert res.status == "completed", res.message
    a, b = ideal["bodies/d"].ds.isel(time=-1), hard["bodies/d"].ds.isel(time=-1)
    for k in ("v2", "s22", "eps_p"):
        assert np.abs(a[k].values - b[k].values).max() <= 1e-9 * np.abs(a[k].values).max(), k
    wa, wb = ideal["history"].ds.plastic_work.values, hard["history"].ds.plastic_work.values
    assert wa[-1] > 0 and np.allclose(wb, wa, rtol=1e-9, atol=1e-12 * wa[-1])
    assert b.eps_p.values.max() > 1e-4  # it flowed


def _turned_strike(angle: float) -> dict:
    """A 20 x 4 mm Johnson–Cook block with adiabatic heating (40 x 8 cells) striking a flat
    obliquely at (10, -60) m/s with friction 0.2, on a grid and die turned by ``angle``."""
    a = np.radians(angle)
    R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    body = {"material": "m", "cells": [40, 8], "initial_velocity": (R @ [10.0, -60.0]).tolist()}
    if angle:
        body.update(kind="mapped", shape={"kind": "rotated_rectangle", "width": 0.02, "height": 0.004, "angle": angle})
    else:
        body.update(kind="block", width=0.02, height=0.004)
    return {"end_time": 1.5e-6, "materials": {"m": {**STEEL, "johnson_cook": JC}}, "bodies": {"b": body},
            "dies": {"floor": {"kind": "half_plane", "point": [0.0, 0.0], "normal": (R @ [0.0, 1.0]).tolist()}},
            "contacts": {"c": {"body": "b", "side": "bottom", "die": "floor", "friction": 0.2}},
            "solver": {"cfl": 0.9}, "output": {"every_steps": 10}}


def test_johnson_cook_on_a_turned_block_is_the_rectangles(run_data):
    """Johnson–Cook with adiabatic heating on a block turned by 30 degrees (a mapped grid) striking
    a turned flat: the equivalent plastic strain, the temperature, the turned velocity and the
    plastic work are the rectangle's to 1e-9 relative (the turned face frames' round-off, as the
    elastic strike of test_mapped_contact.py)."""
    _, ref = run_data(_turned_strike(0.0))
    res, tree = run_data(_turned_strike(30.0))
    assert res.status == "completed", res.message
    want, got = ref["bodies/b"].ds.isel(time=-1), tree["bodies/b"].ds.isel(time=-1)
    c, s = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    for name, g in (("eps_p", got.eps_p.values), ("temperature", got.temperature.values - 294.0),
                    ("v1", c * got.v1.values + s * got.v2.values), ("v2", -s * got.v1.values + c * got.v2.values)):
        w = want[name].values - (294.0 if name == "temperature" else 0.0)
        assert np.abs(g - w).max() <= 1e-9 * np.abs(w).max(), name
    wr, wm = ref["history"].ds.plastic_work.values, tree["history"].ds.plastic_work.values
    assert wr[-1] > 0 and wm[-1] == pytest.approx(wr[-1], rel=1e-9)
    assert want.eps_p.values.max() > 1e-4
