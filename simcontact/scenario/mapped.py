"""Scenario keys of a body on a body-fitted (mapped) grid: ``[bodies.<name>] kind = "mapped"``.

One body kind, ``mapped``, whose ``shape`` table says which map of the unit square gives its
grid (``shape.kind``): one set of keys for what every mapped body has (material, cells, initial
state, the four sides left/right/bottom/top) and one small table per shape. The grids are built
by :mod:`simcontact.geometry.mapped_grids`; the validation (``checks.py``) refuses folded cells
and self-intersecting boundaries.
"""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from .models import Float, Int, PlaneWave, SideCondition, Str, Vector, _Model, _unit


class RotatedRectangle(_Model):
    """A rectangle turned about its lower-left corner (the sides are those of the unturned one)."""

    kind: Literal["rotated_rectangle"]
    origin: Vector = Field(default=(0.0, 0.0), description="lower-left corner [x, y] (the centre of the turn)",
                           json_schema_extra=_unit("m"))
    width: Float = Field(gt=0, description="extent along the turned x axis", json_schema_extra=_unit("m"))
    height: Float = Field(gt=0, description="extent along the turned y axis", json_schema_extra=_unit("m"))
    angle: Float = Field(default=0.0, description="counter-clockwise turn", json_schema_extra=_unit("deg"))


class Quadrilateral(_Model):
    """A quadrilateral with straight sides (bilinear map of its corners)."""

    kind: Literal["quadrilateral"]
    corners: tuple[Vector, Vector, Vector, Vector] = Field(
        description="corners [lower-left, lower-right, upper-right, upper-left] (counter-clockwise)",
        json_schema_extra=_unit("m"))


class PolylinePiece(_Model):
    """A piece of a patch side: straight segments through ``points``."""

    kind: Literal["polyline"]
    points: list[Vector] = Field(min_length=2, description="points in order along the side",
                                 json_schema_extra=_unit("m"))


class ArcPiece(_Model):
    """A piece of a patch side: a circular arc from ``start_angle`` to ``end_angle``."""

    kind: Literal["arc"]
    center: Vector = Field(description="centre of the circle", json_schema_extra=_unit("m"))
    radius: Float = Field(gt=0, description="radius", json_schema_extra=_unit("m"))
    start_angle: Float = Field(description="angle of the first point (from +x, counter-clockwise)",
                               json_schema_extra=_unit("deg"))
    end_angle: Float = Field(description="angle of the last point", json_schema_extra=_unit("deg"))


CurvePiece = Annotated[Union[PolylinePiece, ArcPiece], Field(discriminator="kind")]
Curve = Annotated[list[CurvePiece], Field(min_length=1)]


class Patch(_Model):
    """A patch bounded by four curves, filled by transfinite (Coons) interpolation. ``bottom``
    and ``top`` run from the left side to the right side, ``left`` and ``right`` from the
    bottom to the top; the pieces of a curve join end to start, and the curves meet at the four
    corners."""

    kind: Literal["patch"]
    bottom: Curve = Field(description="the bottom curve, pieces in order from left to right")
    right: Curve = Field(description="the right curve, from bottom to top")
    top: Curve = Field(description="the top curve, from left to right")
    left: Curve = Field(description="the left curve, from bottom to top")


class Disk(_Model):
    """A disk on the Calhoun–Helzel–LeVeque map (no singular centre): left, bottom, right and top
    are the quarter arcs facing -x, -y, +x, +y."""

    kind: Literal["disk"]
    center: Vector = Field(default=(0.0, 0.0), description="centre", json_schema_extra=_unit("m"))
    radius: Float = Field(gt=0, description="radius", json_schema_extra=_unit("m"))


class HalfDisk(_Model):
    """The lower half of a disk on the disk map: ``top`` is the flat side (the diameter),
    ``bottom`` the 90-degree arc at the tip (facing -y before the turn), ``left``/``right`` the
    45-degree arcs beside it; turned by ``angle`` about the centre."""

    kind: Literal["half_disk"]
    center: Vector = Field(default=(0.0, 0.0), description="centre of the diameter", json_schema_extra=_unit("m"))
    radius: Float = Field(gt=0, description="radius", json_schema_extra=_unit("m"))
    angle: Float = Field(default=0.0, description="counter-clockwise turn about center", json_schema_extra=_unit("deg"))


