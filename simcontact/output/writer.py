"""Streamed, crash-safe HDF5 run file that ``xarray.open_datatree`` reads as netCDF-4.

Layout (see docs/output.md for the measurements behind each choice):

* the root group holds attributes only (``status`` among them);
* every output group (``bodies/<b>``, ``contacts/<c>``, ``history``) has its own unlimited
  ``time`` coordinate (float64 seconds) and its own fixed dimensions;
* every dimension is an HDF5 dimension scale with ``_Netcdf4Dimid``, attached to every
  variable that uses it, so xarray/netCDF-C see the right dimension names *and order*;
* the file format is pinned to ``libver=("v110", "v110")``; SWMR is switched on once every
  group and variable is declared, and the file is flushed after each output time, so a run
  killed at any moment leaves a file holding every flushed output time;
* attributes cannot change under SWMR: ``close`` ends SWMR, closes, reopens the file ``r+``
  and writes the final ``status``.

Within one :meth:`RunWriter.write`, every group's data variables are extended, written and
flushed first, and the ``time`` of every group after them. A run killed in the middle of a write can thus
leave some variables, or some groups, one output time longer than others (HDF5 may also write
the metadata of a later group to disk before an earlier one's); every write appends one time to
every group, so :func:`open_run` trims every group to the output times complete in all of them,
and a reader never sees a half-written output time.
"""

from __future__ import annotations

import errno
import fcntl
import math
import os
import shutil
import sys
import tempfile
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import h5py
import numpy as np

__all__ = [
    "Axis",
    "GroupLayout",
    "OutputPathError",
    "RunWriter",
    "Variable",
    "check_output_path",
    "claim_output_path",
    "plain",
]

LIBVER = ("v110", "v110")
TIME = "time"
#: The units of every ``time``: CF (section 4.4) wants a reference date on a time coordinate; a
#: simulation has no calendar, so its t = 0 is given the epoch of Unix and numpy. Readers that
#: should see seconds open with ``decode_times=False`` (``open_run`` does).
TIME_UNITS = "seconds since 1970-01-01 00:00:00"
#: The dimension of the two ends of a cell in a CF ``bounds`` variable.
BOUNDS_DIM = "nv"
#: How netCDF-C names a dimension scale that is no variable (h5netcdf reads it the same way).
NOT_A_VARIABLE = "This is a netCDF dimension but not a netCDF variable."
#: Largest number of elements in one chunk of a field (one output time, tiled if larger).
MAX_TILE_ELEMENTS = 64 * 1024
#: Variables smaller than this (per output time) share a chunk between several output times,
#: so that a scalar history is not stored as one 8-byte chunk per output time.
SMALL_CHUNK_ELEMENTS = 4096
MAX_TIMES_PER_CHUNK = 1024
TIME_CHUNK = 1024
COMPRESSIONS = ("none", "deflate")


class OutputPathError(ValueError):
    """The output path cannot be used (exists without overwrite, is not writable, or another
    run is writing it)."""


class OutputWriteError(RuntimeError):
    """An output time could not be written (the disk is full, or the file system refused):
    the run stops with ``status = failed``; every output time written before stays readable."""


#: Free space (bytes) kept beyond one output time before writing it: room for HDF5's metadata
#: and the final status, so that a full disk stops the run before the file is damaged.
DISK_MARGIN = 4 * 1024 * 1024


@dataclass(frozen=True)
class Variable:
    name: str
    dims: tuple[str, ...]  # without "time", e.g. ("x",), ("y", "x"), ("point",), ()
    units: str
    long_name: str
    dtype: str = "f8"  # "f8", "i1" (flags), "i4" (counts)
    coordinates: str | None = None  # CF `coordinates` attribute, e.g. "point_x point_y"
    #: a categorical variable's meanings, one word each, of the values 0, 1, ... (CF
    #: ``flag_values`` / ``flag_meanings``: xarray and CF tools then know it is no measure)
    flags: tuple[str, ...] = ()


