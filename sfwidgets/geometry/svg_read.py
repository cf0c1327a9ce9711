"""Read SVG files into drawings: every subpath of every shape becomes one polyline.

The XML is parsed with defusedxml first, so files that declare XML entities (billion
laughs, external entities) are refused before any expansion happens; only then does
svgelements compute the geometry, styles and ``<use>`` instances. Coordinates are the
root element's user units (its viewBox coordinates): the root viewport mapping is not
applied, every other transform is.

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
import os
import re
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import defusedxml
import defusedxml.ElementTree as DET
import numpy as np
import svgelements as se

from ..checks import MAX_COORDINATE, check_float, check_int
from ..fileio import read_regular_file
from .drawing import Drawing
from .svg_budget import (
    BudgetError,
    CountingTreeBuilder,
    check_parentheses,
    check_work,
    hoist_css,
    resolve_use_references,
    style_entries,
)

__all__ = ["read_svg", "SVGError", "SVGWarning", "MAX_SVG_BYTES"]


class SVGError(ValueError):
    """The SVG cannot be read as a drawing (the message names the file and element)."""


class SVGWarning(UserWarning):
    """Parts of the SVG were ignored (text, images, ...)."""


_SVG_NS = "{http://www.w3.org/2000/svg}"
_MARK = "data-sfwidgets-index"
_SHAPES = {"path", "rect", "circle", "ellipse", "line", "polyline", "polygon"}
_CLOSED_SHAPES = {"polygon", "rect", "circle", "ellipse"}
# Containers whose content is only drawn when referenced (by <use>, clip-path, ...).
_HIDDEN = {"defs", "clipPath", "mask", "pattern", "marker", "symbol"}
# Structure and non-graphic elements: silently ignored.
_IGNORED = {
    "svg",
    "g",
    "defs",
    "use",
    "symbol",
    "a",
    "switch",
    "title",
    "desc",
    "metadata",
    "style",
    "script",
    "clipPath",
    "mask",
    "pattern",
    "marker",
    "linearGradient",
    "radialGradient",
    "meshgradient",
    "meshrow",
    "meshpatch",
    "solidcolor",
    "stop",
    "filter",
    "tspan",
    "textPath",
    "view",
    "cursor",
    "animate",
    "animateMotion",
    "animateTransform",
    "animateColor",
    "set",
    "mpath",
    "font",
    "font-face",
    "glyph",
    "missing-glyph",
    "hkern",
    "vkern",
    "color-profile",
}
_NUMBER = re.compile(se.PATTERN_FLOAT)
MAX_DEPTH = 500  # element nesting; svgelements and ElementTree recurse per level
MAX_SVG_BYTES = 64 * 1024 * 1024  # a file, text or bytes; the XML tree takes several times this
# Geometry attributes read by svgelements as numbers: NaN, infinity or text there would
# silently become 0, so they are checked first (a length: a number and an optional unit).
_GEOMETRY_ATTRS = {
    "rect": ("x", "y", "width", "height", "rx", "ry"),
    "circle": ("cx", "cy", "r"),
    "ellipse": ("cx", "cy", "rx", "ry"),
    "line": ("x1", "y1", "x2", "y2"),
    "use": ("x", "y"),
}
_LENGTH = re.compile(r"\s*[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\s*(?:px|pt|pc|mm|cm|in|em|ex|%)?\s*")
_NON_FINITE = re.compile(r"nan|inf", re.IGNORECASE)
_COMMAND = re.compile(r"[MmLlHhVvCcSsQqTtAaZz]")
_ARITY = {"m": 2, "l": 2, "t": 2, "h": 1, "v": 1, "c": 6, "s": 4, "q": 4, "a": 7, "z": 0}
_EXTRA_STYLE = ("stroke-linejoin", "stroke-linecap", "fill-rule")


class _Element:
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


def read_svg(source, tolerance: float = 0.1, max_points: int = 1_000_000, max_elements: int = 100_000) -> Drawing:
    """Read SVG text, bytes or a file path into a :class:`Drawing`.

    A str is SVG text when it starts with '<' (after whitespace), or when it holds a '<',
    a newline or a NUL and names no existing file; otherwise it is a file path.

    Supported elements: path, polyline, polygon, line, rect (also rounded), circle and
    ellipse, with all nested transforms and ``<use>`` instances, in document order. Each
    subpath becomes one curve, closed if it ends with Z or the element is a polygon, rect,
    circle or ellipse; the first point is not repeated at the end and consecutive duplicate
    points are dropped. A subpath that is only a moveto is dropped unless it is the
    element's only one (then it is a one-point curve). Curved segments are flattened as
    described in the module docstring, within ``tolerance`` user units.

    Styles are the computed ones: stroke and fill as '#rrggbb' or 'none' (currentColor is
    resolved, paint servers become their fallback colour or 'none'), stroke-width scaled by
    the transform, opacity / fill-opacity / stroke-opacity when not 1, and linejoin,
    linecap and fill-rule when set. Text, images, foreignObject and other elements that
    are not shapes are listed in one :class:`SVGWarning`.

    Raises :class:`SVGError` (naming the file, "<svg text>" for text input, and the
    element as ``<tag id="...">`` or ``<tag> #k``, the k-th element with that tag counted
    from 1 in document order) for XML entities or entity-declaring DTDs, malformed XML or
    an unknown encoding, malformed path or points data (including data svgelements would
    silently cut short), NaN, infinite or unreadable geometry attributes and transforms,
    elements nested more than ``MAX_DEPTH`` deep, an element without points, a file without
    usable curves, or more than ``max_points`` points in total. The path and points data
    are counted (a lower bound: one point per command argument set) while the XML is
    checked, drawn or not, so a file with too many points is refused before svgelements
    spends time on it; each ``<use>`` instance counts its target's points again.

    ``max_elements`` bounds the work svgelements does (see ``svg_budget``): element instances
    (each ``<use>`` copy counted), plus the attribute entries and transform text each one
    inherits and the CSS it matches, in element equivalents; a file over it is refused before
    svgelements runs. Only same-document ``#id`` references are followed (``href="x.svg#a"``
    or ``href="a"`` draw nothing, as in browsers); all ``<style>`` rules apply to the whole
    document. Files over ``MAX_SVG_BYTES`` and paths that are not regular files (FIFOs,
    devices) are refused before reading.
    """
    tolerance = check_float("tolerance", tolerance, minimum=0.0, open_min=True)
    max_points = check_int("max_points", max_points, minimum=1)
    max_elements = check_int("max_elements", max_elements, minimum=1)
    data, name = _load(source)
    root = _parse_xml(data, name, int(max_elements))
    info = _annotate(root, name, int(max_points), int(max_elements))
    svg = _parse_geometry(root, name, info, parse_display_none=False)

    curves, closed, styles, unusable, seen = [], [], [], [], set()
    total = 0
    for element, elem_info in _rendered(svg, info):
        if not isinstance(element, se.Shape):
            if elem_info is not None and elem_info.svg_ns and elem_info.tag not in _IGNORED:
                unusable.append(elem_info)
            continue
        seen.add(_index(element))
        try:
            pieces = _flatten(element, elem_info, float(tolerance), int(max_points), total, name)
            style = _style(element)
        except (ValueError, TypeError, ArithmeticError, IndexError, AttributeError) as e:
            if isinstance(e, SVGError):
                raise
            # svgelements raises these for values it parsed but cannot use (e.g. em lengths it cannot resolve)
            raise SVGError(
                f"{name}: {elem_info}: svgelements could not compute the geometry or style: {type(e).__name__}: {e}"
            ) from None
        if not pieces:
            raise SVGError(f"{name}: {elem_info}: the element has no points")
        for pts, is_closed in pieces:
            curves.append(pts)
            closed.append(is_closed or elem_info.tag in _CLOSED_SHAPES)
            styles.append(dict(style))
            total += len(pts)

    _check_missing(root, name, info, seen)
    if not curves:
        found = f" (found only {', '.join(map(str, unusable))})" if unusable else ""
        raise SVGError(f"{name}: no usable curves (path, polyline, polygon, line, rect, circle, ellipse){found}")
    if unusable:
        listed = ", ".join(str(u) for u in dict.fromkeys(unusable))
        warnings.warn(f"{name}: ignored elements that are not shapes: {listed}", SVGWarning, stacklevel=2)
    return Drawing(curves, closed=closed, style=styles)


# ---------------------------------------------------------------------- input and XML
def _load(source) -> tuple[bytes | str, str]:
    if isinstance(source, (bytes, bytearray, memoryview)):
        _check_size(len(source), "<svg text>")
        return bytes(source).lstrip(b" \t\r\n"), "<svg text>"
    if isinstance(source, str):
        text = source.lstrip("\ufeff \t\r\n")
        if not text:
            raise SVGError("<svg text>: the SVG text is empty")
        # Text, not a file name: it starts with '<', or holds characters no sane file name has.
        if text.startswith("<") or (any(ch in text for ch in "<\n\x00") and not os.path.exists(source)):
            _check_size(len(text), "<svg text>", "characters")
            return text, "<svg text>"
    if isinstance(source, (str, os.PathLike)):
        path = Path(source)
        return read_regular_file(path, MAX_SVG_BYTES, error=SVGError), str(path)
    raise TypeError(f"read_svg: expected SVG text, bytes or a file path, got {type(source).__name__}")


def _check_size(size: int, name: str, unit: str = "bytes") -> None:
    if size > MAX_SVG_BYTES:
        raise SVGError(f"{name}: the SVG is {size} {unit}, larger than the {MAX_SVG_BYTES} allowed")


def _parse_xml(data, name: str, max_elements: int) -> ET.Element:
    try:
        parser = DET.DefusedXMLParser(
            target=CountingTreeBuilder(max_elements), forbid_dtd=False, forbid_entities=True, forbid_external=True
        )
        parser.feed(data)
        root = parser.close()
    except BudgetError as e:
        raise SVGError(f"{name}: {e}") from None
    except defusedxml.DefusedXmlException as e:
        what = f" (entity {e.name!r})" if getattr(e, "name", None) else ""
        raise SVGError(
            f"{name}: the file uses XML entities or a DTD declaring them{what}; these are refused for safety"
        ) from None
    except ET.ParseError as e:
        raise SVGError(f"{name}: not well-formed XML: {e}") from None
    except (LookupError, ValueError) as e:  # an unknown or unsupported declared encoding
        raise SVGError(f"{name}: cannot decode the XML: {e}") from None
    tag = _local(root.tag)
    if tag != "svg":
        raise SVGError(f"{name}: the root element is <{tag}>, not <svg>")
    return root


def _local(tag) -> str:
    if not isinstance(tag, str):  # comments and processing instructions
        return ""
    return tag.rsplit("}", 1)[-1] if tag.startswith("{") else tag


def _annotate(root: ET.Element, name: str, max_points: int, max_elements: int) -> list[_Element]:
    """Number every element (for naming), check points data and the work bound, fix the root viewport."""
    info: list[_Element] = []
    ordinals: dict[str, int] = {}
    written = 0  # points the path and points data give at least, drawn or not
    empty: list = []
    parent_of: dict = {}  # (empty) nested <svg> viewports of no area, and every element's parent
    stack = [(root, False, 1)]
    while stack:
        elem, hidden, depth = stack.pop()
        if not isinstance(elem.tag, str):
            continue
        tag = _local(elem.tag)
        ordinals[tag] = ordinals.get(tag, 0) + 1
        e = _Element(
            tag, elem.tag.startswith(_SVG_NS) or not elem.tag.startswith("{"), elem.get("id"), ordinals[tag], hidden
        )
        if depth > MAX_DEPTH:
            raise SVGError(f"{name}: {e}: elements are nested more than {MAX_DEPTH} deep")
        elem.set(_MARK, str(len(info)))
        info.append(e)
        if e.svg_ns:
            _check_numbers(elem, tag, name, e)
        if e.svg_ns and tag in ("polyline", "polygon"):
            e.points = _points_attr(elem.get("points", ""), name, e)
            e.written = len(e.points)
        if e.svg_ns and tag == "path":
            if elem.get("d") is None:
                elem.set("d", "")  # svgelements cannot take a missing d
            e.written = _path_points_at_least(_path_data(elem.get("d", ""), name, e))
        written += e.written
        if written > max_points:  # refused before svgelements spends time on every segment
            raise SVGError(
                f"{name}: {e}: the file has more than max_points={max_points} points in total; "
                "raise max_points or tolerance"
            )
        child_hidden = hidden or (e.svg_ns and tag in _HIDDEN)
        if e.svg_ns and tag == "svg" and depth > 1 and _empty_viewport(elem):
            empty.append((parent_of[id(elem)], elem))  # draws nothing; svgelements stopped reading there
            child_hidden = True
        for child in elem:
            parent_of[id(child)] = elem
        stack.extend((child, child_hidden, depth + 1) for child in reversed(list(elem)))
    for parent, elem in empty:
        parent.remove(elem)

    def describe(elem):
        mark = elem.get(_MARK)
        return info[int(mark)] if mark is not None else f"<{_local(elem.tag)}>"

    try:
        resolve_use_references(root)
        styles = hoist_css(root)
        check_work(
            root,
            lambda elem: info[int(elem.get(_MARK))].written if elem.get(_MARK) else 0,
            max_elements,
            max_points,
            styles,
            describe,
            marker=_MARK,
        )
    except BudgetError as exc:
        where = f"{describe(exc.element)}: " if exc.element is not None else ""
        raise SVGError(f"{name}: {where}{exc}") from None
    _drop_root_viewport(root, name)
    return info


def _check_numbers(elem: ET.Element, tag: str, name: str, e: _Element) -> None:
    """Refuse NaN, infinite or unreadable geometry attributes and transforms (svgelements would read 0)."""
    for attr in _GEOMETRY_ATTRS.get(tag, ()):
        value = elem.get(attr)
        if value is None or _LENGTH.fullmatch(value) or (attr in ("rx", "ry") and value.strip() == "auto"):
            continue
        if _NON_FINITE.search(value):
            raise SVGError(f"{name}: {e}: NaN or infinite coordinate in {attr}={value[:60]!r}")
        raise SVGError(f"{name}: {e}: malformed {attr} value {value[:60]!r} (expected a number and an optional unit)")
    transform = elem.get("transform")
    if transform is not None and _NON_FINITE.search(transform):
        raise SVGError(f"{name}: {e}: NaN or infinite number in transform={transform[:60]!r}")
    checked = [(k, v) for k, v in style_entries(elem.get("style", "")) if k in ("transform", "clip-path")]
    checked += [(k, elem.get(k)) for k in ("transform", "clip-path") if elem.get(k) is not None]
    for key, value in checked:
        try:
            check_parentheses(value, key)
        except BudgetError as exc:
            raise SVGError(f"{name}: {e}: {exc}") from None


_PATH_SEPARATORS = re.compile(r"[MmLlHhVvCcSsQqTtAaZz\s,]+")


def _path_data(d: str, name: str, e: _Element) -> str:
    """Refuse path data that svgelements would silently cut short (unknown characters, NaN, no moveto)."""
    rest = _PATH_SEPARATORS.sub("", _NUMBER.sub("", d))
    if rest:
        where = _PATH_SEPARATORS.sub(" ", _NUMBER.sub(" ", d)).strip()
        raise SVGError(f"{name}: {e}: malformed path data {d[:60]!r} (unexpected {where[:20]!r})")
    start = d.lstrip(" \t\r\n")
    if start and start[0] not in "Mm":
        raise SVGError(f"{name}: {e}: malformed path data {d[:60]!r} (it must start with a moveto, M or m)")
    return d


def _path_points_at_least(d: str) -> int:
    """A lower bound of a path's points: every complete argument set of a command gives one or more."""
    starts, arity = [], []
    for m in _COMMAND.finditer(d):
        starts.append(m.start())
        arity.append(_ARITY[m.group().lower()])
    if not starts:
        return 0
    numbers_at = np.fromiter((m.start() for m in _NUMBER.finditer(d)), dtype=np.int64)
    group = np.searchsorted(np.array(starts), numbers_at, side="right") - 1
    counts = np.bincount(group[group >= 0], minlength=len(starts))
    per_command = np.array(arity)
    return int(np.sum(np.where(per_command > 0, counts // np.maximum(per_command, 1), 0)))


def _points_attr(text: str, name: str, e: _Element) -> np.ndarray:
    rest = _NUMBER.sub(" ", text)
    if rest.strip(" \t\r\n,"):
        raise SVGError(f"{name}: {e}: malformed points data {text[:60]!r}")
    numbers_ = _NUMBER.findall(text)
    if len(numbers_) % 2:
        raise SVGError(f"{name}: {e}: malformed points data (odd number of coordinates) {text[:60]!r}")
    return np.array(numbers_, dtype=np.float64).reshape(-1, 2)


def _empty_viewport(elem: ET.Element) -> bool:
    """A nested <svg> with a viewBox of no area, or a width/height of 0 beside a viewBox: it draws nothing.

    svgelements stopped reading the whole file at such an element, so it is taken out first. An
    unreadable viewBox or one of negative size is an error that browsers ignore (the content is
    drawn without it); it is removed the same way here.
    """
    vb = elem.get("viewBox")
    if vb is None:
        return False
    nums = _NUMBER.findall(vb)
    if len(nums) != 4 or _NUMBER.sub("", vb).strip(" \t\r\n,") or float(nums[2]) < 0 or float(nums[3]) < 0:
        del elem.attrib["viewBox"]
        return False
    sizes = [float(v) for v in nums[2:4]]
    for attr in ("width", "height"):
        m = _NUMBER.match(elem.get(attr, "").strip())
        if m:
            sizes.append(float(m.group()))
    return any(not v > 0 for v in sizes)


def _drop_root_viewport(root: ET.Element, name: str) -> None:
    """Keep user units: replace the root viewBox by a width/height of the same size."""
    vb = root.get("viewBox")
    if vb is None:
        return
    nums = vb.replace(",", " ").split()
    try:
        _, _, w, h = (float(v) for v in nums)
    except ValueError:
        raise SVGError(f"{name}: malformed viewBox {vb!r}") from None
    if not (w > 0 and h > 0 and math.isfinite(w) and math.isfinite(h)):
        raise SVGError(f"{name}: the viewBox {vb!r} has no area, so nothing is drawn")
    del root.attrib["viewBox"]
    root.attrib.pop("preserveAspectRatio", None)
    root.set("width", repr(w))
    root.set("height", repr(h))


# ---------------------------------------------------------------------- geometry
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


def _parse_geometry(root: ET.Element, name: str, info, parse_display_none: bool) -> se.SVG:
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
        if isinstance(elem.tag, str) and _local(elem.tag) == "path":
            d = elem.get("d", "")
            try:
                se.Path(d)
            except Exception:  # noqa: BLE001 - any parse error marks the path as the culprit
                return info[int(elem.attrib[_MARK])], d
    return None


def _index(element) -> int:
    return int(element.values[se.SVG_STRUCT_ATTRIB][_MARK])


def _rendered(svg: se.SVG, info):
    """(element, its _Element) for every drawn element in document order, <use> instances included."""
    stack = [(child, False) for child in reversed(list(svg))]
    while stack:
        element, under_use = stack.pop()
        attrs = getattr(element, "values", None) or {}
        mark = attrs.get(se.SVG_STRUCT_ATTRIB, {}).get(_MARK)
        elem_info = info[int(mark)] if mark is not None else None
        if elem_info is not None and elem_info.hidden and not under_use:
            continue  # content of e.g. a <symbol> or <mask> outside <defs>, not referenced here
        yield element, elem_info
        if isinstance(element, list):
            inner = under_use or isinstance(element, se.Use)
            stack.extend((child, inner) for child in reversed(list(element)))


def _check_missing(root: ET.Element, name: str, info, seen: set) -> None:
    """Shapes that svgelements dropped as degenerate (not display:none, not in <defs>) have no points."""
    expected = [i for i, e in enumerate(info) if e.svg_ns and e.tag in _SHAPES and not e.hidden]
    missing = [i for i in expected if i not in seen]
    if not missing:
        return
    svg = _parse_geometry(root, name, info, parse_display_none=True)
    drawn = {_index(el) for el, _ in _rendered(svg, info) if isinstance(el, se.Shape)}
    for i in missing:
        if i not in drawn:
            raise SVGError(
                f"{name}: {info[i]}: the element has no points (zero size, or empty or unreadable geometry attributes)"
            )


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


def _flatten(element: se.Shape, elem_info: _Element, tol: float, max_points: int, used: int, name: str):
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


def _style(element: se.Shape) -> dict:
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
