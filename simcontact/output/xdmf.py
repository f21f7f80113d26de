"""``simcontact xdmf RUN``: an XDMF sidecar so that ParaView / VisIt open a run's fields.

The sidecar ``RUN.xdmf`` sits beside ``RUN.h5`` and holds no field data, only references into it
(and into its own ``RUN.nodes.hdf5``):

* one temporal collection over the output times; in each time step a spatial collection with
  one grid per body and one per contact (VTK's ``vtkXdmfReader`` turns it into one block each);
* every body is a mesh of its cells' corners on two node layers at z = 0 (VTK reads no cell
  data on a mesh one node thick; the zero-thickness cells keep the bounds those of the body), so
  VTK sees nx * ny cells whose bounds are the body's: a rectangle (and a 1D layer, y two nodes
  at 0) a ``3DRectMesh`` with ``VXVYVZ`` geometry from the CF ``x_bounds`` / ``y_bounds`` of
  the file, written inline; a mapped body a ``3DSMesh`` of its grid's nodes (on a moving grid, finite mode, those of
  each output time);
* a 2D body's ``displacement`` is a *point* vector ``(u1, u2, 0)`` at the corners, so ParaView's
  Warp By Vector works on it directly; it is in the sidecar's own small data file
  ``RUN.nodes.hdf5`` (:mod:`simcontact.output.node_values`, with a mapped body's nodes), written
  with it. A 1D layer's ``displacement`` is the cell vector ``(u1, u2, 0)``;
* each float / int field of ``/bodies/<name>`` along ``(time, y, x)`` or ``(time, x)`` is a cell
  attribute whose data is a ``HyperSlab`` selecting one output time of the HDF5 dataset;
* each contact is one polyline through its points (``point_x``, ``point_y``, undeformed), its
  per-point fields as point attributes.

Only complete output times are listed (a killed run's half-written last one is left out). The
HDF5 files are named by their file names, relative to the sidecar, so the three can be moved together.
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

from .node_values import NODE_DTYPE, nodes_path, write_node_values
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
    #: the cells' corners of a rectangle, m: x (nx + 1,), y (ny + 1,) (None for a layer, a line
    #: of nx cells); empty for a mapped body, whose corners are its group's node_x, node_y
    x_nodes: np.ndarray
    y_nodes: np.ndarray | None
    nx: int
    ny: int
    fields: list[tuple[str, tuple[int, ...], np.dtype]]  # name, full shape (time first), dtype
    curvilinear: bool = False  # a mapped body
    #: a moving grid (finite mode): node_x, node_y have a time axis, the mesh of output time k is theirs
    moving: bool = False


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
                                curvilinear=True, moving=moving))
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


def _body_grid(parent: ET.Element, h5name: str, nodes_name: str, body: _Body, k: int, n: int) -> list[str]:
    """One body at output time ``k``: a mesh of the cells' corners (nx * ny cells, bounds = the
    body) on two node layers at z = 0 (VTK reads no cell data on a mesh one node thick, and
    the zero-thickness cells keep the bounds those of the body), every field as cell data, the
    displacement (u1, u2, 0) as a vector: at the corners for a 2D body (``nodes_name``: the
    sidecar's nodes file, ``n`` output times), per cell for a 1D layer."""
    grid = ET.SubElement(parent, "Grid", Name=body.name, GridType="Uniform")
    planar = body.y_nodes is not None or body.curvilinear
    corners = f"2 {body.ny + 1 if planar else 2} {body.nx + 1}"
    if body.curvilinear:  # a structured grid of its nodes
        ET.SubElement(grid, "Topology", TopologyType="3DSMesh", Dimensions=corners)
        geom = ET.SubElement(grid, "Geometry", GeometryType="XYZ")
        if body.moving:  # the grid of output time k
            _slab(geom, nodes_name, f"bodies/{body.name}", "node_xyz", (n, 2, body.ny + 1, body.nx + 1, 3),
                  np.dtype("f8"), k, f"{corners} 3")
        else:
            _data_item(geom, (2, body.ny + 1, body.nx + 1, 3), np.dtype("f8"), "HDF",
                       f"{nodes_name}:/bodies/{body.name}/node_xyz")
    else:  # a rectilinear grid of its corners, written inline
        ET.SubElement(grid, "Topology", TopologyType="3DRectMesh", Dimensions=corners)
        geom = ET.SubElement(grid, "Geometry", GeometryType="VXVYVZ")
        _inline(geom, body.x_nodes)
        _inline(geom, body.y_nodes if planar else np.zeros(2))
        _inline(geom, np.zeros(2))
    cells = f"1 {body.ny} {body.nx}"  # a layer: "1 1 nx" (with "1 nx" VTK reads one value)
    written = _cell_fields(grid, h5name, body, k, cells, vector=not planar)
    # Warp By Vector reads it as it is; a moving grid is already the deformed one
    if planar and not body.moving and {"u1", "u2"} <= {name for name, _, _ in body.fields}:
        attr = ET.SubElement(grid, "Attribute", Name="displacement", AttributeType="Vector", Center="Node")
        _slab(attr, nodes_name, f"bodies/{body.name}", "node_displacement", (n, 2, body.ny + 1, body.nx + 1, 2),
              np.dtype(NODE_DTYPE), k, f"{corners} 2")
        written.append("displacement")
    return written


def _cell_fields(grid: ET.Element, h5name: str, body: _Body, k: int, cells: str, vector: bool) -> list[str]:
    """Every field of ``body`` at output time ``k`` as cell data of ``grid`` (``cells``: the
    Dimensions VTK reads them in), and with ``vector`` the displacement (u1, u2, 0) per cell."""
    written = []
    shapes = {}
    for name, shape, dtype in body.fields:
        attr = ET.SubElement(grid, "Attribute", Name=name, AttributeType="Scalar", Center="Cell")
        _slab(attr, h5name, body.group, name, shape, dtype, k, cells)
        shapes[name] = (shape, dtype)
        written.append(name)
    if vector and "u1" in shapes and "u2" in shapes:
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


def _mapped_nodes(f: h5py.File, body: _Body) -> tuple[h5py.Dataset, h5py.Dataset] | None:
    """A mapped body's grid nodes node_x, node_y ((ny + 1, nx + 1), or (time, ny + 1, nx + 1)
    on a moving grid), m; None for a rectangle."""
    if not body.curvilinear:
        return None
    g = f[body.group]
    return g["node_x"], g["node_y"]


def _displacement(f: h5py.File, body: _Body) -> tuple[h5py.Dataset | None, h5py.Dataset | None]:
    """The run's cell displacements u1, u2 of a body, or None where the run did not store them."""
    g = f[body.group]
    names = {name for name, _, _ in body.fields}
    return tuple(g[c] if c in names else None for c in ("u1", "u2"))


def write_xdmf(run: str | os.PathLike[str], out: str | os.PathLike[str] | None = None) -> XdmfResult:
    """Write the XDMF sidecar of ``run`` (default ``run`` with suffix ``.xdmf``)."""
    run = Path(run)
    target = Path(out) if out is not None else sidecar_path(run)
    h5name = os.path.relpath(run.resolve(), target.resolve().parent)
    nodes_file = nodes_path(target)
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
        target.parent.mkdir(parents=True, exist_ok=True)
        planar = {b.name: (_mapped_nodes(f, b), *(_displacement(f, b) if not b.moving else (None, None)))
                  for b in bodies if b.y_nodes is not None or b.curvilinear}
        if planar:  # the 2D bodies' corner displacements, the mapped ones' nodes
            write_node_values(nodes_file, planar, n)

    root = ET.Element("Xdmf", Version="2.0")
    root.set("xmlns:xi", "http://www.w3.org/2001/XInclude")
    domain = ET.SubElement(root, "Domain")
    series = ET.SubElement(domain, "Grid", Name=str(title), GridType="Collection", CollectionType="Temporal")
    fields: dict[str, list[str]] = {}
    for k, t in enumerate(times):
        step = ET.SubElement(series, "Grid", Name=f"t{k}", GridType="Collection", CollectionType="Spatial")
        ET.SubElement(step, "Time", Value=repr(float(t)))
        for b in bodies:
            fields[b.name] = _body_grid(step, h5name, nodes_file.name, b, k, n)
        for c in contacts:
            fields[c.name] = _contact_grid(step, h5name, c, k)
    ET.indent(root, space=" ")
    text = ('<?xml version="1.0" ?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n'
            + ET.tostring(root, encoding="unicode") + "\n")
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
