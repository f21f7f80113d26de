"""Output names of a sweep: deterministic, distinct for distinct values, safe in a path."""

import re

import pytest

from simcontact.scenario.loading import parse_override
from simcontact.sweep.naming import run_filename, run_stem, value_token

SAFE_NAME = re.compile(r"[A-Za-z0-9._+,=~\-]+\.h5")


def test_example_name():
    assert run_filename("layer_stick", {"contacts.impact.friction": 0.25}) == \
        "layer_stick__contacts.impact.friction=0.25.h5"


def test_deterministic_and_independent_of_parameter_order():
    a = {"contacts.impact.friction": 0.25, "bodies.layer.cells": 20}
    b = {"bodies.layer.cells": 20, "contacts.impact.friction": 0.25}
    assert run_filename("s", a) == run_filename("s", dict(a)) == run_filename("s", b)
    assert run_filename("s", a) == "s__bodies.layer.cells=20__contacts.impact.friction=0.25.h5"


VALUES = [0, 1, -1, 0.0, -0.0, 0.25, 1e-05, 1e-5 * 3, 1e20, float("inf"), float("-inf"), float("nan"),
          True, False, "true", "1", "free", "auto", "a b", "a_b", "a__b", "a/b", "../x", "", "é",
          [10.0, 5.0], [10.0, 5.1], [10, 5], ["a", "b"], "[10.0, 5.0]", {"kind": "free"}, "x" * 300]


def test_distinct_values_give_distinct_tokens_and_names():
    tokens = [value_token(v) for v in VALUES]
    assert len(set(tokens)) == len(VALUES), tokens
    names = {run_filename("s", {"k": v}) for v in VALUES}
    assert len(names) == len(VALUES)
    # two keys: a token never swallows the separator of the next key
    pairs = {run_filename("s", {"a": x, "b": y}) for x in ("p", "p__b=q") for y in ("q", "r")}
    assert len(pairs) == 4


@pytest.mark.parametrize("value", VALUES)
def test_names_use_safe_characters_only(value):
    name = run_filename("my scenario/../x", {"bodies.my body.cells": value, "contacts.impact.friction": 0.5})
    assert SAFE_NAME.fullmatch(name), name
    assert "/" not in name and len(name.encode()) <= 255
    assert not name.startswith(".")


@pytest.mark.parametrize("value", [0, 0.25, 1e-05, 1e20, -3, True, "free", "auto"])
def test_plain_tokens_read_back_as_the_same_value(value):
    token = value_token(value)
    assert "~" not in token
    _, back = parse_override(f"k={token}")
    assert back == value and type(back) is type(value)


def test_other_values_are_hashed_readably():
    t = value_token([10.0, 5.0])
    assert t.startswith("_10.0,5.0_~") and re.fullmatch(r"[A-Za-z0-9._+,\-]+~[0-9a-f]{10}", t)
    assert value_token("true") != value_token(True)
    long = run_stem("s", {"k": "x" * 500})
    assert len(long) == 200 and long != run_stem("s", {"k": "x" * 501})
