// Renders exported widget state in a page with no kernel and no network (Studio.to_html).
//
// The page carries the standard script tags: one application/vnd.jupyter.widget-state+json
// with every model's state (binary buffers base64-encoded, as ipywidgets.embed writes them)
// and one application/vnd.jupyter.widget-view+json per view to show. This module reads them
// and renders: anywidget models by importing their own `_esm` text (the sfwidgets widgets and
// plotly's FigureWidget carry their whole front end in it), and the few ipywidgets controls a
// Studio uses (boxes, HTML, buttons, selections) as plain elements. Work that needs Python
// (answering, building, sampling) is shown disabled; what runs in the browser (tug dragging,
// morph playback of a stored path, rotating the 3-D view) works as in the notebook.

const STATE_MIME = "application/vnd.jupyter.widget-state+json";
const VIEW_MIME = "application/vnd.jupyter.widget-view+json";
const REF = "IPY_MODEL_";
const NO_KERNEL = "needs a running Jupyter kernel";

let notice = null;
let noticeTimer = 0;

/** A short message at the top of the page (what a click would have asked Python to do). */
function notify(text) {
  if (!notice) {
    notice = document.createElement("div");
    notice.className = "sfw-static-notice";
    notice.setAttribute("role", "status");
    document.body.prepend(notice);
  }
  notice.textContent = text;
  notice.hidden = false;
  clearTimeout(noticeTimer);
  noticeTimer = setTimeout(() => {
    notice.hidden = true;
  }, 4000);
}

function base64ToDataView(text) {
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return new DataView(bytes.buffer);
}

function putAtPath(obj, path, value) {
  let node = obj;
  for (let i = 0; i < path.length - 1; i++) node = node[path[i]];
  node[path[path.length - 1]] = value;
}

/** The part of anywidget's model API the widgets use, over a fixed state and no kernel. */
class StaticModel {
  constructor(id, entry, manager) {
    this.model_id = id;
    this.name = entry.model_name;
    this.attrs = entry.state;
    for (const b of entry.buffers || []) putAtPath(this.attrs, b.path, base64ToDataView(b.data));
    this.widget_manager = manager;
    this.handlers = new Map();
  }
  /** Widgets ask this to show kernel-only buttons as unavailable, with the reason. */
  get sfwStatic() {
    return true;
  }
  get(name) {
    return this.attrs[name];
  }
  set(name, value) {
    const old = this.attrs[name];
    this.attrs[name] = value;
    if (old !== value) this.emit(`change:${name}`, value);
  }
  save_changes() {}
  send(_content) {
    notify(`That ${NO_KERNEL}: this page is a static export. Open the notebook in Jupyter to use it.`);
  }
  on(event, cb) {
    for (const name of event.split(/\s+/)) {
      if (!this.handlers.has(name)) this.handlers.set(name, new Set());
      this.handlers.get(name).add(cb);
    }
  }
  off(event, cb) {
    if (event == null) {
      this.handlers.clear();
      return;
    }
    for (const name of event.split(/\s+/)) {
      if (cb == null) this.handlers.delete(name);
      else this.handlers.get(name)?.delete(cb);
    }
  }
  emit(event, value) {
    for (const cb of this.handlers.get(event) || []) cb(this, value);
    if (event.startsWith("change:")) for (const cb of this.handlers.get("change") || []) cb(this);
  }
}

class StaticManager {
  constructor(state) {
    this.models = new Map();
    for (const [id, entry] of Object.entries(state)) this.models.set(id, new StaticModel(id, entry, this));
    this.modules = new Map();
    this.styles = new Set();
  }
  model(ref) {
    const id = typeof ref === "string" && ref.startsWith(REF) ? ref.slice(REF.length) : ref;
    const m = this.models.get(id);
    if (!m) throw new Error(`widget state has no model ${id}`);
    return m;
  }
  async get_model(id) {
    return this.model(id);
  }

