"""Refinement ladder x scheme order x contact tolerance for one scenario: error and cost.

Every run is a normal ``simcontact run`` (same code path, same file) with overrides; its
wall time is the run's own ``wall_time_s`` (compilation excluded by a warm-up run of the
coarsest case first).
"""

from __future__ import annotations

import csv
import itertools
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..output.reader import open_run
from ..runner import run_scenario
import tomllib

from ..scenario import load_scenario, validate
from ..scenario.loading import apply_overrides
from ..scenario.models import Layer, Scenario
from .errors import EXACT, reference_error


@dataclass
class StudyRow:
    refine: int
    cells: int  # total cells of all bodies
    order: int
    tolerance: float
    steps: int
    contact_iterations: int
    wall_time_s: float
    error: float
    observed_order: float  # from this row and the next coarser one of the same order/tolerance
    path: str
    # what else the exact solution measures (e.g. the signed errors of each quantity, a
    # coefficient of restitution): name -> value, in the exact solution's own order
    metrics: dict[str, float] = field(default_factory=dict)


def _variant(path: Path, overrides: list[str], extra: list[str], end_time: float | None = None) -> Scenario:
    """The scenario with overrides, writing only its final state (one output at the end)."""
    data = apply_overrides(tomllib.loads(Path(path).read_text()), overrides + extra)
    out = data.setdefault("output", {})
    out.pop("every_steps", None)
    if end_time is not None:
        data["end_time"] = end_time
    out["interval"] = data["end_time"]
    return validate(data, str(path))


def _cells_override(s: Scenario, factor: int) -> list[str]:
    out = []
    for name, b in s.bodies.items():
        if isinstance(b, Layer):
            out.append(f"bodies.{name}.cells={b.cells * factor}")
        else:
            out.append(f"bodies.{name}.cells=[{b.cells[0] * factor}, {b.cells[1] * factor}]")
    return out


def _total_cells(s: Scenario) -> int:
    return sum(b.cells if isinstance(b, Layer) else b.cells[0] * b.cells[1] for b in s.bodies.values())


def run_study(scenario_path: Path, refine: list[int], orders: list[int], tolerances: list[float],
              out_dir: Path, overrides: list[str] | None = None, progress=None) -> list[StudyRow]:
    """Run every combination; errors against the exact solution the scenario names, else
    against the finest run (highest refinement, highest order, smallest tolerance)."""
    base = load_scenario(scenario_path, overrides or [])
    exact = EXACT.get(base.exact_solution) if base.exact_solution else None
    out_dir.mkdir(parents=True, exist_ok=True)
    combos = list(itertools.product(sorted(refine), orders, tolerances))
    # warm-up: compile the kernels of every order before timing anything
    for order in orders:
        warm = _variant(scenario_path, overrides or [], [f"solver.order={order}"], end_time=base.end_time / 50)
        run_scenario(warm, out=out_dir / f"warmup_o{order}.h5", overwrite=True)
    results = []
    for k, (factor, order, tol) in enumerate(combos):
        s = _variant(scenario_path, overrides or [], _cells_override(base, factor) + [
            f"solver.order={order}", f"solver.contact_tolerance={tol!r}"])
        path = out_dir / f"{base.name}_r{factor}_o{order}_tol{tol:g}.h5"
        res = run_scenario(s, out=path, overwrite=True)
        if res.status != "completed":
            raise RuntimeError(f"{path}: run {res.status}: {res.message}")
        tree = open_run(path)
        iterations = int(tree["history"].ds.contact_iterations.values[-1])
        results.append((factor, order, tol, s, res, tree, iterations))
        if progress:
            progress(k + 1, len(combos), path)
    reference = None
    if exact is None:
        finest = max(results, key=lambda r: (r[0], r[1], -r[2]))
        reference = finest[5]
    rows: list[StudyRow] = []
    for factor, order, tol, s, res, tree, iterations in results:
        errs = exact(s, tree) if exact else reference_error(tree, reference)
        rows.append(StudyRow(factor, _total_cells(s), order, tol, res.steps, iterations, res.wall_time_s,
                             errs["error"], math.nan, str(res.path),
                             {k: float(v) for k, v in errs.items() if k != "error"}))
    for order, tol in itertools.product(orders, tolerances):
        line = sorted((r for r in rows if r.order == order and r.tolerance == tol), key=lambda r: r.refine)
        for coarse, fine in zip(line, line[1:]):
            if coarse.error > 0 and fine.error > 0:
                fine.observed_order = math.log(coarse.error / fine.error) / math.log(fine.refine / coarse.refine)
    return rows


def metric_names(rows: list[StudyRow]) -> list[str]:
    """The names of the rows' further metrics, in first-seen order."""
    return list(dict.fromkeys(k for r in rows for k in r.metrics))


def write_csv(rows: list[StudyRow], path: Path) -> Path:
    """One line per row: its fields, then one column per further metric."""
    extra = metric_names(rows)
    base = [k for k in asdict(rows[0]) if k != "metrics"]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=base + extra)
        w.writeheader()
        for r in rows:
            line = {k: v for k, v in asdict(r).items() if k != "metrics"}
            w.writerow({**line, **{k: r.metrics.get(k, "") for k in extra}})
    return path


def plot_study(rows: list[StudyRow], path: Path, title: str) -> Path:
    """Error against wall time on log-log axes, one line per (order, tolerance)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    keys = sorted({(r.order, r.tolerance) for r in rows})
    for order, tol in keys:
        line = sorted((r for r in rows if r.order == order and r.tolerance == tol), key=lambda r: r.refine)
        t = [r.wall_time_s for r in line]
        e = [max(r.error, 1e-16) for r in line]
        rates = [r.observed_order for r in line if np.isfinite(r.observed_order)]
        label = f"order {order}, eps {tol:g}" + (f" (observed order {np.mean(rates[-2:]):.2f})" if rates else "")
        ax.loglog(t, e, "o-", label=label)
        for r in line:
            ax.annotate(str(r.cells), (r.wall_time_s, max(r.error, 1e-16)), fontsize=7,
                        textcoords="offset points", xytext=(3, 3))
    ax.set_xlabel("wall time of the run (s)")
    ax.set_ylabel("relative error")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
