"""simcontact: dynamic contact of deformable bodies with Coulomb friction."""

__version__ = "0.1.0"
