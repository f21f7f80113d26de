"""Read a scenario TOML file, apply ``--set`` overrides, validate, and explain errors.

Every error names the file and either the TOML line/column or the dotted key, the value that
was given and what is allowed, so that a user can fix it without reading a traceback.
"""

from __future__ import annotations

import difflib
import tomllib
import types
import typing
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import BaseModel, ValidationError

from .checks import check_scene
from .models import Scenario


class ScenarioError(ValueError):
    """A scenario that cannot be run, with every problem found (one line each)."""

    def __init__(self, source: str, problems: list[str]):
        self.source = source
        self.problems = problems
        super().__init__(f"{source}: " + ("\n  " if len(problems) > 1 else "") + "\n  ".join(problems))


def parse_override(text: str) -> tuple[list[str], Any]:
    """Split ``dotted.key=value``; the value is read as a TOML value, else kept as a string."""
    if "=" not in text:
        raise ValueError(f"--set {text!r}: expected dotted.key=value")
    key, raw = text.split("=", 1)
    key, raw = key.strip(), raw.strip()
    if not key or any(not part for part in key.split(".")):
        raise ValueError(f"--set {text!r}: empty key part")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw  # bare words such as free or auto
    return key.split("."), value


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """Return a copy of the raw TOML table with each ``dotted.key=value`` set."""
    import copy

    data = copy.deepcopy(data)
    for text in overrides:
        path, value = parse_override(text)
        table = data
        for part in path[:-1]:
            nxt = table.setdefault(part, {})
            if not isinstance(nxt, dict):
                raise ValueError(f"--set {text!r}: {part!r} is a value, not a table")
            table = nxt
        table[path[-1]] = value
    return data


def _resolve(tp: Any, node: Any) -> Any:
    """Strip Annotated/Optional and pick the union member that the table's ``kind`` names."""
    while True:
        origin, args = typing.get_origin(tp), typing.get_args(tp)
        if origin is typing.Annotated:
            tp = args[0]
        elif origin is typing.Union or origin is types.UnionType:
            members = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
            kind = node.get("kind") if isinstance(node, dict) else None
            chosen = [m for m in members if "kind" in m.model_fields and m.model_fields["kind"].default == kind]
            if not chosen and len(members) == 1:
                chosen = members
            if not chosen:
                return None
            tp = chosen[0]
        else:
            return tp


def _parent_model(loc: tuple, data: dict) -> type[BaseModel] | None:
    """The model whose fields are the valid keys at the place ``loc`` points to."""
    tp: Any = Scenario
    node: Any = data
    for part in loc[:-1]:
        tp = _resolve(tp, node)
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            field = tp.model_fields.get(str(part))
            if field is None:
                return None
            tp = field.annotation
        elif typing.get_origin(tp) is dict:
            tp = typing.get_args(tp)[1]
        else:
            return None
        node = node.get(part) if isinstance(node, dict) else None
    tp = _resolve(tp, node)
    return tp if isinstance(tp, type) and issubclass(tp, BaseModel) else None


def _dotted(loc: tuple) -> str:
    return ".".join(str(p) for p in loc)


def _strip_union_tags(loc: tuple, data: dict) -> tuple:
    """Drop the type tags pydantic puts into locations ('layer', 'float', "literal['auto']")."""
    out = []
    node: Any = data
    for part in loc:
        if isinstance(node, dict):
            if part not in node and node.get("kind") == part:
                continue
            out.append(part)
            node = node.get(part)
        elif isinstance(node, list) and isinstance(part, int):
            out.append(part)
            node = node[part] if part < len(node) else None
        elif node is None:
            out.append(part)
        else:
            break  # below a scalar value only type tags follow
    return tuple(out)


def explain_validation_error(err: ValidationError, data: dict) -> list[str]:
    """One line per problem: dotted key, given value, and what is allowed."""
    lines = []
    for e in err.errors(include_url=False):
        loc = _strip_union_tags(tuple(e["loc"]), data)
        key = _dotted(loc) or "(top level)"
        kind = e["type"]
        msg = e["msg"].removeprefix("Value error, ")
        if kind == "extra_forbidden":
            model = _parent_model(loc, data)
            allowed = sorted(model.model_fields) if model is not None else []
            near = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else ""
            lines.append(f"{key}: unknown key{hint}; allowed here: {', '.join(allowed)}")
            continue
        if kind == "missing":
            lines.append(f"{key}: required key is missing")
            continue
        given = e.get("input")
        shown = "" if isinstance(given, dict) else f" (got {given!r})"
        lines.append(f"{key}: {msg}{shown}")
    return list(dict.fromkeys(lines))


def validate(data: dict, source: str) -> Scenario:
    """Validate a raw TOML table into a :class:`Scenario` and check the scene's consistency."""
    try:
        scenario = Scenario.model_validate(data)
    except ValidationError as err:
        raise ScenarioError(source, explain_validation_error(err, data)) from None
    if scenario.name is None:
        scenario = scenario.model_copy(update={"name": Path(source).stem})
    problems = check_scene(scenario)
    if problems:
        raise ScenarioError(source, problems)
    return scenario


def load_scenario(path: str | Path, overrides: list[str] | None = None) -> Scenario:
    """Read, override and validate the scenario in ``path``."""
    path = Path(path)
    source = str(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ScenarioError(source, [f"cannot read the file: {err.strerror or err}"]) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(source, [f"TOML syntax error: {err}"]) from None
    try:
        data = apply_overrides(data, overrides or [])
    except ValueError as err:
        raise ScenarioError(source, [str(err)]) from None
    return validate(data, source)


def to_toml(scenario: Scenario) -> str:
    """The resolved scenario (every default filled in) as TOML text."""
    data = scenario.model_dump(mode="json", exclude_none=True)
    return tomli_w.dumps(data)
