"""The SVG builder of the figures: numbers, elements, a canvas and the figure it makes.

Every element is written by `element` (attributes in the order given, values escaped, floats
rounded to ``DECIMALS`` places), a `Canvas` collects them and wraps them in one ``<svg>``,
and an `SVGFigure` keeps its elements, so that figures compose (`side_by_side` nests them)
without patching SVG text. The same input gives the same bytes.

A figure is shown as SVG and also given as PNG (rasterised by resvg): JupyterLab renders
``image/svg+xml`` only in a trusted notebook (SVG can hold scripts), a PNG in any notebook,
so a stored figure shows before its notebook is trusted.
"""

from __future__ import annotations

from collections.abc import Sequence
from xml.etree import ElementTree as ET

import defusedxml.ElementTree as DET
import numpy as np

from ..fileio import atomic_write
from ..geometry.drawing import Drawing
from ..geometry.svg_write import curve_elements, fitted_viewbox, svg_to_png

DECIMALS = 2
SVG_NS = "http://www.w3.org/2000/svg"


def num(v: float) -> str:
    """A number with at most DECIMALS places, trailing zeros dropped ("-0" is "0")."""
    s = f"{round(float(v), DECIMALS) + 0.0:.{DECIMALS}f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def coords(P: np.ndarray) -> np.ndarray:
    """(k, 2) points -> (k,) strings "x,y" with DECIMALS places, trailing zeros dropped."""
    P = np.round(np.asarray(P, dtype=np.float64), DECIMALS) + 0.0
    s = np.char.mod(f"%.{DECIMALS}f", P)
    s = np.char.rstrip(np.char.rstrip(s, "0"), ".")
    s = np.where(s == "-0", "0", s)
    return np.char.add(np.char.add(s[:, 0], ","), s[:, 1])


def points_text(P: np.ndarray) -> str:
    """A ``points`` attribute: "x,y x,y ..."."""
    return " ".join(coords(P).tolist())


def path_data(rings: Sequence[np.ndarray]) -> str:
    """A path's ``d`` of closed rings: "Mx,y Lx,y ... Z" per ring."""
    return " ".join("M" + " L".join(coords(r).tolist()) + " Z" for r in rings)


def segments_data(A: np.ndarray, B: np.ndarray) -> str:
    """A path's ``d`` of the segments A[i] -> B[i]: "Ma Lb" per segment."""
    return " ".join(f"M{a} L{b}" for a, b in zip(coords(A), coords(B)))


def escape(text) -> str:
    """Text or an attribute value with &, <, > and " escaped."""
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def attributes(attrs: dict) -> str:
    """`` a="v" b="w"``: names as SVG spells them (``stroke_width`` -> ``stroke-width``, ``cls`` ->
    ``class``), None values left out, floats rounded (`num`), the rest escaped."""
    out = []
    for key, value in attrs.items():
        if value is None:
            continue
        name = "class" if key == "cls" else key.replace("_", "-")
        out.append(f' {name}="{num(value) if isinstance(value, (float, np.floating)) else escape(value)}"')
    return "".join(out)


def element(tag: str, text=None, **attrs) -> str:
    """One SVG element: ``<tag a="v" .../>``, or ``<tag ...>text</tag>`` when text is given (escaped)."""
    return f"<{tag}{attributes(attrs)}" + ("/>" if text is None else f">{escape(text)}</{tag}>")


def container(tag: str, children: Sequence[str], **attrs) -> str:
    """An element holding other elements (a ``<g>``, a nested ``<svg>``), one child a line."""
    return f"<{tag}{attributes(attrs)}>\n" + "".join(child + "\n" for child in children) + f"</{tag}>"


def svg_open(width: float, height: float) -> str:
    """The opening tag of a figure of width x height px (its viewBox the same)."""
    return (
        f'<svg xmlns="{SVG_NS}" viewBox="0 0 {num(width)} {num(height)}" width="{num(width)}" height="{num(height)}">'
    )


