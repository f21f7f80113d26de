"""The XDMF sidecar, read back by VTK's own XDMF reader (what ParaView uses)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from simcontact.cli import app
from simcontact.runner import run_scenario
from simcontact.scenario import validate
from simcontact.output import xdmf as xdmf_mod
from simcontact.output.node_values import cell_to_node, nodes_path
from simcontact.output.xdmf import sidecar_path, write_sidecar_or_warn, write_xdmf

from ..conftest import layer_data

vtk_xdmf = pytest.importorskip("vtkmodules.vtkIOXdmf2", reason="the vtk wheel is in the test extra")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline  # noqa: E402


def read_with_vtk(path):
    """(reader, time steps) of a sidecar opened with vtkXdmfReader."""
    reader = vtk_xdmf.vtkXdmfReader()
    reader.SetFileName(str(path))
    reader.UpdateInformation()
    steps = reader.GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    return reader, np.array(steps if steps is not None else [])


def block_at(reader, t, index=0):
    reader.UpdateTimeStep(t)
    out = reader.GetOutputDataObject(0)
    assert out.GetNumberOfBlocks() >= index + 1
    return out.GetBlock(index)


def three_times(n):
    """The first, a middle and the last output time."""
    return sorted({0, n // 2, n - 1})


@pytest.mark.parametrize("key", ["1d", "2d"])
def test_vtk_sees_the_cells_of_the_body_with_their_fields(runs, key, capfd):
    """VTK's reader sees nx * ny cells whose bounds are the body's, every field as cell data
    equal to the file's at three output times, and the displacement as one 3-vector."""
    h5 = runs[key]
    side = sidecar_path(h5)
    assert side.exists()  # the runner wrote it at the end of the run
    write_xdmf(h5)  # and the command rewrites it the same way
    body = "layer" if key == "1d" else "b"
    with h5py.File(h5, "r") as f:
        g = f[f"bodies/{body}"]
        times = g["time"][:]
        fields = {n: g[n][:] for n in g if g[n].ndim >= 2 and g[n].maxshape[0] is None}
    assert {"v1", "s12", "u1", "u2"} <= set(fields)
    assert key == "1d" or {"eps_p", "yielding"} <= set(fields)  # the plastic block has int8 flags
    if key == "1d":  # the layer: 20 cells across 0.01 m from x = 0
        nx, ny, body_bounds = 20, 1, (0.0, 0.01, 0.0, 0.0)
    else:  # block_data(): 8 x 5 cells, 0.04 x 0.02 m from the origin (-0.02, 0.01)
        nx, ny, body_bounds = 8, 5, (-0.02, 0.02, 0.01, 0.03)

    reader, steps = read_with_vtk(side)
    np.testing.assert_array_equal(steps, times)
    assert len(steps) > 3
    for k in three_times(len(steps)):
        grid = block_at(reader, steps[k])
        assert grid.GetClassName() == "vtkRectilinearGrid"
        assert grid.GetNumberOfCells() == nx * ny
        # the corners: exact to the round-off of origin + i * dx (1e-15 m on a 0.04 m body)
        np.testing.assert_allclose(grid.GetBounds(), (*body_bounds, 0.0, 0.0), rtol=0, atol=1e-15)
        cd = grid.GetCellData()
        names = {cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())}
        assert names == set(fields) | ({"displacement"} if key == "1d" else set())
        for name, values in fields.items():
            got = vtk_to_numpy(cd.GetArray(name))
            assert got.dtype == values.dtype, name
            np.testing.assert_array_equal(got, values[k].reshape(-1), err_msg=f"{name} at step {k}")
        if key == "1d":  # a layer: the cell vector
            u = vtk_to_numpy(cd.GetArray("displacement"))
            assert u.shape == (nx * ny, 3)
            np.testing.assert_array_equal(u, np.stack([fields["u1"][k].reshape(-1), fields["u2"][k].reshape(-1),
                                                       np.zeros(nx * ny)], axis=1))
        else:  # a 2D body: a point vector at the corners, on both node layers
            u = vtk_to_numpy(grid.GetPointData().GetArray("displacement")).reshape(2, ny + 1, nx + 1, 3)
            for comp in (0, 1):
                corner = cell_to_node(fields[f"u{comp + 1}"][k])
                # float32 storage: 6e-8 relative (half an ulp), of the largest displacement
                scale = max(np.abs(corner).max(), 1e-300)
                np.testing.assert_allclose(u[..., comp], np.broadcast_to(corner, u.shape[:3]), rtol=0,
                                           atol=6e-8 * scale)
            assert np.all(u[..., 2] == 0.0)
    assert np.abs(fields["u1"][-1]).max() > 0  # not a trivial check
    if key == "2d":
        assert fields["yielding"].max() == 1 and fields["s12"].std() > 0
        j, i = 3, 6  # an off-diagonal cell of the non-square grid: x fastest in VTK's order
        dx, dy = 0.04 / nx, 0.02 / ny
        # Warp By Vector on the sidecar's grid as it is (displacement: a point vector)
        from vtkmodules.vtkCommonDataModel import vtkDataObject
        from vtkmodules.vtkFiltersCore import vtkCellDataToPointData
        from vtkmodules.vtkFiltersGeneral import vtkWarpVector

        warp = vtkWarpVector()
        warp.SetInputData(grid)
        warp.SetInputArrayToProcess(0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, "displacement")
        warp.Update()
        warped = warp.GetOutput()
        assert warped.GetNumberOfCells() == nx * ny
        # every corner moved by its displacement
        moved = vtk_to_numpy(warped.GetPoints().GetData()) - _points_of(grid)
        np.testing.assert_allclose(moved, vtk_to_numpy(grid.GetPointData().GetArray("displacement")),
                                   rtol=0, atol=1e-15)
        # the corner values are what ParaView's Cell Data to Point Data gives from the cells
        to_points = vtkCellDataToPointData()
        to_points.SetInputData(grid)
        to_points.Update()
        for comp in ("u1", "u2"):
            vtk_mean = vtk_to_numpy(to_points.GetOutput().GetPointData().GetArray(comp))
            ours = vtk_to_numpy(grid.GetPointData().GetArray("displacement"))[:, int(comp[1]) - 1]
            np.testing.assert_allclose(ours, vtk_mean, rtol=0, atol=6e-8 * np.abs(vtk_mean).max())
        c = i + nx * j
        box = [0.0] * 6
        grid.GetCellBounds(c, box)  # VTK's cell c is the file's cell (j, i): same corners
        np.testing.assert_allclose(box[:4], (-0.02 + i * dx, -0.02 + (i + 1) * dx, 0.01 + j * dy, 0.01 + (j + 1) * dy),
                                   rtol=0, atol=1e-15)
        assert vtk_to_numpy(grid.GetCellData().GetArray("s11"))[c] == fields["s11"][-1, j, i]
    # VTK read every array without an error on the way (HDF5 or XDMF diagnostics on stderr)
    err = capfd.readouterr().err
    assert "HDF5-DIAG" not in err and "XDMF Error" not in err and "ERR|" not in err, err[-2000:]


