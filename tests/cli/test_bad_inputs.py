"""The bad-input suite: every kind of mistake a user makes is refused before anything is done.

Each case asserts exit code 2, no traceback, nothing created in the working directory (no
``runs/``, no output file) and a message that names the scenario file (or the output path) and
the key. The CLI runs in-process (typer's CliRunner) so that the suite stays fast; a few cases
run as real processes to show that no traceback reaches stderr.

The cases are generated from two base scenes that together hold every table and nearly every
key: each scalar or vector key gets a wrong type, each float a non-finite value, each table an
unknown key, each required key is removed; then explicit out-of-range values, cross-table
mistakes, unreadable files, ``--set`` mistakes and output path problems.
"""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import tomli_w
from typer.testing import CliRunner

from simcontact.cli import app

runner = CliRunner()

BASE_2D = {
    "name": "base2d",
    "end_time": 2.0e-6,
    "geometry": "plane_strain",
    "materials": {
        "steel": {"density": 7850.0, "youngs_modulus": 210.0e9, "poissons_ratio": 0.3, "yield_stress": 3.0e8},
        "soft": {"density": 2700.0, "lame_lambda": 5.0e10, "lame_mu": 2.6e10},
        # the hardening models (unused by the bodies: their keys get the generated cases too)
        "hard": {"density": 7850.0, "youngs_modulus": 210.0e9, "poissons_ratio": 0.3, "yield_stress": 3.0e8,
                 "hardening_modulus": 2.0e9},
        "curve": {"density": 7850.0, "youngs_modulus": 210.0e9, "poissons_ratio": 0.3,
                  "flow_curve": [[0.0, 3.0e8], [0.01, 3.5e8]]},
        "copper": {"density": 8960.0, "youngs_modulus": 124.0e9, "poissons_ratio": 0.34,
                   "johnson_cook": {"initial_yield_stress": 9.0e7, "hardening_coefficient": 2.92e8,
                                    "hardening_exponent": 0.31, "strain_rate_coefficient": 0.025,
                                    "reference_strain_rate": 1.0, "thermal_softening_exponent": 1.09,
                                    "room_temperature": 294.0, "melting_temperature": 1356.0,
                                    "adiabatic_heating": True, "taylor_quinney": 0.9, "specific_heat": 383.0}},
        "cu": {"preset": "copper-ofhc-jc", "johnson_cook": {"strain_rate_coefficient": 0.02}},
    },
    "bodies": {
        "block": {
            "kind": "block", "material": "steel", "width": 0.01, "height": 0.004, "cells": [20, 8],
            "origin": [0.0, 0.0], "initial_velocity": [0.0, -1.0],
            "initial_wave": {"kind": "P", "direction": [1.0, 0.0], "amplitude": 0.1, "wavelength": 0.01},
            "sides": {"left": {"kind": "velocity", "velocity": [0.0, 0.0], "ramp_time": 1.0e-7},
                      "right": {"kind": "traction", "traction": [-1.0e6, 0.0], "ramp_time": 0.0}},
        },
        "plate": {
            "kind": "block", "material": "soft", "width": 0.01, "height": 0.004, "cells": [20, 8],
            "origin": [0.0, 0.004],
            "sides": {"left": {"kind": "periodic"}, "right": {"kind": "periodic"}, "top": {"kind": "symmetry"}},
        },
        "slab": {
            "kind": "block", "material": "soft", "width": 0.01, "height": 0.004, "cells": [4, 4],
            "origin": [0.0, 0.01],
            "sides": {"left": {"kind": "pressure", "pressure": {"times": [0.0, 1.0e-6], "values": [0.0, 1.0e6]}},
                      "right": {"kind": "traction_table",
                                "traction": {"times": [0.0, 1.0e-6], "values": [[0.0, 0.0], [1.0e5, 0.0]]}}},
        },
    },
    "dies": {
        "floor": {"kind": "half_plane", "point": [0.0, 0.0], "normal": [0.0, 1.0],
                  "motion": {"velocity": [0.0, 0.0], "angular_velocity": 0.0, "center": [0.0, 0.0]}},
        "roller": {"kind": "circle", "center": [0.005, 0.02], "radius": 0.002,
                   "rigid_body": {"mass": 0.1, "moment_of_inertia": 2.0e-7, "center_of_mass": [0.005, 0.02],
                                  "initial_velocity": [0.0, -1.0], "initial_angular_velocity": 10.0,
                                  "force": [0.0, -100.0]}},
        "tool": {"kind": "polygon", "vertices": [[0.0, 0.03], [0.01, 0.03], [0.01, 0.04]],
                 "motion": {"center": [0.005, 0.035],
                            "table": {"time": [0.0, 2.0e-6], "velocity": [[0.0, 0.0], [0.0, 1.0]],
                                      "angular_velocity": [0.0, 1.0]}}},
        "cavity": {"kind": "profile", "start": [0.0, 0.05], "closed": True,
                   "segments": [{"to": [0.01, 0.05]}, {"to": [0.01, 0.06]}, {"to": [0.0, 0.06], "center": [0.005, 0.06],
                                                                             "turn": "cw"},
                                {"to": [0.0, 0.05]}],
                   "mapping": {"kind": "through_point", "point": [0.002, 0.052]}},
        "mold": {"kind": "level_set",
                 "shape": {"kind": "difference",
                           "shapes": [{"kind": "polygon", "vertices": [[0.0, 0.07], [0.02, 0.07], [0.02, 0.08], [0.0, 0.08]]},
                                      {"kind": "circle", "center": [0.01, 0.08], "radius": 0.004},
                                      {"kind": "half_plane", "point": [0.0, 0.071], "normal": [0.0, 1.0]}]},
                 "mapping": {"kind": "normal_to_curve", "start": [0.001, 0.074],
                             "segments": [{"to": [0.004, 0.074]}]}},
        "edge": {"kind": "profile", "start": [0.03, 0.0], "closed": False, "material_side": "right",
                 "segments": [{"to": [0.031, 0.001]}, {"to": [0.032, 0.0]}]},
    },
    "contacts": {
        "ground": {"body": "block", "side": "bottom", "die": "floor", "friction": 0.2},
        "pair": {"body": "block", "side": "top", "other_body": "plate", "other_side": "bottom", "friction": 0.1},
    },
    "solver": {"cfl": 0.9, "order": 2, "limiter": "mc", "contact_tolerance": 1.0e-8, "uzawa_tau": "auto",
               "max_outer_iterations": 200, "max_inner_iterations": 2000, "diagonal_sequence": False,
               "unsplit": False, "kinematics": "small"},
    "output": {"interval": 1.0e-7, "compression": "none", "history_interval": 2.0e-8,
               "fields": ["v1", "s22", "eps_p"], "precision": "float32",
               "probes": {"tip": {"body": "block", "point": [0.005, 0.002], "fields": ["v1", "eps_p"]},
                          "zone": {"body": "plate", "box": [[0.004, 0.004], [0.006, 0.005]]}}},
}

BASE_1D = {
    "name": "base1d",
    "exact_solution": "layer",
    "end_time": 1.0e-6,
    "materials": {"steel": {"density": 7850.0, "youngs_modulus": 210.0e9, "poissons_ratio": 0.3}},
    "bodies": {"layer": {"kind": "layer", "material": "steel", "thickness": 0.01, "cells": 20, "position": 0.0,
                         "initial_velocity": [10.0, 5.0], "sides": {"left": {"kind": "free"}}}},
    "dies": {"wall": {"kind": "plane", "position": 0.01, "motion": {"velocity": [0.0, 0.0]}},
             "hammer": {"kind": "plane", "position": -0.001,
                        "rigid_body": {"mass": 100.0, "initial_velocity": [1.0, 0.0], "force": [1.0e3, 0.0]}},
             "press": {"kind": "plane", "position": -0.002,
                       "motion": {"table": {"time": [0.0, 1.0e-6], "displacement": [[0.0, 0.0], [1.0e-6, 0.0]]}}}},
    "contacts": {"impact": {"body": "layer", "side": "right", "die": "wall", "friction": 0.1}},
    "solver": {"cfl": 1.0},
    "output": {"every_steps": 10, "history_every_steps": 2,
               "probes": {"face": {"body": "layer", "side": "left"}, "mid": {"body": "layer", "point": [0.005]}}},
}

