"""Static SVG figures of the paper (Kovar & Gleicher, UIST 2001), for notebooks and documents.

Pure functions over a `Family` or a `SimplicialComplex`: numpy, shapely and the package's
SVG builder (`svg`: elements composed, never patched text), no plotting library and no
widget. Each returns an `SVGFigure`, which Jupyter shows through ``_repr_svg_``, so a figure
is stored in a notebook as a static output that reads on GitHub and in nbconvert HTML without
a kernel. Every coordinate is rounded (to
``DECIMALS`` places) and every choice is fixed, so the same input gives the same bytes.

- `simplex_figure`: the interpolation triangle of 3 drawings with the legal complex filled,
  the sample points and in-between drawings placed at their weights with arrows (Fig. 1).
- `subdivision_figure`: the hierarchical subdivision, level by level (Fig. 2).
- `diffusion_figure`: iterations of the Eq. 1 uncertainty values on one level (Fig. 3).
- `complex_figure`: a complex of 3 or 4 drawings in a fixed view, painter's order, tetrahedra
  blue, triangles green, edges red (Fig. 4).
- `strip`: drawings side by side with optional legality frames, handles and arrows (Fig. 6).
- `side_by_side`: several figures in one row (two views of a complex, a strip beside a view).

One module a job: `svg` (numbers, elements, canvas, `SVGFigure`), `views` (triangle,
tetrahedron, views, frames), `marks` (colours, legend, paths and marks), and one module per
figure: `simplex`, `subdivision`, `diffusion`, `complexes`, `strips`.
"""

from .complexes import complex_figure
from .diffusion import diffusion_figure
from .marks import COLORS, LEGEND_ROW  # noqa: F401 - importable from sfwidgets.figures, as before
from .simplex import MAX_RINGS, simplex_figure  # noqa: F401
from .strips import side_by_side, strip
from .subdivision import subdivision_figure
from .svg import DECIMALS, SVGFigure, rounded  # noqa: F401
from .views import DEFAULT_VIEW, corner_positions, view_direction  # noqa: F401 - the 3-D widget's

__all__ = [
    "SVGFigure",
    "simplex_figure",
    "subdivision_figure",
    "diffusion_figure",
    "complex_figure",
    "strip",
    "side_by_side",
    "rounded",
    "COLORS",
]

# Shown and referenced under the path they are imported from (reprs, docs, saved references).
for _name in __all__:
    _obj = globals()[_name]
    if callable(_obj):
        _obj.__module__ = __name__
del _name, _obj
