"""The plan holds exactly the stages a scene calls for (the user's third demand), built from the
registry of stage kinds, with typed targets; the simulation builds what the plan names."""

import tomllib
from pathlib import Path

import numpy as np
import pytest

from simcontact.output.layout import build_layout
from simcontact.plan import build_plan
from simcontact.scenario import load_scenario, validate
from simcontact.simulation import Simulation
from simcontact.stages import registry
from simcontact.stages.base import ContactStage, Stage
from simcontact.stages.die_contact import DieContact
from simcontact.stages.friction import CoulombFriction
from simcontact.stages.march import FirstOrderMarch
from simcontact.stages.plastic import PlasticCorrection
from simcontact.stages.registry import Field, stage_kind
from simcontact.stages.targets import BodyTarget, ContactTarget, DieTarget, PeriodicTarget, SideTarget

from ..conftest import STEEL, layer_data

CONFIGS = sorted(Path("configs").glob("*.toml"))
TARGET_TYPES = (BodyTarget, SideTarget, PeriodicTarget, ContactTarget, DieTarget)


def _plan(data):
    return build_plan(validate(data, "t.toml"))


def _sides_data():
    data = layer_data(friction=0.0)
    data["contacts"] = {}
    data["dies"] = {}
    data["bodies"]["layer"]["sides"] = {"left": {"kind": "traction", "traction": [-1e6, 0.0]},
                                        "right": {"kind": "velocity", "velocity": [0.0, 0.0]}}
    return data


def _all_plans():
    """The plans of every config (fused and not) and of the test scenes."""
    for path in CONFIGS:
        s = load_scenario(path)
        yield path.stem, build_plan(s)
        yield f"{path.stem} (fuse=False)", build_plan(s, fuse=False)
    yield "layer with sides", _plan(_sides_data())
    tables = _sides_data()
    tables["bodies"]["layer"]["sides"]["right"] = {
        "kind": "traction_table", "traction": {"times": [0.0, 1e-6], "values": [[0.0, 0.0], [1e6, 0.0]]}}
    yield "layer with a traction table", _plan(tables)
    yield "plastic layer", _plan(layer_data(friction=0.2, material=dict(STEEL, yield_stress=3e8)))
    yield "finite block", _plan(_finite_block())


def _finite_block() -> dict:
    """A block in the finite-deformation mode (its grid moves)."""
    return {"end_time": 1e-6, "materials": {"m": STEEL},
            "bodies": {"b": {"kind": "block", "material": "m", "width": 0.01, "height": 0.01, "cells": [4, 4]}},
            "solver": {"kinematics": "finite"}}


def test_finite_stages_only_in_finite_scenes():
    """The moving grid and the Jaumann rotation are planned for every body of a finite scene, with
    the block on the mapped grid's update, and for no body of a small-strain one (every config)."""
    plan = _plan(_finite_block())
    stages = plan.stages()
    assert "grid_motion" in stages and "jaumann_rotation" in stages and "mapped_elastic_update" in stages
    assert "first_order_march" not in stages and "elastic_update" not in stages
    assert "kinematics = 'finite'" in plan.to_text()
    for label, p in _all_plans():
        if label != "finite block":
            assert not {"grid_motion", "jaumann_rotation"} & set(p.stages()), label


def _entries(plan):
    return [e for entry in plan.entries for e in (entry, *entry.parts)]


def test_frictionless_elastic_plan_has_no_friction_or_plasticity():
    """A frictionless elastic scene's plan has no friction and no plasticity stage, and its
    simulation holds no such object: its die contact runs the projection-only kernel."""
    data = layer_data(friction=0.0)
    plan = _plan(data)
    assert "coulomb_friction" not in plan.stages()
    assert "plastic_correction" not in plan.stages()
    sim = Simulation(validate(data, "t.toml"), plan)
    contact = sim.contacts["impact"]
    assert isinstance(contact, DieContact) and contact.friction is None
    assert not any(isinstance(o, (PlasticCorrection, CoulombFriction)) for o in sim.objects.values())
    assert "plastic_work" not in {k for st in sim.stages for k in st.work}


