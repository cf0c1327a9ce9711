"""Export a widget and everything it shows to one standalone HTML file (no kernel, no CDN).

The file holds the standard embedding script tags (``application/vnd.jupyter.widget-state+json``
with every model's state, binary buffers base64-encoded as ``ipywidgets.embed`` writes them,
and one ``application/vnd.jupyter.widget-view+json``), so other tools can read the state, plus
the small offline renderer ``js/standalone.js``: anywidget models run their own ``_esm`` (the
sfwidgets widgets and plotly's FigureWidget carry their whole front end in it), and the few
ipywidgets controls a Studio uses are drawn as plain, disabled elements. In the page the tug
canvas drags and the 3-D view rotates as in the notebook; what needs Python (answering,
building, sampling) does nothing. Nothing is fetched: the file works offline.
"""

from __future__ import annotations

import html
import json
from pathlib import Path

import ipywidgets
from ipywidgets.embed import dependency_state

from ..fileio import atomic_write
from . import _assets

__all__ = ["to_html", "notebook_to_html", "widget_state", "STATE_MIME", "VIEW_MIME"]

STATE_MIME = "application/vnd.jupyter.widget-state+json"
VIEW_MIME = "application/vnd.jupyter.widget-view+json"

#: the page of to_html: JupyterLab's theme variables the widgets use, light and dark
PAGE_CSS = """
:root { color-scheme: light dark;
  --jp-layout-color0: #ffffff; --jp-layout-color1: #ffffff; --jp-layout-color2: #eeeeee;
  --jp-layout-color3: #bdbdbd; --jp-ui-font-color1: rgba(0, 0, 0, 0.87); --jp-ui-font-color2: rgba(0, 0, 0, 0.54);
  --jp-ui-font-color3: rgba(0, 0, 0, 0.38); --jp-border-color1: #bdbdbd; --jp-border-color2: #e0e0e0;
  --jp-border-color3: #eeeeee; --jp-brand-color1: #1976d2; --jp-warn-color1: #f57c00; --jp-error-color1: #d32f2f;
  --jp-success-color1: #388e3c; --jp-ui-font-size0: 11px; --jp-ui-font-size1: 13px;
  --jp-ui-font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; }
@media (prefers-color-scheme: dark) { :root {
  --jp-layout-color0: #111111; --jp-layout-color1: #212121; --jp-layout-color2: #424242;
  --jp-layout-color3: #616161; --jp-ui-font-color1: rgba(255, 255, 255, 0.87);
  --jp-ui-font-color2: rgba(255, 255, 255, 0.54); --jp-ui-font-color3: rgba(255, 255, 255, 0.38);
  --jp-border-color1: #616161; --jp-border-color2: #424242; --jp-border-color3: #333333;
  --jp-brand-color1: #64b5f6; } }
body { margin: 16px; background: var(--jp-layout-color0); color: var(--jp-ui-font-color1);
  font-family: var(--jp-ui-font-family); font-size: var(--jp-ui-font-size1); }
"""
#: the renderer's own elements (also on a notebook page, whose theme comes from nbconvert)
RENDERER_CSS = """
.sfw-static-banner { font-size: var(--jp-ui-font-size0); color: var(--jp-ui-font-color2); margin: 0 0 10px; }
.sfw-static-box { gap: 4px; }
.sfw-static-widget { box-sizing: border-box; min-width: 0; }
.sfw-static-note { color: var(--jp-ui-font-color3); font-size: var(--jp-ui-font-size0); }
.sfw-static-error { color: var(--jp-error-color1); }
.sfw-static-toggles { display: flex; gap: 2px; }
.sfw-static-notice { position: sticky; top: 0; z-index: 10; padding: 6px 10px; margin-bottom: 8px;
  background: var(--jp-layout-color2); border-left: 3px solid var(--jp-warn-color1); }
"""


def _widget_tree(widget) -> list:
    """The widget and every widget it refers to through its traits (depth first, each once)."""
    seen, order, stack = set(), [], [widget]
    while stack:
        w = stack.pop()
        if id(w) in seen:
            continue
        seen.add(id(w))
        order.append(w)
        for name in w.keys:
            value = getattr(w, name, None)
            items = (
                value if isinstance(value, (list, tuple)) else value.values() if isinstance(value, dict) else [value]
            )
            stack.extend(v for v in items if isinstance(v, ipywidgets.Widget))
    return order


def widget_state(widget) -> dict:
    """Every model ``widget`` needs, as ``ipywidgets.embed.dependency_state`` gives it, with
    plotly FigureWidgets' current figures (their synced traits keep only the first one)."""
    if not isinstance(widget, ipywidgets.Widget):
        raise TypeError(
            f"to_html() exports an ipywidgets widget (a Studio, a TugCanvas, ...), got {type(widget).__name__}"
        )
    tree = _widget_tree(widget)
    for w in tree:
        flush = getattr(w, "flush", None)  # ComplexView batches figure updates; send them now
        if callable(flush):
            flush()
    state = dependency_state([widget], drop_defaults=False)
    try:
        import plotly.io as pio
        from plotly.basewidget import BaseFigureWidget
    except ImportError:  # pragma: no cover - plotly is a dependency
        BaseFigureWidget = ()
    for w in tree:
        if isinstance(w, BaseFigureWidget) and w.model_id in state:
            figure = json.loads(pio.to_json(w, validate=False))
            entry = state[w.model_id]["state"]
            entry["_widget_data"] = figure.get("data", [])
            entry["_widget_layout"] = figure.get("layout", {})
    return state


LINKS_MIME = "application/x.sfwidgets-links+json"


