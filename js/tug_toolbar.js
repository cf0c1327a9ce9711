// The TugCanvas's toolbar: Sample, Morph (to a sample or an example), play / pause and the
// morph scrubber, Reset (to an example) and the note shown while the boundary holds a tug back.
import { el } from "./dom.js";

/** The toolbar element and its controls (the play button and the scrubber start disabled). */
export function tugToolbar() {
  const toolbar = el("div", { class: "sfw-toolbar" });
  const bSample = el("button", { type: "button", class: "sfw-btn" }, "Sample");
  const morphTo = el("select", { "aria-label": "Morph to" });
  const bMorph = el("button", { type: "button", class: "sfw-btn" }, "Morph");
  const bPlay = el("button", { type: "button", class: "sfw-btn", "aria-label": "Play", disabled: "" }, "\u25b6");
  const scrub = el("input", {
    type: "range",
    min: "0",
    max: "0",
    value: "0",
    step: "1",
    "aria-label": "Morph position",
    disabled: "",
  });
  const resetTo = el("select", { "aria-label": "Reset to" });
  const bReset = el("button", { type: "button", class: "sfw-btn" }, "Reset");
  const blockedNote = el(
    "span",
    { class: "sfw-blocked-note", "data-testid": "sfw-blocked", role: "status" },
    "held back by the family's boundary",
  );
  toolbar.append(bSample, morphTo, bMorph, bPlay, scrub, resetTo, bReset, blockedNote);
  return { toolbar, bSample, morphTo, bMorph, bPlay, scrub, resetTo, bReset, blockedNote };
}

/**
 * Fill the Morph-to and Reset-to lists with the examples' `names`, keeping the choices made.
 * An example a legal morph cannot reach (`reachable[i] === false`: another part of the legal
 * region) is marked and not chosen for it; Python says why when it is asked for.
 */
export function fillTargets({ morphTo, resetTo }, names, reachable) {
  const [keepMorph, keepReset] = [morphTo.value, resetTo.value];
  morphTo.textContent = "";
  morphTo.appendChild(el("option", { value: "sample" }, "to a sample"));
  names.forEach((n, i) => {
    const away = reachable[i] === false;
    const opt = el("option", { value: String(i) }, away ? `to ${n} (other part)` : `to ${n}`);
    if (away) opt.dataset.unreachable = "1";
    morphTo.appendChild(opt);
  });
  resetTo.textContent = "";
  names.forEach((n, i) => {
    resetTo.appendChild(el("option", { value: String(i) }, n));
  });
  if (keepMorph && morphTo.querySelector(`option[value="${keepMorph}"]`)) morphTo.value = keepMorph;
  if (keepReset && resetTo.querySelector(`option[value="${keepReset}"]`)) resetTo.value = keepReset;
}
