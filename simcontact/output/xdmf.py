"""``simcontact xdmf RUN``: an XDMF sidecar so that ParaView / VisIt open a run's fields.

The sidecar ``RUN.xdmf`` sits beside ``RUN.h5`` and holds no data, only references into it
(and the cell corners, written inline):

* one temporal collection over the output times; in each time step a spatial collection with
  one grid per body and one per contact (VTK's ``vtkXdmfReader`` turns it into one block each);
* each body is a ``3DRectMesh`` of its cells' corners, ``2 (ny+1) (nx+1)`` nodes (``2 2 (nx+1)``
  for a 1D layer) with ``VXVYVZ`` geometry: x and y from the CF ``x_bounds`` / ``y_bounds`` of
  the file, z two nodes at 0 (VTK reads no cell data on a mesh one node thick; VTK places a
  ``2DCoRectMesh`` in the wrong plane, docs/output.md). So VTK sees nx * ny cells whose bounds
  are the body's. A mapped (curvilinear) body is a ``2DSMesh`` of its grid's nodes (``node_x``,
  ``node_y`` in its group; on a moving grid, finite mode, those of each output time) with ``X_Y``
  geometry, its fields as cell data on it;
* each float / int field of ``/bodies/<name>`` along ``(time, y, x)`` or ``(time, x)`` is a cell
  attribute whose data is a ``HyperSlab`` selecting one output time of the HDF5 dataset, and
  ``displacement`` the vector ``(u1, u2, 0)`` (a ``JOIN`` of the two slabs);
* each contact is one polyline through its points (``point_x``, ``point_y``, undeformed), its
  per-point fields as point attributes.

Only complete output times are listed (a killed run's half-written last one is left out). The
HDF5 file is named by its file name, relative to the sidecar, so the pair can be moved together.
A killed run's file still carries the SWMR "open for writing" flags, which ParaView's HDF5
refuses: ``simcontact repair RUN`` clears them.
"""

from __future__ import annotations

import os
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from .writer import TIME
from .reader import complete_lengths, open_readable, time_groups, time_variables

__all__ = ["XdmfResult", "sidecar_path", "write_sidecar_or_warn", "write_xdmf"]

# numpy dtype -> XDMF (NumberType, Precision)
_NUMBER_TYPES = {
    ("f", 4): ("Float", "4"), ("f", 8): ("Float", "8"),
    ("i", 1): ("Char", "1"), ("u", 1): ("UChar", "1"),
    ("i", 2): ("Short", "2"), ("u", 2): ("UShort", "2"),
    ("i", 4): ("Int", "4"), ("u", 4): ("UInt", "4"),
    ("i", 8): ("Int", "8"), ("u", 8): ("UInt", "8"),
}


@dataclass
class XdmfResult:
    path: Path  # the sidecar written
    times: int  # output times listed
    bodies: list[str]
    fields: dict[str, list[str]]  # body or contact -> attributes written
    plain_readable: bool  # false: the HDF5 file needs `simcontact repair` before ParaView opens it
    contacts: list[str] = field(default_factory=list)


def sidecar_path(run: str | os.PathLike[str]) -> Path:
    """``runs/x.h5`` -> ``runs/x.xdmf``."""
    return Path(run).with_suffix(".xdmf")


def _number_type(dtype: np.dtype) -> tuple[str, str] | None:
    return _NUMBER_TYPES.get((dtype.kind, dtype.itemsize))


def _data_item(parent: ET.Element, dims: tuple[int, ...], dtype: np.dtype, fmt: str, text: str) -> ET.Element:
    number_type, precision = _number_type(dtype)
    item = ET.SubElement(parent, "DataItem", Dimensions=" ".join(str(d) for d in dims),
                         NumberType=number_type, Precision=precision, Format=fmt)
    item.text = text
    return item


