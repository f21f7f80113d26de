"""``simcontact rod-shape``: a rod's length and end radii from its displacement field."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from simcontact.tools.rod_shape import rod_shape


def _rod(u1, u2, nx=4, ny=10, radius=0.004, length=0.02):
    xb = np.linspace(0.0, radius, nx + 1)
    yb = np.linspace(0.0, length, ny + 1)
    return xr.Dataset({"u1": (("time", "y", "x"), u1), "u2": (("time", "y", "x"), u2),
                       "x_bounds": (("x", "nv"), np.stack([xb[:-1], xb[1:]], 1)),
                       "y_bounds": (("y", "nv"), np.stack([yb[:-1], yb[1:]], 1))},
                      coords={"time": [0.0, 1e-5], "x": 0.5 * (xb[:-1] + xb[1:]), "y": 0.5 * (yb[:-1] + yb[1:])})


def test_a_uniformly_squashed_rod_gives_its_length_and_radii():
    """A rod shortened by a uniform axial strain -e and widened at its bottom end only: the
    length (1 - e) L exactly (the end cells' displacements, on the axis) and the end radii."""
    nx, ny, e = 4, 10, 0.05
    shape = (2, ny, nx)
    yc = (np.arange(ny) + 0.5) * 0.002
    u2 = np.zeros(shape)
    u2[1] = -e * yc[:, None]
    u1 = np.zeros(shape)
    u1[1, 0, -1] = 0.0005  # the foot's outer cell moves out by 0.5 mm
    s = rod_shape(_rod(u1, u2))
    assert [r.time for r in s] == [0.0, 1e-5]
    assert s[0].length == pytest.approx(0.02) and s[0].bottom_radius == pytest.approx(0.004)
    # the end faces move with their cells: the length loses e x (the distance of the end cells' centres)
    assert s[1].length == pytest.approx(0.02 - e * (yc[-1] - yc[0]), rel=1e-12)
    assert s[1].bottom_radius == pytest.approx(0.0045, rel=1e-12)
    assert s[1].top_radius == pytest.approx(0.004, rel=1e-12)


def test_a_body_without_the_displacement_is_refused():
    ds = _rod(np.zeros((2, 10, 4)), np.zeros((2, 10, 4))).drop_vars("u1")
    with pytest.raises(ValueError, match="u1"):
        rod_shape(ds)
