"""Assemble the documentation site's sources in one folder (scripts/docs.sh runs Sphinx on it).

    .venv/bin/python tools/make_docs_pages.py build/docs-src

What goes in, and where it comes from:

- ``docs/`` as it is: conf.py, the hand-written pages (home, getting started, reliability),
  ``_ext/`` (the docstring check), ``_static/`` and ``img/``;
- ``_static/sfw-widgets.js``: the offline widget renderer of ``Studio.to_html``
  (``js/standalone.js``), run on the notebook pages that have widgets;
- ``notebooks/``: every notebook of ``notebooks/``. A notebook without widget outputs is copied
  with its stored outputs. A notebook with widget outputs is executed (nbclient, in
  ``notebooks/``), because the stored notebooks hold no widget state and a widget needs its
  state to show and move in the page; nbval checks that execution gives the stored outputs;
- ``api/``: one page per layer of the architecture, together covering ``sfwidgets.__all__``
  (a public name that no layer claims stops the build);
- ``gallery.md``: every set of ``sf.examples.names()``, drawn as the README's figures are
  (``tools/make_readme_figures.set_figure``), with its rule and measured illegal share read from
  the README's table (a set missing from that table stops the build);
- ``benchmarks.md``: ``benchmarks/README.md`` with the labelling plot ``docs/img/labelling.svg``.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from make_readme_figures import set_figure  # noqa: E402

import sfwidgets as sf  # noqa: E402
from sfwidgets.family_base import FamilyBase  # noqa: E402

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
CELL_TIMEOUT = 600  # seconds for one notebook cell

# The layers of CONTRIBUTING.md, top down: (page, title, modules whose objects it holds, what it is).
# EXTRAS: types that public names return or raise, documented on their layer's page (under their
# own module path, so that signatures and docstrings referring to them resolve).
LAYERS = [
    (
        "widgets",
        "Widgets",
        ("sfwidgets.widgets",),
        "Thin Jupyter widgets (anywidget) over one shared model: the carousel that asks the "
        "questions, the 3-D view of the complex, the tug canvas, the studio that joins them, the "
        "SVG import panel and the correspondence editor, and the offline HTML export. No math "
        "lives here.",
    ),
    (
        "composite",
        "Composite families",
        ("sfwidgets.composite",),
        "More than six drawings (a union of subsets, each at most six) and drawings of several "
        "parts (a product of families, one per part), with the Family's operations.",
    ),
    (
        "family",
        "Family",
        (
            "sfwidgets.family",
            "sfwidgets.family_base",
            "sfwidgets.persistence",
            "sfwidgets.journal",
            "sfwidgets.fileio",
            "sfwidgets.scores",
            "sfwidgets.checks",
            "sfwidgets.importing",
        ),
        "The one shared model (traitlets): drawings, rendering map, authoring state, complex and "
        "the current drawing; sampling, morphing, projection and tugging (``sfwidgets/ops``, "
        "``sfwidgets/authoring``) are its methods; its file, answer journal and writer's lock; its "
        "scores against an oracle (agreement, balanced accuracy); the argument checks of the public "
        "methods; the SVG import session behind the import panel.",
    ),
    (
        "complex",
        "Simplicial complex",
        ("sfwidgets.complex",),
        "The legal region: simplices over barycentric weights, point location, graphs, volumes.",
    ),
    (
        "geometry",
        "Geometry",
        ("sfwidgets.geometry",),
        "Drawings, SVG input and output, registration (corresponding points), rendering maps and the "
        "Freudenthal subdivision of the simplex of weights.",
    ),
    (
        "examples",
        "Example sets and fonts",
        ("sfwidgets.examples", "sfwidgets.fonts"),
        "The bundled example sets with their automatic oracles, and glyph families from variable fonts.",
    ),
]

EXTRAS = {
    "widgets": ("sfwidgets.widgets.snapshot.StaticSnapshot", "sfwidgets.widgets.parts_words.Parts"),
    "composite": ("sfwidgets.composite.product.ProductTug", "sfwidgets.composite.product.ProductProjection"),
    "family": (
        "sfwidgets.importing.Report",
        "sfwidgets.importing.Issue",
        "sfwidgets.importing.Preview",
        "sfwidgets.importing.ImportSessionError",
        "sfwidgets.persistence.FamilyFile",
        "sfwidgets.family_base.FamilyBase",
        "sfwidgets.family_base.TugFactor",
    ),
    "complex": ("sfwidgets.complex.Hierarchy",),
    "geometry": ("sfwidgets.geometry.rendering.RenderingMap", "sfwidgets.geometry.svg_read.SVGWarning"),
}


def owner_module(obj) -> str:
    return obj.__name__ if inspect.ismodule(obj) else obj.__module__


def layer_of(name: str) -> str:
    module = owner_module(getattr(sf, name))
    pages = [page for page, _, modules, _ in LAYERS if any(module == m or module.startswith(m + ".") for m in modules)]
    if len(pages) != 1:
        raise SystemExit(
            f"make_docs_pages: sfwidgets.{name} (module {module}) belongs to "
            f"{len(pages)} layers of LAYERS, it must belong to exactly one"
        )
    return pages[0]


def canonical(obj) -> str:
    """Where ``obj`` is defined (module.qualname): documented there, every reference resolves, the
    ones in signatures and the unqualified ones in its module's docstrings alike."""
    return f"{obj.__module__}.{obj.__qualname__}"


