# The pipeline: one stage per paper step. Each stage reads only artifacts and its own params
# sections and writes only its own outs (see DESIGN.md). Run with the project venv active.
stages:
  formulas:
    cmd: python pipeline/formulas.py
    deps:
      - pipeline/formulas.py
      - pipeline/_common.py
      - src/lvla/stl
      - src/lvla/seeds.py
      - src/lvla/artifacts.py
    params:
      - seed
      - stl
      - formulas
    outs:
      - artifacts/formulas/bank.parquet
