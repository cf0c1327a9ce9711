// The intrinsic rendering map in the browser: the twin of IntrinsicMap._render in
// sfwidgets/geometry/rendering.py for one curve at a time (IntrinsicMap.curve_map / blend_point),
// step for step: directions are cumulative sums of the angles, closed curves are closed by the
// least-squares change of the lengths (with the principal-frame solve for thin curves), then
// points are cumulative sums of the edge vectors. Pure ES module: no DOM, no imports.
//
// Parameter layout (one drawing, C curves, E edges): [x0, y0, x1, y1, ...] (2 per curve), then
// one angle per edge (each curve's theta, then its turns), then one length per edge.
// The tug canvas gets the (n_d, n_params) example parameters instead of every mesh vertex's
// image, and renders a vertex v as (points[v] @ params).

// Topology of a drawing: counts (points per curve) and closed flags.
export function createIntrinsicMap({ counts, closed }) {
  const C = counts.length;
  if (!(C > 0) || closed.length !== C)
    throw new Error(`intrinsic map: ${C} curve counts but ${closed.length} closed flags`);
  const offsets = new Int32Array(C + 1);
  const edges = new Int32Array(C);
  const edgeStart = new Int32Array(C + 1);
  for (let c = 0; c < C; c++) {
    const n = counts[c];
    if (!(Number.isInteger(n) && n >= 1)) throw new Error(`intrinsic map: curve ${c} has ${n} points`);
    offsets[c + 1] = offsets[c] + n;
    edges[c] = n > 1 ? (closed[c] ? n : n - 1) : 0;
    edgeStart[c + 1] = edgeStart[c] + edges[c];
  }
  const E = edgeStart[C];
  const nPoints = offsets[C];
  const curveOf = new Int32Array(nPoints);
  for (let c = 0; c < C; c++) curveOf.fill(c, offsets[c], offsets[c + 1]);
  const maxEdges = Math.max(...edges, 1);
  return {
    C,
    E,
    nPoints,
    nParams: 2 * C + 2 * E,
    counts: Int32Array.from(counts),
    closed: Uint8Array.from(closed, (v) => (v ? 1 : 0)),
    offsets,
    edges,
    edgeStart,
    curveOf,
    scratch: { c: new Float64Array(maxEdges), s: new Float64Array(maxEdges), L: new Float64Array(maxEdges) },
  };
}

// Closing factors of one closed curve's lengths (IntrinsicMap._closing_factor, one curve): L, c, s
// hold m entries; L is multiplied in place.
function closeCurve(L, c, s, m) {
  let total = 0;
  for (let i = 0; i < m; i++) total = total + Math.abs(L[i]);
  if (!(total > 0)) total = 1;
  let gx = 0;
  let gy = 0;
  let a = 0;
  let b = 0;
  let d = 0;
  for (let i = 0; i < m; i++) {
    const lc = L[i] * c[i];
    const ls = L[i] * s[i];
    gx = gx + lc;
    gy = gy + ls;
    a = a + lc * c[i];
    b = b + lc * s[i];
    d = d + ls * s[i];
  }
  gx = gx / total;
  gy = gy / total;
  a = a / total;
  b = b / total;
  d = d / total;
  if (!(Math.hypot(gx, gy) > 1e-12)) return; // a gap at rounding level is left alone
  const det = a * d - b * b;
  if (det > 1e-6 * (a + d) ** 2) {
    const mux = -(d * gx - b * gy) / det;
    const muy = -(a * gy - b * gx) / det;
    for (let i = 0; i < m; i++) L[i] = L[i] * (1 + mux * c[i] + muy * s[i]);
    return;
  }
  closeThin(L, c, s, m, a - d, 2 * b); // nearly collinear: solve in the principal frame of M
}

