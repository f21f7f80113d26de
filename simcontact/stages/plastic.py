"""Plastic correction stages: radial return to von Mises after the elastic update.

An ideally plastic material gets :class:`PlasticCorrection` (the fast kernel of
:mod:`..kernels.plastic`, fused into the 2D first-order march); a hardening one (linear,
tabulated, Johnson–Cook) gets :class:`HardeningCorrection`, the variant of
:mod:`..kernels.hardening` compiled for its model, and, with Johnson–Cook's adiabatic heating,
the :class:`AdiabaticHeating` entry that holds the temperature field. An elastic or ideally
plastic material builds none of the hardening code.
"""

from __future__ import annotations

import numpy as np

from ..bodies import GridBody
from .. import threads
from ..kernels.hardening import JOHNSON_COOK, MODEL_CODES, return_kernel
from ..kernels import johnson_cook_series
from ..kernels.plastic import return_range
from .base import Stage
from .registry import Field, stage_kind
from .targets import BodyTarget, Target

PLASTIC_FIELDS = (
    Field("eps_p", "1", "equivalent plastic strain (accumulated)", lambda b: b.eps_p),
    Field("yielding", "1", "cell corrected to the yield surface since the previous output (plastic zone)",
          lambda b: b.yielding, "i1", ("elastic", "yielded")),
)


@stage_kind("plastic_correction", "plastic correction", section="cell", rank=10, fields=PLASTIC_FIELDS)
class PlasticCorrection(Stage):
    @staticmethod
    def needs(s):
        out = []
        for name, body in s.bodies.items():
            m = s.materials[body.material]
            y = m.yield_stress
            if y is not None and m.flow_model == "ideally plastic":
                out.append((BodyTarget(name), f"materials.{body.material}.yield_stress = {y:g} Pa is set: "
                            "radial return to von Mises"))
        return out

    @staticmethod
    def build(sim, entry):
        body = sim.bodies[entry.target.body]
        # a mapped or axisymmetric body's cells each have their own measure (area, ring volume)
        return (MappedPlasticCorrection if body.per_face else PlasticCorrection)(entry.target, body)

    def __init__(self, target: Target, body: GridBody):
        super().__init__(target)
        self.body = body
        self.mu = body.material.mu
        self.yield_stress = body.material.yield_stress
        self._q = body.flat
        self._eps_p = body.eps_p.reshape(-1)
        self._yielding = body.yielding.reshape(-1)
        self.work = {"plastic_work": 0.0}
        n = self._q.shape[1]
        self._chunks = threads.bounds(n, threads.chunk_count(n, n))

    def apply(self, t: float, dt: float) -> None:
        v = self.body.cell_volume
        works = threads.run_chunks(return_range, [(self._q, k0, k1, self.mu, self.yield_stress, self._eps_p,
                                                   self._yielding, v) for k0, k1 in self._chunks])
        self.work["plastic_work"] += sum(works)


def _hardening_reason(key: str, m) -> str:
    """Why a hardening material gets its return, in the plan's words."""
    if m.flow_model == "linear hardening":
        return (f"{key}.hardening_modulus: hardening: H = {m.hardening_modulus:g} Pa > 0 (flow stress "
                f"{m.yield_stress:g} Pa + H eps_p): exact radial return")
    if m.flow_model == "tabulated flow curve":
        c = m.flow_curve
        return (f"{key}.flow_curve: hardening: tabulated flow stress {c[0][1]:g} Pa at eps_p = 0 to {c[-1][1]:g} Pa "
                f"at eps_p = {c[-1][0]:g} ({len(c)} points, constant beyond): exact radial return")
    jc = m.johnson_cook
    heat = "with adiabatic heating" if jc.adiabatic_heating else "at room temperature (no heating)"
    return (f"{key}.johnson_cook: hardening, rate and thermal softening: Johnson–Cook A = "
            f"{jc.initial_yield_stress:g} Pa, B = {jc.hardening_coefficient:g} Pa, n = {jc.hardening_exponent:g}, "
            f"C = {jc.strain_rate_coefficient:g}, m = {jc.thermal_softening_exponent:g}, {heat}: "
            "radial return by safeguarded Newton")


