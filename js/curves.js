// Pure curve geometry shared by the import and correspondence views. Points are flat
// [x0, y0, x1, y1, ...] with the curves concatenated (Drawing.points of the Python side); a
// curve is named by its first point's index `off` (or `start`) and its point count `n`.

/** Nearest point of one curve (points[2*off ...], n points) to (x, y): segment i, parameter t, point, distance. */
export function nearestOnCurve(points, off, n, closed, x, y) {
  const px = (i) => points[2 * (off + i)],
    py = (i) => points[2 * (off + i) + 1];
  let best = { i: 0, t: 0, x: px(0), y: py(0), d: Math.hypot(px(0) - x, py(0) - y) };
  const segs = closed && n > 2 ? n : n - 1;
  for (let s = 0; s < segs; s++) {
    const a = s,
      b = (s + 1) % n;
    const ax = px(a),
      ay = py(a),
      dx = px(b) - ax,
      dy = py(b) - ay;
    const len2 = dx * dx + dy * dy;
    const t = len2 > 0 ? Math.max(0, Math.min(1, ((x - ax) * dx + (y - ay) * dy) / len2)) : 0;
    const qx = ax + t * dx,
      qy = ay + t * dy;
    const d = Math.hypot(qx - x, qy - y);
    if (d < best.d) best = { i: s, t, x: qx, y: qy, d };
  }
  return best;
}

/** Arc length at every vertex of a curve (closed: plus the way back to vertex 0). */
export function arcTable(points, off, n, closed) {
  const m = closed && n > 1 ? n + 1 : n;
  const cum = new Float64Array(m);
  for (let i = 1; i < m; i++) {
    const a = off + i - 1,
      b = off + (i % n);
    cum[i] = cum[i - 1] + Math.hypot(points[2 * b] - points[2 * a], points[2 * b + 1] - points[2 * a + 1]);
  }
  return cum;
}

/**
 * The anchor entry for the pointer at (x, y) on one curve: the nearest vertex if it is within
 * `snap` drawing units of the pointer (an int), else the arc-length fraction of the nearest
 * point of the curve (a float in (0, 1)). Returns {point, x, y, d}.
 */
export function entryAt(points, off, n, closed, x, y, snap) {
  let vi = 0,
    vd = Infinity;
  for (let i = 0; i < n; i++) {
    const d = Math.hypot(points[2 * (off + i)] - x, points[2 * (off + i) + 1] - y);
    if (d < vd) {
      vd = d;
      vi = i;
    }
  }
  const hit = nearestOnCurve(points, off, n, closed, x, y);
  const vx = points[2 * (off + vi)],
    vy = points[2 * (off + vi) + 1];
  if (vd <= snap || n === 1) return { point: vi, x: vx, y: vy, d: hit.d };
  const cum = arcTable(points, off, n, closed);
  const total = cum[cum.length - 1];
  const seg = cum[hit.i + 1] - cum[hit.i];
  const f = total > 0 ? (cum[hit.i] + hit.t * seg) / total : 0;
  if (!(f > 0)) return { point: 0, x: points[2 * off], y: points[2 * off + 1], d: hit.d };
  if (f >= 1) {
    const last = closed ? 0 : n - 1;
    return { point: last, x: points[2 * (off + last)], y: points[2 * (off + last) + 1], d: hit.d };
  }
  return { point: f, x: hit.x, y: hit.y, d: hit.d };
}

/** Where each curve starts in the flat points: [0, n0, n0 + n1, ...] (one more entry than curves). */
export function curveOffsets(counts) {
  const off = [0];
  for (const c of counts) off.push(off[off.length - 1] + c);
  return off;
}

/** The point at arc length `dist` from a curve's first point and the unit tangent there. */
export function pointAlong(points, start, count, dist) {
  let left = dist;
  for (let i = 0; i + 1 < count; i++) {
    const x0 = points[2 * (start + i)],
      y0 = points[2 * (start + i) + 1];
    const x1 = points[2 * (start + i + 1)],
      y1 = points[2 * (start + i + 1) + 1];
    const len = Math.hypot(x1 - x0, y1 - y0);
    if (len === 0) continue;
    if (left <= len || i + 2 === count) {
      const t = Math.min(1, left / len);
      return { x: x0 + t * (x1 - x0), y: y0 + t * (y1 - y0), dx: (x1 - x0) / len, dy: (y1 - y0) / len };
    }
    left -= len;
  }
  return null;
}

/** The index (within the curve) of the curve's vertex nearest to (x, y). */
export function nearestVertex(points, start, count, x, y) {
  let best = 0,
    bestD = Infinity;
  for (let i = 0; i < count; i++) {
    const d = (points[2 * (start + i)] - x) ** 2 + (points[2 * (start + i) + 1] - y) ** 2;
    if (d < bestD) {
      bestD = d;
      best = i;
    }
  }
  return best;
}

/** A file curve's point index for point j of its arranged (started, maybe flipped) closed curve. */
export function filePoint(j, n, start, flipped) {
  return flipped ? (((start - j) % n) + n) % n : (start + j) % n;
}

/** A closed curve's points with its first point again at the end (the way back as a segment). */
export function closedLoop(points, off, n) {
  const out = new Float64Array(2 * (n + 1));
  out.set(points.subarray(2 * off, 2 * (off + n)));
  out[2 * n] = points[2 * off];
  out[2 * n + 1] = points[2 * off + 1];
  return out;
}

/** The length of a curve's polyline from its first to its last point (no way back). */
export function polylineLength(points, off, n) {
  let len = 0;
  for (let i = 0; i + 1 < n; i++) {
    len += Math.hypot(
      points[2 * (off + i + 1)] - points[2 * (off + i)],
      points[2 * (off + i + 1) + 1] - points[2 * (off + i) + 1],
    );
  }
  return len;
}
