"""A static picture beside every widget output, for readers without a kernel.

A notebook saved with widgets shows them only where a widget manager runs with their state.
GitHub, nbconvert HTML without widget state, and nbval read the other entries of the output's
mime bundle instead, so each sfwidgets widget adds an ``image/svg+xml`` snapshot of what it
shows (the pending question, the complex as in the paper's Fig. 4, the current drawing) and a
``text/plain`` summary without memory addresses, so that stored outputs are reproducible.
JupyterLab and Notebook 7 still render the live widget: its mime type ranks first.
"""

from __future__ import annotations

import base64

from ._base import log

SNAPSHOT_PX = 300


def family_summary(family) -> str:
    """ "3 drawings, 60 answers, complex of 181 simplices" (a product: "2 parts, ..."): what a
    widget's model holds now."""
    n_answers = len(getattr(family, "answers", ()) or ())
    parts = getattr(family, "parts", None)
    if parts is not None and not hasattr(family, "n_d"):
        complexes = [getattr(p, "complex", None) for p in parts]
        built = (
            "not built yet"
            if any(c is None for c in complexes)
            else "complexes of " + " x ".join(str(len(c)) for c in complexes) + " simplices"
        )
        return f"{len(parts)} parts, {n_answers} answers, {built}"
    cx = getattr(family, "complex", None)
    built = "not built yet" if cx is None else f"complex of {len(cx)} simplices" + parts_note(cx)
    return f"{family.n_d} drawings, {n_answers} answers, {built}"


def parts_note(cx) -> str:
    """' in 2 parts and 2 stray points' for a legal region of several parts, else ''."""
    if cx is None or not len(cx) or not hasattr(cx, "part_sizes"):
        return ""
    dims = cx.part_sizes()[:, 1]
    regions, strays = int((dims > 0).sum()), int((dims == 0).sum())
    if regions <= 1 and not strays:
        return ""
    note = f" in {regions} part{'s' if regions != 1 else ''}"
    return note + (f" and {strays} stray point{'s' if strays != 1 else ''}" if strays else "")


def drawing_figure(drawing, caption: str = "", size: float = SNAPSHOT_PX):
    """One drawing as an SVGFigure (a strip of one)."""
    from ..figures import strip

    return strip([drawing], labels=[caption] if caption else None, cell=size)


def complex_snapshot(family, size: float = SNAPSHOT_PX):
    """The family's complex with its current point (3 or 4 drawings), else None."""
    from ..figures import complex_figure

    cx = getattr(family, "complex", None)
    if cx is None or len(cx) == 0 or cx.n_d not in (3, 4):
        return None
    marks = []
    current = getattr(family, "current", None)
    if current is not None and len(current) == cx.n_d:
        marks.append((current, "current"))
    return complex_figure(cx, size=size, marks=marks)


class StaticSnapshot:
    """Mixin for widgets: ``_snapshot()`` -> SVGFigure or None, ``_summary()`` -> str.

    Put it before the ipywidgets base class: ``class TugCanvas(StaticSnapshot, AnyWidget)``.
    """

    def _snapshot(self):
        return None

    def _summary(self) -> str:
        family = getattr(self, "family", None)
        return family_summary(family) if family is not None else ""

    def __repr__(self) -> str:
        summary = self._summary()
        return f"{type(self).__name__}({summary})"

    def _repr_mimebundle_(self, **kwargs):
        bundle = super()._repr_mimebundle_(**kwargs)
        data = bundle[0] if isinstance(bundle, tuple) else bundle  # (data, metadata) from some bases
        try:
            figure = self._snapshot()
        except Exception as exc:  # noqa: BLE001 - a picture for offline readers must never break the live widget
            log.warning("%s: no static snapshot (%s: %s)", type(self).__name__, type(exc).__name__, exc)
            figure = None
        if figure is not None:
            data["image/svg+xml"] = figure.svg
            data["image/png"] = base64.b64encode(figure._repr_png_()).decode(
                "ascii"
            )  # an untrusted notebook shows this
        return bundle
