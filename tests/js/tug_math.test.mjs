// Checks js/tug_math.js against cases computed by Python's sfwidgets.ops.tug.
// The cases come from tests/test_tug_js.py, which writes them to a JSON file and passes its path
// in TUG_CASES. Without it only the self-contained checks below run.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import {
  createTugState,
  tugStep,
  locate,
  handlePositions,
  renderPoints,
  nearestPoint,
  weightsOf,
} from "../../js/tug_math.js";
import { intrinsicImages } from "../../js/intrinsic_map.js";

const TOL = 1e-9;

function close(a, b, tol, what) {
  assert.equal(a.length, b.length, `${what}: length ${a.length} != ${b.length}`);
  for (let i = 0; i < a.length; i++) {
    const scale = Math.max(1, Math.abs(b[i]));
    assert.ok(Math.abs(a[i] - b[i]) <= tol * scale, `${what}[${i}]: ${a[i]} != ${b[i]}`);
  }
}

test("a single triangle: the handle reaches a target inside the triangle's image", () => {
  // three 1-point drawings at (0,0), (1,0), (0,1); the complex is the whole triangle
  const state = createTugState({
    points: [1, 0, 0, 0, 1, 0, 0, 0, 1],
    nD: 3,
    simplices: [0, 1, 2],
    nMax: 3,
    basis: [0, 0, 1, 0, 0, 1],
    coords: [1, 0, 0, 0, 1, 0, 0, 0, 1],
    nPoints: 1,
  });
  const r = tugStep(state, { simplex: 0, local: [1, 0, 0] }, 0, [0.25, 0.5]);
  assert.equal(r.blocked, false);
  close(Array.from(r.weights), [0.25, 0.25, 0.5], 1e-12, "weights");
  const out = tugStep(state, { simplex: 0, local: [1 / 3, 1 / 3, 1 / 3] }, 0, [2, 2]);
  assert.equal(out.blocked, true); // slides to the hypotenuse, then cannot get closer
  close(Array.from(out.weights), [0, 0.5, 0.5], 1e-12, "blocked weights");
  assert.equal(nearestPoint(state, renderPoints(state, 0, [0, 1, 0]), 0.9, 0.1), 0);
  const loc = locate(state, [0.2, 0.3, 0.5]);
  close(Array.from(weightsOf(state, loc.simplex, loc.local)), [0.2, 0.3, 0.5], 1e-12, "locate");
  assert.equal(locate(state, [1.2, -0.2, 0]), null);
});

test("edge parameters: maxIter 0, 1 and 2, a zero-length drag, a blocked start", () => {
  // a strip of 4 triangles over 6 vertices; one 1-point drawing per vertex at (i, 0) / (i, 1)
  const pts = [];
  for (let v = 0; v < 6; v++) for (let a = 0; a < 6; a++) pts.push(a === v ? 1 : 0);
  const basis = [0, 0, 0, 1, 1, 0, 1, 1, 2, 0, 2, 1];
  const state = createTugState({
    points: pts,
    nD: 6,
    simplices: [0, 1, 2, 1, 2, 3, 2, 3, 4, 3, 4, 5],
    nMax: 3,
    basis,
    coords: pts,
    nPoints: 1,
  });
  const start = { simplex: 0, local: [1, 0, 0] }; // the point sits at (0, 0)
  const far = [2, 1];
  const zero = tugStep(state, start, 0, far, { maxIter: 0 });
  assert.equal(zero.iterations, 0);
  assert.equal(zero.blocked, false);
  assert.equal(zero.simplex, 0);
  close(Array.from(zero.local), [1, 0, 0], 0, "maxIter 0 leaves the state alone");
  const full = tugStep(state, start, 0, far);
  assert.ok(full.iterations >= 3, `the walk crosses triangles (${full.iterations} steps)`);
  assert.ok(full.distance < 1e-9);
  let previous = Math.hypot(far[0], far[1]);
  for (const k of [1, 2]) {
    const r = tugStep(state, start, 0, far, { maxIter: k });
    assert.equal(r.iterations, k, `maxIter ${k}`);
    assert.ok(r.distance < previous, `maxIter ${k} gets closer`);
    previous = r.distance;
  }
  const here = tugStep(state, start, 0, [0, 0]);
  assert.equal(here.iterations, 0);
  assert.equal(here.blocked, false);
  assert.equal(here.distance, 0);
  const exact = tugStep(state, start, 0, [0, 0], { tol: 0 }); // tol 0 at the target: reached
  assert.equal(exact.iterations, 0);
  assert.equal(exact.blocked, false, "tol 0 exactly at the target is not blocked");
  const stuck = tugStep(state, start, 0, [-1, -1]); // away from the strip: nothing gets closer
  assert.equal(stuck.iterations, 0);
  assert.equal(stuck.blocked, true);
  close(Array.from(stuck.weights), [1, 0, 0, 0, 0, 0], 0, "a blocked start does not move");
  const slid = tugStep(state, start, 0, [1, -1]); // slides along the bottom edge to (1, 0)
  assert.equal(slid.blocked, true);
  close(Array.from(renderPoints(state, slid.simplex, slid.local)), [1, 0], 1e-12, "slid to the edge's closest point");
});

