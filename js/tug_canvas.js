// TugCanvas: the family's current drawing; press near any point of any curve and drag it.
// The tug step runs here (tug_math.js) once per animation frame, so the drawing follows the
// pointer within a frame; the weights go to Python at most once per frame and once more on
// pointer-up (trait "weights", with a sequence number). Python answers with trait "current"
// carrying the sequence number it has seen: data-sent-seq / data-echo-seq expose both.
// A ProductFamily sends one geometry per factor (geometry.factors, each with the whole-drawing
// point of every part point) and every whole point's owner count: dragging a point tugs every
// factor owning it, shared points are drawn at their owners' mean, and the weights sent are
// the factors' concatenated.
import { el, markOffline, OFFLINE_WHY, svgEl } from "./dom.js";
import { decodeData, encode } from "./codec.js";
import { toDrawing as toUser, toScreen } from "./coords.js";
import { widgetKit } from "./kit.js";
import { fillTargets, tugToolbar } from "./tug_toolbar.js";
import { decimalsFor, drawingPaths, fitViewBox, styleAttributes, drawingMarkup, topologyOf } from "./svg_render.js";
import { createTugState, handlePositions, locate, nearestPoint, renderPoints, tugStep } from "./tug_math.js";
import { imagesOf } from "./intrinsic_map.js";
import { locateFactors as locateIn, ownersOf, tugOwners as tugOwnersOf } from "./product_tug.js";
import { createLatencyStats, keep } from "./latency_stats.js";
import { createMorphPlayer } from "./morph_player.js";

const HIT_PX = 16; // press within this many screen pixels of a point to grab it