@dataclass
class _Body:
    name: str
    group: str  # "bodies/<name>"
    #: the nodes of the cells' corners, m: x (nx + 1,), y (ny + 1,) or None for a layer (a line
    #: of nx cells); empty for a mapped body, whose nodes are its group's node_x, node_y
    x_nodes: np.ndarray
    y_nodes: np.ndarray | None
    nx: int
    ny: int
    fields: list[tuple[str, tuple[int, ...], np.dtype]]  # name, full shape (time first), dtype
    curvilinear: bool = False  # a mapped body: cell_x, cell_y (ny, nx) are its points
    #: a moving grid (finite mode): node_x, node_y have a time axis, the mesh of output time k is theirs
    moving: bool = False
    node_dtype: np.dtype = np.dtype("f8")


@dataclass
class _Contact:
    name: str
    group: str  # "contacts/<name>"
    n: int  # contact points
    fields: list[tuple[str, tuple[int, ...], np.dtype]]


def _nodes(g: h5py.Group, axis: str) -> np.ndarray:
    """The cell corners along ``axis``: from its CF bounds, or (a file without them) halfway
    between the cell centres, the ends half a cell beyond the outer centres."""
    c = np.asarray(g[axis][:], dtype="f8")
    if f"{axis}_bounds" in g:
        b = np.asarray(g[f"{axis}_bounds"][:], dtype="f8")
        return np.append(b[:, 0], b[-1, 1])
    if c.size == 1:
        raise ValueError(f"{g.name}/{axis}: one cell and no bounds: the cell's size is unknown")
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def _series_fields(g: h5py.Group, shape: tuple[int, ...]) -> list[tuple[str, tuple[int, ...], np.dtype]]:
    """The time series of ``g`` whose values at one time have ``shape``, as (name, shape, dtype)."""
    out = []
    for name, ds in time_variables(g).items():
        if _number_type(ds.dtype) is None or ds.dtype.kind not in "fiu" or ds.shape[1:] != shape:
            continue
        out.append((name, tuple(int(n) for n in ds.shape), ds.dtype))
    return out


def _groups(f: h5py.File) -> tuple[list[_Body], list[_Contact]]:
    bodies, contacts = [], []
    for path, g in time_groups(f).items():
        parts = path.split("/")
        if len(parts) != 2:
            continue
        if parts[0] == "bodies" and "node_x" in g and "node_y" in g:  # a mapped body: its grid's nodes
            moving = g["node_x"].ndim == 3  # (time, nodes j, nodes i): the current grid (finite mode)
            ny, nx = (int(n) - 1 for n in g["node_x"].shape[-2:])
            bodies.append(_Body(parts[1], path, np.zeros(0), None, nx, ny, _series_fields(g, (ny, nx)),
                                curvilinear=True, moving=moving,
                                node_dtype=g["node_x"].dtype))
        elif parts[0] == "bodies" and "x" in g:
            x_nodes = _nodes(g, "x")
            y_nodes = _nodes(g, "y") if "y" in g else None
            nx = x_nodes.size - 1
            ny = y_nodes.size - 1 if y_nodes is not None else 1
            shape = (ny, nx) if y_nodes is not None else (nx,)
            bodies.append(_Body(parts[1], path, x_nodes, y_nodes, nx, ny, _series_fields(g, shape)))
        elif parts[0] == "contacts" and "point_x" in g and "point_y" in g:
            n = int(g["point_x"].shape[0])
            contacts.append(_Contact(parts[1], path, n, _series_fields(g, (n,))))
    return bodies, contacts


def _inline(parent: ET.Element, values: np.ndarray) -> ET.Element:
    """Values written into the sidecar itself (float64, shortest round-trip text)."""
    values = np.asarray(values, dtype="f8")
    return _data_item(parent, (values.size,), values.dtype, "XML", " ".join(repr(float(v)) for v in values))