def _points_of(grid):
    """The points (n, 3) of any VTK grid, m."""
    return np.array([grid.GetPoint(i) for i in range(grid.GetNumberOfPoints())])


def test_contact_points_are_a_polyline_with_their_fields(runs):
    """The contact of the 2D run is one polyline through its points (undeformed), with every
    per-point field as point data equal to the file's at three output times."""
    h5 = runs["2d"]
    with h5py.File(h5, "r") as f:
        g = f["contacts/c"]
        px, py = g["point_x"][:], g["point_y"][:]
        fields = {n: g[n][:] for n in ("pressure", "shear", "gap", "slip_velocity", "state", "iterations")}
    reader, steps = read_with_vtk(sidecar_path(h5))
    for k in three_times(len(steps)):
        line = block_at(reader, steps[k], index=1)
        assert line.GetNumberOfCells() == 1 and line.GetCellType(0) == 4  # VTK_POLY_LINE
        assert line.GetCell(0).GetNumberOfPoints() == px.size == 8  # the top side's 8 faces
        pts = vtk_to_numpy(line.GetPoints().GetData())
        np.testing.assert_array_equal(pts, np.stack([px, py, np.zeros_like(px)], axis=1))
        pd = line.GetPointData()
        for name, values in fields.items():
            np.testing.assert_array_equal(vtk_to_numpy(pd.GetArray(name)), values[k], err_msg=f"{name}, {k}")
    assert fields["pressure"].max() > 0 and set(np.unique(fields["state"])) > {0}  # the tool touched


def test_sidecar_structure(runs):
    root = ET.parse(sidecar_path(runs["2d"])).getroot()
    series = root.find("Domain/Grid")
    assert series.get("GridType") == "Collection" and series.get("CollectionType") == "Temporal"
    steps = series.findall("Grid")
    with h5py.File(runs["2d"], "r") as f:
        assert len(steps) == f["bodies/b/time"].shape[0]
        ny, nx = f["bodies/b/v1"].shape[1:]
    for step in steps[:2]:
        assert step.get("CollectionType") == "Spatial" and step.find("Time") is not None
        grid, contact = step.findall("Grid")
        assert grid.get("Name") == "b" and contact.get("Name") == "c"
        assert grid.find("Topology").attrib == {"TopologyType": "3DRectMesh", "Dimensions": f"2 {ny + 1} {nx + 1}"}
        assert grid.find("Geometry").get("GeometryType") == "VXVYVZ"
        centers = {a.get("Name"): a.get("Center") for a in grid.findall("Attribute")}
        assert centers.pop("displacement") == "Node" and set(centers.values()) == {"Cell"}
        hdf = grid.find("Attribute/DataItem/DataItem[@Format='HDF']")
        assert hdf.text == "2d.h5:/bodies/b/v1"  # relative to the sidecar: the files can move
        disp = grid.find("Attribute[@Name='displacement']/DataItem/DataItem[@Format='HDF']")
        assert disp.text == "2d.nodes.hdf5:/bodies/b/node_displacement"
        assert contact.find("Topology").get("TopologyType") == "Polyline"
    assert nodes_path(sidecar_path(runs["2d"])).exists()


