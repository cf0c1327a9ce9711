#!/usr/bin/env bash
# Set up everything sfwidgets needs on a fresh Debian machine: Chromium (for the browser
# tests), node and npm with the JS tools of package-lock.json (esbuild, biome) and the widgets'
# JS bundle built by esbuild (sfwidgets/static), a virtual environment in .venv with the package
# (editable) and its test, fonts and docs extras, pinned by requirements-lock.txt (ruff and mypy
# among them). Safe to run again: it skips what is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v chromium >/dev/null 2>&1; then
  echo "== installing Debian's chromium (browser tests)"
  if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium >/dev/null
fi
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "== installing Debian's nodejs and npm (JS build, lint and unit tests)"
  if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq nodejs npm >/dev/null
fi
# the JS tools, exactly as package-lock.json pins them (from the npm registry only)
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  echo "== installing the JS tools (npm ci: esbuild, biome)"
  npm ci --no-audit --no-fund --loglevel=error
fi
echo "== bundling js/ into sfwidgets/static (esbuild)"
node scripts/build_js.mjs

PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "== creating .venv"
  "$PY" -m venv .venv
fi
stamp=.venv/.sfwidgets-installed
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ] || [ requirements-lock.txt -nt "$stamp" ]; then
  echo "== installing sfwidgets and its test, fonts and docs extras into .venv"
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -c requirements-lock.txt -e ".[test,fonts,docs]"
  touch "$stamp"
fi
echo "== ready: $(.venv/bin/python -c 'import sfwidgets; print("sfwidgets", sfwidgets.__version__)')"
