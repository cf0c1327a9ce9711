// Pure DOM helper shared by the widgets' front ends.

/** An HTML element with attributes and optional text. */
export function el(tag, attrs = {}, text = "") {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}
