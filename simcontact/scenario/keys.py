"""The table of every scenario key (unit, default, meaning), generated from the models.

``simcontact keys`` prints it; the README embeds it and a test checks they agree.
"""

from __future__ import annotations

import types
import typing

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from .models import Scenario


def _members(tp) -> list[type[BaseModel]]:
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is typing.Annotated:
        return _members(args[0])
    if origin is typing.Union or origin is types.UnionType:
        return [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return [tp]
    return []


def _type_name(tp) -> str:
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is typing.Annotated:
        return _type_name(args[0])
    if origin is typing.Literal:
        return " \\| ".join(repr(a).replace("'", '"') for a in args)
    if origin is typing.Union or origin is types.UnionType:
        return " \\| ".join(_type_name(a) for a in args if a is not type(None))
    if origin is tuple:
        return "[" + ", ".join(_type_name(a) for a in args) + "]"
    if origin is list:
        return "list of " + _type_name(args[0])
    return getattr(tp, "__name__", str(tp))


def _rows(model: type[BaseModel], prefix: str, rows: list[tuple[str, str, str, str, str]]) -> None:
    for name, field in model.model_fields.items():
        key = f"{prefix}{name}"
        tp = field.annotation
        origin, args = typing.get_origin(tp), typing.get_args(tp)
        unit = (field.json_schema_extra or {}).get("unit", "") if isinstance(field.json_schema_extra, dict) else ""
        if origin is dict:
            placeholder = "<side>" if name == "sides" else f"<{name.rstrip('s')}>"
            for member in _members(args[1]):
                kind = member.model_fields.get("kind")
                label = f"{key}.{placeholder}"
                if kind is not None and kind.default is not PydanticUndefined:
                    rows.append((f"{label}.kind", f'"{kind.default}"', "", "—", member.__doc__.strip().splitlines()[0]))
                _rows(member, f"{label}.", rows)
            continue
        members = _members(tp)
        if members and origin is not typing.Union and not isinstance(tp, types.UnionType):
            _rows(members[0], f"{key}.", rows)
            continue
        if name == "kind":
            continue  # listed with its table above
        if field.is_required():
            default = "required"
        else:
            d = field.get_default(call_default_factory=True)
            default = "—" if d is None else (f'"{d}"' if isinstance(d, str) else str(list(d) if isinstance(d, tuple) else d))
            default = default.replace("True", "true").replace("False", "false")
        rows.append((key, _type_name(tp), unit, default, field.description or ""))


def key_rows() -> list[tuple[str, str, str, str, str]]:
    rows: list[tuple[str, str, str, str, str]] = []
    _rows(Scenario, "", rows)
    return rows


def key_table() -> str:
    lines = ["| key | type | unit | default | meaning |", "|---|---|---|---|---|"]
    for key, tp, unit, default, desc in key_rows():
        lines.append(f"| `{key}` | {tp} | {unit} | {default} | {desc.replace('|', '/')} |")
    return "\n".join(lines)
