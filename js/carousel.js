// ClassifyCarousel: the pending question large, the next ones as small cards, the examples
// for reference; Legal / Illegal / Undo / Build buttons and y n u keys. Answers go to Python as
// custom messages; Python replies with the next cards (trait "cards") at once.
import { el, FAILED, markOffline, OFFLINE_WHY } from "./dom.js";
import { decodeData } from "./codec.js";
import { widgetKit } from "./kit.js";
import { fitViewBox, svgMarkup, topologyOf } from "./svg_render.js";

function pct(x) {
  return `${Math.round(100 * x)}%`;
}

/** Progress text from Python's family.progress() (plus agreement after a build). */
export function progressText(p) {
  if (!p || p.answered === undefined) return "";
  const parts = [`${p.answered} answered`];
  if (p.level !== undefined && p.level !== null)
    parts.push(p.max_level ? `level ${p.level}/${p.max_level}` : `level ${p.level}`);
  if (typeof p.settled === "number" && p.settled >= 0 && p.settled <= 1) parts.push(`${pct(p.settled)} settled`);
  if (p.done) parts.push("done");
  if (typeof p.agreement === "number") parts.push(`agreement ${pct(p.agreement)}`);
  if (typeof p.balanced_accuracy === "number") parts.push(`balanced accuracy ${pct(p.balanced_accuracy)}`);
  else if (p.built) parts.push("built");
  return parts.join(" \u00b7 ");
}

