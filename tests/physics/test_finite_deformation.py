"""The finite-deformation mode (solver.kinematics = "finite", docs/finite-deformation.md):
objectivity of the stress rate and the moving grid, the small-deformation limit, a tangling grid
refused, die contact on the moving side."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simcontact.exact.layer import layer_rebound
from simcontact.plan import build_plan
from simcontact.runner import Run
from simcontact.scenario import validate
from simcontact.simulation import Simulation
from simcontact.state import S11, S12, S22, S33, V1, V2

from ..conftest import STEEL
from ..invariants import DIE_PENETRATION_CELLS, assert_contact_laws, assert_energy_bound, assert_finite

A = 0.005  # half-width of the test bodies, m
OMEGA = 2000.0  # rad/s
V = (3.0, -2.0)  # m/s
SIGMA0 = np.array([[100.0e6, 30.0e6], [30.0e6, -50.0e6]])  # Pa


def _finite_scene(body: dict) -> dict:
    return {"end_time": 1.0, "materials": {"m": STEEL}, "bodies": {"b": {"material": "m", **body}},
            "solver": {"kinematics": "finite"}}


def _rigid_velocity(x, y, t):
    """The velocity (m/s) of the material point at (x, y) at time t of the rigid motion: spin
    OMEGA about the centre, which translates with V from the origin."""
    return V[0] - OMEGA * (y - V[1] * t), V[1] + OMEGA * (x - V[0] * t)


@pytest.mark.parametrize("shape, bound", [("block", 1e-5), ("disk", 1e-3)])
def test_prescribed_rigid_rotation_turns_the_stress_and_the_grid(shape, bound):
    """Objectivity: a body pre-stressed by SIGMA0, carried by a prescribed rigid motion
    (translation V and a quarter turn, the cells' and the side faces' velocities set each step to
    the motion's) through the finite mode's grid motion and Jaumann stages, ends with its stress
    R SIGMA0 R^T and its grid the turned one; the invariants are kept to round-off.

    Measured (omega dt = 2e-3, 785 steps, 8 x 8 cells): block 3.0e-6 of |SIGMA0| and 2.2e-6 of a
    cell, the time integration's (omega dt)^2 per radian (and the Cayley rotation's): bound 1e-5.
    Disk (curved sides: a side node's normal from its two chords) 3.9e-4 and 5.8e-4 of a cell, a
    second-order error of the curved boundary (7.7e-5 and 1.2e-4 at 16 x 16): bound 1e-3. Without the
    Jaumann stage the stress error is |SIGMA0| (it stays SIGMA0)."""
    if shape == "block":
        body = {"kind": "block", "width": 2 * A, "height": 2 * A, "cells": [8, 8], "origin": [-A, -A]}
    else:
        body = {"kind": "mapped", "cells": [8, 8], "shape": {"kind": "disk", "center": [0.0, 0.0], "radius": A}}
    s = validate(_finite_scene(body), "rotation")
    sim = Simulation(s, build_plan(s))
    b = sim.bodies["b"]
    stages = [st for st in sim.post if st.stage in ("grid_motion", "jaumann_rotation")]
    assert [st.stage for st in stages] == ["grid_motion", "jaumann_rotation"]
    b.q[S11], b.q[S22], b.q[S12], b.q[S33] = SIGMA0[0, 0], SIGMA0[1, 1], SIGMA0[0, 1], 20.0e6
    b.node_velocity[0], b.node_velocity[1] = _rigid_velocity(b.nodes[0], b.nodes[1], 0.0)
    dt = 2e-3 / OMEGA
    c, sn = math.cos(OMEGA * dt), math.sin(OMEGA * dt)
    t = 0.0
    for _ in range(round(0.5 * math.pi / (OMEGA * dt))):
        # the cells: the velocity at the step's end of the material there now (turned by omega dt)
        rx, ry = b.centroids[0] - V[0] * t, b.centroids[1] - V[1] * t
        b.q[V1], b.q[V2] = _rigid_velocity(c * rx - sn * ry + V[0] * (t + dt), sn * rx + c * ry + V[1] * (t + dt),
                                           t + dt)
        for side in b.sides.values():  # the side faces: their chord over the step
            rx, ry = side.x - V[0] * t, side.y - V[1] * t
            side.velocity[0] = ((c - 1.0) * rx - sn * ry) / dt + V[0]
            side.velocity[1] = (sn * rx + (c - 1.0) * ry) / dt + V[1]
        for st in stages:
            st.apply(t, dt)
        t += dt
    th = OMEGA * t
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    expected = R @ SIGMA0 @ R.T
    scale = np.linalg.norm(SIGMA0, 2)
    err = max(np.abs(b.q[S11] - expected[0, 0]).max(), np.abs(b.q[S22] - expected[1, 1]).max(),
              np.abs(b.q[S12] - expected[0, 1]).max())
    assert err < bound * scale
    # invariants: a rotation keeps them exactly (round-off of ~800 products: 1e-12)
    assert np.abs(b.q[S11] + b.q[S22] - np.trace(SIGMA0)).max() < 1e-12 * scale
    det = b.q[S11] * b.q[S22] - b.q[S12] ** 2
    assert np.abs(det - np.linalg.det(SIGMA0)).max() < 1e-12 * scale ** 2
    assert np.all(b.q[S33] == 20.0e6)
    X0, Y0 = b.nodes0
    node_err = np.hypot(b.nodes[0] - (R[0, 0] * X0 + R[0, 1] * Y0 + V[0] * t),
                        b.nodes[1] - (R[1, 0] * X0 + R[1, 1] * Y0 + V[1] * t)).max()
    assert node_err < bound * (2 * A / 8)


def test_translating_body_keeps_its_state_and_shape():
    """A free disk translating at 200 m/s through 10 of its cells (full scheme, second order,
    grid moving) keeps its uniform state to round-off: no stress appears from the moving
    geometry (every sweep keeps a uniform state exactly on any grid; measured 1.2e-4 Pa, 1e-14 of
    the fluxes' Z |v|), the grid is the translated one (to the round-off of the node sums, 1e-12
    of the body's size: bound) and the time step stays the undeformed grid's."""
    vel = (160.0, -120.0)
    body = {"kind": "mapped", "cells": [10, 10], "initial_velocity": list(vel),
            "shape": {"kind": "disk", "center": [0.0, 0.0], "radius": A}}
    data = _finite_scene(body)
    data["solver"]["order"] = 2
    data["end_time"] = 10 * (2 * A / 10) / 200.0
    s = validate(data, "translation")
    sim = Simulation(s, build_plan(s))
    b = sim.bodies["b"]
    dt0 = sim.dt_max
    Run(sim, s.end_time).run()
    # round-off of the fluxes' Z |v| (9e9 Pa) over the ~100 steps: measured 1.2e-4 Pa, bound 1e-12 Z |v|
    assert np.abs(b.q[S11:]).max() < 1e-12 * s.materials["m"].z1 * 200.0
    assert np.abs(b.q[V1] - vel[0]).max() < 1e-11 and np.abs(b.q[V2] - vel[1]).max() < 1e-11
    shift = np.hypot(b.nodes[0] - b.nodes0[0] - vel[0] * sim.t, b.nodes[1] - b.nodes0[1] - vel[1] * sim.t)
    assert shift.max() < 1e-12 * 2 * A
    assert sim.dt_max == pytest.approx(dt0, rel=1e-12)


def _strike(scale: float) -> dict:
    """The oblique strike of tests/physics/test_mapped_contact.py (vn0 = 10, vt0 = 5 m/s times
    ``scale``, 100 x 10 cells of H / 10, friction 0.1, 1.5 round trips of the P wave) in the
    finite mode: a block on a moving grid against a flat die."""
    H = 0.01
    return {"end_time": 1.5 * 2 * H / 6001.0, "materials": {"m": STEEL},
            "bodies": {"b": {"kind": "block", "material": "m", "width": 10 * H, "height": H, "cells": [100, 10],
                             "initial_velocity": [5.0 * scale, -10.0 * scale]}},
            "dies": {"floor": {"kind": "half_plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
            "contacts": {"c": {"body": "b", "side": "bottom", "die": "floor", "friction": 0.1}},
            "solver": {"cfl": 1.0, "kinematics": "finite"}, "output": {"every_steps": 5}}


def test_small_deformation_limit_of_the_layer_strike(run_data):
    """Small-deformation limit: the oblique strike of a block on a rigid flat, run in the finite
    mode, rebounds in its middle with the 1D layer's exact mean velocities up to a difference
    proportional to the strain eps = vn0 / c1 (1.7e-3), which small strain neglects: measured
    -2.35 eps normal and 0.78 eps tangential at vn0 = 10 m/s, ten times less at 1 m/s (ratio
    0.1002). Bounds: 3 eps and 1.5 eps, and the ratio within 0.09 to 0.11 (the difference is
    linear in the strain, so the finite mode tends to small strain as eps -> 0). The contact laws
    hold on the moving side, whose contact points are its current face centres (penetration
    measured 3e-22 m; the invariants' bound 1e-9 of a cell)."""
    H = 0.01
    errors = []
    for scale in (1.0, 0.1):
        data = _strike(scale)
        res, tree = run_data(data)
        assert res.status == "completed", res.message
        ds = tree["bodies/b"].ds.isel(time=-1)
        vn = float(ds.v2.values[:, 40:60].mean())
        vt = float(ds.v1.values[:, 40:60].mean())
        m = validate(data, "x").materials["m"]
        ex = layer_rebound(m.density, m.c1, m.c2, H, 10.0 * scale, 5.0 * scale, 0.1)
        eps = 10.0 * scale / m.c1
        en = vn / -ex.mean_normal_velocity_after - 1.0
        et = vt / ex.mean_tangential_velocity_after - 1.0
        assert abs(en) < 3.0 * eps and abs(et) < 1.5 * eps
        errors.append(en)
        assert_finite(tree)
        assert_contact_laws(tree, {"c": 0.1}, gap_tol=DIE_PENETRATION_CELLS * H / 10)
        assert_energy_bound(tree)
    assert 0.09 < errors[1] / errors[0] < 0.11


def test_tangling_grid_ends_the_run_failed_naming_body_and_cell(run_data):
    """A block crushed between two sides driven together at 2000 m/s each (elastic steel,
    8 x 8 cells) folds its grid within 1 us: the run ends ``failed`` with a message naming the
    body, the cell and where, instead of running on with inverted cells."""
    body = {"kind": "block", "width": 0.004, "height": 0.004, "cells": [8, 8],
            "sides": {"left": {"kind": "velocity", "velocity": [2000.0, 0.0]},
                      "right": {"kind": "velocity", "velocity": [-2000.0, 0.0]}}}
    data = _finite_scene(body)
    data["end_time"] = 2.0e-6
    res, tree = run_data(data)
    assert res.status == "failed"
    assert "grid tangled" in res.message and "body b" in res.message and "cell (x=" in res.message
    assert "folded" in res.message or "collapsed" in res.message
    assert tree.attrs["status"] == "failed"


def test_output_holds_the_current_grid(run_data):
    """The run file of a moving body holds its current nodes and centroids at every output time
    (their own time axis), the first the undeformed grid, the last the moved one; the XDMF sidecar
    meshes each output time's nodes."""
    body = {"kind": "block", "width": 0.004, "height": 0.004, "cells": [4, 4], "initial_velocity": [300.0, 0.0]}
    data = _finite_scene(body)
    data["end_time"] = 1.0e-6
    data["output"] = {"every_steps": 4}
    res, tree = run_data(data)
    assert res.status == "completed", res.message
    ds = tree["bodies/b"].ds
    assert ds.node_x.dims == ("time", "node_j", "node_i") and ds.cell_x.dims == ("time", "y", "x")
    x0 = np.linspace(0.0, 0.004, 5)
    assert np.array_equal(ds.node_x.isel(time=0).values, np.broadcast_to(x0, (5, 5)))
    moved = ds.node_x.isel(time=-1).values - ds.node_x.isel(time=0).values
    # a uniform translation: every node by 300 m/s times the time reached (round-off: 1e-15 m)
    assert np.allclose(moved, 300.0 * float(ds.time[-1]), rtol=0, atol=1e-15)
    xdmf = res.path.with_suffix(".xdmf").read_text()
    assert xdmf.count('HyperSlab" Dimensions="2 5 5 3"') == ds.sizes["time"]  # the nodes of each time
    assert 'Name="displacement"' not in xdmf  # the mesh is already the deformed one
    import h5py

    with h5py.File(res.path.with_suffix(".nodes.hdf5")) as f:  # the sidecar's nodes, both layers
        xyz = f["bodies/b/node_xyz"][()]
    assert xyz.shape == (ds.sizes["time"], 2, 5, 5, 3)
    for layer in (0, 1):
        np.testing.assert_array_equal(xyz[:, layer, ..., 0], ds.node_x.values)
        np.testing.assert_array_equal(xyz[:, layer, ..., 1], ds.node_y.values)
