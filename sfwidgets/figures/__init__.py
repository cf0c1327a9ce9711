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

from ..lazy import lazy_names

# name -> submodule; each loads on first use (PEP 562), so the 3-D widget's few view helpers
# (`views`) come without the figures' authoring and scipy imports.
_LAZY = {
    "complex_figure": "complexes",
    "diffusion_figure": "diffusion",
    "COLORS": "marks",
    "LEGEND_ROW": "marks",
    "MAX_RINGS": "simplex",
    "simplex_figure": "simplex",
    "side_by_side": "strips",
    "strip": "strips",
    "subdivision_figure": "subdivision",
    "DECIMALS": "svg",
    "SVGFigure": "svg",
    "rounded": "svg",
    "DEFAULT_VIEW": "views",
    "corner_positions": "views",
    "view_direction": "views",
}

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


# shown and referenced under the path they are imported from (reprs, docs, saved references)
__getattr__, __dir__ = lazy_names(
    __name__, {k: (f"{__name__}.{m}", k) for k, m in _LAZY.items()}, globals(), rehome=frozenset(__all__)
)
