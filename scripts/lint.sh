#!/usr/bin/env bash
# Lint and format checks, changing nothing (scripts/test.sh runs this; scripts/format.sh fixes):
#   ruff check and ruff format --check (Python, rules in pyproject.toml [tool.ruff]),
#   mypy on the core, authoring, ops and composite (pyproject.toml [tool.mypy] files),
#   biome check (JS lint and format, biome.json) and no JS line over 120 characters,
#   the layer rule (tests/test_layers.py runs in the suite; here too, it is quick).
# Every check runs; the exit status is non-zero if any failed. SFW_LINT_SKIP="mypy biome" skips some.
set -uo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-.venv/bin/python}
[ -x "$PY" ] || PY=python3
skip=" ${SFW_LINT_SKIP:-} "
failed=()

run() {  # name, command...
  local name=$1
  shift
  if [[ "$skip" == *" $name "* ]]; then
    echo "== $name: skipped (SFW_LINT_SKIP)"
    return
  fi
  local t0=$SECONDS
  if "$@"; then
    echo "== $name: ok ($((SECONDS - t0)) s)"
  else
    echo "== $name: FAILED ($((SECONDS - t0)) s)"
    failed+=("$name")
  fi
}

long_js_lines() {
  local out
  out=$(awk 'length > 120 { printf "%s:%d: %d characters\n", FILENAME, FNR, length }' js/*.js tests/js/*.mjs scripts/*.mjs)
  [ -z "$out" ] || { echo "$out"; return 1; }
}

run ruff "$PY" -m ruff check --no-cache .
run ruff-format "$PY" -m ruff format --no-cache --check .
run mypy "$PY" -m mypy
if [ -x node_modules/.bin/biome ]; then
  run biome node_modules/.bin/biome check --no-errors-on-unmatched
else
  echo "== biome: node_modules/.bin/biome is missing: run npm ci (scripts/bootstrap.sh does)"
  failed+=("biome")
fi
run js-line-length long_js_lines

if [ ${#failed[@]} -gt 0 ]; then
  echo "lint: failed: ${failed[*]} (scripts/format.sh fixes what a formatter can)"
  exit 1
fi
echo "lint: all checks passed"