  async render(ref, el) {
    const model = this.model(ref);
    const box = document.createElement("div");
    box.className = "sfw-static-widget";
    el.appendChild(box);
    applyLayout(box, model, this);
    const draw = RENDERERS[model.name] || renderUnsupported;
    try {
      await draw(model, box, this);
    } catch (err) {
      box.classList.add("sfw-static-error");
      box.textContent =
        `Could not show this ${widgetWord(model.name)} in this page (${err && err.message ? err.message : err}). ` +
        "Open the notebook in Jupyter to see it.";
      console.error(err);
    }
    return box;
  }

  async anywidget(model, el) {
    const css = model.get("_css");
    if (css && !this.styles.has(css)) {
      this.styles.add(css);
      const style = document.createElement("style");
      style.textContent = css;
      document.head.appendChild(style);
    }
    const src = model.get("_esm");
    if (!this.modules.has(src)) {
      const url = URL.createObjectURL(new Blob([src], { type: "text/javascript" }));
      this.modules.set(
        src,
        import(url).then(async (mod) => {
          let widget = mod.default ?? mod;
          if (typeof widget === "function") widget = await widget();
          return widget;
        }),
      );
    }
    const widget = await this.modules.get(src);
    const experimental = { invoke: () => Promise.reject(new Error(NO_KERNEL)) };
    if (!model.initialized) {
      model.initialized = true;
      if (widget.initialize) await widget.initialize({ model, experimental });
    }
    if (widget.render) await widget.render({ model, el, experimental });
  }
}

const LAYOUT_SKIP = new Set([
  "_model_module",
  "_model_module_version",
  "_model_name",
  "_view_count",
  "_view_module",
  "_view_module_version",
  "_view_name",
]);

function applyLayout(el, model, manager) {
  const ref = model.get("layout");
  if (typeof ref !== "string" || !ref.startsWith(REF)) return;
  const layout = manager.model(ref);
  for (const [key, value] of Object.entries(layout.attrs)) {
    if (LAYOUT_SKIP.has(key) || value == null || value === "") continue;
    el.style.setProperty(key.replace(/_/g, "-"), String(value));
  }
}

async function renderChildren(model, el, manager) {
  for (const ref of model.get("children") || []) await manager.render(ref, el);
}

function box(direction) {
  return async (model, el, manager) => {
    el.classList.add("sfw-static-box");
    el.style.display = el.style.display || "flex";
    el.style.flexDirection = el.style.flexDirection || direction;
    await renderChildren(model, el, manager);
  };
}

function disabled(el, title = `Needs a running Jupyter kernel: this page is a static export.`) {
  el.disabled = true;
  el.title = title;
  return el;
}

function optionLabels(model) {
  return model.get("_options_labels") || [];
}

function selectedIndices(model) {
  const index = model.get("index");
  if (Array.isArray(index)) return new Set(index);
  return new Set(index == null ? [] : [index]);
}

function renderSelect(model, el, multiple) {
  const description = model.get("description");
  if (description) {
    const label = document.createElement("label");
    label.textContent = description + " ";
    el.appendChild(label);
  }
  const select = document.createElement("select");
  select.multiple = multiple;
  const chosen = selectedIndices(model);
  optionLabels(model).forEach((text, i) => {
    const opt = document.createElement("option");
    opt.textContent = text;
    opt.selected = chosen.has(i);
    select.appendChild(opt);
  });
  if (multiple) select.size = Math.min(6, Math.max(2, optionLabels(model).length));
  el.appendChild(disabled(select));
}

function renderToggles(model, el) {
  const chosen = selectedIndices(model);
  const group = document.createElement("div");
  group.setAttribute("role", "group");
  group.className = "sfw-static-toggles";
  optionLabels(model).forEach((text, i) => {
    const b = document.createElement("button");
    b.textContent = text;
    b.setAttribute("aria-pressed", String(chosen.has(i)));
    group.appendChild(disabled(b));
  });
  el.appendChild(group);
}

