"""Where the symmetry axis r = 0 of an axisymmetric scene meets its bodies.

In an axisymmetric scene (``geometry = "axisymmetric"``) a body's (x, y) plane is the (r, z)
half-plane: x = r must not be negative, and a side lying on x = 0 is the axis, whose condition
(v_r = 0, s_rz = 0) is set automatically (:mod:`simcontact.stages.axisymmetric`).
"""

from __future__ import annotations

import numpy as np

from ..scenario.models import Block, Scenario

#: A node counts as on the axis when |x| is below this fraction of the body's size (a mapped
#: grid's nodes are computed: a half-disk's diameter lands within round-off of x = 0).
AXIS_RTOL = 1e-9


def side_nodes_x(body) -> dict[str, np.ndarray]:
    """The x (= r, m) of the nodes along each side of a 2D body (block or mapped)."""
    if isinstance(body, Block):
        x0 = body.origin[0]
        return {"left": np.array([x0, x0]), "right": np.array([x0 + body.width] * 2),
                "bottom": np.array([x0, x0 + body.width]), "top": np.array([x0, x0 + body.width])}
    from .mapped_grids import mapped_nodes

    X, _ = mapped_nodes(body)
    return {"left": X[:, 0], "right": X[:, -1], "bottom": X[0, :], "top": X[-1, :]}


def body_size(body) -> float:
    """A length scale of the body (m): the block's larger side, the mapped grid's extent."""
    if isinstance(body, Block):
        return max(body.width, body.height)
    from .mapped_grids import mapped_nodes

    X, Y = mapped_nodes(body)
    return float(max(np.ptp(X), np.ptp(Y)))


def smallest_radius(body) -> float:
    """The smallest x (= r, m) of the body's nodes."""
    return float(min(x.min() for x in side_nodes_x(body).values()))


def axis_sides_of(body) -> tuple[str, ...]:
    """The sides of a 2D body that lie on the axis x = 0 (every node within AXIS_RTOL x size)."""
    tol = AXIS_RTOL * body_size(body)
    return tuple(side for side, x in side_nodes_x(body).items() if float(np.abs(x).max()) <= tol)


def axis_sides(s: Scenario) -> set[tuple[str, str]]:
    """``(body, side)`` of every side on the axis of an axisymmetric scene (empty otherwise)."""
    if not s.axisymmetric or s.dimension != 2:
        return set()
    return {(name, side) for name, b in s.bodies.items() for side in axis_sides_of(b)}
