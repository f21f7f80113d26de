"""The finite-deformation step next to the fixed mapped grid's (``python -m benchmarks.bench_finite``,
in ``make bench``): printed, never asserted.

The same square as a mapped grid (``rotated_rectangle``: the mapped kernels do all their
face-frame arithmetic on it), free sides, a plane P wave of 50 m/s through it, first and second
order, once with ``solver.kinematics = "small"`` (the grid fixed) and once ``"finite"`` (the grid
moving: node velocities, node motion, geometry, quality and the Jaumann rotation every step), in
the same process and interleaved; million cell-updates per second and the finite/small ratio of
the time per step. The issue's target at 800^2: at most 2.5x.

CPU time per step, the least over repeats (see :mod:`.bench_mapped`), one thread.
"""

from __future__ import annotations

import argparse

import numpy as np

from simcontact.plan import build_plan
from simcontact.scenario import validate
from simcontact.simulation import Simulation

from .bench import STEEL
from .bench_mapped import cpu_time_per_step


def scene(n: int, order: int, kinematics: str) -> dict:
    wave = {"kind": "P", "direction": [1, 1], "wavelength": 0.01 / np.sqrt(2), "amplitude": 50.0}
    body = {"kind": "mapped", "shape": {"kind": "rotated_rectangle", "width": 0.01, "height": 0.01},
            "material": "m", "cells": [n, n], "initial_wave": wave}
    return {"end_time": 1.0, "materials": {"m": STEEL}, "bodies": {"b": body},
            "solver": {"cfl": 0.9, "order": order, "kinematics": kinematics}}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="200,800", help="comma-separated n of n^2 grids")
    ap.add_argument("--seconds", type=float, default=2.0, help="time per measurement")
    args = ap.parse_args(argv)
    print("order    cells   small Mcell/s   finite Mcell/s   finite/small time per step")
    for order in (1, 2):
        for n in (int(v) for v in args.sizes.split(",")):
            sims = {}
            for kin in ("small", "finite"):
                s = validate(scene(n, order, kin), "bench-finite")
                sims[kin] = Simulation(s, build_plan(s))
            best = {kin: float("inf") for kin in sims}
            for _ in range(2):  # interleaved: the machine's load falls on both alike
                for kin, sim in sims.items():
                    best[kin] = min(best[kin], cpu_time_per_step(sim, args.seconds / 2))
            rate = {kin: n * n / t / 1e6 for kin, t in best.items()}
            print(f"{order:5d} {n:5d}^2 {rate['small']:15.1f} {rate['finite']:16.1f} "
                  f"{best['finite'] / best['small']:26.2f}")


if __name__ == "__main__":
    main()
