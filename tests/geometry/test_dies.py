"""Rigid-die geometry: signed gap, contact direction n_hat and die velocity, moving dies included."""

import numpy as np
import pytest

from simcontact.geometry.rigid_die import RigidDie
from simcontact.scenario.models import CircleDie, HalfPlaneDie, PlaneDie, PolygonDie


def _eval(model, x, y, t=0.0, side=None):
    n = len(x)
    gap, n_hat, v = np.zeros(n), np.zeros((2, n)), np.zeros((2, n))
    RigidDie(model, facing_side=side).gaps(np.asarray(x, float), np.asarray(y, float), t, gap, n_hat, v)
    return gap, n_hat, v


def test_plane_die_faces_the_named_side():
    g, n, _ = _eval(PlaneDie(kind="plane", position=0.01), [0.009], [0.0], side="right")
    assert g[0] == pytest.approx(0.001) and tuple(n[:, 0]) == (1.0, 0.0)
    g, n, _ = _eval(PlaneDie(kind="plane", position=0.0), [0.002], [0.0], side="left")
    assert g[0] == pytest.approx(0.002) and tuple(n[:, 0]) == (-1.0, 0.0)


def test_circle_gap_normal_and_translation():
    die = CircleDie(kind="circle", center=(0.0, 0.0), radius=1.0, motion={"velocity": (0.0, 2.0)})
    g, n, v = _eval(die, [0.0, 3.0], [3.0, 0.0], t=0.5)  # centre at (0, 1) at t = 0.5
    assert g == pytest.approx([1.0, np.hypot(3, 1) - 1])
    assert n[:, 0] == pytest.approx([0.0, -1.0])  # from the body point towards the die
    assert v[:, 0] == pytest.approx([0.0, 2.0])


def test_rotating_circle_surface_velocity():
    """A roll turning at omega about its centre: the surface velocity at the closest point is
    omega x r, tangential, of magnitude omega R."""
    die = CircleDie(kind="circle", center=(0.0, 0.0), radius=0.01, motion={"angular_velocity": 100.0})
    g, n, v = _eval(die, [0.0], [0.012], t=0.003)
    assert g[0] == pytest.approx(0.002)
    assert v[:, 0] == pytest.approx([-1.0, 0.0])  # omega z x (0, R) = (-omega R, 0)


def test_polygon_inside_outside_and_corner():
    square = PolygonDie(kind="polygon", vertices=[(-1, -1), (1, -1), (1, 1), (-1, 1)])
    g, n, _ = _eval(square, [0.0, 0.0, 2.0], [2.0, 0.5, 2.0])
    assert g[0] == pytest.approx(1.0) and n[:, 0] == pytest.approx([0.0, -1.0])
    assert g[1] == pytest.approx(-0.5) and n[:, 1] == pytest.approx([0.0, -1.0])  # inside: nearest edge
    assert g[2] == pytest.approx(np.sqrt(2)) and n[:, 2] == pytest.approx([-1 / np.sqrt(2), -1 / np.sqrt(2)])  # corner


def test_rotating_polygon_is_rotated_and_moves_rigidly():
    """A square turned 90 degrees about its centre looks the same; turned 45 degrees its corner
    points up; the velocity at the closest point is the rigid-body velocity there."""
    square = PolygonDie(kind="polygon", vertices=[(-1, -1), (1, -1), (1, 1), (-1, 1)],
                        motion={"angular_velocity": np.pi / 4, "velocity": (1.0, 0.0)})
    g, n, v = _eval(square, [1.0], [3.0], t=1.0)  # centre at (1, 0), turned 45 degrees
    assert g[0] == pytest.approx(3.0 - np.sqrt(2))
    assert n[:, 0] == pytest.approx([0.0, -1.0])
    # closest point: the top corner (1, sqrt 2); velocity = V + omega z x (0, sqrt 2)
    assert v[:, 0] == pytest.approx([1.0 - np.pi / 4 * np.sqrt(2), 0.0])


def test_half_plane_with_tilted_normal():
    die = HalfPlaneDie(kind="half_plane", point=(0.0, 0.0), normal=(1.0, 1.0))
    g, n, _ = _eval(die, [1.0], [1.0])
    assert g[0] == pytest.approx(np.sqrt(2)) and n[:, 0] == pytest.approx([-1 / np.sqrt(2), -1 / np.sqrt(2)])
