"""Small finished runs shared by the tools' tests (one 1D, one 2D with plasticity)."""

from __future__ import annotations

import pytest

from simcontact.runner import run_scenario
from simcontact.scenario import validate

from ..conftest import STEEL, layer_data


def block_data(nx: int = 8, ny: int = 5) -> dict:
    """A small plastic block (non-square grid, off-origin) struck by a moving cylinder."""
    mat = dict(STEEL, yield_stress=2e8)
    return {"name": "block", "end_time": 3e-6, "materials": {"m": mat},
            "bodies": {"b": {"kind": "block", "material": "m", "width": 0.04, "height": 0.02,
                             "cells": [nx, ny], "origin": [-0.02, 0.01], "initial_velocity": [1.0, -2.0]}},
            "dies": {"tool": {"kind": "circle", "center": [0.0025, 0.04], "radius": 0.01,
                              "motion": {"velocity": [0.0, -50.0]}}},
            "contacts": {"c": {"body": "b", "side": "top", "die": "tool", "friction": 0.3}},
            "output": {"every_steps": 1}}


@pytest.fixture(scope="package")
def runs(tmp_path_factory):
    """{"1d": path, "2d": path} of two completed runs (each with its sidecar from the runner)."""
    d = tmp_path_factory.mktemp("runs")
    out = {}
    for key, data in (("1d", layer_data(cells=20, every_steps=5)), ("2d", block_data())):
        res = run_scenario(validate(data, f"{key}.toml"), out=d / f"{key}.h5")
        assert res.status == "completed", res.message
        out[key] = res.path
    return out
