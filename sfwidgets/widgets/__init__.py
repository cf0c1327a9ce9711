"""Jupyter widgets over one shared Family: classify, view the complex, tug, all together.

Each widget's module is imported on first use of its name (PEP 562), so ``import
sfwidgets.widgets`` stays cheap and a kernel that only tugs never loads plotly (ComplexView)
or the import session (ImportPanel, CorrespondenceEditor).
"""

from ..lazy import lazy_names

_LAZY = {
    "ClassifyCarousel": "carousel",
    "ComplexView": "complex_view",
    "CorrespondenceEditor": "correspondence",
    "to_html": "html_export",
    "ImportPanel": "importer",
    "Studio": "studio",
    "TugCanvas": "tug_canvas",
}

__all__ = ["ClassifyCarousel", "ComplexView", "TugCanvas", "Studio", "ImportPanel", "CorrespondenceEditor", "to_html"]


__getattr__, __dir__ = lazy_names(__name__, {k: (f"{__name__}.{m}", k) for k, m in _LAZY.items()}, globals())
