"""Random scenes: each either refused by the validation with a clear message, or run to its end
with the invariants checked from its output file — never a traceback, never a wrong result
reported as a success.

1. A property test (hypothesis, 80 examples): random materials, grids, velocities, friction and
   gaps, valid or not, one die kind at a time.
2. The random-scene suite: 320 small seeded scenes, each checked from its output file whatever
   status the run reports: every field finite, the energy within round-off of the initial energy
   plus the external work, the penetration within its stated bound (tests/invariants.py), the
   Coulomb cone, no tensile pressure. Every scene is reproducible from its seed alone
   (``scene(seed)``; ``pytest -k 'scene[17]'``). They cover every body kind (layer, block),
   every die kind (plane, half_plane, circle, polygon listed either way round, and polygons that
   are refused), two-body contact (two layers, two blocks on matching and non-matching grids),
   orders 1 and 2, every limiter, split and unsplit, friction 0 to 3 (the contraction bound
   c2/c1 is 0.5-0.7 here), CFL up to 1 (exactly 1 often), Poisson's ratio up to 0.4999,
   plasticity, moving dies, prescribed velocity and traction sides, and inputs outside the
   allowed ranges (refused). Tiny grids and about 30 steps each: about a minute of CPU.
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from simcontact.output.reader import open_run
from simcontact.runner import run_scenario
from simcontact.scenario import ScenarioError, validate

from ..invariants import (DIE_PENETRATION_CELLS, TWO_BODY_ENTRY_CELLS, assert_contact_laws,
                          assert_energy_bound, assert_finite)

finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def scenarios(draw):
    two_d = draw(st.booleans())
    density = draw(st.one_of(st.floats(-10.0, 2e4, **finite), st.just(7850.0)))
    nu = draw(st.floats(-1.2, 0.6, **finite))
    e = draw(st.floats(1e6, 4e11, **finite))
    mat = {"density": density, "youngs_modulus": e, "poissons_ratio": nu}
    if draw(st.booleans()):
        mat["yield_stress"] = draw(st.floats(1e7, 2e9, **finite))
    friction = draw(st.floats(-0.2, 3.0, **finite))
    cfl = draw(st.floats(0.05, 1.2, **finite))
    vn = draw(st.floats(-50.0, 200.0, **finite))
    vt = draw(st.floats(-200.0, 200.0, **finite))
    cells = draw(st.integers(1, 12))
    h = draw(st.floats(1e-3, 2e-2, **finite))
    gap = draw(st.floats(-2e-3, 1e-3, **finite))
    data = {"name": "random", "end_time": 1.0, "materials": {"m": mat}, "solver": {"cfl": cfl, "order": draw(st.sampled_from([1, 2]))}}
    if not two_d:
        data["bodies"] = {"b": {"kind": "layer", "material": "m", "thickness": h, "cells": cells,
                                "initial_velocity": [vn, vt]}}
        data["dies"] = {"d": {"kind": "plane", "position": h + gap}}
        data["contacts"] = {"c": {"body": "b", "side": "right", "die": "d", "friction": friction}}
    else:
        shape = draw(st.sampled_from(["circle", "half_plane", "polygon"]))
        die = {"circle": {"kind": "circle", "center": [h, -h - gap], "radius": h},
               "half_plane": {"kind": "half_plane", "point": [0.0, -gap], "normal": [0.1, 1.0]},
               "polygon": {"kind": "polygon", "vertices": [[h, -gap], [0.5 * h, -h], [1.5 * h, -h]]}}[shape]
        data["bodies"] = {"b": {"kind": "block", "material": "m", "width": 2 * h, "height": h,
                                "cells": [2 * cells, cells], "initial_velocity": [vt, -vn]}}
        data["dies"] = {"d": die}
        data["contacts"] = {"c": {"body": "b", "side": "bottom", "die": "d", "friction": friction}}
    return data


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=scenarios())
def test_random_scenario_fails_clearly_or_runs_physically(tmp_path, data):
    try:
        s = validate(data, "random.toml")
    except ScenarioError as err:
        assert err.problems and all(p.strip() for p in err.problems)
        assert str(err).startswith("random.toml")
        event("refused by validation")
        return
    event("ran")
    vn, vt = data["bodies"]["b"]["initial_velocity"]
    # about 60 steps whatever the material and grid
    m = s.materials["m"]
    body = s.bodies["b"]
    dx = body.thickness / body.cells if body.kind == "layer" else min(body.width / body.cells[0], body.height / body.cells[1])
    end = 60 * s.solver.cfl * dx / m.c1
    s = s.model_copy(update={"end_time": end, "output": s.output.model_copy(update={"interval": end / 6})})
    res = run_scenario(s, out=tmp_path / "r.h5", overwrite=True)
    assert res.status == "completed", res.message
    tree = open_run(res.path)
    assert_finite(tree)
    f = s.contacts["c"].friction
    # The constraint (1.3) is linearised along n_hat at t - dt; the gap to a convex die is a
    # convex function of the point, so the linearisation bounds it from below and a point kept
    # out stays out: round-off on every die kind (tests/invariants.py; the polygon's former
    # 'vertex' penetration of up to |v| dt was a round-off n_hat at touching points).
    assert_contact_laws(tree, {"c": f}, gap_tol=DIE_PENETRATION_CELLS * dx)
    assert_energy_bound(tree, rel_tol=1e-9)
    tree.close()
    assert math.isfinite(res.wall_time_s)


# --------------------------------------------------------------------------- the random-scene suite
N_SCENES = 320
STEPS = 30  # about this many steps per scene, whatever its material and grid
LIMITERS = ["minmod", "mc", "superbee", "van_leer"]


def _material(rng: random.Random, allow_bad: bool) -> dict:
    nu = rng.choice([0.0, 0.25, 0.3, 0.33, 0.45, 0.49, 0.4999, rng.uniform(-0.9, 0.4999)])
    if allow_bad and rng.random() < 0.04:
        nu = rng.choice([0.5, -1.0, 0.7])
    m = {"density": rng.choice([2700.0, 7850.0, rng.uniform(800.0, 2e4)]),
         "youngs_modulus": rng.choice([70e9, 210e9, rng.uniform(1e8, 4e11)]), "poissons_ratio": nu}
    if rng.random() < 0.3:
        m["yield_stress"] = rng.uniform(5e7, 2e9)
    if allow_bad and rng.random() < 0.03:
        m["density"] = -m["density"]
    return m


def _solver(rng: random.Random, two_d: bool) -> dict:
    order = rng.choice([1, 2])
    cfl = rng.choice([1.0, 1.0, 0.95, 0.9, rng.uniform(0.1, 1.0)])
    s = {"cfl": cfl, "order": order}
    if order == 2:
        s["limiter"] = rng.choice(LIMITERS)
        if two_d and rng.random() < 0.5:
            s["unsplit"] = True
    if rng.random() < 0.03:
        s["cfl"] = rng.choice([1.2, 0.0, -0.5])  # refused
    return s


def _side_condition(rng: random.Random, v: float) -> dict:
    kind = rng.choice(["velocity", "traction", "symmetry"])
    if kind == "velocity":
        return {"kind": "velocity", "velocity": [rng.uniform(-v, v), rng.uniform(-v, v)],
                "ramp_time": rng.choice([0.0, 1e-7])}
    if kind == "traction":
        return {"kind": "traction", "traction": [rng.uniform(-5e8, 5e8), rng.uniform(-5e8, 5e8)]}
    return {"kind": "symmetry"}


def _friction(rng: random.Random) -> float:
    f = rng.choice([0.0, 0.0, 0.1, 0.3, 0.5, 0.8, 1.5, 3.0, rng.uniform(0.0, 3.0)])
    return -0.1 if rng.random() < 0.02 else f  # negative: refused


def scene(seed: int) -> dict:
    """The raw scenario table of scene ``seed`` (end time and output set by the test)."""
    rng = random.Random(seed)
    kind = rng.choice(["layer_die", "layer_die", "layers", "block_die", "block_die", "block_die", "blocks",
                       "blocks"])
    v = rng.choice([1.0, 10.0, 50.0, 150.0])
    data = {"name": f"scene{seed}", "end_time": 1.0, "materials": {"m": _material(rng, True)}}
    two_d = kind.startswith("block")
    data["solver"] = _solver(rng, two_d)
    f = _friction(rng)
    if kind == "layer_die":
        h = rng.uniform(1e-3, 2e-2)
        n = rng.randint(2, 12)
        body = {"kind": "layer", "material": "m", "thickness": h, "cells": n,
                "initial_velocity": [rng.uniform(-0.2 * v, v), rng.uniform(-v, v)]}
        if rng.random() < 0.3:
            body["sides"] = {"left": _side_condition(rng, v)}
        gap = rng.choice([0.0, 0.0, rng.uniform(0.0, 0.5) * h / n, -rng.uniform(0, 0.2) * h / n])
        data["bodies"] = {"b": body}
        data["dies"] = {"d": {"kind": "plane", "position": h + gap}}
        if rng.random() < 0.2:
            data["dies"]["d"]["motion"] = {"velocity": [rng.uniform(-v, v), rng.uniform(-v, v)]}
        data["contacts"] = {"c": {"body": "b", "side": "right", "die": "d", "friction": f}}
    elif kind == "layers":
        data["materials"]["m2"] = _material(rng, False)
        ha, hb = rng.uniform(1e-3, 1e-2), rng.uniform(1e-3, 1e-2)
        va, vb = [rng.uniform(0, v), rng.uniform(-v, v)], [rng.uniform(-v, 0), rng.uniform(-v, v)]
        data["bodies"] = {"a": {"kind": "layer", "material": "m", "thickness": ha, "cells": rng.randint(2, 10),
                                "initial_velocity": va},
                          "b": {"kind": "layer", "material": "m2", "thickness": hb, "cells": rng.randint(2, 10),
                                "position": ha, "initial_velocity": vb}}
        data["contacts"] = {"c": {"body": "a", "side": "right", "other_body": "b", "other_side": "left",
                                  "friction": f}}
        if rng.random() < 0.5:
            data["contacts"]["c"] = {"body": "b", "side": "left", "other_body": "a", "other_side": "right",
                                     "friction": f}
    elif kind == "block_die":
        w, h = rng.uniform(2e-3, 2e-2), rng.uniform(1e-3, 1e-2)
        nx, ny = rng.randint(2, 10), rng.randint(2, 6)
        dx = w / nx
        body = {"kind": "block", "material": "m", "width": w, "height": h, "cells": [nx, ny],
                "initial_velocity": [rng.uniform(-v, v), -rng.uniform(-0.2 * v, v)]}
        if rng.random() < 0.3:
            body["sides"] = {"top": _side_condition(rng, v)}
        gap = rng.choice([0.0, 0.0, rng.uniform(0.0, 0.3) * dx])
        shape = rng.choice(["half_plane", "circle", "polygon_ccw", "polygon_cw", "polygon_bad"])
        if shape == "half_plane":
            die = {"kind": "half_plane", "point": [0.5 * w, -gap], "normal": [rng.uniform(-0.3, 0.3), 1.0]}
            # a tilted surface through (w/2, -gap) must not cut the block's bottom corners
            die["point"][1] -= abs(die["normal"][0]) * 0.5 * w
        elif shape == "circle":
            r = rng.uniform(0.2, 3.0) * w
            die = {"kind": "circle", "center": [rng.uniform(0.2, 0.8) * w, -gap - r], "radius": r}
        else:
            # a convex polygon with its highest vertex touching (or just below) the block's bottom
            k = rng.randint(3, 7)
            phi = np.sort(np.array([rng.uniform(0, 2 * np.pi) for _ in range(k)]))
            rad = rng.uniform(0.3, 1.5) * w
            pts = np.c_[np.cos(phi), np.sin(phi)] * rad
            pts[:, 0] += rng.uniform(0.2, 0.8) * w
            pts[:, 1] -= pts[:, 1].max() + gap
            verts = pts.tolist()
            if shape == "polygon_cw":
                verts = verts[::-1]
            elif shape == "polygon_bad":
                verts = rng.choice([verts + [verts[0]], [verts[0], verts[2], verts[1]] + verts[3:],
                                    [verts[0], [float(np.mean(pts[:, 0])), float(np.mean(pts[:, 1]))]] + verts[1:]])
            die = {"kind": "polygon", "vertices": verts}
        if rng.random() < 0.2:
            die["motion"] = {"velocity": [rng.uniform(-v, v), rng.uniform(-0.2 * v, v)]}
        data["bodies"] = {"b": body}
        data["dies"] = {"d": die}
        data["contacts"] = {"c": {"body": "b", "side": "bottom", "die": "d", "friction": f}}
    else:  # two blocks, the striker on the plate
        data["materials"]["m2"] = _material(rng, False)
        wb, hb = rng.uniform(5e-3, 2e-2), rng.uniform(1e-3, 6e-3)
        wa, ha = rng.uniform(0.2, 1.0) * wb, rng.uniform(1e-3, 6e-3)
        nb = [rng.randint(3, 12), rng.randint(2, 6)]
        na = [nb[0], nb[1]] if rng.random() < 0.3 else [rng.randint(3, 12), rng.randint(2, 6)]
        if rng.random() < 0.3:  # matching grids across the interface
            wa, na[0] = wb, nb[0]
        xa = rng.uniform(0.0, wb - wa)
        data["bodies"] = {"a": {"kind": "block", "material": "m", "width": wa, "height": ha, "cells": na,
                                "origin": [xa, hb], "initial_velocity": [rng.uniform(-v, v), -rng.uniform(0, v)]},
                          "b": {"kind": "block", "material": "m2", "width": wb, "height": hb, "cells": nb}}
        if rng.random() < 0.5:
            data["contacts"] = {"c": {"body": "a", "side": "bottom", "other_body": "b", "other_side": "top",
                                      "friction": f}}
        else:
            data["contacts"] = {"c": {"body": "b", "side": "top", "other_body": "a", "other_side": "bottom",
                                      "friction": f}}
    return data


#: scenes the watchdog rightly fails today: a known defect each, kept visible (strict: a fix shows)
KNOWN_ENERGY_GAIN = {
    # two-body contact, a 6 x 6 striker on a 3 x 3 plate whose one top face is wider than the
    # striker, order 2, CFL 1, f = 3: the contact creates 4 % of the energy in the first step
    # (found when the watchdog began to check every step; the every-16-steps check missed it
    # because the scheme dissipates it again within 16 steps)
    93: "two-body contact on a plate face wider than the striker creates energy in its first step",
    # two-body contact, an 8 x 6 plastic striker on an 8 x 6 plate with cells 2.9 times wider,
    # order 1, CFL 1, f = 0.1: the plate gains 1.5 % of the energy in the first step (0.77 % over
    # the balance, allowed 0.1 %); the same defect on non-matching coarse grids
    163: "two-body contact on non-matching coarse grids creates energy in its first step",
}


@pytest.mark.slow
@pytest.mark.parametrize("seed", [pytest.param(k, marks=pytest.mark.xfail(strict=True, reason=KNOWN_ENERGY_GAIN[k]))
                                  if k in KNOWN_ENERGY_GAIN else k for k in range(N_SCENES)],
                         ids=lambda k: f"scene[{k}]")
def test_random_scene(tmp_path, seed):
    data = scene(seed)
    try:
        s = validate(data, f"scene{seed}.toml")
    except ScenarioError as err:
        # a clear refusal: the file named, every problem one line starting with its dotted key
        assert str(err).startswith(f"scene{seed}.toml: ")
        assert err.problems and all(p.strip() and ":" in p for p in err.problems), err.problems
        roots = ("materials", "bodies", "dies", "contacts", "solver", "output", "end_time")
        assert all(p.startswith(roots) for p in err.problems), err.problems
        return
    c1 = max(m.c1 for m in s.materials.values())
    cell = min((b.thickness / b.cells) if b.kind == "layer" else min(b.width / b.cells[0], b.height / b.cells[1])
               for b in s.bodies.values())
    end = STEPS * s.solver.cfl * cell / c1
    s = s.model_copy(update={"end_time": end, "output": s.output.model_copy(update={"every_steps": 3})})
    res = run_scenario(s, out=tmp_path / "r.h5")
    tree = open_run(res.path)
    try:
        _check(s, tree, cell)
    except AssertionError as err:
        raise AssertionError(f"scene {seed} (run status {res.status}: {res.message}): {err}") from None
    finally:
        tree.close()
    assert res.status == "completed", res.message


def _check(s, tree, cell: float) -> None:
    """The invariants, from the output file alone."""
    assert_finite(tree)
    f = s.contacts["c"].friction
    two_body = s.contacts["c"].is_two_body
    # penetration (tests/invariants.py): round-off on a rigidly moving die; two bodies, the
    # bound for a point coming under the end of the other side (their grids need not match)
    bound = (TWO_BODY_ENTRY_CELLS if two_body else DIE_PENETRATION_CELLS) * cell
    assert_contact_laws(tree, {"c": f}, gap_tol=bound)
    # energy: round-off of the largest energy (1e-9: sums over a few hundred cells and steps)
    assert_energy_bound(tree, rel_tol=1e-9)


def test_scenes_are_reproducible_and_cover_every_kind():
    """The same seed gives the same scene; the 320 scenes hold every kind listed above, and both
    refused and valid ones."""
    assert scene(7) == scene(7)
    kinds, orders, refused = set(), set(), 0
    for seed in range(N_SCENES):
        data = scene(seed)
        for b in data["bodies"].values():
            kinds.add(b["kind"])
        for d in data.get("dies", {}).values():
            kinds.add(d["kind"])
            if d["kind"] == "polygon" and len(d["vertices"]) >= 3:
                from simcontact.geometry.polygon import signed_area
                kinds.add("cw" if signed_area(d["vertices"]) < 0 else "ccw")
        c = data["contacts"]["c"]
        kinds.add("two-body" if "other_body" in c else "die")
        sv = data["solver"]
        orders.add((sv["order"], sv.get("unsplit", False), sv.get("limiter")))
        kinds.add("cfl=1" if sv["cfl"] == 1.0 else "cfl<1")
        kinds.add("f>1" if c["friction"] > 1 else "f<=1")
        try:
            validate(data, "x.toml")
        except ScenarioError:
            refused += 1
    assert kinds >= {"layer", "block", "plane", "half_plane", "circle", "polygon", "cw", "ccw", "two-body", "die",
                     "cfl=1", "cfl<1", "f>1", "f<=1"}
    assert {(1, False, None), (2, True, "mc"), (2, False, "superbee")} <= orders
    assert {lim for _, _, lim in orders} >= set(LIMITERS)
    assert 10 <= refused <= N_SCENES // 2
