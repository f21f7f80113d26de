"""Pydantic models of a simcontact scenario (the TOML file, validated).

Every field states its unit in ``json_schema_extra["unit"]``; docs/reference/scenario.md is
generated from these models (``simcontact keys``), so the two cannot drift apart.
All models are frozen and refuse unknown keys.

Every scalar field uses one of the strict types below (``Float``, ``Int``, ``Bool``, ``Str``):
a TOML string is never read as a number (``cells = "200"`` is refused), a boolean is never a
number (``cfl = true`` is refused), a float is never an integer (``cells = 2.0`` is refused),
and every float is finite (``inf`` and ``nan`` are refused everywhere). An integer is accepted
where a float is expected (``end_time = 1`` means 1.0 s), as TOML users write it.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

from pydantic import (AfterValidator, AllowInfNan, BaseModel, BeforeValidator, ConfigDict, Field, Strict,
                      WithJsonSchema, model_validator)

# The first-order Godunov scheme (1D, and 2D dimensionally split) is stable up to CFL 1.
CFL_LIMIT = 1.0


def _unit(unit: str) -> dict:
    return {"unit": unit}


# --------------------------------------------------------------------------- scalar types
#: A finite float; an integer is accepted (and becomes a float), a boolean or a string is not.
Float = Annotated[float, Strict(), AllowInfNan(False)]
#: An integer; a float (even 2.0), a boolean or a string is not.
Int = Annotated[int, Strict()]
#: true or false; a number or a string is not.
Bool = Annotated[bool, Strict()]
#: A string; a number or a boolean is not.
Str = Annotated[str, Strict()]
#: A pair [x, y] of finite floats.
Vector = tuple[Float, Float]


def _nonzero(v: tuple[float, float]) -> tuple[float, float]:
    # a direction is normalised before use: a zero (or underflowing) vector has no direction
    # normalised as v / sqrt(x^2 + y^2): the sum of squares must neither underflow nor overflow
    if not 0.0 < v[0] * v[0] + v[1] * v[1] < math.inf:
        raise ValueError("a direction must be a non-zero vector [x, y] with x^2 + y^2 in the float range "
                         "(it is normalised)")
    return v


#: A non-zero vector [x, y]: a direction, normalised where used.
Direction = Annotated[Vector, AfterValidator(_nonzero)]


def _literal_exact(v):
    # Literal[1, 2] alone accepts true (== 1) and 2.0 (== 2): only the exact integer is allowed
    if isinstance(v, bool) or not isinstance(v, int):
        raise ValueError("allowed: the integer 1 or 2")
    return v


#: A name used in file paths and HDF5 group paths (the scenario name, every table name).
NAME_PATTERN = r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$"
NAME_RULE = "letters, digits, '-', '_' and '.', not starting with '.' or '-', at most 100 characters"
TABLE_NAME_PATTERN = r"^[A-Za-z0-9_-]+$"
TABLE_NAME_RULE = "letters, digits, '-' and '_' (a TOML bare key)"


def _plain_name(v: str) -> str:
    import re

    if not (len(v) <= 100 and re.fullmatch(NAME_PATTERN, v)):
        raise ValueError(f"a scenario name is a plain file name: {NAME_RULE}")
    return v


def _table_name(v: str) -> str:
    import re

    if not re.fullmatch(TABLE_NAME_PATTERN, v):
        raise ValueError(f"a table name is {TABLE_NAME_RULE}")
    return v


#: The scenario name: it names the output file runs/<name>.h5, so it cannot hold a path.
PlainName = Annotated[Str, AfterValidator(_plain_name),
                      WithJsonSchema({"type": "string", "pattern": NAME_PATTERN, "maxLength": 100})]
#: The name of a [materials.*], [bodies.*], [dies.*] or [contacts.*] table.
TableName = Annotated[Str, AfterValidator(_table_name),
                      WithJsonSchema({"type": "string", "pattern": TABLE_NAME_PATTERN})]


class _Model(BaseModel):
    # allow_inf_nan=False also covers any float field declared without the Float type
    model_config = ConfigDict(extra="forbid", frozen=True, use_enum_values=True, allow_inf_nan=False)


# --------------------------------------------------------------------------- materials
def _material_schema(schema: dict) -> None:
    # a table with a preset takes its density (and the rest) from it: the editor's schema asks
    # for density or preset; the keys a preset leaves to the table are checked when validated
    schema["required"] = [k for k in schema.get("required", []) if k != "density"]
    if not schema["required"]:
        del schema["required"]
    schema["anyOf"] = [{"required": ["density"]}, {"required": ["preset"]}]


def _johnson_cook_schema(schema: dict) -> None:
    # under a preset the table overrides some keys only: the schema cannot see the preset, so it
    # leaves the required keys to validation (which names each missing one)
    schema.pop("required", None)


class JohnsonCook(_Model):
    """Johnson–Cook flow stress ``(A + B eps_p^n)(1 + C ln(rate / rate0))(1 - T*^m)``, with
    ``T* = (T - T_room) / (T_melt - T_room)`` and, optionally, adiabatic heating by the plastic
    work: ``dT = beta sigma_eq d eps_p / (rho c_p)`` (docs/materials.md)."""

    model_config = ConfigDict(json_schema_extra=_johnson_cook_schema)

    initial_yield_stress: Float = Field(gt=0, description="A: flow stress at eps_p = 0, rate0 and room temperature",
                                        json_schema_extra=_unit("Pa"))
    hardening_coefficient: Float = Field(ge=0, description="B: strain-hardening coefficient",
                                         json_schema_extra=_unit("Pa"))
    hardening_exponent: Float = Field(gt=0, le=1, description="n: strain-hardening exponent, in (0, 1]",
                                      json_schema_extra=_unit("1"))
    strain_rate_coefficient: Float = Field(ge=0, description="C: strain-rate coefficient (of ln(rate / rate0); "
                                           "rates below rate0 count as rate0)", json_schema_extra=_unit("1"))
    reference_strain_rate: Float = Field(default=1.0, gt=0, description="rate0: reference equivalent plastic "
                                         "strain rate", json_schema_extra=_unit("1/s"))
    thermal_softening_exponent: Float = Field(gt=0, description="m: thermal-softening exponent",
                                              json_schema_extra=_unit("1"))
    room_temperature: Float = Field(default=294.0, gt=0, description="T_room: temperature of the body at t = 0 "
                                    "(T* = 0)", json_schema_extra=_unit("K"))
    melting_temperature: Float = Field(gt=0, description="T_melt: melting temperature (T* = 1, no strength)",
                                       json_schema_extra=_unit("K"))
    adiabatic_heating: Bool = Field(default=False, description="heat the cells by the plastic work (output "
                                    "field temperature); false: T stays T_room")
    taylor_quinney: Float = Field(default=0.9, gt=0, le=1, description="beta: fraction of the plastic work "
                                  "that heats (Taylor–Quinney factor), in (0, 1]", json_schema_extra=_unit("1"))
    specific_heat: Float | None = Field(default=None, gt=0, description="c_p: specific heat (needed with "
                                        "adiabatic_heating)", json_schema_extra=_unit("J/(kg K)"))

    @model_validator(mode="after")
    def _consistent(self) -> "JohnsonCook":
        if self.melting_temperature <= self.room_temperature:
            raise ValueError(f"melting_temperature ({self.melting_temperature:g} K) must be above "
                             f"room_temperature ({self.room_temperature:g} K)")
        if self.adiabatic_heating and self.specific_heat is None:
            raise ValueError("adiabatic_heating = true needs specific_heat (J/(kg K))")
        return self


def _flow_curve(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    if points[0][0] != 0.0:
        raise ValueError("the first point of a flow curve is at eps_p = 0 (its stress is the initial yield stress)")
    for (e0, y0), (e1, y1) in zip(points, points[1:]):
        if not e1 > e0:
            raise ValueError(f"flow-curve strains must increase (got {e0:g} then {e1:g})")
        if y1 < y0:
            raise ValueError(f"flow-curve stresses must not decrease (got {y0:g} then {y1:g} Pa): "
                             "softening is not supported")
    if points[0][1] <= 0:
        raise ValueError("the initial yield stress (first point's stress) must be > 0")
    return points


#: A tabulated flow curve: [eps_p, flow stress] points, eps_p from 0 increasing.
FlowCurve = Annotated[list[Vector], Field(min_length=2), AfterValidator(_flow_curve)]

#: The flow-stress models of a material, in the order the plan names them.
FLOW_MODELS = ("elastic", "ideally plastic", "linear hardening", "tabulated flow curve", "Johnson–Cook")


class Material(_Model):
    """Isotropic elastic or elastic–plastic (von Mises) material: ideally plastic
    (``yield_stress``), linear isotropic hardening (``yield_stress`` and ``hardening_modulus``),
    a tabulated flow curve (``flow_curve``) or Johnson–Cook (``[johnson_cook]``); ``preset``
    starts from a named material (docs/materials.md)."""

    model_config = ConfigDict(json_schema_extra=_material_schema)
    preset: Str | None = Field(default=None, description="named material whose keys this table starts from "
                               "(its own keys override them): copper-ofhc-jc, steel-4340-jc, aluminium-7039-jc")

    density: Float = Field(gt=0, description="mass density", json_schema_extra=_unit("kg/m^3"))
    youngs_modulus: Float | None = Field(
        default=None, gt=0, description="Young's modulus E (give E and nu, or the Lame constants)",
        json_schema_extra=_unit("Pa"))
    poissons_ratio: Float | None = Field(
        default=None, gt=-1.0, lt=0.5, description="Poisson's ratio nu, in (-1, 0.5)",
        json_schema_extra=_unit("1"))
    lame_lambda: Float | None = Field(
        default=None, description="first Lame constant lambda (with lame_mu, instead of E and nu)",
        json_schema_extra=_unit("Pa"))
    lame_mu: Float | None = Field(
        default=None, gt=0, description="shear modulus mu (with lame_lambda, instead of E and nu)",
        json_schema_extra=_unit("Pa"))
    yield_stress: Float | None = Field(
        default=None, gt=0,
        description="von Mises yield stress Y; absent = purely elastic (no plastic correction stage)",
        json_schema_extra=_unit("Pa"))
    hardening_modulus: Float | None = Field(
        default=None, gt=0, description="H: linear isotropic hardening, flow stress yield_stress + H eps_p "
        "(eps_p the equivalent plastic strain); needs yield_stress", json_schema_extra=_unit("Pa"))
    flow_curve: FlowCurve | None = Field(
        default=None, description="tabulated flow stress: [[eps_p, stress], ...] from eps_p = 0, piecewise "
        "linear, constant beyond the last point; instead of yield_stress", json_schema_extra=_unit("1, Pa"))
    johnson_cook: JohnsonCook | None = Field(default=None, description="Johnson–Cook flow stress (instead of "
                                             "yield_stress)")

    @model_validator(mode="after")
    def _one_flow_model(self) -> "Material":
        if self.hardening_modulus is not None and self.yield_stress is None:
            raise ValueError("hardening_modulus needs yield_stress (the flow stress is yield_stress + H eps_p)")
        given = [k for k in ("yield_stress", "flow_curve", "johnson_cook") if getattr(self, k) is not None]
        if len(given) > 1:
            raise ValueError(f"give one flow-stress model: {' and '.join(given)} are both set "
                             "(yield_stress [+ hardening_modulus], flow_curve, or johnson_cook)")
        return self

    @property
    def flow_model(self) -> str:
        """One of :data:`FLOW_MODELS`."""
        if self.johnson_cook is not None:
            return "Johnson–Cook"
        if self.flow_curve is not None:
            return "tabulated flow curve"
        if self.hardening_modulus is not None:
            return "linear hardening"
        return "ideally plastic" if self.yield_stress is not None else "elastic"

    @property
    def initial_yield_stress(self) -> float | None:
        """The flow stress at eps_p = 0 (at rate0 and room temperature), Pa; None when elastic."""
        if self.johnson_cook is not None:
            return self.johnson_cook.initial_yield_stress
        if self.flow_curve is not None:
            return self.flow_curve[0][1]
        return self.yield_stress

    @model_validator(mode="after")
    def _one_parametrisation(self) -> "Material":
        en = (self.youngs_modulus is not None, self.poissons_ratio is not None)
        lm = (self.lame_lambda is not None, self.lame_mu is not None)
        if all(en) and not any(lm):
            return self
        if all(lm) and not any(en):
            if self.lame_lambda + 2.0 * self.lame_mu / 3.0 <= 0:
                raise ValueError("lame_lambda + 2 lame_mu / 3 (the bulk modulus) must be > 0")
            return self
        raise ValueError(
            "give either youngs_modulus and poissons_ratio, or lame_lambda and lame_mu")

    @property
    def lam(self) -> float:
        """First Lame constant, Pa."""
        if self.lame_lambda is not None:
            return self.lame_lambda
        e, nu = self.youngs_modulus, self.poissons_ratio
        return e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))

    @property
    def mu(self) -> float:
        """Shear modulus, Pa."""
        if self.lame_mu is not None:
            return self.lame_mu
        return self.youngs_modulus / (2.0 * (1.0 + self.poissons_ratio))

    @property
    def c1(self) -> float:
        """Longitudinal (P) wave speed, m/s."""
        return math.sqrt((self.lam + 2.0 * self.mu) / self.density)

    @property
    def c2(self) -> float:
        """Shear (S) wave speed, m/s."""
        return math.sqrt(self.mu / self.density)

    @property
    def z1(self) -> float:
        """Longitudinal impedance rho c1, Pa s/m."""
        return self.density * self.c1

    @property
    def z2(self) -> float:
        """Shear impedance rho c2, Pa s/m."""
        return self.density * self.c2


# --------------------------------------------------------------------------- boundaries
class FreeSide(_Model):
    """Traction-free side (sigma.n = 0)."""

    kind: Literal["free"] = "free"


class VelocitySide(_Model):
    """Prescribed velocity, ramped linearly from 0 over ``ramp_time`` when it is > 0."""

    kind: Literal["velocity"]
    velocity: Vector = Field(
        description="prescribed velocity [x, y] of the side", json_schema_extra=_unit("m/s"))
    ramp_time: Float = Field(default=0.0, ge=0, description="linear ramp from zero, 0 = at once",
                             json_schema_extra=_unit("s"))


class TractionSide(_Model):
    """Prescribed traction sigma.n, ramped linearly from 0 over ``ramp_time`` when it is > 0."""

    kind: Literal["traction"]
    traction: Vector = Field(
        description="prescribed traction sigma.n [x, y] (outward normal n; pressure p is -p n)",
        json_schema_extra=_unit("Pa"))
    ramp_time: Float = Field(default=0.0, ge=0, description="linear ramp from zero, 0 = at once",
                             json_schema_extra=_unit("s"))


class SymmetrySide(_Model):
    """Plane of symmetry: zero normal velocity and zero shear traction."""

    kind: Literal["symmetry"]


class PeriodicSide(_Model):
    """Periodic: glued to the opposite side, which must say periodic too."""

    kind: Literal["periodic"]


# the time-table side loads live in their own module, which builds on the types above
from .tables import PressureSide, TractionTableSide  # noqa: E402

SideCondition = Annotated[
    Union[FreeSide, VelocitySide, TractionSide, SymmetrySide, PeriodicSide, PressureSide, TractionTableSide],
    Field(discriminator="kind")]

OPPOSITE = {"left": "right", "right": "left", "bottom": "top", "top": "bottom"}


class PlaneWave(_Model):
    """Initial plane wave ``v = amplitude * a * sin(2 pi (x.n) / wavelength)``, travelling along n.

    ``a = n`` for a P wave, ``a`` perpendicular to ``n`` for an S wave; the stress is the
    wave's own (docs/theory.md, plane waves), so the exact solution is the translated field.
    """

    kind: Literal["P", "S"] = Field(description='"P" (longitudinal) or "S" (shear)')
    direction: Direction = Field(default=(1.0, 0.0), description="propagation direction n (normalised)")
    amplitude: Float = Field(default=1.0, description="velocity amplitude", json_schema_extra=_unit("m/s"))
    wavelength: Float = Field(gt=0, description="wavelength along n", json_schema_extra=_unit("m"))

SIDES_1D = ("left", "right")
SIDES_2D = ("left", "right", "bottom", "top")


# --------------------------------------------------------------------------- bodies
class Layer(_Model):
    """1D body: a layer of thickness ``thickness`` along x, uniform across y and z.

    Plane waves along x; x is the layer's normal direction, y its tangential direction.
    """

    kind: Literal["layer"]
    material: Str = Field(description="name of a [materials.*] table")
    thickness: Float = Field(gt=0, description="layer thickness H", json_schema_extra=_unit("m"))
    cells: Int = Field(ge=2, description="number of cells across the thickness")
    position: Float = Field(default=0.0, description="x of the left face",
                            json_schema_extra=_unit("m"))
    initial_velocity: Vector = Field(
        default=(0.0, 0.0), description="initial velocity [normal (x), tangential (y)]",
        json_schema_extra=_unit("m/s"))
    initial_wave: PlaneWave | None = Field(
        default=None, description="initial plane wave along x added to initial_velocity (accuracy studies)")
    sides: dict[Literal["left", "right"], SideCondition] = Field(
        default_factory=dict,
        description="boundary condition per side (left, right); default free; a side named by a "
                    "contact must not have one")


class Block(_Model):
    """2D plane-strain rectangular body on a structured grid."""

    kind: Literal["block"]
    material: Str = Field(description="name of a [materials.*] table")
    width: Float = Field(gt=0, description="extent along x", json_schema_extra=_unit("m"))
    height: Float = Field(gt=0, description="extent along y", json_schema_extra=_unit("m"))
    cells: tuple[Annotated[Int, Field(ge=2)], Annotated[Int, Field(ge=2)]] = Field(
        description="cells [nx, ny], each >= 2")
    origin: Vector = Field(default=(0.0, 0.0), description="lower-left corner [x, y]",
                                        json_schema_extra=_unit("m"))
    initial_velocity: Vector = Field(
        default=(0.0, 0.0), description="initial velocity [x, y]", json_schema_extra=_unit("m/s"))
    initial_wave: PlaneWave | None = Field(
        default=None, description="initial plane wave added to initial_velocity (accuracy studies)")
    sides: dict[Literal["left", "right", "bottom", "top"], SideCondition] = Field(
        default_factory=dict,
        description="boundary condition per side (left, right, bottom, top); default free")


# the mapped body's keys live in a module of their own (they use the types above)
from .mapped import MappedBody  # noqa: E402

Body = Annotated[Union[Layer, Block, MappedBody], Field(discriminator="kind")]


# --------------------------------------------------------------------------- dies
class MotionTable(_Model):
    """A prescribed motion history: rows of ``time`` with the die's translation and rotation,
    piecewise linear in time between the rows (``motion.table``).

    Translation: ``velocity`` (its integral, piecewise quadratic, places the die) or
    ``displacement`` from the die's place at t = 0; rotation: ``angular_velocity`` or ``angle``
    (about ``motion.center``). Each step the die is placed exactly where the table puts it at the
    step's start, and the contact solves with the step's mean velocity (the change of that
    placement over the step divided by dt): the die never drifts from the table. The rows may
    instead come from a CSV ``file`` (read when the scenario is loaded, its columns written into
    the resolved scenario).
    """

    file: Str | None = Field(default=None, description="CSV file of the rows, relative to the scenario "
                             "file: a header naming the columns (time and vx, vy or x, y; omega or angle) "
                             "then one row per line")
    time: list[Float] | None = Field(default=None, description="times of the rows: from 0, increasing, "
                                     "reaching end_time", json_schema_extra=_unit("s"))
    velocity: list[Vector] | None = Field(default=None, description="translation velocity [x, y] at each "
                                          "time", json_schema_extra=_unit("m/s"))
    displacement: list[Vector] | None = Field(default=None, description="displacement [x, y] from the "
                                              "place at t = 0 at each time (the first row [0, 0])",
                                              json_schema_extra=_unit("m"))
    angular_velocity: list[Float] | None = Field(default=None, description="rotation rate at each time (2D)",
                                                 json_schema_extra=_unit("rad/s"))
    angle: list[Float] | None = Field(default=None, description="rotation angle at each time, "
                                      "counter-clockwise (2D, the first row 0)", json_schema_extra=_unit("rad"))

    @model_validator(mode="after")
    def _rows(self) -> "MotionTable":
        src = f" (from {self.file})" if self.file is not None else ""
        if self.time is None:
            if self.file is not None:
                raise ValueError("file is read when the scenario is loaded from its TOML file "
                                 "(simcontact validate / run); here no rows were read")
            raise ValueError("time is missing: give the rows (time with velocity or displacement, "
                             "angular_velocity or angle) or a CSV file")
        t = self.time
        if len(t) < 2:
            raise ValueError(f"time{src}: {len(t)} row(s); allowed: at least 2 rows")
        if t[0] != 0.0:
            raise ValueError(f"time{src}: the first row is at {t[0]:g} s; allowed: the table starts at 0")
        for i in range(1, len(t)):
            if not t[i] > t[i - 1]:
                raise ValueError(f"time{src}: row {i} ({t[i]:g} s) does not follow row {i - 1} "
                                 f"({t[i - 1]:g} s); allowed: strictly increasing times")
        if self.velocity is not None and self.displacement is not None:
            raise ValueError(f"give velocity or displacement{src}, not both")
        if self.angular_velocity is not None and self.angle is not None:
            raise ValueError(f"give angular_velocity or angle{src}, not both")
        cols = {k: getattr(self, k) for k in ("velocity", "displacement", "angular_velocity", "angle")
                if getattr(self, k) is not None}
        if not cols:
            raise ValueError(f"no motion column{src}: give velocity or displacement, and/or "
                             "angular_velocity or angle")
        for k, v in cols.items():
            if len(v) != len(t):
                raise ValueError(f"{k}{src}: {len(v)} rows for {len(t)} times; allowed: one per time")
        if self.displacement is not None and tuple(self.displacement[0]) != (0.0, 0.0):
            raise ValueError(f"displacement{src}: the first row is {list(self.displacement[0])}; allowed: "
                             "[0, 0] (the die starts where its shape puts it)")
        if self.angle is not None and self.angle[0] != 0.0:
            raise ValueError(f"angle{src}: the first row is {self.angle[0]:g} rad; allowed: 0")
        return self

    @property
    def rotates(self) -> bool:
        return self.angular_velocity is not None or self.angle is not None


class Motion(_Model):
    """Prescribed rigid motion of a die: translation and rotation about ``center``, constant
    (``velocity``, ``angular_velocity``) or from a time table (``table``)."""

    velocity: Vector = Field(default=(0.0, 0.0), description="translation velocity (constant)",
                                          json_schema_extra=_unit("m/s"))
    angular_velocity: Float = Field(default=0.0, description="rotation rate about center (2D, constant)",
                                    json_schema_extra=_unit("rad/s"))
    center: Vector | None = Field(
        default=None, description="centre of rotation; default the die's own centre (2D)",
        json_schema_extra=_unit("m"))
    table: MotionTable | None = Field(default=None, description="motion history instead of the constant "
                                      "velocity and angular_velocity")

    @model_validator(mode="after")
    def _table_or_constant(self) -> "Motion":
        if self.table is not None and (self.velocity != (0.0, 0.0) or self.angular_velocity != 0.0):
            raise ValueError("give table or the constant velocity / angular_velocity, not both")
        return self

    @property
    def moving(self) -> bool:
        return self.table is not None or self.velocity != (0.0, 0.0) or self.angular_velocity != 0.0


class RigidBody(_Model):
    """A die with mass: moved by Newton's laws from the contact forces (``dies.<die>.rigid_body``).

    Per unit area in 1D, per unit depth in 2D. The die keeps its velocity over each step (the one
    the contact solves with); after the step its centre of mass moves by dt times it and the
    contact force of the step (minus what the bodies received) plus ``force`` changes it.
    """

    mass: Float = Field(gt=0, description="mass (per unit area in 1D, per unit depth in 2D)",
                        json_schema_extra=_unit("kg/m^2 (1D), kg/m (2D)"))
    moment_of_inertia: Float | None = Field(
        default=None, gt=0, description="moment of inertia about the centre of mass, per unit depth "
                                        "(2D, required there)", json_schema_extra=_unit("kg m"))
    center_of_mass: Vector | None = Field(
        default=None, description="centre of mass at t = 0 (2D); default the die's own centre",
        json_schema_extra=_unit("m"))
    initial_velocity: Vector = Field(default=(0.0, 0.0), description="velocity [x, y] at t = 0",
                                     json_schema_extra=_unit("m/s"))
    initial_angular_velocity: Float = Field(default=0.0, description="spin at t = 0 (2D), counter-clockwise",
                                            json_schema_extra=_unit("rad/s"))
    force: Vector = Field(default=(0.0, 0.0), description="constant applied force [x, y] on the die",
                          json_schema_extra=_unit("N/m^2 (1D), N/m (2D)"))


class PlaneDie(_Model):
    """1D rigid wall: the plane x = position; it lies on the side of the body its contact names."""

    kind: Literal["plane"]
    position: Float = Field(description="x of the wall surface at t = 0", json_schema_extra=_unit("m"))
    motion: Motion = Field(default_factory=Motion, description="prescribed motion")
    rigid_body: RigidBody | None = Field(default=None, description="mass and inertia: the die moves by "
                                         "Newton's laws instead of motion")


class HalfPlaneDie(_Model):
    """2D rigid half-plane {x : (x - point).normal <= 0}; ``normal`` points out of the die."""

    kind: Literal["half_plane"]
    point: Vector = Field(description="a point of the surface", json_schema_extra=_unit("m"))
    normal: Direction = Field(description="outward normal of the die (towards the body)")
    motion: Motion = Field(default_factory=Motion, description="prescribed motion")
    rigid_body: RigidBody | None = Field(default=None, description="mass and inertia: the die moves by "
                                         "Newton's laws instead of motion")


class CircleDie(_Model):
    """2D rigid cylinder (circle in plane strain)."""

    kind: Literal["circle"]
    center: Vector = Field(description="centre at t = 0", json_schema_extra=_unit("m"))
    radius: Float = Field(gt=0, description="radius", json_schema_extra=_unit("m"))
    motion: Motion = Field(default_factory=Motion, description="prescribed motion")
    rigid_body: RigidBody | None = Field(default=None, description="mass and inertia: the die moves by "
                                         "Newton's laws instead of motion")


class PolygonDie(_Model):
    """2D rigid convex polygon, vertices in either orientation (corners allowed)."""

    kind: Literal["polygon"]
    vertices: list[Vector] = Field(min_length=3, description="vertices, each corner once, in order "
                                   "around the polygon (either orientation); convex",
                                                json_schema_extra=_unit("m"))
    motion: Motion = Field(default_factory=Motion, description="prescribed motion")
    rigid_body: RigidBody | None = Field(default=None, description="mass and inertia: the die moves by "
                                         "Newton's laws instead of motion")


# profile and level-set dies live in their own module, which builds on the types above
from .shapes import LevelSetDie, ProfileDie  # noqa: E402

Die = Annotated[Union[PlaneDie, HalfPlaneDie, CircleDie, PolygonDie, ProfileDie, LevelSetDie],
                Field(discriminator="kind")]


# --------------------------------------------------------------------------- contacts
class Contact(_Model):
    """A side of a body that may touch a rigid die or a side of another body, with Coulomb friction.

    Give ``die`` for body-die contact, or ``other_body`` and ``other_side`` for two deformable
    bodies (the paper's inequality (1.6)); exactly one of the two.
    """

    body: Str = Field(description="name of a [bodies.*] table")
    side: Str = Field(description="side of that body: left, right (1D); bottom, top too (2D)")
    die: Str | None = Field(default=None, description="name of a [dies.*] table (body-die contact)")
    other_body: Str | None = Field(default=None, description="the other body (two-body contact)")
    other_side: Str | None = Field(default=None,
                                   description="the other body's side facing ``side`` (two-body contact; between "
                                               "blocks the opposite one, a mapped body's any side)")
    friction: Float = Field(default=0.0, ge=0, description="Coulomb friction coefficient f (0 = frictionless)",
                            json_schema_extra=_unit("1"))

    @model_validator(mode="after")
    def _die_or_body(self) -> "Contact":
        if (self.die is None) == (self.other_body is None):
            raise ValueError("give either die (body-die contact) or other_body and other_side (two bodies)")
        if self.other_body is not None and self.other_side is None:
            raise ValueError("other_body needs other_side")
        if self.die is not None and self.other_side is not None:
            raise ValueError("other_side belongs to a two-body contact; this contact names a die")
        return self

    @property
    def is_two_body(self) -> bool:
        return self.other_body is not None


# --------------------------------------------------------------------------- solver, output
class Solver(_Model):
    """Time stepping and contact-solver settings."""

    cfl: Float = Field(default=0.9, gt=0, le=CFL_LIMIT,
                       description=f"Courant number dt c1_max / dx, in (0, {CFL_LIMIT}]",
                       json_schema_extra=_unit("1"))
    order: Annotated[Literal[1, 2], BeforeValidator(_literal_exact)] = Field(default=1, description="order of the Godunov scheme: 1, or 2 (limited "
                                                      "wave-propagation corrections; in 2D Strang splitting, "
                                                      "or unsplit)")
    limiter: Literal["minmod", "mc", "superbee", "van_leer"] = Field(
        default="mc", description="wave limiter of the second-order scheme")
    reconstruction: Literal["auto", "mc", "mc_thinc_bvd"] = Field(
        default="auto", description='order 2: "mc", the limited corrections of solver.limiter; "mc_thinc_bvd", '
                                    "MUSCL(MC)-THINC-BVD on the P waves (fronts stay 1-2 cells wide) and the "
                                    "sub-cell release at rigid-die contacts and free sides (the rebound exact to "
                                    "~1e-5 at CFL 0.9, docs/accuracy.md), split scheme and MC limiter only; "
                                    '"auto", mc_thinc_bvd on the grid bodies that touch a rigid die when the '
                                    "scheme is split with the MC limiter, mc elsewhere (the plan says which)")
    thinc_beta: Float = Field(default=8.0, ge=2.0, le=16.0,
                              description="steepness of the THINC candidate of mc_thinc_bvd (1/cell): 8 measured "
                                          "best; above 16 the tanh profile is ill-conditioned in double precision",
                              json_schema_extra=_unit("1"))
    contact_tolerance: Float = Field(default=1e-8, gt=0,
                                     description="contact accuracy eps: stop when |l^{n+1}-l^n| <= tau eps "
                                                 "and the successive approximation moves w by <= eps",
                                     json_schema_extra=_unit("m/s"))
    uzawa_tau: Float | Literal["auto"] = Field(
        default="auto", description='Uzawa step tau; "auto" = alpha / c, half the bound tau < 2 alpha / c (fastest measured)',
        json_schema_extra=_unit("s/m"))
    max_outer_iterations: Int = Field(default=200, ge=1, description="successive-approximation limit")
    max_inner_iterations: Int = Field(default=2000, ge=1, description="Uzawa iteration limit per outer step")
    diagonal_sequence: Bool = Field(default=False,
                                    description="the paper's diagonal sequence: k Uzawa iterations in outer step k")
    unsplit: Bool = Field(default=False,
                          description="2D, order 2: one unsplit update per step with transverse corrections "
                                      "(corner transport) instead of alternating x, y sweeps: no splitting error, "
                                      "about 1.65x the time per step")

    kinematics: Literal["small", "finite"] = Field(
        default="small", description='"small": small strain on the undeformed grid; "finite": updated Lagrangian, '
                                     "the grid nodes move with the material, the geometry, density and time step "
                                     "follow the current grid, Jaumann stress rate (2D plane strain, split scheme; "
                                     "docs/finite-deformation.md)")

    @model_validator(mode="after")
    def _unsplit_is_second_order(self) -> "Solver":
        if self.unsplit and self.order != 2:
            raise ValueError("unsplit = true needs order = 2 (the first-order scheme is split)")
        if self.kinematics == "finite":
            if self.unsplit:
                raise ValueError('kinematics = "finite" runs the split scheme of the mapped grid only: set '
                                 "unsplit = false")
            if self.reconstruction == "mc_thinc_bvd":
                raise ValueError('kinematics = "finite": reconstruction = "mc_thinc_bvd" is not built for moving '
                                 'grids; allowed: "mc" or "auto" (which takes MC there)')
        if self.reconstruction == "mc_thinc_bvd":
            if self.order != 2:
                raise ValueError('reconstruction = "mc_thinc_bvd" needs order = 2 (it reconstructs the '
                                 "second-order corrections)")
            if self.unsplit:
                raise ValueError('reconstruction = "mc_thinc_bvd" is built for the split scheme only: '
                                 "set unsplit = false (or reconstruction = \"mc\")")
            if self.limiter != "mc":
                raise ValueError(f'reconstruction = "mc_thinc_bvd" has the MC limiter as its linear candidate '
                                 f'(and on the S waves): limiter = "{self.limiter}" is not allowed with it; '
                                 'set limiter = "mc" or leave it out')
        return self


#: Output precisions of the body fields: float64 (the state as computed) or float32 (half the file)
PRECISIONS = ("float64", "float32")


class Probe(_Model):
    """A named point or set of cells of a body whose fields the history records at every history
    output time: ``point`` (the cell nearest to it), ``side`` (the cells along one side) or ``box``
    (the cells whose centres lie in it); exactly one of the three."""

    body: Str = Field(description="name of a [bodies.*] table")
    point: list[Float] | None = Field(
        default=None, min_length=1, max_length=2,
        description="[x] (layer) or [x, y] (block): the cell whose centre is nearest",
        json_schema_extra=_unit("m"))
    side: Str | None = Field(default=None, description="the cells along this side: left, right (1D); bottom, top too (2D)")
    box: list[list[Float]] | None = Field(
        default=None, min_length=2, max_length=2,
        description="[[x_min, y_min], [x_max, y_max]] ([[x_min], [x_max]] for a layer): the cells whose "
                    "centres lie in it", json_schema_extra=_unit("m"))
    fields: list[Str] | None = Field(
        default=None, min_length=1,
        description="the body fields recorded (v1, v2, s11, s22, s33, s12, u1, u2; eps_p, yielding with "
                    "plasticity); default all of them")

    @model_validator(mode="after")
    def _one_place(self) -> "Probe":
        given = [k for k in ("point", "side", "box") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of point, side or box" + (f" (got {', '.join(given)})" if given else ""))
        return self


class Output(_Model):
    """Where and how often the run writes its HDF5 file, and what goes in it."""

    path: Str | None = Field(default=None,
                             description="output file; default runs/<scenario name>.h5 (relative to the working directory)")
    every_steps: Int | None = Field(default=None, ge=1, description="write every N steps")
    interval: Float | None = Field(default=None, gt=0,
                                   description="write at the first step reaching each multiple of interval "
                                               "(steps keep the CFL number; the time reached is recorded); "
                                               "default end_time/100 when every_steps is unset",
                                   json_schema_extra=_unit("s"))
    history_every_steps: Int | None = Field(
        default=None, ge=1, description="write the history (energies, forces, iterations, probes) every N "
                                        "steps; default: with the fields")
    history_interval: Float | None = Field(
        default=None, gt=0, description="write the history at the first step reaching each multiple of "
                                        "history_interval; default: with the fields",
        json_schema_extra=_unit("s"))
    fields: list[Str] | None = Field(
        default=None, min_length=1,
        description="the body fields written at each output time (v1, v2, s11, s22, s33, s12, u1, u2; "
                    "eps_p, yielding with plasticity); default all of them")
    precision: Literal["float64", "float32"] = Field(
        default="float64", description="storage of the body fields: float64, or float32 (half the file; "
                                       "7 significant digits)")
    probes: dict[TableName, Probe] = Field(
        default_factory=dict, description="named points or sets of cells whose fields the history records")
    compression: Literal["none", "deflate"] = Field(default="none", description="HDF5 filter for field data")

    @model_validator(mode="after")
    def _one_schedule(self) -> "Output":
        if self.every_steps is not None and self.interval is not None:
            raise ValueError("give every_steps or interval, not both")
        if self.history_every_steps is not None and self.history_interval is not None:
            raise ValueError("give history_every_steps or history_interval, not both")
        return self

    @property
    def history_has_own_schedule(self) -> bool:
        """True when the history is written on a schedule of its own (not with the fields)."""
        return self.history_every_steps is not None or self.history_interval is not None


class Scenario(_Model):
    """A whole simcontact scenario."""

    name: PlainName | None = Field(default=None, description="scenario name, the output file runs/<name>.h5 "
                                  f"({NAME_RULE}); default the file name without .toml")
    exact_solution: Literal["layer", "bars", "plane_wave", "hertz", "hertz_impact"] | None = Field(
        default=None, description="the exact solution this scene has, used by `simcontact accuracy`; "
                                  "unset = errors against the finest run")
    end_time: Float = Field(gt=0, description="simulated time at which the run ends", json_schema_extra=_unit("s"))
    geometry: Literal["plane_strain", "axisymmetric"] = Field(
        default="plane_strain",
        description="what a 2D scene's (x, y) plane is: 'plane_strain' (per unit depth), or 'axisymmetric': "
                    "the (r, z) half-plane of bodies of revolution about the y axis, x = r >= 0, y = z, s33 the "
                    "hoop stress; energies J and forces N of the whole body (docs/axisymmetric.md). 1D layers: "
                    "plane_strain only")
    materials: dict[TableName, Material] = Field(min_length=1, description="named materials")
    bodies: dict[TableName, Body] = Field(min_length=1, description="named bodies")
    dies: dict[TableName, Die] = Field(default_factory=dict, description="named rigid dies")
    contacts: dict[TableName, Contact] = Field(default_factory=dict, description="named contacts")
    solver: Solver = Field(default_factory=Solver, description="solver settings")
    output: Output = Field(default_factory=Output, description="output settings")

    @model_validator(mode="before")
    @classmethod
    def _expand_presets(cls, data):
        # here rather than on Material: the message names the table (materials.<name>.preset)
        from .presets import with_preset

        if isinstance(data, dict) and isinstance(data.get("materials"), dict):
            materials = {}
            for name, table in data["materials"].items():
                try:
                    materials[name] = with_preset(table)
                except ValueError as err:
                    raise ValueError(f"materials.{name}.preset: {err}") from None
            data = {**data, "materials": materials}
        return data

    @property
    def dimension(self) -> int:
        """Space dimension of the scene (1 for layers, 2 for blocks)."""
        return 1 if isinstance(next(iter(self.bodies.values())), Layer) else 2

    @property
    def axisymmetric(self) -> bool:
        """Whether the scene is the (r, z) half-plane of bodies of revolution."""
        return self.geometry == "axisymmetric"