/** "AnyModel" -> "widget", "DropdownModel" -> "dropdown": a model's kind in words. */
function widgetWord(name) {
  const kind = String(name || "").replace(/Model$/, "");
  return kind === "" || kind === "Any" ? "widget" : kind.replace(/([a-z])([A-Z])/g, "$1 $2").toLowerCase();
}

function renderUnsupported(model, el) {
  el.classList.add("sfw-static-note");
  el.textContent = `(a ${widgetWord(model.name)}: it ${NO_KERNEL} to show)`;
}

const RENDERERS = {
  AnyModel: (model, el, manager) => manager.anywidget(model, el),
  VBoxModel: box("column"),
  HBoxModel: box("row"),
  BoxModel: box("row"),
  GridBoxModel: async (model, el, manager) => {
    el.style.display = "grid";
    await renderChildren(model, el, manager);
  },
  HTMLModel: (model, el) => {
    el.innerHTML = model.get("value") || "";
  },
  HTMLMathModel: (model, el) => {
    el.innerHTML = model.get("value") || "";
  },
  LabelModel: (model, el) => {
    el.textContent = model.get("value") || "";
  },
  ButtonModel: (model, el) => {
    const b = document.createElement("button");
    b.textContent = model.get("description") || "";
    el.appendChild(disabled(b));
  },
  DropdownModel: (model, el) => renderSelect(model, el, false),
  SelectModel: (model, el) => renderSelect(model, el, false),
  SelectMultipleModel: (model, el) => renderSelect(model, el, true),
  ToggleButtonsModel: renderToggles,
  RadioButtonsModel: renderToggles,
};

const LINKS_MIME = "application/x.sfwidgets-links+json";

/** What Python does between widgets, done here for the page: a tug canvas's weights move the
 * 3-D view's current marker (trace `trace`, scene point = weights @ embedding). */
function linkMarkers(root, manager) {
  const tag = root.querySelector(`script[type="${LINKS_MIME}"]`);
  if (!tag) return;
  for (const link of JSON.parse(tag.textContent)) {
    const tug = manager.model(link.tug);
    const fig = manager.model(link.figure);
    let edit = 0;
    tug.on("change:weights", () => {
      const v = tug.get("weights");
      const buf = v && v.weights && v.weights.buffer;
      if (!buf) return;
      const w = ArrayBuffer.isView(buf)
        ? new Float64Array(buf.buffer, buf.byteOffset, buf.byteLength / 8)
        : new Float64Array(buf);
      const xyz = [0, 1, 2].map((c) => link.embedding.reduce((s, row, i) => s + (w[i] || 0) * row[c], 0));
      fig.set("_py2js_restyle", {
        restyle_data: { x: [[xyz[0]]], y: [[xyz[1]]], z: [[xyz[2]]] },
        restyle_traces: [link.trace],
        trace_edit_id: ++edit,
        source_view_id: null,
      });
      document.documentElement.dataset.sfwMarker = xyz.map((c) => c.toFixed(6)).join(",");
    });
  }
}

/** Render every view script tag of the page (or of `root`) from the page's widget state. */
export async function renderPage(root = document) {
  const stateTag = root.querySelector(`script[type="${STATE_MIME}"]`);
  if (!stateTag) throw new Error("this page has no widget state");
  const manager = new StaticManager(JSON.parse(stateTag.textContent).state);
  const views = [...root.querySelectorAll(`script[type="${VIEW_MIME}"]`)];
  for (const tag of views) {
    const { model_id: id } = JSON.parse(tag.textContent);
    const host = document.createElement("div");
    host.className = "sfw-static-view";
    tag.after(host);
    await manager.render(id, host);
  }
  linkMarkers(root, manager);
  document.documentElement.dataset.sfwRendered = String(views.length);
  return manager;
}
