"""Operations on a family's complex: sampling, morphing, projection and tugging.

Pure functions over a `SimplicialComplex` and its `ImageSpace`; no widget imports.
"""

from .imagespace import ImageSpace, refine_complex
from .morphing import MorphResult, morph
from .projection import ProjectionResult, project, project_point_to_simplex, project_simplices
from .sampling import sample
from .tugging import TugResult, tug, tug_state

__all__ = [
    "ImageSpace",
    "refine_complex",
    "sample",
    "morph",
    "MorphResult",
    "project",
    "project_point_to_simplex",
    "project_simplices",
    "ProjectionResult",
    "tug",
    "tug_state",
    "TugResult",
]
