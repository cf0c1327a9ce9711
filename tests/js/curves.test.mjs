// js/curves.js: the curve geometry the import and correspondence views share, under node.
import { test } from "node:test";
import assert from "node:assert/strict";
import {
  arcTable,
  closedLoop,
  curveOffsets,
  entryAt,
  filePoint,
  nearestOnCurve,
  nearestVertex,
  pointAlong,
  polylineLength,
} from "../../js/curves.js";

// two curves: an open L (3 points) then a closed unit square (4 points)
const P = Float64Array.from([0, 0, 2, 0, 2, 1, /* square */ 10, 10, 11, 10, 11, 11, 10, 11]);
const close = (a, b) => Math.abs(a - b) < 1e-12;

test("curveOffsets: where each curve starts", () => {
  assert.deepEqual(curveOffsets([3, 4]), [0, 3, 7]);
  assert.deepEqual(curveOffsets([]), [0]);
});

test("arc lengths and polyline length; a closed curve adds the way back", () => {
  assert.deepEqual(Array.from(arcTable(P, 0, 3, false)), [0, 2, 3]);
  assert.deepEqual(Array.from(arcTable(P, 3, 4, true)), [0, 1, 2, 3, 4]);
  assert.equal(polylineLength(P, 0, 3), 3);
  assert.equal(polylineLength(P, 3, 4), 3);
});

test("nearestOnCurve finds the segment, parameter and point", () => {
  const h = nearestOnCurve(P, 0, 3, false, 1.5, -1);
  assert.equal(h.i, 0);
  assert.ok(close(h.t, 0.75) && close(h.x, 1.5) && close(h.y, 0) && close(h.d, 1));
  const back = nearestOnCurve(P, 3, 4, true, 9.5, 10.5); // the closing segment (3 -> 0)
  assert.equal(back.i, 3);
  assert.ok(close(back.x, 10) && close(back.y, 10.5));
  assert.equal(nearestOnCurve(P, 0, 3, false, 5, 5).i, 1); // open: no closing segment
});

test("entryAt snaps to a vertex within `snap`, else gives the arc-length fraction", () => {
  const v = entryAt(P, 0, 3, false, 2.05, 0.02, 0.1);
  assert.deepEqual([v.point, v.x, v.y], [1, 2, 0]);
  assert.ok(close(v.d, 0.05)); // the distance to the curve, not to the vertex
  const e = entryAt(P, 0, 3, false, 1, 0.3, 0.1);
  assert.ok(close(e.point, 1 / 3) && close(e.x, 1) && close(e.y, 0));
  const sq = entryAt(P, 3, 4, true, 10, 10.5, 0.1); // halfway back along the closing side
  assert.ok(close(sq.point, 3.5 / 4));
  assert.equal(entryAt(P, 0, 3, false, -5, 0, 0.1).point, 0); // before the start: vertex 0
  assert.equal(entryAt(P, 0, 3, false, 2, 9, 0.1).point, 2); // past the end of an open curve: its last vertex
  assert.equal(entryAt(Float64Array.from([4, 4]), 0, 1, false, 0, 0, 0.1).point, 0); // one point
});

test("pointAlong gives the point at an arc length and the unit tangent there", () => {
  assert.deepEqual(pointAlong(P, 0, 3, 1), { x: 1, y: 0, dx: 1, dy: 0 });
  assert.deepEqual(pointAlong(P, 0, 3, 2.5), { x: 2, y: 0.5, dx: 0, dy: 1 });
  assert.deepEqual(pointAlong(P, 0, 3, 99), { x: 2, y: 1, dx: 0, dy: 1 }); // clamped to the end
  assert.equal(pointAlong(Float64Array.from([1, 1, 1, 1]), 0, 2, 0.5), null); // no length
});

test("closedLoop repeats the first point; nearestVertex; filePoint maps started and flipped indices", () => {
  assert.deepEqual(Array.from(closedLoop(P, 3, 4)), [10, 10, 11, 10, 11, 11, 10, 11, 10, 10]);
  assert.equal(nearestVertex(P, 3, 4, 11.2, 11.4), 2);
  assert.deepEqual(
    [0, 1, 2, 3].map((j) => filePoint(j, 4, 1, false)),
    [1, 2, 3, 0],
  );
  assert.deepEqual(
    [0, 1, 2, 3].map((j) => filePoint(j, 4, 1, true)),
    [1, 0, 3, 2],
  );
});
