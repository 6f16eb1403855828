# Overlay on params.yaml for people who want the whole chain, not the numbers (issue 14): the default
# profile's data and models with shorter training and 3 initial states per entry instead of 5.
# About 43 min on a 2-core CPU plus the install, estimated from the default run's per-stage times
# (reports/timings.md: base 0.27 s per step at batch 64, each eval ~85 s at 5 initial states); not yet
# timed end to end. Its numbers are not the default run's: the base is under-trained at 2000 steps
# (Seen NL task 6.7 % at 1800 steps on the default run's learning curve).
curate:
  entries:
    initial_states: 3
train:
  methods:
    base: {steps: 2000}
    stl_sft: {steps: 300}
    smooth_1x: {steps: 300}
    smooth_2x: {steps: 300}
    logic_vla: {steps: 150}
    sft_random_encoder: {steps: 300}
    prompt_sft: {steps: 300}
    prompt_logic_vla: {steps: 150}
    action_expert_sft: {steps: 300}
    action_expert_logic_vla: {steps: 150}
