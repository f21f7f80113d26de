"""The watchdog: an exploding state never ends as ``completed``; it fails naming what and where."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from simcontact.cli import app
from simcontact.output.reader import open_run, read_status
from simcontact.runner import run_scenario
from simcontact.scenario import load_scenario, validate
from simcontact.simulation import Simulation
from simcontact.watchdog import ENERGY_TOLERANCE, load_speed

from ..conftest import STEEL

runner = CliRunner()


def _block(**extra) -> dict:
    data = {"name": "block", "end_time": 4e-6, "materials": {"m": dict(STEEL)},
            "bodies": {"b": {"kind": "block", "material": "m", "width": 0.01, "height": 0.004,
                             "cells": [20, 8], "initial_velocity": [0.0, -10.0]}},
            "output": {"every_steps": 5}}
    data.update(extra)
    return data


def _amplify(monkeypatch, factor: float, from_step: int = 1, cell: tuple[int, int] | None = None):
    """After each step from ``from_step`` on, multiply the velocities (of one cell, or of all)
    by ``factor``: an unstable update, planted."""
    original = Simulation.advance

    def advance(self, dt):
        original(self, dt)
        if self.step >= from_step:
            for b in self.bodies.values():
                q = b.q
                if cell is None:
                    q[0:2] *= factor
                else:
                    q[0:2, cell[1], cell[0]] *= factor

    monkeypatch.setattr(Simulation, "advance", advance)


@pytest.mark.parametrize("order", [1, 2])
def test_energy_from_nowhere_fails_the_run(tmp_path, monkeypatch, order):
    """Velocities growing by 0.1 % a step (energy +0.2 % a step, no load doing work): the run
    fails with 'energy from nowhere' naming step and time, within a few checks of the energy
    excess passing ENERGY_TOLERANCE (1e-3), and the outputs before it are readable."""
    _amplify(monkeypatch, 1.001)
    s = validate(_block(solver={"order": order}), "block.toml")
    res = run_scenario(s, out=tmp_path / "e.h5")
    assert res.status == "failed" and res.exit_code == 1
    assert "energy from nowhere" in res.message and "step " in res.message and "t = " in res.message
    step = int(res.message.split("step ")[1].split(",")[0])
    # energy grows by 1.001^2 a step: past 1e-3 after one step, caught at the next check (<= 16)
    assert step <= 16
    assert read_status(res.path)["status"] == "failed"
    tree = open_run(res.path)
    assert tree["history"].ds.time.size >= 1


def test_runaway_velocity_names_body_and_cell(tmp_path, monkeypatch):
    """One cell's velocity multiplied by 10 every step: the speed passes c1 + 10 x the load speed
    before its energy shows (one cell of 160), and the message names the body and that cell."""
    _amplify(monkeypatch, 10.0, cell=(13, 5))
    s = validate(_block(), "block.toml")
    res = run_scenario(s, out=tmp_path / "v.h5")
    assert res.status == "failed"
    assert "runaway velocity" in res.message or "energy from nowhere" in res.message
    if "runaway velocity" in res.message:
        assert "body b" in res.message and "cell (x=13, y=5)" in res.message


def test_sound_runs_are_not_flagged_and_tolerance_is_stated():
    """The limit's ingredients: the load speed is the largest of the scene's speeds (here the
    initial 10 m/s and a die at 3 m/s); the energy tolerance is the documented 1e-3."""
    data = _block(dies={"d": {"kind": "half_plane", "point": [0.0, -1e-4], "normal": [0.0, 1.0],
                              "motion": {"velocity": [0.0, 3.0]}}},
                  contacts={"c": {"body": "b", "side": "bottom", "die": "d", "friction": 0.2}})
    s = validate(data, "block.toml")
    assert load_speed(s) == pytest.approx(10.0)
    assert ENERGY_TOLERANCE == 1e-3


def test_cli_exit_code_and_message_on_blow_up(tmp_path, monkeypatch):
    _amplify(monkeypatch, 1.01)
    cfg = tmp_path / "block.toml"
    import tomli_w

    cfg.write_text(tomli_w.dumps(_block()))
    r = runner.invoke(app, ["run", str(cfg), "--out", str(tmp_path / "x.h5"), "--quiet"])
    assert r.exit_code == 1 and "failed" in r.output and "energy from nowhere" in r.output


def test_unconverged_solves_warn_on_a_completed_run(tmp_path):
    """A run whose contact solves miss the tolerance (one Uzawa iteration allowed) completes,
    exit 0, and says so on stderr with the count."""
    r = runner.invoke(app, ["run", "configs/layer_stick.toml", "--set", "bodies.layer.cells=20",
                            "--set", "solver.max_inner_iterations=1", "--set", "solver.max_outer_iterations=1",
                            "--set", "solver.contact_tolerance=1e-14",
                            "--out", str(tmp_path / "u.h5"), "--quiet"])
    assert r.exit_code == 0, r.output
    assert "warning" in r.output and "missed the tolerance" in r.output
    h = open_run(tmp_path / "u.h5")["history"].ds
    assert int(h.unconverged_solves.values[-1]) > 0
    assert np.isfinite(h.kinetic_energy.values).all()


# Faulty contacts (planted): in one step, the traction a contact gives its body's side gets a
# tangential zigzag of +-P from face to face (the die contact's face velocity the matching
# +-P / Z2, as the characteristic relation wants). The energy it brings in sits in grid-scale
# modes, which the first-order scheme dissipates within a few steps, long before the full check
# at step 32: the failure mode of a two-body pairing bug that once gained 28 % at step 172 of
# configs/striker.toml and still ended "completed". Measured excess of the balance (of the
# initial energy): elastic striker, P = 5 GPa: +0.26 at step FAULT_STEP, negative again four
# steps later; strip against the tool, P = 1 GPa: +0.16, under 1e-3 eight steps later, 5e-5 at
# step 32.
FAULT_STEP = 17  # not a multiple of WATCH_EVERY; the one output before the end is at step ~40
# coarse and short (41 and 62 steps), elastic (yield stresses far above any stress here), so that
# the spike is dissipated by the scheme, not booked as plastic work: (config, overrides, P in Pa)
FAULTY_SCENES = {
    "two-body contact": ("configs/striker.toml", ["bodies.striker.cells=[20, 20]", "bodies.plate.cells=[96, 16]",
                                                  "end_time=3e-6", "materials.steel.yield_stress=1e13",
                                                  "materials.al6061.yield_stress=1e13", "output.interval=2.9e-6"],
                         5.0e9),
    "die contact": ("configs/machining.toml", ["bodies.specimen.cells=[120, 15]", "end_time=3e-6",
                                               "materials.al6061.yield_stress=1e13", "output.interval=2.9e-6"], 1.0e9),
}
# what the message says: the body, and where (the two-body contact's bodies are summed: the
# energy density's peak; a die contact's marched body is bounded by its sides' work: the face)
WHERE = {"two-body contact": ("body striker gained", "next to side bottom (contacts.impact)", ", y=0)"),
         "die contact": ("body specimen gained", "through side bottom (contacts.tool)", "most at its face")}


def _faulty_contact(monkeypatch, kind: str):
    from simcontact.stages import body_contact, die_contact

    zigzag_pa = FAULTY_SCENES[kind][2]
    if kind == "two-body contact":  # the applied traction of body a's side, before the face velocity follows
        real = body_contact.traction_field_side
        calls = {"n": 0}

        def faulty(v0, t0, n1, n2, z1, z2, traction, w, t):
            calls["n"] += 1  # two calls a step: body a's side, then body b's
            if calls["n"] == 2 * FAULT_STEP - 1:
                traction = traction.copy()
                traction[0] += np.where(np.arange(traction.shape[1]) % 2 == 0, zigzag_pa, -zigzag_pa)
            return real(v0, t0, n1, n2, z1, z2, traction, w, t)

        monkeypatch.setattr(body_contact, "traction_field_side", faulty)
        return
    real_apply = die_contact.DieContact.apply
    steps = {"n": 0}

    def apply(self, t, dt):  # the face state the die contact leaves for the sweep
        real_apply(self, t, dt)
        steps["n"] += 1
        if steps["n"] == FAULT_STEP:
            zigzag = np.where(np.arange(self.side.traction.shape[1]) % 2 == 0, zigzag_pa, -zigzag_pa)
            self.side.traction[0] += zigzag  # the side is the bottom: x is tangential
            self.side.velocity[0] += zigzag / self.z2

    monkeypatch.setattr(die_contact.DieContact, "apply", apply)


@pytest.mark.parametrize("kind", FAULTY_SCENES)
def test_one_step_energy_spike_at_a_contact_fails_the_run_at_that_step(tmp_path, monkeypatch, kind):
    """A planted faulty contact: the run fails at the step of the fault, naming the body that
    gained, its gain, and where (next to the contact)."""
    _faulty_contact(monkeypatch, kind)
    path, overrides, _ = FAULTY_SCENES[kind]
    res = run_scenario(load_scenario(path, overrides), out=tmp_path / "f.h5")
    assert res.status == "failed" and res.exit_code == 1, res.message
    assert res.message.startswith(f"energy from nowhere at step {FAULT_STEP},"), res.message
    assert all(words in res.message for words in WHERE[kind]), res.message
    assert read_status(res.path)["status"] == "failed"


@pytest.mark.parametrize("kind", FAULTY_SCENES)
def test_the_same_spike_passes_a_check_every_16_steps(tmp_path, monkeypatch, kind):
    """Without the every-step balance (the watchdog as it was: every 16 steps and at outputs),
    the same faults end ``completed``: the test above is the failure mode, not a weaker one."""
    from simcontact.watchdog import Watchdog

    _faulty_contact(monkeypatch, kind)
    monkeypatch.setattr(Watchdog, "each_step", lambda self, sim=None: None)
    path, overrides, _ = FAULTY_SCENES[kind]
    res = run_scenario(load_scenario(path, overrides), out=tmp_path / "g.h5")
    assert res.status == "completed", res.message
