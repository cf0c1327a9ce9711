// Pure SVG rendering of drawings: flat points + curve topology + styles -> SVG strings.
// No DOM access here; the widgets put the strings into <path d> attributes or innerHTML.
// Points are a flat array [x0, y0, x1, y1, ...] with the curves concatenated in order, as in
// Drawing.points of the Python side; `counts` gives each curve's point count.
import { fmt } from "./coords.js";

// The SVG presentation attributes a curve's style may set, and the defaults of a curve that sets
// none: the twins of geometry/svg_write.py STYLE_ATTRS and geometry/drawing.py DEFAULT_STYLE
// (tests/test_js_constants.py compares them).
export const STYLE_KEYS = [
  "stroke",
  "fill",
  "stroke-width",
  "opacity",
  "fill-opacity",
  "stroke-opacity",
  "stroke-linejoin",
  "stroke-linecap",
  "stroke-dasharray",
  "fill-rule",
];
export const DEFAULT_STYLE = { stroke: "currentColor", fill: "none", "stroke-width": 2 };

/**
 * A curve topology ({counts, closed, styles}) with every list present: a view can render before
 * the model's first update arrives, when the trait is still its empty default.
 */
export function topologyOf(value) {
  const t = value || {};
  return { counts: t.counts || [], closed: t.closed || [], styles: t.styles || [] };
}

/** Text safe inside a double-quoted XML attribute. */
export function escapeAttr(value) {
  return String(value)
    .replace(/&/g, "&amp;")
    .replace(/</g, "&lt;")
    .replace(/>/g, "&gt;")
    .replace(/"/g, "&quot;")
    .replace(/'/g, "&#39;");
}

/** Decimals to write so that a coordinate is exact to about 1/10,000 of `size`. */
export function decimalsFor(size) {
  if (!(size > 0) || !Number.isFinite(Number(size))) return 3;
  return Math.max(0, Math.min(8, 4 - Math.floor(Math.log10(size))));
}

/** The path data of one curve: points[2*start ...] for `count` points, closed with Z. */
export function pathData(points, start, count, closed, decimals = 3) {
  if (count <= 0) return "";
  let d = "M" + fmt(points[2 * start], decimals) + " " + fmt(points[2 * start + 1], decimals);
  for (let i = 1; i < count; i++) {
    const j = 2 * (start + i);
    d += "L" + fmt(points[j], decimals) + " " + fmt(points[j + 1], decimals);
  }
  if (count === 1) d += "l0 0"; // a lone point still draws with round caps
  if (closed && count > 2) d += "Z";
  return d;
}

/** Path data of every curve of a drawing (an array of strings, one per curve). */
export function drawingPaths(points, counts, closed, decimals = 3) {
  const out = new Array(counts.length);
  let start = 0;
  for (let c = 0; c < counts.length; c++) {
    out[c] = pathData(points, start, counts[c], !!closed[c], decimals);
    start += counts[c];
  }
  return out;
}

/**
 * <path> markup of every curve, curve c stroked in palette[c] (modulo its length) at `width`
 * screen pixels: the import and correspondence views colour curves by position, not by style.
 */
export function coloredCurvesMarkup(points, counts, closed, palette, decimals, width = 2) {
  let out = "";
  let start = 0;
  for (let c = 0; c < counts.length; c++) {
    out +=
      `<path data-curve="${c}" d="${pathData(points, start, counts[c], !!closed[c], decimals)}" fill="none" ` +
      `stroke="${escapeAttr(palette[c % palette.length])}" stroke-width="${width}" stroke-linejoin="round" ` +
      `stroke-linecap="round" vector-effect="non-scaling-stroke"/>`;
    start += counts[c];
  }
  return out;
}

/** [x, y, width, height] around all the given flat point arrays, with a relative margin. */
export function fitViewBox(pointArrays, margin = 0.05) {
  let x0 = Infinity,
    y0 = Infinity,
    x1 = -Infinity,
    y1 = -Infinity;
  for (const p of pointArrays) {
    for (let i = 0; i + 1 < p.length; i += 2) {
      const x = p[i],
        y = p[i + 1];
      if (x < x0) x0 = x;
      if (x > x1) x1 = x;
      if (y < y0) y0 = y;
      if (y > y1) y1 = y;
    }
  }
  if (!(x1 >= x0)) return [0, 0, 1, 1];
  const w = Math.max(x1 - x0, 1e-9),
    h = Math.max(y1 - y0, 1e-9);
  const pad = margin * Math.max(w, h);
  return [x0 - pad, y0 - pad, w + 2 * pad, h + 2 * pad];
}

/**
 * A curve style as [name, value] attribute pairs (defaults filled in, unknown keys dropped).
 * Strokes do not scale with the view (vector-effect) so that small cards stay legible;
 * `strokeScale` multiplies the width (a card drawn at a quarter size passes about 0.5).
 */
export function styleAttributes(style, strokeScale = 1) {
  const merged = Object.assign({}, DEFAULT_STYLE, style || {});
  const out = [];
  for (const k of STYLE_KEYS) {
    if (merged[k] === undefined || merged[k] === null) continue;
    let v = merged[k];
    if (k === "stroke-width") {
      const w = parseFloat(v);
      v = Number.isFinite(w) ? Math.min(8, Math.max(0.75, w * strokeScale)) : 2;
    }
    out.push([k, String(v)]);
  }
  out.push(["vector-effect", "non-scaling-stroke"]);
  return out;
}

/** SVG markup (<path> elements) for one drawing: topo = {counts, closed, styles}. */
export function drawingMarkup(points, topo, { decimals = 3, strokeScale = 1, cls = "" } = {}) {
  const ds = drawingPaths(points, topo.counts, topo.closed, decimals);
  const styles = topo.styles || [];
  let out = "";
  for (let c = 0; c < ds.length; c++) {
    const attrs = styleAttributes(styles[c], strokeScale)
      .map(([k, v]) => `${k}="${escapeAttr(v)}"`)
      .join(" ");
    const klass = cls ? ` class="${escapeAttr(cls)}"` : "";
    out += `<path data-curve="${c}"${klass} d="${ds[c]}" ${attrs}/>`;
  }
  return out;
}

/** A whole <svg> element's markup for one drawing, fitted to viewBox (or the drawing). */
export function svgMarkup(
  points,
  topo,
  { viewBox = null, width = null, height = null, strokeScale = 1, title = "" } = {},
) {
  const vb = viewBox || fitViewBox([points]);
  const dec = decimalsFor(Math.max(vb[2], vb[3]));
  const size = (width ? ` width="${width}"` : "") + (height ? ` height="${height}"` : "");
  const t = title ? `<title>${escapeAttr(title)}</title>` : "";
  return (
    `<svg xmlns="http://www.w3.org/2000/svg" viewBox="${vb.map((v) => fmt(v, dec)).join(" ")}"` +
    `${size} preserveAspectRatio="xMidYMid meet">${t}` +
    drawingMarkup(points, topo, { decimals: dec, strokeScale }) +
    `</svg>`
  );
}
