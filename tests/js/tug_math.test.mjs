// Checks js/tug_math.js against cases computed by Python's sfwidgets.ops.tug.
// The cases come from tests/test_tug_js.py, which writes them to a JSON file and passes its path
// in TUG_CASES. Without it only the self-contained checks below run.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { createTugState, tugStep, locate, handlePositions, renderPoints, nearestPoint, weightsOf } from "../../js/tug_math.js";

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
    points: [1, 0, 0, 0, 1, 0, 0, 0, 1], nD: 3, simplices: [0, 1, 2], nMax: 3,
    basis: [0, 0, 1, 0, 0, 1], coords: [1, 0, 0, 0, 1, 0, 0, 0, 1], nPoints: 1,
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

const path = process.env.TUG_CASES;
if (path) {
  const data = JSON.parse(readFileSync(path, "utf8"));
  test(`Python and JS agree on ${data.cases.length} tug cases`, () => {
    const states = data.spaces.map((s) => createTugState(s));
    let blockedSeen = 0;
    for (const [n, c] of data.cases.entries()) {
      const state = states[c.space];
      close(Array.from(handlePositions(state, c.point)), c.handles, TOL, `case ${n} handle positions`);
      const r = tugStep(state, { simplex: c.start.simplex, local: c.start.local }, c.point, c.target, { maxIter: c.maxIter });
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
