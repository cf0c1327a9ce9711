"""Kernel-side widget tests (no browser): serializer, JS bundling, traits, the shared-model wiring,
stale/duplicate answers and malformed messages.

Messages from the browser are delivered through ipywidgets' own comm entry points
(`_handle_custom_msg`, `set_state`), the path a real front end takes.
"""

from __future__ import annotations

import logging
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from sfwidgets.family import Family
from sfwidgets.geometry.drawing import Drawing
from sfwidgets.widgets import _assets
from sfwidgets.widgets.serialize import NDArray, array_from_json, array_to_json, pack_message

ROOT = Path(__file__).resolve().parents[1]

# ---------------------------------------------------------------------------- fixtures


def blob_drawings():
    """Three registered closed curves (a circle, a wide and a tall ellipse) plus a stroke."""
    t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    out = []
    for a, b in [(0.0, 0.0), (0.6, 0.0), (0.0, 0.8)]:
        ring = np.c_[np.cos(t) * (1 + a), np.sin(t) * (1 + b)]
        stroke = np.array([[0.0, 0.0], [0.4 + a, 0.3 + b]])
        out.append(Drawing([ring, stroke], closed=[True, False], style=[{"stroke": "#1976d2"}, {}]))
    return out


def wide_is_legal(d: Drawing) -> bool:
    return float(np.ptp(d.points[:24, 0])) < 2.9


@pytest.fixture
def fam():
    return Family(blob_drawings(), oracle=wide_is_legal)


def send(widget, content, buffers=None):
    """Deliver a custom message the way the comm does."""
    widget._handle_custom_msg(content, buffers or [])


# ---------------------------------------------------------------------------- serializer


def test_float64_round_trip_is_bit_exact():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(7, 3)) * 10.0 ** rng.integers(-300, 300, size=(7, 3))
    a[0, 0], a[0, 1], a[0, 2] = np.pi, -0.0, 5e-324
    enc = array_to_json(a)
    assert enc["dtype"] == "float64" and enc["shape"] == [7, 3]
    assert isinstance(enc["buffer"], memoryview) and enc["buffer"].nbytes == 7 * 3 * 8
    back = array_from_json({**enc, "buffer": bytes(enc["buffer"])})
    assert back.dtype == np.float64 and back.shape == (7, 3)
    assert back.tobytes() == a.tobytes()  # bit-exact, including -0.0 and the subnormal
    assert back.flags.writeable


def test_serializer_dtypes_and_errors():
    assert array_to_json(None) is None and array_from_json(None) is None
    idx = np.array([[0, 5, -1]], dtype=np.int64)
    enc = array_to_json(idx)
    assert enc["dtype"] == "int32"
    assert array_from_json(enc).tolist() == [[0, 5, -1]]
    assert array_to_json(np.array([True, False]))["dtype"] == "uint8"
    with pytest.raises(ValueError, match="does not fit in int32"):
        array_to_json(np.array([2**40]))
    with pytest.raises(TypeError, match="complex128"):
        array_to_json(np.array([1j]))
    with pytest.raises(ValueError, match="missing"):
        array_from_json({"dtype": "float64", "shape": [1]})
    with pytest.raises(ValueError, match="needs 16 bytes, got 8"):
        array_from_json({"dtype": "float64", "shape": [2], "buffer": b"\0" * 8})
    with pytest.raises(ValueError, match="dtype 'float16'"):
        array_from_json({"dtype": "float16", "shape": [1], "buffer": b"\0\0"})
    # a plain list (a client without the codec) still works
    assert array_from_json([[1, 2]]).tolist() == [[1.0, 2.0]]


def test_big_endian_input_is_sent_little_endian():
    a = np.arange(3, dtype=">f8") + 0.5
    enc = array_to_json(a)
    assert bytes(enc["buffer"]) == np.arange(3, dtype="<f8").__add__(0.5).tobytes()


