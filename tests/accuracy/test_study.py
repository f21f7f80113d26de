"""`simcontact accuracy` and `simcontact solver-study` run end to end and measure what they say."""

import csv

import pytest

from typer.testing import CliRunner

from simcontact.accuracy.solver_study import solver_study
from simcontact.cli import app

from ..conftest import MACHINING_TOOL_FED

runner = CliRunner()


def test_accuracy_on_layer_writes_csv_and_figure(tmp_path):
    """The layer's rebound error against its exact solution falls with the grid at first order at CFL 0.9
    with the observed rate 1/2 of a smeared release (tolerance 0.4-0.6 around the measured 0.50: the
    rate of a first-order scheme at a discontinuity); CSV and figure written."""
    r = runner.invoke(app, ["accuracy", "configs/layer_slip.toml", "--set", "bodies.layer.cells=50",
                            "--set", "solver.cfl=0.9", "--set", "end_time=6e-6", "--refine", "1,2,4",
                            "--order", "1,2", "--tol", "1e-6,1e-10", "--out-dir", str(tmp_path)])
    assert r.exit_code == 0, r.output
    rows = list(csv.DictReader(open(tmp_path / "accuracy.csv")))
    assert len(rows) == 12
    assert (tmp_path / "accuracy.png").read_bytes()[:4] == b"\x89PNG"
    first = {(int(x["refine"]), float(x["tolerance"])): float(x["error"]) for x in rows if x["order"] == "1"}
    # first order at CFL 0.9 converges at the rate 1/2 of docs/verification.md (measured 0.50)
    rate = [float(x["observed_order"]) for x in rows if x["order"] == "1" and x["refine"] == "4"]
    assert all(0.4 < q < 0.6 for q in rate)
    assert first[(4, 1e-6)] < first[(1, 1e-6)]
    assert all(int(x["contact_iterations"]) > 0 for x in rows)


def test_accuracy_against_finest_run_when_no_exact_solution(tmp_path):
    """Without an exact solution the error is measured against the finest run: zero there, and
    falling monotonically towards it (no tolerance: a strict ordering)."""
    # the tool fed into the strip from t = 0 (MACHINING_TOOL_FED): a contact that loads the strip
    # within the 4 us (the shipped scene's strip is only touching the tool with its corner then)
    tool_fed = [a for key in MACHINING_TOOL_FED for a in ("--set", key)]
    r = runner.invoke(app, ["accuracy", "configs/machining.toml", *tool_fed, "--set", "bodies.specimen.cells=[40, 5]",
                            "--set", "end_time=4e-6", "--refine", "1,2,4", "--order", "1",
                            "--out-dir", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert "the finest run" in r.output
    rows = list(csv.DictReader(open(tmp_path / "accuracy.csv")))
    err = {int(x["refine"]): float(x["error"]) for x in rows}
    assert err[4] == 0.0 and err[1] > err[2] > 0


@pytest.mark.parametrize("exact, why", [("hertz", "circle die"), ("hertz_impact", "axisymmetric scene")])
def test_accuracy_refuses_a_mismatched_exact_solution(tmp_path, exact, why):
    """An exact solution that does not fit the scene (Hertz needs a circle die, Hertz impact a
    sphere in an axisymmetric scene) is refused, exit 2."""
    r = runner.invoke(app, ["accuracy", "configs/layer_slip.toml", "--set", f"exact_solution='{exact}'",
                            "--set", "bodies.layer.cells=20", "--refine", "1", "--order", "1", "--out-dir", str(tmp_path)])
    assert r.exit_code == 2 and why in r.output


def test_solver_study_tolerance_buys_residual():
    """Tighter eps costs iterations and buys a smaller Coulomb residual; every solve converges."""
    rows = solver_study([1e-2, 1e-6, 1e-10], n=2000)
    assert all(r["converged"] == 1.0 for r in rows)
    assert rows[0]["inner_mean"] < rows[-1]["inner_mean"]
    assert rows[-1]["residual_max"] < rows[0]["residual_max"]
    assert rows[-1]["residual_max"] < 1e-8
