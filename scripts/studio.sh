#!/usr/bin/env bash
# The main job: run the studio notebook (a Studio on the bundled "hands" example) headless,
# write it executed to build/studio.ipynb and build/studio.html (widget state embedded,
# html_export.notebook_to_html) and the studio itself to build/hands-studio.html
# (Studio.to_html); both HTML files open with their widgets offline, no kernel. Then
# serve it in JupyterLab on http://127.0.0.1:${PORT:-8888}/lab/tree/studio.ipynb
# (pass --no-server to stop after the export, --serve-only to skip it; the server's root is
# notebooks/, because JupyterLab roots itself at the folder of the notebook it is given).
# VENV (default .venv) is the virtual environment to run from.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${VENV:-.venv}"
URL="http://127.0.0.1:${PORT:-8888}/lab/tree/studio.ipynb"
mkdir -p build
if [ "${1:-}" != "--serve-only" ]; then
echo "== running notebooks/studio.ipynb"
"$VENV/bin/jupyter" nbconvert --to notebook --execute notebooks/studio.ipynb --output-dir build \
  --ExecutePreprocessor.store_widget_state=True --log-level WARN
# the notebook page with its widgets drawn by the studio's own offline renderer (no CDN)
"$VENV/bin/python" -c 'import sys; from sfwidgets.widgets.html_export import notebook_to_html
notebook_to_html(sys.argv[1], sys.argv[2])' build/studio.ipynb build/studio.html
echo "== wrote build/studio.ipynb, build/studio.html and build/hands-studio.html (the live studio, one offline page)"
fi
if [ "${1:-}" = "--no-server" ] || [ -n "${CI:-}" ]; then exit 0; fi
echo "== serving JupyterLab: open $URL (Ctrl-C to stop)"
exec "$VENV/bin/jupyter" lab --no-browser --allow-root --ip=127.0.0.1 --port="${PORT:-8888}" \
  --IdentityProvider.token= --ServerApp.password= notebooks/studio.ipynb
