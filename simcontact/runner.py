"""Run a scenario to its end time, streaming the output file, and say how it ended.

A run is a :class:`~.simulation.Simulation` plus named *output writers* and *callbacks*, each
acting on its own :mod:`schedule <.schedules>` after the steps it is due at (Oceananigans'
pattern): the output file, the watchdog, the progress report. A finer history or a probe is one
more entry, not another code path. The time step keeps the scenario's CFL number throughout:
no step is shortened to land on an output time or on ``end_time`` (the run ends at the first
step reaching ``end_time``, and the file records the times really reached).

How a run ends (``status`` in the file, :class:`RunResult`, the command's exit code):

* ``completed`` (exit 0) — the end time was reached and every check held;
* ``failed`` (exit 1) — the watchdog found a non-finite, runaway or energy-gaining state
  (:mod:`.watchdog`: the energy balance after every step, the full check every few), or the output could not be written (a full disk); the message names
  where;
* ``interrupted`` — SIGINT (exit 130), SIGTERM (143) or SIGHUP (129, a closed terminal)
  stopped the loop between two steps; the file keeps every output written, and the state it
  stopped at as its last output time.

The output path is claimed (created and locked) before any computing: a second run on the same
path is refused at once.
"""

from __future__ import annotations

import logging
import signal
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from . import __version__
from .output.layout import FIELDS, HISTORY, build_layout, field_frame, global_attributes, history_frame
from .output.writer import OutputWriteError, RunWriter, claim_output_path
from .plan import Plan, build_plan
from .scenario.loading import to_toml
from .scenario.models import Scenario
from .schedules import IterationInterval, Schedule, TimeInterval
from .simulation import Simulation
from .watchdog import WATCH_EVERY, RunFailure, Watchdog

log = logging.getLogger(__name__)

#: Signals that interrupt a run cleanly, and the exit code each gives (128 + signal number).
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


@dataclass
class RunResult:
    path: Path
    status: str  # completed | interrupted | failed
    message: str
    steps: int
    wall_time_s: float
    outputs: int
    signal: int | None = None  # the signal number that interrupted the run
    unconverged: int = 0  # contact solves that missed the tolerance
    #: False when the output file could not be closed after a failed write: HDF5 still holds
    #: it, and may crash when the process exits (the command then leaves with os._exit)
    output_closed: bool = True

    @property
    def exit_code(self) -> int:
        """0 completed, 1 failed, 128 + signal number when interrupted."""
        if self.status == "completed":
            return 0
        if self.status == "interrupted" and self.signal is not None:
            return 128 + self.signal
        return 1


@dataclass
class Action:
    """A named output writer or callback: ``call(sim)`` whenever ``schedule`` is due."""

    name: str
    call: Callable[[Simulation], None]
    schedule: Schedule
    at_end: bool = True  # also after the last step, if not due then already
    last_step: int = field(default=-1, init=False)

    def maybe(self, sim: Simulation, final: bool = False) -> None:
        if self.schedule.due(sim.step, sim.t) or (final and self.at_end and self.last_step != sim.step):
            self.last_step = sim.step
            sim.synchronize()  # what it reads is the state at sim.t (a pending source half applied)
            self.call(sim)


def default_output_path(s: Scenario) -> Path:
    return Path(s.output.path) if s.output.path else Path("runs") / f"{s.name}.h5"


def output_schedule(s: Scenario) -> Schedule:
    """``output.every_steps`` if set, else every ``output.interval`` s (default end_time / 100)."""
    o = s.output
    if o.every_steps:
        return IterationInterval(o.every_steps)
    return TimeInterval(o.interval or s.end_time / 100.0)


def history_schedule(s: Scenario) -> Schedule:
    """``output.history_every_steps`` or ``output.history_interval`` if set, else the fields'."""
    o = s.output
    if o.history_every_steps:
        return IterationInterval(o.history_every_steps)
    if o.history_interval:
        return TimeInterval(o.history_interval)
    return output_schedule(s)


class FileOutput:
    """A named writer of the run file: one output time of its groups per call — the bodies' and
    contacts' fields (the plastic zone ``yielding`` restarts with each), the history (the largest
    iteration count restarts with each), or both."""

    def __init__(self, writer: RunWriter, name: str, fields: bool, history: bool):
        self.writer, self.name, self.fields, self.history = writer, name, fields, history

    def __call__(self, sim: Simulation) -> None:
        frames = {**(field_frame(sim) if self.fields else {}), **(history_frame(sim) if self.history else {})}
        self.writer.write(sim.time, frames, self.name)  # the time reached, without drift
        log.debug("%s: output time %d written, t = %.6g s, step %d", self.name, self.writer.written(self.name),
                  sim.time, sim.step)
        if self.fields:
            for b in sim.bodies.values():
                b.yielding[...] = 0
        if self.history:
            for c in sim.contacts.values():
                c.reset_window()


def add_file_writers(run: "Run", writer: RunWriter, s: Scenario, check: Callable[[Simulation], None]) -> None:
    """The run file's writers: ``fields`` with the history on ``output``'s schedule, or, when
    ``output.history_every_steps`` or ``output.history_interval`` is set, ``fields`` and
    ``history`` each on its own."""
    def checked(write):
        def call(sim: Simulation) -> None:  # no output holds a state the watchdog refuses
            check(sim)
            write(sim)
        return call

    if s.output.history_has_own_schedule:
        run.add_writer(FIELDS, checked(FileOutput(writer, FIELDS, True, False)), output_schedule(s))
        run.add_writer(HISTORY, checked(FileOutput(writer, HISTORY, False, True)), history_schedule(s))
    else:
        run.add_writer(FIELDS, checked(FileOutput(writer, FIELDS, True, True)), output_schedule(s))


