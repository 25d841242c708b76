"""The constraint-model catalogue (paper §III): bases, interactions, models."""

from recognize.models.base_parts import Arc, Line, Plane
from recognize.models.catalogue import BASES, INTERACTIONS, MODEL_KEYS, ConstraintModel
from recognize.models.orientation_parts import FixedOrientation, RigidAxial, SlipAxis
from recognize.models.parts import BasePart, OrientationPart

__all__ = ["Arc", "Line", "Plane", "FixedOrientation", "RigidAxial", "SlipAxis",
           "ConstraintModel", "BasePart", "OrientationPart", "BASES", "INTERACTIONS", "MODEL_KEYS"]