BASE_MAPPED = {
    "name": "basemapped",
    "end_time": 1.0e-6,
    "materials": {"steel": {"density": 7850.0, "youngs_modulus": 210.0e9, "poissons_ratio": 0.3}},
    "bodies": {
        "lens": {"kind": "mapped", "material": "steel", "cells": [8, 6], "initial_velocity": [1.0, 0.0],
                 "stretch": [{"side": "bottom", "ratio": 2.0}],
                 "shape": {"kind": "patch",
                           "bottom": [{"kind": "polyline", "points": [[0.0, 0.0], [0.01, 0.0]]}],
                           "right": [{"kind": "polyline", "points": [[0.01, 0.0], [0.01, 0.005]]}],
                           "top": [{"kind": "arc", "center": [0.005, 0.0], "radius": 0.00707106781186548,
                                    "start_angle": 135.0, "end_angle": 45.0}],
                           "left": [{"kind": "polyline", "points": [[0.0, 0.0], [0.0, 0.005]]}]},
                 "sides": {"left": {"kind": "symmetry"}}},
        "disk": {"kind": "mapped", "material": "steel", "cells": [8, 8],
                 "shape": {"kind": "half_disk", "center": [0.0, 0.03], "radius": 0.005, "angle": 10.0},
                 # pressure and traction tables on mapped sides (a pressure on its straight side only)
                 "sides": {"top": {"kind": "pressure", "pressure": {"times": [0.0, 1e-6], "values": [0.0, 1e8]}},
                           "left": {"kind": "traction_table",
                                    "traction": {"times": [0.0, 1e-6], "values": [[0.0, 0.0], [1e7, 0.0]]}}}},
    },
    "solver": {"cfl": 0.9, "order": 2},
}

