"""The svgelements side of reading SVG: the geometry of the checked XML, the drawn elements in
document order, and each shape as polylines in user units with its computed style.

``svg_read`` checks the XML (entities, numbers, the work bound) and calls these.

Curves are flattened by this rule (``tol`` = ``tolerance``, in user units after all
transforms, segments measured after transforming their control points):

* straight segments contribute their end points only;
* a Bezier of degree n (2 or 3) with control points P_i is split into
  m = ceil(sqrt(n (n - 1) / 8 * max_i |P_i - 2 P_{i+1} + P_{i+2}| / tol)) pieces of
  equal parameter length (Wang's bound: the chords then stay within tol of the curve);
* an elliptical arc is the affine image c + u cos t + v sin t of a circular arc; with
  s the largest singular value of [u v] it is split into
  m = ceil(|sweep| / (2 arccos(1 - tol / s))) pieces of equal t, so each chord's sagitta
  s (1 - cos(dt / 2)) is at most tol.

So every point of the true curve is within ``tolerance`` of the polyline and back.
"""

from __future__ import annotations

import io
import math
import xml.etree.ElementTree as ET

import numpy as np
import svgelements as se

from ..checks import MAX_COORDINATE

MARK = "data-sfwidgets-index"  # attribute svg_read numbers every XML element with, read back here

__all__ = [
    "MARK",
    "SVGError",
    "SVGWarning",
    "ElementInfo",
    "local_name",
    "parse_geometry",
    "element_index",
    "drawn_elements",
    "flatten_shape",
    "shape_style",
]


class SVGError(ValueError):
    """The SVG cannot be read as a drawing (the message names the file and element)."""


class SVGWarning(UserWarning):
    """Parts of the SVG were ignored (text, images, ...)."""


_EXTRA_STYLE = ("stroke-linejoin", "stroke-linecap", "fill-rule")


class ElementInfo:
    """What the XML says about one element: for naming it and for deciding what to expect."""

    __slots__ = ("tag", "svg_ns", "id", "ordinal", "hidden", "points", "written")

    def __init__(self, tag, svg_ns, id_, ordinal, hidden):
        self.tag, self.svg_ns, self.id, self.ordinal, self.hidden = tag, svg_ns, id_, ordinal, hidden
        self.points = None  # polyline / polygon: the points attribute as an (n, 2) array
        self.written = 0  # points its path or points data gives at least

    def __str__(self):
        if self.id:
            return f'<{self.tag} id="{self.id}">'
        return f"<{self.tag}> #{self.ordinal}"


def local_name(tag) -> str:
    """An element's tag without its namespace ("" for comments and processing instructions)."""
    if not isinstance(tag, str):  # comments and processing instructions
        return ""
    return tag.rsplit("}", 1)[-1] if tag.startswith("{") else tag


class _WholeRead(io.RawIOBase):
    """A byte source whose first read returns everything.

    ElementTree.iterparse (used by svgelements) feeds 16 KiB chunks, and expat before 2.6
    re-scans a token that spans chunks from its start, so a long attribute (path data) costs
    time quadratic in its length; one feed keeps it linear.
    """

    def __init__(self, data: bytes):
        super().__init__()
        self._data = data

    def readable(self) -> bool:
        return True

    def read(self, size=-1) -> bytes:
        data, self._data = self._data, b""
        return data


def parse_geometry(root: ET.Element, name: str, info, parse_display_none: bool) -> se.SVG:
    """svgelements' geometry of the checked XML tree (every element marked with ``MARK``)."""
    try:
        data = ET.tostring(root, encoding="utf-8")
        svg = se.SVG.parse(_WholeRead(data), reify=False, parse_display_none=parse_display_none, on_error="raise")
    except RecursionError:
        raise SVGError(f"{name}: the elements are nested too deeply to read") from None
    except Exception as e:  # noqa: BLE001 - whatever svgelements raises becomes an SVGError naming the file
        culprit = _find_bad_path(root, info)
        if culprit is not None:
            raise SVGError(f"{name}: {culprit[0]}: malformed path data {culprit[1][:60]!r}") from None
        raise SVGError(f"{name}: svgelements could not read the file: {type(e).__name__}: {e}") from None
    if not isinstance(svg, se.SVG):
        raise SVGError(f"{name}: svgelements found no <svg> element")
    return svg


def _find_bad_path(root: ET.Element, info):
    for elem in root.iter():
        if isinstance(elem.tag, str) and local_name(elem.tag) == "path":
            d = elem.get("d", "")
            try:
                se.Path(d)
            except Exception:  # noqa: BLE001 - any parse error marks the path as the culprit
                return info[int(elem.attrib[MARK])], d
    return None


