"""The shape of a struck rod (a block of an axisymmetric scene): its length and end radii.

The Taylor test reads a rod's final length and the radius of its foot (the struck end). From a
``/bodies/<name>`` Dataset of a run file with the displacement (``u1``, ``u2``), per output time:

- ``length``: the distance along the axis between the two end faces, each moved by the
  displacement of the end cell next to the axis (m);
- ``bottom_radius``, ``top_radius``: the outer radius of each end, the outer face moved by the
  displacement of the outer end cell (m).

Cell centres carry the displacement: an end face is placed within half a cell's strain of where
it is (at 0.25 mm cells and a foot strain of 0.3, ~0.04 mm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RodShape", "rod_shape"]


@dataclass(frozen=True)
class RodShape:
    time: float  # s
    length: float  # m
    bottom_radius: float  # m
    top_radius: float  # m


def rod_shape(ds) -> list[RodShape]:
    """The rod's shape at every output time of ``ds`` (a block body's Dataset with u1 and u2)."""
    for need in ("u1", "u2", "x_bounds", "y_bounds"):
        if need not in ds:
            raise ValueError(f"the body has no {need!r} (a block's output with the displacement fields u1, u2)")
    r_out = float(ds["x_bounds"].values[-1, 1])
    z0, z1 = float(ds["y_bounds"].values[0, 0]), float(ds["y_bounds"].values[-1, 1])
    u1, u2 = np.asarray(ds["u1"].values), np.asarray(ds["u2"].values)
    out = []
    for k, t in enumerate(np.asarray(ds["time"].values, float)):
        length = (z1 + u2[k, -1, 0]) - (z0 + u2[k, 0, 0])
        out.append(RodShape(float(t), float(length), float(r_out + u1[k, 0, -1]), float(r_out + u1[k, -1, -1])))
    return out
