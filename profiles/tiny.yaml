# Overlay on params.yaml for the end-to-end tests: every stage in seconds.
orchestration:              # the tiny stages are seconds long: fan out on one thread, no process start-up
  runner: threads
  workers: 1
formulas:
  per_structure:
    train: 2
    unseen_parameter: 1
    unseen_structure: 6
  max_horizon: 60
scenes:
  n_envs: 2
crate:
  n_routes: 2
  timings_per_route: 2
  draws_per_timing: 2
  max_trajectories_per_task: 3
monitor:
  rtamt_check_pairs: 20
encoder:
  architecture:
    width: 16
    layers: 2
    out_dim: 16
  pretrain:
    traj_width: 16
    head_width: 32
    epochs: 2
    batch_size: 64
policy:
  width: 32
  expert_width: 32
  layers: 2
  heads: 2
  head_dim: 16
render:
  resolution: 32
  stride: 20
  hover_stride: 60
  shard_size: 10
curate:
  start_cells: [1, 1, 1]     # three demonstrations per task: one group per (env, task)
  window_stride: 20
  pretrain:
    pairs: 400
    unseen_parameter_pairs: 40
  entries:
    seen: 3
    unseen_parameter: 3
    unseen_structure: 2
    initial_states: 2
    max_sat_fraction: 1.0
train:
  common:
    batch_size: 4
    warmup: 2
    save_every: 3
    log_every: 2
    snapshots: 2
  objectives:
    ipo:
      windows: 2
      pairs_per_step: 2
      validation_pairs: 0.3
  methods:
    base_scratch: {steps: 6, optim: {batch_size: 4}}   # the default profile's first-phase batch is 64
    base: {steps: 4}
    stl_sft: {steps: 4}
    smooth_1x: {steps: 4}
    smooth_2x: {steps: 4}
    logic_vla: {steps: 4}
    sft_random_encoder: {steps: 4}
    prompt_sft: {steps: 4}
    prompt_logic_vla: {steps: 4}
    action_expert_sft: {steps: 4}
    action_expert_logic_vla: {steps: 4}