def element_index(element) -> int:
    """The document-order number ``svg_read`` marked an svgelements element with."""
    return int(element.values[se.SVG_STRUCT_ATTRIB][MARK])


def drawn_elements(svg: se.SVG, info):
    """(element, its ElementInfo) for every drawn element in document order, <use> instances included."""
    stack = [(child, False) for child in reversed(list(svg))]
    while stack:
        element, under_use = stack.pop()
        attrs = getattr(element, "values", None) or {}
        mark = attrs.get(se.SVG_STRUCT_ATTRIB, {}).get(MARK)
        elem_info = info[int(mark)] if mark is not None else None
        if elem_info is not None and elem_info.hidden and not under_use:
            continue  # content of e.g. a <symbol> or <mask> outside <defs>, not referenced here
        yield element, elem_info
        if isinstance(element, list):
            inner = under_use or isinstance(element, se.Use)
            stack.extend((child, inner) for child in reversed(list(element)))


def _affine(matrix: se.Matrix) -> tuple[np.ndarray, np.ndarray]:
    lin = np.array([[matrix.a, matrix.c], [matrix.b, matrix.d]], dtype=np.float64)
    return lin, np.array([matrix.e, matrix.f], dtype=np.float64)


def _xy(point) -> np.ndarray:
    return np.array([[point.x, point.y]], dtype=np.float64)


def _pieces(x: float) -> int:
    """ceil(x), at least 1; huge or non-finite counts become one too many for any max_points."""
    if not x <= 1e18:
        return 10**18
    return max(1, math.ceil(x))


def flatten_shape(element: se.Shape, elem_info: ElementInfo, tol: float, max_points: int, used: int, name: str):
    """[(points, closed)] for each subpath of the element, in user units."""
    lin, shift = _affine(element.transform)
    if not (np.all(np.isfinite(lin)) and np.all(np.isfinite(shift))):
        raise SVGError(f"{name}: {elem_info}: the transform has a NaN or infinite entry")

    def bad_number():
        return SVGError(f"{name}: {elem_info}: NaN or infinite coordinate")

    def user(points) -> np.ndarray:
        with np.errstate(over="ignore", invalid="ignore"):  # non-finite results are reported below
            return np.asarray(points, dtype=np.float64).reshape(-1, 2) @ lin.T + shift

    subpaths = []  # (list of local (k, 2) chunks, closed, has segments)
    chunks: list[np.ndarray] | None = None  # the current subpath's (None: no subpath open)
    has_segments = False
    raw = used  # points read so far (before dropping duplicates), a bound for the total

    def reserve(m: int) -> None:
        if raw + m > max_points:
            raise SVGError(
                f"{name}: {elem_info}: the file has more than max_points={max_points} points "
                "in total; raise max_points or tolerance"
            )

    pending: list[tuple[float, float]] = []  # straight-segment end points not yet in chunks

    def flush():
        if pending:
            assert chunks is not None  # pending points belong to an open subpath
            chunks.append(np.array(pending, dtype=np.float64))
            pending.clear()

    if elem_info.points is not None:  # polyline / polygon: the parsed points attribute, no segments
        if len(elem_info.points) == 0:
            return []
        reserve(len(elem_info.points))
        raw += len(elem_info.points)
        segments = []
        subpaths.append(([elem_info.points], elem_info.tag == "polygon", len(elem_info.points) > 1))
    else:
        segments = element.segments(transformed=False)
    for seg in segments:
        if isinstance(seg, se.Move):
            reserve(1)
            if chunks is not None:
                flush()
                subpaths.append((chunks, False, has_segments))
            chunks, has_segments = [_xy(seg.end)], False
            raw += 1
            continue
        if chunks is None:  # a segment after Z starts at the previous subpath's start
            reserve(1)
            chunks, has_segments = [_xy(seg.start)], False
            raw += 1
        has_segments = True
        if isinstance(seg, se.Close):
            flush()
            subpaths.append((chunks, True, True))
            chunks = None
            continue
        if isinstance(seg, (se.QuadraticBezier, se.CubicBezier)):
            ctrl = user(np.concatenate([_xy(p) for p in seg]))
            if not np.all(np.isfinite(ctrl)):
                raise bad_number()
            degree = len(ctrl) - 1
            with np.errstate(over="ignore", invalid="ignore"):  # overflow: too many pieces, reported
                second = np.linalg.norm(ctrl[:-2] - 2 * ctrl[1:-1] + ctrl[2:], axis=1).max()
            m = _pieces(math.sqrt(degree * (degree - 1) / 8 * second / tol))
        elif isinstance(seg, se.Arc):
            pts = np.concatenate([_xy(p) for p in (seg.start, seg.end, seg.center, seg.prx, seg.pry)])
            if not np.all(np.isfinite(pts)) or not math.isfinite(seg.sweep):
                raise bad_number()
            with np.errstate(over="ignore", invalid="ignore"):
                axes = lin @ np.stack([pts[3] - pts[2], pts[4] - pts[2]], axis=1)
                s = float(np.linalg.norm(axes, 2)) if np.all(np.isfinite(axes)) else math.inf
            if s == 0 or seg.sweep == 0:
                m = 1
            else:  # 2 arccos(1 - tol / s), in a form that stays accurate for tol << s
                step = 4 * math.asin(min(1.0, math.sqrt(tol / (2 * s))))
                m = _pieces(abs(seg.sweep) / step if step > 0 else math.inf)
        else:  # Line (and any other straight segment)
            reserve(1)
            pending.append((seg.end.x, seg.end.y))
            raw += 1
            continue
        reserve(m)
        flush()
        t = np.arange(1, m + 1, dtype=np.float64) / m
        local = np.asarray(seg.npoint(t), dtype=np.float64).reshape(-1, 2)
        local[-1] = _xy(seg.end)[0]
        chunks.append(local)
        raw += m
    if chunks is not None:
        flush()
        subpaths.append((chunks, False, has_segments))

    if len(subpaths) > 1:
        subpaths = [sp for sp in subpaths if sp[2]] or subpaths[:1]
    out = []
    for chunks, is_closed, _ in subpaths:
        pts = user(np.concatenate(chunks))
        if not np.all(np.isfinite(pts)):
            raise bad_number()
        if np.abs(pts).max() > MAX_COORDINATE:
            raise SVGError(
                f"{name}: {elem_info}: a coordinate is beyond +-{MAX_COORDINATE:g} (after the transforms); "
                "sfwidgets computes exactly only below that: rescale the drawing"
            )
        # repeated points (a lineto to where the pen is, a closing point) go, at rounding level
        # of the coordinates' size: an absolute floor would merge the points of a tiny drawing
        eps = 1e-10 * float(np.abs(pts).max())
        keep = np.ones(len(pts), dtype=bool)
        keep[1:] = np.abs(np.diff(pts, axis=0)).max(axis=1) > eps
        pts = pts[keep]
        if is_closed and len(pts) > 1 and np.abs(pts[-1] - pts[0]).max() <= eps:
            pts = pts[:-1]
        out.append((pts, is_closed))
    return out