def test_one_block_per_body_inside_each_time_step(tmp_path):
    data = layer_data(cells=10, every_steps=10)
    data["bodies"]["second"] = dict(data["bodies"]["layer"], cells=7, position=-0.02)
    res = run_scenario(validate(data, "two.toml"), out=tmp_path / "two.h5")
    reader, steps = read_with_vtk(sidecar_path(res.path))
    reader.UpdateTimeStep(steps[-1])
    out = reader.GetOutputDataObject(0)
    assert out.GetNumberOfBlocks() == 3  # the two bodies, then the contact's polyline
    sizes = sorted(out.GetBlock(i).GetNumberOfCells() for i in range(2))
    assert sizes == [7, 10]
    with h5py.File(res.path, "r") as f:
        for i in range(2):
            name = out.GetMetaData(i).Get(out.NAME()).split("[")[0]  # VTK appends "[step]"
            v = vtk_to_numpy(out.GetBlock(i).GetCellData().GetArray("v1"))
            np.testing.assert_array_equal(v, f[f"bodies/{name}/v1"][-1])


def test_sidecar_failure_only_warns(tmp_path, monkeypatch):
    def broken(*_a, **_k):
        raise RuntimeError("disk full")

    monkeypatch.setattr(xdmf_mod, "write_xdmf", broken)
    with pytest.warns(RuntimeWarning, match="XDMF sidecar.*disk full"):
        res = run_scenario(validate(layer_data(cells=10, every_steps=10), "w.toml"), out=tmp_path / "w.h5")
    assert res.status == "completed"
    with h5py.File(res.path, "r") as f:
        assert f.attrs["status"] == "completed"
    assert not sidecar_path(res.path).exists()
    monkeypatch.undo()
    not_a_run = tmp_path / "x.h5"
    not_a_run.write_bytes(b"not hdf5")
    with pytest.warns(RuntimeWarning, match="could not write the XDMF sidecar"):
        assert write_sidecar_or_warn(not_a_run) is None


def test_cli_xdmf(runs, tmp_path):
    out = tmp_path / "elsewhere" / "view.xdmf"
    r = CliRunner().invoke(app, ["xdmf", str(runs["1d"]), "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "wrote" in r.output and "output times" in r.output
    reader, steps = read_with_vtk(out)  # the HDF5 path is relative to the sidecar's folder
    assert block_at(reader, steps[-1]).GetNumberOfCells() == 20
    r = CliRunner().invoke(app, ["xdmf", str(tmp_path / "missing.h5")])
    assert r.exit_code == 2 and "no such file" in r.output


def test_mapped_body_is_a_curvilinear_mesh_of_its_nodes(tmp_path):
    """A mapped body (a disk) is a VTK structured grid whose points are the grid's nodes stored
    in the run file (z = 0), whose nx * ny cells carry its fields, exactly, and the displacement
    vector; `simcontact plot` draws it on its deformed grid."""
    from ..conftest import STEEL

    data = {"end_time": 3e-7, "materials": {"m": STEEL},
            "bodies": {"d": {"kind": "mapped", "material": "m", "cells": [10, 10], "initial_velocity": [1.0, -2.0],
                             "shape": {"kind": "disk", "center": [0.0, 0.0], "radius": 0.005}}},
            "output": {"every_steps": 2}}
    res = run_scenario(validate(data, "disk.toml"), out=tmp_path / "disk.h5")
    assert res.status == "completed"
    reader, steps = read_with_vtk(sidecar_path(res.path))
    reader.UpdateTimeStep(steps[-1])
    grid = reader.GetOutputDataObject(0).GetBlock(0)
    assert grid.GetClassName() == "vtkStructuredGrid"
    assert grid.GetNumberOfCells() == 100
    pts = vtk_to_numpy(grid.GetPoints().GetData()).reshape(2, 11, 11, 3)  # two node layers at z = 0
    with h5py.File(res.path) as f:
        g = f["bodies/d"]
        for layer in pts:
            np.testing.assert_array_equal(layer[..., 0], g["node_x"][()])
            np.testing.assert_array_equal(layer[..., 1], g["node_y"][()])
        assert np.all(pts[..., 2] == 0.0)
        np.testing.assert_array_equal(vtk_to_numpy(grid.GetCellData().GetArray("v2")), g["v2"][-1].ravel())
        u = vtk_to_numpy(grid.GetPointData().GetArray("displacement")).reshape(2, 11, 11, 3)
        for comp in (0, 1):  # the corner means of the cells, in float32 (6e-8 relative)
            corner = cell_to_node(g[f"u{comp + 1}"][-1])
            assert np.abs(corner).max() > 0
            np.testing.assert_allclose(u[0, ..., comp], corner, rtol=0, atol=6e-8 * np.abs(corner).max())
            np.testing.assert_array_equal(u[1, ..., comp], u[0, ..., comp])
        assert g["node_x"].shape == (11, 11) and g["cell_area"][()].sum() > 0
    out = tmp_path / "disk.png"
    r = CliRunner().invoke(app, ["plot", str(res.path), "--field", "v2", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert out.stat().st_size > 0
