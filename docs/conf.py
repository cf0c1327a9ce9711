"""Sphinx configuration of the sfwidgets documentation site.

Built by ``bash scripts/docs.sh`` from the sources that ``tools/make_docs_pages.py`` assembles in
``build/docs-src`` (this folder, the notebooks, the generated API, gallery and benchmarks pages)
into ``build/site``. Warnings are errors there (``-W -n``): a broken cross-reference, a public
name without a docstring (``_ext/sfw_docs.py``) or a widget page without widget state fails the
build. Nothing on a page loads from the network: the theme, MathJax (sphinx-mathjax-offline) and
the widget renderer (``js/standalone.js``, the one ``Studio.to_html`` uses) are local files.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "_ext"))

project = "sfwidgets"
author = "the sfwidgets authors"
copyright = "the sfwidgets authors, MIT licence"
release = version = "0.1.0"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",
    "sfw_docs",
]
exclude_patterns = ["_build", "_ext", "**.ipynb_checkpoints"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}

# Every reference must resolve. References into other projects cannot be checked offline (no
# intersphinx inventories), so only they are let through; every sfwidgets one must resolve.
nitpicky = True
nitpick_ignore_regex = [
    (
        r"py:.*",
        r"(numpy|np|scipy|shapely|networkx|nx|traitlets|ipywidgets|anywidget|plotly|pathlib|os|typing"
        r"|t|collections|fontTools|svgelements|dataclasses|enum|abc|concurrent)(\..*)?",
    ),
    (
        r"py:.*",
        r"(int|float|str|bool|bytes|dict|list|tuple|set|frozenset|object|type|callable|Callable|None"
        r"|Exception|ValueError|TypeError|KeyError|OSError|RuntimeError|Warning|UserWarning"
        r"|Sequence|Iterable|Iterator|Mapping|Any|Optional|Union|Literal|Path|PathLike|ndarray"
        r"|ArrayLike|NDArray|array_like|array|sequence|iterable|optional)",
    ),
]

autodoc_inherit_docstrings = False  # a member documents itself (sfw_docs checks it has a docstring)
autodoc_member_order = "bysource"
add_module_names = False  # "Family(...)", the page says where it lives
autodoc_typehints = "signature"
autodoc_default_options = {"exclude-members": "__init__, __new__"}
autoclass_content = "both"

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3
nb_execution_mode = "off"  # tools/make_docs_pages.py has run what needs running
nb_ipywidgets_js = {"sfw-widgets.js": {}}  # the offline renderer, never a CDN
nb_merge_streams = True

html_theme = "pydata_sphinx_theme"
html_title = "sfwidgets"
html_static_path = ["_static"]
html_css_files = ["sfw-docs.css"]
html_last_updated_fmt = None
html_copy_source = False
# no left column where it would be empty, nor on the notebooks (the widgets need the width; the
# notebooks index lists them all)
html_sidebars = {page: [] for page in ("notebooks/*", "getting-started", "gallery", "benchmarks", "reliability")}
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": {"notebooks/*": []},  # the widgets need the width
    "footer_start": ["copyright"],
    "footer_end": [],
}
