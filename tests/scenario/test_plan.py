"""The plan holds exactly the stages a scene calls for (the user's third demand)."""

from simcontact.plan import build_plan
from simcontact.scenario import validate
from simcontact.simulation import Simulation
from simcontact.stages.die_contact import DieContact

from ..conftest import STEEL, layer_data


def _plan(data):
    return build_plan(validate(data, "t.toml"))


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
    assert not sim.plastic


def test_friction_adds_exactly_the_friction_stage():
    base = _plan(layer_data(friction=0.0)).stages()
    with_f = _plan(layer_data(friction=0.2)).stages()
    assert sorted(with_f) == sorted(base + ["coulomb_friction"])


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
    data = layer_data(friction=0.0)
    data["contacts"] = {}
    data["dies"] = {}
    data["bodies"]["layer"]["sides"] = {"left": {"kind": "traction", "traction": [-1e6, 0.0]},
                                        "right": {"kind": "velocity", "velocity": [0.0, 0.0]}}
    stages = _plan(data).stages()
    assert "prescribed_traction" in stages and "prescribed_velocity" in stages
    assert "die_contact" not in stages
