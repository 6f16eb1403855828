crate:
  branches:
    per_trajectory: 2
curate:
  prefer_sibling_splits: true
policy:
  lora_prefix_rank: 16
  lora_expert_rank: 32
train:
  methods:
    stl_sft: {steps: 2000, optim: {lr: 1.0e-3}}
    stl_sft_seed2: {steps: 2000, optim: {lr: 1.0e-3}}
    stl_sft_seed3: {steps: 2000, optim: {lr: 1.0e-3}}