def test_pack_message_indexes_buffers():
    msg, bufs = pack_message({"a": np.arange(3.0), "b": [np.ones((2, 2), np.float32), 4], "c": np.int64(7)})
    assert msg["a"] == {"dtype": "float64", "shape": [3], "buffer": 0}
    assert msg["b"][0]["buffer"] == 1 and msg["b"][1] == 4 and msg["c"] == 7
    assert [b.nbytes for b in bufs] == [24, 16]


def test_ndarray_trait_validates():
    import traitlets

    class H(traitlets.HasTraits):
        w = NDArray(ndim=1)

    h = H()
    h.w = [1, 2]
    assert h.w.dtype == np.float64 and not h.w.flags.writeable
    with pytest.raises(traitlets.TraitError, match="1-d"):
        h.w = [[1.0]]


# ---------------------------------------------------------------------------- assets / bundling


def test_bundle_inlines_modules_and_has_no_outside_imports():
    text = _assets.esm("carousel.js")
    assert "// js/codec.js" in text and "// js/svg_render.js" in text  # esbuild's module markers
    assert re.search(r"^export \{[^}]*\bas default\b", text, re.M)  # the anywidget front end
    lines = [ln for ln in text.splitlines() if ln.lstrip().startswith("import ")]
    assert lines == []
    urls = set(re.findall(r"https?://[^\s\"'`]+", text))
    assert urls <= {"http://www.w3.org/2000/svg"}, urls  # only the SVG namespace name


@pytest.mark.skipif(not (ROOT / "node_modules" / "esbuild").is_dir(), reason="esbuild is not installed (npm ci)")
def test_build_rejects_other_imports(tmp_path):
    src = tmp_path / "js"
    src.mkdir()
    (src / "codec.js").write_text("export const a = 1;\n")
    build = [
        shutil.which("node") or "node",
        str(ROOT / "scripts" / "build_js.mjs"),
        "--src",
        str(src),
        "--out",
        str(tmp_path / "out"),
    ]
    (src / "entry.js").write_text(
        'import { a } from "./codec.js";\nimport x from "https://cdn.example/x.js";\nexport default { a, x };\n'
    )
    proc = subprocess.run(build, capture_output=True, text=True, timeout=120)
    assert proc.returncode != 0 and "only imports of" in proc.stderr and "cdn.example" in proc.stderr
    (src / "entry.js").write_text('import { a as b } from "./codec.js";\nexport default { b };\n')
    subprocess.run(build, check=True, capture_output=True, text=True, timeout=120)
    text = (tmp_path / "out" / "entry.js").read_text()
    assert "import" not in text and "var a = 1" in text
    assert _assets.build_stale(tmp_path / "out", src) is None
    (src / "codec.js").write_text("export const a = 2;\n")
    assert "codec.js" in _assets.build_stale(tmp_path / "out", src)


def test_static_dir_holds_a_fresh_bundle_of_every_front_end():
    d = _assets.static_dir()
    for name in ("carousel.js", "tug_canvas.js", "correspondence.js", "importer.js", "standalone.js", "widgets.css"):
        assert (d / name).is_file()
    assert _assets.build_stale(d, ROOT / "js") is None


# ---------------------------------------------------------------------------- carousel


def test_carousel_rejects_unknown_kwargs_and_non_families(fam):
    from sfwidgets.widgets import ClassifyCarousel

    with pytest.raises(TypeError, match=r"'card'.*did you mean 'cards'"):
        ClassifyCarousel(fam, card=3)
    with pytest.raises(TypeError, match="needs a sfwidgets.Family"):
        ClassifyCarousel(object())
    with pytest.raises(ValueError, match="cards must be an integer from 1 to"):
        ClassifyCarousel(fam, cards=0)


def test_carousel_cards_follow_the_family(fam):
    from sfwidgets.widgets import ClassifyCarousel

    c = ClassifyCarousel(fam, cards=3)
    assert c.family is fam
    ids = [card["id"] for card in c.cards]
    assert ids == [q.id for q in fam.upcoming(3)] and ids[0] == fam.pending.id
    pts = array_from_json(c.cards[0]["points"])
    np.testing.assert_array_equal(pts, fam.pending.drawing.points)
    assert c.topology["counts"] == [24, 2] and c.topology["closed"] == [True, False]
    assert len(c.examples) == 3 and c.progress["answered"] == 0

    # an answer from "the browser" goes to the family, and the next cards come at once
    send(c, {"type": "answer", "id": ids[0], "legal": False})
    assert fam.answers == [(ids[0], False)]
    assert c.progress["answered"] == 1
    assert ids[0] not in [card["id"] for card in c.cards]
    assert [card["id"] for card in c.cards] == [q.id for q in fam.upcoming(3)]