def autodoc(qualified: str, obj) -> str:
    if inspect.isclass(obj):
        if issubclass(obj, FamilyBase) and obj is not FamilyBase:
            # a family's page lists what it inherits from the one family base (sample, morph,
            # tug, ...), not what traitlets gives every HasTraits
            return f".. autoclass:: {qualified}\n   :members:\n   :inherited-members: HasTraits\n"
        return f".. autoclass:: {qualified}\n   :members:\n"
    if callable(obj):
        return f".. autofunction:: {qualified}\n"
    raise SystemExit(f"make_docs_pages: {qualified} is neither a class, a function nor a module")


def api_pages(out: Path) -> list[str]:
    """Write api/index.rst and one page per layer; every name of sfwidgets.__all__ on exactly one."""
    api = out / "api"
    api.mkdir(parents=True, exist_ok=True)
    by_layer: dict[str, list[str]] = {page: [] for page, *_ in LAYERS}
    for name in sf.__all__:
        by_layer[layer_of(name)].append(name)
    top_level = set(sf.__all__)
    documented = []
    for page, title, modules, blurb in LAYERS:
        lines = [title, "=" * len(title), "", blurb, "", "Modules: " + ", ".join(f"``{m}``" for m in modules) + ".", ""]
        for name in by_layer[page]:
            obj = getattr(sf, name)
            if inspect.ismodule(obj):
                lines += [
                    f"``sf.{name}``",
                    "-" * (len(name) + 7),
                    "",
                    f".. automodule:: sfwidgets.{name}",
                    "   :no-members:",
                    "",
                ]
                for member in getattr(obj, "__all__", []):
                    value = getattr(obj, member)
                    if member in top_level:  # documented under its top-level name
                        lines += [f"- ``sf.{name}.{member}``: see :py:obj:`{canonical(value)}`", ""]
                        continue
                    lines += [f"``sf.{name}.{member}``", "", autodoc(canonical(value), value)]
                    documented.append(f"sfwidgets.{name}.{member}")
            else:
                lines += [f"``sf.{name}``", "", autodoc(canonical(obj), obj)]
            documented.append(f"sfwidgets.{name}")
        if EXTRAS.get(page):
            lines += ["Types they return or raise", "-" * 26, ""]
            for qualified in EXTRAS[page]:
                module, _, attr = qualified.rpartition(".")
                lines.append(autodoc(qualified, getattr(importlib.import_module(module), attr)))
                documented.append(qualified)
        (api / f"{page}.rst").write_text("\n".join(lines) + "\n", encoding="utf-8")
    index = [
        "API reference",
        "=============",
        "",
        "Everything in ``sfwidgets.__all__`` (``import sfwidgets as sf``), generated from the "
        "docstrings, one page per layer of the architecture, from the widgets down to the "
        "geometry. Imports point down the layers only: everything below the widgets runs "
        "without ipywidgets, anywidget or plotly. Each entry is headed by the name to use "
        "(``sf.Family``) and documented where it is defined (``sfwidgets.family.Family``). "
        "The widgets' traits synced to the front end are their drawing state and are not "
        "listed.",
        "",
        ".. toctree::",
        "   :maxdepth: 2",
        "",
    ]
    index += [f"   {page}" for page, *_ in LAYERS]
    (api / "index.rst").write_text("\n".join(index) + "\n", encoding="utf-8")
    return documented


def readme_example_table(readme: str) -> dict[str, dict[str, str]]:
    """The README's table of bundled sets: set name -> its columns (legal iff, illegal share, ...)."""
    lines = readme.splitlines()
    for i, line in enumerate(lines):
        cols = [c.strip() for c in line.strip().strip("|").split("|")]
        if cols[:1] == ["set"] and "illegal share" in cols and "legal iff" in cols:
            rows = {}
            for row in lines[i + 2 :]:
                if not row.startswith("|"):
                    break
                cells = [c.strip() for c in row.strip().strip("|").split("|")]
                rows[cells[0].strip("`")] = dict(zip(cols, cells))
            return rows
    raise SystemExit("make_docs_pages: README.md has no table with the columns set | legal iff | illegal share")


