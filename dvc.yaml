# The pipeline: one stage per paper step. Each stage reads only artifacts and its own params
# sections and writes only its own outs (see DESIGN.md). Run with the project venv active.
# `orchestration` and `tracking` are in no stage's params: they change no result.
stages:
  formulas:
    cmd: python pipeline/formulas.py
    deps:
      - pipeline/_common.py
      - pipeline/formulas.py
      - src/lvla/artifacts.py
      - src/lvla/errors.py
      - src/lvla/seeds.py
      - src/lvla/stl/bank.py
      - src/lvla/stl/parser.py
      - src/lvla/stl/syntax.py
      - src/lvla/stl/tables.py
      - src/lvla/stl/templates.py
    params:
      - seed
      - stl
      - formulas
    outs:
      - artifacts/formulas/bank.parquet

  scenes:
    cmd: python pipeline/scenes.py
    deps:
      - pipeline/_common.py
      - pipeline/scenes.py
      - src/lvla/artifacts.py
      - src/lvla/errors.py
      - src/lvla/scenes/mjcf.py
      - src/lvla/scenes/model.py
      - src/lvla/scenes/solvability.py
      - src/lvla/scenes/tables.py
      - src/lvla/scenes/tasks.py
      - src/lvla/scenes/warehouse.py
      - src/lvla/seeds.py
      - src/lvla/sim/model.py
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
      - pipeline/_common.py
      - pipeline/crate.py
      - src/lvla/artifacts.py
      - src/lvla/crate/admissible.py
      - src/lvla/crate/bezier.py
      - src/lvla/crate/corridor.py
      - src/lvla/crate/generate.py
      - src/lvla/crate/geometry.py
      - src/lvla/crate/model.py
      - src/lvla/crate/plan.py
      - src/lvla/crate/qp.py
      - src/lvla/crate/quiet.py
      - src/lvla/crate/roadmap.py
      - src/lvla/crate/tables.py
      - src/lvla/crate/timing.py
      - src/lvla/errors.py
      - src/lvla/scenes/model.py
      - src/lvla/scenes/tables.py
      - src/lvla/seeds.py
      - artifacts/scenes/envs.parquet
      - artifacts/scenes/tasks.parquet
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
      - pipeline/_common.py
      - pipeline/monitor.py
      - src/lvla/artifacts.py
      - src/lvla/crate/model.py
      - src/lvla/crate/tables.py
      - src/lvla/errors.py
      - src/lvla/monitor/check.py
      - src/lvla/monitor/episodes.py
      - src/lvla/monitor/tables.py
      - src/lvla/seeds.py
      - src/lvla/stl/backends.py
      - src/lvla/stl/parser.py
      - src/lvla/stl/robustness.py
      - src/lvla/stl/rtamt_backend.py
      - src/lvla/stl/syntax.py
      - src/lvla/stl/tables.py
      - artifacts/crate/trajectories.parquet
      - artifacts/formulas/bank.parquet
    params:
      - seed
      - stl
      - monitor
    outs:
      - artifacts/monitor/robustness.parquet

  render:
    cmd: python pipeline/render.py
    deps:
      - pipeline/_common.py
      - pipeline/render.py
      - src/lvla/artifacts.py
      - src/lvla/crate/model.py
      - src/lvla/crate/tables.py
      - src/lvla/errors.py
      - src/lvla/scenes/mjcf.py
      - src/lvla/scenes/model.py
      - src/lvla/sim/frames.py
      - src/lvla/sim/model.py
      - src/lvla/sim/render.py
      - src/lvla/sim/tables.py
      - artifacts/crate/trajectories.parquet
      - artifacts/scenes/mjcf
    params:
      - render
      - sim.heading_smoothing
    outs:
      - artifacts/render

  curate:
    cmd: python pipeline/curate.py
    deps:
      - pipeline/_common.py
      - pipeline/curate.py
      - src/lvla/artifacts.py
      - src/lvla/crate/model.py
      - src/lvla/crate/tables.py
      - src/lvla/curate/construct.py
      - src/lvla/curate/datasets.py
      - src/lvla/curate/entries.py
      - src/lvla/curate/groups.py
      - src/lvla/curate/rules.py
      - src/lvla/curate/tables.py
      - src/lvla/errors.py
      - src/lvla/monitor/tables.py
      - src/lvla/scenes/model.py
      - src/lvla/scenes/tables.py
      - src/lvla/seeds.py
      - src/lvla/stl/tables.py
      - artifacts/crate/trajectories.parquet
      - artifacts/scenes/envs.parquet
      - artifacts/monitor/robustness.parquet
      - artifacts/formulas/bank.parquet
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
      - pipeline/_common.py
      - pipeline/pretrain_encoder.py
      - src/lvla/artifacts.py
      - src/lvla/crate/model.py
      - src/lvla/crate/tables.py
      - src/lvla/curate/tables.py
      - src/lvla/errors.py
      - src/lvla/models/encoder_checkpoint.py
      - src/lvla/models/stl_encoder.py
      - src/lvla/models/trajectory_encoder.py
      - src/lvla/monitor/episodes.py
      - src/lvla/seeds.py
      - src/lvla/stl/graph.py
      - src/lvla/stl/parser.py
      - src/lvla/stl/syntax.py
      - src/lvla/stl/tables.py
      - src/lvla/train/huber.py
      - src/lvla/train/pretrain.py
      - artifacts/curate/pretrain.parquet
      - artifacts/formulas/bank.parquet
      - artifacts/crate/trajectories.parquet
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
        - pipeline/_common.py
        - pipeline/train.py
        - src/lvla/artifacts.py
        - src/lvla/crate/model.py
        - src/lvla/crate/tables.py
        - src/lvla/curate/tables.py
        - src/lvla/errors.py
        - src/lvla/mappings.py
        - src/lvla/models/checkpoint.py
        - src/lvla/models/encoder_checkpoint.py
        - src/lvla/models/flow.py
        - src/lvla/models/layers.py
        - src/lvla/models/policy.py
        - src/lvla/models/processor.py
        - src/lvla/models/stl_encoder.py
        - src/lvla/models/tokenizer.py
        - src/lvla/models/vision.py
        - src/lvla/scenes/model.py
        - src/lvla/scenes/tables.py
        - src/lvla/seeds.py
        - src/lvla/sim/tables.py
        - src/lvla/stl/graph.py
        - src/lvla/stl/parser.py
        - src/lvla/stl/robustness.py
        - src/lvla/stl/smooth.py
        - src/lvla/stl/syntax.py
        - src/lvla/stl/tables.py
        - src/lvla/train/data.py
        - src/lvla/train/huber.py
        - src/lvla/train/loop.py
        - src/lvla/train/losses.py
        - src/lvla/train/methods.py
        - src/lvla/train/objectives.py
        - artifacts/render
        - artifacts/crate/trajectories.parquet
        - artifacts/scenes/tasks.parquet
        - artifacts/formulas/bank.parquet
        - artifacts/curate/demos.parquet
        - artifacts/curate/pairs.parquet
        - ${item.init_artifact}
        - ${item.encoder_artifact}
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
        - pipeline/_common.py
        - pipeline/eval.py
        - src/lvla/artifacts.py
        - src/lvla/curate/tables.py
        - src/lvla/errors.py
        - src/lvla/evaluate/jobs.py
        - src/lvla/evaluate/metrics.py
        - src/lvla/evaluate/rollout.py
        - src/lvla/evaluate/tables.py
        - src/lvla/mappings.py
        - src/lvla/models/checkpoint.py
        - src/lvla/models/flow.py
        - src/lvla/models/layers.py
        - src/lvla/models/policy.py
        - src/lvla/models/processor.py
        - src/lvla/models/stl_encoder.py
        - src/lvla/models/tokenizer.py
        - src/lvla/models/vision.py
        - src/lvla/scenes/mjcf.py
        - src/lvla/scenes/model.py
        - src/lvla/scenes/tables.py
        - src/lvla/seeds.py
        - src/lvla/sim/model.py
        - src/lvla/sim/render.py
        - src/lvla/sim/simulator.py
        - src/lvla/stl/graph.py
        - src/lvla/stl/parser.py
        - src/lvla/stl/robustness.py
        - src/lvla/stl/syntax.py
        - src/lvla/stl/tables.py
        - artifacts/models/${key}.pt
        - artifacts/curate/eval_entries.parquet
        - artifacts/scenes/envs.parquet
        - artifacts/scenes/tasks.parquet
        - artifacts/scenes/mjcf
        - artifacts/formulas/bank.parquet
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
      - pipeline/_common.py
      - pipeline/report.py
      - src/lvla/artifacts.py
      - src/lvla/crate/model.py
      - src/lvla/crate/tables.py
      - src/lvla/curate/tables.py
      - src/lvla/errors.py
      - src/lvla/evaluate/metrics.py
      - src/lvla/evaluate/tables.py
      - src/lvla/report/figures.py
      - src/lvla/report/readme.py
      - src/lvla/report/summary.py
      - src/lvla/report/tables.py
      - src/lvla/report/tasks_figure.py
      - src/lvla/scenes/mjcf.py
      - src/lvla/scenes/model.py
      - src/lvla/scenes/tables.py
      - src/lvla/seeds.py
      - src/lvla/sim/model.py
      - src/lvla/sim/render.py
      - src/lvla/stl/tables.py
      - paper/results.json
      - artifacts/eval         # every eval@<method> rollouts file
      - reports/metrics        # every eval@<method> summary (and the train/pretrain metrics)
      - artifacts/curate/eval_entries.parquet
      - artifacts/curate/stats.json
      - artifacts/crate/trajectories.parquet
      - artifacts/formulas/bank.parquet
      - artifacts/scenes/envs.parquet
      - artifacts/scenes/tasks.parquet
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