def test_carousel_ignores_duplicate_and_stale_answers(fam, caplog):
    from sfwidgets.widgets import ClassifyCarousel

    c = ClassifyCarousel(fam, cards=4)
    first = c.cards[0]["id"]
    send(c, {"type": "answer", "id": first, "legal": True})
    send(c, {"type": "answer", "id": first, "legal": False})  # a double click
    assert fam.answers == [(first, True)]
    # an id the carousel never sent
    never = max(q.id for q in fam.upcoming(50)) + 1000
    assert c.apply_answer(never, True) is False
    # answering a non-first card is allowed
    second = c.cards[1]["id"]
    send(c, {"type": "answer", "id": second, "legal": True})
    assert fam.answers == [(first, True), (second, True)]


def test_two_views_share_one_family_without_double_counting(fam):
    from sfwidgets.widgets import ClassifyCarousel

    a, b = ClassifyCarousel(fam), ClassifyCarousel(fam)
    qid = a.cards[0]["id"]
    assert b.cards[0]["id"] == qid
    send(a, {"type": "answer", "id": qid, "legal": True})
    # b shows the change at once; its stale click on the same card does not count again
    assert b.progress["answered"] == 1 and qid not in [x["id"] for x in b.cards]
    send(b, {"type": "answer", "id": qid, "legal": False})
    assert fam.answers == [(qid, True)]
    # an answer given straight to the family shows in both
    fam.answer(fam.pending.id, False)
    assert a.progress["answered"] == b.progress["answered"] == 2


def test_carousel_undo_and_stale_undo(fam):
    from sfwidgets.widgets import ClassifyCarousel

    c = ClassifyCarousel(fam)
    q0 = c.cards[0]["id"]
    send(c, {"type": "answer", "id": q0, "legal": True})
    q1 = c.cards[0]["id"]
    send(c, {"type": "answer", "id": q1, "legal": False})
    send(c, {"type": "undo", "answered": 1})  # the view had not seen the second answer: stale
    assert len(fam.answers) == 2
    send(c, {"type": "undo", "answered": 2})
    assert fam.answers == [(q0, True)]
    assert c.cards[0]["id"] == q1  # the undone question is asked again
    send(c, {"type": "undo"})
    send(c, {"type": "undo"})  # nothing left: no error
    assert fam.answers == []


@pytest.mark.parametrize(
    "msg",
    [
        "answer",
        42,
        None,
        [1, 2],
        {"id": 3},
        {"type": 7},
        {"type": "answer"},
        {"type": "answer", "id": "3", "legal": True},
        {"type": "answer", "id": 3, "legal": "yes"},
        {"type": "answer", "id": True, "legal": True},
        {"type": "explode"},
    ],
)
def test_carousel_ignores_malformed_messages_with_a_warning(fam, caplog, msg):
    from sfwidgets.widgets import ClassifyCarousel

    c = ClassifyCarousel(fam)
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        send(c, msg)
    assert fam.answers == []
    assert any("ignoring" in r.getMessage() for r in caplog.records), caplog.text


def test_carousel_build_message_builds_and_reports_agreement(fam):
    from sfwidgets.widgets import ClassifyCarousel

    c = ClassifyCarousel(fam)
    fam.classify_with(budget=40)
    assert not c.progress["built"]
    send(c, {"type": "build"})
    assert fam.complex is not None and c.progress["built"]
    assert 0.0 <= c.progress["agreement"] <= 1.0
    # balanced accuracy beside it, measured on the same samples
    scores = fam.scores(n=c.agreement_samples, batch=getattr(fam, "oracle_batch", None))
    assert (c.progress["agreement"], c.progress["balanced_accuracy"]) == pytest.approx(
        (scores.agreement, scores.balanced_accuracy)
    )
    assert c.progress["complex_version"] == fam.complex_version


