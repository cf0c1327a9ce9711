// Checks js/product_tug.js against cases computed by Python's ProductFamily.tug_result.
// The cases come from tests/test_product_tug_js.py, which writes them to a JSON file and passes
// its path in PRODUCT_CASES. Without it only the self-contained checks below run.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { createTugState, weightsOf } from "../../js/tug_math.js";
import { composePoints, locateFactors, ownersOf, tugOwners } from "../../js/product_tug.js";

const TOL = 1e-9;

function close(a, b, tol, what) {
  assert.equal(a.length, b.length, `${what}: length ${a.length} != ${b.length}`);
  for (let i = 0; i < a.length; i++) {
    const scale = Math.max(1, Math.abs(b[i]));
    assert.ok(Math.abs(a[i] - b[i]) <= tol * scale, `${what}[${i}]: ${a[i]} != ${b[i]}`);
  }
}

// One segment [(0,0)-(1,0)] .. [(0,1)-(1,1)] per factor: a one-dimensional family of 2-point drawings.
function segmentFactor(y0, y1, off, wholeOf) {
  const tug = createTugState({
    points: [1, 0, 0, 1],
    nD: 2,
    simplices: [0, 1],
    nMax: 2,
    basis: [0, y0, 1, y0, 0, y1, 1, y1],
    coords: [1, 0, 0, 1],
    nPoints: 2,
  });
  return { tug, off, nD: 2, wholeOf: Int32Array.from(wholeOf) };
}

test("owners and composed points: a shared point is drawn at its owners' mean", () => {
  // whole drawing: 3 points; factor 0 owns 0 and 1, factor 1 owns 1 and 2
  const factors = [segmentFactor(0, 1, 0, [0, 1]), segmentFactor(0, 1, 2, [1, 2])];
  const owners = ownersOf(factors, 3);
  assert.deepEqual(owners, [
    [[0, 0]],
    [
      [0, 1],
      [1, 0],
    ],
    [[1, 1]],
  ]);
  const product = { factors, owners, nOwners: Int32Array.from([1, 2, 1]) };
  const points = composePoints(product, [
    [0, 0, 1, 0],
    [0, 2, 1, 2],
  ]);
  close(Array.from(points), [0, 0, 0.5, 1, 1, 2], 0, "composed");
});

test("tugOwners moves every owner of a shared point and only those; maxIter 0 moves none", () => {
  const factors = [segmentFactor(0, 1, 0, [0, 1]), segmentFactor(0, 1, 2, [1, 2])];
  const product = { factors, owners: ownersOf(factors, 3), nOwners: Int32Array.from([1, 2, 1]) };
  const w = Float64Array.from([1, 0, 1, 0]);
  const states = locateFactors(product, w);
  const one = tugOwners(product, states, w, 0, [0, 0.5]);
  assert.ok(states.every((s) => s));
  const both = tugOwners(product, states, w, 1, [0.5, 0.25]);
  close(Array.from(both.weights), [0.75, 0.25, 0.75, 0.25], 1e-12, "both owners");
  assert.equal(both.blocked, true); // the copies sit at x = 1 and x = 0: neither reaches x = 0.5
  assert.equal(one.blocked, false);
  close(Array.from(one.weights), [0.5, 0.5, 1, 0], 1e-12, "the first owner only");
  close(Array.from(one.points), [0, 0.5, 0.5, 0.25, 1, 0], 1e-12, "shared point at the mean");
  const far = tugOwners(product, states, w, 2, [1, 5]);
  assert.equal(far.blocked, true);
  close(Array.from(far.weights), [1, 0, 0, 1], 1e-12, "held at the end of the segment");
  const none = tugOwners(product, states, w, 1, [0.5, 0.25], { maxIter: 0 });
  close(Array.from(none.weights), Array.from(w), 0, "maxIter 0");
  assert.equal(locateFactors(product, Float64Array.from([1.5, -0.5, 1, 0]))[0], null);
});

const path = process.env.PRODUCT_CASES;
if (path) {
  const data = JSON.parse(readFileSync(path, "utf8"));
  test(`Python and JS agree on ${data.cases.length} product tug cases`, () => {
    const products = data.products.map((g) => {
      const factors = g.factors.map((f) => ({
        tug: createTugState(f.arrays),
        off: f.off,
        nD: f.nD,
        wholeOf: Int32Array.from(f.wholeOf),
      }));
      return { factors, owners: ownersOf(factors, g.nPoints), nOwners: Int32Array.from(g.nOwners) };
    });
    for (const [n, c] of data.cases.entries()) {
      const product = products[c.product];
      const w = Float64Array.from(c.w);
      // locate finds each factor's part of w (its own simplex choice may differ on a shared face)
      const found = locateFactors(product, w);
      found.forEach((r, fi) => {
        const f = product.factors[fi];
        assert.ok(r, `case ${n} (${c.kind}): factor ${fi} locates w`);
        close(
          Array.from(weightsOf(f.tug, r.simplex, r.local)),
          c.w.slice(f.off, f.off + f.nD),
          1e-8,
          `case ${n} (${c.kind}) locate factor ${fi}`,
        );
      });
      const states = c.starts.map((s, fi) => ({ simplex: s.simplex, local: s.local, points: found[fi].points }));
      const r = tugOwners(product, states, w, c.point, c.target, { maxIter: c.maxIter });
      close(Array.from(r.weights), c.expect.weights, TOL, `case ${n} (${c.kind}) weights`);
      assert.equal(r.blocked, c.expect.blocked, `case ${n} (${c.kind}) blocked`);
      close(Array.from(r.points), c.expect.points, TOL, `case ${n} (${c.kind}) whole drawing`);
    }
  });
}
