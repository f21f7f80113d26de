"""Shared helpers: small scenarios built in code, and a runner that reads the file back; and
the marks that sort the tests by kind.

Every test gets one kind by the folder it lives in (:data:`KIND_OF_FOLDER`): ``unit`` (the
parts alone: kernels against oracles, the contact solver, models, writer, tools — ``make
test-fast`` runs these), ``verification`` (whole runs against exact solutions, published data
and conservation laws), ``robustness`` (hard cases, random scenes, bad input, faults). ``slow``
is added on top to the longest ones. ``pytest -m verification`` selects one kind.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from simcontact.output.reader import open_run
from simcontact.runner import run_scenario
from simcontact.scenario import validate

STEEL = {"density": 7850.0, "youngs_modulus": 210.0e9, "poissons_ratio": 0.3}

# configs/machining.toml under its former loading (before docs/machining-study.md changed it): the
# tool fed at 10 m/s into the strip at x = 15 mm while the strip is pushed at 10 m/s. The kernel
# tests that need a moving die pressing a plastic strip within their first few steps use it (the
# shipped scene's strip only reaches the tool's gap after tens of microseconds).
MACHINING_TOOL_FED = ["dies.tool.center=[0.015, -0.010]", "dies.tool.motion.velocity=[0.0, 10.0]",
                      "bodies.specimen.initial_velocity=[0.0, 0.0]",
                      "bodies.specimen.sides.right.velocity=[-10.0, 0.0]",
                      "bodies.specimen.sides.right.ramp_time=2e-6"]

# the interior schemes of a 2D body: first order, second order split (MC), second order unsplit
SCHEMES = [1, 2, "2u"]
# and "2b": second order split with THINC-BVD on the P waves and the sub-cell release at die
# contacts (solver.reconstruction = "mc_thinc_bvd"), added to the cases that pin it. Order 2
# names "mc" explicitly: the default "auto" takes THINC-BVD on bodies against a die, and the
# cases of 2 pin MC's own errors.


def scheme(order) -> dict:
    """The ``[solver]`` keys of one of ``SCHEMES``."""
    if order == "2u":
        return {"order": 2, "unsplit": True}
    if order == "2b":
        return {"order": 2, "reconstruction": "mc_thinc_bvd"}
    if order == 2:
        return {"order": 2, "reconstruction": "mc"}
    return {"order": order}


def deep_update(base: dict, extra: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in extra.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = deep_update(out[k], v)
        else:
            out[k] = v
    return out


def layer_data(cells=100, cfl=1.0, friction=0.1, vn0=10.0, vt0=5.0, thickness=0.01, material=None,
               end_contact_times=1.5, every_steps=1, **extra) -> dict:
    """The paper's layer test as a raw scenario table (wall on the right, touching at t = 0)."""
    mat = dict(material or STEEL)
    import math
    lam = mat["youngs_modulus"] * mat["poissons_ratio"] / ((1 + mat["poissons_ratio"]) * (1 - 2 * mat["poissons_ratio"]))
    mu = mat["youngs_modulus"] / (2 * (1 + mat["poissons_ratio"]))
    c1 = math.sqrt((lam + 2 * mu) / mat["density"])
    data = {
        "name": "layer",
        "end_time": end_contact_times * 2 * thickness / c1,
        "materials": {"m": mat},
        "bodies": {"layer": {"kind": "layer", "material": "m", "thickness": thickness, "cells": cells,
                             "initial_velocity": [vn0, vt0]}},
        "dies": {"wall": {"kind": "plane", "position": thickness}},
        "contacts": {"impact": {"body": "layer", "side": "right", "die": "wall", "friction": friction}},
        "solver": {"cfl": cfl},
        "output": {"every_steps": every_steps},
    }
    return deep_update(data, extra)


@pytest.fixture
def run_data(tmp_path):
    """Validate a raw table, run it to the end, and return (result, datatree)."""
    count = {"n": 0}

    def _run(data: dict):
        count["n"] += 1
        s = validate(data, f"test-{count['n']}.toml")
        res = run_scenario(s, out=tmp_path / f"run{count['n']}.h5")
        return res, open_run(res.path)

    return _run


KIND_OF_FOLDER = {
    "accuracy": "verification", "physics": "verification",
    "hard": "robustness", "faults": "robustness", "cli": "robustness",
    "bench": "unit", "contact": "unit", "exact": "unit", "figures": "unit", "geometry": "unit", "kernels": "unit",
    "output": "unit", "scenario": "unit", "sweep": "unit", "tools": "unit", "docs": "unit",
}


def pytest_collection_modifyitems(config, items):
    root = Path(__file__).parent
    for item in items:
        folder = Path(item.fspath).relative_to(root).parts[0]
        kind = KIND_OF_FOLDER.get(folder)
        if kind is None:  # a new folder must say what kind of tests it holds
            raise pytest.UsageError(f"tests/{folder}: add it to KIND_OF_FOLDER in tests/conftest.py")
        if not any(m.name in ("unit", "verification", "robustness") for m in item.iter_markers()):
            item.add_marker(getattr(pytest.mark, kind))
