"""Authoring: question order (Eq. 1 diffusion), reconstruction."""

from .diffusion import diffuse
from .questions import AuthoringState, SamplePointIndex
from .reconstruction import reconstruct
from ..geometry.subdivision import child_scheme, leaf_index, subdivision_level

__all__ = ["AuthoringState", "SamplePointIndex", "child_scheme", "diffuse", "leaf_index", "reconstruct",
           "subdivision_level"]
