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
  objectives:
    ipo: {reversed_windows: 4, anchor_weight: 10.0, flight_weight: 50.0}
  methods:
    logic_vla: {steps: 1000, optim: {lr: 1.0e-4, window_gap: 0.05}}
    logic_vla_seed2: {steps: 1000, optim: {lr: 1.0e-4, window_gap: 0.05}}
    logic_vla_seed3: {steps: 1000, optim: {lr: 1.0e-4, window_gap: 0.05}}
