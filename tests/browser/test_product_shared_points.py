"""A ProductFamily whose parts share points, tugged in a real JupyterLab: dragging a shared point
moves every owning part's copy of it (the face outline belongs to both the eyes and the mouth
part), and the browser draws the point at its owners' mean, as Python's render does."""

from __future__ import annotations

from pathlib import Path

TESTS = str(Path(__file__).resolve().parents[1])  # the kernel imports the test drawings from here
TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"

# Four faces whose outlines differ (wide, tall, round...), so an outline point can be tugged;
# the outline (curve 0) is in both parts: eyes = outline + two eyes, mouth = outline + mouth.
SETUP = f"""import sys
sys.path.insert(0, {TESTS!r})
import numpy as np
import sfwidgets as sf
from test_product import S, ring, eye, mouth, FACE, EYE, LIPS
from sfwidgets.composite import ProductFamily
SHAPES = [(2.6, 3.0), (3.2, 2.6), (2.2, 3.4), (2.9, 2.9)]
KINDS = [("open", "smile"), ("squint", "frown"), ("happy", "open"), ("open", "smirk")]
faces = [sf.Drawing([S * ring(0, 0, rx, ry, 20), S * eye(-1.1, e), S * eye(1.1, e), S * mouth(m)],
                    closed=True, style=[FACE, EYE, EYE, LIPS]) for (rx, ry), (e, m) in zip(SHAPES, KINDS)]
p = ProductFamily.from_drawings(faces, [[0, 1, 2], [0, 3]], oracles=[lambda d: True, lambda d: True],
                                names=["eyes", "mouth"], max_level=2)
p.classify_with(budget=400)
p.build()
# the parts start at different weights, so the two copies of an outline point differ
p.current = p.join([np.full(4, 0.25), np.array([0.1, 0.1, 0.7, 0.1])])
"""


def test_dragging_a_shared_point_moves_every_owners_copy(lab):
    page, k = lab.run_notebook(
        "product_shared.ipynb", [SETUP, "from sfwidgets.widgets import TugCanvas\nt = TugCanvas(p)\nt"]
    )
    w = lab.widget("sfw-tug")
    page.wait_for_function(
        f"() => {TUG}.dataset.geometryVersion !== undefined && {TUG}.dataset.factors === '2'", timeout=20_000
    )
    assert k.value("bool(p.has_shared_points)") is True

    # the shared outline point that moves most between the start and face 1; the goal is halfway
    k.run("""
w0 = np.array(p.current)
eyes0, mouth0 = (np.array(x) for x in p.split(w0))
P = p.render(w0).points
shared = [i for i in range(p.template.n_points) if len(p.owners(i)) == 2]
d = np.linalg.norm(faces[1].points[shared] - P[shared], axis=1)
q = shared[int(np.argmax(d))]
P0, goal = P[q], 0.5 * (P[q] + faces[1].points[q])
def copies(wc):  # each owner's own copy of whole point q, as its part renders it
    return [p.parts[s].render(p.split(wc)[s]).points[j].tolist() for s, j in p.owners(q)]
""")
    assert k.value("len(p.owners(q))") == 2
    # the browser draws the shared point where Python does: at the mean of the two copies
    drawn = page.evaluate(f"(q) => Array.from({TUG}.sfw.current.points.slice(2 * q, 2 * q + 2))", k.value("q"))
    assert max(abs(a - b) for a, b in zip(drawn, k.value("P0.tolist()"))) < 1e-6
    start_copies = k.value("copies(w0)")
    assert max(abs(a - b) for a, b in zip(*start_copies)) > 1.0  # the copies differ at the start

    # a real drag of the shared point toward the goal
    P0, goal = k.value("P0.tolist()"), k.value("goal.tolist()")

    def screen(xy):
        return page.evaluate(f"([x, y]) => {TUG}.sfw.toScreen(x, y)", list(xy))

    before = int(w.get_attribute("data-sent-seq"))
    page.mouse.move(*screen(P0))
    page.mouse.down()
    page.mouse.move(*screen(goal), steps=15)
    page.mouse.up()
    page.wait_for_function(
        f"() => {{ const r = {TUG}; return Number(r.dataset.sentSeq) > {before}"
        f" && r.dataset.sentSeq === r.dataset.echoSeq; }}",
        polling="raf",
        timeout=20_000,
    )
    assert int(w.get_attribute("data-drag-point")) == k.value("q")
    res = k.value("""dict(eyes_moved=float(np.abs(p.split(p.current)[0] - eyes0).sum()),
        mouth_moved=float(np.abs(p.split(p.current)[1] - mouth0).sum()),
        inside=bool(p.contains(np.array(p.current)[None])[0]),
        d0=[float(np.linalg.norm(np.array(c) - goal)) for c in copies(w0)],
        d1=[float(np.linalg.norm(np.array(c) - goal)) for c in copies(p.current)])""")
    # both owning parts moved, and each one's copy of the point came to the pointer (not only
    # the first owner's, with the other copy left behind and the drawn mean halfway)
    assert res["eyes_moved"] > 1e-6 and res["mouth_moved"] > 1e-6, res
    assert res["inside"], res
    for d0, d1 in zip(res["d0"], res["d1"]):
        assert d1 < 0.2 * d0, res
    # what the browser shows is what Python holds and renders
    shown = [float(x) for x in w.get_attribute("data-weights").split(",")]
    assert shown == k.value("p.current.tolist()")
    drawn = page.evaluate(f"() => Array.from({TUG}.sfw.current.points)")
    expect = k.value("p.render(p.current).points.ravel().tolist()")
    assert max(abs(a - b) for a, b in zip(drawn, expect)) < 1e-6

    # one whole-drawing tug step of the shared point (what a drag frame computes and draws),
    # browser against Python: both owners move, and the drawing has the point at their mean
    case = k.value("""(lambda w1: dict(w=w0.tolist(), q=int(q), target=goal.tolist(), expect=w1.tolist(),
        points=p.render(w1).points.ravel().tolist()))(p.tug(w0, int(q), goal))""")
    got = page.evaluate(f"(c) => {TUG}.sfw.tugWhole(c.w, c.q, c.target)", case)
    assert got is not None
    assert max(abs(a - b) for a, b in zip(got["weights"], case["expect"])) <= 1e-9, (case, got)
    assert max(abs(a - b) for a, b in zip(got["points"], case["points"])) <= 1e-6
