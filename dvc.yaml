# The pipeline: one stage per paper step (docs/architecture.md). Run with the project venv active.
# `art` is the one home of every artifact path: each stage's cmd passes the paths it reads and writes, and
# the same names are its deps and outs. Code deps are each script's import closure (tests/test_stage_deps.py);
# params are exactly what the stage reads, and the MLflow run records exactly these (pipeline/_common.py).
# `orchestration` and `tracking` are in no stage's params: they change no result.
vars:
  - art:
      bank: artifacts/formulas/bank.parquet
      envs: artifacts/scenes/envs.parquet
      tasks: artifacts/scenes/tasks.parquet
      mjcf: artifacts/scenes/mjcf
      trajectories: artifacts/crate/trajectories.parquet
      crate_summary: artifacts/crate/summary.json
      robustness: artifacts/monitor/robustness.parquet
      frames: artifacts/render
      groups: artifacts/curate/groups.parquet
      demos: artifacts/curate/demos.parquet
      pairs: artifacts/curate/pairs.parquet
      pretrain: artifacts/curate/pretrain.parquet
      entries: artifacts/curate/eval_entries.parquet
      curate_stats: artifacts/curate/stats.json
      encoder: artifacts/models/stl_encoder.pt
      encoder_metrics: reports/metrics/pretrain_encoder.json
      models: artifacts/models
      snapshots: artifacts/snapshots
      train_metrics: reports/metrics/train
      train_plots: reports/plots/train
      train_state: artifacts/train_state
      eval: artifacts/eval
      eval_metrics: reports/metrics
      paper: paper/results.json
      tables: reports/tables
      figures: reports/figures
      report_readme: reports/README.md
      paired: reports/paired_comparisons.json
      rates: reports/plots/rates.csv

