"""Output file names of a sweep, built from the swept parameters.

A run of scenario ``NAME`` with swept keys ``k1 < k2 < ...`` (sorted) is written to::

    <out_dir>/NAME__k1=T1__k2=T2.h5          e.g. layer_stick__contacts.impact.friction=0.25.h5

where ``Ti`` is the value's *token*: the shortest TOML text that ``--set`` reads back as the same
value (``0.25``, ``0``, ``1e-05``, ``true``, ``free``) when it is made only of the characters
``A-Z a-z 0-9 . _ + - ,`` and holds no ``__``; any other value (a list, a quoted string with
spaces, ...) is written with those characters only, other runs of characters replaced by ``_``,
followed by ``~`` and 10 hex digits of the SHA-1 of its canonical TOML text
(``[10.0, 5.0]`` -> ``_10.0,5.0_~3f2a...``). The same for the key parts and the scenario name.

So a name is deterministic (it depends only on the scenario name and the values, not on the
order of ``--param`` options), distinct for distinct values (a clean token reads back to its
value; a hashed one holds ``~``, which no clean token does), and safe in a file name and a shell
word. A name longer than 200 characters is cut to 189 and ended with ``~`` + the hash of the
whole name.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from collections.abc import Mapping
from typing import Any

from ..scenario.loading import parse_override

SAFE = re.compile(r"[A-Za-z0-9._+,\-]+")
UNSAFE_RUN = re.compile(r"[^A-Za-z0-9._+,\-]+")
MAX_STEM = 200
HASH_CHARS = 10
SEPARATOR = "__"
SUFFIX = ".h5"


def canonical_toml(value: Any) -> str:
    """The value as one line of TOML text, deterministically (hashed for names, shown in tables):
    ``0.25``, ``"free"``, ``[10.0, 5.0]``, ``{kind = "free"}``."""
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, list):
        return "[" + ", ".join(canonical_toml(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(str(k), ensure_ascii=False)} = {canonical_toml(v)}"
                               for k, v in value.items()) + "}"
    text = _plain_text(value)
    return text if text is not None else str(value)  # dates and times


def _short_hash(text: str) -> str:
    return hashlib.sha1(text.encode("utf-8")).hexdigest()[:HASH_CHARS]


def _same(a: Any, b: Any) -> bool:
    """Equal in value and type, element by element (NaN equals NaN)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    return a == b


def _plain_text(value: Any) -> str | None:
    """The short TOML text of a scalar value, or None for tables and arrays."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)  # shortest round-trip form: 0.25, 1e-05, 1e+20 (all valid TOML)
    if isinstance(value, str):
        return value
    return None


def _clean(text: str) -> bool:
    return bool(SAFE.fullmatch(text)) and SEPARATOR not in text


def _sanitize(text: str) -> str:
    out = UNSAFE_RUN.sub("_", text)
    while SEPARATOR in out:
        out = out.replace(SEPARATOR, "_")
    return out


def value_token(value: Any) -> str:
    """The part of a file name that stands for ``value`` (see the module docstring)."""
    text = _plain_text(value)
    if text is not None and _clean(text):
        try:
            _, back = parse_override(f"k={text}")
        except ValueError:
            back = None
        if _same(back, value):
            return text
    readable = text if text is not None else canonical_toml(value).replace(", ", ",").replace('"', "")
    return f"{_sanitize(readable)}~{_short_hash(canonical_toml(value))}"


def safe_part(text: str) -> str:
    """A key or scenario name for a file name: itself when clean, else sanitized + ``~hash``."""
    if text and _clean(text):
        return text
    return f"{_sanitize(text)}~{_short_hash(text)}"


def run_stem(scenario_name: str, params: Mapping[str, Any]) -> str:
    """The file name without ``.h5`` of the run with these parsed parameter values."""
    parts = [safe_part(scenario_name)]
    parts += [f"{safe_part(key)}={value_token(params[key])}" for key in sorted(params)]
    stem = SEPARATOR.join(parts)
    if len(stem) > MAX_STEM:
        stem = f"{stem[:MAX_STEM - HASH_CHARS - 1]}~{_short_hash(stem)}"
    return stem


def run_filename(scenario_name: str, params: Mapping[str, Any]) -> str:
    """``run_stem(...) + ".h5"``."""
    return run_stem(scenario_name, params) + SUFFIX