@dataclass(frozen=True)
class Axis:
    """A fixed (non-time) dimension with its coordinate values."""

    name: str
    values: np.ndarray
    units: str
    long_name: str
    axis: str | None = None  # CF ``axis``: "X", "Y"
    #: CF cell boundaries, shape (n, 2): stored as ``<name>_bounds`` (dims ``(<name>, nv)``) and
    #: named in the coordinate's ``bounds`` attribute (the XDMF sidecar's cell corners come from it)
    bounds: np.ndarray | None = None


@dataclass(frozen=True)
class GroupLayout:
    path: str  # e.g. "bodies/layer", "contacts/wall", "history"
    axes: tuple[Axis, ...]
    variables: tuple[Variable, ...]
    # time-independent auxiliary coordinates: (name, dim, values, units, long_name); ``dim`` is
    # an axis name, or a tuple of axis names for a coordinate of several dims (a mapped body's
    # cell centres along (y, x))
    aux: tuple[tuple[str, str, np.ndarray, str, str], ...] = ()
    # the named output writer that writes this group (its groups share their output times;
    # stored as the group attribute ``output_writer``)
    writer: str = "output"


# --------------------------------------------------------------------------- helpers


def _norm_group_path(path: str) -> str:
    if not isinstance(path, str):
        raise TypeError(f"group path must be a str, got {type(path).__name__}")
    parts = [p for p in path.strip("/").split("/")]
    if not path.strip("/") or any(not p for p in parts):
        raise ValueError(f"invalid group path {path!r} (the root holds attributes only)")
    return "/".join(parts)


def _attr_value(key: str, value: Any) -> Any:
    """Convert a Python attribute value into what h5py should store."""
    if isinstance(value, (bool, np.bool_)):
        return np.int8(int(value))
    if isinstance(value, str):
        return value  # h5py: variable-length UTF-8 string
    if isinstance(value, (int, np.integer)):
        return np.int64(value)
    if isinstance(value, (float, np.floating)):
        return np.float64(value)
    raise TypeError(f"attribute {key!r}: unsupported type {type(value).__name__} (str, int, float)")


