"""Authoring: question order (Eq. 1 diffusion), reconstruction."""

from ..geometry.subdivision import child_scheme, leaf_index, subdivision_level
from .diffusion import diffuse
from .questions import AuthoringState, SamplePointIndex
from .reconstruction import reconstruct

__all__ = [
    "AuthoringState",
    "SamplePointIndex",
    "child_scheme",
    "diffuse",
    "leaf_index",
    "reconstruct",
    "subdivision_level",
]
