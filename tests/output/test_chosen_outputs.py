"""The outputs a user chooses: a history on its own (finer) schedule, probes, a field subset and
float32 storage. The default output is unchanged (bit-identical, checked by the project's
bit-identity check of every shipped scene)."""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from simcontact.output.reader import open_run
from simcontact.runner import run_scenario
from simcontact.scenario import load_scenario, validate
from simcontact.scenario.resources import estimate
from tests.conftest import layer_data
from ..conftest import MACHINING_TOOL_FED, STEEL

VN0, H, CELLS = 10.0, 0.01, 50


@pytest.fixture(scope="module")
def layer_fine_history(tmp_path_factory):
    """The paper's layer test at CFL 1 (exact to round-off), fields every 20 steps, the history
    and two probes (the free face, the mid-plane) every step."""
    data = layer_data(cells=CELLS, cfl=1.0, friction=0.1, vn0=VN0, vt0=5.0, thickness=H, end_contact_times=1.5,
                      every_steps=None)
    data["output"] = {"every_steps": 20, "history_every_steps": 1,
                      "probes": {"face": {"body": "layer", "side": "left", "fields": ["v1", "s11"]},
                                 "mid": {"body": "layer", "point": [H / 2 + 1e-5]}}}
    s = validate(data, "layer.toml")
    res = run_scenario(s, out=tmp_path_factory.mktemp("hist") / "layer.h5")
    assert res.status == "completed", res.message
    tree = open_run(res.path)
    yield s, res, tree
    tree.close()


def test_the_history_has_its_own_schedule(layer_fine_history):
    """history_every_steps = 1 writes a history row after every step, the fields every 20."""
    s, res, tree = layer_fine_history
    h, b = tree["history"].ds, tree["bodies/layer"].ds
    assert list(h.step.values) == list(range(res.steps + 1))
    assert b.sizes["time"] == res.steps // 20 + 1 + (res.steps % 20 != 0)  # + the end state
    assert h.attrs["output_writer"] == "history" and b.attrs["output_writer"] == "fields"


def test_a_fine_history_resolves_the_contact_of_the_layer(layer_fine_history):
    """Against the exact solution (paper, section 3): the force of the wall is Z1 vn0 during the
    contact and zero after it, and the contact ends at tc = 2H/c1, found to one step."""
    s, res, tree = layer_fine_history
    m = s.materials["m"]
    h = tree["history"].ds
    t, fx = h.time.values, h.contact_force_x.values
    dt = t[1] - t[0]
    in_contact = np.abs(fx) > 1e-6 * m.z1 * VN0
    last = t[in_contact].max()
    tc = 2 * H / m.c1
    assert abs(last - tc) <= dt * (1 + 1e-9)  # the last step of contact is within one step of tc
    # CFL 1: the scheme is exact for this wave; measured 2e-15 relative, bound 1e-9
    plateau = np.abs(fx[(t > 2 * dt) & (t < tc - 2 * dt)])
    assert np.allclose(plateau, m.z1 * VN0, rtol=1e-9)


def test_probes_follow_the_exact_layer_waves(layer_fine_history):
    """The free face's velocity is +vn0 until the loading wave arrives (t = H/c1), then -vn0;
    the mid-plane's is +vn0, 0, then -vn0 (waves at H/(2 c1) and 3H/(2 c1))."""
    s, res, tree = layer_fine_history
    m = s.materials["m"]
    h = tree["history"].ds
    t = h.time.values
    dt = t[1] - t[0]
    face = h.face_v1.isel(face_cell=0).values  # a layer's side is one cell
    assert h.face_v1.dims == ("time", "face_cell") and h.face_x.values[0] == pytest.approx(H / CELLS / 2)

    def away(*times):  # two steps clear of each wave's arrival: the cell is crossed in one step
        return np.all([np.abs(t - w) > 2 * dt for w in times], axis=0)

    a = H / m.c1
    # CFL 1 makes the waves exact: measured 1e-15 m/s, bound 1e-9 of vn0
    np.testing.assert_allclose(face[(t < a) & away(a)], VN0, atol=1e-9 * VN0)
    np.testing.assert_allclose(face[(t > a) & away(a)], -VN0, atol=1e-9 * VN0)
    mid = h.mid_v1.values
    assert h.mid_v1.dims == ("time",)
    assert "the cell nearest [0.00501] m" in h.mid_v1.attrs["long_name"]
    w1, w2 = a / 2, 3 * a / 2
    np.testing.assert_allclose(mid[(t < w1) & away(w1)], VN0, atol=1e-9 * VN0)
    np.testing.assert_allclose(mid[(t > w1) & (t < w2) & away(w1, w2)], 0.0, atol=1e-9 * VN0)
    np.testing.assert_allclose(mid[(t > w2) & away(w2)], -VN0, atol=1e-9 * VN0)
    assert set(h.data_vars) >= {f"mid_{n}" for n in ("v1", "v2", "s11", "s22", "s12", "s33", "u1", "u2")}


