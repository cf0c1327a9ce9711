"""The documentation site (scripts/docs.sh): every page is there, the API covers
``sfwidgets.__all__``, the gallery every example set with the README's measured share, nothing
loads from the network, and the build's own checks (missing docstring, broken reference, widget
output without state) fail a build. The browser check is tests/browser/test_docs_site.py."""

from __future__ import annotations

import html
import inspect
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import sfwidgets as sf

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import make_docs_pages  # noqa: E402

STATE_TAG = re.compile(r'<script type="application/vnd\.jupyter\.widget-state\+json">(.*?)</script>', re.S)
VIEW_TAG = re.compile(r'<script type="application/vnd\.jupyter\.widget-view\+json">(.*?)</script>', re.S)
REMOTE = re.compile(
    r"""<(?:script|link|img|iframe|source|video|audio)\b[^>]*\b(?:src|href)=["']?(?:https?:)?//""", re.I
)


def read(site: Path, page: str) -> str:
    return (site / page).read_text(encoding="utf-8")


@pytest.mark.slow
def test_every_page_is_built(docs_site):
    for page in (
        "index.html",
        "getting-started.html",
        "gallery.html",
        "benchmarks.html",
        "reliability.html",
        "api/index.html",
        "notebooks/index.html",
    ):
        assert (docs_site / page).is_file(), page
    for page, *_ in make_docs_pages.LAYERS:
        assert (docs_site / "api" / f"{page}.html").is_file(), page
    for nb in (ROOT / "notebooks").glob("*.ipynb"):
        text = read(docs_site, f"notebooks/{nb.stem}.html")
        assert "cell_output" in text, f"{nb.name}: no outputs on its page"
        assert "NBVAL_CHECK_OUTPUT" not in text
    start = read(docs_site, "getting-started.html")
    assert "scripts/bootstrap.sh" in start and "scripts/test.sh" in start and "scripts/studio.sh" in start


@pytest.mark.slow
def test_the_api_documents_every_public_name_by_layer(docs_site):
    pages = {p: read(docs_site, f"api/{p}.html") for p, *_ in make_docs_pages.LAYERS}
    for name in sf.__all__:
        obj = getattr(sf, name)
        target = f"module-{obj.__name__}" if inspect.ismodule(obj) else make_docs_pages.canonical(obj)
        page = make_docs_pages.layer_of(name)
        assert f'id="{target}"' in pages[page], f"sf.{name} is not documented on api/{page}.html"
        if inspect.isclass(obj):  # the entry has its docstring, not just a heading
            doc = inspect.getdoc(obj).split("\n")[0][:30]
            assert html.escape(doc, quote=False)[:20] in pages[page].replace("\u2019", "'"), name


def plain(text: str) -> str:
    """Page text without tags, entities or typographic quotes."""
    text = html.unescape(re.sub(r"<[^>]+>", "", text))
    return text.translate({0x201C: '"', 0x201D: '"', 0x2018: "'", 0x2019: "'"})


@pytest.mark.slow
def test_the_gallery_shows_every_example_set_with_the_readme_share(docs_site):
    table = make_docs_pages.readme_example_table((ROOT / "README.md").read_text(encoding="utf-8"))
    sections = read(docs_site, "gallery.html").split("<section ")
    for name in sf.examples.names():
        # the set's own section (figure's must not count figure5's picture), one picture in it
        slug = name.replace("_", "-")  # docutils' section id
        found = [
            (s, m)
            for s in sections
            if s.startswith(f'id="{slug}"')
            for m in re.finditer(r'src="(_images/[^"]+\.svg)"', s)
        ]
        assert len(found) == 1, f"{name}: {len(found)} figures in its gallery section"
        section, image = found[0]
        assert (docs_site / image.group(1)).read_text(encoding="utf-8").startswith("<svg")
        text = plain(section)
        assert f"Illegal share: {table[name]['illegal share']}" in text, name
        rule = plain(table[name]["legal iff"]).replace("`", "")  # the README's code spans render as text
        assert f"Legal iff: {rule}" in text, name


@pytest.mark.slow
def test_benchmarks_and_reliability_pages(docs_site):
    text = read(docs_site, "benchmarks.html")
    assert re.search(r'<img [^>]*src="_images/labelling\d*\.svg"', text)
    assert "Median agreement over seeds" in plain(text)
    assert "Reliability and security" in plain(read(docs_site, "reliability.html"))


@pytest.mark.slow
def test_nothing_loads_from_the_network(docs_site):
    for path in docs_site.rglob("*.html"):
        text = path.read_text(encoding="utf-8")
        hit = REMOTE.search(text)
        assert hit is None, f"{path.relative_to(docs_site)} loads {hit.group(0)!r}"
    for path in docs_site.rglob("*.css"):
        assert not re.search(r"url\(\s*['\"]?(https?:)?//", path.read_text(encoding="utf-8", errors="replace")), path


