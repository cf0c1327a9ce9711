"""Static SVG figures (sfwidgets.figures): valid SVG, the expected elements, colours and values."""

import base64
import json
import math
import re
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from defusedxml import ElementTree as ET
from shapely.geometry import Polygon

import sfwidgets as sf
from sfwidgets import figures as F
from sfwidgets.complex import SimplicialComplex
from sfwidgets.geometry.subdivision import subdivision_level

NS = "{http://www.w3.org/2000/svg}"


def parse(fig):
    assert isinstance(fig, F.SVGFigure)
    root = ET.fromstring(fig.svg)
    assert root.tag == NS + "svg"
    return root


def by_class(root, tag, cls):
    """Elements <tag> whose class attribute holds every word of cls."""
    words = set(cls.split())
    return [e for e in root.iter(NS + tag) if words <= set(e.get("class", "").split())]


@pytest.fixture(scope="module")
def hands():
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings, strategy="paper", oracle=ex.oracle)
    fam.classify_with(budget=42)  # levels 1..3 complete
    fam.build()
    return ex, fam


def test_simplex_figure_samples_region_and_inbetweens(hands):
    ex, fam = hands
    W = np.array([(0.5, 0.5, 0.0), (0.0, 0.5, 0.5), (0.5, 0.0, 0.5), (1 / 3, 1 / 3, 1 / 3)])
    fig = F.simplex_figure(fam, inbetweens=W, oracle=ex.oracle)
    root = parse(fig)
    ids, _, status = fam.sample_points(3)
    assert len(by_class(root, "circle", "sample")) == len(ids) == 45
    assert len(by_class(root, "circle", "sample legal")) == int((status > 0).sum())
    assert len(by_class(root, "circle", "sample illegal")) == int((status < 0).sum())
    assert len(by_class(root, "rect", "thumb example")) == 3
    inb = by_class(root, "rect", "thumb inbetween")
    truth = [ex.oracle(d) for d in fam.render_drawings(W)]
    assert [("legal" in e.get("class").split()) for e in inb] == truth
    assert {e.get("stroke") for e in inb if "illegal" in e.get("class")} <= {F.COLORS["illegal"]}
    assert len(by_class(root, "line", "arrow")) == 3 + len(W)
    # each thumbnail holds a copy of the drawing: 2 curves per hands drawing
    assert len(root.findall(f".//{NS}g/{NS}polygon")) == 2 * (3 + len(W))
    assert fig.svg == F.simplex_figure(fam, inbetweens=W, oracle=ex.oracle).svg  # deterministic


def _path_area(d: str) -> float:
    """Area of an even-odd filled path of closed rings: rings nested an odd number of times are holes."""
    rings = [
        np.array([[float(v) for v in p.split(",")] for p in re.findall(r"-?[\d.]+,-?[\d.]+", ring)])
        for ring in d.split("Z")
        if ring.strip()
    ]
    polys = [Polygon(r) for r in rings]
    area = 0.0
    for i, p in enumerate(polys):
        depth = sum(q.contains(p.representative_point()) for j, q in enumerate(polys) if j != i)
        area += p.area * (-1) ** depth
    return area


def test_simplex_figure_region_area_matches_the_complex(hands):
    _, fam = hands
    root = parse(F.simplex_figure(fam, examples=False, samples=False))
    (region,) = by_class(root, "path", "region")
    assert region.get("fill-rule") == "evenodd"
    (outline,) = by_class(root, "polygon", "outline")
    tri = np.array([[float(v) for v in p.split(",")] for p in outline.get("points").split()])
    cx = fam.complex
    legal_share = cx.volumes[cx.sizes == 3].sum() / (math.sqrt(3) / 2)  # the full 2-simplex of weights
    assert _path_area(region.get("d")) / Polygon(tri).area == pytest.approx(legal_share, rel=2e-3)