class RingSector(_Model):
    """A ring sector: ``left`` the inner arc, ``right`` the outer arc, ``bottom`` the ray at
    ``start_angle``, ``top`` the ray at ``end_angle`` (cells [nx radial, ny around]). A full ring
    (end = start + 360) needs bottom and top periodic."""

    kind: Literal["ring_sector"]
    center: Vector = Field(default=(0.0, 0.0), description="centre", json_schema_extra=_unit("m"))
    inner_radius: Float = Field(gt=0, description="inner radius", json_schema_extra=_unit("m"))
    outer_radius: Float = Field(gt=0, description="outer radius (> inner_radius)", json_schema_extra=_unit("m"))
    start_angle: Float = Field(default=0.0, description="angle of the bottom side (a ray)", json_schema_extra=_unit("deg"))
    end_angle: Float = Field(default=360.0, description="angle of the top side (start < end <= start + 360)",
                             json_schema_extra=_unit("deg"))

    @model_validator(mode="after")
    def _ordered(self) -> "RingSector":
        if not self.inner_radius < self.outer_radius:
            raise ValueError("inner_radius must be < outer_radius")
        if not 0.0 < self.end_angle - self.start_angle <= 360.0:
            raise ValueError("end_angle - start_angle must be in (0, 360] degrees")
        return self


class RoundedBar(_Model):
    """A bar with a rounded (semicircular-profile) nose: width ``width``, straight flanks of
    ``length`` behind the nose, the nose's centre at ``nose_center``. With ``angle = 0`` the
    nose points to -y: ``bottom`` is its 90-degree tip arc, ``left``/``right`` the rest of the
    nose and the flanks, ``top`` the flat end."""

    kind: Literal["rounded_bar"]
    width: Float = Field(gt=0, description="width of the bar (twice the nose radius)", json_schema_extra=_unit("m"))
    length: Float = Field(gt=0, description="length of the straight part", json_schema_extra=_unit("m"))
    nose_center: Vector = Field(default=(0.0, 0.0), description="centre of the nose's circle",
                                json_schema_extra=_unit("m"))
    angle: Float = Field(default=0.0, description="counter-clockwise turn about nose_center",
                         json_schema_extra=_unit("deg"))


class FileGrid(_Model):
    """Node coordinates read from a file: a ``.npy`` array of shape (2, ny + 1, nx + 1), x then
    y of node (i, j) at [:, j, i] (m), cells counter-clockwise (i to the right, j up); or a gmsh
    mesh (``.msh``, read through the gmsh Python package) of one surface meshed with structured
    (transfinite, recombined) quadrilaterals, i = 0 and j = 0 at its corner of smallest x + y."""

    kind: Literal["file"]
    path: Str = Field(description="the .npy node file or the .msh gmsh mesh (relative to the working directory)")


Shape = Annotated[Union[RotatedRectangle, Quadrilateral, Patch, Disk, HalfDisk, RingSector, RoundedBar, FileGrid],
                  Field(discriminator="kind")]


class Stretch(_Model):
    """Cells concentrated towards one side: the cell at that side is ``ratio`` times smaller
    than at the opposite side (smooth exponential spacing)."""

    side: Literal["left", "right", "bottom", "top"] = Field(description="the side the cells crowd towards")
    ratio: Float = Field(ge=1.0, le=1000.0, description="size of the far cell over the near cell, in [1, 1000]",
                         json_schema_extra=_unit("1"))


class MappedBody(_Model):
    """2D plane-strain body on a body-fitted grid: a map of the unit square onto ``shape``.

    The sides keep the rectangle's names (left, right, bottom, top: see each shape), each with
    its own face normals."""

    kind: Literal["mapped"]
    material: Str = Field(description="name of a [materials.*] table")
    shape: Shape = Field(description="the shape and its map (shape.kind)")
    cells: tuple[Annotated[Int, Field(ge=2)], Annotated[Int, Field(ge=2)]] | None = Field(
        default=None, description="cells [nx along left-right, ny along bottom-top], each >= 2; "
                                  "shape.kind = 'file': given by the file (omit, or give the same)")
    stretch: list[Stretch] = Field(default_factory=list, max_length=2,
                                   description="grid stretching, at most one per direction (not with shape.kind = 'file')")
    initial_velocity: Vector = Field(
        default=(0.0, 0.0), description="initial velocity [x, y]", json_schema_extra=_unit("m/s"))
    initial_wave: PlaneWave | None = Field(
        default=None, description="initial plane wave added to initial_velocity (accuracy studies)")
    sides: dict[Literal["left", "right", "bottom", "top"], SideCondition] = Field(
        default_factory=dict,
        description="boundary condition per side (left, right, bottom, top); default free")

    @model_validator(mode="after")
    def _cells_and_stretch(self) -> "MappedBody":
        if self.shape.kind == "file":
            if self.stretch:
                raise ValueError("stretch does not apply to shape.kind = 'file' (the file gives the nodes)")
        elif self.cells is None:
            raise ValueError(f"cells = [nx, ny] is required for shape.kind = {self.shape.kind!r}")
        axes = ["x" if st.side in ("left", "right") else "y" for st in self.stretch]
        if len(set(axes)) != len(axes):
            raise ValueError("stretch: at most one entry per direction (left/right, bottom/top)")
        return self