# ---------------------------------------------------------------------- style
def _opacity(value) -> float | None:
    if value is None:
        return None
    text = str(value).strip()
    try:
        v = float(text[:-1]) / 100 if text.endswith("%") else float(text)
    except ValueError:
        return None
    return min(1.0, max(0.0, v)) if math.isfinite(v) else None


def _paint(raw) -> tuple[str, float]:
    """('#rrggbb' or 'none', the colour's own alpha) of a computed paint value."""
    text = "none" if raw is None else str(raw).strip()
    if text.startswith("url("):  # a paint server: use its fallback colour
        text = text.partition(")")[2].strip() or "none"
    color = se.Color(text) if text != "none" else None
    if color is None or color.value is None:
        return "none", 1.0
    return color.hexrgb, color.alpha / 255.0


def shape_style(element: se.Shape) -> dict:
    values = element.values
    stroke, stroke_alpha = _paint(values.get("stroke"))
    fill, fill_alpha = _paint(values.get("fill"))
    width = element.implicit_stroke_width
    width = float(width) if width is not None and math.isfinite(float(width)) else 1.0
    style = {"stroke": stroke, "fill": fill, "stroke-width": width}
    # svgelements rounds *-opacity into the colour's alpha (1/255 steps): use the exact values.
    for key, paint, alpha in (("stroke-opacity", stroke, stroke_alpha), ("fill-opacity", fill, fill_alpha)):
        given = _opacity(values.get(key))
        value = alpha * (1.0 if given is None else given)
        if paint != "none" and value != 1:
            style[key] = value
    opacity = _opacity(values.get("opacity"))
    if opacity is not None and opacity != 1:
        style["opacity"] = opacity
    for key in _EXTRA_STYLE:
        if values.get(key) is not None:
            style[key] = str(values[key]).strip()
    return style
