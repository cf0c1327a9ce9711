#!/usr/bin/env bash
# Fix what the formatters and safe lint fixes can: ruff check --fix, ruff format, biome check --write.
# What they cannot fix, scripts/lint.sh still reports (then edit by hand). Extra arguments: the
# paths to fix (default: the whole repository).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-.venv/bin/python}
[ -x "$PY" ] || PY=python3
paths=("$@")
[ ${#paths[@]} -gt 0 ] || paths=(.)
"$PY" -m ruff check --no-cache --fix "${paths[@]}" || true
"$PY" -m ruff format --no-cache "${paths[@]}"
node_modules/.bin/biome check --write --no-errors-on-unmatched "${paths[@]}" || true
echo "== formatted; scripts/lint.sh lists what is left to fix by hand"
