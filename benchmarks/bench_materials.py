"""Step time of the hardening materials against the elastic step (``python -m
benchmarks.bench_materials`` from the repository root; also part of ``make bench``): printed,
never asserted.

The worst case of each return: every cell yields every step. A square block is compressed
along x at 1e4 1/s between two velocity sides (symmetric top and bottom, its velocity field the
straining flow from t = 0): uniaxial strain, homogeneous, loading monotonically, so that after
the first few steps every cell returns in every step (a decaying wave would not keep it so
with hardening). Per model the elastic–plastic / elastic step ratio, each pair timed interleaved
against the same material's elastic twin; the fraction of cells that returned in the last step
is printed so that "worst case" is checked, not assumed.

Johnson–Cook is timed with the return a run uses (each cell's remembered power and predicted
rate, :mod:`simcontact.kernels.johnson_cook_series`) and, interleaved in the same batches, with
the reference return (:func:`simcontact.kernels.hardening.return_kernel`), from
:data:`ONSET_STEPS` steps after every cell yields: a cell's first steps of flow, where its plastic
strain is still small against the step's increment, take the reference return, the next ones
(its rate still settling) the two-step second tier (timed apart, ``onset ms/step``).
"""

from __future__ import annotations

import argparse

import numpy as np

import time
import types

from simcontact.kernels.hardening import JOHNSON_COOK, return_kernel
from simcontact.plan import build_plan
from simcontact.scenario import validate
from simcontact.scenario.presets import with_preset
from simcontact.simulation import Simulation

from simcontact.stages.plastic import HardeningCorrection, JohnsonCookCorrection
from simcontact.state import V1

from .bench import STEEL, _time_interleaved

RATE = 1e4  # 1/s
SIDE = 0.01  # m
#: Untimed steps of Johnson–Cook after every cell yields (the first tier holds from ~80)
ONSET_STEPS = 120

#: model -> (plastic material, its elastic twin)
MODELS = {
    "ideally plastic": (dict(STEEL, yield_stress=3e8), STEEL),
    "linear hardening": (dict(STEEL, yield_stress=3e8, hardening_modulus=1e9), STEEL),
    "tabulated (4 points)": (dict(STEEL, flow_curve=[[0, 3e8], [0.01, 3.2e8], [0.05, 3.5e8], [0.2, 4e8]]), STEEL),
    "Johnson-Cook, no heating": (with_preset({"preset": "copper-ofhc-jc", "johnson_cook": {"adiabatic_heating": False}}),
                                 None),
    "Johnson-Cook, heating": (with_preset({"preset": "copper-ofhc-jc"}), None),
}


def _elastic(material: dict) -> dict:
    keys = ("density", "youngs_modulus", "poissons_ratio", "lame_lambda", "lame_mu")
    return {k: v for k, v in material.items() if k in keys}


def _sim(n: int, order: int, material: dict) -> Simulation:
    v = 0.5 * RATE * SIDE
    data = {"end_time": 1.0, "materials": {"m": material},
            "bodies": {"b": {"kind": "block", "material": "m", "width": SIDE, "height": SIDE, "cells": [n, n],
                             "sides": {"left": {"kind": "velocity", "velocity": [v, 0.0]},
                                       "right": {"kind": "velocity", "velocity": [-v, 0.0]},
                                       "bottom": {"kind": "symmetry"}, "top": {"kind": "symmetry"}}}},
            "solver": {"cfl": 0.9, "order": order}}
    s = validate(data, "bench-materials")
    sim = Simulation(s, build_plan(s))
    b = sim.bodies["b"]
    b.q[V1] = -RATE * (b.cell_x - 0.5 * SIDE)[None, :]
    return sim


