#!/usr/bin/env bash
# The whole test suite: unit, property and browser tests, the notebooks (nbval) and the JS
# unit tests (node --test, run from a pytest test). The notebooks run strictly: every stored
# output must come out the same, except what notebooks/nbval-sanitize.cfg masks (memory
# addresses, widget model ids). Extra arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONHASHSEED=0
.venv/bin/python -m pytest tests notebooks --nbval --nbval-sanitize-with notebooks/nbval-sanitize.cfg -p no:cacheprovider "$@"