def test_frictionless_elastic_2d_march_has_no_plastic_return():
    """The same in 2D at first order: the march is built without the plastic return, and
    the body's output has no plastic fields."""
    path = Path("configs/machining.toml")
    data = tomllib.loads(path.read_text())
    del data["materials"]["al6061"]["yield_stress"]
    data["contacts"]["tool"]["friction"] = 0.0
    data["bodies"]["specimen"]["cells"] = [40, 5]
    s = validate(data, str(path))
    sim = Simulation(s, build_plan(s))
    march = sim.sweeps[0]
    assert isinstance(march, FirstOrderMarch) and march.yield_stress is None and march.work == {}
    assert sim.contacts["tool"].friction is None
    assert not any(isinstance(o, (PlasticCorrection, CoulombFriction)) for o in sim.objects.values())
    assert "eps_p" not in sim.body_fields("specimen")


def test_friction_adds_exactly_the_friction_stage():
    base = _plan(layer_data(friction=0.0)).stages()
    with_f = _plan(layer_data(friction=0.2)).stages()
    assert sorted(with_f) == sorted(base + ["coulomb_friction"])


def test_friction_entry_is_the_law_the_contact_is_built_with():
    """The Coulomb friction entry builds a friction law object, and the contact holds that object."""
    data = layer_data(friction=0.2)
    sim = Simulation(validate(data, "t.toml"), _plan(data))
    law = sim.objects[("coulomb_friction", ContactTarget("impact"))]
    assert isinstance(law, CoulombFriction) and law.coefficient == 0.2
    assert sim.contacts["impact"].friction is law


def test_yield_stress_adds_exactly_the_plastic_stage():
    base = _plan(layer_data(friction=0.0)).stages()
    plastic = _plan(layer_data(friction=0.0, material=dict(STEEL, yield_stress=3e8))).stages()
    assert sorted(plastic) == sorted(base + ["plastic_correction"])


def test_every_entry_says_why():
    plan = _plan(layer_data(friction=0.2, material=dict(STEEL, yield_stress=3e8)))
    text = plan.to_text()
    assert "contacts.impact.friction = 0.2" in text
    assert "materials.m.yield_stress = 3e+08 Pa is set" in text
    assert "free by default" in text
    assert all(e.reason for e in plan.entries)


def test_side_conditions_become_their_stages():
    stages = _plan(_sides_data()).stages()
    assert "prescribed_traction" in stages and "prescribed_velocity" in stages
    assert "die_contact" not in stages


def test_registry_is_complete():
    """Every kind has a name, a title, a section, needs, a builder and declared output fields;
    and every kind appears in the plan of at least one config or test scene."""
    kinds = registry.kinds()
    assert len({k.name for k in kinds}) == len(kinds)
    for k in kinds:
        assert k.name and k.title and k.section in registry.SECTIONS, k
        assert callable(k.needs) and callable(k.build), k
        assert isinstance(k.fields, tuple) and all(isinstance(f, Field) and f.units and f.long_name
                                                   and callable(f.read) for f in k.fields), k
        assert all(a in {j.name for j in kinds} for a in k.absorbs), k
    seen = {name for _, plan in _all_plans() for name in plan.stages()}
    assert seen == {k.name for k in kinds}


def test_targets_are_typed_and_print_as_keys():
    """No plan target is a string: each is one of the typed targets, printed as the dotted key."""
    for label, plan in _all_plans():
        for e in _entries(plan):
            assert not isinstance(e.target, str) and isinstance(e.target, TARGET_TYPES), (label, e)
    assert str(SideTarget("b", "left")) == "bodies.b.sides.left"
    assert str(PeriodicTarget("b", "y")) == "bodies.b.sides.bottom+top"
    assert str(BodyTarget("b")) == "bodies.b" and str(ContactTarget("c")) == "contacts.c"
    assert str(DieTarget("d")) == "dies.d"
    machining = build_plan(load_scenario("configs/machining.toml"))
    assert "bodies.specimen.sides.right  bodies.specimen.sides.right.kind = 'velocity'" in machining.to_text()
    assert '"target": "contacts.tool"' in machining.to_json()


