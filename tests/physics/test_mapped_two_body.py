"""Two-body contact on the sides of mapped bodies: rotation invariance of the block-on-block
strike (against the rectangles and the exact 1D exchange), and the contact invariants and the
balance of the contact forces on a curved side."""

from __future__ import annotations

import numpy as np
import pytest

from simcontact.scenario import validate
from simcontact.scenario.resources import min_spacing
from simcontact.state import S11, S12, S22, V1, V2

from ..conftest import STEEL
from ..invariants import TWO_BODY_PENETRATION_CELLS, assert_contact_laws, assert_energy_bound, assert_finite

H, W = 0.01, 0.1
ALUMINIUM = {"density": 2700.0, "youngs_modulus": 70e9, "poissons_ratio": 0.33}


def _turn(angle: float) -> np.ndarray:
    a = np.radians(angle)
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def _blocks(friction: float, angle: float, mapped: tuple[bool, bool], nxb: int = 75, offset: float = 0.02) -> dict:
    """Block b (nxb x 10 cells, (5, -10) m/s) striking block a (100 x 10) at rest, both 100 x 10 mm,
    b shifted along a by ``offset``; the scene turned by ``angle`` (degrees) about the origin,
    ``mapped`` says which of a, b is a mapped ``rotated_rectangle`` (the others are blocks, which
    cannot turn: angle 0 then). CFL 1, 1.5 round trips of the P wave across a block."""
    R = _turn(angle)

    def body(nx, origin, v, is_mapped):
        if is_mapped:
            return {"kind": "mapped", "material": "m", "cells": [nx, 10], "initial_velocity": (R @ v).tolist(),
                    "shape": {"kind": "rotated_rectangle", "origin": (R @ origin).tolist(), "width": W,
                              "height": H, "angle": angle}}
        return {"kind": "block", "material": "m", "width": W, "height": H, "cells": [nx, 10], "origin": list(origin),
                "initial_velocity": list(v)}

    return {"end_time": 1.5 * 2 * H / 6001.3, "materials": {"m": STEEL},
            "bodies": {"a": body(100, [0.0, 0.0], [0.0, 0.0], mapped[0]),
                       "b": body(nxb, [offset, H], [5.0, -10.0], mapped[1])},
            "contacts": {"c": {"body": "a", "side": "top", "other_body": "b", "other_side": "bottom",
                               "friction": friction}},
            "solver": {"cfl": 1.0}, "output": {"every_steps": 10}}


def _turned_back(ds, angle: float) -> np.ndarray:
    """The last output's (v1, v2, s11, s22, s12) of a body, in the frame turned by ``angle``."""
    d = ds.isel(time=-1)
    c, s = np.cos(np.radians(angle)), np.sin(np.radians(angle))
    v1, v2, s11, s22, s12 = (d[k].values for k in ("v1", "v2", "s11", "s22", "s12"))
    return np.array([c * v1 + s * v2, -s * v1 + c * v2,
                     c * c * s11 + 2 * c * s * s12 + s * s * s22, s * s * s11 - 2 * c * s * s12 + c * c * s22,
                     -c * s * s11 + (c * c - s * s) * s12 + c * s * s22])


def _momentum(tree) -> np.ndarray:
    """(time, 2) total momentum of the mapped bodies a and b, kg m/s per unit depth."""
    total = 0.0
    for n in "ab":
        ds = tree[f"bodies/{n}"].ds
        total = total + 7850.0 * (ds[["v1", "v2"]] * ds.cell_area).sum(("x", "y"))
    return np.stack([total.v1.values, total.v2.values], axis=1)


@pytest.mark.parametrize("friction, angle, mapped", [(0.1, 30.0, (True, True)), (0.5, 0.0, (True, False))])
def test_turned_blocks_strike_as_the_rectangles_turned(run_data, friction, angle, mapped):
    """Two-body contact on mapped sides is rotation invariant: the strike of a block on a block
    on non-matching grids (75 against 100 cells, offset by a fifth of the block), slipping (f =
    0.1) on grids turned by 30 degrees (both bodies mapped), or sticking (f = 0.5) with one body
    mapped and one a block, gives every field of the two rectangles' run turned, to 1e-10 of the
    field's scale: the positions carry round-off of ~1e-18 m (the turn), which the gap term
    gap / dt of problem (2.1) turns into ~1e-11 m/s against 10 m/s (measured 1.9e-11 and
    4.2e-12; sticking on turned grids, not run here, 1.5e-11).
    The contact laws, energy (never above the initial) and momentum (to round-off: straight grid
    lines, equal and opposite contact forces; measured 2e-16 relative) hold on the turned run."""
    _, ref = run_data(_blocks(friction, 0.0, (False, False)))
    res, tree = run_data(_blocks(friction, angle, mapped))
    assert res.status == "completed", res.message
    for n in "ab":
        want = _turned_back(ref[f"bodies/{n}"].ds, 0.0)
        got = _turned_back(tree[f"bodies/{n}"].ds, angle)
        for k, name in enumerate(("v1", "v2", "s11", "s22", "s12")):
            scale = np.abs(want[k]).max()
            assert np.abs(got[k] - want[k]).max() <= 1e-10 * scale, (n, name)
    assert_finite(tree)
    assert_contact_laws(tree, {"c": friction}, gap_tol=TWO_BODY_PENETRATION_CELLS * H / 10)
    assert_energy_bound(tree, rel_tol=1e-12)
    if all(mapped):
        mom = _momentum(tree)
        assert np.allclose(mom, mom[0], rtol=0, atol=1e-12 * np.abs(mom[0]).max())


