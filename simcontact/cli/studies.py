"""``simcontact accuracy | solver-study``: what accuracy costs in time."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from ..scenario.loading import ScenarioError
from .app import SetOption, app, console, load_or_exit, out_console

def _floats(text: str, option: str = "--tol") -> list[float]:
    """Comma-separated numbers, or a clear error naming the option (exit 2)."""
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise typer.BadParameter(f"{text!r}: allowed comma-separated numbers, e.g. 1e-6,1e-10",
                                 param_hint=option) from None


def _ints(text: str, option: str) -> list[int]:
    """Comma-separated integers, or a clear error naming the option (exit 2)."""
    try:
        return [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise typer.BadParameter(f"{text!r}: allowed comma-separated integers, e.g. 1,2,4",
                                 param_hint=option) from None


@app.command()
def accuracy(scenario: Path, set_: SetOption = None,
             refine: Annotated[str, typer.Option(help="cell-count factors applied to every body, comma-separated")] = "1,2,4",
             order: Annotated[str, typer.Option(help="scheme orders, comma-separated")] = "1,2",
             tol: Annotated[Optional[str], typer.Option(help="contact tolerances eps (m/s), comma-separated; default the scenario's")] = None,
             out_dir: Annotated[Optional[Path], typer.Option(help="where runs, CSV and figure go (default runs/accuracy/<name>)")] = None) -> None:
    """What accuracy costs in time: run SCENARIO over a refinement ladder, scheme orders and
    contact tolerances; print error, steps, contact iterations and wall time; write CSV and a
    log-log figure of error against wall time."""
    from rich.table import Table

    from ..accuracy.errors import NoExactSolution
    from ..accuracy.study import metric_names, plot_study, run_study, write_csv

    s = load_or_exit(scenario, set_)
    tols = _floats(tol, "--tol") if tol else [s.solver.contact_tolerance]
    out_dir = out_dir or Path("runs") / "accuracy" / (s.name or scenario.stem)
    try:
        rows = run_study(scenario, _ints(refine, "--refine"), _ints(order, "--order"), tols,
                         out_dir, set_ or [],
                         progress=lambda k, n, p: console.print(f"  [{k}/{n}] {p}", highlight=False))
    except (NoExactSolution, RuntimeError, ScenarioError) as err:
        console.print(f"[bold red]error[/]: {err}", highlight=False)
        raise typer.Exit(2) from None
    against = f"exact solution '{s.exact_solution}'" if s.exact_solution else "the finest run"
    table = Table(title=f"{s.name}: error against {against}")
    extra = metric_names(rows)
    for col in ("cells", "order", "eps (m/s)", "steps", "Uzawa iterations", "wall (s)", "error", "observed order", *extra):
        table.add_column(col.replace("_", " "), justify="right")
    for r in rows:
        table.add_row(str(r.cells), str(r.order), f"{r.tolerance:g}", str(r.steps), str(r.contact_iterations),
                      f"{r.wall_time_s:.3f}", f"{r.error:.3e}", "" if r.observed_order != r.observed_order else f"{r.observed_order:.2f}",
                      *(f"{r.metrics[k]:.4g}" if k in r.metrics else "" for k in extra))
    out_console.print(table)
    csv_path = write_csv(rows, out_dir / "accuracy.csv")
    fig = plot_study(rows, out_dir / "accuracy.png", f"{s.name}: error against {against}")
    out_console.print(f"wrote {csv_path} and {fig}", highlight=False)


@app.command("solver-study")
def solver_study_cmd(eps: Annotated[str, typer.Option(help="contact tolerances eps (m/s), comma-separated")] = "1e-2,1e-4,1e-6,1e-8,1e-10",
                     problems: Annotated[int, typer.Option(help="random tilted-die problems")] = 20000,
                     diagonal: Annotated[bool, typer.Option(help="the paper's diagonal sequence")] = False,
                     out: Annotated[Optional[Path], typer.Option("--out", help="CSV file")] = None) -> None:
    """The contact solver alone: eps against Uzawa iterations, solves/s and the residual of the
    Coulomb conditions, on random tilted-die problems."""
    import csv

    from rich.table import Table

    from ..accuracy.solver_study import solver_study

    rows = solver_study(_floats(eps, "--eps"), n=problems, diagonal=diagonal)
    table = Table(title=f"contact solver, {problems} random 2D die problems ({'diagonal sequence' if diagonal else 'full iteration'})")
    for col in ("eps (m/s)", "solves/s", "Uzawa mean", "Uzawa max", "outer mean", "converged", "residual median", "residual max"):
        table.add_column(col, justify="right")
    for r in rows:
        table.add_row(f"{r['eps']:g}", f"{r['solves_per_s']:,.0f}", f"{r['inner_mean']:.1f}", str(r["inner_max"]),
                      f"{r['outer_mean']:.1f}", f"{r['converged']:.3f}", f"{r['residual_median']:.2e}",
                      f"{r['residual_max']:.2e}")
    out_console.print(table)
    if out:
        try:
            with open(out, "w", newline="") as fh:
                w = csv.DictWriter(fh, fieldnames=list(rows[0]))
                w.writeheader()
                w.writerows(rows)
        except OSError as err:
            console.print(f"[bold red]error[/]: --out {str(out)!r}: {err.strerror or err}", highlight=False)
            raise typer.Exit(2) from None
        out_console.print(f"wrote {out}", highlight=False)