def test_simplex_figure_rejects_four_drawings():
    ex = sf.examples.load("flowers")
    fam = sf.Family(ex.drawings, strategy="paper")
    with pytest.raises(ValueError, match="complex_figure"):
        F.simplex_figure(fam)
    with pytest.raises(ValueError, match="build"):
        F.complex_figure(fam)


def test_subdivision_figure_triangle_points_per_level():
    root = parse(F.subdivision_figure(2, 2))
    old, new = by_class(root, "circle", "point old"), by_class(root, "circle", "point new")
    # levels 0, 1, 2 have 3, 6, 15 points; the new ones are the midpoints born at that level
    assert len(old) + len(new) == 3 + 6 + 15
    assert len(new) == 0 + 3 + 9
    assert [t.text for t in root.iter(NS + "text") if t.text.startswith("level")] == ["level 0", "level 1", "level 2"]


def test_subdivision_figure_tetrahedron_edges():
    root = parse(F.subdivision_figure(3, [0, 1]))
    per_level = {}
    for p in by_class(root, "path", "edges"):
        per_level[p.get("data-level")] = per_level.get(p.get("data-level"), 0) + p.get("d").count("M")
    # level 1: 6 edges halved (12), 3 new edges on each of the 4 faces (12), one inner diagonal
    assert per_level == {"0": 6, "1": 25}
    assert not list(root.iter(NS + "circle"))  # points left out for clarity
    with pytest.raises(ValueError, match="d=4"):
        F.subdivision_figure(4, 1)


def _level1_status():
    lv = subdivision_level(2, 1)
    num = lv.numerators  # over 2
    status = np.zeros(len(num))
    corner = (num == 2).any(axis=1)
    status[corner & (num[:, 0] == 2)] = 1
    status[corner & (num[:, 1] == 2)] = 1
    status[corner & (num[:, 2] == 2)] = -1
    return num, status


def test_diffusion_figure_values_by_hand():
    num, status = _level1_status()
    root = parse(F.diffusion_figure(status, d=2, level=1, iterations=2))
    vals = {
        (int(c.get("data-iteration")), int(c.get("data-point"))): float(c.get("data-value"))
        for c in by_class(root, "circle", "value")
    }
    m01 = int(np.flatnonzero((num[:, 0] == 1) & (num[:, 1] == 1))[0])
    m02 = int(np.flatnonzero((num[:, 0] == 1) & (num[:, 2] == 1))[0])
    # every midpoint of level 1 has 4 neighbours: two corners and the other two midpoints
    assert vals[(1, m01)] == pytest.approx(round(math.tanh(0.5), 2))
    assert vals[(1, m02)] == 0
    assert vals[(2, m02)] == pytest.approx(round(math.tanh((1 - 1 + math.tanh(0.5) + 0) / 4), 2))
    known = by_class(root, "circle", "value known")
    assert len(known) == 2 * 3
    assert {c.get("fill") for c in known if float(c.get("data-value")) < 0} == {"#d62728"}
    (ring,) = by_class(root, "circle", "next")
    assert int(ring.get("data-point")) != m01  # the most uncertain point, not the nearly legal one


def test_diffusion_figure_checks_its_input(hands):
    _, fam = hands
    with pytest.raises(ValueError, match="one entry per level-2 point"):
        F.diffusion_figure(np.zeros(7), d=2, level=2)
    with pytest.raises(ValueError, match="needs d= and level="):
        F.diffusion_figure(np.zeros(6))
    root = parse(F.diffusion_figure(fam, level=3))
    assert len(by_class(root, "circle", "value")) == 4 * 45


def _tet_complex(simplices, extra_points=()):
    pts = np.vstack([np.eye(4), np.asarray(extra_points, dtype=float).reshape(-1, 4)])
    return SimplicialComplex(pts, simplices)


