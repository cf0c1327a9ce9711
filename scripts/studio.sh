#!/usr/bin/env bash
# The main job: run the studio notebook (a Studio on the bundled "hands" example) headless,
# write it executed to build/studio.ipynb and build/studio.html (widget state embedded) and the
# studio itself to build/hands-studio.html (Studio.to_html: opens offline, no kernel), then
# serve it in JupyterLab on http://127.0.0.1:${PORT:-8888}/lab/tree/notebooks/studio.ipynb
# (pass --no-server to stop after the export).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
echo "== running notebooks/studio.ipynb"
.venv/bin/jupyter nbconvert --to notebook --execute notebooks/studio.ipynb --output-dir build \
  --ExecutePreprocessor.store_widget_state=True --log-level WARN
.venv/bin/jupyter nbconvert --to html build/studio.ipynb --output-dir build --log-level WARN
echo "== wrote build/studio.ipynb, build/studio.html and build/hands-studio.html (the live studio, one offline page)"
if [ "${1:-}" = "--no-server" ] || [ -n "${CI:-}" ]; then exit 0; fi
echo "== serving JupyterLab: open http://127.0.0.1:${PORT:-8888}/lab/tree/notebooks/studio.ipynb (Ctrl-C to stop)"
exec .venv/bin/jupyter lab --no-browser --allow-root --ip=127.0.0.1 --port="${PORT:-8888}" \
  --IdentityProvider.token= --ServerApp.password= notebooks/studio.ipynb