function render({ model, el: host }) {
  const root = el("div", {
    class: "sfw-widget sfw-tug",
    "data-testid": "sfw-tug",
    "data-sent-seq": "0",
    "data-echo-seq": "0",
  });
  const stage = el("div", { class: "sfw-tug-stage", "data-testid": "sfw-tug-stage" });
  const size = model.get("size") || 480;
  stage.style.maxWidth = `${size}px`; // as wide as the widget gets, square, at most `size` px
  const svg = svgEl("svg", { preserveAspectRatio: "xMidYMid meet", role: "img", "aria-label": "current drawing" });
  const ghostG = svgEl("g", { class: "sfw-ghost" });
  const curG = svgEl("g", { class: "sfw-current", "data-testid": "sfw-current" });
  const target = svgEl("circle", { class: "sfw-target", r: "0", visibility: "hidden" });
  const handle = svgEl("circle", { class: "sfw-handle", r: "0", visibility: "hidden", "data-testid": "sfw-handle" });
  svg.append(ghostG, curG, target, handle);
  stage.appendChild(svg);

  const tools = tugToolbar();
  const { toolbar, bSample, morphTo, bMorph, bPlay, scrub, resetTo, bReset, blockedNote } = tools;
  const status = el("div", { class: "sfw-status", "data-testid": "sfw-status" });
  const parts = el("div", { class: "sfw-hint", "data-testid": "sfw-parts" });
  root.append(stage, toolbar, status, parts);
  host.appendChild(root);
  const kit = widgetKit(model, root);

  // ---------------------------------------------------------------- state
  let topo = topologyOf(model.get("topology"));
  let paths = [];
  let viewBox = [0, 0, 1, 1];
  let decimals = 3;
  let tug = null; // tug_math state of the current geometry (the first factor's, for a product)
  let factors = []; // [{tug, off, nD, wholeOf: Int32Array | null, simplex, local, points}]
  let nOwners = null; // product: owner count of every whole point (null: one factor, no map)
  let owners = null; // product: for every whole point, its [factor, part point] pairs
  const cur = { weights: null, points: null, simplex: -1, local: null };
  let drag = null; // {pointerId, point, tx, ty, lastEvent}
  let raf = 0;
  let frameUsed = 0; // rAF id that ends the frame in which a tug step already ran
  let sentSeq = 0;
  let echoSeq = 0;
  let lastSent = null;
  let blocked = false;
  const stats = createLatencyStats(); // timings for benchmarks/bench_browser.py (latency_stats.js)
  let upTime = 0;
  let upSeq = 0;
  // The morph player (morph_player.js) shows a frame as the current drawing and sends its weights.
  const player = createMorphPlayer({
    root,
    scrub,
    bPlay,
    showFrame(points, weights) {
      cur.points = points;
      cur.weights = weights;
      relocate();
      drawCurrent();
    },
    sendWeights,
  });

  function setBlocked(b) {
    blocked = b;
    stage.classList.toggle("sfw-blocked", b);
    blockedNote.classList.toggle("sfw-on", b);
    root.dataset.blocked = b ? "1" : "0";
  }

  function fitView() {
    const arrays = (model.get("examples") || []).map((e) => decodeData(e));
    if (cur.points) arrays.push(cur.points);
    viewBox = fitViewBox(arrays, 0.12);
    decimals = decimalsFor(Math.max(viewBox[2], viewBox[3]));
    svg.setAttribute("viewBox", viewBox.join(" "));
  }

  function buildPaths() {
    curG.textContent = "";
    paths = topo.counts.map((_, c) => {
      const p = svgEl("path", { "data-curve": String(c) });
      for (const [k, v] of styleAttributes((topo.styles || [])[c])) p.setAttribute(k, v);
      curG.appendChild(p);
      return p;
    });
  }

  function drawGhosts() {
    ghostG.innerHTML = model.get("ghosts")
      ? (model.get("examples") || [])
          .map((e) => drawingMarkup(decodeData(e), topo, { decimals, strokeScale: 0.6 }))
          .join("")
      : "";
  }

  function unitsPerPx() {
    const w = svg.clientWidth || size;
    const h = svg.clientHeight || size;
    return Math.max(viewBox[2] / w, viewBox[3] / h);
  }

  function drawCurrent() {
    if (!cur.points) return;
    const ds = drawingPaths(cur.points, topo.counts, topo.closed, decimals);
    for (let c = 0; c < paths.length; c++) paths[c].setAttribute("d", ds[c]);
    if (drag) {
      const u = unitsPerPx();
      handle.setAttribute("cx", String(cur.points[2 * drag.point]));
      handle.setAttribute("cy", String(cur.points[2 * drag.point + 1]));
      handle.setAttribute("r", String(5 * u));
      target.setAttribute("cx", String(drag.tx));
      target.setAttribute("cy", String(drag.ty));
      target.setAttribute("r", String(7 * u));
    }
  }

  function syncMarkers() {
    root.dataset.sentSeq = String(sentSeq);
    root.dataset.echoSeq = String(echoSeq);
  }

  function sendWeights(final) {
    const w = cur.weights;
    if (!w) return;
    if (!final && lastSent && lastSent.every((v, i) => v === w[i])) return;
    lastSent = Float64Array.from(w);
    sentSeq += 1;
    stats.sends += 1;
    model.set("weights", { weights: encode(Float64Array.from(w)), seq: sentSeq, blocked, final: !!final });
    model.save_changes();
    syncMarkers();
  }

  // ---------------------------------------------------------------- from Python
  function onGeometry() {
    const g = model.get("geometry");
    if (!g) {
      tug = null;
      factors = [];
      nOwners = null;
      owners = null;
      stage.classList.add("sfw-disabled");
      return;
    }
    const specs = g.factors || [g];
    factors = specs.map((f) => ({
      tug: createTugState({
        points: decodeData(f.points),
        nD: f.nD,
        simplices: decodeData(f.simplices),
        nMax: f.nMax,
        basis: f.basis ? decodeData(f.basis) : null,
        coords: f.coords ? decodeData(f.coords) : null,
        nPoints: f.nPoints,
        images: imagesOf(f, decodeData),
      }),
      off: f.offset || 0,
      nD: f.nD,
      wholeOf: f.wholeOf ? decodeData(f.wholeOf) : null,
      simplex: -1,
      local: null,
      points: null,
    }));
    tug = factors[0].tug;
    if (g.factors) {
      nOwners = decodeData(g.nOwners);
      owners = ownersOf(factors, g.nPoints);
    } else {
      nOwners = null;
      owners = null;
    }
    root.dataset.factors = String(factors.length);
    root.dataset.geometryVersion = String(g.version);
    stage.classList.remove("sfw-disabled");
    relocate();
  }

  // The product view of the current geometry (product_tug.js); owners null for one factor.
  const product = () => ({ factors, owners, nOwners });
  const locateFactors = (w) => locateIn(product(), w);

  function relocate() {
    if (!factors.length || !cur.weights) return;
    const found = locateFactors(cur.weights);
    found.forEach((r, fi) => {
      const f = factors[fi];
      f.simplex = r ? r.simplex : -1;
      f.local = r ? r.local : null;
      f.points = r ? r.points : null;
    });
    cur.simplex = found.every((r) => r) ? factors[0].simplex : -1;
    cur.local = factors[0].local;
  }

  // Product: one tug step of every factor owning whole point `point` (product_tug.js).
  const tugOwners = (states, weights, point, target) => tugOwnersOf(product(), states, weights, point, target);

  function onCurrent() {
    const c = model.get("current");
    if (!c || !c.weights) return;
    echoSeq = Math.max(echoSeq, c.seq || 0);
    if (upSeq && echoSeq >= upSeq) {
      keep(stats.upToEcho, performance.now() - upTime);
      upSeq = 0;
    }
    syncMarkers();
    // While a drag or a morph runs here, the local state leads; stale echoes are not drawn.
    if (drag || player.playing() || (c.seq || 0) < sentSeq) return;
    cur.weights = Float64Array.from(decodeData(c.weights));
    cur.points = Float64Array.from(decodeData(c.points));
    relocate();
    setBlocked(!!c.blocked);
    drawCurrent();
    root.dataset.weights = Array.from(cur.weights).join(",");
  }

  function fillSelects() {
    fillTargets(tools, model.get("names") || [], model.get("reachable") || []);
    parts.textContent = model.get("parts_text") || "";
  }

  function onStatus() {
    status.textContent = model.get("status") || "";
  }

  // ---------------------------------------------------------------- dragging
  const toDrawing = (ev) => toUser(svg, ev.clientX, ev.clientY);

  function tugFrame() {
    raf = 0;
    if (!drag || !tug || cur.simplex < 0) return;
    const t0 = performance.now();
    if (owners) {
      const r = tugOwners(factors, cur.weights, drag.point, [drag.tx, drag.ty]);
      keep(stats.step, performance.now() - t0);
      r.states.forEach((st, fi) => {
        Object.assign(factors[fi], st);
      });
      cur.simplex = factors[0].simplex;
      cur.local = factors[0].local;
      cur.weights = r.weights;
      cur.points = r.points;
      setBlocked(r.blocked);
    } else {
      const r = tugStep(tug, { simplex: cur.simplex, local: cur.local }, drag.point, [drag.tx, drag.ty]);
      keep(stats.step, performance.now() - t0);
      cur.simplex = r.simplex;
      cur.local = r.local;
      cur.weights = r.weights;
      cur.points = renderPoints(tug, r.simplex, r.local);
      setBlocked(r.blocked);
    }
    drawCurrent();
    stats.frames += 1;
    if (drag.eventTime !== null) {
      const te = drag.eventTime;
      const now = performance.now();
      keep(stats.latencies, now - te);
      keep(stats.handled, now - drag.handledAt);
      if (stats.trackPaint) {
        const th = drag.handledAt;
        requestAnimationFrame(() => {
          const t = performance.now();
          keep(stats.painted, t - te);
          keep(stats.handledPainted, t - th);
        });
      }
      drag.eventTime = null;
    }
    sendWeights(false);
  }

  function onPointerDown(ev) {
    if (ev.button !== 0 || !cur.points) return;
    if (!tug || cur.simplex < 0) {
      status.textContent = model.get("status") || "Build the family first to tug.";
      return;
    }
    const p = toDrawing(ev);
    if (!p) return;
    const i = nearestPoint(tug, cur.points, p[0], p[1]);
    const dx = cur.points[2 * i] - p[0];
    const dy = cur.points[2 * i + 1] - p[1];
    if (i < 0 || Math.hypot(dx, dy) > HIT_PX * unitsPerPx()) return;
    player.stop();
    ev.preventDefault();
    stage.setPointerCapture(ev.pointerId);
    drag = { pointerId: ev.pointerId, point: i, tx: p[0], ty: p[1], eventTime: null };
    root.dataset.dragPoint = String(i);
    if (!owners && tug.images) {
      // a nonlinear map renders the point at every vertex once (intrinsic_map.js): at the press, not in a move's frame
      const t0 = performance.now();
      handlePositions(tug, i);
      root.dataset.handlesMs = (performance.now() - t0).toFixed(1);
    }
    stage.classList.add("sfw-dragging");
    handle.setAttribute("visibility", "visible");
    target.setAttribute("visibility", "visible");
    drawCurrent();
  }

  function onPointerMove(ev) {
    if (!drag || ev.pointerId !== drag.pointerId) return;
    const p = toDrawing(ev);
    if (!p) return;
    drag.tx = p[0];
    drag.ty = p[1];
    if (drag.eventTime === null) {
      drag.eventTime = ev.timeStamp; // the oldest event this frame answers
      drag.handledAt = performance.now();
      keep(stats.dispatch, drag.handledAt - ev.timeStamp); // the browser's own input queueing
    }
    if (raf) return; // a step is already queued for the next frame
    if (!frameUsed) {
      // the first move of a frame is answered at once; later ones in the same frame wait for
      // the next one, so there is still at most one tug step (and one sync) per frame
      frameUsed = requestAnimationFrame(() => {
        frameUsed = 0;
      });
      tugFrame();
    } else {
      raf = requestAnimationFrame(tugFrame);
    }
  }

  function endDrag(ev) {
    if (!drag || ev.pointerId !== drag.pointerId) return;
    if (raf) cancelAnimationFrame(raf);
    raf = 0;
    const p = toDrawing(ev);
    if (p && ev.type === "pointerup") {
      drag.tx = p[0];
      drag.ty = p[1];
    }
    tugFrame(); // the last position, at once
    if (stage.hasPointerCapture(ev.pointerId)) stage.releasePointerCapture(ev.pointerId);
    drag = null;
    stage.classList.remove("sfw-dragging");
    handle.setAttribute("visibility", "hidden");
    target.setAttribute("visibility", "hidden");
    sendWeights(true);
    upTime = performance.now();
    upSeq = sentSeq;
    root.dataset.drags = String(Number(root.dataset.drags || 0) + 1);
  }

  // Sample, Morph and Reset ask Python; in an exported page they say so instead
  const offline = markOffline(model, [bSample, bMorph, bReset]);
  const sayOffline = () => {
    status.textContent = OFFLINE_WHY;
  };
  const onSample = () => {
    if (offline) return sayOffline();
    player.stop();
    kit.send({ type: "sample" });
  };
  const onMorph = () => {
    if (offline) return sayOffline();
    const v = morphTo.value;
    kit.send({ type: "morph", to: v === "sample" ? "sample" : Number(v) });
  };
  const onReset = () => {
    if (offline) return sayOffline();
    player.stop();
    kit.send({ type: "reset", index: Number(resetTo.value || 0) });
  };
  const onTopology = () => {
    topo = topologyOf(model.get("topology"));
    buildPaths();
    drawGhosts();
    drawCurrent();
  };
  const onExamples = () => {
    fitView();
    drawGhosts();
    drawCurrent();
  };

  kit.on(stage, "pointerdown", onPointerDown);
  kit.on(stage, "pointermove", onPointerMove);
  kit.on(stage, "pointerup", endDrag);
  kit.on(stage, "pointercancel", endDrag);
  kit.on(bSample, "click", onSample);
  kit.on(bMorph, "click", onMorph);
  kit.on(bPlay, "click", player.onPlay);
  kit.on(scrub, "input", player.onScrub);
  kit.on(scrub, "change", player.onScrubEnd);
  kit.on(bReset, "click", onReset);
  kit.watch("change:geometry", onGeometry);
  kit.watch("change:current", onCurrent);
  kit.watch("change:morph_path", () => player.load(model.get("morph_path")));
  kit.watch("change:status", onStatus);
  kit.watch("change:topology", onTopology);
  kit.watch("change:examples", onExamples);
  kit.watch("change:ghosts", drawGhosts);
  kit.watch("change:names", fillSelects);
  kit.watch("change:reachable change:parts_text", fillSelects);

  // ---------------------------------------------------------------- first render
  const c0 = model.get("current");
  if (c0 && c0.weights) {
    cur.weights = Float64Array.from(decodeData(c0.weights));
    cur.points = Float64Array.from(decodeData(c0.points));
    echoSeq = c0.seq || 0;
    sentSeq = echoSeq;
  }
  fitView();
  buildPaths();
  drawGhosts();
  fillSelects();
  onGeometry();
  drawCurrent();
  onStatus();
  syncMarkers();
  setBlocked(false);
  // For tests and benchmarks: the tug math and this view's state, read from the page.
  root.sfw = {
    tugMath: { createTugState, locate, tugStep, renderPoints, nearestPoint },
    get state() {
      return tug;
    },
    get states() {
      return factors.map((f) => f.tug);
    },
    get current() {
      return cur;
    },
    // One tug step of the whole drawing from weights w (what a drag frame does), without
    // changing the view: {weights, points, blocked}; null where w is outside a factor.
    tugWhole(w, point, target) {
      const W = Float64Array.from(w);
      const found = locateFactors(W);
      if (!found.every((r) => r)) return null;
      if (!owners) {
        const r = tugStep(tug, found[0], point, target);
        return {
          weights: Array.from(r.weights),
          points: Array.from(renderPoints(tug, r.simplex, r.local)),
          blocked: r.blocked,
        };
      }
      const r = tugOwners(found, W, point, target);
      return { weights: Array.from(r.weights), points: Array.from(r.points), blocked: r.blocked };
    },
    stats,
    toScreen: (x, y) => toScreen(svg, x, y),
  };
  root.dataset.ready = "1";

  return () => {
    if (raf) cancelAnimationFrame(raf);
    if (frameUsed) cancelAnimationFrame(frameUsed);
    player.dispose();
    kit.dispose();
  };
}

export default { render };
