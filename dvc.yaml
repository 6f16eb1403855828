# The pipeline: one stage per paper step. Each stage reads only artifacts and its own params
# sections and writes only its own outs (see DESIGN.md). Run with the project venv active.
# `orchestration` and `tracking` are in no stage's params: they change no result.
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

  scenes:
    cmd: python pipeline/scenes.py
    deps:
      - pipeline/scenes.py
      - pipeline/_common.py
      - src/lvla/scenes
      - src/lvla/sim/model.py
      - src/lvla/seeds.py
      - src/lvla/artifacts.py
    params:
      - seed
      - scenes
    outs:
      - artifacts/scenes/envs.parquet
      - artifacts/scenes/tasks.parquet
      - artifacts/scenes/mjcf

  crate:
    cmd: python pipeline/crate.py
    deps:
      - pipeline/crate.py
      - pipeline/_common.py
      - artifacts/scenes/envs.parquet
      - artifacts/scenes/tasks.parquet
      - src/lvla/crate
      - src/lvla/scenes/model.py
      - src/lvla/scenes/tables.py
      - src/lvla/seeds.py
      - src/lvla/artifacts.py
    params:
      - seed
      - rate_hz
      - crate
    outs:
      - artifacts/crate/trajectories.parquet
      - artifacts/crate/summary.json

  monitor:
    cmd: python pipeline/monitor.py
    deps:
      - pipeline/monitor.py
      - pipeline/_common.py
      - artifacts/crate/trajectories.parquet
      - artifacts/formulas/bank.parquet
      - src/lvla/monitor.py
      - src/lvla/stl
      - src/lvla/crate/tables.py
      - src/lvla/artifacts.py
    params:
      - seed
      - stl
      - monitor
    outs:
      - artifacts/monitor/robustness.parquet

  render:
    cmd: python pipeline/render.py
    deps:
      - pipeline/render.py
      - pipeline/_common.py
      - artifacts/crate/trajectories.parquet
      - artifacts/scenes/mjcf
      - src/lvla/sim
      - src/lvla/crate/tables.py
      - src/lvla/artifacts.py
    params:
      - render
      - sim.heading_smoothing
    outs:
      - artifacts/render

  curate:
    cmd: python pipeline/curate.py
    deps:
      - pipeline/curate.py
      - pipeline/_common.py
      - artifacts/crate/trajectories.parquet
      - artifacts/scenes/envs.parquet
      - artifacts/monitor/robustness.parquet
      - artifacts/formulas/bank.parquet
      - src/lvla/curate
      - src/lvla/seeds.py
      - src/lvla/artifacts.py
    params:
      - seed
      - curate
    outs:
      - artifacts/curate/groups.parquet
      - artifacts/curate/demos.parquet
      - artifacts/curate/pairs.parquet
      - artifacts/curate/pretrain.parquet
      - artifacts/curate/eval_entries.parquet
      - artifacts/curate/stats.json

  pretrain_encoder:
    cmd: python pipeline/pretrain_encoder.py
    deps:
      - pipeline/pretrain_encoder.py
      - pipeline/_common.py
      - artifacts/curate/pretrain.parquet
      - artifacts/formulas/bank.parquet
      - artifacts/crate/trajectories.parquet
      - src/lvla/models/stl_encoder.py
      - src/lvla/models/trajectory_encoder.py
      - src/lvla/train/pretrain.py
      - src/lvla/stl
      - src/lvla/monitor.py
      - src/lvla/artifacts.py
    params:
      - seed
      - stl
      - encoder
      - monitor.episode_steps
    outs:
      - artifacts/models/stl_encoder.pt
    metrics:
      - reports/metrics/pretrain_encoder.json:
          cache: false

  train:
    foreach: ${train.methods}
    do:
      cmd: python pipeline/train.py ${key}
      deps:
        - pipeline/train.py
        - pipeline/_common.py
        - artifacts/render
        - artifacts/crate/trajectories.parquet
        - artifacts/scenes/tasks.parquet
        - artifacts/formulas/bank.parquet
        - artifacts/curate/demos.parquet
        - artifacts/curate/pairs.parquet
        - ${item.init_artifact}
        - ${item.encoder_artifact}
        - src/lvla/models
        - src/lvla/train
        - src/lvla/stl
      params:
        - seed
        - stl
        - policy
        - encoder
        - render.resolution
        - monitor.episode_steps
        - train.common
        - train.methods.${key}
      outs:
        - artifacts/models/${key}.pt
      metrics:
        - reports/metrics/train/${key}.json:
            cache: false

  eval:
    foreach: ${train.methods}
    do:
      cmd: python pipeline/eval.py ${key}
      deps:
        - pipeline/eval.py
        - pipeline/_common.py
        - artifacts/models/${key}.pt
        - artifacts/curate/eval_entries.parquet
        - artifacts/scenes/envs.parquet
        - artifacts/scenes/tasks.parquet
        - artifacts/scenes/mjcf
        - artifacts/formulas/bank.parquet
        - src/lvla/evaluate
        - src/lvla/sim
        - src/lvla/models
        - src/lvla/stl
      params:
        - seed
        - rate_hz
        - sim
        - stl
        - render.resolution
        - monitor.episode_steps
        - eval
      outs:
        - artifacts/eval/${key}/rollouts.parquet
      metrics:
        - reports/metrics/${key}.json:
            cache: false

  report:                    # outputs are small and kept in git (cache: false) so they can be read on the forge
    cmd: python pipeline/report.py
    deps:
      - pipeline/report.py
      - pipeline/_common.py
      - paper/results.json
      - artifacts/eval         # every eval@<method> rollouts file
      - reports/metrics        # every eval@<method> summary (and the train/pretrain metrics)
      - artifacts/curate/eval_entries.parquet
      - artifacts/curate/stats.json
      - artifacts/crate/trajectories.parquet
      - artifacts/formulas/bank.parquet
      - artifacts/scenes/envs.parquet
      - artifacts/scenes/tasks.parquet
      - src/lvla/report
      - src/lvla/evaluate/metrics.py
    params:
      - seed
      - eval
      - report
      - train.methods
    outs:
      - reports/tables:
          cache: false
      - reports/figures:
          cache: false
      - reports/README.md:
          cache: false
    metrics:
      - reports/paired_comparisons.json:
          cache: false
