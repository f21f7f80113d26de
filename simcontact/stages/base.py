"""What every stage offers the simulation loop."""

from __future__ import annotations


class Stage:
    """One effect of the scene, applied once per time step.

    ``phase`` tells the loop where the stage runs: ``"x"``/``"y"`` are boundary stages run
    before that direction's sweep, ``"sweep"`` the interior update, ``"post"`` after both
    sweeps. ``work`` books energy terms (J per unit area in 1D, per unit depth in 2D).
    """

    stage = "stage"
    phase = "post"

    def __init__(self, target: str):
        self.target = target
        self.work: dict[str, float] = {}

    def apply(self, t: float, dt: float) -> None:  # pragma: no cover - interface
        raise NotImplementedError