def test_complex_figure_front_faces_of_opposite_views_add_up():
    cx = _tet_complex([(0, 1, 2, 3)])
    for az, el in [(24, 16), (70, -35), (200, 50)]:
        a = parse(F.complex_figure(cx, view=(az, el)))
        b = parse(F.complex_figure(cx, view=(az + 180, -el)))
        n_a, n_b = len(by_class(a, "polygon", "face")), len(by_class(b, "polygon", "face"))
        assert 1 <= n_a <= 3 and n_a + n_b == 4


def test_complex_figure_colours_legend_and_painters_order():
    # a small tetrahedron near drawing 1, a triangle near drawing 2, an edge, a lone point
    c = lambda w: np.asarray(w, float) / np.sum(w)  # noqa: E731
    extra = [
        c([8, 1, 1, 1]),
        c([6, 3, 1, 1]),
        c([6, 1, 3, 1]),
        c([6, 1, 1, 3]),
        c([1, 8, 1, 1]),
        c([1, 6, 3, 1]),
        c([1, 6, 1, 3]),
        c([1, 1, 8, 1]),
        c([1, 1, 1, 8]),
    ]
    cx = _tet_complex([(4, 5, 6, 7), (8, 9, 10), (11, 12), (3,)], extra)
    fig = F.complex_figure(cx, view=(24, 16))
    root = parse(fig)
    faces = by_class(root, "polygon", "face")
    (tri,) = by_class(root, "polygon", "triangle")
    (edge,) = by_class(root, "line", "edge")
    assert len(by_class(root, "circle", "vertex")) == 1
    assert edge.get("stroke") == F.COLORS["edges"]
    assert fig.info["faces"] == len(faces) >= 1
    blues = {f.get("fill") for f in faces}
    assert all(int(h[5:7], 16) > int(h[1:3], 16) for h in blues)  # blue dominates red
    assert int(tri.get("fill")[3:5], 16) > int(tri.get("fill")[1:3], 16)  # green dominates red
    legend = [t.text for t in root.iter(NS + "text")]
    assert {"tetrahedra (1)", "triangles (1)", "edges (1)", "points (1)"} <= set(legend)
    # painter's order: whichever of the tetrahedron and the triangle is nearer is drawn later
    for view in [(24, 16), (204, -16), (120, 10), (300, 40)]:
        basis = F.views.view_basis(view)
        depth = F.views.project3(np.array([c([8, 1, 1, 1]), c([1, 8, 1, 1])]) @ F.views.TETRA, basis)[1]
        doc = list(parse(F.complex_figure(cx, view=view)).iter())
        first_face = min(doc.index(e) for e in by_class(doc[0], "polygon", "face"))
        tri_pos = doc.index(by_class(doc[0], "polygon", "triangle")[0])
        assert (tri_pos > first_face) == (depth[1] > depth[0])


def shapely_area(rings):
    import shapely

    return shapely.Polygon(rings[0], rings[1:]).area


def test_complex_figure_three_drawings_and_paths(hands):
    _, fam = hands
    w = fam.complex.points[:2]
    root = parse(F.complex_figure(fam, paths=[(w, "#123456", "4 2")], marks=[(w[0], "A")]))
    # the triangles are drawn as the region they cover: same area, no triangle elements
    assert not by_class(root, "polygon", "triangle")
    regions = by_class(root, "path", "region")
    assert regions and all(r.get("fill-rule") == "evenodd" for r in regions)
    tri = fam.complex.simplex_array[fam.complex.sizes == 3, :3]
    T = fam.complex.points[tri] @ np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(0.75)]])
    area = 0.5 * np.abs(np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])).sum()
    rings = F.complexes.union_rings(T)
    assert rings and sum(shapely_area(r) for r in rings) == pytest.approx(area, rel=1e-9)
    (path,) = by_class(root, "polyline", "path")
    assert path.get("stroke") == "#123456" and path.get("stroke-dasharray") == "4 2"
    assert "A" in [t.text for t in root.iter(NS + "text")]
    with pytest.raises(ValueError, match="azimuth, elevation"):
        F.complex_figure(_tet_complex([(0, 1, 2, 3)]), view="front")


