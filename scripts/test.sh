#!/usr/bin/env bash
# The whole test suite: unit, property and browser tests, the notebooks (nbval) and the JS
# unit tests (node --test, run from a pytest test). Extra arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONHASHSEED=0
.venv/bin/python -m pytest tests notebooks --nbval-lax -p no:cacheprovider "$@"
