// CorrespondenceEditor: click a point on a curve in one drawing, then the same point in each
// of the others, to make an anchor (a numbered marker in every drawing). Drag a marker along
// its curve; select it and press Delete (or its x in the list) to remove it. Below: the
// registered drawings from Python and a 50 % blend of two of them. A click within SNAP_PX of a
// vertex takes the vertex (an int point index), elsewhere the point of the curve under the
// pointer (an arc-length fraction in [0, 1)). Messages carry `seq` (Python echoes it) and the
// `arrangement` they were made against (Python drops them if the curves changed meanwhile).
import { el } from "./dom.js";
import { decodeData } from "./codec.js";
import { fmt as fmtTo, toDrawing, toScreen } from "./coords.js";
import { createPreview } from "./correspondence_preview.js";
import { curveOffsets, entryAt } from "./curves.js";
import { widgetKit } from "./kit.js";
import { coloredCurvesMarkup, decimalsFor, escapeAttr, fitViewBox } from "./svg_render.js";

const SNAP_PX = 7;
const HIT_PX = 14;
const DRAG_PX = 3;

const fmt = (v) => fmtTo(v, 6);

function render({ model, el: host }) {
  const root = el("div", {
    class: "sfw-widget sfw-correspond",
    "data-testid": "sfw-correspond",
    "data-sent-seq": "0",
    "data-echo-seq": "0",
    tabindex: "0",
    "data-lm-suppress-shortcuts": "true",
    role: "group",
    "aria-label": "Point correspondences",
  });
  const hint = el("div", { class: "sfw-hint", "data-testid": "sfw-pending", "aria-live": "polite" });
  const bCancel = el(
    "button",
    { type: "button", class: "sfw-btn", "data-testid": "sfw-cancel-anchor" },
    "Cancel anchor",
  );
  const hintRow = el("div", { class: "sfw-toolbar" });
  hintRow.append(hint, bCancel);
  const stagesBox = el("div", { class: "sfw-correspond-stages", "data-testid": "sfw-correspond-stages" });
  const anchorList = el("ul", { class: "sfw-anchor-list", "data-testid": "sfw-anchor-list" });
  const controls = el("div", { class: "sfw-correspond-controls" });
  const ppcLabel = el("label", {}, "points per curve ");
  const ppc = el("input", {
    type: "number",
    min: "2",
    step: "1",
    placeholder: "auto",
    "data-testid": "sfw-ppc",
    "aria-label": "Points per curve (empty: automatic)",
  });
  ppcLabel.appendChild(ppc);
  const blendLabel = el("label", {}, "blend ");
  const blendA = el("select", { "data-testid": "sfw-blend-a", "aria-label": "First drawing of the blend" });
  const blendB = el("select", { "data-testid": "sfw-blend-b", "aria-label": "Second drawing of the blend" });
  blendLabel.append(blendA, document.createTextNode(" + "), blendB);
  const bDelete = el(
    "button",
    { type: "button", class: "sfw-btn", "data-testid": "sfw-delete-anchor" },
    "Delete anchor",
  );
  const bFamily = el(
    "button",
    { type: "button", class: "sfw-btn sfw-build", "data-testid": "sfw-correspond-make-family" },
    "Make family",
  );
  controls.append(ppcLabel, blendLabel, bDelete, bFamily);
  const previewBox = el("div", { class: "sfw-correspond-preview", "data-testid": "sfw-preview" });
  const issuesBox = el("ul", { class: "sfw-issues", "data-testid": "sfw-correspond-report" });
  const status = el("div", { class: "sfw-status", "data-testid": "sfw-status", role: "status" });
  root.append(
    hintRow,
    stagesBox,
    anchorList,
    controls,
    el("div", { class: "sfw-hint" }, "registered drawings and the 50 % blend"),
    previewBox,
    issuesBox,
    status,
  );
  host.appendChild(root);

  const kit = widgetKit(model, root, { seq: true });
  const send = kit.send;
  let selected = null; // anchor id
  let pending = null; // {curve, picks: Map uid -> {point, x, y}}
  let drag = null; // {pointerId, id, uid, k, curve, x0, y0, moved, point, x, y}
  let press = null; // {pointerId, uid, k, x0, y0}
  let stages = []; // per drawing: {uid, name, k, svg, marks, points, counts, closed, off, vb, upp}

  const palette = () => model.get("palette") || ["currentColor"];
  const size = () => model.get("size") || 286;
  // Points per curve, the registered drawings, their blend and the report (correspondence_preview.js).
  const { fillBlendSelects, drawPreview, drawIssues, drawPpc, onPpc, onPpcKey, onBlend } = createPreview({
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
  });

  // ---------------------------------------------------------------- drawings
  function drawStages() {
    const ds = model.get("drawings") || [];
    stagesBox.textContent = "";
    stages = [];
    const px = size();
    ds.forEach((d, k) => {
      const fig = el("div", { class: "sfw-correspond-figure" });
      fig.appendChild(el("div", { class: "sfw-caption" }, d.name));
      const stage = el("div", {
        class: "sfw-correspond-stage",
        "data-testid": "sfw-correspond-stage",
        "data-uid": String(d.uid),
        "data-index": String(k),
      });
      stage.style.width = `${px}px`;
      stage.style.height = `${px}px`;
      fig.appendChild(stage);
      stagesBox.appendChild(fig);
      if (!d.readable) {
        stage.appendChild(el("div", { class: "sfw-issue sfw-issue-error" }, "This file could not be read."));
        return;
      }
      const points = decodeData(d.points);
      const vb = fitViewBox([points], 0.08);
      const dec = decimalsFor(Math.max(vb[2], vb[3]));
      stage.innerHTML =
        `<svg xmlns="http://www.w3.org/2000/svg" viewBox="${vb.map(fmt).join(" ")}" ` +
        `preserveAspectRatio="xMidYMid meet" role="img" aria-label="${escapeAttr(d.name)}">` +
        `<g>${coloredCurvesMarkup(points, d.counts, d.closed, palette(), dec)}</g><g class="sfw-marks"></g></svg>`;
      const svg = stage.firstChild;
      stages.push({
        uid: d.uid,
        name: d.name,
        k,
        stage,
        svg,
        marks: svg.lastChild,
        points,
        counts: d.counts,
        closed: d.closed,
        off: curveOffsets(d.counts),
        vb,
        upp: Math.max(vb[2], vb[3]) / px,
      });
    });
    root.dataset.drawings = String(ds.length);
  }

  function stageOf(uid) {
    return stages.find((s) => s.uid === uid) || null;
  }

  function marker(s, { id = null, label, curve, x, y, cls = "" }) {
    const r = 7 * s.upp;
    const color = palette()[(curve ?? 0) % palette().length];
    const idAttr = id === null ? "" : ` data-anchor="${id}"`;
    return (
      `<g class="sfw-anchor${cls}"${idAttr} data-drawing="${s.k}" transform="translate(${fmt(x)} ${fmt(y)})">` +
      `<circle r="${fmt(r)}" stroke="${escapeAttr(color)}"/>` +
      `<text y="${fmt(3.6 * s.upp)}" font-size="${fmt(10 * s.upp)}" text-anchor="middle">` +
      `${escapeAttr(label)}</text></g>`
    );
  }

  function drawMarks() {
    const anchors = model.get("anchors") || [];
    for (const s of stages) {
      let out = "";
      for (const a of anchors) {
        let xy = a.xy[s.k];
        if (drag && drag.id === a.id && drag.k === s.k && drag.moved) xy = [drag.x, drag.y];
        if (!xy) continue;
        const curve = a.curve ?? a.positions[s.k];
        out += marker(s, {
          id: a.id,
          label: String(a.label),
          curve,
          x: xy[0],
          y: xy[1],
          cls: (a.id === selected ? " sfw-selected" : "") + (a.used ? "" : " sfw-unused"),
        });
      }
      const p = pending && pending.picks.get(s.uid);
      if (p) out += marker(s, { label: "+", curve: pending.curve, x: p.x, y: p.y, cls: " sfw-pending" });
      s.marks.innerHTML = out;
    }
  }

  function drawList() {
    const anchors = model.get("anchors") || [];
    anchorList.textContent = "";
    if (selected !== null && !anchors.some((a) => a.id === selected)) selected = null;
    for (const a of anchors) {
      const li = el("li", {
        class: "sfw-anchor-item" + (a.used ? "" : " sfw-unused"),
        "data-anchor": String(a.id),
        "aria-selected": String(a.id === selected),
      });
      const sw = el("span", { class: "sfw-swatch" }, String(a.label));
      sw.style.background = palette()[(a.curve ?? 0) % palette().length];
      li.append(
        sw,
        el("span", {}, a.curve === null ? "not used" : `curve ${a.curve + 1}`),
        el(
          "button",
          { type: "button", class: "sfw-btn", "data-action": "delete", "aria-label": `Delete anchor ${a.label}` },
          "\u00d7",
        ),
      );
      anchorList.appendChild(li);
    }
    bDelete.disabled = selected === null;
    root.dataset.anchors = String(anchors.length);
    root.dataset.selected = selected === null ? "" : String(selected);
  }

  function drawHint() {
    const ds = model.get("drawings") || [];
    bCancel.disabled = !pending;
    if (!pending) {
      hint.textContent =
        ds.length < 2
          ? "Add at least two drawings to place anchors."
          : "Click a point on a curve in one drawing, then the same point in each of the others. Drag a marker " +
            "along its curve; select it and press Delete to remove it.";
      root.dataset.pending = "0";
      return;
    }
    const done = ds.filter((d) => pending.picks.has(d.uid)).map((d) => d.name);
    const todo = ds.filter((d) => !pending.picks.has(d.uid)).map((d) => d.name);
    hint.textContent =
      `New anchor on curve ${pending.curve + 1}: picked in ${done.join(", ")}; now click it in ` +
      `${todo.join(", ")} (Esc: cancel).`;
    root.dataset.pending = String(pending.picks.size);
  }

  // ---------------------------------------------------------------- pointer
  function toUser(s, e) {
    const q = toDrawing(s.svg, e.clientX, e.clientY);
    return q && { x: q[0], y: q[1] };
  }

  function stageAt(target) {
    const st = target.closest("[data-testid='sfw-correspond-stage']");
    return st ? stages.find((s) => s.stage === st) || null : null;
  }

  function onPointerDown(e) {
    if (e.button !== 0) return;
    const s = stageAt(e.target);
    if (!s) return;
    const q = toUser(s, e);
    if (!q) return;
    root.focus({ preventScroll: true });
    const mark = e.target.closest("[data-anchor]");
    if (mark) {
      const id = Number(mark.dataset.anchor);
      const a = (model.get("anchors") || []).find((x) => x.id === id);
      if (!a) return;
      drag = {
        pointerId: e.pointerId,
        id,
        uid: s.uid,
        k: s.k,
        curve: a.positions[s.k],
        s,
        x0: e.clientX,
        y0: e.clientY,
        moved: false,
        point: a.points[s.k],
        x: q.x,
        y: q.y,
      };
    } else {
      press = { pointerId: e.pointerId, s, x0: e.clientX, y0: e.clientY };
    }
    s.stage.setPointerCapture(e.pointerId);
    e.preventDefault();
  }

  function onPointerMove(e) {
    if (!drag || e.pointerId !== drag.pointerId) return;
    if (!drag.moved && Math.hypot(e.clientX - drag.x0, e.clientY - drag.y0) < DRAG_PX) return;
    drag.moved = true;
    const q = toUser(drag.s, e);
    if (!q || drag.curve === null || drag.curve === undefined) return;
    const s = drag.s;
    const c = drag.curve;
    const hit = entryAt(s.points, s.off[c], s.counts[c], !!s.closed[c], q.x, q.y, SNAP_PX * s.upp);
    drag.point = hit.point;
    drag.x = hit.x;
    drag.y = hit.y;
    drawMarks();
  }

  function onPointerUp(e) {
    if (drag && e.pointerId === drag.pointerId) {
      const d = drag;
      drag = null;
      if (d.moved) {
        send({ type: "move", id: d.id, uid: d.uid, point: d.point, arrangement: model.get("arrangement") });
      } else {
        selected = selected === d.id ? null : d.id;
        drawList();
      }
      drawMarks();
      return;
    }
    if (!press || e.pointerId !== press.pointerId) return;
    const s = press.s;
    press = null;
    if (selected !== null) {
      selected = null;
      drawList();
    }
    const q = toUser(s, e);
    if (!q) return;
    pick(s, q.x, q.y);
  }

  function onPointerCancel() {
    drag = null;
    press = null;
    drawMarks();
  }

  function pick(s, x, y) {
    let curve = pending ? pending.curve : null;
    let hit = null;
    if (curve === null) {
      // the first pick: the nearest curve, if the pointer is on (near) one
      for (let c = 0; c < s.counts.length; c++) {
        const h = entryAt(s.points, s.off[c], s.counts[c], !!s.closed[c], x, y, SNAP_PX * s.upp);
        if (!hit || h.d < hit.d) {
          hit = h;
          curve = c;
        }
      }
      if (!hit || hit.d > HIT_PX * s.upp) {
        status.textContent = "Click on a curve to start an anchor.";
        curve = null;
        return;
      }
      pending = { curve, picks: new Map() };
    } else {
      if (curve >= s.counts.length) {
        status.textContent = `${s.name} has no curve ${curve + 1}.`;
        return;
      }
      hit = entryAt(s.points, s.off[curve], s.counts[curve], !!s.closed[curve], x, y, SNAP_PX * s.upp);
    }
    status.textContent = "";
    pending.picks.set(s.uid, { point: hit.point, x: hit.x, y: hit.y });
    const ds = (model.get("drawings") || []).filter((d) => d.readable);
    if (ds.every((d) => pending.picks.has(d.uid))) {
      const picks = ds.map((d) => ({ uid: d.uid, curve, point: pending.picks.get(d.uid).point }));
      pending = null;
      send({ type: "add", picks, arrangement: model.get("arrangement") });
    }
    drawHint();
    drawMarks();
  }

  // ---------------------------------------------------------------- buttons and keys
  function deleteAnchor(id) {
    if (id === null || id === undefined) return;
    send({ type: "delete", id });
    if (selected === id) selected = null;
    drawList();
  }

  function cancelPending() {
    pending = null;
    drawHint();
    drawMarks();
  }

  function onListClick(e) {
    const b = e.target.closest("button[data-action='delete']");
    const li = e.target.closest("li[data-anchor]");
    if (!li) return;
    const id = Number(li.dataset.anchor);
    if (b) deleteAnchor(id);
    else {
      selected = selected === id ? null : id;
      drawList();
      drawMarks();
    }
  }

  function onKey(e) {
    if (e.target === ppc) return;
    if ((e.key === "Delete" || e.key === "Backspace") && selected !== null) deleteAnchor(selected);
    else if (e.key === "Escape") {
      cancelPending();
      selected = null;
      drawList();
      drawMarks();
    } else return;
    e.preventDefault();
    e.stopPropagation();
  }

  const onDeleteButton = () => deleteAnchor(selected);
  const onFamily = () => {
    status.textContent = "Making the family...";
    send({ type: "family" });
  };
  const onStatus = () => {
    status.textContent = model.get("status") || "";
  };
  const onDrawings = () => {
    // picks made against the old curves would mean other points now
    pending = null;
    drawStages();
    fillBlendSelects();
    drawMarks();
    drawHint();
    drawPreview();
  };
  const onAnchors = () => {
    drawList();
    drawMarks();
    drawPreview();
  };

  kit.on(stagesBox, "pointerdown", onPointerDown);
  kit.on(stagesBox, "pointermove", onPointerMove);
  kit.on(stagesBox, "pointerup", onPointerUp);
  kit.on(stagesBox, "pointercancel", onPointerCancel);
  kit.on(anchorList, "click", onListClick);
  kit.on(root, "keydown", onKey);
  kit.on(ppc, "change", onPpc);
  kit.on(ppc, "keydown", onPpcKey);
  kit.on(blendA, "change", onBlend);
  kit.on(blendB, "change", onBlend);
  kit.on(bCancel, "click", cancelPending);
  kit.on(bDelete, "click", onDeleteButton);
  kit.on(bFamily, "click", onFamily);
  kit.watch("change:drawings", onDrawings);
  kit.watch("change:anchors", onAnchors);
  kit.watch("change:preview", drawPreview);
  kit.watch("change:issues", drawIssues);
  kit.watch("change:points_per_curve", drawPpc);
  kit.watch("change:status", onStatus);
  kit.watch("change:size", onDrawings);

  drawStages();
  fillBlendSelects();
  drawMarks();
  drawList();
  drawHint();
  drawPreview();
  drawIssues();
  drawPpc();
  onStatus();
  // For tests: drawing coordinates of a stage (by drawing uid) -> client (screen) pixels.
  root.sfw = {
    toScreen(uid, x, y) {
      const s = stageOf(uid);
      return s ? toScreen(s.svg, x, y) : null;
    },
    get pending() {
      return pending && { curve: pending.curve, picks: [...pending.picks.entries()] };
    },
  };
  root.dataset.ready = "1";

  return kit.dispose;
}

export default { render };
