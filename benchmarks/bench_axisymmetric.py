"""The axisymmetric step against the plane-strain step (``python -m benchmarks.bench_axisymmetric``
from the repository root): printed, never asserted.

The same rod-like block (a 1 x 1 cm section, struck at its bottom by 1 m/s, free elsewhere; in
plane strain its left side is a symmetry plane, the mirror of the axis) at n^2 cells, first and
second order, the two geometries timed interleaved in one run (:func:`.bench._time_interleaved`),
so that the ratio is robust to the machine's drifting load. The axisymmetric step adds the hoop
source stage (once per step at order 1, two halves at order 2) and the per-face side kernels.
"""

from __future__ import annotations

import argparse

from simcontact.plan import build_plan
from simcontact.scenario import validate
from simcontact.simulation import Simulation

from .bench import STEEL, _time_interleaved


def rod_scene(n: int, order: int, geometry: str) -> dict:
    sides = {"bottom": {"kind": "velocity", "velocity": [0.0, 1.0]}}
    if geometry == "plane_strain":
        sides["left"] = {"kind": "symmetry"}
    return {"end_time": 1.0, "geometry": geometry, "materials": {"m": STEEL},
            "bodies": {"b": {"kind": "block", "material": "m", "width": 0.01, "height": 0.01, "cells": [n, n],
                             "sides": sides}},
            "solver": {"cfl": 0.9, "order": order}}


def bench_axisymmetric(seconds: float, n: int = 800) -> list[dict]:
    rows = []
    for order in (1, 2):
        cases = ("plane_strain", "axisymmetric")
        sims = [Simulation(s, build_plan(s)) for s in (validate(rod_scene(n, order, g), "bench-rz") for g in cases)]
        times = _time_interleaved(sims, seconds, warm_steps=5)
        for g, t in zip(cases, times):
            rows.append({"order": order, "geometry": g, "cells": f"{n}^2", "s_per_step": t})
        rows[-1]["ratio"] = times[1] / times[0]
        del sims
    return rows


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description="axisymmetric / plane-strain step (printed, not asserted)")
    p.add_argument("--seconds", type=float, default=2.0, help="time per measurement")
    p.add_argument("--cells", type=int, default=800, help="n of the n^2 grid")
    args = p.parse_args(argv)
    for r in bench_axisymmetric(args.seconds, args.cells):
        extra = f"  axisymmetric / plane strain = {r['ratio']:.3f}" if "ratio" in r else ""
        print(f"order {r['order']}  {r['geometry']:<13} {r['cells']}  {r['s_per_step'] * 1e3:8.2f} ms/step{extra}")


if __name__ == "__main__":
    main()
