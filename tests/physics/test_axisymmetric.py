"""Axisymmetric (r, z) bodies against the theory of rods (docs/axisymmetric.md).

The scenes are a rod of radius a = 5 mm, 0.3 m long, 10 x 600 cells, struck at its bottom end
by a velocity v0 = 1 m/s (a step), second order, CFL 0.9; the state is stepped in-process.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from simcontact.plan import build_plan
from simcontact.scenario import validate
from simcontact.simulation import Simulation

AL = {"density": 2700.0, "youngs_modulus": 70e9, "poissons_ratio": 0.33}
RADIUS, LENGTH, V0 = 0.005, 0.3, 1.0
C0 = math.sqrt(AL["youngs_modulus"] / AL["density"])  # the bar speed sqrt(E / rho)
NU = AL["poissons_ratio"]


def rod(geometry="axisymmetric", right=None, kind="block"):
    body = {"kind": "block", "material": "al", "width": RADIUS, "height": LENGTH, "cells": [10, 600],
            "sides": {"bottom": {"kind": "velocity", "velocity": [0.0, V0]}}}
    if kind == "mapped":  # the same rectangle as a mapped grid: the source on per-cell radii
        body = {**body, "kind": "mapped", "shape": {"kind": "rotated_rectangle", "width": RADIUS, "height": LENGTH}}
        del body["width"], body["height"]
    if right is not None:
        body["sides"]["right"] = right
    if geometry == "plane_strain":  # the strip's centre line: the plane-strain mirror of the axis
        body["sides"]["left"] = {"kind": "symmetry"}
    return validate({"end_time": 3e-5, "geometry": geometry, "materials": {"al": AL}, "bodies": {"rod": body},
                     "solver": {"order": 2, "cfl": 0.9}}, "rod.toml")


def run(s, times):
    """Step ``s`` to each of ``times``; returns the simulation, the states at those times and the
    largest |v_r| and |s_rz| the axis faces had on any step (0 for plane strain)."""
    sim = Simulation(s, build_plan(s))
    states, on_axis = [], 0.0
    for end in times:
        while sim.t < end * (1 - 1e-12):
            sim.advance(min(sim.dt_max, end - sim.t))
            if s.axisymmetric:
                axis = sim.bodies["rod"].sides["left"]
                on_axis = max(on_axis, float(np.abs(axis.velocity[0]).max()), float(np.abs(axis.traction[1]).max()))
        sim.synchronize()  # the source's held-back half step: the state at sim.t
        states.append((sim.t, sim.bodies["rod"].q.copy(), sim.history_row(), sim.work("external_work")))
    return sim, states, on_axis


def front_speed(sim, states, axisymmetric=True):
    """The speed of the front between the two states: its position is that of a sharp step
    carrying the same momentum, X = int <v_z> dz / v0 with <v_z> the section mean (area-weighted
    by r around the axis). Dispersion (Pochhammer–Chree) spreads the step into an Airy-shaped
    head whose centre moves at the bar speed; its half-height point lags by ~ t^(1/3)."""
    b = sim.bodies["rod"]
    weight = b.cell_x if axisymmetric else np.ones(b.nx)
    X = [float((q[1] * weight).sum(-1).sum() / weight.sum() * b.dy / V0) for _, q, _, _ in states]
    return (X[1] - X[0]) / (states[1][0] - states[0][0])


@pytest.fixture(scope="module")
def free_rod():
    s = rod()
    return run(s, [1e-5, 3e-5])


def test_struck_rod_front_at_bar_speed(free_rod):
    """A long free elastic rod struck at one end: the longitudinal front travels at the bar speed
    sqrt(E / rho) within 1 % (wavelengths long against the radius: the front has run 30 radii)."""
    sim, states, _ = free_rod
    # measured -0.10 %: the numerical dispersion of 10 cells across; 1 % is the bound
    assert front_speed(sim, states) == pytest.approx(C0, rel=0.01)


def test_plane_strain_strip_front_at_plate_speed():
    """The same scene in plane strain is a strip: its front travels at the plate speed
    sqrt(E / (rho (1 - nu^2))), 5.9 % faster than the rod's, as the hoop terms' absence says."""
    sim, states, _ = run(rod("plane_strain"), [1e-5, 3e-5])
    c = front_speed(sim, states, axisymmetric=False)
    # measured -0.05 %; 1 % keeps the 5.9 % difference from the bar speed far outside the band
    assert c == pytest.approx(C0 / math.sqrt(1 - NU**2), rel=0.01)
    assert abs(c / C0 - 1) > 0.05


def test_axis_faces_keep_zero_radial_velocity_and_shear(free_rod):
    """An RZ scene never yields a non-zero v_r or s_rz on the axis (the faces at r = 0, every
    step, exactly), while the cells beside it move radially (the rod's lateral expansion)."""
    _, states, on_axis = free_rod
    assert on_axis == 0.0
    assert np.abs(states[-1][1][0, :, 0]).max() > 1e-3 * V0


def test_laterally_constrained_rod_is_the_layer():
    """A rod laterally constrained by a symmetry side recovers the 1D layer solution exactly as
    in plane strain: the state equals the plane-strain run's to the bit (v_r = 0 and s_rr = s_tt
    everywhere: every hoop term is zero), with v = v0 and s_zz = -rho c1 v0 behind the front."""
    _, rz, _ = run(rod(right={"kind": "symmetry"}), [3e-5])
    _, ps, _ = run(rod("plane_strain", right={"kind": "symmetry"}), [3e-5])
    q, qp = rz[0][1], ps[0][1]
    assert np.array_equal(q, qp)
    m = validate({"end_time": 1.0, "materials": {"al": AL}, "bodies": {"b": {"kind": "layer", "material": "al",
                  "thickness": 1.0, "cells": 2}}}, "m.toml").materials["al"]
    behind = q[:, :100, :]  # 0 .. 5 cm: the front is at c1 t = 19 cm
    assert np.allclose(behind[1], V0, rtol=1e-9)
    assert np.allclose(behind[3], -m.density * m.c1 * V0, rtol=1e-9)


def test_whole_body_energy_balance(free_rod):
    """Energies and work are the whole body's (J): kinetic + strain energy stays below the work of
    the struck end (the scheme only dissipates), which is the bar's F v0 t = rho c0 pi a^2 v0^2 t."""
    _, states, _ = free_rod
    for t, _, h, work in states:
        energy = h.kinetic_energy + h.strain_energy
        assert energy <= work
        # measured E / W = 0.984 .. 0.993 (the scheme's dissipation at the front): margin to 0.97
        assert energy >= 0.97 * work
        # measured +0.3 % at 10 us, +0.04 % at 30 us: the end's force starts at the uniaxial rho c1 v0
        # and settles to the bar's rho c0 v0 within a few radial transits; 1 % bound
        assert work == pytest.approx(AL["density"] * C0 * math.pi * RADIUS**2 * V0**2 * t, rel=0.01)


def test_mapped_rod_equals_block_rod(free_rod):
    """The source stage works on mapped grids (per-cell centroid radii, ring volumes, weighted
    faces): the rod as a mapped rectangle gives the block's state and energy to round-off."""
    _, block, _ = free_rod
    _, mapped, on_axis = run(rod(kind="mapped"), [1e-5, 3e-5])
    assert on_axis == 0.0
    q, qm = block[-1][1], mapped[-1][1]
    # round-off of the face-normal update (measured 7e-13 m/s, 6e-6 Pa out of 1.7e7 Pa)
    assert np.abs(qm[:2] - q[:2]).max() < 1e-9 * V0
    assert np.abs(qm[2:] - q[2:]).max() < 1e-9 * np.abs(q[2:]).max()
    eb = block[-1][2].kinetic_energy + block[-1][2].strain_energy
    em = mapped[-1][2].kinetic_energy + mapped[-1][2].strain_energy
    assert em == pytest.approx(eb, rel=1e-9)


def test_first_order_march_carries_the_hoop_terms():
    """At first order the march takes the hoop terms on each row (one pass over the state less):
    the same state, to the bit, as the march followed by the source stage of its own."""
    data = {"end_time": 1e-5, "geometry": "axisymmetric", "materials": {"al": AL},
            "bodies": {"rod": {"kind": "block", "material": "al", "width": RADIUS, "height": 0.05, "cells": [10, 100],
                               "sides": {"bottom": {"kind": "velocity", "velocity": [0.0, V0]}}}},
            "solver": {"order": 1}}
    s = validate(data, "rod.toml")
    fused = build_plan(s)
    assert fused.entries[0].stage == "first_order_march"
    assert fused.entries[0].part("axisymmetric_source") is not None
    states = []
    for plan in (fused, build_plan(s, fuse=False)):
        sim = Simulation(s, plan)
        for _ in range(100):
            sim.advance(sim.dt_max)
        states.append(sim.bodies["rod"].q.copy())
    assert np.abs(states[0][0]).max() > 1e-3 * V0  # the rod has expanded: the terms did work
    assert np.array_equal(states[0], states[1])


def test_second_order_halves_merged_across_steps():
    """At second order the second half of a step's hoop terms is taken with the next step's
    first half (one pass); completed before the state is read, the run equals the one with two
    passes per step to round-off, and a state read mid-run is at its time."""
    s = rod()
    runs = []
    for merge in (True, False):
        sim = Simulation(s, build_plan(s))
        source = next(st for st in sim.stages if st.stage == "axisymmetric_source")
        source.merge_halves = merge
        mid = None
        for k in range(300):
            sim.advance(sim.dt_max)
            if k == 150:
                mid = sim.history_row()  # reads the state: completes the held-back half first
        sim.synchronize()
        runs.append((sim.bodies["rod"].q.copy(), mid))
    (q, mid), (q2, mid2) = runs
    # round-off of S(a) S(b) against S(a + b) over 300 steps (measured ~1e-15 relative)
    assert np.abs(q - q2).max() <= 1e-12 * np.abs(q2).max()
    assert mid.kinetic_energy == pytest.approx(mid2.kinetic_energy, rel=1e-12)


def test_whole_body_contact_force_on_an_anvil():
    """A rod falling on a rigid anvil: the contact force is the whole body's (N). Its peak, at the
    first instant of contact when the struck end is in uniaxial strain, is rho c1 v0 pi a^2, and
    its impulse is the change of the rod's momentum (ring masses 2 pi r dA rho)."""
    data = {"end_time": 3e-5, "geometry": "axisymmetric", "materials": {"al": AL},
            "bodies": {"rod": {"kind": "block", "material": "al", "width": RADIUS, "height": 0.05, "cells": [10, 100],
                               "initial_velocity": [0.0, -V0]}},
            "dies": {"anvil": {"kind": "half_plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
            "contacts": {"hit": {"body": "rod", "side": "bottom", "die": "anvil"}},
            "solver": {"order": 2}}
    s = validate(data, "rod.toml")
    sim = Simulation(s, build_plan(s))
    m = s.materials["al"]
    mass = m.density * math.pi * RADIUS**2 * 0.05
    p0 = sim.momentum()[1]
    assert p0 == pytest.approx(-mass * V0, rel=1e-12)  # Pappus: the ring volumes sum to pi a^2 L
    impulse, peak = 0.0, 0.0
    while sim.t < s.end_time:
        dt = sim.dt_max
        sim.advance(dt)
        force = sim.contacts["hit"].force
        assert force[0] == 0.0  # the radial parts cancel around the ring
        impulse += force[1] * dt
        peak = max(peak, force[1])
    # measured 3e-5 off (the front's first cells); 0.2 % bound
    assert peak == pytest.approx(m.density * m.c1 * V0 * math.pi * RADIUS**2, rel=2e-3)
    # measured 2.7e-4: the split source and the Cartesian fluxes balance the ring momentum to
    # truncation error, not to round-off; 1e-3 bound
    assert sim.momentum()[1] - p0 == pytest.approx(impulse, rel=1e-3)
