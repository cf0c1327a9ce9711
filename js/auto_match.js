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