def flow_law(m) -> tuple[int, np.ndarray, np.ndarray]:
    """The kernel's model code, ``law`` and ``table`` arrays of a hardening material (see
    :func:`..kernels.hardening.return_kernel`)."""
    model = MODEL_CODES[m.flow_model]
    table = np.zeros((3, 1))
    if m.flow_model == "linear hardening":
        law = np.array([m.yield_stress, m.hardening_modulus])
    elif m.flow_model == "tabulated flow curve":
        pts = np.array(m.flow_curve, dtype=float).T
        slope = np.zeros(pts.shape[1])
        slope[:-1] = np.diff(pts[1]) / np.diff(pts[0])
        table = np.ascontiguousarray(np.vstack([pts, slope]))
        law = np.zeros(1)
    else:
        jc = m.johnson_cook
        heat = jc.taylor_quinney / (m.density * jc.specific_heat) if jc.adiabatic_heating else 0.0
        law = np.array([jc.initial_yield_stress, jc.hardening_coefficient, jc.hardening_exponent,
                        jc.strain_rate_coefficient, jc.reference_strain_rate, jc.thermal_softening_exponent,
                        jc.room_temperature, jc.melting_temperature, heat])
    return model, law, table


@stage_kind("hardening_correction", "plastic correction with hardening", section="cell", rank=10,
            fields=PLASTIC_FIELDS)
class HardeningCorrection(Stage):
    """Radial return of a hardening material, the kernel variant of its flow model."""

    @staticmethod
    def needs(s):
        out = []
        for name, body in s.bodies.items():
            m = s.materials[body.material]
            if m.flow_model in MODEL_CODES:
                out.append((BodyTarget(name), _hardening_reason(f"materials.{body.material}", m)))
        return out

    @staticmethod
    def build(sim, entry):
        body = sim.bodies[entry.target.body]
        heating = sim.built("adiabatic_heating", entry.target)
        jc = body.material.flow_model == "Johnson–Cook"
        if body.mapped:
            cls = MappedJohnsonCookCorrection if jc else MappedHardeningCorrection
        else:
            cls = JohnsonCookCorrection if jc else HardeningCorrection
        return cls(entry.target, body, heating)

    def __init__(self, target: Target, body: GridBody, heating: "AdiabaticHeating | None" = None):
        super().__init__(target)
        self.body = body
        self.mu = body.material.mu
        self.model, self.law, self.table = flow_law(body.material)
        self.kernel = return_kernel(self.model, heating is not None)
        self._q = body.flat
        self._eps_p = body.eps_p.reshape(-1)
        self._yielding = body.yielding.reshape(-1)
        self._temperature = heating.temperature.reshape(-1) if heating is not None else np.zeros(1)
        self.work = {"plastic_work": 0.0}
        n = self._q.shape[1]
        self._chunks = threads.bounds(n, threads.chunk_count(n, n))

    def apply(self, t: float, dt: float) -> None:
        self.work["plastic_work"] += self._return(dt, self.body.cell_volume)

    def _return(self, dt: float, v: float) -> float:
        """The return of every cell; the plastic work with the cell volume ``v`` (J)."""
        works = threads.run_chunks(self.kernel, [(self._q, k0, k1, self.mu, self.law, self.table, self._eps_p,
                                                  self._yielding, self._temperature, v, dt)
                                                 for k0, k1 in self._chunks])
        return sum(works)


