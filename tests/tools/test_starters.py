"""``simcontact new``: commented starter scenarios that validate as written."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest
from typer.testing import CliRunner

from simcontact.cli import app
from simcontact.plan import build_plan
from simcontact.runner import run_scenario
from simcontact.scenario import load_scenario
from simcontact.tools.schema import SCHEMA_FILE
from simcontact.tools.starters import starter

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def said(result) -> str:
    return " ".join(result.output.split())


@pytest.mark.parametrize("kind", ["layer", "machining", "two-body"])
def test_starter_is_written_and_validates(tmp_path, kind):
    out = tmp_path / "sub" / f"my_{kind}.toml"
    r = runner.invoke(app, ["new", kind, "--out", str(out)])
    assert r.exit_code == 0, r.output
    text = out.read_text(encoding="utf-8")
    first = text.splitlines()[0]
    assert first.startswith("#:schema ")
    assert (out.parent / first.split(" ", 1)[1]).resolve() == SCHEMA_FILE  # relative to the file
    assert text.count("\n#") > 10  # commented
    r = runner.invoke(app, ["validate", str(out)])
    assert r.exit_code == 0, r.output
    assert f"valid {1 if kind == 'layer' else 2}D scenario 'my_{kind}'" in said(r)
    r = runner.invoke(app, ["new", kind, "--out", str(out)])
    assert r.exit_code == 2 and "already exists" in said(r)
    assert runner.invoke(app, ["new", kind, "--out", str(out), "--overwrite"]).exit_code == 0


def test_starters_in_configs_get_the_configs_directive():
    for kind in ("layer", "machining"):
        first = starter(kind, ROOT / "configs" / "x.toml").splitlines()[0]
        assert first == "#:schema ../simcontact/scenario/simcontact.schema.json"


def test_printed_starter_and_what_it_plans():
    r = runner.invoke(app, ["new", "machining"])
    assert r.exit_code == 0
    data = tomllib.loads(r.output)
    assert data["bodies"]["specimen"]["kind"] == "block" and data["dies"]["tool"]["kind"] == "circle"
    assert r.output.startswith("#:schema ")


def test_two_body_starter_and_unknown_kind():
    r = runner.invoke(app, ["new", "two-body"])
    assert r.exit_code == 0
    data = tomllib.loads(r.output)
    assert data["contacts"]["impact"]["other_body"] == "plate"
    r = runner.invoke(app, ["new", "anvil"])
    assert r.exit_code == 2 and "Traceback" not in r.output


def test_starters_run(tmp_path):
    """Both starters run (cut short) and their plans hold what the comments promise."""
    for kind, cut in (("layer", ["end_time=2e-6"]), ("machining", ["end_time=2e-6", "bodies.specimen.cells=[80, 10]"])):
        path = tmp_path / f"{kind}.toml"
        path.write_text(starter(kind, path), encoding="utf-8")
        s = load_scenario(path, cut)
        stages = build_plan(s).stages()
        assert "coulomb_friction" in stages
        assert ("plastic_correction" in stages) == (kind == "machining")
        res = run_scenario(s, out=tmp_path / f"{kind}.h5")
        assert res.status == "completed", res.message
