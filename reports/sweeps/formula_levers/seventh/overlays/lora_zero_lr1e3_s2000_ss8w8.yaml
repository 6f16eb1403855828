policy:
  lora_prefix_rank: 16
  lora_expert_rank: 32
train:
  common:
    spec_projection_init: zero
  objectives:
    flow_matching:
      shared_starts: 8
      shared_weight: 8
  methods:
    stl_sft: {steps: 2000, optim: {lr: 1.0e-3}}
    stl_sft_seed2: {steps: 2000, optim: {lr: 1.0e-3}}
    stl_sft_seed3: {steps: 2000, optim: {lr: 1.0e-3}}
