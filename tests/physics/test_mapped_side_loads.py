"""Side loads from time tables on mapped sides: the pressure normal to the deformed side and the
traction table on a turned block are the rectangle's turned."""

from __future__ import annotations

import numpy as np
import pytest

from ..conftest import STEEL

PULSE_T = [0.0, 0.3e-6, 0.5e-6, 0.9e-6]
PULSE_P = [0.0, 2.0e8, 1.5e8, 0.0]  # Pa
SHEAR = [[0.0, 0.0], [5.0e7, -1.0e8], [5.0e7, -1.0e8], [0.0, 0.0]]  # Pa, sigma.n on the right side


def _block(angle: float, order: int) -> dict:
    """A 10 x 5 mm block (40 x 20 cells): a pressure pulse on its top, a traction pulse (a table,
    turned with the block) on its right, symmetry on its left, the bottom free; turned by
    ``angle`` (degrees) as a mapped ``rotated_rectangle``, or the rectangle itself."""
    a = np.radians(angle)
    R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    sides = {"top": {"kind": "pressure", "pressure": {"times": PULSE_T, "values": PULSE_P}},
             "right": {"kind": "traction_table", "traction": {"times": PULSE_T,
                                                              "values": [(R @ v).tolist() for v in SHEAR]}},
             "left": {"kind": "symmetry"}}
    body = {"material": "m", "cells": [40, 20], "sides": sides}
    if angle:
        body.update(kind="mapped", shape={"kind": "rotated_rectangle", "width": 0.01, "height": 0.005, "angle": angle})
    else:
        body.update(kind="block", width=0.01, height=0.005)
    return {"end_time": 1.2e-6, "materials": {"m": STEEL}, "bodies": {"b": body},
            "solver": {"cfl": 0.9, "order": order}, "output": {"every_steps": 10}}


@pytest.mark.parametrize("order", [1])
def test_pressure_and_traction_table_on_a_turned_block_are_the_rectangles(run_data, order):
    """A block turned by 30 degrees (a mapped grid) under a pressure pulse on its top (normal to
    the deformed side) and a traction pulse on its right gives every field of the rectangle's run
    turned, and the same external work, to 1e-10 (round-off of the turned face frames and of the
    face-centre distances the deformed normal is taken over; measured 2.7e-13, and 2.3e-13 at
    order 2)."""
    _, ref = run_data(_block(0.0, order))
    res, tree = run_data(_block(30.0, order))
    assert res.status == "completed", res.message
    c, s = np.cos(np.radians(30.0)), np.sin(np.radians(30.0))
    want, got = ref["bodies/b"].ds.isel(time=-1), tree["bodies/b"].ds.isel(time=-1)
    q = {k: got[k].values for k in ("v1", "v2", "s11", "s22", "s12", "u1", "u2")}
    turned = {"v1": c * q["v1"] + s * q["v2"], "v2": -s * q["v1"] + c * q["v2"],
              "u1": c * q["u1"] + s * q["u2"], "u2": -s * q["u1"] + c * q["u2"],
              "s11": c * c * q["s11"] + 2 * c * s * q["s12"] + s * s * q["s22"],
              "s22": s * s * q["s11"] - 2 * c * s * q["s12"] + c * c * q["s22"],
              "s12": -c * s * q["s11"] + (c * c - s * s) * q["s12"] + c * s * q["s22"]}
    for k, v in turned.items():
        assert np.abs(v - want[k].values).max() <= 1e-10 * np.abs(want[k].values).max(), k
    w_ref, w = ref["history"].ds.external_work.values, tree["history"].ds.external_work.values
    assert w[-1] > 0 and np.allclose(w, w_ref, rtol=1e-10, atol=1e-10 * w_ref.max())
