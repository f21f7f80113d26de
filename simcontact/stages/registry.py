"""The registry of stage kinds: one place that knows every kind of stage a plan can hold.

Each kind declares its ``name`` (the plan's key), its ``title`` (the plan's text), when a scenario
needs it and why (``needs(scenario) -> [(target, reason), ...]``, the plan's reasons), how it is
built (``build(builder, entry) -> object``) and which output fields it writes. Every stage module
registers its own kinds with :func:`stage_kind`; :data:`KIND_MODULES` lists those modules, so a
new kind touches its own module and that list only (``docs/adding-a-stage.md``).

:func:`simcontact.plan.build_plan` asks every kind what the scenario needs;
:class:`simcontact.simulation.Simulation` calls the builder of each entry of the plan.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .targets import Target

if TYPE_CHECKING:
    from ..plan import PlanEntry
    from ..scenario.models import Scenario

#: the modules that register stage kinds, imported on the first look-up of the registry
KIND_MODULES = ("elastic", "march", "mapped", "boundaries", "die_contact", "body_contact", "friction", "plastic",
                "die_dynamics", "finite", "axisymmetric")

#: where a kind's entries sit in the plan: the bodies (each body's interior update, then its
#: sides), then the contacts (each contact, then its laws), then the dies with mass, then the
#: cell stages (by kind)
SECTIONS = ("body", "contact", "die", "cell")


@dataclass(frozen=True)
class Field:
    """An output field a stage writes: name, units, long name, dtype and how to read it from the
    field's source (the body for body fields, the contact stage for contact-point fields)."""

    name: str
    units: str
    long_name: str
    read: Callable[[Any], Any]
    dtype: str = "f8"
    flags: tuple[str, ...] = ()  # a categorical field: the meaning (one word) of 0, 1, ...
    dims: tuple[str, ...] | None = None  # its own axes (a moving grid's nodes); None: the body's cells


@dataclass(frozen=True)
class StageKind:
    """One kind of stage. ``rank`` orders kinds within their section (lower first); ``absorbs``
    names the kinds a fused kind carries out on its own target (they become its entry's parts)."""

    name: str
    title: str
    section: str
    rank: int
    needs: Callable[[Scenario], Iterable[tuple[Target, str]]]
    build: Callable[[Any, PlanEntry], Any]
    fields: tuple[Field, ...] = ()
    absorbs: tuple[str, ...] = ()


_KINDS: dict[str, StageKind] = {}
_loaded = False


def register(kind: StageKind) -> StageKind:
    """Add ``kind`` to the registry; a second kind of the same name is refused."""
    if kind.section not in SECTIONS:
        raise ValueError(f"stage kind {kind.name!r}: section {kind.section!r} is not one of {SECTIONS}")
    if kind.name in _KINDS and _KINDS[kind.name] != kind:
        raise ValueError(f"stage kind {kind.name!r} is registered twice")
    _KINDS[kind.name] = kind
    return kind


def unregister(name: str) -> None:
    """Remove a kind (for tests that register a kind of their own)."""
    _KINDS.pop(name, None)


def stage_kind(name: str, title: str, section: str, rank: int, fields: tuple[Field, ...] = (),
               absorbs: tuple[str, ...] = ()):
    """Class decorator: register the class as the kind ``name``. The class supplies
    ``needs(scenario)`` and ``build(builder, entry)`` as static or class methods; the decorator
    sets ``cls.stage = name`` and ``cls.kind`` (the :class:`StageKind`)."""

    def deco(cls):
        cls.stage = name
        cls.kind = register(StageKind(name, title, section, rank, cls.needs, cls.build, fields, absorbs))
        return cls

    return deco


def _load() -> None:
    global _loaded
    if not _loaded:
        _loaded = True
        for module in KIND_MODULES:
            importlib.import_module(f"{__package__}.{module}")


def kinds() -> list[StageKind]:
    """Every registered kind, in plan order (section, then rank, then name)."""
    _load()
    return sorted(_KINDS.values(), key=lambda k: (SECTIONS.index(k.section), k.rank, k.name))


def kind(name: str) -> StageKind:
    """The kind called ``name``."""
    _load()
    try:
        return _KINDS[name]
    except KeyError:
        raise KeyError(f"no stage kind {name!r}; registered: {', '.join(sorted(_KINDS))}") from None