def plain(value: Any) -> Any:
    """HDF5 attribute value -> plain Python type."""
    if isinstance(value, bytes):
        return value.decode("utf-8", errors="replace")
    if isinstance(value, np.ndarray):
        if value.shape == () or value.size == 1:
            return plain(value.reshape(-1)[0])
        return [plain(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _tile(shape: tuple[int, ...], limit: int = MAX_TILE_ELEMENTS) -> tuple[int, ...]:
    """Chunk shape for one output time of ``shape``: halve the largest extent until it fits."""
    tile = [max(1, int(n)) for n in shape]
    while math.prod(tile) > limit:
        i = int(np.argmax(tile))
        tile[i] = (tile[i] + 1) // 2
    return tuple(tile)


def _is_float(dtype: np.dtype) -> bool:
    return dtype.kind == "f"


@dataclass
class _VarSpec:
    var: Variable
    dtype: np.dtype
    shape: tuple[int, ...]  # fixed-dims shape (one output time)


@dataclass
class _GroupSpec:
    path: str
    layout: GroupLayout
    variables: dict[str, _VarSpec]


def _validate(groups: Sequence[GroupLayout]) -> list[_GroupSpec]:
    specs: list[_GroupSpec] = []
    paths: list[str] = []
    for g in groups:
        if not isinstance(g, GroupLayout):
            raise TypeError(f"expected GroupLayout, got {type(g).__name__}")
        path = _norm_group_path(g.path)
        if path in paths:
            raise ValueError(f"group {path!r} declared twice")
        for other in paths:
            if other.startswith(path + "/") or path.startswith(other + "/"):
                raise ValueError(
                    f"groups {other!r} and {path!r} are nested: a group with its own 'time' "
                    "cannot contain another one (xarray would refuse to align them)"
                )
        paths.append(path)

        names: set[str] = {TIME}
        sizes: dict[str, int] = {}
        for ax in g.axes:
            if ax.name in names:
                raise ValueError(f"group {path!r}: name {ax.name!r} used twice (or reserved)")
            values = np.asarray(ax.values)
            if values.ndim != 1 or values.size == 0:
                raise ValueError(
                    f"group {path!r}: axis {ax.name!r} needs a non-empty 1-D array of values"
                )
            names.add(ax.name)
            sizes[ax.name] = int(values.size)
            if ax.bounds is not None:
                if np.shape(ax.bounds) != (values.size, 2):
                    raise ValueError(f"group {path!r}: axis {ax.name!r} has bounds of shape "
                                     f"{np.shape(ax.bounds)}, expected {(values.size, 2)}")
                names.add(f"{ax.name}_bounds")
        for aux in g.aux:
            if len(aux) != 5:
                raise ValueError(f"group {path!r}: aux entries are (name, dim, values, units, long_name)")
            name, dim, values, _, _ = aux
            if name in names:
                raise ValueError(f"group {path!r}: name {name!r} used twice (or reserved)")
            dims = dim if isinstance(dim, tuple) else (dim,)
            if any(d not in sizes for d in dims):
                raise ValueError(f"group {path!r}: aux coordinate {name!r} on unknown dim {dim!r}")
            values = np.asarray(values)
            if values.shape != tuple(sizes[d] for d in dims):
                raise ValueError(
                    f"group {path!r}: aux coordinate {name!r} has shape {values.shape}, "
                    f"dim {dim!r} has length {sizes[dim]}"
                )
            names.add(name)
        coord_names = set(names)

        vspecs: dict[str, _VarSpec] = {}
        for v in g.variables:
            if v.name in names:
                raise ValueError(f"group {path!r}: name {v.name!r} used twice (or reserved)")
            if TIME in v.dims:
                raise ValueError(f"group {path!r}: variable {v.name!r}: dims exclude 'time'")
            if len(set(v.dims)) != len(v.dims):
                raise ValueError(f"group {path!r}: variable {v.name!r} repeats a dim: {v.dims}")
            for d in v.dims:
                if d not in sizes:
                    raise ValueError(
                        f"group {path!r}: variable {v.name!r} uses dim {d!r}, which is not "
                        f"an axis of the group (axes: {sorted(sizes)})"
                    )
            dtype = np.dtype(v.dtype)
            if dtype.kind not in "fiu":
                raise ValueError(f"group {path!r}: variable {v.name!r}: unsupported dtype {v.dtype!r}")
            if v.coordinates:
                # a coordinate may also change in time: a variable of the group (a moving grid's)
                variable_names = {w.name for w in g.variables}
                for c in v.coordinates.split():
                    if c not in coord_names and c not in variable_names:
                        raise ValueError(
                            f"group {path!r}: variable {v.name!r} names coordinate {c!r}, "
                            "which is neither an axis, an aux coordinate nor a variable of the group"
                        )
            if v.flags and dtype.kind not in "iu":
                raise ValueError(f"group {path!r}: variable {v.name!r}: flags need an integer dtype")
            if any(not m or len(m.split()) != 1 for m in v.flags):
                raise ValueError(f"group {path!r}: variable {v.name!r}: each flag meaning is one word")
            names.add(v.name)
            vspecs[v.name] = _VarSpec(v, dtype, tuple(sizes[d] for d in v.dims))
        specs.append(_GroupSpec(path, g, vspecs))
    if not specs:
        raise ValueError("no output groups declared")
    return specs


# --------------------------------------------------------------------------- writer


class RunWriter:
    """Streams one run into an HDF5/netCDF-4 file, one output time per :meth:`write`."""

    def __init__(
        self,
        path: str | os.PathLike[str],
        groups: Sequence[GroupLayout],
        attrs: Mapping[str, str | int | float],
        compression: str = "none",
    ) -> None:
        if compression not in COMPRESSIONS:
            raise ValueError(f"compression must be one of {COMPRESSIONS}, got {compression!r}")
        self.path = Path(path)
        self.compression = compression
        self._specs = _validate(groups)
        root_attrs = {"Conventions": "CF-1.10"}
        root_attrs.update(dict(attrs))
        root_attrs.setdefault("status", "running")
        root_attrs.setdefault("status_message", "")
        converted = {k: _attr_value(k, v) for k, v in root_attrs.items()}

        self._n = {spec.path: 0 for spec in self._specs}  # output times written, per group
        self._last_time = {spec.path: -math.inf for spec in self._specs}
        #: False when the file could not be closed after a failed write (HDF5 keeps it open)
        self.closed_cleanly = True
        self._closed = False
        self._broken: str | None = None
        self._file: h5py.File | None = None

        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            if self.path.exists() or self.path.is_symlink():
                self.path.unlink()  # a new inode: a reader of an old file keeps its own
            f = h5py.File(self.path, "w-", libver=LIBVER, track_order=True)
        except (OSError, RuntimeError) as exc:
            raise OutputWriteError(f"{self.path}: the run file cannot be created: {_reason(exc)}") from None
        self._file = f
        try:
            for k, v in converted.items():
                f.attrs[k] = v
            self._ds: dict[str, dict[str, h5py.Dataset]] = {}
            self._time: dict[str, h5py.Dataset] = {}
            dimid = 0
            for spec in self._specs:
                dimid = self._declare_group(f, spec, dimid)
            f.flush()
            f.swmr_mode = True
            f.flush()
        except BaseException as exc:
            self._closed = True
            self._file = None
            try:
                f.close()
                self.path.unlink()  # a file without its layout is no run file: nothing half-made stays
            except (OSError, RuntimeError):
                pass
            if isinstance(exc, (OSError, RuntimeError)):
                raise OutputWriteError(f"{self.path}: the run file cannot be created: {_reason(exc)}") from None
            raise

    # -- declaration

    @staticmethod
    def _group(f: h5py.File, path: str) -> h5py.Group:
        g: h5py.Group = f
        for part in path.split("/"):
            g = g[part] if part in g else g.create_group(part, track_order=True)
        return g

    @staticmethod
    def _set_attrs(ds: h5py.Dataset, units: str, long_name: str) -> None:
        ds.attrs["units"] = str(units)
        ds.attrs["long_name"] = str(long_name)

    def _declare_group(self, f: h5py.File, spec: _GroupSpec, dimid: int) -> int:
        g = self._group(f, spec.path)
        layout = spec.layout
        g.attrs["output_writer"] = layout.writer
        scales: dict[str, h5py.Dataset] = {}

        t = g.create_dataset(
            TIME,
            shape=(0,),
            maxshape=(None,),
            dtype="f8",
            chunks=(TIME_CHUNK,),
            fillvalue=np.nan,  # a half-written time reads as NaN, not as 0 s
            track_order=True,
        )
        t.make_scale(TIME)
        t.attrs["_Netcdf4Dimid"] = np.int32(dimid)
        dimid += 1
        t.attrs["standard_name"] = "time"
        self._set_attrs(t, TIME_UNITS, "time")
        t.attrs["axis"] = "T"
        t.attrs["calendar"] = "proleptic_gregorian"
        t.attrs["comment"] = ("simulated time since the start of the run, in seconds (the reference "
                              "date only satisfies CF: a run has no calendar)")
        scales[TIME] = t
        self._time[spec.path] = t

        for ax in layout.axes:
            values = np.asarray(ax.values)
            if values.dtype.kind == "f":
                values = values.astype("f8")
            d = g.create_dataset(ax.name, data=values, track_order=True)
            d.make_scale(ax.name)
            d.attrs["_Netcdf4Dimid"] = np.int32(dimid)
            dimid += 1
            self._set_attrs(d, ax.units, ax.long_name)
            if ax.axis:
                d.attrs["axis"] = ax.axis
            scales[ax.name] = d
        if any(ax.bounds is not None for ax in layout.axes):
            nv = g.create_dataset(BOUNDS_DIM, shape=(2,), dtype="f4", track_order=True)
            nv.make_scale(f"{NOT_A_VARIABLE}{2:10d}")
            nv.attrs["_Netcdf4Dimid"] = np.int32(dimid)
            dimid += 1
            for ax in layout.axes:
                if ax.bounds is None:
                    continue
                name = f"{ax.name}_bounds"
                b = g.create_dataset(name, data=np.asarray(ax.bounds, dtype="f8"), track_order=True)
                b.dims[0].attach_scale(scales[ax.name])
                b.dims[1].attach_scale(nv)
                scales[ax.name].attrs["bounds"] = name

        for name, dim, values, units, long_name in layout.aux:
            values = np.asarray(values)
            if values.dtype.kind == "f":
                values = values.astype("f8")
            a = g.create_dataset(name, data=values, track_order=True)
            for k, d in enumerate(dim if isinstance(dim, tuple) else (dim,)):
                a.dims[k].attach_scale(scales[d])
            self._set_attrs(a, units, long_name)

        dsets: dict[str, h5py.Dataset] = {}
        for vs in spec.variables.values():
            v = vs.var
            n_fixed = math.prod(vs.shape)
            tile = _tile(vs.shape)
            if n_fixed < SMALL_CHUNK_ELEMENTS:
                n_t = max(1, min(MAX_TIMES_PER_CHUNK, SMALL_CHUNK_ELEMENTS // max(1, n_fixed)))
            else:
                n_t = 1
            kw: dict[str, Any] = {}
            if self.compression == "deflate":
                kw.update(compression="gzip", compression_opts=1, shuffle=True)
            if _is_float(vs.dtype):
                kw["fillvalue"] = np.nan
            ds = g.create_dataset(
                v.name,
                shape=(0, *vs.shape),
                maxshape=(None, *vs.shape),
                dtype=vs.dtype,
                chunks=(n_t, *tile),
                track_order=True,
                **kw,
            )
            if _is_float(vs.dtype):
                ds.attrs["_FillValue"] = np.array([np.nan], dtype=vs.dtype)
            self._set_attrs(ds, v.units, v.long_name)
            if v.coordinates:
                ds.attrs["coordinates"] = v.coordinates
            if v.flags:
                ds.attrs["flag_values"] = np.arange(len(v.flags), dtype=vs.dtype)
                ds.attrs["flag_meanings"] = " ".join(v.flags)
            for axis, dim in enumerate((TIME, *v.dims)):
                ds.dims[axis].attach_scale(scales[dim])
            dsets[v.name] = ds
        self._ds[spec.path] = dsets
        return dimid

    # -- writing

    @property
    def n_written(self) -> int:
        """Number of output times written (and flushed): of the writer that wrote most."""
        return max(self._n.values())

    def written(self, writer: str) -> int:
        """Number of output times the named writer has written (and flushed)."""
        return max((self._n[s.path] for s in self._specs if s.layout.writer == writer), default=0)

    @property
    def closed(self) -> bool:
        return self._closed

    def _check_frames(
        self, frames: Mapping[str, Mapping[str, Any]], specs: list[_GroupSpec]
    ) -> dict[str, dict[str, np.ndarray]]:
        given = {_norm_group_path(k): v for k, v in frames.items()}
        expected = {s.path for s in specs}
        unknown = sorted(set(given) - expected)
        if unknown:
            raise KeyError(f"frames for undeclared group(s) {unknown}")
        out: dict[str, dict[str, np.ndarray]] = {}
        for spec in specs:
            if spec.path not in given:
                raise KeyError(f"frames lack group {spec.path!r}")
            gf = given[spec.path]
            extra = sorted(set(gf) - set(spec.variables))
            if extra:
                raise KeyError(f"group {spec.path!r}: undeclared variable(s) {extra}")
            arrays: dict[str, np.ndarray] = {}
            for name, vs in spec.variables.items():
                if name not in gf:
                    raise KeyError(f"group {spec.path!r}: frame lacks variable {name!r}")
                a = np.asarray(gf[name])
                if a.shape != vs.shape:
                    raise ValueError(
                        f"{spec.path}/{name}: shape {a.shape}, expected {vs.shape} "
                        f"(dims {vs.var.dims})"
                    )
                if vs.dtype.kind in "iu":
                    if a.dtype.kind not in "biu":
                        raise TypeError(
                            f"{spec.path}/{name}: integer variable ({vs.dtype}) given {a.dtype} values"
                        )
                    if a.size and a.dtype.kind != "b":
                        info = np.iinfo(vs.dtype)
                        lo, hi = a.min(), a.max()
                        if lo < info.min or hi > info.max:
                            raise ValueError(
                                f"{spec.path}/{name}: values [{lo}, {hi}] do not fit {vs.dtype}"
                            )
                elif a.dtype.kind not in "biuf":
                    raise TypeError(f"{spec.path}/{name}: cannot store {a.dtype} as {vs.dtype}")
                arrays[name] = a.astype(vs.dtype, copy=False)
            out[spec.path] = arrays
        return out

    def write(self, time: float, frames: Mapping[str, Mapping[str, Any]], writer: str | None = None) -> None:
        """Append one output time to the groups of ``writer`` (all groups when None), then flush.

        ``frames[group_path][var_name]`` is an array of the variable's fixed-dims shape
        (a scalar for dims ``()``). Every group of the writer and every variable must be given
        (and nothing else); ``time`` must be finite and increase strictly for those groups. All
        checks are done before anything is written, so a rejected frame leaves the file untouched.
        """
        if self._closed or self._file is None:
            raise RuntimeError(f"{self.path}: writer is closed")
        if self._broken is not None:
            raise RuntimeError(f"{self.path}: an earlier write failed ({self._broken})")
        t = float(time)
        if not math.isfinite(t):
            raise ValueError(f"output time must be finite, got {time!r}")
        specs = [s for s in self._specs if writer is None or s.layout.writer == writer]
        if not specs:
            raise KeyError(f"no group is written by {writer!r}")
        last = max(self._last_time[s.path] for s in specs)
        if t <= last:
            raise ValueError(f"output time {t!r} does not follow the previous one ({last!r})")
        arrays = self._check_frames(frames, specs)
        self._check_free_space(t, specs)

        try:
            # the data first, flushed, then the times: a write the file system refuses halfway
            # leaves this output time without its time value, which readers do not show
            for spec in specs:
                i = self._n[spec.path]
                for name, a in arrays[spec.path].items():
                    ds = self._ds[spec.path][name]
                    ds.resize(i + 1, axis=0)
                    ds[i] = a
            self._file.flush()
            for spec in specs:
                i = self._n[spec.path]
                tds = self._time[spec.path]
                tds.resize((i + 1,))
                tds[i] = t
            self._file.flush()
        except (OSError, RuntimeError) as exc:  # h5py reports HDF5's failed writes as RuntimeError
            self._broken = f"{type(exc).__name__}: {exc}"
            _quiet_failed_write_cleanup()
            raise OutputWriteError(f"{self.path}: writing output time {t:.6g} s failed: {_reason(exc)}; "
                                   f"the file keeps the {self._n[specs[0].path]} output times before it") from None
        except BaseException as exc:
            self._broken = f"{type(exc).__name__}: {exc}"
            raise
        for spec in specs:
            self._n[spec.path] += 1
            self._last_time[spec.path] = t

    def _check_free_space(self, t: float, specs: list[_GroupSpec]) -> None:
        """Refuse to start an output time the disk has no room for (it would be cut short)."""
        try:
            free = shutil.disk_usage(self.path.parent).free
        except OSError:  # pragma: no cover - a file system that cannot say: write and see
            return
        need = sum(_frame_bytes(spec) for spec in specs)
        if free < need + DISK_MARGIN:
            raise OutputWriteError(
                f"{self.path}: the disk is full: {free / 2**20:.1f} MiB free, an output time needs "
                f"{(need + DISK_MARGIN) / 2**20:.1f} MiB (with a margin for the file's "
                f"metadata); stopped before output time {t:.6g} s, the file keeps the {self._n[specs[0].path]} "
                "output times before it")

    # -- closing

    def close(self, status: str, status_message: str = "", **final_attrs: str | int | float) -> None:
        """End SWMR, close, then reopen ``r+`` to set ``status``, ``status_message`` and
        ``final_attrs`` (e.g. ``steps``, ``wall_time_s``) on the root. Idempotent: a second
        call does nothing."""
        if self._closed:
            return
        attrs = {"status": str(status), "status_message": str(status_message)}
        attrs.update(final_attrs)
        converted = {k: _attr_value(k, v) for k, v in attrs.items()}
        self._closed = True
        f, self._file = self._file, None
        self._ds, self._time = {}, {}  # no dataset handle outlives the file
        if f is not None:
            try:
                if self._broken is None:
                    f.flush()
            finally:
                try:
                    f.close()
                except (OSError, RuntimeError) as exc:
                    if self._broken is None:
                        raise
                    # after a failed write HDF5 cannot always close cleanly; what was flushed
                    # before the failure is on disk, and the reader trims the rest
                    self.closed_cleanly = False
                    warnings.warn(f"{self.path}: closing after a failed write: {_reason(exc)}", stacklevel=2)
        if not self.closed_cleanly:  # HDF5 still holds it: reopening it here would go wrong
            raise OutputWriteError(f"{self.path}: could not record status {status!r}: the file could not be "
                                   f"closed after the failed write; `simcontact repair {self.path}` makes "
                                   "it readable up to its last complete output time")
        # locking=False: a reader that still has the file open (a user watching the run with
        # open_run) must not stop the run from recording how it ended
        try:
            with h5py.File(self.path, "r+", libver=LIBVER, locking=False) as f2:
                for k, v in converted.items():
                    if k in f2.attrs and type(plain(f2.attrs[k])) is type(plain(v)):
                        f2.attrs.modify(k, v)  # in place: keeps the attribute order
                    else:
                        if k in f2.attrs:
                            del f2.attrs[k]  # the type changes (e.g. an int becoming a float)
                        f2.attrs[k] = v
        except (OSError, RuntimeError) as exc:
            raise OutputWriteError(f"{self.path}: could not record status {status!r}: {_reason(exc)}") from None

    def __enter__(self) -> RunWriter:
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        if self._closed:
            return False
        if exc_type is None:
            self.close("completed")
            return False
        message = f"{exc_type.__name__}: {exc}" if str(exc) else exc_type.__name__
        try:
            self.close("failed", message)
        except Exception as close_exc:  # never hide the run's own exception
            warnings.warn(f"{self.path}: could not record status 'failed': {close_exc}", stacklevel=2)
        return False

    def __repr__(self) -> str:
        state = "closed" if self._closed else "open"
        return f"RunWriter({str(self.path)!r}, {len(self._specs)} groups, {self.n_written} written, {state})"


def _frame_bytes(spec: _GroupSpec) -> int:
    """Bytes of one output time of a group, uncompressed (its variables and its time)."""
    return sum(math.prod(vs.shape) * vs.dtype.itemsize for vs in spec.variables.values()) + 8


def _quiet_failed_write_cleanup() -> None:
    """After a failed write, every h5py object of the file fails again as it is freed and
    Python prints each as 'Exception ignored ... Traceback': the failure is reported once, in
    the run's status; those echoes are dropped (any other unraisable error still shows)."""
    previous = sys.unraisablehook
    if getattr(previous, "_simcontact", False):
        return

    def hook(unraisable):
        if isinstance(unraisable.exc_value, RuntimeError) and "file write failed" in str(unraisable.exc_value):
            return
        previous(unraisable)

    previous_excepthook = sys.excepthook

    def excepthook(kind, value, tb):  # Cython prints a freed object's error through it first
        if isinstance(value, RuntimeError) and "file write failed" in str(value):
            return
        previous_excepthook(kind, value, tb)

    hook._simcontact = True
    sys.unraisablehook = hook
    sys.excepthook = excepthook


def _reason(exc: BaseException) -> str:
    """What the operating system said, in words: HDF5 buries errno in a long message."""
    text = str(exc)
    for code in (errno.ENOSPC, errno.EDQUOT, errno.EFBIG):
        if isinstance(exc, OSError) and exc.errno == code or f"errno = {code}," in text:
            words = "the disk is full" if code != errno.EFBIG else "the file exceeds the allowed size"
            return f"{words} ({os.strerror(code)})"
    return text.split("\n")[0][:300]


# --------------------------------------------------------------------------- paths


def _refuse_existing(p: Path, overwrite: bool) -> None:
    if (p.exists() or p.is_symlink()) and not overwrite:
        raise OutputPathError(
            f"output file {str(p)!r} already exists; choose another path or allow overwriting"
        )


def check_output_path(path: str | os.PathLike[str], overwrite: bool) -> None:
    """Fail early (before a run) if ``path`` cannot receive the run file.

    Raises :class:`OutputPathError` if the file exists and ``overwrite`` is false, if the
    path is a directory, or if its directory cannot be created or written (checked by
    creating and deleting a temporary file there). Creates missing parent directories.
    """
    p = Path(path)
    if p.is_dir():
        raise OutputPathError(f"output path {str(p)!r} is a directory, not a file")
    _refuse_existing(p, overwrite)
    parent = p.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(
            f"cannot create the output directory {str(parent)!r}: {exc.strerror or exc}"
        ) from exc
    try:
        fd, tmp = tempfile.mkstemp(dir=parent, prefix=".simcontact-write-test-")
    except OSError as exc:
        raise OutputPathError(
            f"cannot write in the output directory {str(parent)!r}: {exc.strerror or exc}"
        ) from exc
    os.close(fd)
    os.unlink(tmp)


class OutputClaim:
    """The output path held by one run: an exclusive lock on ``.<name>.lock`` beside it.

    The lock is an ``flock`` on an open file, so the operating system drops it when the run
    ends, however it ends (a killed run leaves no stale claim behind).
    """

    def __init__(self, path: Path, fd: int, lock_path: Path):
        self.path, self._fd, self.lock_path = path, fd, lock_path

    def release(self) -> None:
        if self._fd < 0:
            return
        try:
            self.lock_path.unlink()
        except OSError:
            pass
        os.close(self._fd)
        self._fd = -1


def lock_path_of(path: Path) -> Path:
    return path.with_name(f".{path.name}.lock")


def claim_output_path(path: str | os.PathLike[str], overwrite: bool) -> OutputClaim:
    """Check ``path`` (:func:`check_output_path`) and claim it for this run, atomically.

    Raises :class:`OutputPathError` when another run holds it, naming that run's process.
    """
    p = Path(path)
    check_output_path(p, overwrite)
    lock = lock_path_of(p)
    while True:
        try:
            fd = os.open(lock, os.O_CREAT | os.O_RDWR, 0o644)
        except OSError as exc:
            raise OutputPathError(f"cannot claim the output file {str(p)!r}: {exc.strerror or exc} "
                                  f"(creating {str(lock)!r})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 64).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise OutputPathError(
                f"output file {str(p)!r} is being written by another simcontact run (process {holder}); "
                "wait for it to end or choose another --out") from None
        try:
            same = os.fstat(fd).st_ino == os.stat(lock).st_ino
        except FileNotFoundError:
            same = False
        if same:  # else the holder released and removed it between our open and our lock
            break
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
    except OSError as exc:
        OutputClaim(p, fd, lock).release()
        raise OutputPathError(f"cannot claim the output file {str(p)!r}: {exc.strerror or exc}") from None
    try:  # a run that held the lock before us may have written the file meanwhile
        _refuse_existing(p, overwrite)
    except OutputPathError:
        OutputClaim(p, fd, lock).release()
        raise
    return OutputClaim(p, fd, lock)
