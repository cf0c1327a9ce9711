// ImportPanel's view: every drawing of the import session as a card, side by side. Curves are
// numbered and coloured by position (the same colours in every card), with a dot at each
// curve's start and an arrowhead for its direction. Per curve: position, Flip, Start (closed
// curves; then click the curve where it should start) and Leave out. The session's report is
// shown next to the drawing it concerns. Messages carry the drawing's id (uid) and the curve's
// index in its file, which do not change when other curves move; Python echoes `seq`.
import { autoMatchButton, editsNote, markUnsure, proposalsBox } from "./auto_match.js";
import { el } from "./dom.js";
import { decodeData } from "./codec.js";
import { fmt as fmtTo, toDrawing, toScreen } from "./coords.js";
import { closedLoop, curveOffsets, filePoint, nearestVertex, pointAlong, polylineLength } from "./curves.js";
import { widgetKit } from "./kit.js";
import { coloredCurvesMarkup, decimalsFor, escapeAttr, fitViewBox, pathData } from "./svg_render.js";

const STAGE_PX = 296;

const fmt = (v) => fmtTo(v, 4);

function curveMarkup(points, counts, closed, palette, upp, dec) {
  let marks = "",
    labels = "";
  let off = 0;
  for (let p = 0; p < counts.length; p++) {
    const n = counts[p];
    const color = palette[p % palette.length];
    const x0 = points[2 * off],
      y0 = points[2 * off + 1];
    marks +=
      `<circle data-start="${p}" cx="${fmt(x0)}" cy="${fmt(y0)}" r="${fmt(3.2 * upp)}" fill="${escapeAttr(color)}" ` +
      `stroke="var(--jp-layout-color0, #fff)" stroke-width="1" vector-effect="non-scaling-stroke"/>`;
    // arrowhead 16 px along the curve: the direction of travel
    const span = polylineLength(points, off, n);
    const at = pointAlong(
      closed[p] ? closedLoop(points, off, n) : points,
      closed[p] ? 0 : off,
      closed[p] ? n + 1 : n,
      Math.min(16 * upp, 0.45 * span),
    );
    if (at) {
      const s = 6 * upp,
        w = 3.5 * upp;
      const tip = [at.x + at.dx * s * 0.5, at.y + at.dy * s * 0.5];
      const b1 = [at.x - at.dx * s * 0.5 - at.dy * w, at.y - at.dy * s * 0.5 + at.dx * w];
      const b2 = [at.x - at.dx * s * 0.5 + at.dy * w, at.y - at.dy * s * 0.5 - at.dx * w];
      marks +=
        `<polygon data-arrow="${p}" points="${[tip, b1, b2].map((q) => q.map(fmt).join(",")).join(" ")}" ` +
        `fill="${escapeAttr(color)}"/>`;
    }
    // the number: closed curves at their top-left point, pushed outwards; open ones above the middle
    let li = Math.floor(n / 2),
      ox = 0,
      oy = -11 * upp;
    if (closed[p] && n > 2) {
      let best = Infinity,
        cx = 0,
        cy = 0;
      for (let i = 0; i < n; i++) {
        const s = points[2 * (off + i)] + points[2 * (off + i) + 1];
        cx += points[2 * (off + i)] / n;
        cy += points[2 * (off + i) + 1] / n;
        if (s < best) {
          best = s;
          li = i;
        }
      }
      const vx = points[2 * (off + li)] - cx,
        vy = points[2 * (off + li) + 1] - cy;
      const len = Math.hypot(vx, vy) || 1;
      ox = (vx / len) * 10 * upp;
      oy = (vy / len) * 10 * upp;
    }
    const lx = points[2 * (off + li)] + ox,
      ly = points[2 * (off + li) + 1] + oy + 4 * upp;
    labels +=
      `<text class="sfw-curve-label" data-label="${p}" x="${fmt(lx)}" y="${fmt(ly)}" text-anchor="middle" ` +
      `font-size="${fmt(12 * upp)}" stroke-width="${fmt(3 * upp)}" fill="${escapeAttr(color)}">${p + 1}</text>`;
    off += n;
  }
  return coloredCurvesMarkup(points, counts, closed, palette, dec) + marks + labels;
}

