# pre-commit install                   (ruff on each commit)
# pre-commit install -t pre-push       (and the quick tests before each push)
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.8.4
    hooks:
      - id: ruff
        args: [--fix]
        files: ^(src|tests|benchmarks)/
  - repo: local
    hooks:
      - id: quick-tests
        name: pytest -m "not slow"
        entry: pytest -q -x -m "not slow"
        language: system
        pass_filenames: false
        stages: [pre-push]