def marker_links(widget) -> list[dict]:
    """For the page: each tug canvas and 3-D view on the same plain Family, so that a drag in
    the page moves the view's current marker as Python would (standalone.js linkMarkers)."""
    tree = _widget_tree(widget)
    canvases = [w for w in tree if hasattr(w, "apply_weights") and hasattr(w, "family")]
    views = [w for w in tree if callable(getattr(w, "marker_link", None))]
    links = []
    for c in canvases:
        for v in views:
            link = v.marker_link()
            if link is not None and v.family is c.family:
                links.append({"tug": c.model_id, **link})
    return links


def _script_json(value) -> str:
    # "<" only occurs inside JSON strings, where \u003c means the same: no "</script>" can end the tag
    return json.dumps(value, separators=(",", ":"), allow_nan=False).replace("<", "\\u003c")


def _renderer_script() -> str:
    """js/standalone.js as an inline module script that renders the page's widget views."""
    loader = _assets.asset_path("standalone.js").read_text(encoding="utf-8")
    return "\n".join(
        [
            '<script type="module">',
            loader.replace("export async function renderPage", "async function renderPage"),
            "renderPage().catch((err) => { document.documentElement.dataset.sfwError = String(err); "
            "console.error(err); });",
            "</script>",
        ]
    )


def _write_page(page: str, path, what: str) -> None:
    """Write the page atomically: a kernel killed mid-write leaves the old page, never half of one."""
    path = Path(path)
    try:
        atomic_write(path, page.encode("utf-8"), error=OSError)
    except OSError as exc:
        raise OSError(f"could not write the {what} to {path}: {exc.strerror or exc}") from exc


def to_html(widget, path=None, title: str = "sfwidgets") -> str:
    """One self-contained HTML page showing ``widget`` as it is now; written to ``path`` if given.

    Returns the HTML text. The page needs no kernel and no network: open it in any browser.
    """
    state = widget_state(widget)
    payload = {"version_major": 2, "version_minor": 0, "state": state}
    view = {"version_major": 2, "version_minor": 0, "model_id": widget.model_id}
    page = "\n".join(
        [
            "<!DOCTYPE html>",
            '<html lang="en">',
            "<head>",
            '<meta charset="utf-8">',
            '<meta name="viewport" content="width=device-width, initial-scale=1">',
            '<meta name="generator" content="sfwidgets">',
            f"<title>{html.escape(title)}</title>",
            f"<style>{PAGE_CSS}{RENDERER_CSS}</style>",
            "</head>",
            "<body>",
            f'<p class="sfw-static-banner">{html.escape(title)}: a static export of sfwidgets widgets. Dragging a '
            "point and rotating the 3-D view work here; answering, building and sampling need a Jupyter kernel.</p>",
            f'<script type="{STATE_MIME}">{_script_json(payload)}</script>',
            f'<script type="{VIEW_MIME}">{_script_json(view)}</script>',
            f'<script type="{LINKS_MIME}">{_script_json(marker_links(widget))}</script>',
            _renderer_script(),
            "</body>",
            "</html>",
            "",
        ]
    )
    if path is not None:
        _write_page(page, path, "HTML export")
    return page


#: nbconvert's "lab" page with every remote script taken out: require.js, the CDN widget
#: manager, MathJax and mermaid; the widget views are rendered by js/standalone.js, inline
_NOTEBOOK_TEMPLATE = """{%- extends 'index.html.j2' -%}
{%- block html_head_js_requirejs -%}{%- endblock html_head_js_requirejs -%}
{%- block jupyter_widgets -%}{%- endblock jupyter_widgets -%}
{%- block html_head_js_mathjax -%}{%- endblock html_head_js_mathjax -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
{% block extra_css %}<style>{{ resources.sfw_css }}</style>{% endblock extra_css %}
{% block body_footer %}
{%- if resources.sfw_renderer %}{{ resources.sfw_renderer }}{% endif %}
</main>
</body>
{% endblock body_footer %}
"""


def notebook_to_html(notebook, path=None) -> str:
    """An executed notebook as one HTML page that shows its widgets with no kernel and no network.

    ``notebook`` is a path or an ``nbformat`` notebook; its widget state is the one nbconvert's
    ``--ExecutePreprocessor.store_widget_state=True`` keeps in ``metadata.widgets``. The page is
    nbconvert's JupyterLab-style HTML, but its widgets are drawn by the offline renderer of
    :func:`to_html` instead of a widget manager from a CDN, and nothing else is fetched either
    (no require.js, no MathJax: formulas stay in their TeX source). Written to ``path`` if given.
    """
    import nbformat
    from jinja2 import DictLoader
    from nbconvert import HTMLExporter

    if isinstance(notebook, (str, Path)):
        try:
            notebook = nbformat.read(notebook, as_version=4)
        except OSError as exc:
            raise OSError(f"could not read the notebook {notebook}: {exc.strerror or exc}") from exc
    if not isinstance(notebook, nbformat.NotebookNode):
        raise TypeError(f"notebook_to_html() takes a notebook or its path, got {type(notebook).__name__}")
    has_views = any(VIEW_MIME in out.get("data", {}) for cell in notebook.cells for out in cell.get("outputs", []))
    if has_views and STATE_MIME not in notebook.metadata.get("widgets", {}):
        raise ValueError(
            "the notebook shows widgets but holds no widget state: execute it with "
            "--ExecutePreprocessor.store_widget_state=True first"
        )
    exporter = HTMLExporter(
        template_name="lab",
        extra_loaders=[DictLoader({"sfw_offline.html.j2": _NOTEBOOK_TEMPLATE})],
        template_file="sfw_offline.html.j2",
    )
    resources = {"sfw_css": RENDERER_CSS, "sfw_renderer": _renderer_script() if has_views else ""}
    page, _ = exporter.from_notebook_node(notebook, resources=resources)
    if path is not None:
        _write_page(page, path, "notebook page")
    return page
