"""``simcontact schema [--out FILE]``: the JSON Schema of the scenario format.

Generated from the pydantic models (``Scenario.model_json_schema()``), so it cannot disagree
with what ``simcontact validate`` accepts key by key (the cross-table checks — a contact naming
an existing body, a die not overlapping it — are beyond a schema). Each field's unit, kept
in the models as ``unit``, is also appended to its ``description`` so that an editor shows it.

A copy lives in the package as ``simcontact/scenario/simcontact.schema.json`` (a test keeps it
equal to the generated one); a TOML file opts in with the taplo / Even Better TOML directive
on its first line, e.g. in ``configs/``::

    #:schema ../simcontact/scenario/simcontact.schema.json
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

__all__ = ["SCHEMA_FILE", "directive_for", "scenario_schema", "schema_text"]

#: The committed copy of the schema, beside the models.
SCHEMA_FILE = Path(__file__).resolve().parents[1] / "scenario" / "simcontact.schema.json"

DIALECT = "https://json-schema.org/draft/2020-12/schema"
TITLE = "simcontact scenario"
DESCRIPTION = (
    "A simcontact scenario (TOML): named [materials.*], [bodies.*] (a 1D layer or 2D blocks), "
    "[dies.*] (rigid, optionally moving), [contacts.*] (a body side against a die, with its Coulomb "
    "friction), [solver], [output] and the top-level end_time. SI units throughout. Unknown keys "
    "are errors. `simcontact validate FILE` also checks what a schema cannot (names that refer to "
    "other tables, dies overlapping bodies); `simcontact keys` lists every key.")


def _add_units(node: Any) -> None:
    if isinstance(node, dict):
        unit = node.get("unit")
        if isinstance(unit, str) and unit and isinstance(node.get("description"), str):
            if not node["description"].endswith(f"[{unit}]"):
                node["description"] = f"{node['description']} [{unit}]"
        for value in node.values():
            _add_units(value)
    elif isinstance(node, list):
        for value in node:
            _add_units(value)


def scenario_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a scenario file, after TOML parsing."""
    from ..scenario.models import Scenario

    body = Scenario.model_json_schema()
    _add_units(body)
    body.pop("title", None)
    body.pop("description", None)
    return {"$schema": DIALECT, "title": TITLE, "description": DESCRIPTION, **body}


def schema_text() -> str:
    """The schema as the committed file holds it (2-space JSON, final newline)."""
    return json.dumps(scenario_schema(), indent=2, ensure_ascii=False) + "\n"


def directive_for(toml_path: str | os.PathLike[str] | None) -> str:
    """The ``#:schema`` first line for a TOML file at ``toml_path`` (relative to the file's
    directory; relative to the working directory when ``toml_path`` is None)."""
    base = Path(toml_path).resolve().parent if toml_path is not None else Path.cwd()
    rel = os.path.relpath(SCHEMA_FILE, base)
    return f"#:schema {Path(rel).as_posix()}"
