train:
  objectives:
    flow_matching:
      shared_starts: 2
  methods:
    stl_sft: {optim: {spec_lr_scale: 10}}