stages:
  formulas:
    cmd: python pipeline/formulas.py --bank ${art.bank}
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
      - ${art.bank}

  scenes:
    cmd: python pipeline/scenes.py --envs ${art.envs} --tasks ${art.tasks} --mjcf ${art.mjcf}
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
      - ${art.envs}
      - ${art.tasks}
      - ${art.mjcf}

  crate:
    cmd: >-
      python pipeline/crate.py --envs ${art.envs} --tasks ${art.tasks}
      --trajectories ${art.trajectories} --summary ${art.crate_summary}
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
      - src/lvla/crate/roadmap.py
      - src/lvla/crate/tables.py
      - src/lvla/crate/timing.py
      - src/lvla/errors.py
      - src/lvla/scenes/model.py
      - src/lvla/scenes/tables.py
      - src/lvla/seeds.py
      - ${art.envs}
      - ${art.tasks}
    params:
      - seed
      - rate_hz
      - crate
    outs:
      - ${art.trajectories}
      - ${art.crate_summary}

  monitor:
    cmd: python pipeline/monitor.py --trajectories ${art.trajectories} --bank ${art.bank} --robustness ${art.robustness}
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
      - ${art.trajectories}
      - ${art.bank}
    params:
      - seed
      - stl
      - monitor
    outs:
      - ${art.robustness}

  render:
    cmd: python pipeline/render.py --trajectories ${art.trajectories} --mjcf ${art.mjcf} --frames ${art.frames}
    deps:
      - pipeline/_common.py
      - pipeline/render.py
      - src/lvla/artifacts.py
      - src/lvla/crate/model.py
      - src/lvla/crate/tables.py
      - src/lvla/errors.py
      - src/lvla/scenes/mjcf.py
      - src/lvla/scenes/model.py
      - src/lvla/sim/episode.py
      - src/lvla/sim/frames.py
      - src/lvla/sim/model.py
      - src/lvla/sim/render.py
      - src/lvla/sim/tables.py
      - ${art.trajectories}
      - ${art.mjcf}
    params:
      - rate_hz
      - render
      - sim.heading_smoothing
      - monitor.episode_steps
    outs:
      - ${art.frames}

  curate:
    cmd: >-
      python pipeline/curate.py --trajectories ${art.trajectories} --envs ${art.envs}
      --robustness ${art.robustness} --bank ${art.bank} --groups ${art.groups} --demos ${art.demos}
      --pairs ${art.pairs} --pretrain ${art.pretrain} --entries ${art.entries} --stats ${art.curate_stats}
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
      - ${art.trajectories}
      - ${art.envs}
      - ${art.robustness}
      - ${art.bank}
    params:
      - seed
      - curate
    outs:
      - ${art.groups}
      - ${art.demos}
      - ${art.pairs}
      - ${art.pretrain}
      - ${art.entries}
      - ${art.curate_stats}

  pretrain_encoder:
    cmd: >-
      python pipeline/pretrain_encoder.py --pretrain ${art.pretrain} --bank ${art.bank}
      --trajectories ${art.trajectories} --encoder ${art.encoder} --metrics ${art.encoder_metrics}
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
      - src/lvla/train/pretrain_data.py
      - ${art.pretrain}
      - ${art.bank}
      - ${art.trajectories}
    params:
      - seed
      - stl
      - encoder
      - monitor.episode_steps
    outs:
      - ${art.encoder}
    metrics:
      - ${art.encoder_metrics}:
          cache: false

  train:
    foreach: ${train.methods}
    do:
      cmd: >-
        python pipeline/train.py ${key} --frames ${art.frames} --trajectories ${art.trajectories}
        --envs ${art.envs} --tasks ${art.tasks} --bank ${art.bank} --data ${item.data_artifact}
        --init ${item.init_artifact} --stl-encoder ${item.encoder_artifact} --encoder ${art.encoder}
        --checkpoint ${art.models}/${key}.pt --snapshots ${art.snapshots}/${key}
        --metrics ${art.train_metrics}/${key}.json --history ${art.train_plots}/${key}.csv
        --state ${art.train_state}/${key}.pt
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
        - src/lvla/models/scene.py
        - src/lvla/models/stl_encoder.py
        - src/lvla/models/tokenizer.py
        - src/lvla/models/vision.py
        - src/lvla/scenes/model.py
        - src/lvla/scenes/tables.py
        - src/lvla/seeds.py
        - src/lvla/sim/episode.py
        - src/lvla/sim/tables.py
        - src/lvla/stl/graph.py
        - src/lvla/stl/parser.py
        - src/lvla/stl/robustness.py
        - src/lvla/stl/smooth.py
        - src/lvla/stl/syntax.py
        - src/lvla/stl/tables.py
        - src/lvla/train/data.py
        - src/lvla/train/ema.py
        - src/lvla/train/history.py
        - src/lvla/train/huber.py
        - src/lvla/train/loop.py
        - src/lvla/train/losses.py
        - src/lvla/train/methods.py
        - src/lvla/train/objectives.py
        - src/lvla/train/settings.py
        - ${art.frames}
        - ${art.trajectories}
        - ${art.envs}
        - ${art.tasks}
        - ${art.bank}
        - ${item.data_artifact}
        - ${item.init_artifact}
        - ${item.encoder_artifact}
      params:
        - seed
        - stl
        - policy
        - encoder.architecture
        - render.resolution
        - monitor.episode_steps
        - train.common
        - train.objectives.${item.objective}
        - train.methods.${key}
      outs:
        - ${art.models}/${key}.pt
        - ${art.snapshots}/${key}
      metrics:
        - ${art.train_metrics}/${key}.json:
            cache: false
      plots:
        - ${art.train_plots}/${key}.csv:  # the loss per logged step: `dvc plots show`, `dvc plots diff`
            x: step
            y: loss
            cache: false

  eval:
    foreach: ${train.methods}
    do:
      cmd: >-
        python pipeline/eval.py ${key} --checkpoint ${art.models}/${key}.pt --entries ${art.entries}
        --envs ${art.envs} --tasks ${art.tasks} --mjcf ${art.mjcf} --bank ${art.bank}
        --rollouts ${art.eval}/${key}/rollouts.parquet --swapped ${art.eval}/${key}/swapped.parquet
        --summary ${art.eval_metrics}/${key}.json
      deps:
        - pipeline/_common.py
        - pipeline/eval.py
        - src/lvla/artifacts.py
        - src/lvla/curate/tables.py
        - src/lvla/errors.py
        - src/lvla/evaluate/counterfactual.py
        - src/lvla/evaluate/entries.py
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
        - src/lvla/models/scene.py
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
        - ${art.models}/${key}.pt
        - ${art.entries}
        - ${art.envs}
        - ${art.tasks}
        - ${art.mjcf}
        - ${art.bank}
      params:
        - seed
        - rate_hz
        - sim
        - stl
        - render.resolution
        - monitor.episode_steps
        - eval
      outs:
        - ${art.eval}/${key}/rollouts.parquet
        - ${art.eval}/${key}/swapped.parquet
      metrics:
        - ${art.eval_metrics}/${key}.json:
            cache: false

  report:                    # outputs are small and kept in git (cache: false) so they can be read on the forge
    cmd: >-
      python pipeline/report.py --paper ${art.paper} --eval ${art.eval} --entries ${art.entries}
      --stats ${art.curate_stats} --trajectories ${art.trajectories} --bank ${art.bank} --envs ${art.envs}
      --tasks ${art.tasks} --tables ${art.tables} --figures ${art.figures} --readme ${art.report_readme}
      --paired ${art.paired} --rates ${art.rates}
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
      - src/lvla/report/conditioning.py
      - src/lvla/report/figures.py
      - src/lvla/report/flight.py
      - src/lvla/report/plotting.py
      - src/lvla/report/rates.py
      - src/lvla/report/readme.py
      - src/lvla/report/summary.py
      - src/lvla/report/tables.py
      - src/lvla/report/targets.py
      - src/lvla/report/tasks_figure.py
      - src/lvla/scenes/mjcf.py
      - src/lvla/scenes/model.py
      - src/lvla/scenes/tables.py
      - src/lvla/seeds.py
      - src/lvla/sim/model.py
      - src/lvla/sim/render.py
      - src/lvla/stl/tables.py
      - ${art.paper}
      - ${art.eval}          # every eval@<method>'s rollouts (the report recomputes their summaries)
      - ${art.entries}
      - ${art.curate_stats}
      - ${art.trajectories}
      - ${art.bank}
      - ${art.envs}
      - ${art.tasks}
    params:
      - seed
      - eval.bootstrap_resamples
      - eval.confidence
      - report
      - train.methods
    outs:
      - ${art.tables}:
          cache: false
      - ${art.figures}:
          cache: false
      - ${art.report_readme}:
          cache: false
    metrics:
      - ${art.paired}:
          cache: false
      - ${art.rates}:               # every method's rates per split: the top-level plots below draw it
          cache: false

# `dvc plots show` / `dvc plots diff`: every method's rates per split (the report stage's reports/plots/rates.csv,
# template .dvc/plots/rates_by_split.json) and, from the train stages, each method's loss per logged step.
plots:
  - STL Sat (%) per method and split:
      template: rates_by_split
      x: stl_sat
      x_label: STL Sat (%)
      y:
        reports/plots/rates.csv: method
  - NL task (%) per method and split:
      template: rates_by_split
      x: nl_task
      x_label: NL task (%)
      y:
        reports/plots/rates.csv: method
  - Collisions (%) per method and split:
      template: rates_by_split
      x: collision
      x_label: collisions (%)
      y:
        reports/plots/rates.csv: method
