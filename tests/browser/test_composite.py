"""Composite families in a real JupyterLab: a nine-drawing UnionFamily authored subset by subset in
the carousel, and a two-part face ProductFamily tugged on its whole drawing in the TugCanvas."""

from __future__ import annotations

from pathlib import Path

TESTS = str(Path(__file__).resolve().parents[1])  # the kernel imports the test drawings from here
CAR = "document.querySelector(\"[data-testid='sfw-carousel']\")"
TUG = "document.querySelector(\"[data-testid='sfw-tug']\")"


def _wait_answered(page, n: int) -> None:
    page.wait_for_function(f"() => {CAR}.dataset.answered === '{n}'", polling="raf", timeout=20_000)


def test_union_authored_subset_by_subset_in_the_carousel(lab):
    page, k = lab.run_notebook(
        "union_carousel.ipynb",
        [
            f"import sys\nsys.path.insert(0, {TESTS!r})\n"
            "from test_union import DRAWINGS, RULE, SUBSETS\n"
            "from sfwidgets.composite import UnionFamily\n"
            "u = UnionFamily(DRAWINGS, subsets=SUBSETS, oracle=RULE.check, max_level=3)",
            "from sfwidgets.widgets import ClassifyCarousel\nc = ClassifyCarousel(u, cards=3)\nc",
            "from sfwidgets.widgets import TugCanvas\nt = TugCanvas(u, size=300)\nt",
        ],
    )
    w = lab.widget("sfw-carousel")
    select = w.get_by_label("Subset", exact=True)
    labels = [o.strip() for o in select.locator("option").all_inner_texts()]
    assert labels == k.value("u.member_labels()") and len(labels) == 4
    assert w.get_attribute("data-member") == str(k.value("c.member"))

    def choose(m: int) -> None:
        select.select_option(label=labels[m])
        cards = k.value(f"[u.question_id({m}, q.id) for q in u.families[{m}].upcoming(3)]")
        page.wait_for_function(
            f"(ids) => {CAR}.dataset.member === '{m}' && {CAR}.dataset.cards === ids.join(',')",
            arg=cards,
            polling="raf",
            timeout=20_000,
        )
        assert k.value("c.member") == m
        # the examples are the subset's four drawings
        assert w.locator(".sfw-card-example").count() == 4

    given: dict[int, list] = {}
    for m, answers in ((2, (True, False, True)), (0, (False, True))):
        choose(m)
        n = int(w.get_attribute("data-answered"))
        for legal in answers:
            qid = int(w.locator("[data-testid='sfw-big-card']").get_attribute("data-qid"))
            w.get_by_role("button", name="Legal" if legal else "Illegal", exact=True).click()
            n += 1
            _wait_answered(page, n)
            given.setdefault(m, []).append([qid, legal])

    # kernel side: every answer is in the subset it was given in, under that subset's own id
    for m, pairs in given.items():
        got = k.value(f"[[list(u.member_question(q)), l] for q, l in {pairs!r}]")
        assert all(s == m for (s, _), _ in got), got
        member_answers = k.value(f"[[int(a), bool(b)] for a, b in u.families[{m}].answers]")
        for (_, local), legal in got:
            assert [local, legal] in member_answers

    # undo: the union's last answer (the last one given in subset 0) comes back
    last_qid, _ = given[0][-1]
    n = int(w.get_attribute("data-answered"))
    w.get_by_role("button", name="Undo", exact=True).click()
    _wait_answered(page, n - 1)
    assert k.value(f"any(q == {last_qid} for q, _ in u.answers)") is False
    assert int(w.locator("[data-testid='sfw-big-card']").get_attribute("data-qid")) == last_qid

    # the tug canvas on the whole union: one geometry over all nine drawings (the merged complex);
    # the browser's tug step from subset 0 toward drawing 4's nose is Python's (which crosses
    # into subset 1 through the shared edge (2, 3): test_union.py)
    k.run("import numpy as np\nu.classify_with(budget=90)\nu.build()")
    page.wait_for_function(
        f"() => {TUG} && {TUG}.dataset.geometryVersion === '{k.value('u.complex_version')}'", timeout=20_000
    )
    case = k.value("""(lambda start: dict(w=start.tolist(), target=DRAWINGS[4].points[14].tolist(),
        expect=u.tug(start, 14, DRAWINGS[4].points[14]).tolist()))(0.5 * np.eye(9)[1] + 0.5 * np.eye(9)[2])""")
    got = page.evaluate(f"(c) => {TUG}.sfw.tugWhole(c.w, 14, c.target)", case)
    assert got is not None and page.evaluate(f"() => {TUG}.dataset.factors") == "1"
    assert max(abs(a - b) for a, b in zip(got["weights"], case["expect"])) <= 1e-9
    assert k.value(f"bool(u.contains(np.array([{got['weights']!r}]))[0])") is True


