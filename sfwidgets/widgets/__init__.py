"""Jupyter widgets over one shared Family: classify, view the complex, tug, all together."""

from .carousel import ClassifyCarousel
from .complex_view import ComplexView
from .studio import Studio
from .tug_canvas import TugCanvas

__all__ = ["ClassifyCarousel", "ComplexView", "TugCanvas", "Studio"]