def test_strip_frames_handles_arrows_and_rounding():
    ex = sf.examples.load("flowers")
    ds = ex.drawings
    W = np.array([[0.3, 0.3, 0.2, 0.2]])
    odd = ds[0].with_points(np.einsum("kd,dnc->knc", W, ex.points)[0] + 1e-7)
    fig = F.strip(
        ds + [odd],
        labels=list("abcde"),
        legal=[True, False, None, True, None],
        handles=[(200, 200), None, None, None, None],
        arrows=[((200, 200), (150, 250)), None, None, None, None],
    )
    root = parse(fig)
    curves = [e for e in root.iter() if e.tag in (NS + "polygon", NS + "polyline") and e.get("data-curve")]
    assert len(curves) == 5 * len(ds[0].curves)
    assert len(by_class(root, "rect", "frame legal")) == 2 and len(by_class(root, "rect", "frame illegal")) == 1
    assert len(by_class(root, "circle", "handle")) == 1 and len(by_class(root, "line", "drag")) == 1
    numbers = re.findall(r"-?\d+\.\d+", " ".join(e.get("points") for e in curves))
    assert numbers and max(len(n.split(".")[1]) for n in numbers) <= F.DECIMALS
    with pytest.raises(ValueError, match="labels has 2 entries for 5 drawings"):
        F.strip(ds + [odd], labels=["a", "b"])


def test_side_by_side_and_repr():
    a = F.subdivision_figure(2, 1)
    b = F.subdivision_figure(3, 1)
    row = F.side_by_side([a, b], gap=10, labels=["triangle", "tetrahedron"])
    root = parse(row)
    assert len(root.findall(NS + "svg")) == 2
    assert row.width == a.width + b.width + 10
    assert "0x" not in repr(row) and repr(row).startswith("SVGFigure")
    assert row._repr_svg_() == row.svg
    with pytest.raises(TypeError, match="not an SVGFigure"):
        F.side_by_side([a, "b"])


def test_legends_wrap_inside_narrow_figures(hands):
    _, fam = hands
    for fig, rows in ((F.simplex_figure(fam, size=260, examples=False), 2), (F.complex_figure(fam, size=150), 2)):
        root = parse(fig)
        texts = [t for t in root.iter(NS + "text") if t.get("class") == "legend"]
        assert texts
        # a generous width estimate per character: every entry ends inside the figure
        assert all(float(t.get("x")) + 0.56 * float(t.get("font-size")) * len(t.text) <= fig.width for t in texts)
        assert all(float(t.get("y")) <= fig.height for t in texts)
        assert len({t.get("y") for t in texts}) >= rows  # it needed a second row


def test_simplex_figure_of_an_adaptive_family_shows_answers_and_open_points():
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings, oracle=ex.oracle)  # adaptive: few questions, deep levels
    fam.classify_with(budget=60)
    fam.build()
    root = parse(F.simplex_figure(fam, examples=False))
    dots = by_class(root, "circle", "sample")
    ids, _, status = fam.sample_points()
    assert len(by_class(root, "circle", "sample unknown")) == int((status == 0).sum())
    assert len(dots) == len(ids)
    assert set(int(i) for i, _ in fam.answers) <= set(ids.tolist())  # every answer is drawn
    assert len(F.simplex_figure(fam).svg) < 100_000