def test_closed_widget_stops_observing(fam):
    from sfwidgets.widgets import ClassifyCarousel

    c = ClassifyCarousel(fam)
    c.close()
    fam.answer(fam.pending.id, True)  # must not touch the closed widget
    assert c.progress["answered"] == 0


# ---------------------------------------------------------------------------- tug canvas


@pytest.fixture(scope="module")
def hands():
    import sfwidgets as sf

    return sf.examples.load("hands")


@pytest.fixture
def built(hands):
    """The bundled "hands" family with 80 questions answered and a complex built."""
    f = Family(hands.drawings, oracle=hands.oracle)
    f.classify_with(budget=80)
    f.build()
    return f


def js_weights(w, seq, **extra):
    """What the browser's codec sends for a weights update (bytes as a buffer)."""
    enc = array_to_json(np.asarray(w, dtype=np.float64))
    return {"weights": {**enc, "buffer": bytes(enc["buffer"])}, "seq": seq, **extra}


def test_tug_canvas_before_a_build_has_no_geometry(fam):
    from sfwidgets.widgets import TugCanvas

    t = TugCanvas(fam)
    assert t.geometry is None and "Build" in t.status
    assert t.sample() is None and "Build" in t.status
    with pytest.raises(TypeError, match=r"'ghost'.*did you mean 'ghosts'"):
        TugCanvas(fam, ghost=False)
    fam.build()  # the canvas follows the build
    assert t.geometry is not None and t.geometry["version"] == fam.complex_version and t.status == ""


def test_tug_canvas_geometry_is_the_image_space_exactly(built):
    from sfwidgets.widgets import TugCanvas

    t = TugCanvas(built)
    arr = built.space.tug_arrays()
    g = t.geometry
    assert g["nD"] == 3 and g["nPoints"] == built.template.n_points and g["linear"] is True
    for key in ("points", "basis", "coords"):
        got = array_from_json({**g[key], "buffer": bytes(g[key]["buffer"])})
        assert got.dtype == np.float64 and got.tobytes() == np.asarray(arr[key], dtype=np.float64).tobytes()
    sim = array_from_json({**g["simplices"], "buffer": bytes(g["simplices"]["buffer"])})
    np.testing.assert_array_equal(sim, arr["simplices"])
    cur = t.current
    np.testing.assert_array_equal(array_from_json(cur["weights"]), built.current)
    np.testing.assert_array_equal(array_from_json(cur["points"]), built.render(built.current).points)


def test_browser_weights_become_current_and_are_echoed(built):
    from sfwidgets.widgets import ComplexView, TugCanvas

    t = TugCanvas(built)
    v = ComplexView(built)
    w = built.sample(1, seed=11)[0]
    t.set_state({"weights": js_weights(w, 7)})
    np.testing.assert_array_equal(built.current, w / w.sum())
    assert t.current["seq"] == 7
    # the other widget followed at once
    x, y, z = v._xyz(built.current)
    assert v.figure.data[v_index("current")].x[0] == pytest.approx(x[0], abs=1e-12)
    # the same weights again still echo the new sequence number
    t.set_state({"weights": js_weights(w, 8)})
    assert t.current["seq"] == 8
    # a change made elsewhere shows in the canvas (seq unchanged)
    built.current = built.sample(1, seed=12)[0]
    np.testing.assert_array_equal(array_from_json(t.current["weights"]), built.current)
    assert t.current["seq"] == 8


def v_index(name):
    from sfwidgets.widgets.complex_view import T

    return T[name]


