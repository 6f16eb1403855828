crate:
  branches:
    per_trajectory: 2
curate:
  prefer_sibling_splits: true
policy:
  lora_prefix_rank: 16
  lora_expert_rank: 32
train:
  common:
    spec_projection_init: zero
  methods:
    logic_vla: {optim: {lr: 3.0e-5, window_gap: 0.05}}
    logic_vla_seed2: {optim: {lr: 3.0e-5, window_gap: 0.05}}
    logic_vla_seed3: {optim: {lr: 3.0e-5, window_gap: 0.05}}
