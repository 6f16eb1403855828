train:
  objectives:
    flow_matching:
      shared_starts: 8
  methods:
    stl_sft: {steps: 1200}
