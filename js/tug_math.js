// Tugging math for the browser: the same algorithm as sfwidgets/ops/tugging.py, step for
// step (same formulas, same order of operations, same epsilons), on Float64Arrays.
// Pure ES module: no DOM, no imports.
//
// State: a simplex of the mesh and local barycentric coordinates (length nMax, aligned with
// the simplex's row of `simplices`, zeros in the padding). A vertex's image is
// coords[v] @ basis (linear map: basis = example images, coords = vertex weights; with
// coords omitted, basis holds one vertex image per row), or, for a nonlinear map, comes from
// `images` (js/intrinsic_map.js intrinsicImages: handles(p) and vertex(v), rendered lazily,
// the twin of ImageSpace.handle_positions), and basis is omitted.

export const ZERO = 1e-12; // a local coordinate <= ZERO is 0
export const PINV_RCOND = 1e-10; // relative eigenvalue cutoff of pinv(A A^T)
export const IMPROVE_RTOL = 1e-9; // x scale: smaller improvements mean blocked
export const TIE_RTOL = 1e-12; // x scale: candidates this close to the best are tied
export const TOL_RTOL = 1e-9; // x scale: default "target reached" distance

function f64(a, name) {
  if (a instanceof Float64Array) return a;
  if (a == null) throw new Error(`createTugState: ${name} is missing`);
  return Float64Array.from(a);
}

export function createTugState({ points, nD, simplices, nMax, basis = null, coords = null, nPoints, images = null }) {
  points = f64(points, "points");
  if (images != null && images.nPoints !== nPoints)
    throw new Error(`createTugState: images are of ${images.nPoints} points, expected ${nPoints}`);
  basis = images == null ? f64(basis, "basis") : null;
  const sim = simplices instanceof Int32Array ? simplices : Int32Array.from(simplices);
  if (!(nD > 0) || points.length % nD !== 0)
    throw new Error(`createTugState: points length ${points.length} is not a multiple of nD=${nD}`);
  if (!(nMax > 0) || sim.length % nMax !== 0)
    throw new Error(`createTugState: simplices length ${sim.length} is not a multiple of nMax=${nMax}`);
  const m = points.length / nD;
  const S = sim.length / nMax;
  const width = 2 * nPoints;
  let nb = m;
  if (coords != null) {
    coords = f64(coords, "coords");
    if (coords.length % m !== 0)
      throw new Error(`createTugState: coords length ${coords.length} is not a multiple of ${m} vertices`);
    nb = coords.length / m;
  }
  if (images == null && basis.length !== nb * width)
    throw new Error(`createTugState: basis has ${basis.length} numbers, expected ${nb} x ${width}`);
  const sizes = new Int32Array(S);
  const lists = Array.from({ length: m }, () => []);
  for (let j = 0; j < S; j++) {
    let k = 0;
    for (let i = 0; i < nMax; i++) {
      const v = sim[j * nMax + i];
      if (v < 0) break;
      if (v >= m) throw new Error(`createTugState: simplex ${j} uses vertex ${v} but there are ${m}`);
      lists[v].push(j);
      k++;
    }
    sizes[j] = k;
  }
  const incidence = lists.map((l) => Int32Array.from(l));
  return { points, nD, m, simplices: sim, nMax, S, sizes, basis, coords, nb, nPoints, width, incidence, images };
}

export function handlePositions(state, pointIndex) {
  const { m, nb, coords, basis, width, nPoints } = state;
  if (!(pointIndex >= 0 && pointIndex < nPoints))
    throw new Error(`point index ${pointIndex} is out of range 0..${nPoints - 1}`);
  if (state.images != null) return state.images.handles(pointIndex);
  const H = new Float64Array(2 * m);
  const cx = 2 * pointIndex;
  for (let v = 0; v < m; v++) {
    if (coords == null) {
      H[2 * v] = basis[v * width + cx];
      H[2 * v + 1] = basis[v * width + cx + 1];
      continue;
    }
    let x = 0;
    let y = 0;
    for (let b = 0; b < nb; b++) {
      const c = coords[v * nb + b];
      x = x + c * basis[b * width + cx];
      y = y + c * basis[b * width + cx + 1];
    }
    H[2 * v] = x;
    H[2 * v + 1] = y;
  }
  return H;
}

