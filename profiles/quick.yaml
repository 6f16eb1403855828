# Overlay on params.yaml for people who want the whole chain, not the numbers (issue 14): the default
# profile's data and models with shorter training, 3 initial states per entry instead of 5, and the paper's
# execution horizon (40 actions per query), whose rollouts run about four times faster than at the default 10.
# Its numbers are not the default run's: the base is under-trained at 2000 + 200 steps (Seen NL task 6.7 % at
# 1800 steps on the default run's learning curve) and flies worse at 40 actions per query
# (reports/sweeps/base.md). `make repro PROFILE=quick` on a fresh clone of this 2-core machine: 35 min 45 s
# including the install, measured before the base had its 200-step second phase (and its extra evaluation);
# 63 min 29 s on a 2-vCPU AMD EPYC with AVX2 only, with that phase (2026-12-20: install 3 min 14 s, repro 60 min 15 s).
curate:
  entries:                   # the default's first 12 / 20 / 12 entries (it has 24 / 40 / 24)
    seen: 12
    unseen_parameter: 20
    unseen_structure: 12
    initial_states: 3
eval:
  actions_per_query: 40
train:
  methods:
    base_scratch: {steps: 2000}
    base: {steps: 200}
    stl_sft: {steps: 200}
    smooth_1x: {steps: 200}
    smooth_2x: {steps: 200}
    logic_vla: {steps: 100}
    sft_random_encoder: {steps: 200}
    prompt_sft: {steps: 200}
    prompt_logic_vla: {steps: 100}
    action_expert_sft: {steps: 200}
    action_expert_logic_vla: {steps: 100}