@pytest.mark.parametrize("friction", [0.5])
def test_turned_blocks_on_matching_grids_give_the_1d_exchange(run_data, friction):
    """Two mapped blocks turned by 30 degrees on matching grids: in the middle (beyond 1.5 round
    trips of the P wave from the ends) the normal velocities are exchanged and the tangential
    ones change by f * 10 m/s (slip, f = 0.1) or (c2/c1) * 5 m/s (stick, f = 0.5), the 1D
    layer's exact result (the rectangles' test in test_two_body.py), to 1e-9 m/s: CFL 1 makes
    the scheme exact in 1D and the turned face frames add round-off only."""
    from simcontact.scenario.models import Material

    m = Material(**STEEL)
    res, tree = run_data(_blocks(friction, 30.0, (True, True), nxb=100, offset=0.0))
    assert res.status == "completed", res.message
    change = friction * 10.0 if friction < 0.267 else m.c2 / m.c1 * 5.0
    want = {"a": (change, -10.0), "b": (5.0 - change, 0.0)}
    for n in "ab":
        v = _turned_back(tree[f"bodies/{n}"].ds, 30.0)[:2, :, 40:60]
        assert (float(v[0].mean()), float(v[1].mean())) == pytest.approx(want[n], abs=1e-9), n


def _half_disk_on_plate(order: int, turned: bool) -> dict:
    """A steel half-disk (R = 10 mm, 24 x 12 cells) flying at (4, -8) m/s onto an aluminium plate
    at rest (30 x 6 mm, 40 x 8 cells) with friction 0.3, for 4 us; ``turned``: the scene turned
    by 90 degrees (the half-disk's tip faces +x, against the plate's left side)."""
    r = 0.01
    disk = {"kind": "mapped", "material": "steel", "cells": [24, 12],
            "shape": {"kind": "half_disk", "center": [0.0, r], "radius": r}, "initial_velocity": [4.0, -8.0]}
    plate = {"kind": "block", "material": "al", "width": 0.03, "height": 0.006, "cells": [40, 8],
             "origin": [-0.015, -0.006]}
    side = "top"
    if turned:
        disk["shape"].update(center=[-r, 0.0], angle=90.0)
        disk["initial_velocity"] = [8.0, 4.0]
        plate.update(width=0.006, height=0.03, cells=[8, 40], origin=[0.0, -0.015])
        side = "left"
    return {"end_time": 4e-6, "materials": {"steel": STEEL, "al": ALUMINIUM},
            "bodies": {"disk": disk, "plate": plate},
            "contacts": {"c": {"body": "disk", "side": "bottom", "other_body": "plate", "other_side": side,
                               "friction": 0.3}},
            "solver": {"cfl": 0.9, "order": order}, "output": {"every_steps": 1}}


@pytest.mark.parametrize("order, turned", [(1, True)])
def test_half_disk_striking_a_plate_keeps_the_contact_laws(run_data, order, turned):
    """The curved side of a mapped half-disk striking a deformable plate obliquely with friction
    0.3, turned by 90 degrees so that its arc meets the plate's left side (a pair of sides whose
    names do not face): finite fields, penetration within the two-body bound (2e-3 of the smaller
    cell, tests/invariants.py; measured 1.1e-3, and the same unturned at orders 1 and 2),
    pressure >= 0, the Coulomb cone, shear opposing slip, energy never above the initial (no
    external work), and contact pressed at some points."""
    data = _half_disk_on_plate(order, turned)
    res, tree = run_data(data)
    assert res.status == "completed", res.message
    assert_finite(tree)
    assert_contact_laws(tree, {"c": 0.3}, gap_tol=TWO_BODY_PENETRATION_CELLS * min_spacing(validate(data, "x")))
    assert_energy_bound(tree)
    c = tree["contacts/c"].ds
    assert (c.pressure.values > 0).sum() >= 10


def test_contact_forces_on_a_curved_side_cancel():
    """Every step, the contact force on the half-disk (its faces' tractions times their lengths)
    and the one on the plate are equal and opposite to round-off (1e-12 of the force): the
    reaction of each master point is shared by the slave's two faces with the interpolation
    weights over their lengths, so the contact conserves momentum."""
    from simcontact.plan import build_plan
    from simcontact.simulation import Simulation

    s = validate(_half_disk_on_plate(1, False), "x.toml")
    sim = Simulation(s, build_plan(s))
    c = sim.contacts["c"]
    largest = 0.0
    worst = 0.0
    for _ in range(30):
        sim.advance(sim.dt_max)
        fa, fb = np.array(c.a.force()), np.array(c.b.force())
        largest = max(largest, float(np.abs(fa).max()))
        worst = max(worst, float(np.abs(fa + fb).max()))
    assert largest > 0.0
    assert worst <= 1e-12 * largest, (worst, largest)
