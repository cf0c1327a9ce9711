"""js/tug_math.js computes the same tugs as sfwidgets.ops.tug (to 1e-9), and js/codec.js keeps its
contract, run under node."""

from __future__ import annotations

import json

import numpy as np
import pytest

from node_tests import node_missing, run_node_tests
from sfwidgets.ops import sample, tug, tug_state
from strategies import build_delaunay_complex, build_labelled_complex, font_complex, make_space, random_drawings

pytestmark = pytest.mark.skipif(node_missing(), reason="node is not installed (bootstrap installs it)")


def _spaces():
    rng = np.random.default_rng(20240601)
    out = []
    for n_d in (3, 4, 3, 4):
        cx = build_delaunay_complex(rng, n_d, 8)
        out.append(make_space(cx, random_drawings(rng, n_d, int(rng.integers(2, 9)))))
    for d, level in ((2, 3), (3, 2)):
        cx = build_labelled_complex(rng, d, level, 0.7)
        out.append(make_space(cx, random_drawings(rng, d + 1, 6)))
    cx, drawings = font_complex("robotoflex_y_3masters", 3)
    out.append(make_space(cx, drawings))
    cx, drawings = font_complex("robotoflex_guillemotright_3masters", 3)
    out.append(make_space(cx, drawings, rendering="intrinsic", refine=1))
    return out, rng


def _plain(value):
    """tug_arrays as JSON-able values (arrays as lists, nested dicts too)."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value.tolist() if isinstance(value, np.ndarray) else value


def _at(space, simplex, local, rows):
    """local @ rows[vertices of the mesh simplex]: a point of the mesh's piecewise-linear image."""
    k = int(space.mesh.sizes[simplex])
    return local[:k] @ rows[space.mesh.simplex_array[simplex, :k]]


def _cases():
    spaces, rng = _spaces()
    payload, cases = [], []
    for si, space in enumerate(spaces):
        arrays = space.tug_arrays()
        payload.append(_plain(arrays))
        W = sample(space.complex, 8, rng)
        for w in W:
            p = int(rng.integers(space.n_points))
            s, local = tug_state(space, w)
            H = space.handle_positions(p)
            here = _at(space, s, local, H)
            spread = float(np.ptp(H, axis=0).max()) or 1.0
            target = here + rng.normal(size=2) * spread * rng.choice([0.05, 0.3, 2.0])
            res = tug(space, w, p, target, simplex=s)
            pts = _at(space, res.simplex, res.local, space.vertex_images)  # the mesh's image of the end state
            cases.append(
                {
                    "space": si,
                    "point": p,
                    "target": target.tolist(),
                    "maxIter": 64,
                    "start": {"simplex": s, "local": local.tolist()},
                    "handles": H.ravel().tolist(),
                    "expect": {
                        "weights": res.weights.tolist(),
                        "blocked": bool(res.blocked),
                        "iterations": int(res.iterations),
                        "points": np.ravel(pts).tolist(),
                    },
                }
            )
        cases += _edge_cases(space, si, W[0], rng)
    return {"spaces": payload, "cases": cases}


def _case(space, si, w, p, target, max_iter, kind):
    s, local = tug_state(space, w)
    res = tug(space, w, p, target, simplex=s, max_iter=max_iter)
    pts = _at(space, res.simplex, res.local, space.vertex_images)
    return {
        "space": si,
        "point": p,
        "target": np.asarray(target, dtype=float).tolist(),
        "maxIter": max_iter,
        "kind": kind,
        "start": {"simplex": s, "local": local.tolist()},
        "handles": space.handle_positions(p).ravel().tolist(),
        "expect": {
            "weights": res.weights.tolist(),
            "blocked": bool(res.blocked),
            "iterations": int(res.iterations),
            "points": np.ravel(pts).tolist(),
        },
    }


def _edge_cases(space, si, w, rng):
    """The iteration limit at 0, 1 and 2 on a long walk, a zero-length drag (the target is where
    the point already is) and a blocked start (the end state of a drag toward a far target)."""
    p = int(rng.integers(space.n_points))
    s, local = tug_state(space, w)
    H = space.handle_positions(p)
    far = _at(space, s, local, H) + rng.normal(size=2) * 3.0 * (float(np.ptp(H, axis=0).max()) or 1.0)
    out = [_case(space, si, w, p, far, k, f"maxIter {k}") for k in (0, 1, 2)]
    out.append(_case(space, si, w, p, _at(space, s, local, H), 64, "zero-length"))
    end = tug(space, w, p, far, simplex=s)
    if end.blocked:
        out.append(_case(space, si, end.weights, p, far, 64, "blocked start"))
    return out


def test_js_matches_python(tmp_path):
    data = _cases()
    assert len(data["cases"]) >= 50
    blocked = sum(c["expect"]["blocked"] for c in data["cases"])
    assert 0 < blocked < len(data["cases"])
    edge = [c for c in data["cases"] if "kind" in c]
    by_kind = {k: [c["expect"] for c in edge if c["kind"] == k] for k in {c["kind"] for c in edge}}
    assert all(e["iterations"] == 0 and not e["blocked"] for e in by_kind["maxIter 0"])
    for k in (1, 2):  # the limit binds in most cases: a JS loop running one step too many would show
        assert sum(e["iterations"] == k for e in by_kind[f"maxIter {k}"]) >= 4
    assert all(e["iterations"] == 0 for e in by_kind["zero-length"])
    assert len(by_kind["blocked start"]) >= 2
    assert all(e["iterations"] == 0 and e["blocked"] for e in by_kind["blocked start"])
    path = tmp_path / "tug_cases.json"
    path.write_text(json.dumps(data))
    run = run_node_tests("tug_math.test.mjs", env={"TUG_CASES": str(path)})
    assert run.returncode == 0 and not run.failed and not run.skipped, run.explain()
    assert f"Python and JS agree on {len(data['cases'])} tug cases" in run.passed, run.explain()
    assert len(run.passed) == 4, run.explain()


def test_js_codec():
    """js/codec.js under node: round trips, odd offsets, refused sizes/dtypes/buffers (tests/js/codec.test.mjs)."""
    run = run_node_tests("codec.test.mjs")
    assert run.returncode == 0 and not run.failed and not run.skipped, run.explain()
    assert len(run.passed) == 4, run.explain()
