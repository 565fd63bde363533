# pre-commit install   (after pip install -e ".[test]": the hooks run the pinned ruff and mypy
# of the test extra, with the project's dependencies importable, as .ci/run does)
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types: [python]
        files: ^(src|tests|benchmarks|scripts)/
      - id: mypy
        name: mypy (src/mstmm)
        entry: mypy
        language: system
        types: [python]
        files: ^src/
        pass_filenames: false
