"""SVG input: shapes, transforms, flattening within tolerance, styles, warnings, errors, round trips."""

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from sfwidgets import Drawing
from sfwidgets.geometry.svg_read import SVGError, SVGWarning, read_svg

DATA = Path(__file__).parent / "data" / "svg"
SVG_OPEN = '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink">'


def svg(body: str) -> str:
    return f"{SVG_OPEN}{body}</svg>"


def read_quietly(source, **kwargs) -> Drawing:
    """read_svg, failing the test on any warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return read_svg(source, **kwargs)


def distance_to_polyline(q: np.ndarray, poly: np.ndarray, closed: bool) -> np.ndarray:
    """Distance of each point of q to the polyline (shapely, vectorised over the points)."""
    p = np.vstack([poly, poly[:1]]) if closed else poly
    return shapely.distance(shapely.points(q), shapely.LineString(p))


def densify(poly: np.ndarray, closed: bool, per_segment: int = 4) -> np.ndarray:
    p = np.vstack([poly, poly[:1]]) if closed else poly
    t = np.linspace(0, 1, per_segment, endpoint=False)[:, None, None]
    pts = (p[:-1][None] * (1 - t) + p[1:][None] * t).transpose(1, 0, 2).reshape(-1, 2)
    return np.vstack([pts, p[-1:]])


def bezier(ctrl, t) -> np.ndarray:
    ctrl = np.asarray(ctrl, dtype=float)
    n = len(ctrl) - 1
    t = np.asarray(t)[:, None]
    return sum(math.comb(n, i) * (1 - t) ** (n - i) * t**i * ctrl[i] for i in range(n + 1))


def rot(deg):
    r = math.radians(deg)
    return np.array([[math.cos(r), -math.sin(r)], [math.sin(r), math.cos(r)]])


def assert_within(true_pts, poly, closed, tol):
    """The true curve is within tol of the polyline and the polyline within tol of the curve."""
    assert distance_to_polyline(true_pts, poly, closed).max() <= tol * (1 + 1e-9)
    assert distance_to_polyline(densify(poly, closed), true_pts, False).max() <= tol * (1 + 1e-6) + 1e-6


# ---------------------------------------------------------------------------- groups and transforms
def test_inkscape_nested_group_transforms_match_hand_computed_coordinates():
    d = read_quietly(DATA / "inkscape_layers.svg")  # sodipodi/inkscape/metadata ignored silently
    assert d.closed == [True, True, True, False]
    # rect (0,0)-(4,2), rotate(90) maps (x, y) to (-y, x), then translate(10,5)
    np.testing.assert_allclose(d.curves[0], [[10, 5], [10, 9], [8, 9], [8, 5]], atol=1e-12)
    assert d.style[0]["fill"] == "#00ff00" and d.style[0]["stroke"] == "none"
    # relative path (1,1) h3 v2 z, scale(2), translate(10,5); Z does not repeat the first point
    np.testing.assert_allclose(d.curves[1], [[12, 7], [18, 7], [18, 11]], atol=1e-12)
    assert d.style[1] == {"stroke": "#0000ff", "fill": "none", "stroke-width": 1.0}  # 0.5 scaled by 2
    # circle r=1 at (0,0): translate(1,0), scale(2), translate(10,5) -> radius 2 around (12,5)
    np.testing.assert_allclose(np.linalg.norm(d.curves[2] - [12, 5], axis=1), 2.0, atol=1e-12)
    assert d.style[2]["stroke-width"] == pytest.approx(0.5)
    # matrix(1,0,0,-1,0,80) flips y
    np.testing.assert_allclose(d.curves[3], [[0, 80], [10, 80], [10, 70]], atol=1e-12)
    assert d.style[3]["stroke"] == "#123456"


def test_root_viewport_is_not_applied_but_nested_svg_viewport_is():
    text = (
        '<svg xmlns="http://www.w3.org/2000/svg" width="500mm" height="10in" viewBox="-50 -50 100 100" '
        'preserveAspectRatio="xMinYMax meet">'
        '<path d="M -40 -40 L 40 40"/>'
        '<svg x="10" y="20" width="20" height="20" viewBox="0 0 10 10"><path d="M 0 0 L 10 5"/></svg>'
        "</svg>"
    )
    d = read_quietly(text)
    np.testing.assert_allclose(d.curves[0], [[-40, -40], [40, 40]])
    np.testing.assert_allclose(d.curves[1], [[10, 20], [30, 30]])  # scale 2, offset (10, 20)


def test_use_instances_symbols_and_display_none():
    d = read_quietly(
        svg(
            '<symbol id="s"><path d="M 0 0 L 1 1"/></symbol>'
            '<g transform="translate(100,0)"><use href="#s" x="5" y="1"/></g>'
            '<g display="none"><path d="M 9 9 L 8 8"/></g>'
            '<path d="M 3 3 L 4 4" style="display:none"/>'
        )
    )
    assert len(d.curves) == 1
    np.testing.assert_allclose(d.curves[0], [[105, 1], [106, 2]])


# ---------------------------------------------------------------------------- shapes
def test_basic_shapes_with_doctype_css_and_use():
    d = read_quietly(DATA / "shapes.svg")  # a DOCTYPE without entities is accepted
    assert d.closed == [True, True, True, True, False, False, True, True]
    box, rounded, circle, oval, line, zigzag, wedge, tri = d.curves
    np.testing.assert_allclose(box, [[10, 20], [40, 20], [40, 30], [10, 30]])
    # a rounded rect's outline is at distance rx from the inner rectangle
    inner_lo, inner_hi = np.array([52, 22]), np.array([78, 28])
    gap = np.linalg.norm(np.maximum(np.maximum(inner_lo - rounded, rounded - inner_hi), 0), axis=1)
    np.testing.assert_allclose(gap, 2.0, atol=1e-9)
    assert {(50.0, 22.0), (80.0, 28.0), (52.0, 20.0), (78.0, 30.0)} <= set(map(tuple, rounded.round(9)))
    np.testing.assert_allclose(np.linalg.norm(circle - [100, 25], axis=1), 5.0, atol=1e-9)
    np.testing.assert_allclose(((oval[:, 0] - 130) / 8) ** 2 + ((oval[:, 1] - 25) / 4) ** 2, 1.0, atol=1e-9)
    np.testing.assert_allclose(line, [[10, 50], [40, 60]])
    np.testing.assert_allclose(zigzag, [[50, 50], [60, 60], [70, 50], [80, 60]])
    np.testing.assert_allclose(wedge, [[100, 50], [120, 50], [110, 65]])
    np.testing.assert_allclose(tri, [[200, 100], [204, 100], [200, 103]])  # <use x= y=> of a <defs> polygon
    assert d.style[0] == {"stroke": "#000000", "fill": "#ffffff", "stroke-width": 1.0}
    assert d.style[5] == {"stroke": "#aa0000", "fill": "none", "stroke-width": 0.5}  # from the <style> class
    assert d.style[6] == {"stroke": "none", "fill": "#00aa00", "stroke-width": 1.0, "fill-opacity": 0.5}


def test_subpaths_closing_and_duplicate_points():
    d = read_quietly(
        svg(
            '<path d="M 0 0 L 0 0 L 5 0 L 5 5 L 0 0 Z M 20 0 L 30 0 M 40 40"/>'
            '<path d="M 0 0 L 5 0 L 5 5 Z L 0 5"/>'
            '<polyline points="7,7"/>'
        )
    )
    assert d.closed == [True, False, True, False, False]
    np.testing.assert_allclose(d.curves[0], [[0, 0], [5, 0], [5, 5]])
    np.testing.assert_allclose(d.curves[1], [[20, 0], [30, 0]])  # the lone "M 40 40" is dropped
    np.testing.assert_allclose(d.curves[2], [[0, 0], [5, 0], [5, 5]])
    np.testing.assert_allclose(d.curves[3], [[0, 0], [0, 5]])  # after Z a new subpath starts at the start
    np.testing.assert_allclose(d.curves[4], [[7, 7]])  # a one-point polyline is a one-point curve


def test_styles_opacity_and_scaled_stroke_width():
    d = read_quietly(
        svg(
            '<g opacity="0.5" stroke-linecap="round">'
            '<path d="M 0 0 L 1 0" stroke="rgba(255,0,0,0.5)" stroke-opacity="0.5" '
            'fill="url(#missing) #00ff00" transform="scale(4,1)" stroke-width="2"/></g>'
            '<path d="M 0 0 L 1 1" stroke="currentColor" color="#336699"/>'
        )
    )
    assert d.style[0] == {
        "stroke": "#ff0000",
        "fill": "#00ff00",
        "stroke-width": 4.0,  # 2 * sqrt(4 * 1)
        "stroke-opacity": pytest.approx(0.25, abs=0.003),
        "opacity": 0.5,
        "stroke-linecap": "round",
    }
    assert d.style[1] == {"stroke": "#336699", "fill": "#000000", "stroke-width": 1.0}


# ---------------------------------------------------------------------------- flattening
def flattened_by_id(path, tolerance):
    d = read_quietly(path, tolerance=tolerance)
    names = ["circle-arcs", "scaled-arc", "skewed-arc", "cubic", "quad", "relative"]
    return {n: (c, cl) for n, c, cl in zip(names, d.curves, d.closed)}


@pytest.mark.parametrize("tol", [0.5, 0.1, 0.01])
def test_arcs_lie_on_the_circle_within_tolerance(tol):
    curves = flattened_by_id(DATA / "curves.svg", tol)
    pts, closed = curves["circle-arcs"]
    assert closed
    np.testing.assert_allclose(np.linalg.norm(pts, axis=1), 10.0, atol=1e-9)  # vertices on the circle
    theta = np.linspace(0, 2 * np.pi, 4000)
    assert_within(10 * np.column_stack([np.cos(theta), np.sin(theta)]), pts, True, tol)
    # the stated rule: ceil(pi / (2 acos(1 - tol / r))) pieces per half circle, first point not repeated
    assert len(pts) == 2 * math.ceil(math.pi / (2 * math.acos(1 - tol / 10)))

    # rotate(30) scale(3,1) of the arc from angle 0 to 270 degrees (large arc, positive sweep)
    pts, closed = curves["scaled-arc"]
    lin = rot(30) @ np.diag([3.0, 1.0])
    local = pts @ np.linalg.inv(lin).T
    np.testing.assert_allclose(np.linalg.norm(local, axis=1), 10.0, atol=1e-9)
    theta = np.linspace(0, 1.5 * np.pi, 4000)
    assert_within((10 * np.column_stack([np.cos(theta), np.sin(theta)])) @ lin.T, pts, False, tol)
    np.testing.assert_allclose(pts[[0, -1]], np.array([[10, 0], [0, -10]]) @ lin.T, atol=1e-9)

    # skewX(40) of the half circle from angle 0 to -180 degrees
    pts, _ = curves["skewed-arc"]
    lin = np.array([[1.0, math.tan(math.radians(40))], [0.0, 1.0]])
    np.testing.assert_allclose(np.linalg.norm(pts @ np.linalg.inv(lin).T, axis=1), 10.0, atol=1e-9)
    theta = np.linspace(0, -np.pi, 4000)
    assert_within((10 * np.column_stack([np.cos(theta), np.sin(theta)])) @ lin.T, pts, False, tol)


@pytest.mark.parametrize("tol", [0.5, 0.1, 0.01])
def test_beziers_match_the_exact_curve_within_tolerance(tol):
    curves = flattened_by_id(DATA / "curves.svg", tol)
    t = np.linspace(0, 1, 1500)
    cubic = np.vstack(
        [bezier([(0, 0), (10, 30), (40, -20), (50, 10)], t), bezier([(50, 10), (60, 40), (90, 40), (100, 0)], t)]
    )  # S reflects to (60,40)
    pts, closed = curves["cubic"]
    assert not closed
    assert_within(cubic, pts, False, tol)
    quad = np.vstack(
        [bezier([(0, 50), (25, 0), (50, 50)], t), bezier([(50, 50), (75, 100), (100, 50)], t)]
    )  # T reflects to (75,100)
    assert_within(quad, curves["quad"][0], False, tol)
    # relative c/q commands under translate(0,100) scale(3,1) rotate(10)
    lin = np.diag([3.0, 1.0]) @ rot(10)
    tf = lambda p: np.asarray(p, dtype=float) @ lin.T + [0, 100]  # noqa: E731
    rel = np.vstack(
        [bezier(tf([(0, 0), (10, 30), (40, -20), (50, 10)]), t), bezier(tf([(50, 10), (75, -40), (100, 10)]), t)]
    )
    assert_within(rel, curves["relative"][0], False, tol)


def test_finer_tolerance_gives_more_points_and_wang_count():
    coarse = read_quietly(svg('<path d="M 0 0 C 10 30 40 -20 50 10"/>'), tolerance=1.0)
    fine = read_quietly(svg('<path d="M 0 0 C 10 30 40 -20 50 10"/>'), tolerance=0.01)
    # Wang: m = ceil(sqrt(3/4 * max|P_i - 2P_{i+1} + P_{i+2}| / tol)); here max = |(40,-20)-(20,60)+(0,0)|
    second = max(np.hypot(0 - 20 + 40, 0 - 60 - 20), np.hypot(10 - 80 + 50, 30 + 40 + 10))
    for d, tol in ((coarse, 1.0), (fine, 0.01)):
        assert len(d.curves[0]) == 1 + math.ceil(math.sqrt(0.75 * second / tol))


# ---------------------------------------------------------------------------- warnings
def test_text_image_and_foreign_object_give_one_warning():
    with pytest.warns(SVGWarning) as record:
        d = read_svg(DATA / "text_image.svg")
    assert len(record) == 1
    msg = str(record[0].message)
    assert "text_image.svg" in msg
    assert '<text id="label">' in msg and '<image id="photo">' in msg and "<foreignObject> #1" in msg
    assert "tspan" not in msg and "title" not in msg and "div" not in msg
    np.testing.assert_allclose(d.curves[0], [[10, 80], [90, 80]])


# ---------------------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "name, expected",
    [
        ("bad_path.svg", ['<path id="broken">', "malformed path data"]),
        ("not_xml.svg", ["not well-formed XML"]),
        ("billion_laughs.svg", ["entities", "refused for safety"]),
        ("external_entity.svg", ["entities", "refused for safety"]),
        ("infinite.svg", ['<polygon id="huge">', "infinite"]),
        ("zero_size.svg", ['<rect id="flat">', "no points"]),
        ("no_curves.svg", ["no usable curves", '<text id="only-text">']),
        ("use_cycle.svg", ['<use id="again">', "cycle"]),
    ],
)
def test_bad_files_raise_svgerror_naming_file_and_element(name, expected):
    with pytest.raises(SVGError) as info:
        read_svg(str(DATA / name))
    msg = str(info.value)
    assert str(DATA / name) in msg
    for part in expected:
        assert part in msg
    assert "root:" not in msg  # nothing of /etc/passwd leaks


@pytest.mark.timeout(30)  # a hang guard only: expanding these would take minutes and gigabytes
def test_entity_bombs_are_refused_before_expansion():
    for name in ("billion_laughs.svg", "external_entity.svg"):
        data = (DATA / name).read_bytes()
        with pytest.raises(SVGError, match="refused for safety"):
            read_svg(data)
    # the same with a parameter entity pulling an external DTD
    with pytest.raises(SVGError, match="refused for safety"):
        read_svg(
            '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY % x SYSTEM "http://example.com/x.dtd"> %x;]>'
            + svg('<path d="M0 0 L1 1"/>')
        )


@pytest.mark.timeout(30)
def test_use_bomb_is_refused_before_expansion():
    levels = ['<path id="u0" d="M 0 0 L 1 1"/>']
    for k in range(1, 9):  # 10**8 instances if expanded
        uses = "".join(f'<use href="#u{k - 1}"/>' for _ in range(10))
        levels.append(f'<g id="u{k}">{uses}</g>')
    with pytest.raises(
        SVGError,
        match=r"more than max_elements=100000 element-equivalents of work "
        r"\(222221 element instances counting each <use> copy",
    ):
        read_svg(svg("<defs>" + "".join(levels) + '</defs><use href="#u8"/>'))


@pytest.mark.parametrize(
    "body, expected",
    [
        ('<path d="M 0 0 L 1 1"/><path/>', "<path> #2: the element has no points"),
        ('<path id="e" d=""/>', '<path id="e">: the element has no points'),
        ('<path id="n" d="M 0 0 L nan 0"/>', '<path id="n">: malformed path data'),
        ('<path id="w" d="hello"/>', '<path id="w">: malformed path data'),
        ('<path id="i" d="M 0 0 L 1e999 0"/>', '<path id="i">: NaN or infinite'),
        ('<polygon id="o" points="0,0 1,1 2"/>', '<polygon id="o">: malformed points data (odd'),
        ('<polyline id="t" points="0,0 1,x"/>', '<polyline id="t">: malformed points data'),
        ('<circle id="z" cx="1" cy="1" r="0"/>', '<circle id="z">: the element has no points'),
        ('<polygon id="p" points=" "/>', '<polygon id="p">: the element has no points'),
    ],
)
def test_inline_errors_name_the_element(body, expected):
    with pytest.raises(SVGError) as info:
        read_svg(svg(body))
    assert str(info.value).startswith("<svg text>: ")
    assert expected in str(info.value)


def test_root_must_be_svg_and_viewbox_must_be_sane():
    with pytest.raises(SVGError, match="root element is <html>"):
        read_svg("<html><path d='M0 0 L1 1'/></html>")
    with pytest.raises(SVGError, match="viewBox"):
        read_svg('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 0 10"><path d="M0 0 L1 1"/></svg>')


def test_max_points_limits_the_total():
    with pytest.raises(SVGError, match=r"curves.svg: <path id=\"[a-z-]+\">: .*max_points=50"):
        read_svg(DATA / "curves.svg", max_points=50)
    # a tiny tolerance is refused before the points are allocated
    with pytest.raises(SVGError, match="max_points=1000000"):
        read_svg(DATA / "curves.svg", tolerance=1e-12)
    assert read_quietly(DATA / "inkscape_layers.svg", max_points=22).n_points == 22
    assert read_quietly(svg('<polygon points="0,0 1,0 1,1"/>'), max_points=3).n_points == 3
    with pytest.raises(SVGError, match="max_points=21"):
        read_svg(DATA / "inkscape_layers.svg", max_points=21)


@pytest.mark.parametrize(
    "kwargs", [{"tolerance": 0}, {"tolerance": -1}, {"tolerance": float("nan")}, {"max_points": 0}, {"max_points": 2.5}]
)
def test_bad_arguments(kwargs):
    with pytest.raises(ValueError):
        read_svg(svg('<path d="M0 0 L1 1"/>'), **kwargs)


def test_sources_text_bytes_and_paths():
    path = DATA / "inkscape_layers.svg"
    expected = read_quietly(path)
    for source in (str(path), path, path.read_bytes(), "\n  " + path.read_text()):
        assert read_quietly(source) == expected
    assert Drawing.from_svg(path) == expected
    with pytest.raises(FileNotFoundError):
        read_svg(str(DATA / "missing.svg"))
    with pytest.raises(TypeError):
        read_svg(42)
    latin = (
        '<?xml version="1.0" encoding="ISO-8859-1"?>'
        '<svg xmlns="http://www.w3.org/2000/svg"><path id="caf\xe9" d="M0 0 L1 1"/></svg>'
    )
    assert read_quietly(latin.encode("latin-1")).n_points == 2


# ---------------------------------------------------------------------------- round trips
def assert_round_trip(d: Drawing):
    back = read_quietly(d.to_svg())
    assert back.closed == d.closed
    assert back.counts == d.counts
    for a, b in zip(back.curves, d.curves):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-6)
    for got, want in zip(back.style, d.style):
        assert got["stroke"] == want["stroke"]
        assert got["fill"] == want["fill"]
        assert got["stroke-width"] == pytest.approx(float(want["stroke-width"]), rel=1e-12)
        for key in ("opacity", "fill-opacity", "stroke-opacity"):
            assert got.get(key, 1.0) == pytest.approx(want.get(key, 1.0))


def test_round_trip_of_a_drawing():
    d = Drawing(
        [[[0, 0], [10, 0], [10, 10]], [[1.5, -2.25], [3.125, 4.0]], [[5, 5]], [[0.1, 0.2], [0.3, 0.1]]],
        closed=[True, False, False, True],
        style=[
            {"stroke": "#112233", "fill": "#abcdef", "stroke-width": 3.5, "opacity": 0.5},
            {"stroke": "none", "fill": "#ff0000", "stroke-width": 1.0, "fill-opacity": 0.25},
            {"stroke": "#000000", "fill": "none", "stroke-width": 0.125},
            {"stroke": "#00ff00", "fill": "none", "stroke-width": 2, "stroke-opacity": 0.75},
        ],
    )
    assert_round_trip(d)


colors = st.one_of(st.just("none"), st.integers(0, 0xFFFFFF).map(lambda v: f"#{v:06x}"))
coord = st.floats(-1e4, 1e4, allow_nan=False, allow_infinity=False)


@st.composite
def drawings(draw):
    curves, closed, styles = [], [], []
    for _ in range(draw(st.integers(1, 4))):
        pts = np.array(draw(st.lists(st.tuples(coord, coord), min_size=1, max_size=12)), dtype=float)
        keep = np.ones(len(pts), dtype=bool)
        keep[1:] = np.abs(np.diff(pts, axis=0)).max(axis=1) > 1e-3  # no consecutive duplicates
        pts = pts[keep]
        is_closed = draw(st.booleans())
        if is_closed and len(pts) > 1 and np.abs(pts[-1] - pts[0]).max() <= 1e-3:
            pts = pts[:-1]
        curves.append(pts)
        closed.append(is_closed)
        styles.append(
            {"stroke": draw(colors), "fill": draw(colors), "stroke-width": draw(st.floats(0.01, 50, allow_nan=False))}
        )
    return Drawing(curves, closed=closed, style=styles)


@settings(max_examples=60, deadline=None)
@given(drawings())
def test_round_trip_of_random_drawings(d):
    assert_round_trip(d)
