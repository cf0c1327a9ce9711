#!/usr/bin/env bash
# Build the documentation site into build/site (open build/site/index.html; no server, no
# network needed). tools/make_docs_pages.py assembles the sources in build/docs-src (docs/, the
# notebooks, the generated API, gallery and benchmarks pages; it executes the notebooks that
# have widgets, to store their widget state), then Sphinx builds them with warnings as errors:
# a broken cross-reference or a public name without a docstring fails the build.
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONHASHSEED=0
PY=${PY:-.venv/bin/python}
rm -rf build/site
"$PY" tools/make_docs_pages.py build/docs-src
"$PY" -m sphinx -b html -W --keep-going -n -q -E build/docs-src build/site -d build/docs-doctrees "$@"
echo "== wrote build/site/index.html"