class Run:
    """A simulation with its named output writers and callbacks, stepped to ``end_time``."""

    def __init__(self, sim: Simulation, end_time: float, stop: "StopRequest | None" = None):
        self.sim = sim
        self.end_time = end_time
        self.writers: dict[str, Action] = {}
        self.callbacks: dict[str, Action] = {}
        self.stop = stop or StopRequest()

    def add_writer(self, name: str, call, schedule: Schedule) -> None:
        self.writers[name] = Action(name, call, schedule)

    def add_callback(self, name: str, call, schedule: Schedule, at_end: bool = True) -> None:
        self.callbacks[name] = Action(name, call, schedule, at_end)

    def _actions(self):
        # checks first: nothing is written of a state the watchdog refuses
        return (*self.callbacks.values(), *self.writers.values())

    def run(self) -> None:
        """Step until ``end_time`` is reached or a stop signal arrives; raises
        :class:`RunFailure` or :class:`OutputWriteError` when the run cannot go on."""
        sim = self.sim
        for action in self.writers.values():
            action.last_step = sim.step
            action.call(sim)  # the initial state
        end = self.end_time - 1e-9 * sim.dt_max
        while sim.t < end and self.stop.signal is None:
            sim.advance(sim.dt_max)
            final = sim.t >= end
            for action in self._actions():
                action.maybe(sim, final)
        if self.stop.signal is not None:  # interrupted: the state it stopped at is the last output
            for action in self.writers.values():
                if action.last_step != sim.step:
                    action.last_step = sim.step
                    sim.synchronize()
                    action.call(sim)


def run_scenario(scenario: Scenario, out: Path | None = None, overwrite: bool = False,
                 progress: Callable[[float, int], None] | None = None,
                 plan: Plan | None = None) -> RunResult:
    """Run ``scenario``; returns how it ended (the file says the same)."""
    path = Path(out) if out else default_output_path(scenario)
    claim = claim_output_path(path, overwrite)
    stop = StopRequest()
    # handlers can only be installed from the main thread (a dask worker runs us elsewhere);
    # installed before the file exists, so that a signal never kills a run without its status
    previous = {}
    try:
        if threading.current_thread() is threading.main_thread():
            previous = {sig: signal.signal(sig, stop.on_signal) for sig in STOP_SIGNALS}
        return _run_claimed(scenario, path, plan, progress, stop)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        claim.release()


class StopRequest:
    """The signal that asked the run to stop (None while none has)."""

    def __init__(self) -> None:
        self.signal: int | None = None

    def on_signal(self, signum, _frame) -> None:
        self.signal = signum


def _run_claimed(scenario, path, plan, progress, stop: StopRequest) -> RunResult:
    plan = plan or build_plan(scenario)
    sim = Simulation(scenario, plan)
    attrs = {"simcontact_version": __version__, "scenario_toml": to_toml(scenario),
             "plan": plan.to_text(), "plan_json": plan.to_json(), "scenario_name": scenario.name,
             "dimension": scenario.dimension, "status": "running", "status_message": "",
             "steps": 0, "wall_time_s": 0.0, **global_attributes(scenario, __version__)}
    try:
        writer = RunWriter(path, build_layout(sim), attrs, compression=scenario.output.compression)
    except OutputWriteError as err:  # no file to record it in: the result says it
        return RunResult(path, "failed", str(err), 0, 0.0, 0)
    run = Run(sim, scenario.end_time, stop)
    log.info("%s: %d stages, dt = %.4g s, writing %s", scenario.name, len(plan.entries), sim.dt_max, path)
    status, message = "completed", ""
    start = time.perf_counter()
    try:
        watchdog = Watchdog(sim, scenario)
        run.add_callback("energy balance", watchdog.each_step, IterationInterval(1))
        run.add_callback("watchdog", watchdog, IterationInterval(WATCH_EVERY))
        add_file_writers(run, writer, scenario, watchdog)
        if progress is not None:
            run.add_callback("progress", lambda s: progress(s.t, s.step), IterationInterval(1))
        run.run()
        if stop.signal is not None and sim.t < run.end_time - 1e-9 * sim.dt_max:  # not after the last step
            status = "interrupted"
            message = f"{signal.Signals(stop.signal).name} at step {sim.step}, t = {sim.t:.6g} s"
        unconverged = sum(c.unconverged for c in sim.contacts.values())
        if status == "completed" and unconverged:
            message = f"{unconverged} contact solves missed the tolerance (see history/unconverged_solves)"
    except (RunFailure, OutputWriteError) as err:
        status, message = "failed", str(err)
    except Exception as err:  # the file must still say how the run ended
        status, message = "failed", f"{type(err).__name__}: {err}"
        raise
    finally:
        wall = time.perf_counter() - start
        outputs = writer.written(FIELDS)
        try:
            writer.close(status, message, steps=sim.step, wall_time_s=wall, end_time_reached=sim.time)
        except OutputWriteError as err:  # the run's own outcome stays what it was, plus this
            status, message = "failed", f"{message}; {err}" if message else str(err)
        if writer.n_written and writer.closed_cleanly:
            from .output.xdmf import write_sidecar_or_warn  # ParaView sidecar; a failure only warns
            write_sidecar_or_warn(path)
    log.info("%s: %s after %d steps, %.3g s wall, %d field output times", scenario.name, status, sim.step, wall,
             outputs)
    return RunResult(path, status, message, sim.step, wall, outputs, stop.signal,
                     sum(c.unconverged for c in sim.contacts.values()), writer.closed_cleanly)