# an axisymmetric rod on an anvil: its keys are those of the 2d base (which names geometry too), so
# it gets no generated cases, only the axisymmetric ones below
BASE_RZ = {
    "name": "baserz",
    "end_time": 1.0e-6,
    "geometry": "axisymmetric",
    "materials": {"al": {"density": 2700.0, "youngs_modulus": 70.0e9, "poissons_ratio": 0.33, "yield_stress": 1.0e8}},
    "bodies": {"rod": {"kind": "block", "material": "al", "width": 0.005, "height": 0.02, "cells": [5, 20],
                       "origin": [0.0, 0.0], "initial_velocity": [0.0, -1.0],
                       "sides": {"top": {"kind": "traction", "traction": [0.0, -1.0e6]}}}},
    "dies": {"anvil": {"kind": "half_plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
    "contacts": {"hit": {"body": "rod", "side": "bottom", "die": "anvil", "friction": 0.1}},
    "solver": {"order": 2},
}

BASES = {"2d": BASE_2D, "1d": BASE_1D, "mapped": BASE_MAPPED, "rz": BASE_RZ}

# keys whose value names another table or a side: a wrong type there is covered, but a number
# in place of a name is not a "wrong type" of its own kind (it is a string that names nothing)
_NAME_KEYS = {"material", "body", "side", "die", "other_body", "other_side"}


def _leaves(node, path=()):
    """(path, value) of every scalar or vector value (not tables) of a raw scenario."""
    for k, v in node.items():
        if isinstance(v, dict):
            yield from _leaves(v, path + (k,))
        else:
            yield path + (k,), v


def _tables(node, path=()):
    for k, v in node.items():
        if isinstance(v, dict):
            yield path + (k,)
            yield from _tables(v, path + (k,))


def _dotted(path) -> str:
    return ".".join(str(p) for p in path)


def _wrong_type(value):
    """A value of another TOML type than ``value``."""
    if isinstance(value, bool):
        return 1  # an integer is not a boolean
    if isinstance(value, (int, float)):
        return str(value)  # "200": a string is not a number
    if isinstance(value, str):
        return True  # a boolean is not a string
    if isinstance(value, list):
        return "x"  # a string is not an array
    raise AssertionError(value)


def _set(data, path, value):
    node = data
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value


def _delete(data, path):
    node = data
    for p in path[:-1]:
        node = node[p]
    del node[path[-1]]


def _generated_cases():
    cases = []
    for scene, base in BASES.items():
        if scene == "rz":  # the 2d base's keys: its own cases are in OUT_OF_RANGE and CROSS_TABLE
            continue
        for path, value in _leaves(base):
            key = _dotted(path)
            cases.append(pytest.param(scene, ("set", path, _wrong_type(value)), key, id=f"{scene}-type-{key}"))
            if isinstance(value, float) and not isinstance(value, bool):
                bad = [float("inf"), float("-inf"), float("nan")][len(cases) % 3]
                cases.append(pytest.param(scene, ("set", path, bad), key, id=f"{scene}-nonfinite-{key}"))
            if isinstance(value, list) and value and isinstance(value[0], (int, float)):
                # one component of a vector: a string, or inf
                bad = "1" if isinstance(value[0], int) else float("inf")
                cases.append(pytest.param(scene, ("set", path + (0,), bad), key, id=f"{scene}-component-{key}"))
        for path in _tables(base):
            if path[0] in ("materials", "bodies", "dies", "contacts") and len(path) == 1:
                continue  # the names of these tables are the user's: any name is allowed
            if path[-1] == "sides":
                continue  # the side names are checked as keys below
            key = _dotted(path + ("colour",))
            cases.append(pytest.param(scene, ("set", path + ("colour",), 1.0), key, id=f"{scene}-unknown-{key}"))
    cases.append(pytest.param("1d", ("set", ("colour",), 1.0), "colour", id="1d-unknown-top-level"))
    cases.append(pytest.param("2d", ("set", ("bodies", "block", "sides", "front"), {"kind": "free"}),
                              "bodies.block.sides.front", id="2d-unknown-side-name"))
    return cases


# (scene, path to delete, the key the message must name)
MISSING = [
    ("1d", ("end_time",), "end_time"),
    ("1d", ("materials",), "materials"),
    ("1d", ("bodies",), "bodies"),
    ("1d", ("materials", "steel", "density"), "materials.steel.density"),
    ("1d", ("materials", "steel", "youngs_modulus"), "materials.steel"),  # E without nu: a pair
    ("2d", ("materials", "hard", "yield_stress"), "materials.hard"),  # H without Y0
    ("2d", ("materials", "copper", "johnson_cook", "initial_yield_stress"),
     "materials.copper.johnson_cook.initial_yield_stress"),
    ("2d", ("materials", "copper", "johnson_cook", "melting_temperature"),
     "materials.copper.johnson_cook.melting_temperature"),
    ("2d", ("materials", "copper", "johnson_cook", "specific_heat"), "materials.copper.johnson_cook"),
    ("1d", ("bodies", "layer", "kind"), "bodies.layer.kind"),
    ("1d", ("bodies", "layer", "material"), "bodies.layer.material"),
    ("1d", ("bodies", "layer", "thickness"), "bodies.layer.thickness"),
    ("1d", ("bodies", "layer", "cells"), "bodies.layer.cells"),
    ("1d", ("dies", "wall", "position"), "dies.wall.position"),
    ("1d", ("dies", "wall", "kind"), "dies.wall.kind"),
    ("1d", ("contacts", "impact", "body"), "contacts.impact.body"),
    ("1d", ("contacts", "impact", "side"), "contacts.impact.side"),
    ("1d", ("contacts", "impact", "die"), "contacts.impact"),
    ("2d", ("bodies", "block", "width"), "bodies.block.width"),
    ("2d", ("bodies", "block", "height"), "bodies.block.height"),
    ("2d", ("bodies", "block", "cells"), "bodies.block.cells"),
    ("2d", ("bodies", "block", "sides", "left", "velocity"), "bodies.block.sides.left.velocity"),
    ("2d", ("bodies", "block", "sides", "left", "kind"), "bodies.block.sides.left.kind"),
    ("2d", ("bodies", "block", "sides", "right", "traction"), "bodies.block.sides.right.traction"),
    ("2d", ("bodies", "block", "initial_wave", "wavelength"), "bodies.block.initial_wave.wavelength"),
    ("2d", ("bodies", "block", "initial_wave", "kind"), "bodies.block.initial_wave.kind"),
    ("2d", ("dies", "floor", "point"), "dies.floor.point"),
    ("2d", ("dies", "floor", "normal"), "dies.floor.normal"),
    ("2d", ("dies", "roller", "radius"), "dies.roller.radius"),
    ("2d", ("dies", "roller", "center"), "dies.roller.center"),
    ("2d", ("dies", "tool", "vertices"), "dies.tool.vertices"),
    ("2d", ("contacts", "pair", "other_side"), "contacts.pair"),
    ("2d", ("dies", "roller", "rigid_body", "mass"), "dies.roller.rigid_body.mass"),
    ("2d", ("dies", "roller", "rigid_body", "moment_of_inertia"), "dies.roller.rigid_body.moment_of_inertia"),
    ("2d", ("dies", "tool", "motion", "table", "time"), "dies.tool.motion.table"),
    ("2d", ("bodies", "slab", "sides", "left", "pressure"), "bodies.slab.sides.left.pressure"),
    ("2d", ("bodies", "slab", "sides", "left", "pressure", "values"), "bodies.slab.sides.left.pressure"),
    ("2d", ("bodies", "slab", "sides", "right", "traction", "times"), "bodies.slab.sides.right.traction"),
    ("2d", ("dies", "cavity", "segments"), "dies.cavity.segments"),
    ("2d", ("dies", "cavity", "start"), "dies.cavity.start"),
    ("2d", ("dies", "edge", "material_side"), "dies.edge"),
    ("2d", ("dies", "cavity", "mapping", "point"), "dies.cavity.mapping.point"),
    ("2d", ("dies", "mold", "shape"), "dies.mold.shape"),
    ("2d", ("dies", "mold", "mapping", "segments"), "dies.mold.mapping.segments"),
    ("2d", ("bodies", "plate", "sides", "right"), "bodies.plate.sides.left.kind"),  # periodic needs both
    ("2d", ("output", "probes", "tip", "body"), "output.probes.tip.body"),
    ("2d", ("output", "probes", "tip", "point"), "output.probes.tip"),  # then none of point, side, box
    ("mapped", ("bodies", "lens", "shape"), "bodies.lens.shape"),
    ("mapped", ("bodies", "lens", "cells"), "bodies.lens"),
    ("mapped", ("bodies", "lens", "shape", "top"), "bodies.lens.shape.top"),
    ("mapped", ("bodies", "disk", "shape", "radius"), "bodies.disk.shape.radius"),
]

# (scene, path, value, the key the message must name, a word of what is allowed)
OUT_OF_RANGE = [
    # axisymmetric scenes: what the (r, z) half-plane does not allow, and what is not built yet
    ("1d", ("geometry",), "axisymmetric", "geometry", "allowed: 'plane_strain'"),
    ("rz", ("geometry",), "cylindrical", "geometry", "axisymmetric"),
    ("rz", ("bodies", "rod", "origin"), [-0.001, 0.0], "bodies.rod", "x >= 0"),
    ("rz", ("bodies", "rod", "sides", "left"), {"kind": "symmetry"}, "bodies.rod.sides.left", "no condition"),
    ("rz", ("bodies", "rod", "sides", "right"), {"kind": "pressure", "pressure": {"times": [0.0, 1.0e-6],
                                                 "values": [0.0, 1.0e6]}}, "bodies.rod.sides.right.kind",
     "allowed: free, velocity"),
    ("rz", ("bodies", "rod", "initial_velocity"), [1.0, -1.0], "bodies.rod.initial_velocity", "[0, v_z]"),
    ("rz", ("bodies", "rod", "initial_wave"), {"kind": "P", "direction": [0.0, 1.0], "amplitude": 0.1,
                                               "wavelength": 0.01}, "bodies.rod.initial_wave", "no initial_wave"),
    ("rz", ("materials", "al", "hardening_modulus"), 1.0e9, "materials.al", "ideally plastic"),
    ("rz", ("solver", "unsplit"), True, "solver.unsplit", "allowed: false"),
    ("rz", ("solver", "reconstruction"), "mc_thinc_bvd", "solver.reconstruction", "allowed: 'mc'"),
    ("rz", ("dies", "anvil", "motion"), {"velocity": [1.0, 0.0]}, "dies.anvil.motion", "along the axis only"),
    ("rz", ("dies", "anvil", "rigid_body"), {"mass": 1.0, "moment_of_inertia": 1.0}, "dies.anvil.rigid_body",
     "prescribed motion"),
    ("rz", ("contacts", "hit", "side"), "left", "contacts.hit", "off the axis"),
    # what the mapped scheme does not do yet is refused, naming the key and what is allowed
    ("mapped", ("solver", "reconstruction"), "mc_thinc_bvd", "solver.reconstruction", "allowed: 'mc'"),
    # a pressure on a mapped body's curved side (the half-disk's arc) is refused; on a straight one allowed
    ("mapped", ("bodies", "disk", "sides", "bottom"), {"kind": "pressure", "pressure": {"times": [0.0, 1e-6],
                                                                                       "values": [0.0, 1e8]}},
     "bodies.disk.sides.bottom.kind", "allowed: pressure on a straight side"),
    # probes on a mapped body: a point of the body, a box holding a cell centroid, [x, y]
    ("mapped", ("output",), {"probes": {"p": {"body": "disk", "point": [0.0, 0.04]}}}, "output.probes.p.point",
     "allowed: a point of the body"),
    ("mapped", ("output",), {"probes": {"p": {"body": "disk", "point": [0.0]}}}, "output.probes.p.point",
     "takes [x, y]"),
    ("mapped", ("output",), {"probes": {"p": {"body": "disk", "box": [[0.02, 0.02], [0.021, 0.021]]}}},
     "output.probes.p.box", "allowed: a box holding at least one cell centroid"),
    ("mapped", ("output",), {"probes": {"p": {"body": "disk", "side": "front"}}}, "output.probes.p.side",
     "left, right, bottom, top"),
    ("mapped", ("output",), {"probes": {"p": {"body": "disk", "side": "top", "fields": ["eps_p"]}}},
     "output.probes.p.fields", "allowed: v1"),
    # hardening materials on mapped bodies take the block's checks
    ("mapped", ("materials", "steel", "flow_curve"), [[0.0, 2.0e8]], "materials.steel.flow_curve", "at least 2"),
    ("1d", ("end_time",), 0.0, "end_time", "greater than 0"),
    ("1d", ("end_time",), -1.0e-6, "end_time", "greater than 0"),
    ("1d", ("materials", "steel", "density"), 0.0, "materials.steel.density", "greater than 0"),
    ("1d", ("materials", "steel", "youngs_modulus"), -1.0, "materials.steel.youngs_modulus", "greater than 0"),
    ("1d", ("materials", "steel", "poissons_ratio"), 0.5, "materials.steel.poissons_ratio", "less than 0.5"),
    ("1d", ("materials", "steel", "poissons_ratio"), -1.0, "materials.steel.poissons_ratio", "greater than -1"),
    ("2d", ("materials", "steel", "yield_stress"), 0.0, "materials.steel.yield_stress", "greater than 0"),
    ("2d", ("materials", "soft", "lame_mu"), 0.0, "materials.soft.lame_mu", "greater than 0"),
    ("2d", ("materials", "hard", "hardening_modulus"), 0.0, "materials.hard.hardening_modulus", "greater than 0"),
    ("2d", ("materials", "curve", "flow_curve"), [[0.0, 3.0e8]], "materials.curve.flow_curve", "at least 2"),
    ("2d", ("materials", "curve", "flow_curve"), [[0.001, 3.0e8], [0.01, 3.5e8]], "materials.curve.flow_curve",
     "eps_p = 0"),
    ("2d", ("materials", "curve", "flow_curve"), [[0.0, 3.0e8], [0.0, 3.5e8]], "materials.curve.flow_curve",
     "must increase"),
    ("2d", ("materials", "curve", "flow_curve"), [[0.0, 3.0e8], [0.01, 2.5e8]], "materials.curve.flow_curve",
     "softening"),
    ("2d", ("materials", "curve", "flow_curve"), [[0.0, 0.0], [0.01, 2.5e8]], "materials.curve.flow_curve",
     "must be > 0"),
    ("2d", ("materials", "curve", "yield_stress"), 3.0e8, "materials.curve", "one flow-stress model"),
    ("2d", ("materials", "copper", "yield_stress"), 3.0e8, "materials.copper", "one flow-stress model"),
    ("2d", ("materials", "copper", "johnson_cook", "hardening_exponent"), 1.5,
     "materials.copper.johnson_cook.hardening_exponent", "less than or equal to 1"),
    ("2d", ("materials", "copper", "johnson_cook", "hardening_coefficient"), -1.0,
     "materials.copper.johnson_cook.hardening_coefficient", "greater than or equal to 0"),
    ("2d", ("materials", "copper", "johnson_cook", "strain_rate_coefficient"), -0.01,
     "materials.copper.johnson_cook.strain_rate_coefficient", "greater than or equal to 0"),
    ("2d", ("materials", "copper", "johnson_cook", "reference_strain_rate"), 0.0,
     "materials.copper.johnson_cook.reference_strain_rate", "greater than 0"),
    ("2d", ("materials", "copper", "johnson_cook", "melting_temperature"), 200.0,
     "materials.copper.johnson_cook", "above room_temperature"),
    ("2d", ("materials", "copper", "johnson_cook", "taylor_quinney"), 1.2,
     "materials.copper.johnson_cook.taylor_quinney", "less than or equal to 1"),
    ("2d", ("materials", "copper", "johnson_cook", "specific_heat"), 0.0,
     "materials.copper.johnson_cook.specific_heat", "greater than 0"),
    ("2d", ("materials", "cu", "preset"), "copper-ofhc", "materials.cu", "copper-ofhc-jc"),
    ("2d", ("materials", "cu", "hardening_modulus"), 1.0e9, "materials.cu", "needs yield_stress"),
    ("2d", ("materials", "soft", "lame_lambda"), -1.0e11, "materials.soft", "bulk modulus"),
    ("1d", ("bodies", "layer", "thickness"), 0.0, "bodies.layer.thickness", "greater than 0"),
    ("1d", ("bodies", "layer", "cells"), 1, "bodies.layer.cells", "greater than or equal to 2"),
    ("1d", ("bodies", "layer", "cells"), 200.0, "bodies.layer.cells", "integer"),
    ("2d", ("bodies", "block", "cells"), [1, 8], "bodies.block.cells[0]", "greater than or equal to 2"),
    ("2d", ("bodies", "block", "cells"), [20, 8, 3], "bodies.block.cells", "at most 2"),
    ("2d", ("bodies", "block", "width"), -0.01, "bodies.block.width", "greater than 0"),
    ("2d", ("bodies", "block", "sides", "left", "ramp_time"), -1.0, "bodies.block.sides.left.ramp_time",
     "greater than or equal to 0"),
    ("2d", ("bodies", "block", "initial_wave", "wavelength"), 0.0, "bodies.block.initial_wave.wavelength",
     "greater than 0"),
    ("2d", ("bodies", "block", "initial_wave", "direction"), [0.0, 0.0], "bodies.block.initial_wave.direction",
     "non-zero"),
    ("2d", ("bodies", "block", "initial_wave", "kind"), "Q", "bodies.block.initial_wave.kind", "'P' or 'S'"),
    ("2d", ("dies", "floor", "normal"), [0.0, 0.0], "dies.floor.normal", "non-zero"),
    ("2d", ("dies", "floor", "normal"), [1.0e-320, 0.0], "dies.floor.normal", "non-zero"),
    ("2d", ("dies", "roller", "radius"), 0.0, "dies.roller.radius", "greater than 0"),
    ("2d", ("dies", "tool", "vertices"), [[0.0, 0.03], [0.01, 0.03]], "dies.tool.vertices", "at least 3"),
    ("2d", ("dies", "roller", "kind"), "sphere", "dies.roller.kind", "'circle'"),
    ("2d", ("bodies", "block", "kind"), "brick", "bodies.block.kind", "'block'"),
    ("2d", ("bodies", "block", "sides", "left", "kind"), "glued", "bodies.block.sides.left.kind", "'periodic'"),
    ("1d", ("contacts", "impact", "friction"), -0.1, "contacts.impact.friction", "greater than or equal to 0"),
    ("1d", ("solver", "cfl"), 1.5, "solver.cfl", "less than or equal to 1"),
    ("1d", ("solver", "cfl"), 0.0, "solver.cfl", "greater than 0"),
    ("1d", ("solver", "order"), 3, "solver.order", "1 or 2"),
    ("1d", ("solver", "order"), 2.0, "solver.order", "1 or 2"),
    ("1d", ("solver", "order"), True, "solver.order", "1 or 2"),
    ("1d", ("solver", "limiter"), "vanleer", "solver.limiter", "'van_leer'"),
    ("1d", ("solver", "contact_tolerance"), 0.0, "solver.contact_tolerance", "greater than 0"),
    ("1d", ("solver", "uzawa_tau"), "fast", "solver.uzawa_tau", "'auto'"),
    ("1d", ("solver", "max_outer_iterations"), 0, "solver.max_outer_iterations", "greater than or equal to 1"),
    ("1d", ("solver", "max_inner_iterations"), 0, "solver.max_inner_iterations", "greater than or equal to 1"),
    ("1d", ("solver", "unsplit"), True, "solver", "order = 2"),
    ("1d", ("solver", "reconstruction"), "bvd", "solver.reconstruction", "'mc_thinc_bvd'"),
    ("1d", ("solver", "reconstruction"), "automatic", "solver.reconstruction", "'auto'"),
    ("1d", ("solver", "reconstruction"), "mc_thinc_bvd", "solver", "needs order = 2"),
    ("2d", ("solver", "thinc_beta"), 1.0, "solver.thinc_beta", "greater than or equal to 2"),
    ("2d", ("solver", "thinc_beta"), 30.0, "solver.thinc_beta", "less than or equal to 16"),
    ("2d", ("solver", "thinc_beta"), "8", "solver.thinc_beta", "number"),
    ("1d", ("output", "every_steps"), 0, "output.every_steps", "greater than or equal to 1"),
    ("2d", ("output", "interval"), 0.0, "output.interval", "greater than 0"),
    ("2d", ("output", "every_steps"), 5, "output", "not both"),
    ("2d", ("output", "compression"), "zip", "output.compression", "'deflate'"),
    ("1d", ("exact_solution",), "sine", "exact_solution", "'layer'"),
    ("2d", ("output", "fields"), ["v1", "temperature"], "output.fields", "allowed: v1, v2"),
    ("2d", ("output", "fields"), ["v1", "v1"], "output.fields", "named twice"),
    ("2d", ("output", "fields"), [], "output.fields", "at least 1"),
    ("1d", ("output", "fields"), ["eps_p"], "output.fields", "allowed: v1"),  # no plasticity in 1D base
    ("2d", ("output", "precision"), "float16", "output.precision", "'float32'"),
    ("2d", ("output", "history_every_steps"), 3, "output", "not both"),
    ("2d", ("output", "history_interval"), 0.0, "output.history_interval", "greater than 0"),
    ("1d", ("output", "history_every_steps"), 0, "output.history_every_steps", "greater than or equal to 1"),
    ("2d", ("output", "probes", "tip", "body"), "ghost", "output.probes.tip.body", "unknown body"),
    ("2d", ("output", "probes", "tip", "point"), [0.5, 0.002], "output.probes.tip.point", "outside bodies.block"),
    ("2d", ("output", "probes", "tip", "point"), [0.005], "output.probes.tip.point", "takes [x, y]"),
    ("2d", ("output", "probes", "tip", "point"), [0.1, 0.2, 0.3], "output.probes.tip.point", "at most 2"),
    ("1d", ("output", "probes", "mid", "point"), [0.005, 0.0], "output.probes.mid.point", "takes [x]"),
    ("1d", ("output", "probes", "face", "side"), "top", "output.probes.face.side", "allowed: left, right"),
    ("2d", ("output", "probes", "zone", "box"), [[0.02, 0.0], [0.03, 0.001]], "output.probes.zone.box",
     "no cell centre"),
    ("2d", ("output", "probes", "zone", "box"), [[0.006, 0.004], [0.004, 0.005]], "output.probes.zone.box",
     "above the upper corner"),
    ("2d", ("output", "probes", "zone", "box"), [[0.004, 0.004]], "output.probes.zone.box", "at least 2"),
    ("2d", ("output", "probes", "tip", "fields"), ["pressure"], "output.probes.tip.fields", "allowed: v1"),
    ("2d", ("output", "probes", "zone", "fields"), ["eps_p"], "output.probes.zone.fields", "allowed: v1"),
    ("2d", ("output", "probes", "tip", "side"), "top", "output.probes.tip", "exactly one of point, side or box"),
    ("1d", ("name",), "../../escape", "name", "plain file name"),
    ("1d", ("name",), "..", "name", "plain file name"),
    ("1d", ("name",), "a b", "name", "plain file name"),
    ("1d", ("name",), "", "name", "plain file name"),
    ("1d", ("name",), "x" * 101, "name", "at most 100"),
    ("1d", ("materials", "steel", "density"), 1.0e-300, "materials.steel", "c1 = inf"),
    ("1d", ("materials", "steel", "youngs_modulus"), 1.7e308, "materials.steel", "c1 = inf"),
    ("1d", ("end_time",), 1.0e300, "end_time", "at most 1e+12 steps"),
    ("2d", ("bodies", "slab", "sides", "left", "pressure", "times"), [1.0e-6, 0.0],
     "bodies.slab.sides.left.pressure", "increase strictly"),
    ("2d", ("bodies", "slab", "sides", "left", "pressure", "values"), [0.0],
     "bodies.slab.sides.left.pressure", "one value per time"),
    ("2d", ("bodies", "slab", "sides", "left", "pressure", "file"), "p.csv",
     "bodies.slab.sides.left.pressure", "not both"),
    ("2d", ("bodies", "slab", "sides", "right", "traction", "values"), [[0.0], [1.0, 0.0]],
     "bodies.slab.sides.right.traction.values[0][1]", "missing"),
    ("2d", ("dies", "cavity", "segments"), [], "dies.cavity.segments", "at least 1"),
    ("2d", ("dies", "cavity", "segments", 2, "turn"), "up", "dies.cavity.segments[2].turn", "'ccw' or 'cw'"),
    ("2d", ("dies", "cavity", "material_side"), "left", "dies.cavity", "closed = false"),
    ("2d", ("dies", "cavity", "mapping", "kind"), "nearest", "dies.cavity.mapping.kind", "'through_point'"),
    ("2d", ("dies", "mold", "shape", "shapes"), [{"kind": "circle", "center": [0.0, 0.1], "radius": 0.01}],
     "dies.mold.shape.shapes", "at least 2"),
    ("2d", ("dies", "mold", "shape", "kind"), "xor", "dies.mold.shape.kind", "'difference'"),
    ("1d", ("bodies", "layer", "thickness"), 1.0e-300, "end_time", "at most 1e+12 steps"),
    ("2d", ("dies", "roller", "rigid_body", "mass"), 0.0, "dies.roller.rigid_body.mass", "greater than 0"),
    ("2d", ("dies", "roller", "rigid_body", "moment_of_inertia"), -1.0, "dies.roller.rigid_body.moment_of_inertia",
     "greater than 0"),
    ("1d", ("dies", "hammer", "rigid_body", "mass"), -1.0, "dies.hammer.rigid_body.mass", "greater than 0"),
    ("2d", ("dies", "tool", "motion", "table", "time"), [1.0e-7, 2.0e-6], "dies.tool.motion.table", "starts at 0"),
    ("2d", ("dies", "tool", "motion", "table", "time"), [0.0, 0.0], "dies.tool.motion.table", "strictly increasing"),
    ("2d", ("dies", "tool", "motion", "table", "time"), [0.0], "dies.tool.motion.table", "at least 2 rows"),
    ("2d", ("dies", "tool", "motion", "table", "time"), [0.0, 1.0e-6], "dies.tool.motion.table.time",
     "reaching end_time"),
    ("2d", ("dies", "tool", "motion", "table", "velocity"), [[0.0, 0.0]], "dies.tool.motion.table",
     "one per time"),
    ("2d", ("dies", "tool", "motion", "table", "angle"), [0.0, 0.1], "dies.tool.motion.table",
     "angular_velocity or angle"),
    ("2d", ("dies", "tool", "motion", "table", "displacement"), [[0.0, 0.0], [0.0, 1.0e-6]],
     "dies.tool.motion.table", "velocity or displacement"),
    ("2d", ("dies", "tool", "motion", "velocity"), [1.0, 0.0], "dies.tool.motion", "not both"),
    ("1d", ("dies", "press", "motion", "table", "displacement"), [[1.0e-6, 0.0], [1.0e-6, 0.0]],
     "dies.press.motion.table", "[0, 0]"),
    ("1d", ("dies", "press", "motion", "table", "angular_velocity"), [0.0, 1.0], "dies.press.motion.table",
     "only translates"),
    ("1d", ("dies", "hammer", "rigid_body", "moment_of_inertia"), 1.0, "dies.hammer.rigid_body.moment_of_inertia",
     "leave it out in 1D"),
    ("1d", ("dies", "hammer", "rigid_body", "initial_angular_velocity"), 1.0,
     "dies.hammer.rigid_body.initial_angular_velocity", "leave it out in 1D"),
    ("1d", ("dies", "hammer", "rigid_body", "center_of_mass"), [0.0, 0.0],
     "dies.hammer.rigid_body.center_of_mass", "leave it out in 1D"),
    ("1d", ("dies", "hammer", "motion"), {"velocity": [1.0, 0.0]}, "dies.hammer.motion", "Newton's laws"),
    ("1d", ("dies", "press", "motion", "table", "file"), "press.csv", "dies.press.motion.table", "not both"),
    ("mapped", ("bodies", "lens", "shape", "kind"), "ellipse", "bodies.lens.shape", "'rotated_rectangle'"),
    ("mapped", ("bodies", "lens", "stretch", 0, "ratio"), 0.5, "bodies.lens.stretch[0].ratio",
     "greater than or equal to 1"),
    ("mapped", ("bodies", "lens", "stretch", 0, "side"), "middle", "bodies.lens.stretch[0].side", "'bottom'"),
    ("mapped", ("bodies", "lens", "cells"), [1, 6], "bodies.lens.cells[0]", "greater than or equal to 2"),
    ("mapped", ("bodies", "disk", "shape", "radius"), 0.0, "bodies.disk.shape.radius", "greater than 0"),
    ("mapped", ("bodies", "lens", "shape", "top", 0, "radius"), 0.01, "bodies.lens.shape", "the top and left curves do not meet"),
    ("mapped", ("bodies", "lens", "shape", "right", 0, "points"), [[0.01, 0.0], [0.02, 0.005]],
     "bodies.lens.shape", "do not meet"),
    ("mapped", ("bodies", "disk", "shape"), {"kind": "quadrilateral", "corners": [[0, 0.03], [0, 0.04], [0.01, 0.04],
                                                                                    [0.01, 0.03]]},
     "bodies.disk.shape", "counter-clockwise"),
    ("mapped", ("bodies", "disk", "shape"), {"kind": "file", "path": "no-such-grid.npy"}, "bodies.disk.shape.path",
     "cannot read"),
    ("mapped", ("bodies", "disk", "shape"), {"kind": "ring_sector", "inner_radius": 0.02, "outer_radius": 0.01},
     "bodies.disk.shape", "inner_radius must be < outer_radius"),
    ("mapped", ("bodies", "disk", "stretch"), [{"side": "top", "ratio": 2.0}, {"side": "bottom", "ratio": 3.0}],
     "bodies.disk", "at most one entry per direction"),
    ("mapped", ("solver", "unsplit"), True, "solver.unsplit", "not available on mapped grids"),
    ("mapped", ("solver", "kinematics"), "large", "solver.kinematics", "'small'"),
]

def _finite(**solver):
    """An edit: the finite-deformation mode, with more solver keys."""
    return lambda d: d["solver"].update(kinematics="finite", **solver)


# (scene, edit, the key the message must name)
CROSS_TABLE = [
    # what the finite-deformation mode refuses (simcontact/scenario/kinematics.py)
    ("1d", _finite(), "solver.kinematics"),
    ("2d", _finite(), "contacts.pair"),  # two-body contact
    ("2d", _finite(), "bodies.plate.sides.left.kind"),  # periodic sides
    ("2d", _finite(), "bodies.slab.sides.left.kind"),  # a pressure table on a block that runs mapped
    ("2d", _finite(), "output.probes.tip"),
    ("mapped", _finite(unsplit=True), "solver"),
    ("mapped", _finite(reconstruction="mc_thinc_bvd"), "solver"),
    ("mapped", lambda d: (_finite()(d), d["bodies"]["lens"].update(cells=[2, 6])), "bodies.lens.cells"),
    ("rz", _finite(), "solver.kinematics"),  # a moving grid in (r, z) is not built
    ("rz", lambda d: (d["bodies"].update(cap={"kind": "block", "material": "al", "width": 0.005, "height": 0.01,
                                              "cells": [5, 10], "origin": [0.0, 0.02]}),
                      d["contacts"].update(pair={"body": "rod", "side": "top", "other_body": "cap",
                                                 "other_side": "bottom"}),
                      d["bodies"]["rod"]["sides"].pop("top")), "contacts.pair"),
    ("1d", lambda d: d["bodies"]["layer"].update(material="copper"), "bodies.layer.material"),
    ("1d", lambda d: d["contacts"]["impact"].update(body="slab"), "contacts.impact.body"),
    ("1d", lambda d: d["contacts"]["impact"].update(side="top"), "contacts.impact.side"),
    ("1d", lambda d: d["contacts"]["impact"].update(die="anvil"), "contacts.impact.die"),
    ("1d", lambda d: d["dies"]["wall"].update(position=0.005), "dies.wall.position"),
    ("1d", lambda d: d["bodies"]["layer"]["sides"].update(right={"kind": "free"}), "contacts.impact.side"),
    ("2d", lambda d: d["solver"].update(reconstruction="mc_thinc_bvd", unsplit=True), "solver"),
    ("2d", lambda d: d["solver"].update(reconstruction="mc_thinc_bvd", limiter="superbee"), "solver"),
    ("2d", lambda d: d["contacts"]["pair"].update(other_body="ghost"), "contacts.pair.other_body"),
    ("2d", lambda d: d["contacts"]["pair"].update(other_side="left"), "contacts.pair.other_side"),
    ("2d", lambda d: d["bodies"]["plate"].update(origin=[0.0, 0.002]), "bodies.block, bodies.plate"),
    ("2d", lambda d: d["dies"]["floor"].update(point=[0.0, 0.001]), "dies.floor"),
    ("2d", lambda d: d["contacts"]["ground"].update(die="wall"), "contacts.ground.die"),
    ("2d", lambda d: d["bodies"].update(rod=copy.deepcopy(BASE_1D["bodies"]["layer"])), "bodies"),
    ("2d", lambda d: d["bodies"].update({"a/b": d["bodies"].pop("plate")}), "bodies.a/b"),
    ("2d", lambda d: d["dies"]["cavity"].update(segments=[{"to": [0.01, 0.06]}, {"to": [0.01, 0.05]}, {"to": [0.0, 0.06]},
                                                          {"to": [0.0, 0.05]}]),
     "dies.cavity: the profile intersects itself: segments[0] crosses segments[2] at (0.005, 0.055)"),
    ("2d", lambda d: d["dies"]["cavity"]["segments"][2].update(center=[0.006, 0.06]), "dies.cavity.segments[2].center"),
    ("2d", lambda d: d["dies"]["cavity"]["segments"][3].update(to=[0.0, 0.051]), "dies.cavity.segments[3].to"),
    ("2d", lambda d: d["dies"]["cavity"]["mapping"].update(point=[0.02, 0.055]), "dies.cavity.mapping.point"),
    ("2d", lambda d: d["dies"]["mold"]["mapping"]["segments"][0].update(to=[0.01, 0.078]),
     "dies.mold.mapping.segments[0]: the curve leaves the die"),
    ("2d", lambda d: d["dies"]["mold"]["shape"]["shapes"][0].update(
        vertices=[[0.0, 0.07], [0.02, 0.08], [0.02, 0.07], [0.0, 0.08]]),
     "dies.mold.shape.shapes[0]: the profile intersects itself: edge 0 crosses edge 2"),
    ("2d", lambda d: d["contacts"]["ground"].update(die="low") or d["dies"].update(
        low={"kind": "profile", "start": [0.0, -0.001], "closed": False, "material_side": "right",
             "segments": [{"to": [0.005, 0.001]}]}),
     "dies.low: overlaps bodies.block"),
    ("2d", lambda d: d["contacts"]["ground"].update(die="low") or d["dies"].update(
        low={"kind": "level_set", "shape": {"kind": "circle", "center": [0.005, 0.0], "radius": 0.001}}),
     "dies.low: overlaps bodies.block"),
    ("mapped", lambda d: d["bodies"]["disk"]["shape"].update(center=[0.005, 0.004]), "bodies.lens, bodies.disk"),
    # two-body contact on mapped sides: any pair of sides may meet, but a contact side takes no
    # boundary condition and a side is claimed once
    ("mapped", lambda d: d.update(contacts={"c": {"body": "disk", "side": "bottom", "other_body": "lens",
                                                  "other_side": "left"}}),
     "contacts.c.other_side: bodies.lens.sides.left also sets a boundary condition"),
    ("mapped", lambda d: d.update(contacts={"c": {"body": "disk", "side": "bottom", "other_body": "lens", "other_side": "top"},
                                            "d": {"body": "lens", "side": "top", "other_body": "disk", "other_side": "left"}}),
     "contacts.d.side: lens.top is already the contact side of contacts.c"),
]


def _write_scene(tmp_path: Path, data: dict) -> Path:
    p = tmp_path / "scene.toml"
    p.write_text(tomli_w.dumps(data))
    return p


def _scene(scene: str) -> dict:
    return copy.deepcopy(BASES[scene])


def _invoke(tmp_path, monkeypatch, args) -> tuple[str, set]:
    """Run the CLI in ``tmp_path`` as working directory; return its output and what it created."""
    monkeypatch.chdir(tmp_path)
    before = {p.relative_to(tmp_path) for p in tmp_path.rglob("*")}
    r = runner.invoke(app, args)
    created = {p.relative_to(tmp_path) for p in tmp_path.rglob("*")} - before
    assert r.exit_code == 2, (r.exit_code, r.output)
    assert "Traceback" not in r.output, r.output
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert not created, created
    assert not (tmp_path / "runs").exists()
    return r.output, created


def _refused(tmp_path, monkeypatch, path: Path, key: str, extra=(), allowed: str | None = None) -> None:
    """``run`` and ``validate`` of ``path`` both refuse it, naming the file and ``key``."""
    for cmd in ("run", "validate"):
        out, _ = _invoke(tmp_path, monkeypatch, [cmd, str(path), *extra])
        assert str(path) in out, out
        assert key in out, (key, out)
        if allowed is not None:
            assert allowed in out, (allowed, out)


def test_the_base_scenes_are_valid(tmp_path, monkeypatch):
    """Every case below differs from one of these by one mistake."""
    monkeypatch.chdir(tmp_path)
    for data in BASES.values():
        p = _write_scene(tmp_path, data)
        r = runner.invoke(app, ["validate", str(p)])
        assert r.exit_code == 0, r.output


@pytest.mark.parametrize("scene, edit, key", _generated_cases())
def test_wrong_type_non_finite_and_unknown_keys(tmp_path, monkeypatch, scene, edit, key):
    data = _scene(scene)
    _, path, value = edit
    _set(data, path, value)
    _refused(tmp_path, monkeypatch, _write_scene(tmp_path, data), key)


@pytest.mark.parametrize("scene, path, key", MISSING, ids=[_dotted(m[1]) for m in MISSING])
def test_missing_keys(tmp_path, monkeypatch, scene, path, key):
    data = _scene(scene)
    _delete(data, path)
    _refused(tmp_path, monkeypatch, _write_scene(tmp_path, data), key)


@pytest.mark.parametrize("scene, path, value, key, allowed", OUT_OF_RANGE,
                         ids=[f"{_dotted(c[1])}={c[2]!r}"[:60] for c in OUT_OF_RANGE])
def test_out_of_range_values(tmp_path, monkeypatch, scene, path, value, key, allowed):
    data = _scene(scene)
    _set(data, path, value)
    _refused(tmp_path, monkeypatch, _write_scene(tmp_path, data), key, allowed=allowed)


@pytest.mark.parametrize("scene, edit, key", CROSS_TABLE, ids=[c[2] for c in CROSS_TABLE])
def test_cross_table_mistakes(tmp_path, monkeypatch, scene, edit, key):
    data = _scene(scene)
    edit(data)
    _refused(tmp_path, monkeypatch, _write_scene(tmp_path, data), key)


# --------------------------------------------------------------------------- files
PNG = b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(64)
HDF5 = b"\x89HDF\r\n\x1a\n" + bytes(512)


@pytest.mark.parametrize("csv, expect", [
    (None, "cannot read"),
    ("time,p\n0,0\n1e-6,1e6,3\n", "line 3"),
    ("0,0\n1e-6,abc\n", "line 2"),
    ("# nothing\n", "no rows of numbers"),
    ("0,0\n0,1e6\n", "increase strictly"),
], ids=["missing", "three-numbers", "not-a-number", "no-rows", "repeated-time"])
def test_bad_table_files(tmp_path, monkeypatch, csv, expect):
    """A side table's CSV file that is missing or malformed is refused, naming the key, the file
    and the line."""
    data = _scene("2d")
    data["bodies"]["slab"]["sides"]["left"]["pressure"] = {"file": "pulse.csv"}
    if csv is not None:
        (tmp_path / "pulse.csv").write_text(csv)
    path = _write_scene(tmp_path, data)
    _refused(tmp_path, monkeypatch, path, "bodies.slab.sides.left.pressure.file", allowed=expect)


def test_a_table_file_is_read_into_the_scenario(tmp_path, monkeypatch):
    """A good CSV table is read relative to the scenario file, header and comments skipped."""
    from simcontact.scenario import load_scenario

    data = _scene("2d")
    data["bodies"]["slab"]["sides"]["right"]["traction"] = {"file": "t.csv"}
    (tmp_path / "t.csv").write_text("# a pulse\ntime,tx,ty\n0,0,0\n1e-6,2e5,-1e5\n")
    s = load_scenario(_write_scene(tmp_path, data))
    table = s.bodies["slab"].sides["right"].traction
    assert table.times == [0.0, 1e-6] and table.values == [(0.0, 0.0), (2e5, -1e5)] and table.file is None


@pytest.mark.parametrize("content, expect", [
    (None, "no such file"),
    ("dir", "is a directory"),
    (b"", "empty"),
    (b"# only a comment\n\n   \n", "empty"),
    (PNG, "not a text file"),
    (HDF5, "not a text file"),
    ("end_time = 1e-5\nname = \"caf\u00e9\"\n".encode("latin-1"), "not UTF-8"),
    (b"end_time = 1e-5\x00\n", "NUL"),
    (b"end_time = 1e-5\n[materials.steel\ndensity = 1\n", "line 2"),
    (b"end_time = \n", "line 1"),
    (b"end_time = 1e-5\nend_time = 2e-5\n", "line 2"),
    (b"name = \"unterminated\nend_time = 1e-5\n", "line 1"),
    (b"end_time = 1e-5 2e-5\n", "line 1"),
], ids=["missing", "directory", "empty", "comments-only", "png", "hdf5", "latin-1", "nul", "unclosed-table",
        "no-value", "duplicate-key", "unterminated-string", "two-values"])
def test_unreadable_files(tmp_path, monkeypatch, content, expect):
    path = tmp_path / "scene.toml"
    if content == "dir":
        path.mkdir()
    elif content is not None:
        path.write_bytes(content)
    _refused(tmp_path, monkeypatch, path, expect)


@pytest.mark.parametrize("mesh, expect", [
    (None, "bodies.disk.shape.path: cannot read 'grid.msh': no such file"),
    ("garbage", "bodies.disk.shape.path: cannot read 'grid.msh' as a gmsh mesh"),
    ("triangles", "bodies.disk.shape.path: 'grid.msh' holds 3-node triangles; allowed: 4-node quadrilaterals"),
    ("folded", "bodies.disk.shape: cell (i=4, j=2) near (0.01, 0.0085) m is folded or inverted"),
], ids=["missing", "garbage", "triangles", "folded"])
def test_bad_gmsh_meshes(tmp_path, monkeypatch, mesh, expect):
    """A mapped body's gmsh mesh that is missing, not a mesh, not of quadrilaterals, or has a
    folded cell (a node moved past the row above it) is refused, naming the key and the place."""
    from ..geometry.test_gmsh_grids import RECTANGLE, write_transfinite_mesh

    path = tmp_path / "grid.msh"
    if mesh == "garbage":
        path.write_text("not a mesh\n")
    elif mesh == "triangles":
        write_transfinite_mesh(path, RECTANGLE, (8, 4), recombine=False)
    elif mesh == "folded":
        write_transfinite_mesh(path, RECTANGLE, (8, 4), move=((0.01, 0.005), (0.01, 0.0085)))
    data = _scene("mapped")
    data["bodies"]["disk"]["shape"] = {"kind": "file", "path": "grid.msh"}
    data["bodies"]["disk"].pop("cells")
    _refused(tmp_path, monkeypatch, _write_scene(tmp_path, data), expect)


# --------------------------------------------------------------------------- --set
@pytest.mark.parametrize("override, expect", [
    ("solver.cfl", "no '=' found"),
    ("solver..cfl=0.5", "empty key part"),
    ("=0.5", "empty key part"),
    ("solver.cfl=", "no value"),
    ("solver.cfll=0.5", "solver.cfll: unknown key (did you mean 'cfl'?)"),
    ("bodies.ghost.cells=3", "bodies.ghost is not defined in the file; defined bodies: layer"),
    ("materials.copper.density=8960", "materials.copper is not defined in the file; defined materials: steel"),
    ("dies.anvil.position=0.02", "dies.anvil is not defined"),
    ("contacts.other.friction=0.5", "contacts.other is not defined"),
    ("solver.cfl=[1,", "is not a TOML value"),
    ("bodies.layer.cells=1e", "is not a TOML value"),
    ("bodies.layer.initial_velocity=[1.0, ", "is not a TOML value"),
    ("bodies.layer.cells=\"200\"", "bodies.layer.cells: expected an integer"),
    ("solver.cfl=true", "solver.cfl: expected a number"),
    ("contacts.impact.friction=inf", "contacts.impact.friction: expected a finite number"),
    ("end_time.value=1", "end_time is a value, not a table"),
    ("bodies.layer.kind=slab", "bodies.layer.kind"),
])
def test_set_mistakes(tmp_path, monkeypatch, override, expect):
    path = _write_scene(tmp_path, _scene("1d"))
    _refused(tmp_path, monkeypatch, path, expect, extra=["--set", override])


@pytest.mark.parametrize("key, expect", [
    ("output.colour", "--unset 'output.colour': the file does not set output.colour (keys set at output: "
                      "every_steps"),
    ("solver.order", "the file does not set solver.order"),
    ("output..every_steps", "empty key part"),
    ("end_time.value", "end_time is not a table of the file"),
    ("end_time", "end_time: required key is missing"),  # removed, and the scenario needs it
])
def test_unset_mistakes(tmp_path, monkeypatch, key, expect):
    path = _write_scene(tmp_path, _scene("1d"))
    _refused(tmp_path, monkeypatch, path, expect, extra=["--unset", key])


# --------------------------------------------------------------------------- output paths
def test_out_in_a_directory_that_does_not_exist(tmp_path, monkeypatch):
    path = _write_scene(tmp_path, _scene("1d"))
    out, _ = _invoke(tmp_path, monkeypatch, ["run", str(path), "--out", "results/x.h5", "--quiet"])
    assert "--out 'results/x.h5'" in out and "does not exist" in out and str(path) in out


def test_output_path_key_in_a_directory_that_does_not_exist(tmp_path, monkeypatch):
    data = _scene("1d")
    data["output"]["path"] = "results/x.h5"
    path = _write_scene(tmp_path, data)
    out, _ = _invoke(tmp_path, monkeypatch, ["run", str(path), "--quiet"])
    assert "output.path 'results/x.h5'" in out and "does not exist" in out


def test_out_is_a_directory(tmp_path, monkeypatch):
    path = _write_scene(tmp_path, _scene("1d"))
    (tmp_path / "results").mkdir()
    out, _ = _invoke(tmp_path, monkeypatch, ["run", str(path), "--out", "results", "--quiet"])
    assert "--out 'results' is a directory" in out and "results/base1d.h5" in out


def test_out_exists_without_overwrite(tmp_path, monkeypatch):
    path = _write_scene(tmp_path, _scene("1d"))
    (tmp_path / "x.h5").write_bytes(b"keep me")
    out, _ = _invoke(tmp_path, monkeypatch, ["run", str(path), "--out", "x.h5", "--quiet"])
    assert "--out 'x.h5'" in out and "already exists" in out and "--overwrite" in out
    assert (tmp_path / "x.h5").read_bytes() == b"keep me"


def test_default_output_exists_without_overwrite(tmp_path, monkeypatch):
    path = _write_scene(tmp_path, _scene("1d"))
    (tmp_path / "runs").mkdir()
    (tmp_path / "runs" / "base1d.h5").write_bytes(b"keep me")
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, ["run", str(path), "--quiet"])
    assert r.exit_code == 2 and "Traceback" not in r.output
    assert "runs/base1d.h5" in r.output and "already exists" in r.output
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == ["base1d.h5"]


def test_out_under_a_file(tmp_path, monkeypatch):
    path = _write_scene(tmp_path, _scene("1d"))
    (tmp_path / "notes").write_text("")
    out, _ = _invoke(tmp_path, monkeypatch, ["run", str(path), "--out", "notes/x.h5", "--quiet"])
    assert "--out 'notes/x.h5'" in out and "is a file, not a directory" in out


def test_out_unwritable(tmp_path, monkeypatch):
    """/proc takes no new files, even from root (chmod would not stop root)."""
    path = _write_scene(tmp_path, _scene("1d"))
    out, _ = _invoke(tmp_path, monkeypatch, ["run", str(path), "--out", "/proc/simcontact-test.h5", "--quiet"])
    assert "--out '/proc/simcontact-test.h5'" in out and "cannot write" in out
    assert not Path("/proc/simcontact-test.h5").exists()


def test_a_scene_larger_than_the_machine_is_refused_before_anything_is_created(tmp_path, monkeypatch):
    data = _scene("2d")
    data["bodies"]["block"]["cells"] = [100000, 100000]
    path = _write_scene(tmp_path, data)
    out, _ = _invoke(tmp_path, monkeypatch, ["run", str(path), "--quiet"])
    assert str(path) in out and "bodies.block has 100,000 x 100,000 cells" in out
    assert "this machine has" in out
    # validate accepts it (another machine may run it) and says that run refuses it here
    r = runner.invoke(app, ["validate", str(path)])
    assert r.exit_code == 0 and "warning: `simcontact run` refuses it on this machine" in r.output
    assert not (tmp_path / "runs").exists()


# --------------------------------------------------------------------------- real processes
@pytest.mark.parametrize("content, args, expect", [
    (PNG, [], "not a text file"),
    (tomli_w.dumps(BASE_1D).encode(), ["--set", "bodies.ghost.cells=3"], "bodies.ghost is not defined"),
    (tomli_w.dumps(dict(BASE_1D, name="../../escape")).encode(), [], "name: a scenario name is a plain file name"),
    (tomli_w.dumps(dict(BASE_1D, bodies={"layer": dict(BASE_1D["bodies"]["layer"], cells=10**12)})).encode(), [],
     "bodies.layer has 1,000,000,000,000 cells"),
], ids=["png", "unknown-body", "name-escape", "huge-grid"])
def test_no_traceback_reaches_stderr(tmp_path, content, args, expect):
    path = tmp_path / "scene.toml"
    path.write_bytes(content)
    p = subprocess.run([sys.executable, "-m", "simcontact", "run", str(path), *args, "--quiet"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout
    assert expect in p.stderr and str(path) in p.stderr
    assert sorted(q.name for q in tmp_path.iterdir()) == ["scene.toml"]


def test_a_file_name_that_is_no_plain_name_needs_a_name_key(tmp_path):
    """Without `name`, the run is named after the file: a file name that breaks the name rule
    (here a hidden '.x.toml', whose run file would be hidden) is refused, exit 2, naming it."""
    import shutil

    from typer.testing import CliRunner

    from simcontact.cli import app

    text = "\n".join(line for line in open("configs/layer_slip.toml").read().splitlines()
                     if not line.startswith("name"))
    bad = tmp_path / ".x.toml"
    bad.write_text(text)
    r = CliRunner().invoke(app, ["validate", str(bad)])
    assert r.exit_code == 2 and "'.x' is not a plain name" in r.output and "Traceback" not in r.output
    good = tmp_path / "x.toml"
    shutil.copy(bad, good)
    assert CliRunner().invoke(app, ["validate", str(good)]).exit_code == 0


def _table_scene(tmp_path: Path, csv: str | None) -> Path:
    """The 1D base scene whose die ``press`` reads its motion rows from ``press.csv``."""
    data = _scene("1d")
    data["dies"]["press"]["motion"]["table"] = {"file": "press.csv"}
    if csv is not None:
        (tmp_path / "press.csv").write_text(csv)
    return _write_scene(tmp_path, data)


@pytest.mark.parametrize("csv, allowed", [
    (None, "no such file"),
    ("time, vx, speed\n0, 0, 0\n1e-6, 1, 0\n", "allowed: time and columns"),
    ("time, vx\n0, 0\n", "vx and vy go together"),
    ("time, vx, vy\n0, 0, 0\n1e-6, fast, 0\n", "line 3: 'fast' is not a number"),
    ("time, vx, vy\n0, 0, 0\n1e-6, 1\n", "line 3: 2 values for 3 columns"),
    ("time, vx, vy\n0, 0, 0\n1e-6, inf, 0\n", "not finite"),
    ("# only a comment\n", "no header line"),
    ("time, vx, vy\n0, 0, 0\n5e-7, 1, 0\n", "reaching end_time"),
    ("time, x, y\n0, 1e-6, 0\n1e-6, 0, 0\n", "[0, 0]"),
])
def test_bad_motion_csv_files(tmp_path, monkeypatch, csv, allowed):
    """A motion table's CSV file: missing, a bad header, a bad number or row, rows the table
    refuses: refused naming the scenario file, the key and what is allowed."""
    path = _table_scene(tmp_path, csv)
    monkeypatch.chdir(tmp_path)
    # the CSV was written before the check of what a refused run creates
    out, _ = _invoke(tmp_path, monkeypatch, ["validate", str(path)])
    assert str(path) in out and "dies.press.motion.table" in out and allowed in out, out
