"""Mapped bodies read from gmsh meshes (``shape = {kind = "file", path = "*.msh"}``): the logical
grid found again from a transfinite quadrilateral mesh, the sides where the rule puts them, and a
run on it."""

from __future__ import annotations

import gmsh
import numpy as np
import pytest

from simcontact.geometry.gmsh_grids import load_gmsh_grid
from simcontact.geometry.mapped_grids import GridGeometry, grid_problems

from ..conftest import STEEL


def write_transfinite_mesh(path, outline, cells, reverse=False, recombine=True, move=None):
    """Mesh the four-sided surface ``outline`` with gmsh (a transfinite surface, ``cells = (nx,
    ny)``, recombined into quadrilaterals unless ``recombine`` is false) and write it to ``path``.
    ``outline`` lists the corners counter-clockwise from lower-left; ``("arc", centre)`` after a
    corner makes the side from it to the next corner a circular arc about ``centre``.
    ``reverse``: the surface's normal along -z (gmsh then lists the cells clockwise). ``move``:
    ``(node index, (x, y))``, a node moved after meshing (to fold a cell)."""
    gmsh.initialize(readConfigFiles=False, interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        g = gmsh.model.geo
        corners = [c for c in outline if c[0] != "arc"]
        pts = [g.addPoint(x, y, 0.0) for x, y in corners]
        arcs = {}
        k = -1
        for c in outline:
            if c[0] == "arc":
                arcs[k] = g.addPoint(c[1][0], c[1][1], 0.0)
            else:
                k += 1
        lines = [g.addCircleArc(pts[i], arcs[i], pts[(i + 1) % 4]) if i in arcs else g.addLine(pts[i], pts[(i + 1) % 4])
                 for i in range(4)]
        loop = g.addCurveLoop(lines)
        surface = g.addPlaneSurface([-loop] if reverse else [loop])
        g.synchronize()
        for line, n in zip(lines, (cells[0], cells[1], cells[0], cells[1])):
            gmsh.model.mesh.setTransfiniteCurve(line, n + 1)
        gmsh.model.mesh.setTransfiniteSurface(surface)
        if recombine:
            gmsh.model.mesh.setRecombine(2, surface)
        gmsh.model.mesh.generate(2)
        if move is not None:
            tags, xyz, _ = gmsh.model.mesh.getNodes()
            k = int(np.argmin(np.hypot(xyz[0::3] - move[0][0], xyz[1::3] - move[0][1])))
            gmsh.model.mesh.setNode(int(tags[k]), [move[1][0], move[1][1], 0.0], [])
        gmsh.write(str(path))
    finally:
        gmsh.finalize()
    return path


RECTANGLE = [(0.0, 0.0), (0.02, 0.0), (0.02, 0.01), (0.0, 0.01)]


@pytest.mark.parametrize("reverse", [False, True])
def test_transfinite_rectangle_gives_the_block_grid(tmp_path, reverse):
    """A 20 x 10 mm rectangle meshed transfinite with 8 x 4 quadrilaterals, its surface's normal
    along +z or -z (the cells listed counter-clockwise or clockwise): the node array is the
    block's uniform grid, i = 0 at the lower-left corner and i along +x, to 1e-13 m (gmsh's
    transfinite interpolation puts the nodes within 2.6e-14 m of it, measured: 1e-12 of the
    size)."""
    a = load_gmsh_grid(str(write_transfinite_mesh(tmp_path / "r.msh", RECTANGLE, (8, 4), reverse=reverse)))
    X, Y = np.meshgrid(np.linspace(0.0, 0.02, 9), np.linspace(0.0, 0.01, 5))
    assert a.shape == (2, 5, 9)
    assert np.allclose(a[0], X, rtol=0, atol=1e-13) and np.allclose(a[1], Y, rtol=0, atol=1e-13)


def test_transfinite_ring_sector_has_its_nodes_on_the_circles(tmp_path):
    """A quarter annulus (radii 5 and 10 mm, arcs as gmsh circle arcs) meshed 6 x 4: the grid is
    valid, the inner and outer sides' nodes lie on their circles (to 1e-15 m), and the area is
    that of the polygon of 6 equal chords, 3 sin(15 deg) (R^2 - r^2), to 1e-12 (gmsh spaces a
    transfinite arc's nodes evenly in angle; the cells' straight sides make the polygon)."""
    r, R = 0.005, 0.01
    outline = [(r, 0.0), (R, 0.0), ("arc", (0.0, 0.0)), (0.0, R), (0.0, r), ("arc", (0.0, 0.0))]
    a = load_gmsh_grid(str(write_transfinite_mesh(tmp_path / "s.msh", outline, (4, 6))))
    assert a.shape == (2, 5, 7)  # i along the arcs (6 cells), j along the rays (4)
    X, Y = a
    assert grid_problems(X, Y, "s") == []
    radius = np.hypot(X, Y)
    # the corner of smallest x + y is (0, r): i runs along the inner arc there
    assert np.allclose(radius[0], r, rtol=0, atol=1e-15) and np.allclose(radius[-1], R, rtol=0, atol=1e-15)
    area = GridGeometry.of(X, Y).area.sum()
    assert area == pytest.approx(3 * np.sin(np.radians(15.0)) * (R * R - r * r), rel=1e-12)


def test_run_on_a_gmsh_mesh_is_the_rotated_rectangle_run(tmp_path, run_data, monkeypatch):
    """A body on a gmsh mesh of a rectangle (8 x 4 cells) striking a half-plane obliquely with
    friction 0.3, on its bottom side, runs as the same body given as a ``rotated_rectangle``
    (angle 0): every field equal to 1e-9 of its scale (node round-off ~1e-18 m, turned into
    ~1e-11 m/s by the gap term gap / dt of the contact)."""
    monkeypatch.chdir(tmp_path)
    write_transfinite_mesh(tmp_path / "plate.msh", RECTANGLE, (8, 4))

    def scene(shape):
        return {"end_time": 2e-6, "materials": {"m": STEEL},
                "bodies": {"b": {"kind": "mapped", "material": "m", "shape": shape, "initial_velocity": [3.0, -6.0],
                                 **({} if shape["kind"] == "file" else {"cells": [8, 4]})}},
                "dies": {"floor": {"kind": "half_plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
                "contacts": {"c": {"body": "b", "side": "bottom", "die": "floor", "friction": 0.3}},
                "solver": {"cfl": 0.9}, "output": {"every_steps": 5}}

    res, tree = run_data(scene({"kind": "file", "path": "plate.msh"}))
    assert res.status == "completed", res.message
    _, ref = run_data(scene({"kind": "rotated_rectangle", "width": 0.02, "height": 0.01}))
    got, want = tree["bodies/b"].ds.isel(time=-1), ref["bodies/b"].ds.isel(time=-1)
    for k in ("v1", "v2", "s11", "s22", "s12"):
        assert np.abs(got[k].values - want[k].values).max() <= 1e-9 * np.abs(want[k].values).max(), k
    assert float(tree["contacts/c"].ds.pressure.max()) > 0.0
