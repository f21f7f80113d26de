"""Run a scenario to its end time, streaming the output file, and say how it ended.

The file is created (and the output path checked) before any computing; every output time is
flushed; SIGINT/SIGTERM stop the loop cleanly (``status = interrupted``); a non-finite state
stops it with ``status = failed`` and the step, time, body and cell in ``status_message``.
"""

from __future__ import annotations

import signal
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from . import __version__
from .output.layout import build_layout, frame
from .output.writer import RunWriter, check_output_path
from .plan import Plan, build_plan
from .scenario.loading import to_toml
from .scenario.models import Scenario
from .simulation import NonFiniteState, Simulation

# Steps between two finiteness checks (also checked at every output time).
FINITE_CHECK_EVERY = 16


@dataclass
class RunResult:
    path: Path
    status: str  # completed | interrupted | failed
    message: str
    steps: int
    wall_time_s: float
    outputs: int


def default_output_path(s: Scenario) -> Path:
    return Path(s.output.path) if s.output.path else Path("runs") / f"{s.name}.h5"


class OutputSchedule:
    """Output every N steps, or every ``interval`` seconds (steps shortened to land on it)."""

    def __init__(self, s: Scenario):
        o = s.output
        self.every_steps = o.every_steps
        self.interval = None if o.every_steps else (o.interval or s.end_time / 100.0)
        self.end_time = s.end_time
        self._k = 1

    def limit_dt(self, t: float, dt: float) -> float:
        target = self.end_time
        if self.interval is not None:
            target = min(target, self._k * self.interval)
        return min(dt, target - t)

    def due(self, t: float, step: int, dt_max: float) -> bool:
        if t >= self.end_time - 1e-9 * dt_max:
            return True
        if self.every_steps is not None:
            return step % self.every_steps == 0
        if t >= self._k * self.interval - 1e-9 * dt_max:
            while self._k * self.interval <= t + 1e-9 * dt_max:
                self._k += 1
            return True
        return False


def run_scenario(scenario: Scenario, out: Path | None = None, overwrite: bool = False,
                 progress: Callable[[float, int], None] | None = None,
                 plan: Plan | None = None) -> RunResult:
    """Run ``scenario``; returns how it ended (the file says the same)."""
    path = Path(out) if out else default_output_path(scenario)
    check_output_path(path, overwrite)
    plan = plan or build_plan(scenario)
    sim = Simulation(scenario, plan)
    attrs = {"simcontact_version": __version__, "scenario_toml": to_toml(scenario),
             "plan": plan.to_text(), "plan_json": plan.to_json(), "scenario_name": scenario.name,
             "dimension": scenario.dimension, "status": "running", "status_message": "",
             "steps": 0, "wall_time_s": 0.0}
    writer = RunWriter(path, build_layout(sim), attrs, compression=scenario.output.compression)
    schedule = OutputSchedule(scenario)
    stop = {"signal": None}

    def on_signal(signum, _frame):
        stop["signal"] = signal.Signals(signum).name

    # handlers can only be installed from the main thread (a dask worker runs us elsewhere)
    previous = {}
    status, message = "completed", ""
    start = time.perf_counter()
    try:
        if threading.current_thread() is threading.main_thread():
            previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
        writer.write(sim.t, frame(sim))
        sim.reset_output_window()
        end = scenario.end_time
        while sim.t < end - 1e-9 * sim.dt_max:
            dt = schedule.limit_dt(sim.t, sim.dt_max)
            sim.advance(dt)
            if sim.step % FINITE_CHECK_EVERY == 0:
                sim.check_finite()
            if schedule.due(sim.t, sim.step, sim.dt_max):
                sim.check_finite()
                writer.write(sim.t, frame(sim))
                sim.reset_output_window()
            if progress is not None:
                progress(sim.t, sim.step)
            if stop["signal"] is not None:
                status, message = "interrupted", f"{stop['signal']} at step {sim.step}, t = {sim.t:.6g} s"
                break
        unconverged = sum(c.unconverged for c in sim.contacts.values())
        if status == "completed" and unconverged:
            message = f"{unconverged} contact solves missed the tolerance (see history/unconverged_solves)"
    except NonFiniteState as err:
        status, message = "failed", str(err)
    except Exception as err:  # the file must still say how the run ended
        status, message = "failed", f"{type(err).__name__}: {err}"
        raise
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        wall = time.perf_counter() - start
        outputs = writer.n_written
        writer.close(status, message, steps=sim.step, wall_time_s=wall, end_time_reached=sim.t)
        from .tools.xdmf import write_sidecar_or_warn  # ParaView sidecar; a failure only warns
        write_sidecar_or_warn(path)
    return RunResult(path, status, message, sim.step, wall, outputs)
