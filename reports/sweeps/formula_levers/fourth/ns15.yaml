train:
  objectives:
    flow_matching: {shared_starts: 8, shared_weight: 3}
  methods:
    stl_sft: {steps: 2000, optim: {state_noise: 0.15}}