class JohnsonCookCorrection(HardeningCorrection):
    """The Johnson–Cook return with each cell's remembered power, rate and temperature factor
    (:mod:`..kernels.johnson_cook_series`): polynomial arithmetic in the cells that keep flowing,
    the reference return in the others; the memo is taken afresh every
    ``johnson_cook_series.REFRESH_STEPS`` steps."""

    def __init__(self, target: Target, body: GridBody, heating: "AdiabaticHeating | None" = None):
        super().__init__(target, body, heating)
        assert self.model == JOHNSON_COOK
        n = self._q.shape[1]
        self.kernel = johnson_cook_series.series_kernel(heating is not None)
        self._memo = johnson_cook_series.new_memo(n)
        self._deferred = np.zeros(n, dtype=np.int8)
        self._steps = 0

    def _return(self, dt: float, v: float) -> float:
        self._steps += 1
        if self._steps % johnson_cook_series.REFRESH_STEPS == 0:
            johnson_cook_series.forget(self._memo)
        works = threads.run_chunks(self.kernel, [(self._q, k0, k1, self.mu, self.law, self._eps_p, self._yielding,
                                                  self._temperature, self._memo, self._deferred, v, dt)
                                                 for k0, k1 in self._chunks])
        return sum(works)


class _MappedHardeningWork:
    """The hardening return on a mapped body, whose cells differ in area: the kernels' own sum is
    per unit cell volume, so the plastic work is summed afresh with each cell's area from what
    the return left, ``Y d`` per cell (``Y`` the returned equivalent stress, ``d`` the increment of
    eps_p; :func:`..kernels.mapped_cells.area_plastic_work`)."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self._eps_before = np.empty_like(self._eps_p)

    def apply(self, t: float, dt: float) -> None:
        from ..kernels.mapped_cells import area_plastic_work

        np.copyto(self._eps_before, self._eps_p)
        self._return(dt, 1.0)
        self.work["plastic_work"] += area_plastic_work(self._q, self._eps_before, self._eps_p, self.body._area_flat)


class MappedHardeningCorrection(_MappedHardeningWork, HardeningCorrection):
    """Linear or tabulated hardening on a mapped body (see :class:`_MappedHardeningWork`)."""


class MappedJohnsonCookCorrection(_MappedHardeningWork, JohnsonCookCorrection):
    """Johnson–Cook on a mapped body (see :class:`_MappedHardeningWork`)."""


HEATING_FIELDS = (Field("temperature", "K", "temperature, room temperature plus the adiabatic heating by "
                        "the plastic work", lambda b: b.temperature),)


@stage_kind("adiabatic_heating", "adiabatic heating", section="cell", rank=11, fields=HEATING_FIELDS)
class AdiabaticHeating:
    """The temperature field of a body heated by its plastic work (Johnson–Cook with
    ``adiabatic_heating``). Not stepped: the hardening return warms the cells as it returns them;
    this entry holds the field (``body.temperature``, K, from room temperature) and writes it."""

    @staticmethod
    def needs(s):
        out = []
        for name, body in s.bodies.items():
            jc = s.materials[body.material].johnson_cook
            if jc is not None and jc.adiabatic_heating:
                out.append((BodyTarget(name), f"materials.{body.material}.johnson_cook.adiabatic_heating = true: "
                            f"dT = beta sigma d eps_p / (rho c_p), beta = {jc.taylor_quinney:g}, c_p = "
                            f"{jc.specific_heat:g} J/(kg K), from {jc.room_temperature:g} K; output temperature"))
        return out

    @staticmethod
    def build(sim, entry):
        body = sim.bodies[entry.target.body]
        return AdiabaticHeating(body)

    def __init__(self, body: GridBody):
        self.body = body
        self.temperature = np.full(body.eps_p.shape, body.material.johnson_cook.room_temperature)
        body.temperature = self.temperature
class MappedPlasticCorrection(PlasticCorrection):
    """The return on a mapped body: the plastic work with each cell's own area."""

    def apply(self, t: float, dt: float) -> None:
        from ..kernels.mapped_cells import area_return_range

        area = self.body._area_flat
        works = threads.run_chunks(area_return_range, [(self._q, k0, k1, self.mu, self.yield_stress, self._eps_p,
                                                        self._yielding, area) for k0, k1 in self._chunks])
        self.work["plastic_work"] += sum(works)