def gallery_page(out: Path) -> None:
    table = readme_example_table((ROOT / "README.md").read_text(encoding="utf-8"))
    img = out / "gallery"
    img.mkdir(parents=True, exist_ok=True)
    lines = [
        "# Gallery",
        "",
        "Every bundled example set (`sf.examples.names()`), drawn by this project and registered, "
        "with its automatic legality oracle. Each strip shows the set's drawings, then one legal "
        "and one illegal blend of them. The illegal share is the share of uniformly random convex "
        "weights whose drawing is illegal, measured on 4,000 samples by "
        "`.venv/bin/python tools/make_examples.py --measure` (the README's table).",
        "",
    ]
    for name in sf.examples.names():
        if name not in table:
            raise SystemExit(
                f"make_docs_pages: the example set {name!r} is missing from README.md's "
                "table of bundled sets; add its row (measure it with "
                "`tools/make_examples.py --measure`)"
            )
        row = table[name]
        ex = sf.examples.load(name)
        (img / f"{name}.svg").write_text(set_figure(name), encoding="utf-8")
        lines += [
            f"## `{name}`",
            "",
            f"![{name}: the example drawings, a legal and an illegal blend](gallery/{name}.svg)",
            "",
            f"- **Legal iff:** {row['legal iff']}",
            f"- **Illegal share:** {row['illegal share']}",
            f"- **Drawings:** {len(ex.drawings)}, **points:** {ex.drawings[0].n_points}, "
            f"**rendering:** `{ex.rendering}`",
            f"- {ex.description}",
            "",
            "```python",
            f'ex = sf.examples.load("{name}")',
            "```",
            "",
        ]
    (out / "gallery.md").write_text("\n".join(lines), encoding="utf-8")


def benchmarks_page(out: Path) -> None:
    text = (ROOT / "benchmarks" / "README.md").read_text(encoding="utf-8")
    heading = re.search(r"^## Labelling.*$", text, re.M)
    if heading is None:
        raise SystemExit("make_docs_pages: benchmarks/README.md has no '## Labelling' section for the plot")
    end = text.find("\n\n", heading.end() + 1)  # after the section's first paragraph
    end = len(text) if end < 0 else end
    plot = "\n\n![Agreement against questions asked, per set and strategy (bench_labelling.py)](img/labelling.svg)"
    (out / "benchmarks.md").write_text(text[:end] + plot + text[end:], encoding="utf-8")


def widget_script(path: Path) -> None:
    """The offline renderer of Studio.to_html (js/standalone.js) as a classic script for the
    notebook pages: Chromium refuses module scripts from file:// pages, classic ones load.
    esbuild bundles it (``scripts/build_js.mjs --page``, format iife), as it does the widgets."""
    node = shutil.which("node")
    if node is None:
        raise SystemExit("make_docs_pages: node is needed to bundle the pages' widget script (scripts/bootstrap.sh)")
    proc = subprocess.run(
        [node, str(ROOT / "scripts" / "build_js.mjs"), "--page", str(path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    if proc.returncode != 0:
        raise SystemExit(f"make_docs_pages: bundling js/standalone.js for the pages failed:\n{proc.stderr[-4000:]}")


NBVAL_MARKER = re.compile(r"^# NBVAL_\w+[ \t]*\n?", re.M)


def strip_test_markers(nb) -> None:
    """Drop nbval's marker comments (``# NBVAL_CHECK_OUTPUT``): test plumbing, not for readers."""
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.source = NBVAL_MARKER.sub("", cell.source)


def has_widgets(nb) -> bool:
    return any(WIDGET_VIEW in out.get("data", {}) for cell in nb.cells for out in cell.get("outputs", []))


def notebook_pages(out: Path) -> None:
    import nbformat
    from nbclient import NotebookClient

    dest = out / "notebooks"
    dest.mkdir(parents=True, exist_ok=True)
    names = []
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        if has_widgets(nb):
            start = time.perf_counter()
            NotebookClient(
                nb,
                timeout=CELL_TIMEOUT,
                kernel_name="python3",
                store_widget_state=True,
                resources={"metadata": {"path": str(path.parent)}},
            ).execute()
            print(
                f"make_docs_pages: executed {path.name} for its widget state ({time.perf_counter() - start:.0f} s)",
                flush=True,
            )
        strip_test_markers(nb)
        nbformat.write(nb, dest / path.name)
        names.append(path.stem)
    index = [
        "# Notebooks",
        "",
        "Every notebook of the repository's `notebooks/` folder, with its outputs. The figures are "
        "static SVG; the widgets carry their saved state and run in the page without a kernel: "
        "drag a point of the tug canvas, rotate the 3-D view. Answering, building and sampling "
        "need a running kernel (open the notebook in JupyterLab).",
        "",
        "```{toctree}",
        ":maxdepth: 1",
        "",
        *names,
        "```",
        "",
    ]
    (dest / "index.md").write_text("\n".join(index), encoding="utf-8")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path, help="folder to (re)create with the site's sources")
    args = parser.parse_args(argv)
    out = args.out.resolve()
    if out.exists():
        shutil.rmtree(out)
    shutil.copytree(ROOT / "docs", out)
    widget_script(out / "_static" / "sfw-widgets.js")
    api_pages(out)
    gallery_page(out)
    benchmarks_page(out)
    notebook_pages(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
