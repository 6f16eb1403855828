# Overlay on params.yaml for people who want the whole chain, not the numbers (issue 14): the default
# profile's data and models with much shorter training, the default's first 12 / 20 / 12 entries with 2 initial
# states each, and the paper's execution horizon (40 actions per query), whose rollouts run about four times
# faster than at the default 10. Its numbers are not the default run's: the base is under-trained at 300 + 50
# steps and flies worse at 40 actions per query (reports/sweeps/base.md). Resized with the default for issue 31
# (whose ~100-minute default it divides by about eight); a fresh clone's `make repro PROFILE=quick` took 19 min 23 s
# with the install on the 2-vCPU AMD EPYC (2026-12-22).
curate:
  entries:                   # the default's first 12 / 20 / 12 entries (it has 24 / 40 / 24)
    seen: 12
    unseen_parameter: 20
    unseen_structure: 12
    initial_states: 2
eval:
  actions_per_query: 40
train:
  methods:
    base_scratch: {steps: 300}
    base: {steps: 50}
    stl_sft: {steps: 50}
    smooth_1x: {steps: 50}
    smooth_2x: {steps: 50}
    logic_vla: {steps: 25}
    sft_random_encoder: {steps: 50}
    prompt_sft: {steps: 50}
    prompt_logic_vla: {steps: 25}
    action_expert_sft: {steps: 50}
    action_expert_logic_vla: {steps: 25}