def test_history_interval_is_due_at_the_first_step_reaching_each_multiple(tmp_path):
    data = layer_data(cells=20, every_steps=None)
    interval = data["end_time"] / 37
    data["output"] = {"every_steps": 1000, "history_interval": interval}
    res = run_scenario(validate(data, "layer.toml"), out=tmp_path / "l.h5")
    with open_run(res.path) as tree:
        t = tree["history"].ds.time.values
        dt = t[2] - t[1]
    k = np.arange(1, t.size - 1)  # the last row is the end state
    assert np.all(t[1:-1] >= k * interval * (1 - 1e-9))
    assert np.all(t[1:-1] - dt < k * interval)
    assert t.size >= 37


@pytest.fixture(scope="module")
def machining_pair(tmp_path_factory):
    """A short, coarse machining run with the default output and with a float32 subset, both
    with a point and a box probe."""
    d = tmp_path_factory.mktemp("subset")
    # the former loading (a tool fed into the strip at x = 15 mm): the box under it yields early
    base = MACHINING_TOOL_FED + ["bodies.specimen.cells=[80, 10]", "end_time=2e-6", "output.interval=5e-7",
            'output.probes.tip={body="specimen", point=[0.0201, 0.0006]}',
            'output.probes.zone={body="specimen", box=[[0.013, 0.0], [0.017, 0.001]], fields=["eps_p", "s22"]}']
    full = load_scenario("configs/machining.toml", base)
    small = load_scenario("configs/machining.toml",
                          base + ['output.fields=["s22", "eps_p"]', 'output.precision="float32"'])
    out = {}
    for name, s in (("full", full), ("small", small)):
        res = run_scenario(s, out=d / f"{name}.h5")
        assert res.status == "completed", res.message
        out[name] = (s, res.path)
    return out


def test_probes_hold_the_field_values_of_their_cells(machining_pair):
    """At every field output time, a probe's value is the field's value in its cells."""
    s, path = machining_pair["full"]
    with open_run(path) as tree:
        b, h = tree["bodies/specimen"].ds, tree["history"].ds
        assert h.sizes["time"] == b.sizes["time"]  # no history schedule: written with the fields
        ix = int(np.argmin(np.abs(b.x.values - 0.0201)))
        iy = int(np.argmin(np.abs(b.y.values - 0.0006)))
        for name in ("v1", "s12", "u2", "eps_p"):
            np.testing.assert_array_equal(h[f"tip_{name}"].values, b[name].values[:, iy, ix])
        zone = h.zone_eps_p
        assert zone.dims == ("time", "zone_cell")
        for j in range(zone.sizes["zone_cell"]):
            x, y = h.zone_x.values[j], h.zone_y.values[j]
            assert 0.013 <= x <= 0.017 and 0 <= y <= 0.001
            jx, jy = int(np.argmin(np.abs(b.x.values - x))), int(np.argmin(np.abs(b.y.values - y)))
            np.testing.assert_array_equal(zone.values[:, j], b.eps_p.values[:, jy, jx])
        # cells of 0.5 mm: x centres 0.01325 ... 0.01675 (8) by y centres 0.00025, 0.00075 (2)
        assert zone.sizes["zone_cell"] == 16
        assert h.zone_eps_p.values.max() > 0  # the box lies under the tool, where it yields