// Weights of a simplex point: sum_i local_i * points[v_i], in column order.
export function weightsOf(state, simplex, local) {
  const { nD, nMax, simplices, points } = state;
  const w = new Float64Array(nD);
  for (let i = 0; i < nMax; i++) {
    const v = simplices[simplex * nMax + i];
    if (v < 0) continue;
    for (let a = 0; a < nD; a++) w[a] = w[a] + local[i] * points[v * nD + a];
  }
  return w;
}

// Solve the small dense system M x = r (n x n, row-major) by Gaussian elimination with
// partial pivoting; returns null when singular.
function solveSmall(M, r, n) {
  const A = Float64Array.from(M);
  const x = Float64Array.from(r);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let i = c + 1; i < n; i++) if (Math.abs(A[i * n + c]) > Math.abs(A[p * n + c])) p = i;
    if (Math.abs(A[p * n + c]) < 1e-300) return null;
    if (p !== c) {
      for (let j = 0; j < n; j++) [A[c * n + j], A[p * n + j]] = [A[p * n + j], A[c * n + j]];
      [x[c], x[p]] = [x[p], x[c]];
    }
    for (let i = c + 1; i < n; i++) {
      const f = A[i * n + c] / A[c * n + c];
      for (let j = c; j < n; j++) A[i * n + j] -= f * A[c * n + j];
      x[i] -= f * x[c];
    }
  }
  for (let c = n - 1; c >= 0; c--) {
    let s = x[c];
    for (let j = c + 1; j < n; j++) s -= A[c * n + j] * x[j];
    x[c] = s / A[c * n + c];
  }
  return x;
}

// The simplex containing weights w (boundaries included up to tol) and w's local
// coordinates there, or null when w is outside the mesh.
export function locate(state, w, tol = 1e-9) {
  const { nD, nMax, S, sizes, simplices, points } = state;
  for (let j = 0; j < S; j++) {
    const k = sizes[j];
    const base = simplices[j * nMax];
    const lam = new Float64Array(nMax);
    if (k === 1) {
      lam[0] = 1;
    } else {
      const n = k - 1;
      const M = new Float64Array(n * n);
      const r = new Float64Array(n);
      for (let a = 0; a < n; a++) {
        const va = simplices[j * nMax + a + 1];
        for (let d = 0; d < nD; d++)
          r[a] += (points[va * nD + d] - points[base * nD + d]) * (w[d] - points[base * nD + d]);
        for (let b = 0; b < n; b++) {
          const vb = simplices[j * nMax + b + 1];
          let s = 0;
          for (let d = 0; d < nD; d++)
            s += (points[va * nD + d] - points[base * nD + d]) * (points[vb * nD + d] - points[base * nD + d]);
          M[a * n + b] = s;
        }
      }
      const x = solveSmall(M, r, n);
      if (x == null) continue;
      let sum = 0;
      for (let a = 0; a < n; a++) {
        lam[a + 1] = x[a];
        sum += x[a];
      }
      lam[0] = 1 - sum;
    }
    let ok = true;
    for (let i = 0; i < k; i++) if (lam[i] < -tol) ok = false;
    if (!ok) continue;
    const back = weightsOf(state, j, lam);
    let err = 0;
    for (let d = 0; d < nD; d++) err = Math.max(err, Math.abs(back[d] - w[d]));
    if (err > 10 * tol) continue;
    let s = 0;
    for (let i = 0; i < k; i++) {
      lam[i] = Math.max(lam[i], 0);
      s += lam[i];
    }
    for (let i = 0; i < k; i++) lam[i] /= s;
    return { simplex: j, local: lam };
  }
  return null;
}

// pinv(A^T A) c for a 2-row problem: ax, ay are the n centred columns (zeros where not free).
function solve2(ax, ay, n, c0, c1) {
  let a = 0;
  let b = 0;
  let d = 0;
  for (let i = 0; i < n; i++) a = a + ax[i] * ax[i];
  for (let i = 0; i < n; i++) b = b + ax[i] * ay[i];
  for (let i = 0; i < n; i++) d = d + ay[i] * ay[i];
  let det = 0;
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      const cross = ax[i] * ay[j] - ax[j] * ay[i];
      det = det + cross * cross;
    }
  }
  const half = (a - d) * 0.5;
  const disc = Math.sqrt(half * half + b * b);
  const l1 = (a + d) * 0.5 + disc;
  if (!(l1 > 0)) return [0, 0];
  const l2 = det / l1;
  if (l2 > PINV_RCOND * l1) return [(d * c0 - b * c1) / det, (a * c1 - b * c0) / det];
  let ux = a >= d ? l1 - d : b;
  let uy = a >= d ? b : l1 - a;
  let nu = Math.sqrt(ux * ux + uy * uy);
  if (!(nu > 0)) nu = 1;
  ux = ux / nu;
  uy = uy / nu;
  const proj = (ux * c0 + uy * c1) / l1;
  return [ux * proj, uy * proj];
}

