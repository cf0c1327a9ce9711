#!/usr/bin/env bash
# The whole test suite: lint, format and type checks (scripts/lint.sh), then unit, property and
# browser tests, the notebooks (nbval) and the JS unit tests (node --test, run from a pytest
# test). The notebooks run strictly: every stored output must come out the same, except what
# notebooks/nbval-sanitize.cfg masks (memory addresses, widget model ids). Extra arguments go
# to pytest. The tests run even when lint fails; the exit status is then non-zero. They run on
# SFW_TEST_WORKERS pytest-xdist workers (default 2; tests/conftest.py groups what must share a
# worker); SFW_TEST_WORKERS=0 runs them in this one process.
set -euo pipefail
cd "$(dirname "$0")/.."
export PYTHONHASHSEED=0
lint=0
bash scripts/lint.sh || lint=$?
status=0
.venv/bin/python -m pytest tests notebooks --nbval --nbval-sanitize-with notebooks/nbval-sanitize.cfg -p no:cacheprovider \
  -n "${SFW_TEST_WORKERS:-2}" --dist loadfile --no-loadscope-reorder "$@" || status=$?
if [ "$lint" -ne 0 ] && [ "$status" -eq 0 ]; then
  echo "scripts/lint.sh failed (see its output above the tests)"
  status=$lint
fi
exit "$status"
