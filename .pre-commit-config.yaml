# Local hooks only: they run the tools bootstrap installed (.venv's ruff and mypy, npm's biome),
# at the versions requirements-lock.txt and package-lock.json pin, and download nothing.
#   pip install pre-commit && pre-commit install      # then every commit is checked
#   pre-commit run --all-files                        # what scripts/lint.sh checks, on demand
repos:
  - repo: local
    hooks:
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/python -m ruff format --force-exclude
        language: system
        types_or: [python, pyi]
      - id: ruff
        name: ruff check --fix
        entry: .venv/bin/python -m ruff check --fix --force-exclude
        language: system
        types_or: [python, pyi]
      - id: mypy
        name: mypy (the core, authoring, ops and composite: files from pyproject.toml)
        entry: .venv/bin/python -m mypy
        language: system
        pass_filenames: false
        files: ^sfwidgets/(geometry/|complex\.py|checks\.py|fileio\.py)
      - id: biome
        name: biome check --write (js/)
        entry: node_modules/.bin/biome check --write --no-errors-on-unmatched --files-ignore-unknown=true
        language: system
        types_or: [javascript, css]
