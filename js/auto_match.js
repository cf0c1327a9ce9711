// "Match automatically" for ImportPanel's view: the button that asks Python (sf.correspond) to
// arrange every drawing's curves and place anchors, and the marks on the curves it is unsure about.
// The proposal itself arrives as the usual cards (same colours, same manual tools on top of it).

import { el } from "./dom.js";

/** The button; `send` is the view's message sender. */
export function autoMatchButton(send, onSend) {
  const b = el(
    "button",
    {
      type: "button",
      class: "sfw-btn",
      "data-testid": "sfw-import-auto-match",
      title: "Order, flip and start every curve and place anchors by shape (a proposal: check the marked curves)",
    },
    "Match automatically",
  );
  b.addEventListener("click", () => {
    if (onSend) onSend();
    send({ type: "auto_match" });
  });
  return b;
}

/** Mark the rows (and the swatches) of the file curves the automatic match is unsure about. */
export function markUnsure(box, card) {
  const unsure = new Set(card.unsure || []);
  box.dataset.unsure = String(unsure.size);
  for (const row of box.querySelectorAll(".sfw-curve-row[data-file-curve]")) {
    const file = Number(row.dataset.fileCurve);
    if (!unsure.has(file)) continue;
    row.classList.add("sfw-unsure");
    row.dataset.unsure = "1";
    const note = el("span", { class: "sfw-unsure-note", title: "Match automatically is unsure about this curve" }, "?");
    note.setAttribute("aria-label", "unsure: check this curve");
    row.appendChild(note);
  }
}

/**
 * The proposals for unequal curve counts (merge, split, drop) after "Match automatically", each with an
 * Apply button, and "Apply all" when there are several. `send` is the view's message sender, `onSend`
 * is told what is being applied (for the status line). Returns {node, update(proposals)}.
 */
export function proposalsBox(send, onSend) {
  const node = el("div", {
    class: "sfw-proposals",
    "data-testid": "sfw-import-proposals",
    role: "region",
    "aria-label": "Proposals for unequal curve counts",
  });
  function update(proposals) {
    node.textContent = "";
    const list = proposals || [];
    node.hidden = list.length === 0;
    node.dataset.count = String(list.length);
    if (!list.length) return;
    const head = el("div", { class: "sfw-proposals-head" }, "The drawings' curve counts differ. Proposed fixes:");
    if (list.length > 1) {
      const all = el(
        "button",
        { type: "button", class: "sfw-btn", "data-testid": "sfw-import-apply-all", title: "Apply every proposal" },
        "Apply all",
      );
      all.addEventListener("click", () => {
        if (onSend) onSend("Applying every proposal and matching again...");
        send({ type: "apply_proposal", all: true });
      });
      head.append(" ", all);
    }
    const ul = el("ul", { class: "sfw-proposal-list" });
    for (const p of list) {
      const b = el(
        "button",
        {
          type: "button",
          class: "sfw-btn sfw-build",
          "data-testid": "sfw-import-apply-proposal",
          "data-index": String(p.index),
          "data-kind": p.action,
          "aria-label": `Apply: ${p.text}`,
        },
        "Apply",
      );
      b.addEventListener("click", () => {
        if (onSend) onSend(`Applying: ${p.text} ...`);
        send({ type: "apply_proposal", index: p.index });
      });
      const li = el("li", { class: "sfw-proposal", "data-kind": p.action });
      li.append(
        b,
        el("span", { class: `sfw-proposal-action sfw-proposal-${p.action}` }, p.action),
        el("span", { class: "sfw-proposal-text" }, p.text),
      );
      ul.appendChild(li);
    }
    node.append(head, ul);
  }
  return { node, update };
}

/**
 * A card's curve edits (merged, split, dropped file curves) with a button that undoes the last one, and
 * the other drawings whose edits it takes back too (`card.undo_with`: made by the same Apply all).
 */
export function editsNote(card) {
  const edits = card.edits || [];
  if (!edits.length) return null;
  const box = el("div", {
    class: "sfw-import-edits",
    "data-testid": "sfw-import-edits",
    "data-count": String(edits.length),
  });
  const others = card.undo_with || [];
  const also = others.length ? ` (also takes back the edits of ${others.join(", ")}: applied together)` : "";
  box.append(
    el("span", {}, `Edited: ${edits.join("; ")}. `),
    el(
      "button",
      {
        type: "button",
        class: "sfw-btn",
        "data-action": "undo_edit",
        "aria-label": `Undo the last edit of ${card.name}: ${edits[edits.length - 1]}${also}`,
        title: `Undo the last edit${also}`,
      },
      "Undo last edit",
    ),
  );
  if (others.length) {
    const words = ` Undo also takes back the edits of ${others.join(", ")} (applied together).`;
    box.append(el("span", { class: "sfw-import-undo-with", "data-testid": "sfw-import-undo-with" }, words));
  }
  return box;
}
