train:
  methods:
    stl_sft: {steps: 2000}
