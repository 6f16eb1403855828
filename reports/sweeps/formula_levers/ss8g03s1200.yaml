train:
  objectives:
    flow_matching:
      shared_starts: 8
      shared_gap: 0.3
  methods:
    stl_sft: {steps: 1200}
