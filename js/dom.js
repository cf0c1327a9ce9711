// Pure DOM helper shared by the widgets' front ends.

/** An HTML element with attributes and optional text. */
export function el(tag, attrs = {}, text = "") {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

/** An SVG element with attributes. */
export function svgEl(tag, attrs = {}) {
  const e = document.createElementNS("http://www.w3.org/2000/svg", tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
}

/** The words for a button that needs Python, in a page exported without a kernel. */
export const OFFLINE_WHY =
  "Needs a running Jupyter kernel: this page is a static export. " + "Open the notebook in Jupyter to use it.";

/** How every failure text of the widgets starts (sfwidgets/widgets/messages.py FAILED_PREFIX). */
export const FAILED = "Could not ";

/** In an exported page (the static model says so), mark `buttons` unavailable with the reason
 * on hover; returns true there, so the click handlers show the reason instead of sending. */
export function markOffline(model, buttons) {
  const offline = model.sfwStatic === true;
  if (offline) {
    for (const b of buttons) {
      b.setAttribute("aria-disabled", "true");
      b.classList.add("sfw-off");
      b.title = OFFLINE_WHY;
    }
  }
  return offline;
}