@pytest.mark.slow
def test_every_widget_output_has_its_saved_state(docs_site):
    pages_with_widgets = 0
    for nb in (ROOT / "notebooks").glob("*.ipynb"):
        text = read(docs_site, f"notebooks/{nb.stem}.html")
        views = [json.loads(html.unescape(v))["model_id"] for v in VIEW_TAG.findall(text)]
        if not views:
            continue
        pages_with_widgets += 1
        (state,) = STATE_TAG.findall(text)
        models = json.loads(state)["state"]
        assert all(v in models for v in views), nb.name
        assert "_static/sfw-widgets.js" in text
    assert pages_with_widgets >= 3  # quickstart, studio, composites, import


# ------------------------------------------------------------------ the build's checks fail
PROBE = '''"""A module for the docs checks."""


class Thing:
    """A documented class."""

    def documented(self):
        """Has a docstring."""

    def other(self):
        {other_doc}
'''


def tiny_site(tmp_path: Path, page: str, other_doc: str = '"""Documented too."""') -> subprocess.CompletedProcess:
    """Build the real docs/ configuration on one page (plus a probe module) with warnings as errors."""
    src = tmp_path / "src"
    src.mkdir()
    for part in ("conf.py", "_ext", "_static"):
        (shutil.copytree if (ROOT / "docs" / part).is_dir() else shutil.copy)(ROOT / "docs" / part, src / part)
    (src / "index.md").write_text("# Probe\n\n```{toctree}\nprobe\n```\n", encoding="utf-8")
    name, body = page
    (src / name).write_text(body, encoding="utf-8")
    (tmp_path / "sfwidgets_docs_probe.py").write_text(PROBE.format(other_doc=other_doc or "pass"), encoding="utf-8")
    env = {"PYTHONPATH": f"{tmp_path}:{ROOT}", "PATH": "/usr/bin:/bin"}
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "sphinx",
            "-b",
            "html",
            "-W",
            "--keep-going",
            "-n",
            "-q",
            "-E",
            str(src),
            str(tmp_path / "out"),
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )


API_PAGE = ("probe.rst", "Probe\n=====\n\n.. autoclass:: sfwidgets_docs_probe.Thing\n   :members:\n")


@pytest.mark.slow
def test_a_documented_probe_builds(tmp_path):
    proc = tiny_site(tmp_path, API_PAGE)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.slow
def test_a_public_method_without_docstring_fails_the_build(tmp_path):
    proc = tiny_site(tmp_path, API_PAGE, other_doc="")
    assert proc.returncode != 0
    assert "sfwidgets_docs_probe.Thing.other has no docstring" in proc.stderr


@pytest.mark.slow
def test_a_broken_reference_fails_the_build(tmp_path):
    proc = tiny_site(tmp_path, ("probe.rst", "Probe\n=====\n\nSee :py:func:`sfwidgets.no_such_function`.\n"))
    assert proc.returncode != 0
    assert "sfwidgets.no_such_function" in proc.stderr


@pytest.mark.slow
def test_a_public_name_spelled_the_short_way_resolves(tmp_path):
    page = (
        "probe.rst",
        "Probe\n=====\n\n.. autoclass:: sfwidgets.geometry.drawing.Drawing\n   :members: to_svg\n\n"
        ".. autofunction:: sfwidgets.geometry.registration.register\n\n"
        "See :py:class:`sfwidgets.Drawing`, :py:meth:`sfwidgets.Drawing.to_svg` and "
        ":py:func:`sfwidgets.register`.\n",
    )
    proc = tiny_site(tmp_path, page)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.slow
def test_a_widget_output_without_saved_state_fails_the_build(tmp_path):
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [
        nbformat.v4.new_markdown_cell("# Probe"),
        nbformat.v4.new_code_cell(
            "w",
            outputs=[
                nbformat.v4.new_output(
                    "display_data",
                    data={
                        "application/vnd.jupyter.widget-view+json": {
                            "version_major": 2,
                            "version_minor": 0,
                            "model_id": "abc123",
                        },
                        "text/plain": "w",
                    },
                )
            ],
        ),
    ]
    proc = tiny_site(tmp_path, ("probe.ipynb", nbformat.writes(nb)))
    assert proc.returncode != 0
    assert "widget outputs have no saved widget state" in proc.stderr


@pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed (bootstrap installs it)")
def test_the_pages_widget_script_is_an_esbuild_classic_script(tmp_path):
    """The notebook pages' renderer is js/standalone.js bundled by esbuild as an IIFE: a classic
    script (node compiles it as a function body), one function (no page globals), that runs
    renderPage once the page has loaded."""
    out = tmp_path / "sfw-widgets.js"
    make_docs_pages.widget_script(out)
    text = out.read_text(encoding="utf-8")
    check = "new Function(require('fs').readFileSync(process.argv[1], 'utf8'))"
    proc = subprocess.run(["node", "-e", check, str(out)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "async function renderPage(" in text and 'addEventListener("DOMContentLoaded"' in text
    assert not re.search(r"^\s*(import|export)\b(?!\s*\()", text, re.M)  # a dynamic import(url) stays
    body = text.split("\n", 1)[1]  # after esbuild's banner line: one function, so no page globals
    assert body.startswith("(() => {") and body.rstrip().endswith("})();"), body[:80]
