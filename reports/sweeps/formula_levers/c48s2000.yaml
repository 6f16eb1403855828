curate:
  max_formulas_per_group: 48
train:
  methods:
    stl_sft: {steps: 2000}