// Tangent direction of one candidate (columns 0..n-1, k real), fixing coordinates that would leave it.
function direction(Hx, Hy, lam, k, n, c0, c1) {
  const fixed = new Uint8Array(n);
  for (let i = k; i < n; i++) fixed[i] = 1;
  const ax = new Float64Array(n);
  const ay = new Float64Array(n);
  let dlam = new Float64Array(n);
  for (let iter = 0; iter < n + 1; iter++) {
    let nf = 0;
    let mx = 0;
    let my = 0;
    for (let i = 0; i < n; i++) {
      if (fixed[i]) continue;
      nf++;
    }
    for (let i = 0; i < n; i++) mx = mx + (fixed[i] ? 0 : Hx[i]);
    for (let i = 0; i < n; i++) my = my + (fixed[i] ? 0 : Hy[i]);
    mx = mx / Math.max(nf, 1);
    my = my / Math.max(nf, 1);
    for (let i = 0; i < n; i++) {
      ax[i] = fixed[i] ? 0 : Hx[i] - mx;
      ay[i] = fixed[i] ? 0 : Hy[i] - my;
    }
    const [wx, wy] = solve2(ax, ay, n, c0, c1);
    dlam = new Float64Array(n);
    let any = false;
    for (let i = 0; i < n; i++) {
      let v = 0;
      v = v + ax[i] * wx;
      v = v + ay[i] * wy;
      dlam[i] = !fixed[i] && nf >= 2 ? v : 0;
    }
    for (let i = 0; i < n; i++) {
      if (!fixed[i] && lam[i] <= ZERO && dlam[i] < 0) {
        fixed[i] = 1;
        any = true;
      }
    }
    if (!any) break;
  }
  return dlam;
}

function positionOf(state, H, simplex, local) {
  const { nMax, simplices } = state;
  let x = 0;
  let y = 0;
  for (let i = 0; i < nMax; i++) {
    const v = simplices[simplex * nMax + i];
    if (v < 0) continue;
    x = x + local[i] * H[2 * v];
    y = y + local[i] * H[2 * v + 1];
  }
  return [x, y];
}