def test_first_order_2d_march_is_a_stage_of_its_own():
    """In 2D at first order each body's elastic update, displacement and plastic correction are
    the parts of one march entry and one object; without fusing they are three stages."""
    s = load_scenario("configs/striker.toml")
    plan = build_plan(s)
    marches = [e for e in plan.entries if e.stage == "first_order_march"]
    assert [e.target for e in marches] == [BodyTarget("striker"), BodyTarget("plate")]
    for e in marches:
        assert [p.stage for p in e.parts] == ["elastic_update", "displacement", "plastic_correction"]
        assert "yield_stress" in e.part("plastic_correction").reason
    assert not {"elastic_update", "displacement", "plastic_correction"} & {e.stage for e in plan.entries}
    sim = Simulation(s, plan)
    assert not sim.post and all(isinstance(sw, FirstOrderMarch) and sw.yield_stress for sw in sim.sweeps)
    unfused = build_plan(s, fuse=False)
    assert "first_order_march" not in unfused.stages()
    sim = Simulation(s, unfused)
    assert {type(st).__name__ for st in sim.post} == {"PlasticCorrection", "Displacement"}


def test_contact_stages_share_one_protocol():
    for path in ("configs/machining.toml", "configs/striker.toml"):
        s = load_scenario(path, ["bodies.specimen.cells=[40, 5]"] if "machining" in path else [])
        sim = Simulation(s, build_plan(s))
        for c in sim.contacts.values():
            assert isinstance(c, ContactStage)
            assert c.points.pressure.shape == (c.n_points,) and c.external_force.shape == (2,)


@pytest.fixture
def toy_kind():
    """A stage kind registered by the test alone: a probe counting the steps on every body."""

    @stage_kind("step_probe", "step probe", section="cell", rank=99,
                fields=(Field("probe_steps", "1", "steps the probe saw", lambda b: b.probe_steps),))
    class StepProbe(Stage):
        @staticmethod
        def needs(s):
            return [(BodyTarget(name), "the test asked for it") for name in s.bodies]

        @staticmethod
        def build(sim, entry):
            return StepProbe(entry.target, sim.bodies[entry.target.body])

        def __init__(self, target, body):
            super().__init__(target)
            self.body = body
            body.probe_steps = np.zeros_like(body.eps_p)

        def apply(self, t, dt):
            self.body.probe_steps += 1

    yield StepProbe
    registry.unregister("step_probe")


def test_a_new_kind_reaches_plan_simulation_and_output(toy_kind):
    """A kind registered here, without touching any other module, appears in the plan with its
    reason, is built and stepped by the simulation, and its field is in the output layout."""
    data = layer_data(friction=0.0)
    plan = _plan(data)
    assert plan.stages()[-1] == "step_probe"
    assert "step probe" in plan.to_text() and "the test asked for it" in plan.to_text()
    sim = Simulation(validate(data, "t.toml"), plan)
    assert isinstance(sim.post[-1], toy_kind)
    for _ in range(3):
        sim.advance(sim.dt_max)
    assert np.all(sim.body_fields("layer")["probe_steps"] == 3)
    body_group = next(g for g in build_layout(sim) if g.path == "bodies/layer")
    assert "probe_steps" in [v.name for v in body_group.variables]


def test_the_documented_example_kind_works():
    """The example in docs/adding-a-stage.md, registered as written, is planned, built, stepped and
    written: the page shows code that runs."""
    import re
    import sys
    import types

    text = Path("docs/adding-a-stage.md").read_text(encoding="utf-8")
    code = re.findall(r"```python\n(.*?)```", text, re.S)[0]
    module = types.ModuleType("simcontact.stages.peak_stress")
    module.__package__ = "simcontact.stages"
    sys.modules[module.__name__] = module
    try:
        exec(compile(code, "docs/adding-a-stage.md", "exec"), module.__dict__)
        s = load_scenario("configs/machining.toml", ["bodies.specimen.cells=[40, 5]"])
        plan = build_plan(s)
        assert plan.entries[-1].stage == "peak_stress" and "yield_stress is set" in plan.entries[-1].reason
        sim = Simulation(s, plan)
        # 15 us: the strip's leading corner has run ~0.7 mm onto the tool, so the contact loads it
        for _ in range(100):
            sim.advance(sim.dt_max)
        peak = sim.body_fields("specimen")["peak_stress"]
        assert peak.max() > 0 and np.all(peak >= 0)
        elastic = layer_data(friction=0.0)
        assert "peak_stress" not in _plan(elastic).stages()
    finally:
        registry.unregister("peak_stress")
        del sys.modules[module.__name__]


