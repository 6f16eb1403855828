curate: {max_formulas_per_group: 48}
train:
  objectives:
    flow_matching: {shared_starts: 8, shared_weight: 3, shared_merge: 10}
  methods:
    stl_sft: {steps: 2000}