function leftMarkup(points, counts, closed, dec) {
  let out = "",
    off = 0;
  for (let i = 0; i < counts.length; i++) {
    out +=
      `<path class="sfw-left-curve" data-left="${i}" ` +
      `d="${pathData(points, off, counts[i], !!closed[i], dec)}" fill="none" ` +
      `stroke-width="1.5" vector-effect="non-scaling-stroke"/>`;
    off += counts[i];
  }
  return out;
}

function issuesList(issues) {
  const ul = el("ul", { class: "sfw-issues", "data-testid": "sfw-import-report" });
  for (const i of issues || []) {
    ul.appendChild(el("li", { class: `sfw-issue sfw-issue-${i.level}`, "data-level": i.level }, i.text));
  }
  return ul;
}

function render({ model, el: host }) {
  const root = el("div", {
    class: "sfw-widget sfw-import",
    "data-testid": "sfw-import",
    "data-sent-seq": "0",
    "data-echo-seq": "0",
    tabindex: "0",
    "data-lm-suppress-shortcuts": "true",
    role: "group",
    "aria-label": "Import drawings",
  });
  const hint = el(
    "div",
    { class: "sfw-hint" },
    "Upload two or more SVG files of the same thing. Give matching curves the same number (colour), flip curves " +
      "whose arrow points the other way, and give closed curves matching starts (Start, then click the curve).",
  );
  const cardsBox = el("div", { class: "sfw-import-cards", "data-testid": "sfw-import-cards" });
  const footer = el("div", { class: "sfw-toolbar" });
  const summary = el("div", { class: "sfw-progress", "data-testid": "sfw-import-summary", "aria-live": "polite" });
  const general = el("div");
  const bMatch = el(
    "button",
    { type: "button", class: "sfw-btn", "data-testid": "sfw-import-match" },
    "Match directions and starts to the first drawing",
  );
  const bFamily = el(
    "button",
    { type: "button", class: "sfw-btn sfw-build", "data-testid": "sfw-import-make-family" },
    "Make family",
  );
  const famText = el("div", { class: "sfw-hint", "data-testid": "sfw-import-family" });
  const status = el("div", { class: "sfw-status", "data-testid": "sfw-status", role: "status" });
  const bAuto = autoMatchButton(
    (m) => kit.send(m),
    () => {
      status.textContent = "Matching automatically...";
    },
  );
  const proposals = proposalsBox(
    (m) => kit.send(m),
    (text) => {
      status.textContent = text;
    },
  );
  footer.append(bAuto, bMatch, bFamily);
  root.append(hint, cardsBox, summary, general, proposals.node, footer, famText, status);
  host.appendChild(root);

  const kit = widgetKit(model, root, { seq: true });
  const send = kit.send;
  let picking = null; // {uid, file, position}: the next click on that card sets the curve's start
  const stages = new Map(); // uid -> {svg, card}

  function drawCard(card, palette) {
    const box = el("div", {
      class: "sfw-import-card" + (card.error ? " sfw-has-error" : ""),
      "data-testid": "sfw-import-card",
      "data-uid": String(card.uid),
      "data-name": card.name,
    });
    const head = el("div", { class: "sfw-import-head" });
    head.append(
      el("span", { class: "sfw-import-name", title: card.name }, card.name),
      el(
        "button",
        { type: "button", class: "sfw-btn", "data-action": "remove", "aria-label": `Remove ${card.name}` },
        "Remove",
      ),
    );
    box.appendChild(head);
    if (!card.readable) {
      box.appendChild(issuesList(card.issues));
      return box;
    }
    const points = decodeData(card.points);
    const arrays = [points];
    const leftPoints = card.left_points ? decodeData(card.left_points) : null;
    if (leftPoints) arrays.push(leftPoints);
    const vb = fitViewBox(arrays, 0.08);
    const upp = Math.max(vb[2], vb[3]) / STAGE_PX;
    const dec = decimalsFor(Math.max(vb[2], vb[3]));
    const isPicking = picking && picking.uid === card.uid;
    const stage = el("div", {
      class: "sfw-import-stage" + (isPicking ? " sfw-picking" : ""),
      "data-testid": "sfw-import-stage",
    });
    stage.innerHTML =
      `<svg xmlns="http://www.w3.org/2000/svg" viewBox="${vb.map(fmt).join(" ")}" ` +
      `preserveAspectRatio="xMidYMid meet" role="img" aria-label="${escapeAttr(card.name)}">` +
      (leftPoints ? leftMarkup(leftPoints, card.left_counts, card.left_closed || [], dec) : "") +
      curveMarkup(points, card.counts, card.closed, palette, upp, dec) +
      "</svg>";
    box.appendChild(stage);
    stages.set(card.uid, { svg: stage.firstChild, card, points });

    const list = el("ol", { class: "sfw-curve-list" });
    const n = card.curves.length;
    card.curves.forEach((c, p) => {
      const label = `curve ${p + 1} of ${card.name}`;
      const row = el("li", { class: "sfw-curve-row", "data-position": String(p), "data-file-curve": String(c.file) });
      const sw = el("span", { class: "sfw-swatch", title: `file curve ${c.file}` }, String(p + 1));
      sw.style.background = palette[p % palette.length];
      const sel = el("select", {
        "aria-label": `Position of ${label}`,
        "data-action": "place",
        "data-file-curve": String(c.file),
      });
      for (let q = 0; q < n; q++) {
        const o = el("option", { value: String(q + 1) }, String(q + 1)); // value = label: position + 1
        if (q === p) o.selected = true;
        sel.appendChild(o);
      }
      row.append(
        sw,
        el(
          "span",
          { class: "sfw-curve-info", title: `file curve ${c.file}: ${c.n} points` },
          `${c.closed ? "closed" : "open"} \u00b7 ${c.n}`,
        ),
        sel,
        el(
          "button",
          {
            type: "button",
            class: "sfw-btn",
            "data-action": "flip",
            "aria-pressed": String(c.flipped),
            "aria-label": `Flip ${label}`,
          },
          "Flip",
        ),
      );
      if (c.closed) {
        row.appendChild(
          el(
            "button",
            {
              type: "button",
              class: "sfw-btn",
              "data-action": "start",
              "aria-pressed": String(!!(isPicking && picking.file === c.file)),
              "aria-label": `Set the start of ${label}`,
            },
            "Start",
          ),
        );
      }
      row.appendChild(
        el(
          "button",
          { type: "button", class: "sfw-btn", "data-action": "leave_out", "aria-label": `Leave out ${label}` },
          "Leave out",
        ),
      );
      list.appendChild(row);
    });
    (card.left || []).forEach((c) => {
      const row = el("li", { class: "sfw-curve-row sfw-left-out", "data-file-curve": String(c.file) });
      row.append(
        el("span", { class: "sfw-swatch" }, "\u2013"),
        el(
          "span",
          { class: "sfw-curve-info" },
          `left out \u00b7 file curve ${c.file} \u00b7 ${c.closed ? "closed" : "open"} \u00b7 ${c.n} pts`,
        ),
        el(
          "button",
          {
            type: "button",
            class: "sfw-btn",
            "data-action": "use",
            "aria-label": `Use file curve ${c.file} of ${card.name} again`,
          },
          "Use",
        ),
      );
      list.appendChild(row);
    });
    box.appendChild(list);
    const edits = editsNote(card);
    if (edits) box.appendChild(edits);
    if (isPicking)
      box.appendChild(
        el("div", { class: "sfw-hint" }, `Click curve ${picking.position + 1} where it should start (Esc: cancel).`),
      );
    box.appendChild(issuesList(card.issues));
    return box;
  }

  function draw() {
    const palette = model.get("palette") || ["currentColor"];
    const cards = model.get("cards") || [];
    if (picking && !cards.some((c) => c.uid === picking.uid)) picking = null;
    stages.clear();
    cardsBox.textContent = "";
    for (const c of cards) {
      const box = drawCard(c, palette);
      markUnsure(box, c);
      cardsBox.appendChild(box);
    }
    const s = model.get("summary") || {};
    summary.textContent = s.text || "";
    general.textContent = "";
    general.appendChild(issuesList(s.issues));
    proposals.update(s.proposals);
    famText.textContent = s.family || "";
    bFamily.disabled = !s.ready;
    bMatch.disabled = !(s.n >= 2);
    bAuto.disabled = !(s.n >= 2);
    root.dataset.cards = String(cards.length);
    root.dataset.readyToMake = s.ready ? "1" : "0";
  }

  function cardOf(target) {
    const box = target.closest("[data-testid='sfw-import-card']");
    if (!box) return null;
    const uid = Number(box.dataset.uid);
    return (model.get("cards") || []).find((c) => c.uid === uid) || null;
  }

  function onClick(e) {
    const b = e.target.closest("button[data-action]");
    if (b) {
      const card = cardOf(b);
      if (!card) return;
      const row = b.closest("[data-file-curve]");
      const file = row ? Number(row.dataset.fileCurve) : null;
      const act = b.dataset.action;
      if (act === "start") {
        const position = Number(row.dataset.position);
        picking =
          picking && picking.uid === card.uid && picking.file === file ? null : { uid: card.uid, file, position };
        draw();
        return;
      }
      if (act === "remove") send({ type: "remove", uid: card.uid });
      else send({ type: act, uid: card.uid, curve: file });
      return;
    }
    if (picking) {
      const svg = e.target.closest("svg");
      const entry = svg && stages.get(picking.uid);
      if (!entry || entry.svg !== svg) return;
      const q = toDrawing(svg, e.clientX, e.clientY);
      if (!q) return;
      const { card, points } = entry;
      const off = curveOffsets(card.counts)[picking.position];
      const c = card.curves[picking.position];
      const j = nearestVertex(points, off, card.counts[picking.position], q[0], q[1]);
      send({ type: "start", uid: card.uid, curve: c.file, point: filePoint(j, c.n, c.start, c.flipped) });
      picking = null;
      draw();
    }
  }

  function onChange(e) {
    const sel = e.target.closest("select[data-action='place']");
    if (!sel) return;
    const card = cardOf(sel);
    if (card)
      send({ type: "place", uid: card.uid, curve: Number(sel.dataset.fileCurve), position: Number(sel.value) - 1 });
  }

  function onKey(e) {
    if (e.key === "Escape" && picking) {
      picking = null;
      draw();
      e.preventDefault();
      e.stopPropagation();
    }
  }

  const onMatch = () => send({ type: "match" });
  const onFamily = () => {
    status.textContent = "Making the family...";
    send({ type: "family" });
  };
  const onStatus = () => {
    status.textContent = model.get("status") || "";
  };
  kit.on(root, "click", onClick);
  kit.on(root, "change", onChange);
  kit.on(root, "keydown", onKey);
  kit.on(bMatch, "click", onMatch);
  kit.on(bFamily, "click", onFamily);
  kit.watch("change:cards", draw);
  kit.watch("change:summary", draw);
  kit.watch("change:palette", draw);
  kit.watch("change:status", onStatus);

  draw();
  onStatus();
  // For tests: drawing coordinates of a card (by uid) -> client (screen) pixels.
  root.sfw = {
    toScreen(uid, x, y) {
      const entry = stages.get(uid);
      return entry ? toScreen(entry.svg, x, y) : null;
    },
  };
  root.dataset.ready = "1";

  return kit.dispose;
}

export default { render };