def test_product_face_tugged_on_the_whole_drawing(lab):
    page, k = lab.run_notebook(
        "product_tug.ipynb",
        [
            f"import sys\nsys.path.insert(0, {TESTS!r})\n"
            "import numpy as np\nimport sfwidgets as sf\n"
            "from test_product import EYES, MOUTHS, EYE_RULE, MOUTH_RULE\n"
            "from sfwidgets.composite import ProductFamily\n"
            "eyes = sf.Family(EYES, oracle=EYE_RULE.check, max_level=3)\n"
            "mouth = sf.Family(MOUTHS, oracle=MOUTH_RULE.check, max_level=3)\n"
            "p = ProductFamily([eyes, mouth], names=['eyes', 'mouth'])\n"
            "p.classify_with(budget=120)\np.build()\n"
            "import networkx as nx\n"
            "def centre(part, j):  # a top-dimensional simplex's centroid in the largest component: well inside\n"
            "    cx = part.complex\n"
            "    big = max(nx.connected_components(cx.adjacency), key=len)\n"
            "    top = [int(i) for i in np.flatnonzero(cx.sizes == cx.sizes.max()) if int(i) in big]\n"
            "    return cx.simplex_points(top[(7 * j) % len(top)]).mean(axis=0)\n"
            "p.current = p.join([centre(eyes, 0), centre(mouth, 0)])",
            "from sfwidgets.widgets import TugCanvas\nt = TugCanvas(p)\nt",
        ],
    )
    w = lab.widget("sfw-tug")
    page.wait_for_function(
        f"() => {TUG}.dataset.geometryVersion !== undefined && {TUG}.dataset.factors === '2'", timeout=20_000
    )

    # 1) the browser's whole-drawing tug step equals Python's ProductFamily.tug (both factors)
    cases = k.value("""(lambda rng: [dict(w=w.tolist(), p=int(q), target=tgt.tolist(), expect=p.tug(w, int(q), tgt).tolist(),
            points=p.render(p.tug(w, int(q), tgt)).points.ravel().tolist())
        for w, q, tgt in [(w, q, p.render(w).points[q] + rng.normal(scale=s, size=2))
                          for w, q, s in zip([p.join([centre(eyes, j), centre(mouth, j + 3)]) for j in range(6)],
                                             rng.integers(0, p.template.n_points, 6), [2, 5, 10, 20, 40, 200])]])(
        np.random.default_rng(3))""")
    got = page.evaluate(f"(cases) => cases.map(c => {TUG}.sfw.tugWhole(c.w, c.p, c.target))", cases)
    for c, g in zip(cases, got):
        assert g is not None
        assert max(abs(a - b) for a, b in zip(g["weights"], c["expect"])) <= 1e-9, (c, g)
        assert max(abs(a - b) for a, b in zip(g["points"], c["points"])) <= 1e-6

    # 2) a real drag of a mouth point toward where a legal morph of the mouth takes it
    k.run("""
w0 = np.array(p.current)
eyes0, mouth0 = (np.array(x) for x in p.split(w0))
P = p.render(w0).points
mouth_points = p.part_point_indices(1)
for j in range(1, 40):
    try:
        path = mouth.morph(mouth0, centre(mouth, j), steps=21)
    except ValueError:
        continue
    Q = p.render(p.with_member(1, path[-1], w0)).points  # a legal mouth: reachable by tugging
    d = np.linalg.norm(Q[mouth_points] - P[mouth_points], axis=1)
    if d.max() > 6.0:
        q = int(mouth_points[np.argmax(d)])
        P0, goal = P[q], Q[q]
        break
""")
    P0, goal = k.value("P0.tolist()"), k.value("goal.tolist()")
    screen = lambda xy: page.evaluate(f"([x, y]) => {TUG}.sfw.toScreen(x, y)", list(xy))  # noqa: E731
    before = int(w.get_attribute("data-sent-seq"))
    start, end = screen(P0), screen(goal)
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(*end, steps=15)
    page.mouse.up()
    page.wait_for_function(
        f"() => {{ const r = {TUG}; return Number(r.dataset.sentSeq) > {before}"
        f" && r.dataset.sentSeq === r.dataset.echoSeq; }}",
        polling="raf",
        timeout=20_000,
    )
    grabbed = int(w.get_attribute("data-drag-point"))
    assert k.value(f"p.owners({grabbed})") == [[1, grabbed - k.value("int(mouth_points[0])")]]  # a mouth point
    assert k.value(f"bool(np.allclose(P[{grabbed}], P0))") is True
    res = k.value(f"""dict(eyes_same=bool(np.array_equal(p.split(p.current)[0], eyes0)),
        mouth_moved=float(np.abs(p.split(p.current)[1] - mouth0).sum()),
        inside=bool(mouth.complex.contains(p.split(p.current)[1][None])[0]),
        d0=float(np.linalg.norm(P0 - goal)), d1=float(np.linalg.norm(p.render(p.current).points[{grabbed}] - goal)))""")
    assert res["eyes_same"], res  # only the factor owning the point moved
    assert res["mouth_moved"] > 1e-6 and res["inside"], res
    assert res["d1"] < 0.8 * res["d0"], res  # the handle came toward the pointer
    shown = [float(x) for x in w.get_attribute("data-weights").split(",")]
    assert shown == k.value("p.current.tolist()")  # the concatenated weights, bit for bit