def png_size_and_pixels(png: bytes) -> tuple[tuple[int, int], bytes]:
    """(width, height) from a PNG's header and its decompressed image data (filter bytes included)."""
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    pos, size, data = 8, None, b""
    while pos < len(png):
        (length,), kind = struct.unpack(">I", png[pos : pos + 4]), png[pos + 4 : pos + 8]
        body = png[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            size = struct.unpack(">II", body[:8])
        elif kind == b"IDAT":
            data += body
        pos += 12 + length
    return size, zlib.decompress(data)


def test_a_figure_is_also_a_png_of_its_size_for_untrusted_notebooks(hands):
    """JupyterLab shows image/svg+xml only in a trusted notebook, image/png in any: each figure gives both."""
    _, fam = hands
    fig = F.complex_figure(fam, size=200)
    size, pixels = png_size_and_pixels(fig._repr_png_())
    assert size == (round(fig.width), round(fig.height))
    assert any(pixels)  # something is drawn (a blank transparent canvas is all zeros)
    ours = F.side_by_side([fig, F.subdivision_figure(2, levels=1)])
    assert png_size_and_pixels(ours._repr_png_())[0] == (round(ours.width), round(ours.height))


def test_side_by_side_nests_figures_made_from_text():
    text = (
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 40 20" width="40" height="20">'
        '<rect x="1" y="2" width="3" height="4" fill="red"/></svg>'
    )
    row = F.side_by_side([F.SVGFigure(text, 40, 20), F.subdivision_figure(2, levels=0, panel=60)])
    root = parse(row)
    nested = root.findall(NS + "svg")
    assert len(nested) == 2 and nested[0].find(NS + "rect").get("fill") == "red"
    assert float(nested[1].get("x")) == 40 + 12


@pytest.mark.parametrize(
    "name",
    [
        "00-quickstart",
        "fig1-hands",
        "fig2-subdivision",
        "fig3-diffusion",
        "fig4-complexes",
        "fig6-operations",
        "glyphs",
        "import",
    ],
)
def test_stored_figures_show_in_an_untrusted_notebook(name):
    """Every stored figure of the notebook carries a PNG beside its SVG (JupyterLab's rendermime marks
    image/svg+xml unsafe: an untrusted notebook would show the figure's repr text instead)."""
    nb = json.loads((Path(__file__).resolve().parents[1] / "notebooks" / f"{name}.ipynb").read_text("utf-8"))
    figures = [
        o["data"]
        for c in nb["cells"]
        if c["cell_type"] == "code"
        for o in c.get("outputs", [])
        if "".join(o.get("data", {}).get("text/plain", "")).startswith("SVGFigure")
    ]
    assert figures, f"{name}: no stored figure"
    for data in figures:
        assert "image/svg+xml" in data and "image/png" in data
        png = base64.b64decode("".join(data["image/png"]))
        match = re.search(r"\((\d+(?:\.\d+)?) x (\d+(?:\.\d+)?) px\)", "".join(data["text/plain"]))
        assert png_size_and_pixels(png)[0] == (round(float(match[1])), round(float(match[2])))


def test_drawings_questions_and_widget_snapshots_are_pngs_too(hands):
    """Whatever shows an SVG in a notebook also gives a PNG (an untrusted notebook shows only that)."""
    from sfwidgets.widgets import TugCanvas

    ex, fam = hands
    drawing = ex.drawings[0]
    for shown in (drawing, fam.next_question()):
        size, pixels = png_size_and_pixels(shown._repr_png_())
        assert size[0] > 100 and any(pixels)
    data = TugCanvas(fam)._repr_mimebundle_()
    data = data[0] if isinstance(data, tuple) else data
    assert "image/svg+xml" in data and png_size_and_pixels(base64.b64decode(data["image/png"]))[0][0] > 100


def test_every_stored_svg_output_has_a_png_beside_it():
    notebooks = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
    svg_outputs = 0
    for path in notebooks:
        nb = json.loads(path.read_text("utf-8"))
        for c in nb["cells"]:
            for o in c.get("outputs", []) if c["cell_type"] == "code" else []:
                if "image/svg+xml" in o.get("data", {}):
                    svg_outputs += 1
                    assert "image/png" in o["data"], f"{path.name}: an SVG output without a PNG: {c['source'][:80]!r}"
    assert svg_outputs > 20