class SVGFigure:
    """SVG text with a notebook representation (``_repr_svg_``) and a stable ``repr``.

    ``elements`` (when the figure was composed here) are the element strings inside the
    ``<svg>``, title first: `side_by_side` nests them in another figure.
    """

    def __init__(
        self,
        svg: str,
        width: float,
        height: float,
        title: str = "",
        info: dict | None = None,
        elements: Sequence[str] | None = None,
    ):
        self.svg = svg
        self.info = dict(info or {})  # what the figure counted (faces drawn, points, ...)
        self.width = width
        self.height = height
        self.title = title
        self.elements = None if elements is None else list(elements)

    @classmethod
    def compose(cls, open_tag: str, elements: Sequence[str], width: float, height: float, title: str = "") -> SVGFigure:
        """The figure of `elements` inside `open_tag`, with a ``<title>`` first when title is given."""
        inner = ([element("title", title)] if title else []) + list(elements)
        text = "\n".join([open_tag, *inner, "</svg>"]) + "\n"
        return cls(text, width, height, title, elements=inner)

    def inner_elements(self) -> list[str]:
        """The elements inside the figure's ``<svg>`` (parsed from the text for a figure made from text)."""
        if self.elements is not None:
            return list(self.elements)
        ET.register_namespace("", SVG_NS)
        root = DET.fromstring(self.svg)
        return [ET.tostring(child, encoding="unicode").strip() for child in root]

    def _repr_svg_(self) -> str:
        return self.svg

    def _repr_png_(self) -> bytes:
        return svg_to_png(self.svg)

    def __repr__(self) -> str:
        name = f" {self.title!r}" if self.title else ""
        return f"SVGFigure{name} ({num(self.width)} x {num(self.height)} px)"

    def save(self, path) -> None:
        """Write the SVG to a file, atomically (as `Drawing.save_svg` does)."""
        atomic_write(path, self.svg.encode("utf-8"), error=OSError)


class Canvas:
    """Collects SVG elements of a width x height px figure, then wraps them in one ``<svg>``."""

    def __init__(self, width: float, height: float):
        self.width, self.height = float(width), float(height)
        self.parts: list[str] = []

    def add(self, element_text: str) -> None:
        """Add an element as written (by `element`, or a drawing's curves)."""
        self.parts.append(element_text)

    def polygon(self, P, **attrs) -> None:
        self.add(element("polygon", points=points_text(P), **attrs))

    def polyline(self, P, **attrs) -> None:
        self.add(element("polyline", points=points_text(P), fill="none", **attrs))

    def line(self, a, b, **attrs) -> None:
        self.add(element("line", x1=num(a[0]), y1=num(a[1]), x2=num(b[0]), y2=num(b[1]), **attrs))

    def circles(self, P, r: float, **attrs) -> None:
        for x, y in np.round(np.asarray(P, dtype=np.float64).reshape(-1, 2), DECIMALS):
            self.add(element("circle", cx=num(x), cy=num(y), r=num(r), **attrs))

    def rect(self, x, y, w, h, **attrs) -> None:
        self.add(element("rect", x=num(x), y=num(y), width=num(w), height=num(h), **attrs))

    def text(self, x, y, text, size: float = 12, anchor: str = "middle", **attrs) -> None:
        self.add(
            element(
                "text",
                text,
                x=num(x),
                y=num(y),
                font_size=num(size),
                text_anchor=anchor,
                font_family="sans-serif",
                **attrs,
            )
        )

    def arrow(self, a, b, color: str, width: float = 1.2, head: float = 7.0, cls: str = "arrow") -> None:
        """A line from a to b with a filled arrowhead at b (no <marker>: ids clash between figures)."""
        a, b = np.asarray(a, float), np.asarray(b, float)
        v = b - a
        n = float(np.hypot(*v))
        if n < 1e-9:
            return
        u = v / n
        base = b - u * min(head, 0.6 * n)
        perp = np.array([-u[1], u[0]]) * head * 0.38
        self.line(a, base, stroke=color, stroke_width=width, cls=cls)
        self.polygon(np.stack([b, base + perp, base - perp]), fill=color, cls=cls + "-head")

    def svg(self, title: str = "") -> SVGFigure:
        """The figure of everything added, with a ``<title>`` when title is given."""
        return SVGFigure.compose(svg_open(self.width, self.height), self.parts, self.width, self.height, title)


def rounded(drawing: Drawing, decimals: int = DECIMALS) -> Drawing:
    """The drawing with its points rounded, so its SVG text is the same on every machine."""
    return drawing.with_points(np.round(drawing.points, decimals) + 0.0)


def drawing_in_box(drawing: Drawing, x: float, y: float, w: float, h: float, viewbox=None) -> str:
    """The drawing's curves scaled (aspect kept) and centred into the box (x, y, w, h)."""
    d = rounded(drawing)
    vx, vy, vw, vh = viewbox if viewbox is not None else fitted_viewbox([d])
    s = min(w / vw, h / vh)
    ox, oy = x + (w - s * vw) / 2, y + (h - s * vh) / 2
    tf = f"translate({num(ox)},{num(oy)}) scale({s:.6g}) translate({num(-vx)},{num(-vy)})"
    return curve_elements(d, transform=tf)
