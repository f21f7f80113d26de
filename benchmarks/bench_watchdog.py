"""The watchdog's cost: steps with the checks of a run, three ways, timed interleaved in one process.

``python -m benchmarks.bench_watchdog configs/machining.toml [--steps N] [--batch K]`` — each of
three simulations of the scene is advanced ``K`` steps in turn (so that the machine's drifting
load falls on all alike) until each has made ``N`` steps, with after each step

* ``every 16``: the full check (:meth:`Watchdog.__call__`) every :data:`WATCH_EVERY` steps only
  (the watchdog before the every-step balance);
* ``each step``: the every-step energy balance (:meth:`Watchdog.each_step`) plus the full check
  every :data:`WATCH_EVERY` steps (what a run does now);
* ``full each step``: the full check after every step (the option rejected for its cost).

Prints each variant's time per step and its ratio to ``every 16``: of the totals, the median
and quartiles of the rounds' ratios, and of the fastest tenth of the rounds (on a machine
shared with other work, the least disturbed rounds). The march's own energy sum is in all three (it is part of the march);
its cost shows against the code before it only (docs/output.md gives both figures).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from simcontact.plan import build_plan
from simcontact.scenario import load_scenario
from simcontact.simulation import Simulation
from simcontact.watchdog import WATCH_EVERY, Watchdog

VARIANTS = ("every 16", "each step", "full each step")


def _step(sim: Simulation, dog: Watchdog, variant: str) -> None:
    sim.advance(sim.dt_max)
    if variant == "full each step":
        dog()
        return
    if variant == "each step":
        dog.each_step()
    if sim.step % WATCH_EVERY == 0:
        dog()


def bench(path: str, steps: int, batch: int, overrides: list[str] | None = None,
          clock=time.perf_counter) -> dict[str, list[float]]:
    """Seconds per step of each variant in each round (lists of equal length), by ``clock``."""
    s = load_scenario(path, overrides or [])
    runs = []
    for variant in VARIANTS:
        sim = Simulation(s, build_plan(s))
        runs.append((sim, Watchdog(sim, s), variant))
    for sim, dog, variant in runs:  # compile and warm up
        for _ in range(WATCH_EVERY):
            _step(sim, dog, variant)
    rounds: dict[str, list[float]] = {v: [] for v in VARIANTS}
    done = 0
    while done < steps:
        k = (done // batch) % len(runs)  # each round in another order: no variant always first
        for sim, dog, variant in runs[k:] + runs[:k]:
            start = clock()
            for _ in range(batch):
                _step(sim, dog, variant)
            rounds[variant].append((clock() - start) / batch)
        done += batch
    return rounds


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config")
    ap.add_argument("--steps", type=int, default=4000, help="steps of each variant")
    ap.add_argument("--batch", type=int, default=160, help="steps of one variant in a row")
    ap.add_argument("--set", action="append", default=[], help="scenario override, as simcontact run --set")
    ap.add_argument("--cpu", action="store_true",
                    help="this thread's CPU time instead of wall time (a loaded machine: the time "
                         "other processes take does not count; run with SIMCONTACT_THREADS unset)")
    a = ap.parse_args(argv)
    rounds = bench(a.config, a.steps, a.batch, a.set, time.thread_time if a.cpu else time.perf_counter)
    base = np.array(rounds["every 16"])
    print(f"{a.config}: {a.steps} steps per variant, rounds of {a.batch} steps, interleaved, "
          f"{'CPU' if a.cpu else 'wall'} time")
    for variant in VARIANTS:
        t = np.array(rounds[variant])
        r = t / base
        print(f"  {variant:15s} {1e6 * np.median(t):8.1f} us/step   x every 16: total {t.sum() / base.sum():.3f}, "
              f"median of the rounds {np.median(r):.3f} (quartiles {np.quantile(r, 0.25):.3f}-"
              f"{np.quantile(r, 0.75):.3f}), fastest tenth {np.quantile(t, 0.1) / np.quantile(base, 0.1):.3f}")


if __name__ == "__main__":
    main()