test("a coordinate that ends within ZERO of its face is exactly 0; tiny drawings tug like large ones", () => {
  const tri = createTugState({
    points: [1, 0, 0, 0, 1, 0, 0, 0, 1],
    nD: 3,
    simplices: [0, 1, 2],
    nMax: 3,
    basis: [0, 0, 1, 0, 0, 1],
    coords: [1, 0, 0, 0, 1, 0, 0, 0, 1],
    nPoints: 1,
  });
  const r = tugStep(tri, { simplex: 0, local: [1 / 3, 1 / 3, 1 / 3] }, 0, [0.4 - 4e-13, 4e-13]);
  assert.equal(r.iterations, 1);
  assert.equal(r.local[2], 0, `local[2] = ${r.local[2]}`); // 4e-13 <= ZERO: on the face
  assert.equal(r.local[0] + r.local[1], 1);
  // one point moving only vertically, 1e-10 apart: the tolerances scale with the extent
  for (const size of [1, 1e-10]) {
    const seg = createTugState({
      points: [1, 0, 0, 1],
      nD: 2,
      simplices: [0, 1],
      nMax: 2,
      basis: [0, 0, 0, size],
      coords: [1, 0, 0, 1],
      nPoints: 1,
    });
    const s = tugStep(seg, { simplex: 0, local: [1, 0] }, 0, [0, 0.25 * size]);
    assert.equal(s.iterations, 1, `size ${size}`);
    close(Array.from(s.local), [0.75, 0.25], 1e-12, `size ${size}`);
  }
});

const path = process.env.TUG_CASES;
if (path) {
  const data = JSON.parse(readFileSync(path, "utf8"));
  test(`Python and JS agree on ${data.cases.length} tug cases`, () => {
    // a nonlinear space comes as its example parameters: the browser renders the vertices (intrinsic_map.js)
    const imagesOf = (s) => (s.rendering ? intrinsicImages({ points: s.points, nD: s.nD, ...s.rendering }) : null);
    const states = data.spaces.map((s) => createTugState({ ...s, images: imagesOf(s) }));
    assert.ok(
      data.spaces.some((s) => s.rendering && s.basis == null),
      "an intrinsic space is tugged from its parameters",
    );
    let blockedSeen = 0;
    for (const [n, c] of data.cases.entries()) {
      const state = states[c.space];
      close(Array.from(handlePositions(state, c.point)), c.handles, TOL, `case ${n} handle positions`);
      const r = tugStep(state, { simplex: c.start.simplex, local: c.start.local }, c.point, c.target, {
        maxIter: c.maxIter,
      });
      close(Array.from(r.weights), c.expect.weights, TOL, `case ${n} weights`);
      assert.equal(r.blocked, c.expect.blocked, `case ${n} blocked`);
      assert.equal(r.iterations, c.expect.iterations, `case ${n} iterations`);
      blockedSeen += r.blocked ? 1 : 0;
      const pts = renderPoints(state, r.simplex, r.local);
      close(Array.from(pts), c.expect.points, 1e-9, `case ${n} rendered points`);
      const found = locate(state, c.expect.weights);
      assert.ok(found, `case ${n}: locate finds the end weights`);
      close(Array.from(weightsOf(state, found.simplex, found.local)), c.expect.weights, 1e-8, `case ${n} locate`);
      const near = nearestPoint(state, pts, pts[2 * c.point], pts[2 * c.point + 1]);
      assert.equal(pts[2 * near], pts[2 * c.point]);
    }
    assert.ok(blockedSeen > 0 && blockedSeen < data.cases.length, "cases cover blocked and unblocked tugs");
  });
}