// IntrinsicMap._closing_factor_thin for one curve.
function closeThin(L, c, s, m, x2, y2) {
  const psi = 0.5 * Math.atan2(y2, x2);
  const ce = Math.cos(psi);
  const se = Math.sin(psi);
  let total = 0;
  for (let i = 0; i < m; i++) total = total + Math.abs(L[i]);
  const norm = total > 0 ? total : 1;
  let gp = 0;
  let gq = 0;
  let A = 0;
  let B = 0;
  let D = 0;
  for (let i = 0; i < m; i++) {
    const p = c[i] * ce + s[i] * se;
    const q = s[i] * ce - c[i] * se;
    const ln = L[i] / norm;
    const lp = ln * p;
    const lq = ln * q;
    gp = gp + lp;
    gq = gq + lq;
    A = A + lp * p;
    B = B + lp * q;
    D = D + lq * q;
  }
  const flat = !(D > 1e-20 * A); // collinear up to rounding: close along the line only
  const det = flat ? 1 : A * D - B * B;
  const mup = flat ? -gp / (A > 0 ? A : 1) : -(D * gp - B * gq) / det;
  const muq = flat ? 0 : -(A * gq - B * gp) / det;
  for (let i = 0; i < m; i++) {
    const p = c[i] * ce + s[i] * se;
    const q = s[i] * ce - c[i] * se;
    L[i] = L[i] * (1 + mup * p + muq * q);
  }
}

// Render one curve from its own parameters q = [x, y, m angles, m lengths] (its slice of a
// drawing's, IntrinsicMap.curve_map) into out (from outOff), points 0..upTo only (m edges).
function renderOne(q, m, closed, scratch, out, outOff, upTo) {
  let x = q[0];
  let y = q[1];
  out[outOff] = x;
  out[outOff + 1] = y;
  if (m === 0 || upTo === 0) return;
  const { c, s, L } = scratch;
  let phi = 0;
  for (let i = 0; i < m; i++) {
    phi = i === 0 ? q[2] : phi + q[2 + i];
    c[i] = Math.cos(phi);
    s[i] = Math.sin(phi);
    L[i] = q[2 + m + i];
  }
  if (closed) closeCurve(L, c, s, m);
  for (let i = 0; i < upTo; i++) {
    x = x + L[i] * c[i];
    y = y + L[i] * s[i];
    out[outOff + 2 * (i + 1)] = x;
    out[outOff + 2 * (i + 1) + 1] = y;
  }
}

// Indices of curve ci's parameters in a drawing's parameter vector: [x, y, angles, lengths].
function curveIndex(map, ci) {
  const m = map.edges[ci];
  const idx = new Int32Array(2 + 2 * m);
  idx[0] = 2 * ci;
  idx[1] = 2 * ci + 1;
  for (let i = 0; i < m; i++) {
    idx[2 + i] = 2 * map.C + map.edgeStart[ci] + i;
    idx[2 + m + i] = 2 * map.C + map.E + map.edgeStart[ci] + i;
  }
  return idx;
}

// Render curve `ci` of the parameter vector prm (Float64Array, n_params) into out (2 * its points,
// from outOff), its points 0..upTo only (upTo defaults to the whole curve).
export function renderCurve(map, prm, ci, out, outOff = 0, upTo = null) {
  const idx = curveIndex(map, ci);
  const q = new Float64Array(idx.length);
  for (let j = 0; j < idx.length; j++) q[j] = prm[idx[j]];
  const n = map.counts[ci];
  renderOne(q, map.edges[ci], map.closed[ci] === 1, map.scratch, out, outOff, upTo == null ? n - 1 : upTo);
  return out;
}

// The whole drawing (Float64Array 2N) of one parameter vector.
export function renderDrawing(map, prm) {
  const out = new Float64Array(2 * map.nPoints);
  for (let ci = 0; ci < map.C; ci++) renderCurve(map, prm, ci, out, 2 * map.offsets[ci]);
  return out;
}

const CURVE_CACHE_BYTES = 64 * 2 ** 20; // a curve rendered at every vertex is kept up to this size
const VERTEX_CACHE = 64; // vertex images kept (a drag touches a few simplices at a time)

