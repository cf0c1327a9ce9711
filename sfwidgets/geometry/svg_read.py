"""Read SVG files into drawings: every subpath of every shape becomes one polyline.

The XML is parsed with defusedxml first, so files that declare XML entities (billion
laughs, external entities) are refused before any expansion happens; only then does
svgelements compute the geometry, styles and ``<use>`` instances. Coordinates are the
root element's user units (its viewBox coordinates): the root viewport mapping is not
applied, every other transform is.

Curves are flattened within ``tolerance`` by the rule in ``svg_shapes``.
"""

from __future__ import annotations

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

from ..checks import check_float, check_int
from ..fileio import read_regular_file
from .drawing import Drawing, provide_svg_io
from .svg_budget import (
    BudgetError,
    CountingTreeBuilder,
    check_parentheses,
    check_work,
    hoist_css,
    resolve_use_references,
    style_entries,
)
from .svg_shapes import (
    MARK,
    ElementInfo,
    SVGError,
    SVGWarning,
    drawn_elements,
    element_index,
    flatten_shape,
    local_name,
    parse_geometry,
    shape_style,
)

__all__ = ["read_svg", "SVGError", "SVGWarning", "MAX_SVG_BYTES"]


_SVG_NS = "{http://www.w3.org/2000/svg}"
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
    described in ``svg_shapes``, within ``tolerance`` user units.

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
    svg = parse_geometry(root, name, info, parse_display_none=False)

    curves, closed, styles, unusable, seen = [], [], [], [], set()
    total = 0
    for element, elem_info in drawn_elements(svg, info):
        if not isinstance(element, se.Shape):
            if elem_info is not None and elem_info.svg_ns and elem_info.tag not in _IGNORED:
                unusable.append(elem_info)
            continue
        seen.add(element_index(element))
        try:
            pieces = flatten_shape(element, elem_info, float(tolerance), int(max_points), total, name)
            style = shape_style(element)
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
    tag = local_name(root.tag)
    if tag != "svg":
        raise SVGError(f"{name}: the root element is <{tag}>, not <svg>")
    return root


def _annotate(root: ET.Element, name: str, max_points: int, max_elements: int) -> list[ElementInfo]:
    """Number every element (for naming), check points data and the work bound, fix the root viewport."""
    info: list[ElementInfo] = []
    ordinals: dict[str, int] = {}
    written = 0  # points the path and points data give at least, drawn or not
    empty: list = []
    parent_of: dict = {}  # (empty) nested <svg> viewports of no area, and every element's parent
    stack = [(root, False, 1)]
    while stack:
        elem, hidden, depth = stack.pop()
        if not isinstance(elem.tag, str):
            continue
        tag = local_name(elem.tag)
        ordinals[tag] = ordinals.get(tag, 0) + 1
        e = ElementInfo(
            tag, elem.tag.startswith(_SVG_NS) or not elem.tag.startswith("{"), elem.get("id"), ordinals[tag], hidden
        )
        if depth > MAX_DEPTH:
            raise SVGError(f"{name}: {e}: elements are nested more than {MAX_DEPTH} deep")
        elem.set(MARK, str(len(info)))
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
        mark = elem.get(MARK)
        return info[int(mark)] if mark is not None else f"<{local_name(elem.tag)}>"

    try:
        resolve_use_references(root)
        styles = hoist_css(root)
        check_work(
            root,
            lambda elem: info[int(elem.get(MARK))].written if elem.get(MARK) else 0,
            max_elements,
            max_points,
            styles,
            describe,
            marker=MARK,
        )
    except BudgetError as exc:
        where = f"{describe(exc.element)}: " if exc.element is not None else ""
        raise SVGError(f"{name}: {where}{exc}") from None
    _drop_root_viewport(root, name)
    return info


def _check_numbers(elem: ET.Element, tag: str, name: str, e: ElementInfo) -> None:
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


def _path_data(d: str, name: str, e: ElementInfo) -> str:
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


def _points_attr(text: str, name: str, e: ElementInfo) -> np.ndarray:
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
def _check_missing(root: ET.Element, name: str, info, seen: set) -> None:
    """Shapes that svgelements dropped as degenerate (not display:none, not in <defs>) have no points."""
    expected = [i for i, e in enumerate(info) if e.svg_ns and e.tag in _SHAPES and not e.hidden]
    missing = [i for i in expected if i not in seen]
    if not missing:
        return
    svg = parse_geometry(root, name, info, parse_display_none=True)
    drawn = {element_index(el) for el, _ in drawn_elements(svg, info) if isinstance(el, se.Shape)}
    for i in missing:
        if i not in drawn:
            raise SVGError(
                f"{name}: {info[i]}: the element has no points (zero size, or empty or unreadable geometry attributes)"
            )


provide_svg_io(read=read_svg)