def _slab(parent: ET.Element, h5name: str, group: str, name: str, shape: tuple[int, ...], dtype: np.dtype,
          k: int, dims: str) -> ET.Element:
    """A ``HyperSlab`` selecting output time ``k`` of ``/group/name`` (shape: time first); its
    own Dimensions are ``dims`` (the values one grid needs, in the order VTK reads them)."""
    slab = ET.SubElement(parent, "DataItem", ItemType="HyperSlab", Type="HyperSlab", Dimensions=dims)
    rank = len(shape)
    sel = ET.SubElement(slab, "DataItem", Dimensions=f"3 {rank}", NumberType="Int", Format="XML")
    sel.text = " ".join([" ".join([str(k)] + ["0"] * (rank - 1)),  # start
                         " ".join(["1"] * rank),  # stride
                         " ".join(str(c) for c in (1, *shape[1:]))])  # count
    _data_item(slab, shape, dtype, "HDF", f"{h5name}:/{group}/{name}")
    return slab


def _body_grid(parent: ET.Element, h5name: str, body: _Body, k: int) -> list[str]:
    """One body at output time ``k``: a rectilinear mesh of the cells' corners (nx * ny cells,
    bounds = the body), every field as cell data, the displacement (u1, u2, 0) as a vector."""
    grid = ET.SubElement(parent, "Grid", Name=body.name, GridType="Uniform")
    if body.curvilinear:
        # a mapped body: a structured grid of its nodes (VTK reads cell data on a 2DSMesh)
        ET.SubElement(grid, "Topology", TopologyType="2DSMesh", Dimensions=f"{body.ny + 1} {body.nx + 1}")
        geom = ET.SubElement(grid, "Geometry", GeometryType="X_Y")
        nodes = (body.ny + 1, body.nx + 1)
        for axis in ("x", "y"):
            if body.moving:  # the grid of output time k
                _slab(geom, h5name, body.group, f"node_{axis}", (body.fields[0][1][0], *nodes), body.node_dtype, k,
                      f"{nodes[0]} {nodes[1]}")
            else:
                _data_item(geom, nodes, np.dtype("f8"), "HDF", f"{h5name}:/{body.group}/node_{axis}")
        return _cell_fields(grid, h5name, body, k, f"{body.ny} {body.nx}")
    # two nodes at z = 0 (and at y = 0 for a layer): VTK reads no cell data on a mesh one node
    # thick, and the zero-thickness cells keep the bounds those of the body
    y_nodes = body.y_nodes if body.y_nodes is not None else np.zeros(2)
    ET.SubElement(grid, "Topology", TopologyType="3DRectMesh", Dimensions=f"2 {y_nodes.size} {body.nx + 1}")
    geom = ET.SubElement(grid, "Geometry", GeometryType="VXVYVZ")
    _inline(geom, body.x_nodes)
    _inline(geom, y_nodes)
    _inline(geom, np.zeros(2))
    cells = f"1 {body.ny} {body.nx}"  # a layer: "1 1 nx" (with "1 nx" VTK reads one value)
    return _cell_fields(grid, h5name, body, k, cells)


def _cell_fields(grid: ET.Element, h5name: str, body: _Body, k: int, cells: str) -> list[str]:
    """Every field of ``body`` at output time ``k`` as cell data of ``grid`` (``cells``: the
    Dimensions VTK reads them in), and the displacement (u1, u2, 0) as a vector."""
    written = []
    shapes = {}
    for name, shape, dtype in body.fields:
        attr = ET.SubElement(grid, "Attribute", Name=name, AttributeType="Scalar", Center="Cell")
        _slab(attr, h5name, body.group, name, shape, dtype, k, cells)
        shapes[name] = (shape, dtype)
        written.append(name)
    if "u1" in shapes and "u2" in shapes:  # Warp By Vector reads it as it is
        attr = ET.SubElement(grid, "Attribute", Name="displacement", AttributeType="Vector", Center="Cell")
        join = ET.SubElement(attr, "DataItem", ItemType="Function", Function="JOIN($0, $1, 0 * $1)",
                             Dimensions=f"{cells} 3")
        for name in ("u1", "u2"):
            _slab(join, h5name, body.group, name, *shapes[name], k, cells)
        written.append("displacement")
    return written


