// The lower half of CorrespondenceEditor (moved out of correspondence.js unchanged): the points
// per curve input, the registered drawings Python sends (trait "preview", with each anchor's
// point), a 50 % blend of two of them chosen with two selects, and the report (trait "issues").
import { decodeData } from "./codec.js";
import { fmt as fmtTo } from "./coords.js";
import { el } from "./dom.js";
import { coloredCurvesMarkup, decimalsFor, escapeAttr, fitViewBox } from "./svg_render.js";

const PREVIEW_PX = 150;
const BLEND_PX = 220;

const fmt = (v) => fmtTo(v, 6);

export function createPreview({
  model,
  root,
  previewBox,
  issuesBox,
  bFamily,
  blendA,
  blendB,
  ppc,
  status,
  send,
  palette,
}) {
  let blend = [0, 1];
  let blendChosen = false; // the author picked the pair: keep it while the drawings allow

  function fillBlendSelects() {
    const ds = model.get("drawings") || [];
    if (!blendChosen || blend.some((k) => k >= ds.length)) blend = [0, Math.min(1, Math.max(0, ds.length - 1))];
    for (const [i, sel] of [
      [0, blendA],
      [1, blendB],
    ]) {
      sel.textContent = "";
      ds.forEach((d, k) => {
        sel.appendChild(el("option", { value: String(k) }, d.name));
      });
      sel.value = String(blend[i]);
    }
  }

  function drawPreview() {
    const p = model.get("preview") || {};
    previewBox.textContent = "";
    bFamily.disabled = !!(p.error || !p.points) || (model.get("drawings") || []).length < 2;
    if (p.error || !p.points) {
      // the problems themselves are listed below (the session's report)
      previewBox.appendChild(
        el(
          "div",
          { class: "sfw-hint", "data-testid": "sfw-preview-error", title: p.error || "" },
          p.error ? "No preview until the problems below are fixed." : "Nothing to register yet.",
        ),
      );
      root.dataset.previewPoints = "";
      return;
    }
    const arrays = p.points.map((a) => decodeData(a));
    const vb = fitViewBox(arrays, 0.06);
    const dec = decimalsFor(Math.max(vb[2], vb[3]));
    const anchors = model.get("anchors") || [];
    const curveOf = new Map(anchors.map((a) => [a.id, a.curve]));
    const names = (model.get("drawings") || []).map((d) => d.name);
    const dots = (pts, px) =>
      (p.anchors || [])
        .map(([id, j]) => {
          const colour = palette()[(curveOf.get(id) ?? 0) % palette().length];
          return (
            `<circle class="sfw-preview-dot" data-anchor-point="${j}" ` +
            `cx="${fmt(pts[2 * j])}" cy="${fmt(pts[2 * j + 1])}" ` +
            `r="${fmt((3.5 * Math.max(vb[2], vb[3])) / px)}" fill="${escapeAttr(colour)}"/>`
          );
        })
        .join("");
    const figure = (pts, px, label, cls, testid) => {
      const box = el("div", { class: "sfw-correspond-figure" });
      const card = el("div", { class: `sfw-card ${cls}`, "data-testid": testid });
      card.innerHTML =
        `<svg xmlns="http://www.w3.org/2000/svg" viewBox="${vb.map(fmt).join(" ")}" ` +
        `preserveAspectRatio="xMidYMid meet">` +
        `${coloredCurvesMarkup(pts, p.counts, p.closed, palette(), dec, 1.5)}${dots(pts, px)}</svg>`;
      box.append(card, el("div", { class: "sfw-caption" }, label));
      previewBox.appendChild(box);
    };
    arrays.forEach((pts, k) => {
      figure(pts, PREVIEW_PX, names[k] || `drawing ${k + 1}`, "sfw-preview-card", "sfw-preview-drawing");
    });
    if (arrays.length >= 2) {
      const [a, b] = [Math.min(blend[0], arrays.length - 1), Math.min(blend[1], arrays.length - 1)];
      const mid = new Float64Array(arrays[a].length);
      for (let i = 0; i < mid.length; i++) mid[i] = 0.5 * (arrays[a][i] + arrays[b][i]);
      figure(mid, BLEND_PX, `50 % ${names[a]} + 50 % ${names[b]}`, "sfw-preview-blend", "sfw-preview-blend");
    }
    root.dataset.previewPoints = String(p.n_points);
  }

  function drawIssues() {
    issuesBox.textContent = "";
    for (const i of model.get("issues") || []) {
      issuesBox.appendChild(el("li", { class: `sfw-issue sfw-issue-${i.level}`, "data-level": i.level }, i.text));
    }
  }

  function onBlend() {
    blend = [Number(blendA.value), Number(blendB.value)];
    blendChosen = true;
    drawPreview();
  }

  function drawPpc() {
    const v = model.get("points_per_curve");
    if (Array.isArray(v)) {
      ppc.value = "";
      ppc.placeholder = "per curve";
    } else {
      ppc.placeholder = "auto";
      if (document.activeElement !== ppc) ppc.value = v === null || v === undefined ? "" : String(v);
    }
  }

  function onPpc() {
    const raw = ppc.value.trim();
    const v = raw === "" ? null : Number(raw);
    if (v !== null && !(Number.isInteger(v) && v >= 1)) {
      status.textContent = "Points per curve must be a whole number (or empty for automatic).";
      return;
    }
    const now = model.get("points_per_curve");
    if (v === (now === undefined ? null : now)) return; // Enter and then change: send once
    send({ type: "points_per_curve", value: v });
  }

  function onPpcKey(e) {
    // Enter commits the number here (JupyterLab's notebook keys would otherwise take it)
    if (e.key !== "Enter") return;
    e.preventDefault();
    e.stopPropagation();
    onPpc();
  }

  return { fillBlendSelects, drawPreview, drawIssues, drawPpc, onPpc, onPpcKey, onBlend };
}
