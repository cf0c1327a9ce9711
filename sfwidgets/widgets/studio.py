"""Studio: the carousel, the tug canvas and the complex view together, on one Family."""

from __future__ import annotations

import ipywidgets as widgets

from ._base import check_family, check_kwargs
from .carousel import ClassifyCarousel
from .complex_view import ComplexView
from .tug_canvas import TugCanvas


class Studio(widgets.GridBox):
    """Classify (top left), tug (top right) and the 3-D view of the complex (below), sharing ``family``.

    The parts are ``.carousel``, ``.canvas`` and ``.view``; a change made in one shows in the
    others at once because they all observe the same Family.
    """

    def __init__(self, family, cards: int = 4, canvas_size: int = 420, view_height: int = 480, **kwargs):
        check_kwargs("Studio", kwargs, ("family", "cards", "canvas_size", "view_height"))
        check_family("Studio", family)
        self._family = family
        self.carousel = ClassifyCarousel(family, cards=cards)
        self.canvas = TugCanvas(family, size=canvas_size)
        self.view = ComplexView(family, height=view_height)
        self.carousel.layout.grid_area = "carousel"
        self.canvas.layout.grid_area = "canvas"
        self.view.layout.grid_area = "view"
        layout = kwargs.pop("layout", None) or widgets.Layout(
            grid_template_columns="auto auto", grid_template_areas='"carousel canvas" "view view"',
            grid_gap="10px", align_items="flex-start")
        super().__init__(children=[self.carousel, self.canvas, self.view], layout=layout, **kwargs)

    @property
    def family(self):
        return self._family

    def close(self) -> None:
        for name in ("carousel", "canvas", "view"):
            part = getattr(self, name, None)
            if part is not None:
                part.close()
        super().close()
