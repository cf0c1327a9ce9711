// js/coords.js: number text for SVG attributes and the screen <-> drawing mapping, under node.
import { test } from "node:test";
import assert from "node:assert/strict";
import { applyMatrix, fmt, invertMatrix, toDrawing, toScreen } from "../../js/coords.js";

test("fmt rounds to the given decimals with no trailing zeros and -0 as 0", () => {
  assert.equal(fmt(1.23456789, 4), "1.2346");
  assert.equal(fmt(1.23456789, 6), "1.234568");
  assert.equal(fmt(2.5, 0), "3");
  assert.equal(fmt(0.1 + 0.2, 3), "0.3");
  assert.equal(fmt(10, 3), "10");
  assert.equal(fmt(-0.00001, 3), "0");
  assert.equal(fmt(-1.5e-7, 8), "-1.5e-7");
  assert.equal(fmt(1.23456), "1.235"); // 3 decimals by default
});

test("fmt writes 0 for values that are not finite, so an attribute stays readable", () => {
  for (const v of [NaN, Infinity, -Infinity, undefined]) assert.equal(fmt(v, 4), "0");
});

test("fmt gives the text the widgets wrote before it was shared (1e4 and 1e6 rounding)", () => {
  const old = (v, k) => (Number.isFinite(v) ? String(Math.round(v * k) / k) : "0");
  for (let i = 0; i < 2000; i++) {
    const v = (Math.random() - 0.5) * 10 ** (Math.floor(Math.random() * 8) - 3);
    assert.equal(fmt(v, 4), old(v, 1e4));
    assert.equal(fmt(v, 6), old(v, 1e6));
  }
});

test("a matrix and its inverse map points there and back", () => {
  const m = { a: 2, b: 0.5, c: -0.25, d: 3, e: 10, f: -4 };
  assert.deepEqual(applyMatrix(m, 1, 2), [2 - 0.5 + 10, 0.5 + 6 - 4]);
  const inv = invertMatrix(m);
  const [x, y] = applyMatrix(inv, ...applyMatrix(m, 3.25, -7.5));
  assert.ok(Math.abs(x - 3.25) < 1e-12 && Math.abs(y + 7.5) < 1e-12);
  assert.equal(invertMatrix({ a: 1, b: 2, c: 2, d: 4, e: 0, f: 0 }), null); // singular
});

test("toScreen / toDrawing use the element's screen matrix, null before layout", () => {
  const svg = { getScreenCTM: () => ({ a: 4, b: 0, c: 0, d: 4, e: 100, f: 50 }) };
  assert.deepEqual(toScreen(svg, 1, 2), [104, 58]);
  assert.deepEqual(toDrawing(svg, 104, 58), [1, 2]);
  const hidden = { getScreenCTM: () => null };
  assert.equal(toScreen(hidden, 1, 2), null);
  assert.equal(toDrawing(hidden, 1, 2), null);
  assert.equal(toScreen(null, 1, 2), null);
});