def test_browser_weights_outside_are_projected_and_bad_ones_ignored(built, caplog):
    from sfwidgets.widgets import TugCanvas

    t = TugCanvas(built)
    ids, W, status = built.sample_points()
    outside = W[(status == -1) & ~built.complex.contains(W)]
    assert len(outside)
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        t.set_state({"weights": js_weights(outside[0], 3)})
    assert "projecting" in caplog.text
    assert built.complex.contains(built.current[None])[0] and t.current["seq"] == 3
    before = np.array(built.current)
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        t.set_state({"weights": js_weights([0.7, 0.7, -0.4], 4)})  # not convex
        t.set_state({"weights": js_weights([0.5, 0.5], 5)})  # wrong length
        t.set_state({"weights": {"weights": {"dtype": "float64", "shape": [3], "buffer": b"x"}, "seq": 6}})
        t.set_state({"weights": {"seq": "7"}})
    np.testing.assert_array_equal(built.current, before)
    assert caplog.text.count("ignoring a weights update") == 4
    assert t.current["seq"] == 6  # the bad updates were still answered, so the browser never waits


def test_tug_canvas_buttons(built, caplog):
    from sfwidgets.widgets import TugCanvas

    t = TugCanvas(built, morph_steps=12)
    send(t, {"type": "sample"})
    assert built.complex.contains(built.current[None])[0]
    send(t, {"type": "reset", "index": 0})
    np.testing.assert_array_equal(built.current, t._example_weights(0))
    send(t, {"type": "morph", "to": "sample"})
    path = array_from_json(t.morph_path["weights"])
    assert path.shape == (12, 3) and built.complex.contains(path).all()
    np.testing.assert_allclose(path[0], built.current, atol=1e-12)
    pts = array_from_json(t.morph_path["points"])
    assert pts.shape == (12, built.template.n_points, 2) and pts.dtype == np.float32
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        for bad in (
            {"type": "reset", "index": 9},
            {"type": "reset"},
            {"type": "morph", "to": "x"},
            {"type": "fly"},
            "sample",
            None,
        ):
            send(t, bad)
    assert caplog.text.count("ignoring") == 6


# ---------------------------------------------------------------------------- complex view


def _updates(fig):
    """Record the trace indices of every figure update message the widget sends to the browser."""
    sent = []

    def on(change):
        if change["new"] is not None:
            msg = change["new"]
            sent.append((change["name"], msg.get("style_traces", msg.get("restyle_traces"))))

    fig.observe(
        on, names=["_py2js_update", "_py2js_restyle", "_py2js_addTraces", "_py2js_deleteTraces", "_py2js_moveTraces"]
    )
    return sent


def test_complex_view_traces_and_in_place_updates(built):
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import LABELS, TRACES, T

    v = ComplexView(built)
    assert v.family is built
    data = v.figure.data
    assert [d.name for d in data] == [LABELS[n] for n in TRACES]
    assert data[T["triangles"]].type == "mesh3d" and data[T["tetrahedra"]].type == "mesh3d"
    assert data[T["edges"]].mode == "lines" and data[T["legal"]].mode == "markers"
    counts = built.complex.counts_by_dim()
    assert len(data[T["triangles"]].i) == counts.get(2, 0) and len(data[T["tetrahedra"]].i) == 0
    ids, W, status = built.sample_points()
    assert len(data[T["legal"]].x) == (status == 1).sum() and len(data[T["illegal"]].x) == (status == -1).sum()
    # 3 drawings: a flat triangle (z = 0), corners labelled
    assert set(data[T["vertices"]].z) == {0.0}
    assert list(data[T["examples"]].text) == built.names
    traces = list(data)

    sent = _updates(v.figure)
    built.current = built.sample(1, seed=2)[0]
    assert sent == [("_py2js_update", [T["current"]])]
    sent.clear()
    built.answer(built.pending.id, True)
    # only point traces (plotly leaves out the ones whose values did not change)
    assert len(sent) == 1 and sent[0][0] == "_py2js_update" and sent[0][1]
    assert set(sent[0][1]) <= {T["legal"], T["illegal"], T["unclassified"]}
    sent.clear()
    built.build()
    assert len(sent) == 1 and sent[0][0] == "_py2js_update"
    assert {T["triangles"], T["vertices"]} <= set(sent[0][1])
    assert T["outline"] not in sent[0][1] and T["examples"] not in sent[0][1]
    assert list(v.figure.data) == traces  # same trace objects: never rebuilt


