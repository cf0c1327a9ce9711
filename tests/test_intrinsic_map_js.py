"""js/intrinsic_map.js renders what sfwidgets.geometry.rendering.IntrinsicMap renders (to 1e-9),
run under node: whole drawings (renderDrawing) and one point at every vertex (intrinsicImages
handles, the twin of IntrinsicMap.blend_point), on open, closed, thin, one- and two-point curves."""

from __future__ import annotations

import json

import numpy as np
import pytest

from node_tests import node_missing, run_node_tests
from sfwidgets import Drawing
from sfwidgets.geometry.rendering import IntrinsicMap

pytestmark = pytest.mark.skipif(node_missing(), reason="node is not installed (bootstrap installs it)")


def _drawings(rng):
    """Sets of 2-4 example drawings sharing a topology, with the awkward cases in."""
    h = 1e-7
    sets = [
        [Drawing([[[0, 0], [1, 0], [2, h]]], closed=True), Drawing([[[0, 0], [0, 2], [-h, 3]]], closed=True)],  # thin
        [Drawing([[[0, 0], [3, 0]]], closed=True), Drawing([[[1, 1], [1, 2]]], closed=True)],  # two-point closed
        [Drawing([[[5, 5]], [[0, 0], [1, 1], [2, 0]]], closed=[True, False]) for _ in range(2)],  # one-point curve
    ]
    sets[2][1] = Drawing([[[6, 4]], [[0, 1], [1, 3], [4, 0]]], closed=[True, False])
    for _ in range(12):
        topo = [(int(rng.integers(1, 12)), bool(rng.integers(2))) for _ in range(int(rng.integers(1, 4)))]
        k = int(rng.integers(2, 5))
        far = float(rng.choice([1.0, 1e4]))
        sets.append(
            [
                Drawing([rng.normal(size=(n, 2)) * 10 + far for n, _ in topo], closed=[c for _, c in topo])
                for _ in range(k)
            ]
        )
    return sets


def _cases():
    rng = np.random.default_rng(7)
    cases = []
    for ds in _drawings(rng):
        m = IntrinsicMap(ds[0])
        P = m.params_batch(ds)
        W = rng.dirichlet(np.ones(len(ds)), size=6)
        W[0] = np.eye(len(ds))[0]  # an example itself
        images = m.blend(W, P)
        handles = np.stack([m.blend_point(W, P, p) for p in range(m.n_points)], axis=1)  # (k, N, 2)
        cases.append(
            {
                "counts": m.counts,
                "closed": m.closed,
                "params": P.ravel().tolist(),
                "points": W.ravel().tolist(),
                "nD": len(ds),
                "blendParams": (W @ P).ravel().tolist(),
                "images": images.ravel().tolist(),
                "handles": handles.ravel().tolist(),
            }
        )
    return cases


def test_js_intrinsic_map_matches_python(tmp_path):
    cases = _cases()
    path = tmp_path / "intrinsic_cases.json"
    path.write_text(json.dumps(cases))
    run = run_node_tests("intrinsic_map.test.mjs", env={"INTRINSIC_CASES": str(path)})
    assert run.returncode == 0 and not run.failed and not run.skipped, run.explain()
    assert f"Python and JS render {len(cases)} intrinsic families alike" in run.passed, run.explain()
    assert len(run.passed) == 2, run.explain()
