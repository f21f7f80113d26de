"""``simcontact plot``: figures of runs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import app, console

@app.command()
def plot(runs: Annotated[list[Path], typer.Argument(help="one or more run files (one row each)")],
         kind: Annotated[str, typer.Option(help="field | contact | energy | history")] = "field",
         field: Annotated[Optional[str], typer.Option(help="body variable, or mises / plastic_zone (default: yielding, the cells returned to the yield surface since the previous output, for a 2D run with plasticity, else mises; v1, v2, s11, s12 for a 1D run); with --kind history: comma-separated history variables (default: each die with mass's velocity and contact force, else the contact force)")] = None,
         times: Annotated[Optional[str], typer.Option(help="comma-separated output times in s (nearest output); default 4 spread over the run")] = None,
         deform: Annotated[float, typer.Option(help="displacement magnification")] = 1.0,
         mirror: Annotated[bool, typer.Option(help="with --kind field: draw each body's mirror image about x = 0 too (an axisymmetric run's whole meridian section)")] = False,
         body: Annotated[Optional[str], typer.Option(help="body to draw (default every body of the scene)")] = None,
         contact: Annotated[Optional[str], typer.Option(help="contact to draw with --kind contact (default the first)")] = None,
         out: Annotated[Optional[Path], typer.Option("--out", help="PNG or PDF file (default beside the first run)")] = None) -> None:
    """Draw runs: a field on the deformed bodies at chosen times (the plastic zone like the paper's
    Fig. 3), the contact pressure and shear, the energy histories, or any history variables (a
    die's velocity and contact force).

    Every panel of a field shares one colour scale (diverging about zero for a signed field);
    the energies of all runs share one axes.
    """
    from .. import plotting

    missing = [str(r) for r in runs if not r.exists()]
    if missing:
        console.print(f"[bold red]error[/]: no such run file: {', '.join(missing)}", highlight=False)
        raise typer.Exit(2)
    out = out or runs[0].with_name(f"{runs[0].stem}_{kind if kind != 'field' else (field or 'fields')}.png")
    try:
        if kind == "field":
            try:
                ts = [float(t) for t in times.split(",")] if times else None
            except ValueError:
                raise ValueError(f"--times {times!r}: allowed comma-separated times in s, e.g. 1e-6,2e-6") from None
            plotting.plot_fields(runs, field, ts, out, deform=deform, body=body, mirror=mirror)
        elif kind == "contact":
            plotting.plot_contact(runs, out, contact)
        elif kind == "energy":
            plotting.plot_energy(runs, out)
        elif kind == "history":
            plotting.plot_history(runs, [v.strip() for v in field.split(",")] if field else None, out)
        else:
            raise ValueError(f"--kind {kind!r}: allowed field, contact, energy, history")
    except (ValueError, KeyError) as err:
        console.print(f"[bold red]error[/]: {err}", highlight=False)
        raise typer.Exit(2) from None
    except OSError as err:  # not a run file, or a figure path that cannot be written
        what = err.filename or ", ".join(str(r) for r in runs)
        console.print(f"[bold red]error[/]: {what}: {err.strerror or err}; allowed: simcontact run files "
                      "(.h5), and --out in a writable directory", highlight=False)
        raise typer.Exit(2) from None
    console.print(f"wrote {out}", highlight=False)
