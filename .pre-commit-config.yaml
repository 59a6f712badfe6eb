# pre-commit install   (then every commit runs these; `pre-commit run -a` runs them on the whole tree)
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.5
    hooks:
      - id: ruff
        args: [--fix]
      - id: ruff-format
  - repo: local
    hooks:
      - id: mypy
        name: mypy
        entry: python -m mypy
        language: system
        pass_filenames: false
        types: [python]
      - id: import-linter
        name: import-linter (layer contracts)
        entry: lint-imports
        language: system
        pass_filenames: false
        types: [python]
