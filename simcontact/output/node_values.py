"""The XDMF sidecar's own data: node displacements of the 2D bodies, and mapped bodies' nodes.

ParaView's *Warp By Vector* moves the points of a mesh by a *point* vector, and a run stores its
displacement at the cell centres. So that the warp works on the sidecar as it is, ``simcontact
xdmf`` writes beside the sidecar a small HDF5 file ``RUN.nodes.hdf5`` (not ``.h5``: a folder of
runs globbed by ``simcontact collect`` must not pick it up) holding, per 2D body,

* ``node_displacement`` (time, 2, ny + 1, nx + 1, 2), m, float32: the displacement (u1, u2) at
  each corner, the mean of the cells that share it (1, 2 or 4), which is what ParaView's *Cell
  Data to Point Data* computes on a structured grid; twice, for the two node layers (z = 0) of
  the mesh VTK is given (it reads no cell data on a mesh one node thick). float32 is display
  precision (7 digits of a displacement that is itself a cell mean); the run file keeps the
  float64 cell values;
* for a mapped body, ``node_xyz`` (2, ny + 1, nx + 1, 3), m, float64: its grid's nodes on the
  two layers; on a moving grid (finite mode) with a time axis first, the current nodes of each
  output time, and no ``node_displacement`` (the mesh is already the deformed one).

The run file is never written to. The nodes file costs 16 bytes per node and output time (about
a quarter of a run file with its default fields, 2 of its 12 bytes per cell and time).
"""

from __future__ import annotations

import os
from pathlib import Path

import h5py
import numpy as np

__all__ = ["NODE_DTYPE", "cell_to_node", "nodes_path", "write_node_values"]

#: node displacements, per output time: display precision (see the module docstring)
NODE_DTYPE = np.dtype("f4")


def nodes_path(sidecar: str | os.PathLike[str]) -> Path:
    """``runs/x.xdmf`` -> ``runs/x.nodes.hdf5``."""
    return Path(sidecar).with_suffix(".nodes.hdf5")


def cell_to_node(cells: np.ndarray) -> np.ndarray:
    """Cell values ``(..., ny, nx)`` -> node values ``(..., ny + 1, nx + 1)``: each node the mean
    of the (1, 2 or 4) cells it is a corner of. Same units as ``cells``."""
    cells = np.asarray(cells, dtype="f8")
    ny, nx = cells.shape[-2:]
    total = np.zeros(cells.shape[:-2] + (ny + 1, nx + 1))
    count = np.zeros((ny + 1, nx + 1))
    for dj in (0, 1):
        for di in (0, 1):
            total[..., dj:dj + ny, di:di + nx] += cells
            count[dj:dj + ny, di:di + nx] += 1.0
    return total / count


def write_node_values(target: Path, bodies: dict[str, tuple[tuple[h5py.Dataset, h5py.Dataset] | None,
                                                            h5py.Dataset | None, h5py.Dataset | None]],
                      n: int) -> None:
    """Write ``target`` (atomically: a temporary file renamed over it).

    ``bodies``: name -> (nodes, u1, u2): a mapped body's grid nodes ``(node_x, node_y)`` in m,
    ``(ny + 1, nx + 1)`` each or with a time axis first on a moving grid (None for a
    rectangle), and the run's cell displacement datasets ``(time, ny, nx)`` in m (None where
    the run did not store them or the grid moves); ``n`` the complete output times to convert
    (one at a time, so memory stays one field's)."""
    tmp = target.with_name(f".{target.name}.tmp")
    with h5py.File(tmp, "w") as f:
        f.attrs["content"] = "node displacements (and mapped bodies' nodes) of the XDMF sidecar beside it"
        for name, (nodes, u1, u2) in bodies.items():
            g = f.create_group(f"bodies/{name}")
            if nodes is not None:
                node_x, node_y = nodes
                moving = node_x.ndim == 3
                shape = node_x.shape[-2:]
                ds = g.create_dataset("node_xyz", shape=((n,) if moving else ()) + (2, *shape, 3), dtype="f8")
                ds.attrs["units"] = "m"
                xyz = np.zeros((2, *shape, 3))
                for k in range(n if moving else 1):
                    xyz[..., 0] = node_x[k] if moving else node_x[()]
                    xyz[..., 1] = node_y[k] if moving else node_y[()]
                    if moving:
                        ds[k] = xyz
                    else:
                        ds[...] = xyz
            if u1 is None or u2 is None:
                continue
            ny, nx = u1.shape[1:]
            ds = g.create_dataset("node_displacement", shape=(n, 2, ny + 1, nx + 1, 2), dtype=NODE_DTYPE)
            ds.attrs["units"] = "m"
            ds.attrs["long_name"] = "displacement (u1, u2) at the cell corners: mean of the cells sharing the corner"
            corner = np.zeros((2, ny + 1, nx + 1, 2))
            for k in range(n):
                corner[..., 0] = cell_to_node(u1[k])
                corner[..., 1] = cell_to_node(u2[k])
                ds[k] = corner
    os.replace(tmp, target)
