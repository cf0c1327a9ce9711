"""js/product_tug.js tugs a ProductFamily's whole drawing as sfwidgets.composite.ProductFamily.tug
does (to 1e-9), run under node on vectors Python computes: faces whose outline is shared by both
parts or owned by one, a polyline whose middle point two parts share, and the edge parameters
(maxIter 0, 1 and 2, zero-length drags, blocked starts, a shared point dragged to its mean)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import sfwidgets as sf
from node_tests import node_missing, run_node_tests
from sfwidgets.composite import ProductFamily
from sfwidgets.ops import tug_state
from test_product import EYES, MOUTHS, shared_pair

pytestmark = pytest.mark.skipif(node_missing(), reason="node is not installed (bootstrap installs it)")


def _products():
    faces = [sf.Drawing(e.curves + m.curves, closed=True, style=e.style + m.style) for e, m in zip(EYES, MOUTHS)]
    out = []
    for groups in ([[0, 1, 2], [0, 3]], [[0, 1, 2], [3]]):  # the outline in both parts / in the first only
        p = ProductFamily.from_drawings(faces, groups, oracles=[lambda d: True] * 2, max_level=2)
        p.build()
        out.append(p)
    pair = shared_pair()
    pair.build()
    out.append(pair)
    assert all(part.space.linear for p in out for part in p.parts)  # so the mesh image is the rendering
    return out


def _geometry(p) -> dict:
    factors, offset = [], 0
    for s, part in enumerate(p.parts):
        arrays = part.space.tug_arrays()
        factors.append(
            {
                "arrays": {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in arrays.items()},
                "off": offset,
                "nD": int(arrays["nD"]),
                "wholeOf": p.part_point_indices(s).tolist(),
            }
        )
        offset += int(arrays["nD"])
    return {"factors": factors, "nPoints": int(p.template.n_points), "nOwners": p.owner_counts.tolist()}


def _case(p, pi, w, q, target, max_iter, kind):
    res = p.tug_result(w, q, target, max_iter=max_iter)
    starts = [tug_state(part.space, piece) for part, piece in zip(p.parts, p.split(w))]
    return {
        "product": pi,
        "kind": kind,
        "w": np.asarray(w).tolist(),
        "point": int(q),
        "target": np.asarray(target, dtype=float).tolist(),
        "maxIter": max_iter,
        "starts": [{"simplex": int(s), "local": local.tolist()} for s, local in starts],
        "expect": {
            "weights": res.weights.tolist(),
            "points": p.render(res.weights).points.ravel().tolist(),
            "blocked": any(bool(r.blocked) for r in res.parts.values()),
            "iterations": {str(k): int(r.iterations) for k, r in res.parts.items()},
            "moved": list(res.moved),
        },
    }


def _cases():
    rng = np.random.default_rng(20261218)
    products = _products()
    cases = []
    for pi, p in enumerate(products):
        n = p.template.n_points
        shared = np.flatnonzero(p.owner_counts > 1)
        alone = np.flatnonzero(p.owner_counts == 1)
        W = p.sample(10, seed=int(rng.integers(1 << 30)))
        for w in W:
            q = int(rng.integers(n))
            here = p.render(w).points[q]
            spread = float(np.ptp(p.render(w).points, axis=0).max()) or 1.0
            target = here + rng.normal(size=2) * spread * rng.choice([0.02, 0.2, 1.5])
            cases.append(_case(p, pi, w, q, target, 64, "random"))
        w = W[0]
        for q in ([int(shared[0])] if len(shared) else []) + [int(alone[-1])]:
            far = p.render(w).points[q] + rng.normal(size=2) * 3.0 * spread
            cases += [_case(p, pi, w, q, far, k, f"maxIter {k}") for k in (0, 1, 2)]
            end = p.tug(w, q, far)
            cases.append(_case(p, pi, end, q, far, 64, "blocked start"))
        q = int(alone[0])
        cases.append(_case(p, pi, w, q, p.render(w).points[q], 64, "zero-length"))
        if len(shared):  # the drawn point is its owners' mean: each owner still walks its copy there
            q = int(shared[-1])
            cases.append(_case(p, pi, w, q, p.render(w).points[q], 64, "shared at its mean"))
    return {"products": [_geometry(p) for p in products], "cases": cases}


def test_product_tug_js_matches_python(tmp_path):
    data = _cases()
    cases = data["cases"]
    by_kind: dict[str, list] = {}
    for c in cases:
        by_kind.setdefault(c["kind"], []).append(c["expect"])
    # the vectors cover what they claim: shared points moving two factors, blocked and free tugs,
    # iteration limits that bind, drags that need no step
    assert sum(len(e["moved"]) == 2 for e in by_kind["random"]) >= 3
    assert 0 < sum(c["expect"]["blocked"] for c in cases) < len(cases)
    assert all(set(e["iterations"].values()) == {0} for e in by_kind["maxIter 0"] + by_kind["zero-length"])
    for k in (1, 2):
        assert sum(k in e["iterations"].values() for e in by_kind[f"maxIter {k}"]) >= 3
    assert all(e["blocked"] and set(e["iterations"].values()) == {0} for e in by_kind["blocked start"])
    assert len(by_kind["shared at its mean"]) == 2
    assert any(max(e["iterations"].values()) > 0 for e in by_kind["shared at its mean"])
    path = tmp_path / "product_cases.json"
    path.write_text(json.dumps(data))
    run = run_node_tests("product_tug.test.mjs", env={"PRODUCT_CASES": str(path)})
    assert run.returncode == 0 and not run.failed and not run.skipped, run.explain()
    assert f"Python and JS agree on {len(cases)} product tug cases" in run.passed, run.explain()
    assert len(run.passed) == 3, run.explain()