def test_a_float32_field_subset(machining_pair):
    """output.fields keeps only the named body fields, output.precision = float32 stores them
    as float32: the float64 values rounded once, the contacts and the history untouched."""
    s_full, full = machining_pair["full"]
    s_small, small = machining_pair["small"]
    with open_run(full) as a, open_run(small) as b:
        fa, fb = a["bodies/specimen"].ds, b["bodies/specimen"].ds
        assert list(fb.data_vars) == ["s22", "eps_p"]
        assert len(fa.data_vars) == 10 and all(fa[v].dtype == np.float64 for v in fa.data_vars if v != "yielding")
        for v in fb.data_vars:
            assert fb[v].dtype == np.float32
            np.testing.assert_array_equal(fb[v].values, fa[v].values.astype(np.float32))
        np.testing.assert_array_equal(a["contacts/tool"].ds.pressure.values, b["contacts/tool"].ds.pressure.values)
        assert b["history"].ds.tip_s22.dtype == np.float64  # probes keep the computed precision
    # the field data on disk: 2 float32 fields instead of 9 float64 ones and the int8 flags
    def field_bytes(path):
        with h5py.File(path, "r") as f:
            g = f["bodies/specimen"]
            return {k: g[k].id.get_storage_size() for k in g if g[k].ndim == 3}

    cells_times = 80 * 10 * 5  # 5 output times (0 to 2e-6 s every 5e-7 s)
    assert field_bytes(small) == {"s22": 4 * cells_times, "eps_p": 4 * cells_times}
    assert sum(field_bytes(full).values()) == (9 * 8 + 1) * cells_times
    # the estimate follows the choice: it drops at least the field data not written (and the
    # per-dataset overheads of the 8 datasets less)
    drop = estimate(s_full).file_bytes - estimate(s_small).file_bytes
    assert drop >= (9 * 8 + 1 - 2 * 4) * cells_times


def test_probes_on_a_mapped_body_locate_cells_by_centroid(run_data):
    """Probes on a mapped body (a disk, 12 x 12 cells, striking a flat): ``point`` records the cell
    whose centroid is nearest, ``box`` the cells whose centroids lie in it, ``side`` the cells
    along the side; at every output time each probe's values are its cells' field values."""
    data = {"end_time": 2e-6, "materials": {"m": STEEL},
            "bodies": {"d": {"kind": "mapped", "material": "m", "cells": [12, 12], "initial_velocity": [0.0, -10.0],
                             "shape": {"kind": "disk", "center": [0.0, 0.01], "radius": 0.01}}},
            "dies": {"floor": {"kind": "half_plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
            "contacts": {"c": {"body": "d", "side": "bottom", "die": "floor"}},
            "output": {"every_steps": 4, "probes": {
                "tip": {"body": "d", "point": [0.001, 0.0015], "fields": ["s22", "v2"]},
                "zone": {"body": "d", "box": [[-0.004, 0.0], [0.004, 0.004]], "fields": ["s22"]},
                "rim": {"body": "d", "side": "bottom", "fields": ["v2"]}}}}
    res, tree = run_data(data)
    assert res.status == "completed", res.message
    b, h = tree["bodies/d"].ds, tree["history"].ds
    cx, cy = b.cell_x.values, b.cell_y.values  # centroids (y, x)
    k = np.argmin((cx - 0.001) ** 2 + (cy - 0.0015) ** 2)
    iy, ix = np.unravel_index(k, cx.shape)
    for name in ("s22", "v2"):
        np.testing.assert_array_equal(h[f"tip_{name}"].values, b[name].values[:, iy, ix])
    inside = np.argwhere((np.abs(cx) <= 0.004) & (cy >= 0.0) & (cy <= 0.004))
    zone = h.zone_s22
    assert zone.sizes["zone_cell"] == len(inside) > 0
    for j, (jy, jx) in enumerate(inside):
        assert (h.zone_x.values[j], h.zone_y.values[j]) == (cx[jy, jx], cy[jy, jx])
        np.testing.assert_array_equal(zone.values[:, j], b.s22.values[:, jy, jx])
    np.testing.assert_array_equal(h.rim_v2.values, b.v2.values[:, 0, :])
    assert np.abs(h.tip_s22.values).max() > 0  # the probe sits in the loaded zone
