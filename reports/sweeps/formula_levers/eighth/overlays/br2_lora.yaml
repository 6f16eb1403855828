crate:
  branches:
    per_trajectory: 2
policy:
  lora_prefix_rank: 16
  lora_expert_rank: 32
