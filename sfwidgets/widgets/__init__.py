"""Jupyter widgets over one shared Family: classify, view the complex, tug, all together."""

from .carousel import ClassifyCarousel
from .complex_view import ComplexView
from .correspondence import CorrespondenceEditor
from .html_export import to_html
from .importer import ImportPanel
from .studio import Studio
from .tug_canvas import TugCanvas

__all__ = ["ClassifyCarousel", "ComplexView", "TugCanvas", "Studio", "ImportPanel", "CorrespondenceEditor", "to_html"]
