"""Rigid-die geometry: signed distance, contact direction and die velocity at body points."""