// Drag drawing point `pointIndex` toward target [x, y] from {simplex, local}.
// Returns {simplex, local, weights, blocked, iterations, distance}.
export function tugStep(state, start, pointIndex, target, { maxIter = 64, tol = null } = {}) {
  const { nMax, simplices, incidence, sizes, m } = state;
  const H = handlePositions(state, pointIndex);
  let xmin = Infinity;
  let xmax = -Infinity;
  let ymin = Infinity;
  let ymax = -Infinity;
  for (let v = 0; v < m; v++) {
    xmin = Math.min(xmin, H[2 * v]);
    xmax = Math.max(xmax, H[2 * v]);
    ymin = Math.min(ymin, H[2 * v + 1]);
    ymax = Math.max(ymax, H[2 * v + 1]);
  }
  const scale = Math.max(xmax - xmin, ymax - ymin) || 1.0;
  const stopTol = tol == null ? TOL_RTOL * scale : tol;
  const tx = target[0];
  const ty = target[1];
  let s = start.simplex;
  if (!(s >= 0 && s < state.S)) throw new Error(`tugStep: simplex ${s} is not a simplex of the mesh`);
  if (start.local.length > nMax)
    throw new Error(`tugStep: local has ${start.local.length} entries, more than nMax=${nMax}`);
  let lam = new Float64Array(nMax);
  lam.set(start.local);
  let [px, py] = positionOf(state, H, s, lam);
  let c0 = tx - px;
  let c1 = ty - py;
  let dist = Math.sqrt(c0 * c0 + c1 * c1);
  let blocked = false;
  let it = 0;
  const n = nMax;
  while (it < maxIter && dist > stopTol) {
    // within stopTol (0 included) is reached, not blocked
    const support = [];
    const supportLam = [];
    for (let i = 0; i < n; i++) {
      const v = simplices[s * n + i];
      if (v >= 0 && lam[i] > ZERO) {
        support.push(v);
        supportLam.push(lam[i]);
      }
    }
    const cand = [];
    for (const j of incidence[support[0]]) {
      let all = true;
      for (let q = 1; q < support.length && all; q++) {
        let found = false;
        for (let i = 0; i < sizes[j]; i++) if (simplices[j * n + i] === support[q]) found = true;
        all = found;
      }
      if (all) cand.push(j);
    }
    const results = [];
    let bestObj = Infinity;
    for (const j of cand) {
      const k = sizes[j];
      const lamc = new Float64Array(n);
      const Hx = new Float64Array(n);
      const Hy = new Float64Array(n);
      for (let i = 0; i < k; i++) {
        const v = simplices[j * n + i];
        const q = support.indexOf(v);
        lamc[i] = q >= 0 ? supportLam[q] : 0;
        Hx[i] = H[2 * v];
        Hy[i] = H[2 * v + 1];
      }
      const dlam = direction(Hx, Hy, lamc, k, n, c0, c1);
      let qx = 0;
      let qy = 0;
      for (let i = 0; i < n; i++) {
        qx = qx + dlam[i] * Hx[i];
        qy = qy + dlam[i] * Hy[i];
      }
      let tmin = Infinity;
      const ti = new Float64Array(n);
      for (let i = 0; i < n; i++) {
        ti[i] = dlam[i] < 0 ? lamc[i] / -dlam[i] : Infinity;
        tmin = Math.min(tmin, ti[i]);
      }
      const t = Math.min(1.0, tmin);
      const rx = c0 - t * qx;
      const ry = c1 - t * qy;
      const obj = Math.sqrt(rx * rx + ry * ry);
      bestObj = Math.min(bestObj, obj);
      results.push({ j, lamc, dlam, ti, t, obj });
    }
    let choice = null;
    for (const r of results) {
      if (r.obj <= bestObj + TIE_RTOL * scale) {
        choice = r;
        break;
      }
    }
    if (dist - choice.obj <= IMPROVE_RTOL * scale) {
      blocked = true;
      break;
    }
    const step = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      step[i] = choice.lamc[i] + choice.t * choice.dlam[i];
      if (choice.dlam[i] < 0 && choice.ti[i] <= choice.t) step[i] = 0;
      if (step[i] <= ZERO) step[i] = 0;
    }
    let sum = 0;
    for (let i = 0; i < n; i++) sum = sum + step[i];
    for (let i = 0; i < n; i++) step[i] = step[i] / sum;
    lam = step;
    s = choice.j;
    [px, py] = positionOf(state, H, s, lam);
    c0 = tx - px;
    c1 = ty - py;
    dist = Math.sqrt(c0 * c0 + c1 * c1);
    it++;
  }
  return { simplex: s, local: lam, weights: weightsOf(state, s, lam), blocked, iterations: it, distance: dist };
}

// The drawing's points (Float64Array 2N) at a simplex point.
export function renderPoints(state, simplex, local) {
  const { nMax, simplices, coords, nb, basis, width, images } = state;
  if (images != null) {
    const out = new Float64Array(width);
    for (let i = 0; i < nMax; i++) {
      const v = simplices[simplex * nMax + i];
      if (v < 0 || local[i] === 0) continue;
      const img = images.vertex(v);
      for (let e = 0; e < width; e++) out[e] += local[i] * img[e];
    }
    return out;
  }
  const coef = new Float64Array(nb);
  for (let i = 0; i < nMax; i++) {
    const v = simplices[simplex * nMax + i];
    if (v < 0) continue;
    if (coords == null) {
      coef[v] += local[i];
    } else {
      for (let b = 0; b < nb; b++) coef[b] += local[i] * coords[v * nb + b];
    }
  }
  const out = new Float64Array(width);
  for (let b = 0; b < nb; b++) {
    const c = coef[b];
    if (c === 0) continue;
    for (let e = 0; e < width; e++) out[e] += c * basis[b * width + e];
  }
  return out;
}

// Index of the drawing point (pts: Float64Array 2N) nearest to (x, y).
export function nearestPoint(_state, pts, x, y) {
  let best = -1;
  let bestD = Infinity;
  for (let i = 0; i < pts.length / 2; i++) {
    const dx = pts[2 * i] - x;
    const dy = pts[2 * i + 1] - y;
    const d = dx * dx + dy * dy;
    if (d < bestD) {
      bestD = d;
      best = i;
    }
  }
  return best;
}