def _contact_grid(parent: ET.Element, h5name: str, contact: _Contact, k: int) -> list[str]:
    """One contact at output time ``k``: its points (undeformed positions) joined in order into
    one polyline, every per-point field as point data."""
    grid = ET.SubElement(parent, "Grid", Name=contact.name, GridType="Uniform")
    topo = ET.SubElement(grid, "Topology", TopologyType="Polyline", NumberOfElements="1",
                         NodesPerElement=str(contact.n))
    _data_item(topo, (1, contact.n), np.dtype("i4"), "XML", " ".join(str(i) for i in range(contact.n)))
    geom = ET.SubElement(grid, "Geometry", GeometryType="X_Y_Z")
    for axis in ("x", "y"):
        _data_item(geom, (contact.n,), np.dtype("f8"), "HDF", f"{h5name}:/{contact.group}/point_{axis}")
    _inline(geom, np.zeros(contact.n))
    written = []
    for name, shape, dtype in contact.fields:
        attr = ET.SubElement(grid, "Attribute", Name=name, AttributeType="Scalar", Center="Node")
        _slab(attr, h5name, contact.group, name, shape, dtype, k, str(contact.n))
        written.append(name)
    return written


def write_xdmf(run: str | os.PathLike[str], out: str | os.PathLike[str] | None = None) -> XdmfResult:
    """Write the XDMF sidecar of ``run`` (default ``run`` with suffix ``.xdmf``)."""
    run = Path(run)
    target = Path(out) if out is not None else sidecar_path(run)
    h5name = os.path.relpath(run.resolve(), target.resolve().parent)
    f, plain_readable = open_readable(run)
    with f:
        bodies, contacts = _groups(f)
        if not bodies:
            raise ValueError(f"{run}: no /bodies/<name> group with an x axis: not a simcontact run file?")
        lengths = complete_lengths(f)  # the reader's rule
        n = min(lengths[g.group] for g in (*bodies, *contacts))
        times = np.asarray(f[bodies[0].group][TIME][:n], dtype="f8")
        title = f.attrs.get("scenario_name", run.stem)
        if isinstance(title, bytes):
            title = title.decode()

    root = ET.Element("Xdmf", Version="2.0")
    root.set("xmlns:xi", "http://www.w3.org/2001/XInclude")
    domain = ET.SubElement(root, "Domain")
    series = ET.SubElement(domain, "Grid", Name=str(title), GridType="Collection", CollectionType="Temporal")
    fields: dict[str, list[str]] = {}
    for k, t in enumerate(times):
        step = ET.SubElement(series, "Grid", Name=f"t{k}", GridType="Collection", CollectionType="Spatial")
        ET.SubElement(step, "Time", Value=repr(float(t)))
        for b in bodies:
            fields[b.name] = _body_grid(step, h5name, b, k)
        for c in contacts:
            fields[c.name] = _contact_grid(step, h5name, c, k)
    ET.indent(root, space=" ")
    text = ('<?xml version="1.0" ?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n'
            + ET.tostring(root, encoding="unicode") + "\n")
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, target)
    return XdmfResult(target, int(n), [b.name for b in bodies], fields, plain_readable,
                      [c.name for c in contacts])


def write_sidecar_or_warn(run: str | os.PathLike[str]) -> Path | None:
    """Write ``run``'s sidecar after a run; any failure is only a warning (the run's file and
    status are never touched). Returns the sidecar's path, or None."""
    try:
        return write_xdmf(run).path
    except Exception as exc:  # noqa: BLE001 - a sidecar must never change how a run ended
        warnings.warn(f"{run}: could not write the XDMF sidecar ({type(exc).__name__}: {exc}); "
                      f"`simcontact xdmf {run}` retries", RuntimeWarning, stacklevel=2)
        return None
