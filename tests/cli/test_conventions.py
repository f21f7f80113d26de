"""The command line follows the conventions of the tools around it: --version, shell
completion, -v / --log-level, progress lines a batch log can hold, --unset, plain help texts,
and a batch-only install that needs neither matplotlib nor dask."""

from __future__ import annotations

import re
import subprocess
import sys
from importlib.metadata import version

import pytest
from typer.testing import CliRunner

from simcontact import __version__
from simcontact.cli import app
from simcontact.output.reader import open_run
from simcontact.scenario.resources import human_bytes

runner = CliRunner()
SMALL = ["--set", "bodies.layer.cells=20"]


def test_version_is_written_once():
    """--version prints the package's version, which is the installed distribution's."""
    r = runner.invoke(app, ["--version"])
    assert r.exit_code == 0 and r.output.strip() == f"simcontact {__version__}"
    assert version("simcontact") == __version__


def test_python_dash_m_stays():
    p = subprocess.run([sys.executable, "-m", "simcontact", "--version"], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.strip() == f"simcontact {__version__}"


def test_shell_completion_script(monkeypatch):
    # typer takes the shell from the calling process (shellingham), not from an argument: a
    # suite started from make or a CI runner may have no shell above it, so bash is fixed here
    import shellingham

    monkeypatch.setattr(shellingham, "detect_shell", lambda *a, **k: ("bash", "/bin/bash"))
    r = runner.invoke(app, ["--show-completion"], prog_name="simcontact")
    assert r.exit_code == 0
    assert "complete" in r.output and "_SIMCONTACT_COMPLETE" in r.output
    assert "--install-completion" in runner.invoke(app, ["--help"]).output


def test_log_level_and_verbose(tmp_path):
    out = tmp_path / "l.h5"
    args = ["run", "configs/layer_slip.toml", *SMALL, "--out", str(out), "--quiet", "--overwrite"]
    quiet = runner.invoke(app, args)
    assert quiet.exit_code == 0 and " INFO " not in quiet.output
    info = runner.invoke(app, ["-v", *args])
    assert info.exit_code == 0
    assert re.search(r"INFO simcontact.runner: layer_slip: \d+ stages", info.output), info.output
    assert " DEBUG " not in info.output
    debug = runner.invoke(app, ["--log-level", "debug", *args])
    assert "DEBUG simcontact.runner: fields: output time 1 written" in debug.output
    bad = runner.invoke(app, ["--log-level", "loud", *args])
    assert bad.exit_code == 2 and "allowed debug, info, warning, error" in bad.output


def test_plain_progress_lines_in_a_batch_log(tmp_path):
    """stderr not a terminal (CliRunner's, as a Slurm log): plain lines while the run goes on,
    the last at 100 %, then the file and its size."""
    out = tmp_path / "l.h5"
    r = runner.invoke(app, ["run", "configs/layer_slip.toml", *SMALL, "--out", str(out), "--progress-every", "0"])
    assert r.exit_code == 0, r.output
    lines = [ln for ln in r.output.splitlines() if ln.startswith("layer_slip: t = ")]
    assert len(lines) >= 10 and "(100 %)" in lines[-1]
    assert "\x1b[" not in r.output  # no terminal control sequences
    size = human_bytes(out.stat().st_size)
    assert f"wrote {out.resolve()} ({size})" in r.output


def test_unset_switches_the_output_schedule(tmp_path):
    """output.interval cannot be replaced by output.every_steps with --set alone; with --unset it can."""
    out = tmp_path / "m.h5"
    base = ["run", "configs/machining.toml", "--set", "bodies.specimen.cells=[40, 6]", "--set", "end_time=1e-6",
            "--out", str(out), "--quiet"]
    r = runner.invoke(app, [*base, "--set", "output.every_steps=5"])
    assert r.exit_code == 2 and "give every_steps or interval, not both" in r.output
    r = runner.invoke(app, [*base, "--unset", "output.interval", "--set", "output.every_steps=5"])
    assert r.exit_code == 0, r.output
    with open_run(out) as tree:
        steps = tree["history"].ds.step.values
    assert list(steps[:-1]) == list(range(0, 5 * (len(steps) - 1), 5))


COMMANDS = ["run", "validate", "plan", "keys", "plot", "accuracy", "solver-study", "sweep", "collect", "info",
            "xdmf", "repair", "schema", "new"]


@pytest.mark.parametrize("command", [None, *COMMANDS])
def test_help_has_no_placeholders(command):
    r = runner.invoke(app, ([command] if command else []) + ["--help"], env={"COLUMNS": "300"})
    assert r.exit_code == 0, r.output
    for placeholder in ("{", "<list[", "<bool>"):
        assert placeholder not in r.output, (placeholder, r.output)


def test_command_summaries_are_whole_sentences():
    """Each command's summary in the list is its docstring's first paragraph on one line: typer
    kept the docstring's line breaks, which cut sentences in the middle."""
    import typer.main

    group = typer.main.get_command(app)
    r = runner.invoke(app, ["--help"], env={"COLUMNS": "400"})
    for name in COMMANDS:
        doc = group.commands[name].callback.__doc__
        first = " ".join(doc.strip().split("\n\n")[0].split())
        assert first in r.output, (name, first)


BLOCKED = """
import sys
for m in ("matplotlib", "dask", "distributed"):
    sys.modules[m] = None  # as if not installed
from simcontact.cli import app
for args in sys.argv[1:]:
    try:
        app(args.split("|"), prog_name="simcontact")
    except SystemExit as stop:
        print("exit", stop.code, flush=True)
        print("exit", stop.code, file=sys.stderr, flush=True)
"""


def test_a_batch_only_install_runs_and_names_the_missing_extras(tmp_path):
    """Without matplotlib and dask a run completes; plot and sweep say which extra to install."""
    run = "|".join(["run", "configs/layer_slip.toml", *SMALL, "--out", str(tmp_path / "l.h5"), "--quiet"])
    plot = "|".join(["plot", str(tmp_path / "l.h5"), "--out", str(tmp_path / "l.png")])
    sweep = "|".join(["sweep", "configs/layer_slip.toml", *SMALL, "--param", "contacts.impact.friction=0,0.1",
                      "--out-dir", str(tmp_path / "sw")])
    p = subprocess.run([sys.executable, "-c", BLOCKED, run, plot, sweep], capture_output=True, text=True)
    assert re.findall(r"^exit (\d+)$", p.stdout, re.M) == ["0", "2", "2"], p.stderr
    assert "Traceback" not in p.stderr
    parts = p.stderr.split("exit 0\n", 1)[1].split("exit 2\n")
    assert "simcontact plot needs matplotlib" in parts[0] and "pip install 'simcontact[plot]'" in parts[0]
    assert "simcontact sweep needs distributed" in parts[1] and "pip install 'simcontact[sweep]'" in parts[1]