def _until_all_yield(sims: list[Simulation], max_steps: int = 100_000) -> None:
    """Step both simulations (elastic twin, plastic) until every cell of the plastic one yields
    in a step: the timing then starts in the worst case (at 400^2 the compression reaches the
    yield stress after ~100 steps, past any fixed warm-up of a few dozen)."""
    b = sims[1].bodies["b"]
    for _ in range(max_steps):
        b.yielding[:] = 0
        for sim in sims:
            sim.advance(sim.dt_max)
        if b.yielding.all():
            return
    raise RuntimeError("the compression never made every cell yield")


def _with_reference_return(sim: Simulation) -> Simulation:
    """``sim`` with its Johnson–Cook stage running the reference return (no memo)."""
    for stage in sim.stages:
        if isinstance(stage, JohnsonCookCorrection):
            stage.kernel = return_kernel(JOHNSON_COOK, stage._temperature.size > 1)
            stage.apply = types.MethodType(HardeningCorrection.apply, stage)
            stage._return = types.MethodType(HardeningCorrection._return, stage)
    return sim


def _onset(sims: list[Simulation], steps: int) -> float:
    """Seconds per step of the last simulation over ``steps`` steps (all of them stepped)."""
    t_last = 0.0
    for _ in range(steps):
        for sim in sims:
            t0 = time.perf_counter()
            sim.advance(sim.dt_max)
        t_last += time.perf_counter() - t0
    return t_last / steps


def bench_materials(seconds: float, n: int = 400, orders=(1, 2)) -> list[dict]:
    rows = []
    for order in orders:
        for name, (plastic, elastic) in MODELS.items():
            sims = [_sim(n, order, _elastic(plastic) if elastic is None else elastic), _sim(n, order, plastic)]
            names = [name]
            jc = "Johnson" in name
            if jc:
                sims.append(_with_reference_return(_sim(n, order, plastic)))
                names.append(f"{name}, reference return")
            _until_all_yield(sims)
            onset = _onset(sims[:2], ONSET_STEPS) if jc else float("nan")
            if jc:
                for _ in range(ONSET_STEPS):
                    sims[2].advance(sims[2].dt_max)
            times = _time_interleaved(sims, seconds, warm_steps=1)
            for sim, label, t_pl in zip(sims[1:], names, times[1:]):
                b = sim.bodies["b"]
                b.yielding[:] = 0
                sim.advance(sim.dt_max)
                rows.append({"order": order, "model": label, "cells": f"{n}^2", "elastic_ms": times[0] * 1e3,
                             "plastic_ms": t_pl * 1e3, "ratio": t_pl / times[0],
                             "onset_ms": onset * 1e3 if sim is sims[1] else float("nan"),
                             "yielding_fraction": float(np.count_nonzero(b.yielding)) / b.yielding.size})
    return rows


def print_materials(rows: list[dict]) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title="elastic-plastic / elastic step, homogeneous compression (worst case: every cell yields)")
    for col in ("order", "cells", "model", "elastic ms/step", "plastic ms/step", "ratio", "cells yielding",
                "onset ms/step"):
        table.add_column(col, justify="right")
    for r in rows:
        onset = "" if np.isnan(r["onset_ms"]) else f"{r['onset_ms']:.2f}"
        table.add_row(str(r["order"]), r["cells"], r["model"], f"{r['elastic_ms']:.2f}", f"{r['plastic_ms']:.2f}",
                      f"{r['ratio']:.2f}", f"{r['yielding_fraction']:.0%}", onset)
    Console().print(table)


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description="hardening materials: step time against the elastic step")
    p.add_argument("--seconds", type=float, default=1.0, help="time per measurement")
    p.add_argument("--cells", type=int, default=400, help="cells per side of the block")
    p.add_argument("--orders", type=int, nargs="+", default=[1, 2], help="orders of the scheme")
    p.add_argument("--models", nargs="+", default=None, help="model names (default: all), e.g. Johnson-Cook")
    args = p.parse_args(argv)
    if args.models:
        global MODELS
        MODELS = {k: v for k, v in MODELS.items() if any(m.lower() in k.lower() for m in args.models)}
    print_materials(bench_materials(args.seconds, args.cells, tuple(args.orders)))


if __name__ == "__main__":
    main()