def test_complex_view_click_sets_current(built, caplog):
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import T

    v = ComplexView(built)

    def click(trace, i):
        v.figure._js2py_pointsCallback = {
            "event_type": "plotly_click",
            "points": {"xs": [0.0], "ys": [0.0], "point_indexes": [i], "trace_indexes": [T[trace]]},
        }

    vid = v.figure.data[T["vertices"]].customdata[3]
    click("vertices", 3)
    np.testing.assert_allclose(built.current, built.complex.points[vid], atol=1e-12)
    ids, W, status = built.sample_points()
    legal = W[status == 1]
    click("legal", 2)
    np.testing.assert_allclose(built.current, legal[2] / legal[2].sum(), atol=1e-12)
    before = np.array(built.current)
    illegal = W[status == -1]
    k = int(np.flatnonzero(~built.complex.contains(illegal))[0])
    with caplog.at_level(logging.WARNING, logger="sfwidgets.widgets"):
        click("illegal", k)
    np.testing.assert_array_equal(built.current, before)
    assert "outside the complex" in caplog.text and "not selected" in v.status.value


def test_boundary_faces_of_tetrahedra():
    from sfwidgets.widgets.complex_view import boundary_faces

    # two tetrahedra sharing face (1, 2, 3): 8 faces, the shared one is inside
    f = boundary_faces(np.array([[0, 1, 2, 3], [4, 3, 2, 1]]))
    assert len(f) == 6 and [1, 2, 3] not in f.tolist()
    assert sorted(map(tuple, boundary_faces(np.array([[3, 0, 2, 1]])).tolist())) == [
        (0, 1, 2),
        (0, 1, 3),
        (0, 2, 3),
        (1, 2, 3),
    ]
    assert boundary_faces(np.zeros((0, 4), dtype=int)).shape == (0, 3)


def five_drawings():
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    return [
        Drawing([np.c_[np.cos(t) * (1 + a), np.sin(t) * (1 + b)]], closed=[True])
        for a, b in [(0, 0), (0.5, 0), (0, 0.5), (0.4, 0.4), (0.8, 0.1)]
    ]


def test_complex_view_five_drawings_choose_the_spanning_four(caplog):
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import T, embedding

    f = Family(five_drawings())
    v = ComplexView(f)
    assert v.corner_select is not None and v.corner_select.value == (0, 1, 2, 3)
    E = embedding(5, [0, 1, 2, 3])
    np.testing.assert_allclose(E[4], 0.0)  # the fifth drawing sits at the centroid
    np.testing.assert_allclose(np.linalg.norm(E[0] - E[1]), 1.0)
    v.corner_select.value = (0, 1)
    assert "exactly 4" in v.status.value
    v.corner_select.value = (1, 2, 3, 4)
    assert v.status.value == ""
    ex = v.figure.data[T["examples"]]
    assert list(ex.text) == [f.names[i] for i in (1, 2, 3, 4)]
    with pytest.raises(ValueError, match="4 different drawings"):
        embedding(5, [0, 0, 1, 2])


# ---------------------------------------------------------------------------- studio


def test_studio_shares_one_family(built):
    from sfwidgets.widgets import Studio

    s = Studio(built)
    assert s.family is s.carousel.family is s.canvas.family is s.view.family is built
    assert list(s.children) == [s._top, s.view] and list(s._top.children) == [s.carousel, s.canvas]
    qid = s.carousel.cards[0]["id"]
    send(s.carousel, {"type": "answer", "id": qid, "legal": False})
    ids, W, status = built.sample_points()
    assert len(s.view.figure.data[v_index("illegal")].x) == (status == -1).sum()
    with pytest.raises(TypeError, match="valid arguments: family, cards"):
        Studio(built, card=2)
    s.close()


# ---------------------------------------------------------------------------- first state in comm_open


class RecordingComm:
    """Stands in for the kernel's comm (there is no front end in a unit test): keeps the
    comm_open data and every message sent after it."""

    opened: list = []

    def __init__(self, **kwargs):
        self.comm_id = f"rec{len(RecordingComm.opened)}"
        self.kernel = object()
        self.open_data = kwargs["data"]
        self.sent: list = []
        RecordingComm.opened.append(self)

    def on_msg(self, callback):
        pass

    def on_close(self, callback):
        pass

    def send(self, data=None, metadata=None, buffers=None):
        self.sent.append(data)

    def close(self, *args, **kwargs):
        pass


