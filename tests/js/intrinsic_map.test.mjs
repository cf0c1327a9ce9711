// Checks js/intrinsic_map.js against sfwidgets.geometry.rendering.IntrinsicMap.
// The cases come from tests/test_intrinsic_map_js.py (a JSON file named by INTRINSIC_CASES);
// without it only the self-contained check below runs.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { createIntrinsicMap, intrinsicImages, renderDrawing } from "../../js/intrinsic_map.js";

function close(a, b, tol, what) {
  assert.equal(a.length, b.length, `${what}: length ${a.length} != ${b.length}`);
  for (let i = 0; i < a.length; i++) {
    const scale = Math.max(1, Math.abs(b[i]));
    assert.ok(Math.abs(a[i] - b[i]) <= tol * scale, `${what}[${i}]: ${a[i]} != ${b[i]}`);
  }
}

test("a unit square from its parameters, and refused topologies", () => {
  // one closed curve of 4 points: start (0,0), theta 0, three left turns, four unit edges
  const map = createIntrinsicMap({ counts: [4], closed: [true] });
  assert.equal(map.nParams, 10);
  const h = Math.PI / 2;
  close(Array.from(renderDrawing(map, [0, 0, 0, h, h, h, 1, 1, 1, 1])), [0, 0, 1, 0, 1, 1, 0, 1], 1e-15, "square");
  // a gap (the last edge too short) is closed by changing the lengths: the points still form a closed curve
  const open = renderDrawing(map, [0, 0, 0, h, h, h, 1, 1, 1, 0.5]);
  assert.ok(Math.abs(open[6]) < 1e-12 && open[7] > 0, `closed again: ${Array.from(open)}`);
  assert.throws(() => createIntrinsicMap({ counts: [0], closed: [false] }), /curve 0 has 0 points/);
  assert.throws(() => createIntrinsicMap({ counts: [2, 3], closed: [false] }), /2 curve counts but 1/);
  const imgs = intrinsicImages({
    points: [1],
    nD: 1,
    params: [0, 0, 0, h, h, h, 1, 1, 1, 1],
    counts: [4],
    closed: [true],
  });
  close(Array.from(imgs.handles(2)), [1, 1], 1e-15, "handle of point 2");
  assert.throws(() => imgs.handles(4), /out of range/);
  assert.throws(() => intrinsicImages({ points: [1], nD: 1, params: [0, 0], counts: [4], closed: [true] }), /params/);
});

const path = process.env.INTRINSIC_CASES;
if (path) {
  const cases = JSON.parse(readFileSync(path, "utf8"));
  test(`Python and JS render ${cases.length} intrinsic families alike`, () => {
    for (const [n, c] of cases.entries()) {
      const map = createIntrinsicMap(c);
      const k = c.points.length / c.nD;
      const width = 2 * map.nPoints;
      for (let r = 0; r < k; r++) {
        const prm = c.blendParams.slice(r * map.nParams, (r + 1) * map.nParams);
        close(
          Array.from(renderDrawing(map, prm)),
          c.images.slice(r * width, (r + 1) * width),
          1e-9,
          `case ${n} row ${r}`,
        );
      }
      const imgs = intrinsicImages({
        points: c.points,
        nD: c.nD,
        params: c.params,
        counts: c.counts,
        closed: c.closed,
      });
      for (let p = 0; p < map.nPoints; p++) {
        const want = [];
        for (let r = 0; r < k; r++)
          want.push(c.handles[(r * map.nPoints + p) * 2], c.handles[(r * map.nPoints + p) * 2 + 1]);
        close(Array.from(imgs.handles(p)), want, 1e-9, `case ${n} handles of point ${p}`);
        assert.equal(imgs.handles(p), imgs.handles(p), "handles are computed once per point");
      }
      for (let r = 0; r < k; r++)
        close(Array.from(imgs.vertex(r)), c.images.slice(r * width, (r + 1) * width), 1e-9, `case ${n} vertex ${r}`);
    }
  });
}
