"""Studio: the carousel, the tug canvas and the complex view together, on one Family.

On a UnionFamily or ProductFamily the carousel and the 3-D view show one member (subset or
part) at a time and share one choice: switching either selector switches both, so the view
shows the complex of the member being authored. The tug canvas works on the whole drawing.
"""

from __future__ import annotations

import ipywidgets as widgets
import traitlets

from ._base import check_family, check_kwargs, is_composite
from .carousel import ClassifyCarousel
from .complex_view import ComplexView
from .html_export import to_html
from .snapshot import StaticSnapshot
from .tug_canvas import TugCanvas

#: the narrowest column of the studio's grid (pixels)
STUDIO_COLUMN = 400


class Studio(StaticSnapshot, widgets.GridBox):
    """Classify and tug (side by side when the page is wide enough, else stacked) and the 3-D
    view of the complex (below), sharing ``family``.

    The parts are ``.carousel``, ``.canvas`` and ``.view``; a change made in one shows in the
    others at once because they all observe the same Family.
    """

    def __init__(
        self,
        family,
        cards: int = 4,
        canvas_size: int = 420,
        view_height: int = 480,
        member: int | None = None,
        **kwargs,
    ):
        check_kwargs("Studio", kwargs, ("family", "cards", "canvas_size", "view_height", "member"))
        check_family("Studio", family)
        self._family = family
        self.carousel = ClassifyCarousel(family, cards=cards, member=member)
        self.canvas = TugCanvas(family, size=canvas_size)
        self.view = ComplexView(
            family, height=view_height, member=self.carousel.member if is_composite(family) else None
        )
        # composites: one member choice for the carousel and the view
        self._member_link = (
            traitlets.link((self.carousel, "member"), (self.view, "member")) if is_composite(family) else None
        )
        # the carousel and the canvas side by side when both get STUDIO_COLUMN px, else stacked
        # (flex wrap); the 3-D view below, as wide as the page. min_width 0 lets a part shrink
        # to the width it gets instead of pushing the page sideways.
        for part in (self.carousel, self.canvas):
            part.layout.flex = f"1 1 {STUDIO_COLUMN}px"
            part.layout.min_width = "0"
        self.view.layout.min_width = "0"
        self._top = widgets.Box(
            [self.carousel, self.canvas],
            layout=widgets.Layout(
                display="flex", flex_flow="row wrap", grid_gap="10px", align_items="flex-start", min_width="0"
            ),
        )
        layout = kwargs.pop("layout", None) or widgets.Layout(
            grid_template_columns="minmax(0, 1fr)", grid_gap="10px", width="100%"
        )
        super().__init__(children=[self._top, self.view], layout=layout, **kwargs)

    def _snapshot(self):
        from ..figures import side_by_side

        parts = [
            f for f in (self.carousel._snapshot(), self.canvas._snapshot(), self.view._snapshot()) if f is not None
        ]
        return side_by_side(parts) if parts else None

    def to_html(self, path=None, title: str = "sfwidgets studio") -> str:
        """The studio as one standalone HTML page (widget state embedded, no kernel or CDN needed);
        written to ``path`` if given. See :func:`sfwidgets.widgets.html_export.to_html`."""
        return to_html(self, path, title=title)

    @property
    def family(self):
        """The family (or union, or product) the studio shows."""
        return self._family

    @property
    def member(self) -> int | None:
        """Composites: the subset or part the carousel and the view show (None for a Family)."""
        return self.carousel.member if self._member_link is not None else None

    @member.setter
    def member(self, m: int) -> None:
        if self._member_link is None:
            raise ValueError(f"a {type(self._family).__name__} has no members to choose from")
        self.carousel.member = m

    def close(self) -> None:
        """Close the studio and its three widgets."""
        if getattr(self, "_member_link", None) is not None:
            self._member_link.unlink()
            self._member_link = None
        for name in ("carousel", "canvas", "view", "_top"):
            part = getattr(self, name, None)
            if part is not None:
                part.close()
        super().close()
