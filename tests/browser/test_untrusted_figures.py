"""A stored figure shows as an image in a notebook JupyterLab does not trust.

JupyterLab's rendermime marks image/svg+xml unsafe (SVG can hold scripts): an untrusted
notebook falls back to the next safe output, which was the figure's text ("SVGFigure (570 x
220 px)"). Each SVGFigure also stores a PNG, which JupyterLab renders in any notebook. The
lab fixture's server has a fresh data dir (no notebook secret), so the copied notebook is
untrusted, as a notebook from a clone is."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def stored_figure_sizes(path: Path) -> list[list[int]]:
    """The px size of every stored figure of a notebook, from its text ("SVGFigure (570 x 220 px)")."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    texts = [
        "".join(o["data"].get("text/plain", ""))
        for c in nb["cells"]
        if c["cell_type"] == "code"
        for o in c.get("outputs", [])
        if "data" in o
    ]
    sizes = [re.search(r"^SVGFigure.*\((\d+(?:\.\d+)?) x (\d+(?:\.\d+)?) px\)", t) for t in texts]
    return [[round(float(m[1])), round(float(m[2]))] for m in sizes if m]


def test_stored_figures_show_as_images_before_the_notebook_is_trusted(lab, tmp_path):
    name = "fig2-subdivision.ipynb"
    shutil.copy(REPO / "notebooks" / name, lab.server.root / name)
    lab.open(name)
    page = lab.page
    page.wait_for_selector(".jp-OutputArea-output.jp-RenderedImage img", timeout=60_000)
    page.wait_for_function(
        "() => [...document.querySelectorAll('.jp-RenderedImage img')].every(i => i.complete && i.naturalWidth > 0)",
        timeout=30_000,
    )
    shown = page.evaluate("""() => ({
        trusted: [...window.jupyterapp.shell.currentWidget.content.model.cells].map(c => c.trusted),
        images: [...document.querySelectorAll('.jp-RenderedImage img')].map(i => [i.naturalWidth, i.naturalHeight]),
        svgs: document.querySelectorAll('.jp-RenderedSVG').length,
        texts: [...document.querySelectorAll('.jp-OutputArea-output')].map(o => o.textContent)
                 .filter(t => t.includes('SVGFigure (')),
    })""")
    assert not any(shown["trusted"]), "the notebook should open untrusted"
    assert shown["svgs"] == 0  # not trusted: the SVG renderer is not used
    assert shown["images"] == stored_figure_sizes(REPO / "notebooks" / name)
    assert not shown["texts"], f"figures shown as text: {shown['texts']}"
    page.screenshot(path=str(tmp_path / "untrusted-figures.png"), full_page=True)
