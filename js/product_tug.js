// Product tug: one drag point owned by several factors of a ProductFamily. Pure math over the
// per-factor tug states of tug_math.js, with no DOM, so node tests it against Python
// (tests/js/product_tug.test.mjs). A product is {factors, owners, nOwners}:
//   factors: [{tug, off, nD, wholeOf: Int32Array}] (tug_math state, offset in the whole
//            weights, dimension, the whole-drawing point of every part point),
//   owners:  for every whole point, its [factor, part point] pairs,
//   nOwners: every whole point's owner count.
// A single-family geometry is the product with one factor and owners null.
import { locate, renderPoints, tugStep } from "./tug_math.js";

// For every whole point, its [factor index, part point] pairs.
export function ownersOf(factors, nPoints) {
  const owners = Array.from({ length: nPoints }, () => []);
  factors.forEach((f, fi) => f.wholeOf.forEach((wp, j) => owners[wp].push([fi, j])));
  return owners;
}

// Each factor's simplex and local coordinates of the weights w (and its part's points);
// null for a factor whose part of w is outside its complex.
export function locateFactors(product, w) {
  const { factors, owners } = product;
  return factors.map((f) => {
    const found = locate(f.tug, owners ? w.subarray(f.off, f.off + f.nD) : w, 1e-7);
    if (!found) return null;
    return { simplex: found.simplex, local: found.local, points: owners ? renderPoints(f.tug, found.simplex, found.local) : null };
  });
}

// The whole drawing's points from every factor's part points (a shared point at its owners' mean).
export function composePoints(product, parts) {
  const { factors, nOwners } = product;
  const n = nOwners.length;
  const out = new Float64Array(2 * n);
  factors.forEach((f, fi) => {
    const P = parts[fi];
    const W = f.wholeOf;
    for (let j = 0; j < W.length; j++) {
      out[2 * W[j]] += P[2 * j];
      out[2 * W[j] + 1] += P[2 * j + 1];
    }
  });
  for (let i = 0; i < n; i++) {
    out[2 * i] /= nOwners[i];
    out[2 * i + 1] /= nOwners[i];
  }
  return out;
}

// One tug step of every factor owning whole point `point` toward `target`, from the factor
// states `states` ([{simplex, local, points}]). Returns the new states, the concatenated
// weights, the whole drawing and whether any owner was held back. `options` goes to tugStep.
export function tugOwners(product, states, weights, point, target, options) {
  const { factors, owners } = product;
  const next = states.slice();
  const w = Float64Array.from(weights);
  let anyBlocked = false;
  for (const [fi, j] of owners[point]) {
    const f = factors[fi];
    const r = tugStep(f.tug, { simplex: states[fi].simplex, local: states[fi].local }, j, target, options);
    next[fi] = { simplex: r.simplex, local: r.local, points: renderPoints(f.tug, r.simplex, r.local) };
    w.set(r.weights, f.off);
    anyBlocked = anyBlocked || r.blocked;
  }
  return { states: next, weights: w, points: composePoints(product, next.map((st) => st.points)), blocked: anyBlocked };
}
