"""Scenario format: pydantic models, TOML loading and consistency checks."""

from .loading import ScenarioError, load_scenario, to_toml, validate
from .models import Scenario

__all__ = ["Scenario", "ScenarioError", "load_scenario", "to_toml", "validate"]
