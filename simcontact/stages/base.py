"""What every stage offers the simulation loop, and the protocol every contact stage shares."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .registry import Field
from .targets import Target, side_axis


class Stage:
    """One effect of the scene, applied once per time step.

    ``phase`` tells the loop where the stage runs: ``"x"``/``"y"`` are boundary stages run
    before that direction's sweep, ``"sweep"`` the interior update (``sweep(axis, dt)``),
    ``"post"`` after both sweeps (``apply(t, dt)``), ``"around"`` a source split around the
    sweeps (``before(t, dt)`` ahead of them, ``after(t, dt)`` behind them, ``synchronize()``
    before the state is read). ``work`` books energy terms (J per unit area in 1D, per unit
    depth in 2D, J of the whole body in an axisymmetric scene). The registry decorator sets
    ``stage`` (the kind's name).
    """

    stage = "stage"
    phase = "post"

    def __init__(self, target: Target):
        self.target = target
        self.work: dict[str, float] = {}

    def apply(self, t: float, dt: float) -> None:  # pragma: no cover - interface
        raise NotImplementedError


@dataclass
class ContactPoints:
    """The per-point output of a contact: undeformed point positions ``x``, ``y`` (m) and the
    arrays the contact solve fills each step (pressure, shear Pa; gap m; slip m/s; state 0 open,
    1 stick, 2 slip; Uzawa iterations)."""

    x: np.ndarray
    y: np.ndarray
    pressure: np.ndarray
    shear: np.ndarray
    gap: np.ndarray
    slip: np.ndarray
    state: np.ndarray
    iterations: np.ndarray

    @property
    def n(self) -> int:
        return self.x.shape[0]

    @classmethod
    def zeros(cls, x: np.ndarray, y: np.ndarray) -> ContactPoints:
        n = x.shape[0]
        return cls(x, y, np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n, dtype=np.int8),
                   np.zeros(n, dtype=np.int32))


#: the contact-point fields every contact stage writes (``contacts/<name>`` in the output)
CONTACT_FIELDS = (
    Field("pressure", "Pa", "contact pressure -t.n_hat (>= 0)", lambda c: c.points.pressure),
    Field("shear", "Pa", "shear traction t.tau, tau = (-n_hat_y, n_hat_x)", lambda c: c.points.shear),
    Field("gap", "m", "signed gap to the die (or the other body) at the start of the last step", lambda c: c.points.gap),
    Field("slip_velocity", "m/s", "tangential velocity relative to the die, along tau", lambda c: c.points.slip),
    Field("state", "1", "0 open, 1 stick, 2 slip", lambda c: c.points.state, "i1",
          ("open", "stick", "slip")),
    Field("iterations", "1", "Uzawa iterations of the last solve", lambda c: c.points.iterations, "i4"),
)


class ContactStage(Stage):
    """A boundary stage that solves the contact problem (2.1) on a side: the protocol of every
    contact kind (rigid die, two bodies, ...).

    ``points`` (:class:`ContactPoints`) is what the output writes; ``force`` the contact force on
    the (first) body in the last step (N/m^2 in 1D, N/m in 2D, N in an axisymmetric scene);
    ``external_force`` the part of it
    that comes from outside the bodies (a die's; zero where the bodies push on each other);
    ``max_iterations`` the largest Uzawa count since the last output window; ``unconverged`` and
    ``total_iterations`` whole-run counts; ``friction`` the friction law the stage was built with
    (None: frictionless, and no friction code runs).
    """

    points: ContactPoints
    friction = None

    def __init__(self, target: Target, side: str):
        super().__init__(target)
        self.phase = side_axis(side)
        self.force = np.zeros(2)
        self.max_iterations = 0
        self.unconverged = 0
        self.total_iterations = 0

    @property
    def n_points(self) -> int:
        return self.points.n

    @property
    def external_force(self) -> np.ndarray:
        return self.force

    def reset_window(self) -> None:
        """Start a new output interval: the iteration maximum restarts."""
        self.max_iterations = 0