def test_a_die_with_mass_is_a_stage_only_where_the_scene_has_one():
    """dies.<die>.rigid_body adds the die-dynamics stage on that die (after the contacts, with
    its reason); a scene without one has no such entry and its history no die variables."""
    s = load_scenario("configs/piercing.toml")
    plan = build_plan(s)
    entry = [e for e in plan.entries if e.stage == "die_dynamics"]
    assert [e.target for e in entry] == [DieTarget("projectile")]
    assert "dies.projectile.rigid_body is set" in entry[0].reason and "contacts.nose" in entry[0].reason
    assert plan.entries[-1] is entry[0]
    for path in CONFIGS:
        if path.name == "piercing.toml":
            continue
        other = build_plan(load_scenario(path))
        assert not other.has("die_dynamics"), path
        names = {v.name for g in build_layout(Simulation(load_scenario(path), other)) if g.path == "history"
                 for v in g.variables}
        assert "momentum_x" not in names, path
def test_thinc_bvd_is_named_by_the_plan_and_built_only_when_asked():
    """THINC-BVD is said on the elastic update and on the die contact (the sub-cell release),
    and only then do their THINC-BVD and sub-cell kernels run: with solver.reconstruction =
    "mc_thinc_bvd", and with the default "auto" on a body against a rigid die (the plan says
    "auto" chose it); with "mc" the plan names neither and the MC sweep and the cell-mean
    contact run."""
    from simcontact.contact.die_subcell import die_subcell_coulomb
    from simcontact.stages.elastic import ElasticUpdate

    cases = ((layer_data(solver={"order": 2, "reconstruction": "mc_thinc_bvd"}), True, False),
             (layer_data(solver={"order": 2}), True, True),
             (layer_data(solver={"order": 2, "reconstruction": "mc"}), False, False))
    for data, on, auto in cases:
        plan = _plan(data)
        reasons = {e.stage: e.reason for e in plan.entries}
        assert ("MUSCL(MC)-THINC-BVD on the P waves" in reasons["elastic_update"]) is on
        assert ('reconstruction = "auto"' in reasons["elastic_update"]) is auto
        assert ("sub-cell release" in reasons["die_contact"]) is on
        s = validate(data, "t.toml")
        sim = Simulation(s, plan)
        elastic = next(st for st in sim.stages if isinstance(st, ElasticUpdate))
        contact = next(st for st in sim.stages if isinstance(st, DieContact))
        assert elastic.bvd is on
        assert (contact._kernel is die_subcell_coulomb) is on


def test_auto_reconstruction_takes_thinc_bvd_only_on_bodies_against_a_rigid_die():
    """solver.reconstruction = "auto" (the default): THINC-BVD on a block against a die in the
    split order-2 MC scheme; MC, with the reason in the plan, on a body that touches no die, in
    the unsplit scheme and with another limiter (THINC-BVD is built for none of these)."""
    from simcontact.stages.elastic import ElasticUpdate

    base = {"end_time": 1e-6, "materials": {"m": STEEL},
            "bodies": {"b": {"kind": "block", "material": "m", "width": 0.02, "height": 0.01, "cells": [8, 4],
                             "initial_velocity": [0.0, -1.0]},
                       "free": {"kind": "block", "material": "m", "width": 0.02, "height": 0.01, "cells": [8, 4],
                                "origin": [0.0, 0.02]}},
            "dies": {"floor": {"kind": "half_plane", "point": [0.0, 0.0], "normal": [0.0, 1.0]}},
            "contacts": {"c": {"body": "b", "side": "bottom", "die": "floor"}}}
    cases = (({"order": 2}, {"b": True, "free": False}, "the body touches no rigid die"),
             ({"order": 2, "unsplit": True}, {"b": False, "free": False}, "not built for the unsplit scheme"),
             ({"order": 2, "limiter": "superbee"}, {"b": False, "free": False}, "not superbee"))
    for solver, on, why in cases:
        data = {**base, "solver": solver}
        plan = _plan(data)
        reasons = {e.target.body: e.reason for e in plan.entries if e.stage == "elastic_update"}
        sim = Simulation(validate(data, "t.toml"), plan)
        built = {st.target.body: st.bvd for st in sim.stages if isinstance(st, ElasticUpdate)}
        assert built == on, solver
        for body, bvd in on.items():
            assert ("MUSCL(MC)-THINC-BVD on the P waves" in reasons[body]) is bvd, (solver, reasons[body])
            assert 'reconstruction = "auto"' in reasons[body]
        assert any(why in r for r in reasons.values()), (solver, reasons)