@pytest.fixture
def recording_comms(monkeypatch):
    import comm

    RecordingComm.opened = []
    monkeypatch.setattr(comm, "create_comm", RecordingComm)
    return RecordingComm.opened


def _comm_of(widget, opened):
    return next(c for c in opened if c.comm_id == widget.comm.comm_id)


def test_anywidgets_send_their_whole_first_state_in_comm_open(fam, recording_comms):
    """anywidget can lose updates that arrive while its model loads, so a widget must not open
    with trait defaults and fill them in afterwards (a TugCanvas once rendered without its geometry)."""
    from sfwidgets.widgets import ClassifyCarousel, ImportPanel, TugCanvas
    from sfwidgets.widgets.correspondence import CorrespondenceEditor

    for _ in range(12):
        q = fam.next_question()
        fam.answer(q.id, wide_is_legal(q.drawing))
    fam.build()
    canvas, carousel = TugCanvas(fam), ClassifyCarousel(fam)
    faces = [Path(__file__).parent / "data" / "import" / f"face-{c}.svg" for c in "ab"]
    panel = ImportPanel(faces)
    editor = CorrespondenceEditor(panel.session)
    for widget, keys in [
        (canvas, ("geometry", "current", "topology", "examples", "names")),
        (carousel, ("cards", "topology", "examples", "progress")),
        (panel.view, ("cards", "summary", "palette")),
        (editor, ("drawings", "arrangement", "palette")),
    ]:
        c = _comm_of(widget, recording_comms)
        updates = [m for m in c.sent if m and m.get("method") == "update"]
        assert not updates, (
            f"{type(widget).__name__} sent updates right after comm_open: {[sorted(m['state']) for m in updates]}"
        )
        state = c.open_data["state"]
        for key in keys:
            assert key in state, f"{type(widget).__name__}: {key} missing from comm_open"
            assert state[key] not in (None, [], {}), f"{type(widget).__name__}: {key} opened empty ({state[key]!r})"
    assert _comm_of(canvas, recording_comms).open_data["buffer_paths"], "the geometry's arrays travel as buffers"


def test_complex_view_figure_opens_with_the_whole_first_figure(fam, recording_comms):
    """The 3-D view's FigureWidget is drawn whole before it becomes a widget: plotly sends that
    first figure as its own full state (its constructor's one update), with no restyle deltas."""
    from sfwidgets.widgets import ComplexView
    from sfwidgets.widgets.complex_view import T

    for _ in range(12):
        q = fam.next_question()
        fam.answer(q.id, wide_is_legal(q.drawing))
    fam.build()
    view = ComplexView(fam)
    c = _comm_of(view.figure, recording_comms)
    # (plotly's own constructor re-sends its whole state; no delta may depend on arriving)
    deltas = [k for m in c.sent if m and m.get("method") == "update" for k in m["state"] if k.startswith("_py2js")]
    assert not deltas, f"the first figure was sent as deltas: {deltas}"
    sent_data = [m["state"]["_widget_data"] for m in c.sent if m and "_widget_data" in m.get("state", {})]
    data = sent_data[-1] if sent_data else c.open_data["state"]["_widget_data"]
    assert len(data) == len(T)
    assert len(data[T["current"]]["x"]) == 1
    for name in ("legal", "illegal"):
        assert len(data[T[name]]["x"]) == len(view._sample_w[name])
    assert len(view._sample_w["legal"]) + len(view._sample_w["illegal"]) >= 12
    assert len(data[T["tetrahedra" if fam.n_d == 4 else "triangles"]]["x"]) > 0
    # later changes go out as deltas
    n_sent = len(c.sent)
    fam.current = fam.complex.points[fam.complex.simplex_array[0, 0]]
    assert any(k.startswith("_py2js") for m in c.sent[n_sent:] if m for k in m.get("state", {}))