function render({ model, el: host }) {
  const root = el("div", {
    class: "sfw-widget sfw-carousel",
    "data-testid": "sfw-carousel",
    tabindex: "0",
    "data-lm-suppress-shortcuts": "true",
    role: "group",
    "aria-label": "Classify drawings",
  });
  // composites (UnionFamily / ProductFamily): which subset or part this view authors
  const memberBox = el("div", { class: "sfw-member", style: "grid-column: 1 / -1; margin-bottom: 6px;" });
  const memberSelect = el("select", { "data-testid": "sfw-member" });
  memberBox.append(memberSelect);
  const main = el("div", { class: "sfw-carousel-main" });
  const prompt = el("div", { class: "sfw-prompt", "data-testid": "sfw-prompt" });
  const big = el("div", { class: "sfw-card sfw-card-big", "data-testid": "sfw-big-card" });
  const actions = el("div", { class: "sfw-actions" });
  const bLegal = el("button", { type: "button", class: "sfw-btn sfw-legal" }, "Legal");
  const bIllegal = el("button", { type: "button", class: "sfw-btn sfw-illegal" }, "Illegal");
  const bUndo = el("button", { type: "button", class: "sfw-btn" }, "Undo");
  const bBuild = el("button", { type: "button", class: "sfw-btn sfw-build" }, "Build");
  actions.append(bLegal, bIllegal, bUndo, bBuild);
  const keysHelp = el(
    "div",
    { class: "sfw-hint" },
    "keys: y / \u2192 legal \u00b7 n / \u2190 illegal \u00b7 u / \u232b undo",
  );
  main.append(prompt, big, actions, keysHelp);
  const strip = el("div", { class: "sfw-strip", "data-testid": "sfw-strip" });
  const exWrap = el("div", { class: "sfw-examples" });
  const exLabel = el("div", { class: "sfw-hint" }, "examples");
  const exRow = el("div", { class: "sfw-example-row" });
  exWrap.append(exLabel, exRow);
  const progress = el("div", { class: "sfw-progress", "data-testid": "sfw-progress", "aria-live": "polite" });
  const status = el("div", { class: "sfw-status", "data-testid": "sfw-status" });
  const side = el("div", { class: "sfw-carousel-side" });
  side.append(
    el("div", { class: "sfw-hint" }, "next questions (click one to answer it)"),
    strip,
    exWrap,
    progress,
    status,
  );
  root.append(memberBox, main, side);
  host.appendChild(root);

  const kit = widgetKit(model, root);
  const offline = markOffline(model, [bLegal, bIllegal, bUndo, bBuild]);
  const sayOffline = () => {
    status.textContent = OFFLINE_WHY;
  };
  const sent = new Set(); // ids answered from this view, not yet gone from Python's cards
  let activeId = null; // a card picked in the strip; otherwise the first open card (the pending one)
  let viewBox = null;
  let topo = topologyOf(model.get("topology"));

  const cardPoints = (c) => decodeData(c.points);
  const cards = () => model.get("cards") || [];
  const open = () => cards().filter((c) => !sent.has(c.id));

  function computeViewBox() {
    const arrays = (model.get("examples") || []).map((e) => decodeData(e));
    for (const c of cards()) arrays.push(cardPoints(c));
    viewBox = fitViewBox(arrays, 0.06);
  }

  function activeCard() {
    const list = open();
    return list.find((c) => c.id === activeId) || list[0] || null;
  }

  function drawExamples() {
    exRow.textContent = "";
    (model.get("examples") || []).forEach((e, i) => {
      const box = el("div", { class: "sfw-card sfw-card-example", title: `example ${i}` });
      box.innerHTML = svgMarkup(decodeData(e), topo, { viewBox, strokeScale: 0.5, title: `example ${i}` });
      exRow.appendChild(box);
    });
  }

  // "33 · 63 · 4 %": a card's blend weights, so cards that look alike say how they differ
  const weightWords = (c) => `${(c.weights || []).map((w) => Math.round(100 * w)).join(" \u00b7 ")} %`;
  function blendWords(c) {
    const names = model.get("names") || [];
    return (c.weights || [])
      .map((w, i) => [w, names[i] || `drawing ${i + 1}`])
      .filter(([w]) => w >= 0.005)
      .map(([w, n]) => `${Math.round(100 * w)} % ${n}`)
      .join(", ");
  }

  function drawCards() {
    const act = activeCard();
    if (act) {
      const pts = cardPoints(act);
      // the drawing fills the card (its own bounds), so touching or not is easy to judge
      big.innerHTML = svgMarkup(pts, topo, { viewBox: fitViewBox([pts], 0.04), title: `question ${act.id}` });
      big.dataset.qid = String(act.id);
      prompt.textContent = `Is this drawing legal? (a blend of ${blendWords(act)})`;
    } else {
      big.innerHTML = "";
      delete big.dataset.qid;
      prompt.textContent = "";
    }
    strip.textContent = "";
    for (const c of cards()) {
      const b = el("button", {
        type: "button",
        class: "sfw-card sfw-card-small",
        "data-qid": String(c.id),
        "aria-label": `Question ${c.id}`,
        "aria-pressed": String(!!act && c.id === act.id),
      });
      if (sent.has(c.id)) {
        b.disabled = true;
        b.classList.add("sfw-sent");
      }
      const pts = cardPoints(c);
      b.title = `a blend of ${blendWords(c)}`;
      b.innerHTML = svgMarkup(pts, topo, { viewBox: fitViewBox([pts], 0.06), strokeScale: 0.6 });
      b.appendChild(el("span", { class: "sfw-card-caption" }, weightWords(c)));
      strip.appendChild(b);
    }
    const none = !act;
    bLegal.disabled = none;
    bIllegal.disabled = none;
    root.dataset.active = act ? String(act.id) : "";
    root.dataset.cards = cards()
      .map((c) => c.id)
      .join(",");
  }

  function drawProgress() {
    const p = model.get("progress") || {};
    // plain words when Python sends them (progress_words.py), the short form otherwise
    const w = p.words;
    progress.textContent = w ? [w.answered, w.sure, w.next].filter(Boolean).join(" ") : progressText(p);
    progress.title = w ? [w.how, progressText(p)].filter(Boolean).join("\n") : "";
    if (w && w.how) progress.appendChild(el("div", { class: "sfw-hint" }, w.how));
    root.dataset.answered = String(p.answered ?? "");
    root.dataset.complexVersion = String(p.complex_version ?? "");
    if (typeof p.agreement === "number") root.dataset.agreement = String(p.agreement);
    if (typeof p.balanced_accuracy === "number") root.dataset.balancedAccuracy = String(p.balanced_accuracy);
    bUndo.disabled = !(p.answered > 0);
  }

  function drawMembers() {
    const labels = model.get("member_labels") || [];
    const word = model.get("member_word") || "Member";
    memberBox.hidden = labels.length === 0;
    memberSelect.setAttribute("aria-label", word);
    memberSelect.textContent = "";
    labels.forEach((label, i) => {
      memberSelect.appendChild(el("option", { value: String(i) }, label));
    });
    const m = model.get("member") || 0;
    memberSelect.value = String(m);
    root.dataset.member = labels.length ? String(m) : "";
  }

  function onMemberSelect() {
    const m = Number(memberSelect.value);
    if (m === model.get("member")) return;
    sent.clear();
    activeId = null;
    model.set("member", m);
    model.save_changes();
  }

  function drawStatus() {
    const s = model.get("status") || "";
    status.textContent = s;
    if (s.startsWith(FAILED)) sent.clear(); // an action failed: the cards it sent are open again
  }

  function onCards() {
    const ids = new Set(cards().map((c) => c.id));
    for (const id of [...sent]) if (!ids.has(id)) sent.delete(id);
    computeViewBox();
    drawCards();
  }

  function answer(legal) {
    if (offline) {
      sayOffline();
      return;
    }
    const c = activeCard();
    if (!c) return;
    sent.add(c.id);
    kit.send({ type: "answer", id: c.id, legal });
    activeId = null; // the next open card shows at once; Python's next cards follow
    drawCards();
  }

  function undo() {
    if (offline) {
      sayOffline();
      return;
    }
    const p = model.get("progress") || {};
    // a composite's undo is its own (any member's last answer): name the answers_version seen
    if (typeof p.answers_version === "number") kit.send({ type: "undo", version: p.answers_version + sent.size });
    else kit.send({ type: "undo", answered: (p.answered || 0) + sent.size });
  }

  function build() {
    if (offline) {
      sayOffline();
      return;
    }
    status.textContent = "Building...";
    kit.send({ type: "build" });
  }

  const onLegal = () => answer(true);
  const onIllegal = () => answer(false);
  function onStrip(e) {
    const b = e.target.closest("button[data-qid]");
    if (!b || b.disabled) return;
    activeId = Number(b.dataset.qid);
    drawCards();
  }
  function onKey(e) {
    if (e.ctrlKey || e.metaKey || e.altKey || e.target === memberSelect) return;
    const k = e.key;
    let handled = true;
    if (k === "y" || k === "Y" || k === "ArrowRight") answer(true);
    else if (k === "n" || k === "N" || k === "ArrowLeft") answer(false);
    else if (k === "u" || k === "U" || k === "Backspace") undo();
    else handled = false;
    if (handled) {
      // keep JupyterLab's command-mode shortcuts (y = code cell, ...) out of it
      e.preventDefault();
      e.stopPropagation();
    }
  }

  kit.on(bLegal, "click", onLegal);
  kit.on(bIllegal, "click", onIllegal);
  kit.on(bUndo, "click", undo);
  kit.on(bBuild, "click", build);
  kit.on(strip, "click", onStrip);
  kit.on(root, "keydown", onKey);
  kit.on(memberSelect, "change", onMemberSelect);
  const onTopo = () => {
    topo = topologyOf(model.get("topology"));
    computeViewBox();
    drawExamples();
    drawCards();
  };
  const onExamples = () => {
    computeViewBox();
    drawExamples();
    drawCards();
  };
  kit.watch("change:cards", onCards);
  kit.watch("change:progress", drawProgress);
  kit.watch("change:status", drawStatus);
  kit.watch("change:topology", onTopo);
  kit.watch("change:examples", onExamples);
  kit.watch("change:member", drawMembers);
  kit.watch("change:member_labels", drawMembers);
  kit.watch("change:names", drawCards);

  drawMembers();
  computeViewBox();
  drawExamples();
  drawCards();
  drawProgress();
  drawStatus();
  root.dataset.ready = "1";

  return kit.dispose;
}

export default { render };
