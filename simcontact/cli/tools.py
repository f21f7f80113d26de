"""Commands around a run, registered on the ``simcontact`` app: ``info``, ``xdmf``, ``repair``,
``schema``, ``new``. The work is in ``simcontact/tools/``; this module only parses arguments,
prints, and turns problems into one ``error`` line with exit code 2 (no traceback)."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from .app import app, console, out_console


def _write_text(out: Path, text: str) -> None:
    """Write ``text`` to ``out`` (creating its folder), or fail naming the file."""
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
    except OSError as err:
        _fail(f"cannot write {out}: {err.strerror or err}")


def _fail(message: str) -> None:
    console.print(f"[bold red]error[/]: {message}", highlight=False, soft_wrap=True)
    raise typer.Exit(2)


def _run_file(run: Path) -> Path:
    if not run.is_file():
        _fail(f"{run}: no such file")
    return run


@app.command()
def info(run: Path,
         plan: Annotated[bool, typer.Option(help="show the run's plan")] = True) -> None:
    """Show how RUN ended, its scenario's key parameters, its plan and the groups of its file."""
    from ..tools.info import read_info, render_info

    try:
        data = read_info(_run_file(run))
    except (OSError, ValueError, KeyError) as err:
        _fail(f"{run}: cannot be read as a simcontact run file ({err})")
    render_info(data, out_console, plan=plan)


@app.command()
def xdmf(run: Path,
         out: Annotated[Optional[Path], typer.Option("--out", help="sidecar path (default RUN with suffix .xdmf)")] = None,
         ) -> None:
    """Write RUN.xdmf beside RUN: the body fields of every output time, for ParaView / VisIt."""
    from ..output.xdmf import write_xdmf

    try:
        res = write_xdmf(_run_file(run), out)
    except (OSError, ValueError, KeyError) as err:
        _fail(f"{run}: {err}")
    fields = "; ".join(f"{b}: {', '.join(res.fields[b])}" for b in res.bodies)
    out_console.print(f"[green]wrote[/] {res.path}: {res.times} output times, bodies {fields}", highlight=False, soft_wrap=True)
    if not res.plain_readable:
        console.print(f"[yellow]note[/]: {run} is still flagged as being written (a run going on, or "
                      f"killed): ParaView cannot open it before `simcontact repair {run}`", highlight=False, soft_wrap=True)


@app.command()
def repair(run: Path,
           force: Annotated[bool, typer.Option(help="repair even while a process has the file open")] = False,
           ) -> None:
    """Make a killed run's file readable by every tool: clear the SWMR superblock flags (as
    h5clear -s), drop a half-written output time, set status 'interrupted'."""
    from ..tools.repair import RepairError, repair_run

    try:
        res = repair_run(_run_file(run), force=force)
    except (RepairError, OSError) as err:
        _fail(str(err))
    if not res.changed:
        out_console.print(f"{run}: nothing to repair (status {res.status_before}, "
                          f"{res.times_kept} output times)", highlight=False, soft_wrap=True)
        return
    done = []
    if res.flags_cleared:
        done.append(f"superblock flags 0x{res.flags_before:02x} cleared")
    for group, n in res.trimmed.items():
        done.append(f"{group}: {n} half-written output time{'s' if n > 1 else ''} dropped")
    if res.status_before != res.status_after:
        done.append(f"status {res.status_before} -> {res.status_after}")
    if res.sidecar:
        done.append(f"{res.sidecar} rewritten")
    out_console.print(f"[green]repaired[/] {run}: " + "; ".join(done)
                      + f"; {res.times_kept} output times", highlight=False, soft_wrap=True)


@app.command()
def schema(out: Annotated[Optional[Path], typer.Option("--out", help="write the schema to FILE instead of printing it")] = None,
           ) -> None:
    """Print the JSON Schema of the scenario format (for editors: see docs/scenarios.md, 'Editor completion')."""
    from ..tools.schema import schema_text

    text = schema_text()
    if out is None:
        typer.echo(text, nl=False)
        return
    _write_text(out, text)
    console.print(f"[green]wrote[/] {out}", highlight=False, soft_wrap=True)


class StarterKind(str, Enum):
    layer = "layer"
    machining = "machining"
    two_body = "two-body"


@app.command()
def new(kind: StarterKind,
        out: Annotated[Optional[Path], typer.Option("--out", help="write the scenario to FILE instead of printing it")] = None,
        overwrite: Annotated[bool, typer.Option(help="replace an existing FILE")] = False) -> None:
    """Write a commented starter scenario: KIND is layer, machining or two-body."""
    from ..tools.starters import NotAvailable, starter

    try:
        text = starter(kind.value, out)
    except NotAvailable as err:
        _fail(str(err))
    if out is None:
        typer.echo(text, nl=False)
        return
    if out.exists() and not overwrite:
        _fail(f"{out} already exists; choose another path or pass --overwrite")
    _write_text(out, text)
    console.print(f"[green]wrote[/] {out}: edit it, then `simcontact validate {out}`", highlight=False, soft_wrap=True)


@app.command("rod-shape")
def rod_shape(run: Path,
              body: Annotated[Optional[str], typer.Option(help="the rod (default: the run's only body)")] = None,
              ) -> None:
    """Print the length and the end radii of a rod (a block of an axisymmetric run) at its first
    and last output times: the Taylor test's final length and foot radius (docs/axisymmetric.md)."""
    from ..output.reader import open_run
    from ..tools.rod_shape import rod_shape as shape_of

    try:
        tree = open_run(_run_file(run))
        bodies = [n.name for n in tree["bodies"].children.values()]
        name = body or (bodies[0] if len(bodies) == 1 else None)
        if name is None or name not in bodies:
            _fail(f"{run}: --body must name one of the bodies ({', '.join(bodies)})")
        shapes = shape_of(tree[f"bodies/{name}"].ds)
    except (OSError, ValueError, KeyError) as err:
        _fail(f"{run}: {err}")
    first, last = shapes[0], shapes[-1]
    out_console.print(f"bodies.{name}: t = {first.time:.4g} s -> {last.time:.4g} s", highlight=False)
    for what, a, b in (("length", first.length, last.length), ("bottom radius", first.bottom_radius, last.bottom_radius),
                       ("top radius", first.top_radius, last.top_radius)):
        out_console.print(f"  {what:<14} {a * 1e3:9.4f} mm -> {b * 1e3:9.4f} mm  ({b / a:.4f})", highlight=False)
