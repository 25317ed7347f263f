"""AnimalLift: one photo of a quadruped -> animation-ready rigged, textured, furred USD asset."""

__version__ = "0.1.0"