// Lazy vertex images for tug_math.js (createTugState's `images`): vertex v's drawing is
// render(points[v] @ params). handles(p) renders point p's curve at every vertex, once per
// point; vertex(v) renders one whole drawing, a few kept.
export function intrinsicImages({ points, nD, params, counts, closed }) {
  const map = createIntrinsicMap({ counts, closed });
  if (params.length % map.nParams !== 0 || params.length / map.nParams !== nD)
    throw new Error(`intrinsic map: params has ${params.length} numbers, expected ${nD} x ${map.nParams}`);
  const nV = points.length / nD;
  const prm = new Float64Array(map.nParams);
  const paramsOf = (v, lo, hi) => {
    for (let j = lo; j < hi; j++) {
      let acc = 0;
      for (let b = 0; b < nD; b++) acc = acc + points[v * nD + b] * params[b * map.nParams + j];
      prm[j] = acc;
    }
  };
  // curve ci's points 0..upTo at every vertex: (nV, upTo + 1, 2), vertex v's params = points[v] @ params
  const renderCurveAtVertices = (ci, upTo) => {
    const idx = curveIndex(map, ci);
    const k = idx.length;
    const Pc = new Float64Array(nD * k); // the examples' parameters of this curve, contiguous
    for (let b = 0; b < nD; b++) for (let j = 0; j < k; j++) Pc[b * k + j] = params[b * map.nParams + idx[j]];
    const q = new Float64Array(k);
    const m = map.edges[ci];
    const closedCurve = map.closed[ci] === 1;
    const width = 2 * (upTo + 1);
    const out = new Float64Array(nV * width);
    for (let v = 0; v < nV; v++) {
      q.fill(0);
      for (let b = 0; b < nD; b++) {
        const wb = points[v * nD + b];
        const row = b * k;
        for (let j = 0; j < k; j++) q[j] = q[j] + wb * Pc[row + j];
      }
      renderOne(q, m, closedCurve, map.scratch, out, v * width, upTo);
    }
    return out;
  };
  const curveCache = new Map();
  const handleCache = new Map();
  const vertexCache = new Map();
  return {
    map,
    nPoints: map.nPoints,
    handles(p) {
      if (!(p >= 0 && p < map.nPoints)) throw new Error(`point index ${p} is out of range 0..${map.nPoints - 1}`);
      let H = handleCache.get(p);
      if (H) return H;
      const ci = map.curveOf[p];
      const local = p - map.offsets[ci];
      const n = map.counts[ci];
      // a whole curve costs what its last point costs (the closing needs every edge): render all of
      // it at every vertex when that fits CURVE_CACHE_BYTES, so a later press on the curve is free
      const whole = 16 * nV * n <= CURVE_CACHE_BYTES;
      let all = whole ? curveCache.get(ci) : null;
      if (!all) {
        const upTo = whole ? n - 1 : local;
        all = renderCurveAtVertices(ci, upTo);
        if (whole) curveCache.set(ci, all);
      }
      const width = whole ? 2 * n : 2 * (local + 1);
      H = new Float64Array(2 * nV);
      for (let v = 0; v < nV; v++) {
        H[2 * v] = all[v * width + 2 * local];
        H[2 * v + 1] = all[v * width + 2 * local + 1];
      }
      handleCache.set(p, H);
      return H;
    },
    vertex(v) {
      let img = vertexCache.get(v);
      if (img) return img;
      paramsOf(v, 0, map.nParams);
      img = renderDrawing(map, prm);
      if (vertexCache.size >= VERTEX_CACHE) vertexCache.delete(vertexCache.keys().next().value);
      vertexCache.set(v, img);
      return img;
    },
  };
}

// The `images` of a tug canvas geometry spec (sfwidgets/widgets/tug_canvas.py `_space_geometry`):
// null for a linear map (its basis holds the images), else intrinsicImages of its `rendering`.
// decode turns the codec's {dtype, shape, buffer} into a typed array (js/codec.js decodeData).
export function imagesOf(spec, decode) {
  const r = spec.rendering;
  if (r == null) return null;
  if (r.name !== "intrinsic") throw new Error(`tug canvas: no browser renderer for the ${r.name} map`);
  return intrinsicImages({
    points: decode(spec.points),
    nD: spec.nD,
    params: decode(r.params),
    counts: r.counts,
    closed: r.closed,
  });
}
