"""Jupyter widgets over one shared Family: classify, view the complex, tug, all together.

Each widget's module is imported on first use of its name (PEP 562), so ``import
sfwidgets.widgets`` stays cheap and a kernel that only tugs never loads plotly (ComplexView)
or the import session (ImportPanel, CorrespondenceEditor).
"""

from importlib import import_module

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


def __getattr__(name):
    try:
        module = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'sfwidgets.widgets' has no attribute {name!r}") from None
    value = getattr(import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
