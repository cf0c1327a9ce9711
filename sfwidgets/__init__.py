"""sfwidgets: Jupyter widgets for simplicial families of drawings.

Kovar & Gleicher, "Simplicial Families of Drawings" (UIST 2001). A few registered
example drawings become a *family*: the author answers yes/no questions about
generated in-between drawings, the legal region is stored as a simplicial complex,
and users sample, morph, project and tug drawings inside it.

The compute core (`Drawing`, `register`, `Family`, `SimplicialComplex`, `examples`) has
no widget dependency; the widgets (`ClassifyCarousel`, `ComplexView`, `TugCanvas`,
`Studio`) are imported on first use.
"""

from .geometry.drawing import Drawing
from .lazy import lazy_names as _lazy_names

__version__ = "0.1.0"

_LAZY = {
    "Family": ("sfwidgets.family", "Family"),
    "Question": ("sfwidgets.family", "Question"),
    "Projection": ("sfwidgets.family", "Projection"),
    "DegenerateSimplexWarning": ("sfwidgets.family", "DegenerateSimplexWarning"),
    "Scores": ("sfwidgets.scores", "Scores"),
    "SimplicialComplex": ("sfwidgets.complex", "SimplicialComplex"),
    "register": ("sfwidgets.geometry.registration", "register"),
    "RegistrationError": ("sfwidgets.geometry.registration", "RegistrationError"),
    "correspond": ("sfwidgets.geometry.correspondence", "correspond"),
    "Correspondence": ("sfwidgets.geometry.correspondence", "Correspondence"),
    "CorrespondenceError": ("sfwidgets.geometry.correspondence", "CorrespondenceError"),
    "ProposalError": ("sfwidgets.geometry.correspondence", "ProposalError"),
    "rendering_map": ("sfwidgets.geometry.rendering", "rendering_map"),
    "strip_svg": ("sfwidgets.geometry.svg_write", "strip_svg"),
    "read_svg": ("sfwidgets.geometry.svg_read", "read_svg"),
    "SVGError": ("sfwidgets.geometry.svg_read", "SVGError"),
    "FamilyFileError": ("sfwidgets.persistence", "FamilyFileError"),
    "FamilyLockedError": ("sfwidgets.journal", "FamilyLockedError"),
    "JournalError": ("sfwidgets.journal", "JournalError"),
    "ArgumentError": ("sfwidgets.checks", "ArgumentError"),
    "ArgumentKeyError": ("sfwidgets.checks", "ArgumentKeyError"),
    "examples": ("sfwidgets.examples", None),
    "fonts": ("sfwidgets.fonts", None),
    "widgets": ("sfwidgets.widgets", None),
    "ClassifyCarousel": ("sfwidgets.widgets", "ClassifyCarousel"),
    "ComplexView": ("sfwidgets.widgets", "ComplexView"),
    "TugCanvas": ("sfwidgets.widgets", "TugCanvas"),
    "Studio": ("sfwidgets.widgets", "Studio"),
    "to_html": ("sfwidgets.widgets", "to_html"),
    "ImportPanel": ("sfwidgets.widgets", "ImportPanel"),
    "CorrespondenceEditor": ("sfwidgets.widgets", "CorrespondenceEditor"),
    "ImportSession": ("sfwidgets.importing", "ImportSession"),
    "UnionFamily": ("sfwidgets.composite", "UnionFamily"),
    "ProductFamily": ("sfwidgets.composite", "ProductFamily"),
}

__all__ = ["Drawing", *_LAZY]


__getattr__, _ = _lazy_names(__name__, _LAZY, globals())


def __dir__():
    return sorted(__all__)
