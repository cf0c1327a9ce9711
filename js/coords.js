// Pure coordinate helpers shared by the widgets' front ends: numbers as short SVG text, and
// the mapping between an SVG element's drawing (user) units and the page's client pixels.
// No DOM state: an SVG element is only asked for its screen matrix.

const SCALES = Array.from({ length: 9 }, (_, k) => 10 ** k);

/**
 * `v` rounded to `decimals` (0..8) places, as short text for an SVG attribute: no trailing
 * zeros, -0 as 0, and a value that is not finite as 0 (an attribute must stay readable).
 * Rounding and printing the shortest form of that double gives toFixed's text without its
 * trailing zeros at a fraction of the cost (a drag rebuilds a 2,000-point path every frame).
 */
export function fmt(v, decimals = 3) {
  const m = SCALES[decimals];
  const r = Math.round(v * m) / m;
  return r === 0 || !Number.isFinite(r) ? "0" : String(r);
}

/** (x, y) through the 2-D affine matrix m = {a, b, c, d, e, f} (SVG's order): [x', y']. */
export function applyMatrix(m, x, y) {
  return [m.a * x + m.c * y + m.e, m.b * x + m.d * y + m.f];
}

/** The inverse of the 2-D affine matrix m = {a, b, c, d, e, f}; null when m is singular. */
export function invertMatrix(m) {
  const det = m.a * m.d - m.b * m.c;
  if (!det || !Number.isFinite(det)) return null;
  return {
    a: m.d / det,
    b: -m.b / det,
    c: -m.c / det,
    d: m.a / det,
    e: (m.c * m.f - m.d * m.e) / det,
    f: (m.b * m.e - m.a * m.f) / det,
  };
}

/** Drawing units (x, y) of `svg` -> client pixels [x, y]; null while it is not laid out. */
export function toScreen(svg, x, y) {
  const m = svg && svg.getScreenCTM();
  return m ? applyMatrix(m, x, y) : null;
}

/** Client pixels (x, y), e.g. a pointer event's clientX / clientY -> drawing units [x, y] of
 * `svg`; null while it is not laid out. */
export function toDrawing(svg, x, y) {
  const m = svg && svg.getScreenCTM();
  const inv = m && invertMatrix(m);
  return inv ? applyMatrix(inv, x, y) : null;
}
