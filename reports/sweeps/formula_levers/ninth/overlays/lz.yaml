policy:
  lora_prefix_rank: 16
  lora_expert_rank: 32
train:
  common:
    spec_projection_init: zero
